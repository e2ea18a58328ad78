/* integrator_cvode.c — CVODE (BDF, Newton) with KLU on a colour-grouped
 * finite-difference Jacobian.
 *
 * Jacobian: the pattern of df/dy is fixed (the system gives it, diagonal included, so
 * CVODE's I - gamma J keeps it and KLU's symbolic analysis from the first setup is
 * reused by every refactorisation). Columns whose row sets do not intersect share a
 * colour (greedy, in column order); one extra right-hand side per colour gives all
 * their columns: J(:, j) = (f(y + h_j e_j) - f(y)) / h_j with h_j = sqrt(eps)
 * max(|y_j|, typical_j), rounded so that y_j + h_j - y_j is exact.
 * KLU's fill-reducing ordering is chosen by measured fill (choose_ordering). With the
 * system's rate_of, the linear systems are solved reduced by their kinematic rows
 * (linsol_reduced.h), exactly, at a fraction of the factorisation's cost.
 * Every SUNDIALS call's flag goes through check(), which names the function. */
#include "integrator.h"
#include "error.h"
#include "linsol_reduced.h"
#include "nvector_kernels.h"

#include <cvode/cvode.h>
#include <klu.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

struct cv_user {
    const struct integrator_system *sys;
    long rhs_calls;
    int n_colours;
    int *colour;            /* per column */
    double *ytmp, *ftmp;
    double *jsaved;         /* J's values at its last evaluation (cv_linsys) */
    int *diag;              /* per column: its diagonal entry */
    int have_j;
};

static int check(int flag, const char *func)
{
    if (flag < 0)
        return error_run("CVODE: %s failed with flag %d", func, flag);
    return RQ_OK;
}

static void cv_error_handler(int code, const char *module, const char *function, char *msg,
                             void *data)
{
    (void)data;
    if (code < 0)
        error_warn("%s: %s: %s", module, function, msg);
}

static int cv_rhs(realtype t, N_Vector y, N_Vector ydot, void *ud)
{
    struct cv_user *u = ud;
    u->rhs_calls++;
    return u->sys->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), u->sys->user);
}

static int cv_roots(realtype t, N_Vector y, realtype *g, void *ud)
{
    struct cv_user *u = ud;
    return u->sys->roots(t, N_VGetArrayPointer(y), g, u->sys->user);
}

static int cv_jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3)
{
    struct cv_user *u = ud;
    const struct integrator_system *s = u->sys;
    const double *yv = N_VGetArrayPointer(y), *f0 = N_VGetArrayPointer(fy);
    sunindextype *cp = SUNSparseMatrix_IndexPointers(J), *ri = SUNSparseMatrix_IndexValues(J);
    double *a = SUNSparseMatrix_Data(J);
    (void)t1, (void)t2, (void)t3;
    for (int j = 0; j <= s->n; j++)
        cp[j] = s->col_ptr[j];
    for (int k = 0; k < s->nnz; k++)
        ri[k] = s->row_idx[k];
    if (s->jac) {
        return s->jac(t, yv, f0, a, s->user);
    }
    double sq = sqrt(DBL_EPSILON);
    for (int c = 0; c < u->n_colours; c++) {
        memcpy(u->ytmp, yv, sizeof(double) * (size_t)s->n);
        for (int j = 0; j < s->n; j++)
            if (u->colour[j] == c) {
                volatile double bumped = yv[j] + sq * fmax(fabs(yv[j]), s->typical[j]);
                u->ytmp[j] = bumped;
            }
        u->rhs_calls++;
        int rc = s->rhs(t, u->ytmp, u->ftmp, s->user);
        if (rc != 0)
            return rc;
        for (int j = 0; j < s->n; j++) {
            if (u->colour[j] != c)
                continue;
            double h = u->ytmp[j] - yv[j];
            for (int k = s->col_ptr[j]; k < s->col_ptr[j + 1]; k++)
                a[k] = s->fd_zero && s->fd_zero[k] ? 0.0 : (u->ftmp[s->row_idx[k]] - f0[s->row_idx[k]]) / h;
        }
    }
    return 0;
}

/* CVODE's linear system A = I - gamma J (CVodeSetLinSysFn): J by cv_jac into the saved
 * values when CVODE asks for a fresh one (jok false), else the saved values; one pass
 * over the fixed pattern, where CVODE's own would zero, copy and scale the matrix. */
