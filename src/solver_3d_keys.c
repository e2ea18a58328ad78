/* solver_3d_keys.c — the 3D runs' job keys, read and checked (solver_3d_keys.h). */
#include "solver_3d_keys.h"
#include "error.h"
#include "solver.h"

#include <math.h>
#include <string.h>

/* Tolerances per state kind (convergence: tests/test_model3d_numerics.c). The rails' sections
 * under the wheels (the lumped track's, displacements and velocities) take
 * RAIL_ATOL_FACTOR times model3d_scales' tolerances: at 300 km/h on the +-4 mm track their
 * vertical motion on the pads led the error estimate (every limiting state a rail's
 * vertical velocity or displacement), while 3e-7 m of rail height is 3e-3 of the wheel's
 * Hertz approach at the static load (~0.1 mm), 0.5 % of P. Then the wheelsets' spin
 * perturbation rates (pitch rates) led it: they take SPIN_ATOL_FACTOR times theirs, 3e-4
 * rad/s, 1.3e-3 m/s at the tread, a longitudinal creepage of 2e-5 at 300 km/h against the
 * ~1e-3 at which the creep force saturates. The vehicle's displacements take 1e-8 m:
 * with the contact in the rolled rail's frame (model3d_contact.c) 3e-8 m put max Delta P
 * / Pbar at rest under El Centro 0.05 g 8.7 % off the converged value (0.0606 against
 * 0.0558 at atol 1e-9), 1e-8 m 0.6 % (0.0561). */
#define ATOL_DEFAULT_M 1e-8

/* irregularity_peak_mm: a length > 0 (mm) or none; absent: the spectrum file's. */
static int peak_key(struct kvfile *kv, struct keys3d *k)
{
    const char *v = NULL;
    int rc = kvfile_get_string(kv, "irregularity_peak_mm", &v, 0);
    if (rc < 0 || !v)
        return rc < 0 ? rc : RQ_OK;
    k->irr_peak_given = 1;
    if (!strcmp(v, "none"))
        return RQ_OK;
    return solver_keys_positive(kv, "irregularity_peak_mm", &k->irr_peak_mm);
}

/* What the state asks of the run: A and B running, A and C a record, B no motion and
 * an end of its own; a key the run would ignore is bad input at its line. */
static int check_state(struct job *job, const struct keys3d *k, const char *state)
{
    struct kvfile *kv = &job->keys;
    int rc;
    if (isnan(job->speed_kmh) || !(job->speed_kmh >= 0))
        return error_input(kv->path, 0, "model 3d needs speed_kmh >= 0");
    const struct kv_entry *at = kvfile_find(kv, "speed_kmh") ? kvfile_find(kv, "speed_kmh")
                                                             : kvfile_find(kv, "state");
    if (strcmp(state, "C") && !(job->speed_kmh > 0))   /* at rest A is C, B nothing */
        return error_input(kv->path, at ? at->line : 0,
                           "state %s on model 3d is the train running over the irregular track: "
                           "speed_kmh > 0 (the train at rest is state C)", state);
    if (k->earthquake && !job->record)
        return error_input(kv->path, 0, "state %s on model 3d needs a record", state);
    /* State B is the irregular track alone: a motion given would be ignored, yet enter the
     * job's ID and its row as if it had run */
    static const char *const motion_keys[] = {"record", "pga_g", "pga_gal", "vertical", "vertical_ratio"};
    for (size_t i = 0; !k->earthquake && i < sizeof motion_keys / sizeof motion_keys[0]; i++) {
        const struct kv_entry *e = kvfile_find(kv, motion_keys[i]);
        if (e)
            return error_input(kv->path, e->line, "%s: state B on model 3d is the irregular track "
                               "without the earthquake (no record, PGA or vertical motion)", motion_keys[i]);
    }
    /* State C is the smooth track: an irregularity key would be ignored, yet enter the
     * job's ID and its options (irregularity = on gives C an irregular track) */
    static const char *const track_keys[] = {"seed", "irregularity_peak_mm", "irregularity_scale",
                                             "irregularity_ramp_m", "irregularity_params"};
    int smooth = !strcmp(state, "C") && !k->irregularity;
    for (size_t i = 0; smooth && i < sizeof track_keys / sizeof track_keys[0]; i++) {
        const struct kv_entry *e = kvfile_find(kv, track_keys[i]);
        if (e)
            return error_input(kv->path, e->line, "%s: state C on model 3d is the smooth track "
                               "(no irregularity; irregularity = on gives it one)", track_keys[i]);
    }
    const struct record *src = NULL;
    double factor = 0;
    if ((rc = solver_keys_vertical(job, NULL, NULL, &src, &factor)) < 0)
        return rc;
    const struct kv_entry *st = kvfile_find(kv, "state");
    if (!k->earthquake && isnan(job->duration_s) && isnan(k->track_length_m))
        return error_input(kv->path, st ? st->line : 0, "state B on model 3d has no motion to "
                           "end the run: give duration_s or track_length_m (in a campaign "
                           "duration_s or solver.track_length_m)");
    if (!k->earthquake && isnan(job->duration_s) && !(job->speed_kmh > 0))
        return error_input(kv->path, st ? st->line : 0, "track_length_m needs speed_kmh > 0");
    const struct kv_entry *tl = kvfile_find(kv, "track_length_m");
    if (tl && (k->earthquake || !isnan(job->duration_s)))   /* it would be ignored */
        return error_input(kv->path, tl->line, "track_length_m: only a State B run without "
                           "duration_s ends by it; this run ends at %s", k->earthquake
                           ? "its motion's end (give duration_s for a window of its own)" : "duration_s");
    return RQ_OK;
}

