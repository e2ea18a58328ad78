/* solver_2d.c — State C on the 2D cross-section model: one job from keys to peaks.
 *
 * Job keys read here (besides the common ones of job.h):
 *   params        parameter file (default models/crh-2d.params)
 *   integrator    cvode (default) | zhai
 *   rtol, atol    CVODE tolerances (default 1e-6, 5e-8 m for displacements; 1e-7, 5e-9 m
 *                 with relative_roll = exact)
 *   max_order     CVODE's BDF order limit 1 ... 5 (default 2: A-stable; integrator.h)
 *   dt_s          Zhai's fixed step (default 1e-5 s)
 *   sample_dt_s   interval of the index samples (default 5e-4 s)
 *   history_dt_s  interval of the --history rows (default 5e-3 s)
 *   slab          bolted | mortar        tread   coned | worn
 *   wheel_profile cone | FILE            rail_profile FILE   (defaults: the params file)
 *   relative_roll first_order | exact    (contact.h; default: the params file)
 *   valley_law    gap | overlap          (contact.h; default: the params file)
 *   friction      on | off               dampers on | off    (energy checks)
 *   bump_stop     rubber | steel | none  (default: the params file)
 *   tail_s        free vibration after the record (default 0)
 *   sampling      knots (default: samples within a step interpolated between exact
 *                 observations, sample_knots.h) | exact (every sample observed)
 *   vertical      a vertical record (manifest or file), scaled as the horizontal one
 *   vertical_ratio  or the vertical as R times the horizontal (solver.h; default none)
 * Flow: params -> model -> record (scaled to pga_g) and its intensity measures ->
 * static equilibrium -> integration from it -> indices -> peaks (and history).
 * Every sample is checked (check_state): a wheel that has derailed by the physical
 * criterion of derailment.h (lift-off by the flange height, or the flange climbed over
 * the gauge line) ends the run with status "derailed", a result (exit 0); a numerical
 * blow-up (a non-finite state, a displacement beyond any physical range, energy that
 * the base motion did not put in) or a wheel beyond the contact table that has not
 * derailed ends it as a failed run (RQ_ERR_RUN, exit 1, no peaks row), as does a
 * failed CVODE step. */
#include "datadir.h"
#include "error.h"
#include "csv.h"
#include "history.h"
#include "indices.h"
#include "integrator.h"
#include "model2d.h"
#include "model2d_connector.h"
#include "model2d_static.h"
#include "record.h"
#include "sample_knots.h"
#include "solver.h"
#include "textfile.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define SOLVE2D_DERAILED 2      /* sample callback: stop, a wheel has derailed */
#define SOLVE2D_DIVERGED 3      /* sample callback: stop, the numerical solution blew up */

struct run2d {
    struct model2d model;
    struct indices ix;
    struct textfile_out hist;
    int hist_open;
    long hist_every, n_samples;
    /* the energy balance E(t) - E(0) <= W(t), W the work of the base excitation */
    double e0, work, power_prev, t_prev, energy_scale;
    char diverged[256];             /* why the run was stopped as failed */
    int stop_closed;                /* the bump stop was closed at the last sample */
    long stop_impacts;
    double max_stop_force_n;
    struct sample_knots knots;      /* the last exact observations (sample_knots.h) */
};

/* ---- callbacks (no I/O in rhs and roots) ---------------------------------------- */

static int rhs2d(double t, const double *y, double *ydot, void *user)
{
    model2d_eval(user, t, y, ydot, NULL);
    return 0;
}

