/* solver_3d.c — States A, B (and a smooth-track C) on the 3D vehicle model: one job from
 * keys to peaks.
 *
 * TRACK: the params file's 'track' (rigid or lumped, model3d.h), or the job key.
 * States: A = irregular track + earthquake, B = irregular track only (a record given
 * to a B job is not applied: B has no earthquake), C = smooth track + earthquake (the
 * 3D counterpart of the stationary State C; speed 0 allowed, see model3d.h).
 * The job keys: solver_3d_keys.h.
 * Flow: params -> model -> irregularity sample (seed) -> record (A, C) -> static
 * equilibrium (KINSOL + KLU) -> CVODE/KLU (or Zhai) -> indices over the 8 wheels ->
 * peaks. max_qp_2m: the largest running mean of Q/P over 2 m of travel (2 / V seconds;
 * NaN at rest). A wheel that has derailed by derailment.h's physical criterion ends the
 * run with status "derailed" (exit 0); a wheel leaving the contact table otherwise, or a
 * state no longer finite, is a blow-up: "diverged", the run fails (exit 1). */
#include "datadir.h"
#include "error.h"
#include "csv.h"
#include "history.h"
#include "indices.h"
#include "integrator.h"
#include "irregularity.h"
#include "model3d.h"
#include "model3d_fe.h"
#include "model3d_fe_jac.h"
#include "model3d_static.h"
#include "record.h"
#include "sample_knots.h"
#include "solver.h"
#include "solver_3d_keys.h"
#include "solver_3d_observe.h"
#include "textfile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SOLVE3D_DERAILED 2
#define SOLVE3D_DIVERGED 3
#define RUNNING_MEAN_M 2.0

struct mean2m {                 /* running mean of Q/P over the last n samples */
    double *ring, sum, best;
    long n, count, pos;
};

struct run3d {
    struct model3d model;
    struct model3d_fe_jac jac;      /* track = fe: the chain-rule Jacobian */
    struct indices ix[MODEL3D_WHEELSETS];
    struct mean2m mean[MODEL3D_WHEELS];
    struct textfile_out hist;
    int hist_open;
    long hist_every, n_samples;
    double t_stop;              /* a diverged run: when, and the wheel (-1: the state) */
    int wheel_stop;
    double roll_stop_rad;       /* NAN, or the relative roll beyond the first order */
    int stop_closed[2];         /* each bump stop closed at the last sample */
    long stop_impacts;
    double max_stop_force_n;
    struct sample_knots knots;      /* the last exact observations (sample_knots.h) */
};


/* ---- callbacks ------------------------------------------------------------------------ */

static int rhs3d(double t, const double *y, double *ydot, void *user)
{
    struct run3d *r = user;
    solver3d_eval(&r->model, t, y, ydot, NULL);
    return 0;
}

static int roots3d(double t, const double *y, double *g, void *user)
{
    struct run3d *r = user;
    solver3d_events(&r->model, t, y, g);
    return 0;
}

static int jac3d(double t, const double *y, const double *f, double *values, void *user)
{
    struct run3d *r = user;
    (void)f;
    return model3d_fe_jac_eval(&r->jac, &r->model, t, y, values) < 0 ? -1 : 0;
}

/* the FE track's window moves on by a slab (model3d_fe.h) */
static int remap3d(double t, double *y, void *user)
{
    struct run3d *r = user;
    (void)t;
    model3d_fe_shift(&r->model, y);
    return 0;
}

static void mean_add(struct mean2m *m, double qp, int valid)
{
    if (!m->ring)
        return;
    if (!valid) {               /* a lifted sample restarts the mean */
        m->count = m->pos = 0;
        m->sum = 0;
        return;
    }
    if (m->count == m->n)
        m->sum -= m->ring[m->pos];
    else
        m->count++;
    m->ring[m->pos] = qp;
    m->sum += qp;
    m->pos = (m->pos + 1) % m->n;
    if (m->count == m->n && m->sum / m->n > m->best)
        m->best = m->sum / m->n;
}