static int cv_linsys(realtype t, N_Vector y, N_Vector fy, SUNMatrix A, booleantype jok,
                     booleantype *jcur, realtype gamma, void *ud, N_Vector t1, N_Vector t2,
                     N_Vector t3)
{
    struct cv_user *u = ud;
    const struct integrator_system *s = u->sys;
    double *a = SUNSparseMatrix_Data(A);
    *jcur = SUNFALSE;
    if (!jok || !u->have_j) {
        int rc = cv_jac(t, y, fy, A, ud, t1, t2, t3);
        if (rc != 0)
            return rc;
        memcpy(u->jsaved, a, sizeof(double) * (size_t)s->nnz);
        u->have_j = 1;
        *jcur = SUNTRUE;
    }
    for (int k = 0; k < s->nnz; k++)
        a[k] = -gamma * u->jsaved[k];
    for (int j = 0; j < s->n; j++)
        a[u->diag[j]] += 1.0;
    return 0;
}

/* each column's diagonal entry (the pattern holds it: integrator.h) */
static int find_diagonal(const struct integrator_system *s, int *diag)
{
    for (int j = 0; j < s->n; j++) {
        diag[j] = -1;
        for (int k = s->col_ptr[j]; k < s->col_ptr[j + 1]; k++)
            if (s->row_idx[k] == j)
                diag[j] = k;
        if (diag[j] < 0)
            return error_run("CVODE: the Jacobian's pattern lacks the diagonal of column %d", j);
    }
    return RQ_OK;
}

/* Greedy column colouring (integrator.h). */
int integrator_cvode_colour(int n, const int *col_ptr, const int *row_idx, const unsigned char *skip,
                            int *colour)
{
    int n_colours = 0;
    unsigned char *used = calloc((size_t)n * (size_t)n, 1);   /* [colour][row] */
    if (!used)
        return error_run("out of memory");
    for (int j = 0; j < n; j++) {
        int c = 0;
        for (;; c++) {
            int clash = 0;
            for (int k = col_ptr[j]; k < col_ptr[j + 1] && !clash; k++)
                clash = !(skip && skip[k]) && used[(size_t)c * n + row_idx[k]];
            if (!clash)
                break;
        }
        colour[j] = c;
        for (int k = col_ptr[j]; k < col_ptr[j + 1]; k++)
            if (!(skip && skip[k]))
                used[(size_t)c * n + row_idx[k]] = 1;
        if (c + 1 > n_colours)
            n_colours = c + 1;
    }
    free(used);
    return n_colours;
}

/* KLU's fill-reducing ordering by measured fill: the iteration matrix I - gamma J at y0
 * (J by cv_jac, gamma = ORDERING_GAMMA_S, a step of the size the runs take) is factored
 * once with AMD and once with COLAMD, SUNDIALS' default; the one whose factors hold
 * fewer entries (L + U + off-diagonal blocks) is used for the run, whose
 * refactorisations keep the symbolic analysis. fill[0], fill[1]: AMD's, COLAMD's. */
#define ORDERING_GAMMA_S 1e-3
static int factor_fill(long n, SuiteSparse_long *cp, SuiteSparse_long *ri, double *a,
                       int ordering, long *fill)
{
    klu_l_common common;
    klu_l_defaults(&common);
    common.ordering = ordering;
    klu_l_symbolic *sym = klu_l_analyze(n, cp, ri, &common);
    klu_l_numeric *num = sym ? klu_l_factor(cp, ri, a, sym, &common) : NULL;
    int ok = num != NULL && common.status == KLU_OK;
    *fill = ok ? (long)(num->lnz + num->unz + num->nzoff) : -1;
    klu_l_free_numeric(&num, &common);
    klu_l_free_symbolic(&sym, &common);
    return ok ? RQ_OK : error_run("KLU: factoring the iteration matrix at t0 failed (status %d, "
                                  "ordering %d)", (int)common.status, ordering);
}