static void history_header(const struct model2d *m, FILE *fp)
{
    char name[64];
    csv_put_text(fp, "t_s", 1);
    csv_put_text(fp, "ground_accel_m_s2", 0);
    for (int i = 0; i < m->nq; i++)
        csv_put_text(fp, model2d_dof_name(m, i), 0);
    for (int i = 0; i < m->nq; i++) {
        history_rate_name(model2d_dof_name(m, i), name, sizeof name);
        csv_put_text(fp, name, 0);
    }
    /* history.h's five wheel columns, then the zones' */
    static const char *const zone_cols[] = {
        "sliding_%s", "tread_normal_%s_kn", "tread_tangential_%s_kn", "tread_delta_%s_mm",
        "tread_angle_%s_rad", "tread_bristle_%s_m", "flange_normal_%s_kn", "flange_tangential_%s_kn",
        "flange_delta_%s_mm", "flange_angle_%s_rad", "flange_bristle_%s_m"};
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        const char *label = w == MODEL2D_LEFT ? "l" : "r";
        history_wheel_header(fp, label);
        for (size_t c = 0; c < sizeof zone_cols / sizeof zone_cols[0]; c++) {
            snprintf(name, sizeof name, zone_cols[c], label);
            csv_put_text(fp, name, 0);
        }
    }
    csv_end_row(fp);
}

static void history_row(const struct model2d *m, FILE *fp, double t, const double *y,
                        const struct model2d_wheel *wh)
{
    csv_put_number(fp, t, 10, 1);
    csv_put_number(fp, m->ground ? record_accel_at(m->ground, t) : 0.0, 10, 0);
    for (int i = 0; i < 2 * m->nq; i++)
        csv_put_number(fp, y[i], 12, 0);
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        const struct model2d_wheel *o = &wh[w];
        const double *z = y + 2 * m->nq + MODEL2D_ZONES * w;
        /* a zone without a contact point has the table's "no point" gap: an empty cell,
         * not -1000 mm of penetration */
        double dm[MODEL2D_ZONES];
        for (int zn = 0; zn < MODEL2D_ZONES; zn++)
            dm[zn] = o->delta_m[zn] < -0.5 * CONTACT_NO_POINT_GAP_M ? NAN : o->delta_m[zn] * 1e3;
        history_wheel_values(fp, o->q_n, o->p_n, o->lifted, o->lift_m, o->ds_m);
        double cols[] = {o->sliding, o->normal_n[0] * 1e-3, o->tangential_n[0] * 1e-3,
                         dm[0], o->angle_rad[0], z[0], o->normal_n[1] * 1e-3,
                         o->tangential_n[1] * 1e-3, dm[1], o->angle_rad[1], z[1]};
        for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++)
            csv_put_number(fp, cols[c], 10, 0);
    }
    csv_end_row(fp);
}

/* Displacements no state of the vehicle on its track can reach (relative to the
 * ground: the stop and the flange hold the car body within ~0.1 m even without a stop
 * the secondary shears 0.13 m at 0.3 g): beyond them the solution has blown up. */
#define PHYSICAL_DISPLACEMENT_M 1.0
#define PHYSICAL_ROLL_RAD 0.5
/* Energy balance tolerance: E(t) - E(0) may exceed the work W(t) of the base excitation
 * (the dampers, friction and the stop only dissipate) by the error of the sampled
 * trapezoidal W and of the integrator, far below this share of the energy scale (the
 * largest |W| and E - E(0) so far) plus an absolute floor: a blow-up grows without
 * bound. */
#define ENERGY_EXCESS_SHARE 0.5
#define ENERGY_EXCESS_FLOOR_J 10.0

/* Why the run must stop: a wheel has derailed (the criterion of derailment.h), or the
 * numerical solution has diverged (non-finite, beyond any physical displacement, off the
 * contact table without derailing, energy from nowhere). */