static void history_row(struct run3d *r, double t, const double *y,
                        const struct model3d_wheel *wh)
{
    FILE *fp = r->hist.fp;
    const struct model3d *m = &r->model;
    double yb[MODEL3D_NY];
    /* on the FE track the rail columns are the FE rails' displacements and rates under
     * each wheel (the state's own rail sections are held at zero: model3d_fe.h) */
    if (m->track == MODEL3D_TRACK_FE)
        model3d_fe_vehicle_state(m, t, y, yb);
    else
        memcpy(yb, y, sizeof yb);
    csv_put_number(fp, t, 10, 1);
    csv_put_number(fp, m->ground ? record_accel_at(m->ground, t) : 0.0, 10, 0);
    for (int i = 0; i < 2 * MODEL3D_NQ; i++)
        csv_put_number(fp, yb[i], 12, 0);
    for (int w = 0; w < MODEL3D_WHEELS; w++)
        history_wheel_values(fp, wh[w].q_n, wh[w].p_n, wh[w].lifted, wh[w].lift_m, wh[w].ds_m);
    csv_end_row(fp);
}

static void history_header(FILE *fp)
{
    char name[64];
    csv_put_text(fp, "t_s", 1);
    csv_put_text(fp, "ground_accel_m_s2", 0);
    for (int i = 0; i < MODEL3D_NQ; i++)
        csv_put_text(fp, model3d_dof_name(i), 0);
    for (int i = 0; i < MODEL3D_NQ; i++) {
        history_rate_name(model3d_dof_name(i), name, sizeof name);
        csv_put_text(fp, name, 0);
    }
    for (int w = 0; w < MODEL3D_WHEELS; w++) {
        snprintf(name, sizeof name, "w%d%c", w / 2 + 1, w % 2 ? 'r' : 'l');
        history_wheel_header(fp, name);
    }
    csv_end_row(fp);
}

/* Derailment is a physical state, derailment.h's criterion (as the 2D model's): the
 * flange over the rail top with the wheel lifted (lift-off by the flange height, or the
 * flange tip past the gauge line and above the gauge point). A wheel that leaves the
 * contact table without having derailed, or a state that is no longer finite, is a
 * numerical blow-up: diverged. */
static int wheel_state(const struct model3d *m, const double *y, const struct model3d_wheel *wh,
                       int *wheel)
{
    int n = m->track == MODEL3D_TRACK_FE ? model3d_fe_states(m) : MODEL3D_NY;
    for (int i = 0; i < n; i++)
        if (!isfinite(y[i])) {
            *wheel = -1;
            return SOLVE3D_DIVERGED;
        }
    for (int w = 0; w < MODEL3D_WHEELS; w++)
        if (wh[w].derailed)
            return SOLVE3D_DERAILED;
    for (int w = 0; w < MODEL3D_WHEELS; w++)
        if (wh[w].clamped || wh[w].roll_beyond) {
            *wheel = w;
            return SOLVE3D_DIVERGED;
        }
    return 0;
}

static int knot3d(double t, const double *y, void *user)
{
    struct run3d *r = user;
    struct observation3d ob;
    if (sample_knots_wanted(&r->knots))
        observation3d_knot(&r->model, &r->knots, t, y, &ob, 1);
    return 0;
}

