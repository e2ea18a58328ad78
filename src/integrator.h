/* integrator.h — time integration of a mechanical system y' = f(t, y).
 *
 * The system is second order in its first n_q states: y = [q (n_q), v (n_q), w] with
 * dq/dt = v, and first order in the rest w (e.g. friction bristles). Two integrators
 * run the same system:
 *   integrator_cvode_run  SUNDIALS CVODE, BDF with Newton iterations, the linear
 *                         systems by KLU (SUNLinSol_KLU) on a CSC Jacobian built by
 *                         finite differences grouped by a column colouring of the
 *                         fixed sparsity pattern (analysed once); root-finding on the
 *                         system's event functions (counted);
 *   integrator_zhai_run   Zhai's two-step explicit method (W. Zhai, "Two simple fast
 *                         integration methods for large-scale dynamic problems in
 *                         engineering", Int. J. Numer. Meth. Eng. 39 (1996) 4199-4214),
 *                         psi = phi = 1/2, fixed step: the independent reference.
 * Both call 'sample' at t0 and at every multiple of the sample interval up to t_end
 * with the state at that time (CVODE: its dense output; Zhai: the step itself, the
 * interval rounded to a whole number of steps). A sample callback returning non-zero
 * stops the run with that status. CVODE may also call 'knot' at a step's end (below). The system's callbacks do no I/O. */
#ifndef RQ_INTEGRATOR_H
#define RQ_INTEGRATOR_H

#include <stddef.h>

/* Step and sample counts are long: 64 bits on the LP64 systems built for, so that no
 * count of a long run (bounded by solver.h) wraps. */
_Static_assert(sizeof(long) >= 8, "step and sample counts need a 64-bit long");

struct integrator_system {
    int n, n_q;
    /* 0 ok, > 0 recoverable (CVODE retries with a smaller step), < 0 fatal */
    int (*rhs)(double t, const double *y, double *ydot, void *user);
    /* event functions, for reinit_at_roots (a root CVODE only returns at changes no
     * step: without restarts they are cost alone); 0: none */
    int n_roots;
    int (*roots)(double t, const double *y, double *g, void *user);
    /* df/dy sparsity in CSC, diagonal included: col_ptr[n + 1], row_idx[nnz] */
    const int *col_ptr, *row_idx;
    int nnz;
    /* optional, per entry: 1 where the right-hand side does not depend on the column at
     * all (an exact zero the pattern holds: a coarser pattern's ordering and fill, and so
     * the runs' bits, are kept); the finite-difference colouring leaves them out (fewer
     * colours, fewer right-hand sides per Jacobian) and sets them 0. NULL: none */
    const unsigned char *fd_zero;
    /* optional: the Jacobian's values at (t, y), f = f(t, y), in the pattern's order
     * (values[nnz]); NULL: coloured finite differences (integrator_cvode.c) */
    int (*jac)(double t, const double *y, const double *f, double *values, void *user);
    /* optional: rate_of[i] the state that is dy_i/dt exactly (-1: none), for each state:
     * CVODE then solves its linear systems reduced by these kinematic rows
     * (linsol_reduced.h); NULL: KLU on the whole iteration matrix */
    const int *rate_of;
    const double *atol;         /* per state */
    const double *typical;      /* per state: magnitude for finite-difference steps */
    void *user;
};