static int check_state(struct run2d *r, double t, const double *y,
                       const struct model2d_wheel wh[MODEL2D_WHEELS], int clamped, double energy)
{
    const struct model2d *m = &r->model;
    for (int i = 0; i < m->ny; i++)
        if (!isfinite(y[i])) {
            snprintf(r->diverged, sizeof r->diverged, "diverged: state %d not finite at t = %g s", i, t);
            return SOLVE2D_DIVERGED;
        }
    for (int i = 0; i < m->nq; i++) {
        double limit = i % 3 == MODEL2D_PHI ? PHYSICAL_ROLL_RAD : PHYSICAL_DISPLACEMENT_M;
        if (fabs(y[i]) > limit) {
            snprintf(r->diverged, sizeof r->diverged, "diverged: %s = %g at t = %g s, beyond %g",
                     model2d_dof_name(m, i), y[i], t, limit);
            return SOLVE2D_DIVERGED;
        }
    }
    for (int w = 0; w < MODEL2D_WHEELS; w++)
        if (wh[w].derailed)
            return SOLVE2D_DERAILED;
    if (clamped) {
        snprintf(r->diverged, sizeof r->diverged, "the run left the model's range: a wheel "
                 "beyond the contact table (ds %.1f / %.1f mm; rail roll %.3f / %.3f rad) without "
                 "derailing (derailment.h) at t = %g s", wh[0].ds_m * 1e3, wh[1].ds_m * 1e3,
                 y[3 * MODEL2D_RAIL_L + MODEL2D_PHI], y[3 * MODEL2D_RAIL_R + MODEL2D_PHI], t);
        return SOLVE2D_DIVERGED;
    }
    for (int w = 0; w < MODEL2D_WHEELS; w++)
        if (wh[w].roll_beyond) {
            snprintf(r->diverged, sizeof r->diverged, "the run left the model's range: wheel %s rolls "
                     "%.2f mrad relative to its rail at t = %g s, beyond the %.1f mrad where "
                     "relative_roll = first_order holds (contact.h); use relative_roll = exact",
                     w == 0 ? "left" : "right", wh[w].dphi_rad * 1e3, t, CONTACT_FIRST_ORDER_MAX_RAD * 1e3);
            return SOLVE2D_DIVERGED;
        }
    /* W = integral of the base excitation's power -a_g sum m_y v_y (trapezoid) */
    double ag = m->ground ? record_accel_at(m->ground, t) : 0.0, power = 0.0;
    double az = record_accel_scaled_at(m->ground_z, m->ground_z_factor, t);
    for (int b = 0; b < m->n_bodies; b++)
        power -= ag * m->mass[3 * b] * y[m->nq + 3 * b] +
                 az * m->mass[3 * b + MODEL2D_Z] * y[m->nq + 3 * b + MODEL2D_Z];
    if (r->n_samples > 0)
        r->work += 0.5 * (power + r->power_prev) * (t - r->t_prev);
    else
        r->e0 = energy;
    r->power_prev = power;
    r->t_prev = t;
    double gain = energy - r->e0;
    r->energy_scale = fmax(r->energy_scale, fmax(fabs(r->work), fabs(gain)));
    double excess = gain - r->work;
    if (excess > ENERGY_EXCESS_SHARE * r->energy_scale + ENERGY_EXCESS_FLOOR_J) {
        snprintf(r->diverged, sizeof r->diverged, "diverged: the energy grew by %.3g J more than the "
                 "base motion put in (%.3g J) at t = %g s", excess, r->work, t);
        return SOLVE2D_DIVERGED;
    }
    return 0;
}

/* ---- the samples between exact observations (sample_knots.h) ------------------------ *
 * CVODE's steps are 1.5-3 ms on this model, so three to six of the 0.5 ms samples fall in
 * a step: one exact observation at the step's end replaces them. Measured against
 * sampling = exact (every sample observed): the same steps; over the 167 jobs of make
 * paper and the 315 of make fragility every index within 3.5e-5 of its value (Delta P /
 * Pbar, Northridge 0.06 g), the thresholds within 0.0004 gal, the statuses the same and
 * the times of max Q/P and Delta P / Pbar but 18 of 964 (a neighbouring sample),
 * against the 1.9e-3 by which the default tolerances differ from rtol 1e-9; the
 * campaigns' CPU about half (the 30 s El Centro 0.05 g job: 17,240 observations against
 * 60,001). */

/* An observation's doubles, in one order: per wheel its relative displacements, forces,
 * lift, zones' fields and energy; then the energy, the stop's travel and force. */
#define WHEEL_VALUES (6 + 6 * MODEL2D_ZONES + 1)
#define OBSERVATION_VALUES (MODEL2D_WHEELS * WHEEL_VALUES + 3)
_Static_assert(OBSERVATION_VALUES <= SAMPLE_KNOTS_MAX_VALUES, "a knot holds the observation");