static int sample3d(double t, const double *y, void *user)
{
    struct run3d *r = user;
    struct observation3d ob;
    const struct model3d_wheel *wh = ob.wheels;
    double v[OBSERVATION3D_VALUES];
    uint64_t word;
    /* interpolated between knots of one regime, else observed (bit 0: the run stops) */
    if (sample_knots_interpolate(&r->knots, t, v, &word) && !(word & 1))
        observation3d_unpack(v, word, &ob);
    else
        observation3d_knot(&r->model, &r->knots, t, y, &ob, 0);
    int wheel = -1, status = wheel_state(&r->model, y, wh, &wheel);
    if (status == SOLVE3D_DIVERGED) {
        r->t_stop = t;
        r->wheel_stop = wheel;
        r->roll_stop_rad = wheel >= 0 && wh[wheel].roll_beyond ? wh[wheel].dphi_rad : NAN;
        return status;
    }
    for (int j = 0; j < MODEL3D_WHEELSETS; j++) {
        struct indices_sample s[INDICES_WHEELS];
        for (int k = 0; k < INDICES_WHEELS; k++) {
            const struct model3d_wheel *o = &wh[2 * j + k];
            s[k] = (struct indices_sample){.q_n = o->q_n, .p_n = o->p_n, .lift_m = o->lift_m,
                                           .ds_m = o->ds_m, .lifted = o->lifted};
            int valid = !o->lifted && o->p_n > INDICES_P_MIN_FRACTION * r->model.static_wheel_load_n;
            mean_add(&r->mean[2 * j + k], valid ? o->q_n / o->p_n : 0.0, valid);
        }
        indices_add(&r->ix[j], t, s);
    }
    /* bump-stop impacts: the clearance closes between two samples (an impact of the
     * car body lasts ~0.1-0.4 s, hundreds of samples) */
    for (int i = 0; i < 2; i++) {
        int closed = ob.stop_travel_m[i] > 0;
        r->stop_impacts += closed && !r->stop_closed[i];
        r->stop_closed[i] = closed;
        r->max_stop_force_n = fmax(r->max_stop_force_n, ob.stop_force_n[i]);
    }
    if (r->hist_open && r->n_samples % r->hist_every == 0)
        history_row(r, t, y, wh);
    r->n_samples++;
    return status;
}

/* ---- keys ------------------------------------------------------------------------------ */

/* BDF order limit on the rigid and lumped tracks: 2, A-stable (integrator.h). At order 5
 * the rigid track's lightly damped contact modes ring: a 0.02 Hz sine of 0.05 g at rest
 * gave dP/P 0.1368 against 0.1239 at order 2 (the hand value; the lumped track gives 0.1239
 * at both), with 28,342 steps against 15,004. On the lumped track order 2 changes the
 * indices by 0.1-0.5 % (El Centro 0.1 g at rest; State A at 300 km/h, 27 s: max Q/P 0.7024
 * -> 0.7030, the 0.05 s value 0.2190 -> 0.2187) and takes half the steps (345k -> 170k, CPU
 * 19.7 -> 11.7 s). On the FE track (State A at 300 km/h, El Centro 0.1 g, 3 s) order 2
 * takes 27,088 steps and 3,770 Jacobians against order 5's 25,014 and 4,300, the indices
 * within 0.15 % of each other; with the rails' roll-rate tolerance (model3d_fe_scales)
 * and FE_NEWTON_ITERS 19,473 steps against order 5's 22,086. Over the 27 s run: 172,245
 * steps and 29,058 Jacobians against 214,872 and 27,499 at order 5 before, 286 against
 * 303 s CPU side by side; max Q/P 0.4163 / 0.4167, its 0.05 s value 0.1982 / 0.1982,
 * Delta P / Pbar 0.4596 / 0.4599. */
#define MAX_ORDER_DEFAULT 2
/* Newton iterations per step on the FE track (CVODE's default 3): the Jacobian's coupling
 * of each wheel to the rail nodes ages with the travel (JAC_AGE_ELEMENTS), the iteration
 * then converges more slowly, and a failure costs a fresh Jacobian, a factorisation and a
 * step cut to a quarter: over those 3 s five iterations cut the convergence failures from
 * 3,048 to 1,727 and the setups from 7,145 to 5,098 (four: 1,848; eight: 1,693). */