int solver_3d_read_keys(struct job *job, struct keys3d *k)
{
    struct kvfile *kv = &job->keys;
    int rc;
    *k = (struct keys3d){.integrator = "cvode", .params = "models/crh-3d.params",
                         .irr_params = "models/irregularity-class6.params",
                         .rtol = 1e-6, .atol = ATOL_DEFAULT_M, .dt_s = 1e-5, .sample_dt_s = 5e-4,
                         .history_dt_s = 5e-3, .irr_scale = 1.0, .irr_ramp_m = 20.0,
                         .track_length_m = NAN, .irr_peak_mm = NAN, .events = 1, .sampling = "knots", .opt = {.dampers = 1, .creep = 1}};
    const char *state = job->state ? job->state : "";
    if (strcmp(state, "A") && strcmp(state, "B") && strcmp(state, "C"))
        return error_input(kv->path, 0, "model 3d needs state A, B or C");
    k->irregularity = strcmp(state, "C") != 0;
    k->earthquake = strcmp(state, "B") != 0;
    if (job->params)
        k->params = job->params;
    if ((rc = kvfile_get_string(kv, "integrator", &k->integrator, 0)) < 0 ||
        (rc = kvfile_get_string(kv, "irregularity_params", &k->irr_params, 0)) < 0 ||
        (rc = solver_keys_choice(kv, "track", model3d_track_names, 3, &k->opt.track)) < 0 ||
        (rc = solver_keys_pair(kv, k->params, &k->opt.pair)) < 0 ||
        (rc = solver_keys_choice(kv, "bump_stop", model3d_stop_names, 3, &k->opt.bump_stop)) < 0 ||
        (rc = solver_keys_sampling(kv, k->integrator, &k->sampling)) < 0)
        return rc;
    if (k->opt.pair.wheel && !strcmp(k->opt.pair.wheel, "cone"))
        return error_input(kv->path, kvfile_find(kv, "wheel_profile")->line,
                           "wheel_profile = cone: the cone-and-flange wheel is the 2D model's (its "
                           "cone_* keys are in the 2D params files); model 3d takes a profile file");
    if (strcmp(k->integrator, "cvode") && strcmp(k->integrator, "zhai"))
        return error_input(kv->path, kvfile_find(kv, "integrator")->line,
                           "integrator '%s': expected cvode or zhai", k->integrator);
    if ((rc = solver_keys_max_order(kv, &k->max_order)) < 0 ||
        (rc = solver_keys_positive(kv, "rtol", &k->rtol)) < 0 ||
        (rc = solver_keys_positive(kv, "atol", &k->atol)) < 0 ||
        (rc = solver_keys_positive(kv, "dt_s", &k->dt_s)) < 0 ||
        (rc = solver_keys_positive(kv, "sample_dt_s", &k->sample_dt_s)) < 0 ||
        (rc = solver_keys_positive(kv, "history_dt_s", &k->history_dt_s)) < 0 ||
        (rc = solver_keys_positive(kv, "track_length_m", &k->track_length_m)) < 0 ||
        (rc = kvfile_get_double(kv, "irregularity_scale", &k->irr_scale, 0)) < 0 ||
        (rc = kvfile_get_double(kv, "irregularity_ramp_m", &k->irr_ramp_m, 0)) < 0 ||
        (rc = peak_key(kv, k)) < 0 ||
        (rc = kvfile_get_double(kv, "initial_lateral_m", &k->initial_lateral_m, 0)) < 0 ||
        (rc = solver_keys_switch(kv, "irregularity", &k->irregularity)) < 0 ||
        (rc = solver_keys_switch(kv, "creep", &k->opt.creep)) < 0 ||
        (rc = solver_keys_switch(kv, "events", &k->events)) < 0 ||
        (rc = solver_keys_switch(kv, "dampers", &k->opt.dampers)) < 0)
        return rc;
    if (!(k->irr_scale >= 0) || !(k->irr_ramp_m >= 0))
        return error_input(kv->path, 0, "irregularity_scale and irregularity_ramp_m must be >= 0");
    return check_state(job, k, state);
}

int solver_read_keys_3d(struct job *job)
{
    struct keys3d k;
    return solver_3d_read_keys(job, &k);
}