#define RQ_WHEEL_SCALARS(X) X(ds_m) X(dz_m) X(dphi_rad) X(q_n) X(p_n) X(lift_m) X(energy_j)
#define RQ_WHEEL_ZONED(X) X(delta_m) X(angle_rad) X(normal_n) X(tangential_n) X(slip_m_s) \
    X(bristle_rate_m_s)

static void pack(const struct model2d_observation *ob, double *v)
{
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        const struct model2d_wheel *o = &ob->wheels[w];
#define RQ_PUT(f) *v++ = o->f;
#define RQ_PUT_ZONED(f) for (int zn = 0; zn < MODEL2D_ZONES; zn++) *v++ = o->f[zn];
        RQ_WHEEL_SCALARS(RQ_PUT)
        RQ_WHEEL_ZONED(RQ_PUT_ZONED)
#undef RQ_PUT
#undef RQ_PUT_ZONED
    }
    *v++ = ob->energy_j;
    *v++ = ob->stop_travel_m;
    *v = ob->stop_force_n;
}

/* The flags of an observation as one word: where any differs between two knots the
 * observation has a kink or a jump between them (a zone opening, its point appearing, a
 * bristle sliding, the stop closing, a wheel off the table). */
static uint64_t regime_of(const struct model2d_observation *ob, int clamped)
{
    uint64_t word = (uint64_t)(clamped != 0) | (uint64_t)(ob->stop_travel_m > 0) << 1;
    int bit = 2;
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        const struct model2d_wheel *o = &ob->wheels[w];
        int flags[] = {o->lifted, o->sliding, o->flange, o->clamped, o->roll_beyond, o->derailed};
        for (size_t i = 0; i < sizeof flags / sizeof flags[0]; i++)
            word |= (uint64_t)(flags[i] != 0) << bit++;
        for (int zn = 0; zn < MODEL2D_ZONES; zn++) {
            word |= (uint64_t)(o->delta_m[zn] > 0) << bit++;
            word |= (uint64_t)(o->delta_m[zn] < -0.5 * CONTACT_NO_POINT_GAP_M) << bit++;
        }
    }
    return word;
}

/* The observation of v and regime word (the inverse of pack and regime_of); returns clamped. */
static int unpack(const double *v, uint64_t word, struct model2d_observation *ob)
{
    int bit = 2;
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        struct model2d_wheel *o = &ob->wheels[w];
#define RQ_GET(f) o->f = *v++;
#define RQ_GET_ZONED(f) for (int zn = 0; zn < MODEL2D_ZONES; zn++) o->f[zn] = *v++;
        RQ_WHEEL_SCALARS(RQ_GET)
        RQ_WHEEL_ZONED(RQ_GET_ZONED)
#undef RQ_GET
#undef RQ_GET_ZONED
        int *flags[] = {&o->lifted, &o->sliding, &o->flange, &o->clamped, &o->roll_beyond, &o->derailed};
        for (size_t i = 0; i < sizeof flags / sizeof flags[0]; i++)
            *flags[i] = (int)(word >> bit++ & 1);
        bit += 2 * MODEL2D_ZONES;
    }
    ob->energy_j = v[0];
    ob->stop_travel_m = v[1];
    ob->stop_force_n = v[2];
    return (int)(word & 1);
}

/* The interpolation's tolerances (sample_knots.h) in pack's order. */
static void sample_tolerances(const struct model2d *m, double *tol)
{
    for (int c = 0; c < OBSERVATION_VALUES; c++)
        tol[c] = INFINITY;
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        double *t = tol + w * WHEEL_VALUES;   /* RQ_WHEEL_SCALARS' order */
        t[0] = t[5] = SAMPLE_KNOTS_LENGTH_TOL_M;
        t[3] = t[4] = SAMPLE_KNOTS_FORCE_TOL * m->static_wheel_load_n;
    }
}

/* The exact observation at t, y, kept as a knot when it is the latest. */
static int observe_knot(struct run2d *r, double t, const double *y, struct model2d_observation *ob)
{
    double v[OBSERVATION_VALUES];
    int clamped = model2d_observe(&r->model, y, ob);
    pack(ob, v);
    sample_knots_push(&r->knots, t, v, regime_of(ob, clamped));
    return clamped;
}