#define FE_NEWTON_ITERS 5
/* On the FE track at speed the Jacobian's coupling of each wheel to the rail nodes moves
 * with the wheel (the shape functions' weights: a quarter element changes the nearer
 * node's Hermite weight from 1 to 0.84), and the wheel-rail contact is stiffer than the
 * rail between two nodes, so a Jacobian older than about half an element's travel made
 * the Newton iteration fail every few steps (300 km/h, 0.3 s: 73 failures in 2,291
 * steps at half an element, 1 in 1,908 at a quarter; at CVODE's step counts alone, 226 in
 * 4,769 steps over 0.5 s): the Jacobian is refreshed every JAC_AGE_ELEMENTS elements of
 * travel (integrator.h's jac_max_age_s), its coupling taken at each wheel's place. Under
 * the first-order relative roll the coupling taken half that ahead of each wheel
 * (model3d_fe_jac.h's lead_m, the middle of the stretch it serves) did better (at 300
 * km/h over 1 s 652 Jacobians and 10.6 s CPU, against 1,117 and 12.6 s refreshed every
 * quarter element at the wheel's place); under the exact roll it costs Jacobians: over
 * 1 s at BDF order 2, 985 against 568 at the wheel's place, and over the 27 s run
 * (solver-9's tolerances) 29,058 Jacobians, 13,629 Newton convergence failures and
 * 172,245 steps against 23,652, 8,783 and 169,551 (max Q/P 0.4163 / 0.4155, Delta P /
 * Pbar 0.4596 / 0.4596). */
#define JAC_AGE_ELEMENTS 0.5
#define RAIL_ATOL_FACTOR 10.0
#define SPIN_ATOL_FACTOR 10.0


/* ---- peaks over the four wheelsets --------------------------------------------------------- */

static void merge_peaks(const struct run3d *r, struct peaks *out)
{
    struct peaks best;
    peaks_init(&best);
    for (int j = 0; j < MODEL3D_WHEELSETS; j++) {
        struct peaks p;
        peaks_init(&p);
        indices_fill_peaks(&r->ix[j], &p);
#define TAKE(v, t) if (!isnan(p.v) && (isnan(best.v) || p.v > best.v)) { best.v = p.v; best.t = p.t; }
        if (!isnan(p.max_qp) && (isnan(best.max_qp) || p.max_qp > best.max_qp)) {
            best.max_qp = p.max_qp;
            best.t_max_qp_s = p.t_max_qp_s;
            best.qp_wheel = 2 * j + p.qp_wheel;
        }
        TAKE(max_qp_005, t_max_qp_005_s)
        TAKE(max_unloading, t_max_unloading_s)
        TAKE(max_lift_mm, t_max_lift_s)
        TAKE(max_rel_lat_mm, t_max_rel_lat_s)
        TAKE(max_q_kn, t_max_q_s)
        TAKE(max_p_kn, t_max_p_s)
        TAKE(max_hp, t_max_hp_s)
#undef TAKE
        if (!isnan(p.min_p_kn) && (isnan(best.min_p_kn) || p.min_p_kn < best.min_p_kn)) {
            best.min_p_kn = p.min_p_kn;
            best.t_min_p_s = p.t_min_p_s;
        }
        if (!strcmp(p.status, "lifted"))
            snprintf(out->status, sizeof out->status, "%s", "lifted");
    }
    out->max_qp = best.max_qp;
    out->t_max_qp_s = best.t_max_qp_s;
    out->qp_wheel = best.qp_wheel;
    out->max_qp_005 = best.max_qp_005;
    out->t_max_qp_005_s = best.t_max_qp_005_s;
    out->max_unloading = best.max_unloading;
    out->t_max_unloading_s = best.t_max_unloading_s;
    out->max_lift_mm = best.max_lift_mm;
    out->t_max_lift_s = best.t_max_lift_s;
    out->max_rel_lat_mm = best.max_rel_lat_mm;
    out->t_max_rel_lat_s = best.t_max_rel_lat_s;
    out->max_q_kn = best.max_q_kn;
    out->t_max_q_s = best.t_max_q_s;
    out->max_p_kn = best.max_p_kn;
    out->t_max_p_s = best.t_max_p_s;
    out->min_p_kn = best.min_p_kn;
    out->t_min_p_s = best.t_min_p_s;
    out->max_hp = best.max_hp;
    out->t_max_hp_s = best.t_max_hp_s;
    out->static_p_kn = r->model.static_wheel_load_n * 1e-3;
    out->stop_impacts = (double)r->stop_impacts;
    out->max_stop_force_kn = 1e-3 * r->max_stop_force_n;
    double m2 = -INFINITY;
    for (int w = 0; w < MODEL3D_WHEELS; w++)
        if (r->mean[w].ring && r->mean[w].best > m2)
            m2 = r->mean[w].best;
    out->max_qp_2m = isfinite(m2) ? m2 : NAN;
}