static int choose_ordering(double t0, N_Vector y, struct cv_user *u, SUNMatrix J, long fill[2],
                           int *order)
{
    const struct integrator_system *s = u->sys;
    long n = s->n, rhs_calls = u->rhs_calls;
    N_Vector f0 = N_VClone(y);
    SuiteSparse_long *cp = malloc(sizeof *cp * (size_t)(n + 1)), *ri = malloc(sizeof *ri * (size_t)s->nnz);
    double *a = malloc(sizeof *a * (size_t)s->nnz);
    int rc = RQ_ERR_RUN;
    if (!f0 || !cp || !ri || !a) {
        error_run("out of memory");
        goto done;
    }
    if (s->rhs(t0, N_VGetArrayPointer(y), N_VGetArrayPointer(f0), s->user) != 0 ||
        cv_jac(t0, y, f0, J, u, NULL, NULL, NULL) != 0) {
        error_run("CVODE: the right-hand side failed at t0");
        goto done;
    }
    const double *j = SUNSparseMatrix_Data(J);
    for (long c = 0; c <= n; c++)
        cp[c] = s->col_ptr[c];
    for (long c = 0; c < n; c++)
        for (int k = s->col_ptr[c]; k < s->col_ptr[c + 1]; k++) {
            ri[k] = s->row_idx[k];
            a[k] = (s->row_idx[k] == c ? 1.0 : 0.0) - ORDERING_GAMMA_S * j[k];
        }
    *order = (int)n;
    if (s->rate_of) {
        if ((rc = linsol_reduced_fill((int)n, s->col_ptr, s->row_idx, s->nnz, s->rate_of, a, 0,
                                      &fill[0], order)) == RQ_OK)
            rc = linsol_reduced_fill((int)n, s->col_ptr, s->row_idx, s->nnz, s->rate_of, a, 1,
                                     &fill[1], NULL);
    } else if ((rc = factor_fill(n, cp, ri, a, 0, &fill[0])) == RQ_OK) {
        rc = factor_fill(n, cp, ri, a, 1, &fill[1]);
    }
done:
    u->rhs_calls = rhs_calls;       /* the choice is not the run's work */
    if (f0)
        N_VDestroy(f0);
    free(cp);
    free(ri);
    free(a);
    return rc;
}

/* Samples due in (last, t]: from the dense output; first the knot at t, y (the step's
 * solution) when two samples or more are due and the system observes knots. */
static int emit_samples(void *mem, const struct integrator_options *opt, double t, N_Vector y,
                        long *k, N_Vector ys, long n_total)
{
    if (opt->knot && *k + 1 < n_total &&
        opt->t0 + (double)(*k + 1) * opt->sample_dt_s <= t * (1 + 1e-14) + 1e-14) {
        int rc = opt->knot(t, N_VGetArrayPointer(y), opt->sample_user);
        if (rc != 0)
            return rc;
    }
    for (;;) {
        double ts = opt->t0 + (double)*k * opt->sample_dt_s;
        if (*k >= n_total || ts > t * (1 + 1e-14) + 1e-14)
            return RQ_OK;
        if (ts > t)
            ts = t;
        if (check(CVodeGetDky(mem, ts, 0, ys), "CVodeGetDky") < 0)
            return RQ_ERR_RUN;
        int rc = opt->sample(ts, N_VGetArrayPointer(ys), opt->sample_user);
        if (rc != 0)
            return rc;
        (*k)++;
    }
}

/* KLU's share of the run: the linear solver's setups (factorisations) and solves timed by
 * wrappers around SUNLinSol_KLU's own operations, kept here while one run is in progress
 * (the program runs one integration at a time). They read the monotonic clock (vDSO, tens
 * of ns): the process CPU clock is a system call, and reading it twice per solve cost
 * the 2D model 9 % of its CPU, more than its KLU solves. The KLU time in CPU seconds is
 * the wall time in KLU times the run's CPU over wall time: preemption stretches every
 * interval alike, so the share is kept on a shared machine. */
static struct {
    int (*setup)(SUNLinearSolver, SUNMatrix);
    int (*solve)(SUNLinearSolver, SUNMatrix, N_Vector, N_Vector, realtype);
    double wall_s;                  /* monotonic seconds inside KLU */
    double run_wall0, run_cpu0;     /* the clocks when the run began */
} klu_clock;

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int timed_setup(SUNLinearSolver S, SUNMatrix A)
{
    double t0 = clock_s(CLOCK_MONOTONIC);
    int rc = klu_clock.setup(S, A);
    klu_clock.wall_s += clock_s(CLOCK_MONOTONIC) - t0;
    return rc;
}

static int timed_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
    double t0 = clock_s(CLOCK_MONOTONIC);
    int rc = klu_clock.solve(S, A, x, b, tol);
    klu_clock.wall_s += clock_s(CLOCK_MONOTONIC) - t0;
    return rc;
}