static int knot2d(double t, const double *y, void *user)
{
    struct run2d *r = user;
    struct model2d_observation ob;
    if (sample_knots_wanted(&r->knots)) {
        observe_knot(r, t, y, &ob);
        sample_knots_knot_taken(&r->knots);
    }
    return 0;
}

/* The observation at sample time t: interpolated between knots of one regime, else exact. */
static int observe_sample(struct run2d *r, double t, const double *y, struct model2d_observation *ob)
{
    double v[OBSERVATION_VALUES];
    uint64_t word;
    if (sample_knots_interpolate(&r->knots, t, v, &word))
        return unpack(v, word, ob);
    return observe_knot(r, t, y, ob);
}

static int sample2d(double t, const double *y, void *user)
{
    struct run2d *r = user;
    struct model2d_observation ob;
    const struct model2d_wheel *wh = ob.wheels;
    struct indices_sample s[MODEL2D_WHEELS];
    int clamped = observe_sample(r, t, y, &ob);
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        s[w].q_n = wh[w].q_n;
        s[w].p_n = wh[w].p_n;
        s[w].lift_m = wh[w].lift_m;
        s[w].ds_m = wh[w].ds_m;
        s[w].lifted = wh[w].lifted;
    }
    indices_add(&r->ix, t, s);
    /* bump-stop impacts: the clearance closes between two samples (an impact of the car
     * body lasts ~0.1-0.4 s, hundreds of samples) */
    int closed = ob.stop_travel_m > 0;
    r->stop_impacts += closed && !r->stop_closed;
    r->stop_closed = closed;
    r->max_stop_force_n = fmax(r->max_stop_force_n, ob.stop_force_n);
    int verdict = check_state(r, t, y, wh, clamped, ob.energy_j);
    if (r->hist_open && r->n_samples % r->hist_every == 0)
        history_row(&r->model, r->hist.fp, t, y, wh);
    r->n_samples++;
    return verdict;
}

/* ---- job keys ---------------------------------------------------------------------- */

/* BDF order limit: 2. The wheelset's bounce and roll on the rail pads (64 and 67 Hz,
 * damping ratio 0.12-0.14) and its lateral mode on the bristles (29 Hz, 0.019) lie
 * outside the stability sectors of orders 4-5 and 3 (integrator.h); at orders up to 5
 * the step stayed at 2.2-2.5 ms whatever the motion's amplitude, rtol or atol, the
 * error estimate led by the wheelset's roll and bounce, and a looser atol only let
 * the ringing grow (max Q/P +54 % at atol 1e-6). A-stable BDF2 damps them: the step
 * follows the tolerance (tests/test_solve2d.c). */
#define MAX_ORDER_DEFAULT 2
/* Displacement tolerance: 5e-8 m. With BDF2 against rtol 1e-9 / atol 1e-11 (El Centro 0.05
 * and 0.35 g, Kobe Kakogawa 0.25 g, sine:5:1 0.2 g) max Q/P, its 0.05 s value and
 * Delta P / Pbar stay within 0.6 %; at 1e-7 m Delta P / Pbar of El Centro 0.05 g was 1.1 %
 * off. */
#define ATOL_DEFAULT_M 5e-8
/* Tolerances under relative_roll = exact (contact_roll.h), unless the job gives its own:
 * the closest point's passages between valleys are sharper than the first order's (over
 * microns of lateral shift), and at the defaults above a flange contact could leave a raw
 * max Q/P spike: rig-2d, El Centro 0.06 g, 0.375 against 0.1257 at rtol 1e-7 / atol 5e-9
 * and 0.1257 at 1e-8 / 1e-9 (Chi-Chi 0.07 g: 0.361, 0.1224, 0.1229). */
#define EXACT_ROLL_RTOL 1e-7
#define EXACT_ROLL_ATOL_M 5e-9

struct keys2d {
    const char *integrator;
    double rtol, atol, dt_s, sample_dt_s, history_dt_s, tail_s;
    long max_order;
    int tolerances_given;       /* the job sets rtol or atol */
    const char *sampling;       /* knots | exact: every sample observed (sample_knots.h) */
    struct model2d_options opt;
};