/* ---- the run ------------------------------------------------------------------------------- */

static int integrate(struct run3d *r, const struct keys3d *k, double t_end, double *y,
                     struct integrator_stats *st)
{
    const struct model3d *m = &r->model;
    int fe = m->track == MODEL3D_TRACK_FE, n = fe ? model3d_fe_states(m) : MODEL3D_NY, nnz, rc;
    unsigned char *fd_zero = NULL;   /* the rigid and lumped tracks' exact zeros */
    int *col_ptr = NULL, *row_idx = NULL, *rate_of = fe ? malloc(sizeof(int) * (size_t)n) : NULL;
    double *atol = malloc(sizeof(double) * (size_t)n), *typical = malloc(sizeof(double) * (size_t)n);
    if (!atol || !typical || (fe && !rate_of)) {
        rc = error_run("out of memory");
        goto done;
    }
    if (fe) {
        if ((rc = model3d_fe_pattern(m, &col_ptr, &row_idx, &nnz)) < 0)
            goto done;
        model3d_fe_scales(m, k->atol, RAIL_ATOL_FACTOR, atol, typical);
        if ((rc = model3d_fe_jac_init(&r->jac, m, col_ptr, row_idx, nnz, typical, 0.0)) < 0)
            goto done;
        /* dq/dt = v, vehicle and track: the linear systems reduced by these rows
         * (linsol_reduced.h; the held rail sections' rows are identity rows there) */
        for (int i = 0; i < n; i++)
            rate_of[i] = -1;
        for (int i = 0; i < MODEL3D_NQ; i++)
            rate_of[i] = MODEL3D_NQ + i;
        for (int i = 0; i < m->fe.n_dof; i++)
            rate_of[MODEL3D_NY + i] = MODEL3D_NY + m->fe.n_dof + i;
    } else {
        col_ptr = malloc(sizeof(int) * (MODEL3D_NY + 1));
        row_idx = malloc(sizeof(int) * MODEL3D_NY * MODEL3D_NY);
        fd_zero = malloc(MODEL3D_NY * MODEL3D_NY);
        if (!col_ptr || !row_idx || !fd_zero) {
            rc = error_run("out of memory");
            goto done;
        }
        model3d_pattern(col_ptr, row_idx, &nnz, fd_zero);
        model3d_scales(k->atol, atol, typical);
    }
    /* the rail sections RAIL_ATOL_FACTOR times (the FE track's own: model3d_fe_scales),
     * the spin rates SPIN_ATOL_FACTOR times the vehicle's tolerance */
    for (int i = MODEL3D_VEHICLE_DOF; i < MODEL3D_NQ; i++) {
        atol[i] *= RAIL_ATOL_FACTOR;
        atol[MODEL3D_NQ + i] *= RAIL_ATOL_FACTOR;
    }
    for (int w = 0; w < MODEL3D_WHEELSETS; w++)
        atol[MODEL3D_NQ + MODEL3D_DOF_PER_BODY * (MODEL3D_WHEELSET_0 + w) + MODEL3D_PITCH] *=
            SPIN_ATOL_FACTOR;
    struct integrator_system sys = {
        .n = n, .n_q = MODEL3D_NQ, .rhs = rhs3d, .col_ptr = col_ptr, .row_idx = row_idx, .fd_zero = fd_zero,
        .n_roots = k->events ? MODEL3D_EVENTS : 0, .roots = roots3d,
        .nnz = nnz, .atol = atol, .typical = typical, .user = r, .jac = fe ? jac3d : NULL,
        .rate_of = rate_of,
    };
    /* the FE window shifts by a slab each slab length run (none at rest) */
    struct integrator_options o = {
        .t0 = 0, .t_end = t_end, .rtol = k->rtol, .dt_s = k->dt_s, .sample_dt_s = k->sample_dt_s,
        .max_step_s = solver_keys_max_step(m->ground),
        .max_order = k->max_order ? (int)k->max_order : MAX_ORDER_DEFAULT,
        .max_nonlin_iters = fe ? FE_NEWTON_ITERS : 0,
        .sample = sample3d, .knot = strcmp(k->sampling, "exact") ? knot3d : NULL, .sample_user = r,
        .reinit_at_roots = k->events, .remap = fe && m->speed_m_s > 0 ? remap3d : NULL,
        .remap_dt_s = fe && m->speed_m_s > 0 ? m->fe.slab_length_m / m->speed_m_s : 0,
        .jac_max_age_s = fe && m->speed_m_s > 0 ? JAC_AGE_ELEMENTS * m->fe.le_m / m->speed_m_s : 0,
    };
    if (!strcmp(k->integrator, "zhai"))
        rc = integrator_zhai_run(&sys, &o, y, st);
    else
        rc = integrator_cvode_run(&sys, &o, y, st);
done:
    model3d_fe_jac_release(&r->jac);
    free(rate_of);
    free(col_ptr);
    free(row_idx);
    free(fd_zero);
    free(atol);
    free(typical);
    return rc;
}