static void time_klu(SUNLinearSolver ls)
{
    klu_clock.setup = ls->ops->setup;
    klu_clock.solve = ls->ops->solve;
    klu_clock.wall_s = 0;
    klu_clock.run_wall0 = clock_s(CLOCK_MONOTONIC);
    klu_clock.run_cpu0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    ls->ops->setup = timed_setup;
    ls->ops->solve = timed_solve;
}

/* KLU's CPU seconds so far: its wall time times the run's CPU / wall ratio (at most 1) */
static double klu_cpu_s(void)
{
    double wall = clock_s(CLOCK_MONOTONIC) - klu_clock.run_wall0;
    double cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID) - klu_clock.run_cpu0;
    return wall > 0 ? klu_clock.wall_s * fmin(1.0, cpu / wall) : klu_clock.wall_s;
}

/* The counters since the last CVodeInit / CVodeReInit, added to *st (which a restart
 * at a root would otherwise lose). */
static int collect_stats(void *mem, struct cv_user *u, struct integrator_stats *st)
{
    long steps, jac, setups, iters, nfails, efails;
    if (check(CVodeGetNumSteps(mem, &steps), "CVodeGetNumSteps") < 0 ||
        check(CVodeGetNumJacEvals(mem, &jac), "CVodeGetNumJacEvals") < 0 ||
        check(CVodeGetNumLinSolvSetups(mem, &setups), "CVodeGetNumLinSolvSetups") < 0 ||
        check(CVodeGetNumNonlinSolvIters(mem, &iters), "CVodeGetNumNonlinSolvIters") < 0 ||
        check(CVodeGetNumNonlinSolvConvFails(mem, &nfails), "CVodeGetNumNonlinSolvConvFails") < 0 ||
        check(CVodeGetNumErrTestFails(mem, &efails), "CVodeGetNumErrTestFails") < 0)
        return RQ_ERR_RUN;
    st->steps += steps;
    st->jac_evals += jac;
    st->lin_setups += setups;
    st->newton_iters += iters;
    st->newton_fails += nfails;
    st->error_fails += efails;
    st->rhs_evals = u->rhs_calls;
    st->colours = u->n_colours;
    st->klu_cpu_s = klu_cpu_s();
    return RQ_OK;
}

/* Restarts at roots stop while they chatter: INTEGRATOR_ROOT_BURST roots within
 * INTEGRATOR_ROOT_BURST_S of model time. A root function that flips back at every restart (a wheel's contact point
 * passing from its tread to its flange label and back, the state on the flange zone's
 * edge: each restart's first, tiny step crosses it again) would otherwise restart CVODE
 * thousands of times at one instant: 15,625 restarts within 1 us at t = 1.7956 s of a
 * 3D job at 300 km/h (5-cycle 1.12 Hz sine, 0.08 g; its 0.07 g run never ended). Without
 * the restart CVODE steps on through the edge at the size its error test allows. Runs
 * whose roots are further apart restart at every root as before. */
static int root_chatter(double last[INTEGRATOR_ROOT_BURST], struct integrator_stats *st, double t)
{
    double *slot = &last[st->root_events % INTEGRATOR_ROOT_BURST], oldest = *slot;
    *slot = t;
    int chatter = st->root_events >= INTEGRATOR_ROOT_BURST && t - oldest < INTEGRATOR_ROOT_BURST_S;
    st->root_chatter += chatter;
    return chatter;
}

static int cv_setup(void *mem, const struct integrator_system *sys,
                    const struct integrator_options *opt, N_Vector y, N_Vector atol,
                    struct cv_user *u, SUNMatrix J, SUNLinearSolver ls)
{
    if (check(CVodeInit(mem, cv_rhs, opt->t0, y), "CVodeInit") < 0 ||
        check(CVodeSetErrHandlerFn(mem, cv_error_handler, NULL), "CVodeSetErrHandlerFn") < 0 ||
        check(CVodeSVtolerances(mem, opt->rtol, atol), "CVodeSVtolerances") < 0 ||
        check(CVodeSetUserData(mem, u), "CVodeSetUserData") < 0 ||
        check(CVodeSetLinearSolver(mem, ls, J), "CVodeSetLinearSolver") < 0 ||
        check(CVodeSetLinSysFn(mem, cv_linsys), "CVodeSetLinSysFn") < 0 ||
        check(CVodeSetMaxNumSteps(mem, opt->max_steps > 0 ? opt->max_steps : 50000000L),
              "CVodeSetMaxNumSteps") < 0 ||
        check(CVodeSetStopTime(mem, opt->t_end), "CVodeSetStopTime") < 0)
        return RQ_ERR_RUN;
    if (opt->max_order > 0 && check(CVodeSetMaxOrd(mem, opt->max_order), "CVodeSetMaxOrd") < 0)
        return RQ_ERR_RUN;
    if (opt->max_nonlin_iters > 0 &&
        check(CVodeSetMaxNonlinIters(mem, opt->max_nonlin_iters), "CVodeSetMaxNonlinIters") < 0)
        return RQ_ERR_RUN;
    if (opt->max_step_s > 0 && check(CVodeSetMaxStep(mem, opt->max_step_s), "CVodeSetMaxStep") < 0)
        return RQ_ERR_RUN;
    if (sys->n_roots > 0 && check(CVodeRootInit(mem, sys->n_roots, cv_roots), "CVodeRootInit") < 0)
        return RQ_ERR_RUN;
    return RQ_OK;
}