/* The job's params file, or the default crh-2d's from anywhere. */
static const char *params_path(const struct job *job, char *buf, size_t size)
{
    return job->params ? job->params : datadir_find("models/crh-2d.params", buf, size);
}

/* The 2D model is the stationary cross-section under the earthquake (State C, PAPER.md
 * step 2): a state, a speed or a track seed it does not run would enter the job's ID and
 * row as if it had (States A and B gave C's numbers: B + C = 2 A in superposition.csv). */
static int stationary_only(const struct job *job)
{
    const struct kvfile *kv = &job->keys;
    const struct kv_entry *e;
    if (strcmp(job->state, "C") && (e = kvfile_find(kv, "state")))
        return error_input(kv->path, e->line, "state %s: model 2d is the stationary train under the "
                           "earthquake (state C); the running train of states A and B is model 3d",
                           job->state);
    if (job->speed_kmh != 0 && (e = kvfile_find(kv, "speed_kmh")))
        return error_input(kv->path, e->line, "speed_kmh = %g: model 2d is the stationary train "
                           "(speed 0); a running train is model 3d", job->speed_kmh);
    if ((e = kvfile_find(kv, "seed")))
        return error_input(kv->path, e->line, "seed: model 2d has no track irregularity to draw "
                           "(a stochastic motion takes its seed in its record: stochastic:SITE:SEED)");
    return RQ_OK;
}

static int read_keys(struct job *job, struct keys2d *k)
{
    char params[4200];
    struct kvfile *kv = &job->keys;
    int rc;
    *k = (struct keys2d){.integrator = "cvode", .rtol = 1e-6, .atol = ATOL_DEFAULT_M, .dt_s = 1e-5,
                         .sample_dt_s = 5e-4, .history_dt_s = 5e-3, .tail_s = 0,
                         .max_order = MAX_ORDER_DEFAULT, .sampling = "knots", .opt = {.friction = 1, .dampers = 1}};
    if ((rc = stationary_only(job)) < 0 || (rc = kvfile_get_string(kv, "integrator", &k->integrator, 0)) < 0)
        return rc;
    if (strcmp(k->integrator, "cvode") && strcmp(k->integrator, "zhai"))
        return error_input(kv->path, kvfile_find(kv, "integrator")->line,
                           "integrator '%s': expected cvode or zhai", k->integrator);
    k->tolerances_given = kvfile_find(kv, "rtol") || kvfile_find(kv, "atol");
    if ((rc = solver_keys_positive(kv, "rtol", &k->rtol)) < 0 || (rc = solver_keys_positive(kv, "atol", &k->atol)) < 0 ||
        (rc = solver_keys_positive(kv, "dt_s", &k->dt_s)) < 0 ||
        (rc = solver_keys_positive(kv, "sample_dt_s", &k->sample_dt_s)) < 0 ||
        (rc = solver_keys_positive(kv, "history_dt_s", &k->history_dt_s)) < 0 ||
        (rc = kvfile_get_double(kv, "tail_s", &k->tail_s, 0)) < 0)
        return rc;
    if (k->tail_s < 0)
        return error_input(kv->path, kvfile_find(kv, "tail_s")->line, "tail_s must be >= 0");
    if ((rc = solver_keys_max_order(kv, &k->max_order)) < 0)
        return rc;
    if ((rc = solver_keys_choice(kv, "slab", model2d_slab_names, 2, &k->opt.slab)) < 0 ||
        (rc = solver_keys_pair(kv, params_path(job, params, sizeof params), &k->opt.pair)) < 0 ||
        (rc = solver_keys_choice(kv, "bump_stop", model2d_stop_names, 3, &k->opt.bump_stop)) < 0 ||
        (rc = solver_keys_switch(kv, "friction", &k->opt.friction)) < 0 ||
        (rc = solver_keys_switch(kv, "dampers", &k->opt.dampers)) < 0 ||
        (rc = solver_keys_sampling(kv, k->integrator, &k->sampling)) < 0)
        return rc;
    if (!job->record)
        return error_input(kv->path, 0, "model 2d needs a record (a manifest or sine:CYCLES:FREQ_HZ)");
    const struct record *src = NULL;
    double factor = 0;
    return solver_keys_vertical(job, NULL, NULL, &src, &factor);
}