static int setup_indices(struct run3d *r, const struct model3d_static_info *info,
                         double sample_dt, double speed_m_s)
{
    for (int j = 0; j < MODEL3D_WHEELSETS; j++) {
        /* relative lateral displacements from the static ones (the lumped rails are
         * pushed apart by the static Q) */
        double ds0[INDICES_WHEELS] = {info->wheels[2 * j].ds_m, info->wheels[2 * j + 1].ds_m};
        int rc = indices_init(&r->ix[j], r->model.static_wheel_load_n, ds0, sample_dt,
                              INDICES_WINDOW_S);
        if (rc < 0)
            return rc;
    }
    if (!(speed_m_s > 0))
        return RQ_OK;
    long n = (long)fmax(1.0, round(RUNNING_MEAN_M / speed_m_s / sample_dt));
    for (int w = 0; w < MODEL3D_WHEELS; w++) {
        r->mean[w] = (struct mean2m){.n = n, .best = -INFINITY};
        r->mean[w].ring = calloc((size_t)n, sizeof(double));
        if (!r->mean[w].ring)
            return error_run("out of memory");
    }
    return RQ_OK;
}

/* The irregularity_params file's spectrum, every key of the file used. */
static int read_spectrum(const struct keys3d *k, struct irregularity_spectrum *spec)
{
    struct kvfile kv = {0};
    char beside[4200];
    int rc = kvfile_read(&kv, datadir_find(k->irr_params, beside, sizeof beside));
    if (rc >= 0)
        rc = irregularity_spectrum_read(spec, &kv);
    if (rc >= 0)
        rc = kvfile_check_unused(&kv);
    kvfile_release(&kv);
    return rc;
}

static int load_irregularity(const struct keys3d *k, long seed, struct irregularity *irr)
{
    struct irregularity_spectrum spec;
    int rc = read_spectrum(k, &spec);
    if (rc < 0)
        return rc;
    spec.scale = k->irr_scale;
    if ((rc = irregularity_generate(irr, &spec, (uint64_t)seed)) < 0)
        return rc;
    double peak_m = k->irr_peak_given ? k->irr_peak_mm * 1e-3 : spec.peak_m;
    if (!isnan(peak_m))
        irregularity_scale_peak(irr, peak_m * k->irr_scale);
    return RQ_OK;
}

/* The model of the params file, built as the run builds it, every key of the file used
 * (a misspelt one is bad input at its line) and the integrator one that can run it. */