struct integrator_options {
    double t0, t_end;
    double rtol;                /* CVODE */
    double max_step_s;          /* CVODE, <= 0: no limit */
    double dt_s;                /* Zhai's fixed step */
    double sample_dt_s;
    long max_steps;
    /* CVODE: the BDF order limit, 1 ... 5 (0: CVODE's 5). Orders 3-5 are not A-stable: an
     * oscillatory mode whose damping ratio is below cos(alpha), alpha the order's
     * stability angle (86.0, 73.4, 51.8 deg for orders 3, 4, 5), is amplified at some
     * steps, so the error test holds the step where such a mode rings at about the
     * tolerance; orders 1 and 2 damp every decaying mode at every step. */
    int max_order;
    /* CVODE: Newton iterations allowed per step before a convergence failure (0: CVODE's
     * 3). A failure costs a fresh Jacobian, a factorisation and a step cut to a quarter;
     * where the iteration converges slowly but surely (a moving load on a mesh: the
     * Jacobian's coupling ages with the travel) one or two more iterations are cheaper */
    int max_nonlin_iters;
    /* CVODE: restart the integration (CVodeReInit: order 1, a fresh step) at every root
     * of the system's event functions, so that no step spans the kink of a contact
     * opening or closing or of an impact (the BDF history across it is not smooth) */
    int reinit_at_roots;
    /* CVODE: every remap_dt_s (> 0; 0: never) from t0, stop there, let remap change the
     * state's layout in place (a moving track window shifting by a slab: the same
     * physical state, re-indexed) and restart (CVodeReInit), after that time's samples */
    double remap_dt_s;
    int (*remap)(double t, double *y, void *user);
    /* CVODE: > 0: a fresh Jacobian and factorisation at least every jac_max_age_s of
     * simulated time (the setup frequency set after each step to this age over the step,
     * at least one step, at most CVODE's defaults of 20 steps between setups and 51
     * between Jacobians): for a Jacobian that goes stale with time itself, as a moving
     * load's coupling to a mesh; 0: CVODE's step-count heuristics alone */
    double jac_max_age_s;
    int (*sample)(double t, const double *y, void *user);
    /* CVODE, optional: called with a step's own solution at its end t, before the step's
     * samples, when the step holds two samples or more: an exact observation there lets
     * the samples between such knots be interpolated (sample_knots.h) rather than each
     * observed. Non-zero stops the run with that status, as a sample's. NULL: none */
    int (*knot)(double t, const double *y, void *user);
    void *sample_user;
};

/* Restarts at roots stop while INTEGRATOR_ROOT_BURST of them fall within
 * INTEGRATOR_ROOT_BURST_S of model time (integrator_cvode.c, root_chatter). */
#define INTEGRATOR_ROOT_BURST 8
#define INTEGRATOR_ROOT_BURST_S 1e-6
struct integrator_stats {
    long steps, rhs_evals, jac_evals, lin_setups, newton_iters, newton_fails, error_fails;
    long root_events;
    long root_chatter;          /* CVODE: roots not restarted at (integrator_cvode.c) */
    int colours;                /* CVODE: columns groups of the FD Jacobian */
    /* CVODE: KLU's factor entries (L + U + off-diagonal) of I - gamma J at t0 (reduced
     * by the kinematic rows with rate_of: of the reduced matrix, of order klu_order) with
     * AMD ([0]) and COLAMD ([1]), and the ordering used, the one with less fill (0 AMD,
     * 1 COLAMD) */
    long klu_fill[2];
    int klu_ordering, klu_order;
    int states, jac_nnz;        /* the system's n and its pattern's nonzeros */
    long remaps;                /* CVODE: the remaps done */
    double klu_cpu_s;           /* CVODE: process CPU time in KLU's setups and solves */
    double sample_dt_s;         /* the interval actually used */
};

/* Greedy column colouring of a CSC pattern (n columns): a colour's columns share no row
 * (entries with skip[k] set do not count; skip NULL: none).
 * Returns the number of colours, or RQ_ERR_RUN. */
int integrator_cvode_colour(int n, const int *col_ptr, const int *row_idx, const unsigned char *skip,
                            int *colour);
int integrator_cvode_run(const struct integrator_system *sys, const struct integrator_options *opt,
                         double *y, struct integrator_stats *st);
int integrator_zhai_run(const struct integrator_system *sys, const struct integrator_options *opt,
                        double *y, struct integrator_stats *st);

#endif