int solver_read_keys_2d(struct job *job)
{
    struct keys2d k;
    return read_keys(job, &k);
}

/* ---- the run ----------------------------------------------------------------------- */

/* The record, cut to its manifest's duration_s (the paper's cut) when that is shorter
 * than the file, then scaled so that |peak| = pga_g over what is run. */
static int integrate(struct run2d *r, const struct keys2d *k, double t_end, double *y,
                     struct integrator_stats *st)
{
    struct model2d *m = &r->model;
    static int col_ptr[MODEL2D_MAX_STATE + 1], row_idx[MODEL2D_MAX_STATE * MODEL2D_MAX_STATE];
    double atol[MODEL2D_MAX_STATE], typical[MODEL2D_MAX_STATE];
    int nnz;
    int exact = m->table.roll && !k->tolerances_given;
    model2d_pattern(m, col_ptr, row_idx, &nnz);
    model2d_scales(m, exact ? EXACT_ROLL_ATOL_M : k->atol, atol, typical);
    /* no root functions: the 2D run never restarts at a contact event, and a root CVODE
     * only returns at changes no step (the rows were byte for byte the same without
     * them, at 15-30 % less CPU: the roots' contact lookups) */
    struct integrator_system sys = {
        .n = m->ny, .n_q = m->nq, .rhs = rhs2d,
        .col_ptr = col_ptr, .row_idx = row_idx, .nnz = nnz, .atol = atol, .typical = typical,
        .user = m,
    };
    struct integrator_options o = {
        .t0 = 0, .t_end = t_end, .rtol = exact ? EXACT_ROLL_RTOL : k->rtol, .dt_s = k->dt_s, .sample_dt_s = k->sample_dt_s,
        .max_step_s = solver_keys_max_step(m->ground), .max_order = (int)k->max_order,
        .sample = sample2d, .knot = strcmp(k->sampling, "exact") ? knot2d : NULL, .sample_user = r,
    };
    if (!strcmp(k->integrator, "zhai"))
        return integrator_zhai_run(&sys, &o, y, st);
    return integrator_cvode_run(&sys, &o, y, st);
}

/* The model of the job's params file, built as the run builds it, every key of the file
 * used (a misspelt one is bad input at its line). */
static int load_model(const struct job *job, const struct keys2d *k, struct kvfile *params,
                      struct model2d *m)
{
    char beside[4200];
    int rc = kvfile_read(params, params_path(job, beside, sizeof beside));
    if (rc < 0 || (rc = model2d_init(m, params, &k->opt)) < 0)
        return rc;
    if ((rc = kvfile_check_unused(params)) < 0)
        model2d_release(m);
    return rc;
}

/* The run's limits (solver.h): t_end from the job's duration_s, else the motion and tail_s. */
static struct solver_limits limits_of(const struct job *job, const struct keys2d *k, double motion_s,
                                      int history)
{
    double t_end = isnan(job->duration_s) ? motion_s + k->tail_s : job->duration_s;
    return (struct solver_limits){k->integrator, k->rtol, k->atol, k->dt_s, k->sample_dt_s,
                                  k->history_dt_s, t_end, history};
}

int solver_limits_2d(struct job *job, double motion_s, struct solver_limits *lim)
{
    struct keys2d k;
    int rc = read_keys(job, &k);
    if (rc == RQ_OK)
        *lim = limits_of(job, &k, motion_s, 0);
    return rc;
}

int solver_check_params_2d(struct job *job)
{
    struct keys2d k;
    struct kvfile params = {0};
    struct model2d m;
    int rc = read_keys(job, &k);
    if (rc == RQ_OK && (rc = load_model(job, &k, &params, &m)) == RQ_OK)
        model2d_release(&m);
    kvfile_release(&params);
    return rc;
}