/* The setup and Jacobian frequencies (in steps) that keep the Jacobian younger than
 * opt->jac_max_age_s at the current step (integrator.h); *last: the frequency set. */
static int limit_jac_age(void *mem, const struct integrator_options *opt, long *last)
{
    double h;
    if (!(opt->jac_max_age_s > 0))
        return RQ_OK;
    if (check(CVodeGetCurrentStep(mem, &h), "CVodeGetCurrentStep") < 0)
        return RQ_ERR_RUN;
    double steps = h > 0 ? floor(opt->jac_max_age_s / h) : 1.0;
    long every = (long)fmax(1.0, fmin(steps, 51.0));
    if (every == *last)
        return RQ_OK;
    *last = every;
    if (check(CVodeSetLSetupFrequency(mem, every < 20 ? every : 20), "CVodeSetLSetupFrequency") < 0 ||
        check(CVodeSetJacEvalFrequency(mem, every), "CVodeSetJacEvalFrequency") < 0)
        return RQ_ERR_RUN;
    return RQ_OK;
}

/* the time of remap k + 1 (INFINITY without remaps) */
static double next_remap(const struct integrator_options *opt, long k)
{
    return opt->remap && opt->remap_dt_s > 0 ? opt->t0 + (double)(k + 1) * opt->remap_dt_s : INFINITY;
}