static int load_model(const struct job *job, const struct keys3d *k, struct kvfile *params,
                      struct model3d *m)
{
    char beside[4200];
    int rc = kvfile_read(params, datadir_find(k->params, beside, sizeof beside));
    if (rc < 0 || (rc = model3d_init(m, params, &k->opt)) < 0)
        return rc;
    if ((rc = kvfile_check_unused(params)) == RQ_OK && m->track == MODEL3D_TRACK_FE &&
        !strcmp(k->integrator, "zhai")) {
        const struct kv_entry *e = kvfile_find(&job->keys, "integrator");
        rc = error_input(job->keys.path, e ? e->line : 0, "integrator zhai: not on track = fe, "
                         "which runs with cvode alone, at rest too (at speed its moving window "
                         "restarts the integration at every slab)");
    }
    if (rc < 0)
        model3d_release(m);
    return rc;
}

/* The run's limits (solver.h): t_end from the job's duration_s, else the motion's, else
 * (State B) the track's length at the speed. */
static struct solver_limits limits_of(const struct job *job, const struct keys3d *k, double motion_s,
                                      int history)
{
    double t_end = !isnan(job->duration_s) ? job->duration_s
                   : k->earthquake         ? motion_s
                                           : k->track_length_m / (job->speed_kmh / 3.6);
    return (struct solver_limits){k->integrator, k->rtol, k->atol, k->dt_s, k->sample_dt_s,
                                  k->history_dt_s, t_end, history};
}

int solver_limits_3d(struct job *job, double motion_s, struct solver_limits *lim)
{
    struct keys3d k;
    int rc = solver_3d_read_keys(job, &k);
    if (rc == RQ_OK)
        *lim = limits_of(job, &k, motion_s, 0);
    return rc;
}

int solver_check_params_3d(struct job *job)
{
    struct keys3d k;
    struct kvfile params = {0};
    struct irregularity_spectrum spec;
    struct model3d *m = calloc(1, sizeof *m);
    if (!m)
        return error_run("out of memory");
    int rc = solver_3d_read_keys(job, &k);
    if (rc == RQ_OK && (rc = load_model(job, &k, &params, m)) == RQ_OK)
        model3d_release(m);
    if (rc == RQ_OK && k.irregularity)
        rc = read_spectrum(&k, &spec);
    kvfile_release(&params);
    free(m);
    return rc;
}