int solver_run_2d(struct job *job, const char *history_path, struct peaks *out)
{
    struct kvfile params = {0};
    struct record rec = {0}, vrec = {0};
    struct run2d r = {0};
    struct keys2d k;
    struct integrator_stats st = {0};
    int rc, model_ready = 0, ix_ready = 0;
    double y[MODEL2D_MAX_STATE];
    if ((rc = read_keys(job, &k)) < 0 || (rc = load_model(job, &k, &params, &r.model)) < 0)
        goto done;
    model_ready = 1;
    if ((rc = solver_keys_motion(job, &rec, out)) < 0 ||
        (rc = solver_keys_vertical(job, &rec, &vrec, &r.model.ground_z,
                                   &r.model.ground_z_factor)) < 0)
        goto done;
    struct solver_limits lim = limits_of(job, &k, record_duration_s(&rec), history_path != NULL);
    double t_end = lim.t_end_s;
    if ((rc = solver_keys_limits(&job->keys, &lim)) < 0)
        goto done;
    if ((rc = model2d_static_solve(&r.model, y, NULL)) < 0)
        goto done;
    struct model2d_wheel wh[MODEL2D_WHEELS];
    model2d_eval(&r.model, 0, y, NULL, wh);
    double ds_static[MODEL2D_WHEELS] = {wh[0].ds_m, wh[1].ds_m};
    double sample_dt = k.sample_dt_s;
    if (!strcmp(k.integrator, "zhai"))   /* samples fall on steps */
        sample_dt = fmax(1.0, round(sample_dt / k.dt_s)) * k.dt_s;
    if ((rc = indices_init(&r.ix, r.model.static_wheel_load_n, ds_static, sample_dt,
                           INDICES_WINDOW_S)) < 0)
        goto done;
    ix_ready = 1;
    if (history_path) {
        if ((rc = textfile_open(&r.hist, history_path)) < 0)
            goto done;
        r.hist_open = 1;
        r.hist_every = (long)fmax(1.0, round(k.history_dt_s / sample_dt));
        history_header(&r.model, r.hist.fp);
    }
    r.model.ground = &rec;
    double tol[OBSERVATION_VALUES];
    sample_tolerances(&r.model, tol);
    if ((rc = sample_knots_init(&r.knots, OBSERVATION_VALUES, tol)) < 0)
        goto done;
    rc = integrate(&r, &k, t_end, y, &st);
    out->steps = (double)st.steps;
    out->rhs_evals = (double)st.rhs_evals;
    out->jac_evals = (double)st.jac_evals;
    out->klu_fill_amd = st.klu_fill[0] > 0 ? (double)st.klu_fill[0] : NAN;     /* NaN: Zhai */
    out->klu_fill_colamd = st.klu_fill[1] > 0 ? (double)st.klu_fill[1] : NAN;
    out->states = st.states;
    out->jac_nnz = st.jac_nnz;
    out->klu_cpu_s = strcmp(k.integrator, "zhai") ? st.klu_cpu_s : NAN;
    out->observations = (double)r.knots.observations;
    if (rc == SOLVE2D_DIVERGED)
        rc = error_run("%s (%s integrator%s)", r.diverged, k.integrator,
                       strcmp(k.integrator, "zhai") ? "" : ": try a smaller dt_s");
    if (rc < 0)
        goto done;
    indices_fill_peaks(&r.ix, out);
    out->stop_impacts = (double)r.stop_impacts;
    out->max_stop_force_kn = 1e-3 * r.max_stop_force_n;
    if (rc == SOLVE2D_DERAILED)
        snprintf(out->status, sizeof out->status, "%s", "derailed");
    if (isnan(out->duration_s))
        out->duration_s = t_end;
    rc = RQ_OK;
    if (r.hist_open) {
        r.hist_open = 0;
        rc = textfile_commit(&r.hist);
    }
done:
    if (r.hist_open)
        textfile_abort(&r.hist);
    if (ix_ready)
        indices_release(&r.ix);
    if (model_ready)
        model2d_release(&r.model);
    record_release(&rec);
    record_release(&vrec);
    kvfile_release(&params);
    return rc;
}