int integrator_cvode_run(const struct integrator_system *sys, const struct integrator_options *opt,
                         double *y0, struct integrator_stats *st)
{
    struct cv_user u = {.sys = sys};
    SUNContext ctx = NULL;
    N_Vector y = NULL, ys = NULL, atol = NULL;
    SUNMatrix J = NULL;
    SUNLinearSolver ls = NULL;
    void *mem = NULL;
    int rc = RQ_ERR_RUN, n = sys->n;
    memset(st, 0, sizeof *st);
    st->sample_dt_s = opt->sample_dt_s;
    st->states = n;
    st->jac_nnz = sys->nnz;
    u.colour = malloc(sizeof(int) * (size_t)n);
    u.ytmp = malloc(sizeof(double) * (size_t)n);
    u.ftmp = malloc(sizeof(double) * (size_t)n);
    u.jsaved = malloc(sizeof(double) * (size_t)(sys->nnz ? sys->nnz : 1));
    u.diag = malloc(sizeof(int) * (size_t)n);
    if (!u.colour || !u.ytmp || !u.ftmp || !u.jsaved || !u.diag) {
        error_run("out of memory");
        goto fail;
    }
    if (find_diagonal(sys, u.diag) < 0)
        goto fail;
    if (!sys->jac && (u.n_colours = integrator_cvode_colour(n, sys->col_ptr, sys->row_idx, sys->fd_zero, u.colour)) < 0)
        goto fail;
    if (check(SUNContext_Create(NULL, &ctx), "SUNContext_Create") < 0)
        goto fail;
    y = N_VNew_Serial(n, ctx);
    ys = N_VNew_Serial(n, ctx);
    atol = N_VNew_Serial(n, ctx);
    J = SUNSparseMatrix(n, n, sys->nnz, CSC_MAT, ctx);
    if (!y || !ys || !atol || !J) {
        error_run("CVODE: N_VNew_Serial/SUNSparseMatrix failed");
        goto fail;
    }
    /* the project's vector kernels: CVODE's clones of y inherit them (nvector_kernels.h) */
    nvector_kernels_attach(y);
    nvector_kernels_attach(ys);
    nvector_kernels_attach(atol);
    memcpy(N_VGetArrayPointer(y), y0, sizeof(double) * (size_t)n);
    memcpy(N_VGetArrayPointer(atol), sys->atol, sizeof(double) * (size_t)n);
    mem = CVodeCreate(CV_BDF, ctx);
    if (!mem || choose_ordering(opt->t0, y, &u, J, st->klu_fill, &st->klu_order) < 0) {
        if (!mem)
            error_run("CVODE: CVodeCreate failed");
        goto fail;
    }
    st->klu_ordering = st->klu_fill[0] <= st->klu_fill[1] ? 0 : 1;
    ls = sys->rate_of ? linsol_reduced_create(n, sys->col_ptr, sys->row_idx, sys->nnz, sys->rate_of,
                                              st->klu_ordering, ctx)
                      : SUNLinSol_KLU(y, J, ctx);
    if (!ls) {
        error_run("CVODE: the KLU linear solver could not be created");
        goto fail;
    }
    time_klu(ls);
    if (!sys->rate_of &&
        check(SUNLinSol_KLUSetOrdering(ls, st->klu_ordering), "SUNLinSol_KLUSetOrdering") < 0)
        goto fail;
    if (cv_setup(mem, sys, opt, y, atol, &u, J, ls) < 0)
        goto fail;
    long k = 0, n_samples = (long)floor((opt->t_end - opt->t0) / opt->sample_dt_s + 1e-9) + 1;
    double t = opt->t0;
    /* the first sample from y0 itself: there is no dense output before the first step */
    if ((rc = opt->sample(t, y0, opt->sample_user)) != 0)
        goto fail;
    k = 1;
    rc = RQ_ERR_RUN;
    long n_remap = 0, jac_every = 0;
    double root_t[INTEGRATOR_ROOT_BURST] = {0};   /* the last roots' times (root_chatter) */
    double t_remap = next_remap(opt, n_remap);
    if (t_remap < opt->t_end && check(CVodeSetStopTime(mem, t_remap), "CVodeSetStopTime") < 0)
        goto fail;
    while (t < opt->t_end) {
        int flag = CVode(mem, opt->t_end, y, &t, CV_ONE_STEP);
        if (check(flag, "CVode") < 0)
            goto fail;
        if (flag == CV_ROOT_RETURN)
            st->root_events++;
        if (limit_jac_age(mem, opt, &jac_every) < 0)
            goto fail;
        if ((rc = emit_samples(mem, opt, t, y, &k, ys, n_samples)) != 0)
            goto fail;
        rc = RQ_ERR_RUN;
        if (flag == CV_ROOT_RETURN && opt->reinit_at_roots && t < opt->t_end && !root_chatter(root_t, st, t) &&
            (collect_stats(mem, &u, st) < 0 || check(CVodeReInit(mem, t, y), "CVodeReInit") < 0))
            goto fail;
        if (t >= t_remap && t < opt->t_end) {
            /* the stop time was reached: re-index, restart, set the next stop */
            if ((rc = opt->remap(t, N_VGetArrayPointer(y), opt->sample_user)) != 0)
                goto fail;
            rc = RQ_ERR_RUN;
            st->remaps = ++n_remap;
            t_remap = next_remap(opt, n_remap);
            if (collect_stats(mem, &u, st) < 0 || check(CVodeReInit(mem, t, y), "CVodeReInit") < 0 ||
                check(CVodeSetStopTime(mem, fmin(t_remap, opt->t_end)), "CVodeSetStopTime") < 0)
                goto fail;
        }
    }
    memcpy(y0, N_VGetArrayPointer(y), sizeof(double) * (size_t)n);
    if (collect_stats(mem, &u, st) < 0)
        goto fail;
    rc = RQ_OK;
fail:
    if (rc != RQ_OK && mem)
        collect_stats(mem, &u, st);
    CVodeFree(&mem);
    if (ls)
        SUNLinSolFree(ls);
    if (J)
        SUNMatDestroy(J);
    if (y)
        N_VDestroy(y);
    if (ys)
        N_VDestroy(ys);
    if (atol)
        N_VDestroy(atol);
    if (ctx)
        SUNContext_Free(&ctx);
    free(u.colour);
    free(u.ytmp);
    free(u.ftmp);
    free(u.jsaved);
    free(u.diag);
    return rc;
}