int solver_run_3d(struct job *job, const char *history_path, struct peaks *out)
{
    struct kvfile params = {0};
    struct record rec = {0}, vrec = {0};
    struct irregularity irr = {0};
    struct run3d *r = calloc(1, sizeof *r);
    struct keys3d k;
    struct integrator_stats st = {0};
    int rc, model_ready = 0;
    double yv[MODEL3D_NY], *y = NULL;
    if (!r)
        return error_run("out of memory");
    if ((rc = solver_3d_read_keys(job, &k)) < 0 || (rc = load_model(job, &k, &params, &r->model)) < 0)
        goto done;
    model_ready = 1;
    if (k.irregularity && (rc = load_irregularity(&k, job->seed, &irr)) < 0)
        goto done;
    if (k.earthquake && ((rc = solver_keys_motion(job, &rec, out)) < 0 ||
                         (rc = solver_keys_vertical(job, &rec, &vrec, &r->model.ground_z,
                                                    &r->model.ground_z_factor)) < 0))
        goto done;
    double v = job->speed_kmh / 3.6;
    struct solver_limits lim = limits_of(job, &k, record_duration_s(&rec), history_path != NULL);
    double t_end = lim.t_end_s;
    if ((rc = solver_keys_limits(&job->keys, &lim)) < 0)
        goto done;
    r->model.speed_m_s = v;
    struct model3d_static_info info;
    int n_states = r->model.track == MODEL3D_TRACK_FE ? model3d_fe_states(&r->model) : MODEL3D_NY;
    if (!(y = malloc(sizeof(double) * (size_t)n_states))) {
        rc = error_run("out of memory");
        goto done;
    }
    /* an initial lateral offset is an equilibrium of its own, not the centred one moved
     * over: that pressed one wheel of each wheelset into its rail (a 148 kN wheel load at
     * t = 0 for 1 mm on the smooth track, against 55 kN) */
    if ((rc = model3d_static_solve_offset(&r->model, k.initial_lateral_m, yv, &info)) < 0)
        goto done;
    if (r->model.track == MODEL3D_TRACK_FE)
        rc = model3d_fe_static_track(&r->model, yv, y);
    else
        memcpy(y, yv, sizeof yv);
    if (rc < 0)
        goto done;
    double sample_dt = k.sample_dt_s;
    if (!strcmp(k.integrator, "zhai"))
        sample_dt = fmax(1.0, round(sample_dt / k.dt_s)) * k.dt_s;
    if ((rc = setup_indices(r, &info, sample_dt, v)) < 0)
        goto done;
    if (history_path) {
        if ((rc = textfile_open(&r->hist, history_path)) < 0)
            goto done;
        r->hist_open = 1;
        r->hist_every = (long)fmax(1.0, round(k.history_dt_s / sample_dt));
        history_header(r->hist.fp);
    }
    r->model.speed_m_s = v;
    r->model.irr = k.irregularity ? &irr : NULL;
    r->model.irr_ramp_m = k.irr_ramp_m;
    /* the leading wheelset starts at x = 0, where the fade-in begins */
    r->model.x0_m = -r->model.x_body_m[MODEL3D_WHEELSET_0];
    r->model.ground = k.earthquake ? &rec : NULL;
    if ((rc = observation3d_knots_init(&r->knots, r->model.static_wheel_load_n)) < 0)
        goto done;
    rc = integrate(r, &k, t_end, y, &st);
    out->observations = (double)r->knots.observations;
    out->steps = (double)st.steps;
    out->rhs_evals = (double)st.rhs_evals;
    out->jac_evals = (double)st.jac_evals;
    out->klu_fill_amd = st.klu_fill[0] > 0 ? (double)st.klu_fill[0] : NAN;     /* NaN: Zhai */
    out->klu_fill_colamd = st.klu_fill[1] > 0 ? (double)st.klu_fill[1] : NAN;
    out->states = st.states;
    out->jac_nnz = st.jac_nnz;
    out->klu_cpu_s = strcmp(k.integrator, "zhai") ? st.klu_cpu_s : NAN;
    if (rc == SOLVE3D_DIVERGED) {
        snprintf(out->status, sizeof out->status, "%s", "diverged");
        if (r->wheel_stop < 0)
            rc = error_run("3D run diverged at t = %.6g s: the state is no longer finite", r->t_stop);
        else if (isfinite(r->roll_stop_rad))
            rc = error_run("3D run left the model's range at t = %.6g s: wheel %d rolls %.2f mrad "
                           "relative to its rail, beyond the %.1f mrad where relative_roll = "
                           "first_order holds (contact.h); use relative_roll = exact", r->t_stop,
                           r->wheel_stop, r->roll_stop_rad * 1e3, CONTACT_FIRST_ORDER_MAX_RAD * 1e3);
        else
            rc = error_run("3D run diverged at t = %.6g s: wheel %d left the contact table without "
                           "derailing (derailment.h)", r->t_stop, r->wheel_stop);
        goto done;
    }
    if (rc < 0)
        goto done;
    merge_peaks(r, out);
    if (rc == SOLVE3D_DERAILED)
        snprintf(out->status, sizeof out->status, "%s", "derailed");
    if (isnan(out->duration_s))
        out->duration_s = t_end;
    rc = RQ_OK;
    if (r->hist_open) {
        r->hist_open = 0;
        rc = textfile_commit(&r->hist);
    }
done:
    if (r->hist_open)
        textfile_abort(&r->hist);
    for (int j = 0; j < MODEL3D_WHEELSETS; j++)
        if (r->ix[j].w[0].dq_t)
            indices_release(&r->ix[j]);
    for (int w = 0; w < MODEL3D_WHEELS; w++)
        free(r->mean[w].ring);
    if (model_ready)
        model3d_release(&r->model);
    irregularity_release(&irr);
    record_release(&rec);
    record_release(&vrec);
    kvfile_release(&params);
    free(y);
    free(r);
    return rc;
}
