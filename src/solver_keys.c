/* solver_keys.c — what every model's solver does alike with a job: typed optional keys
 * and the ground motion (record, scaled to pga_g, with its intensity measures). */
#include "contact.h"
#include "error.h"
#include "intensity.h"
#include "profile.h"
#include "solver.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int solver_keys_switch(struct kvfile *kv, const char *key, int *out)
{
    const char *s = NULL;
    int rc = kvfile_get_string(kv, key, &s, 0);
    if (rc != 0)
        return rc < 0 ? rc : RQ_OK;
    if (!strcmp(s, "on"))
        *out = 1;
    else if (!strcmp(s, "off"))
        *out = 0;
    else
        return error_input(kv->path, kvfile_find(kv, key)->line, "%s = '%s': expected on or off",
                           key, s);
    return RQ_OK;
}

int solver_keys_max_order(struct kvfile *kv, long *out)
{
    int rc = kvfile_get_long(kv, "max_order", out, 0);
    if (rc < 0)
        return rc;
    if (rc == 0 && (*out < 1 || *out > 5))
        return error_input(kv->path, kvfile_find(kv, "max_order")->line,
                           "max_order = %ld: expected 1 ... 5", *out);
    return RQ_OK;
}

int solver_keys_positive(struct kvfile *kv, const char *key, double *out)
{
    int rc = kvfile_get_double(kv, key, out, 0);
    if (rc < 0)
        return rc;
    if (rc == 0 && !(*out > 0))
        return error_input(kv->path, kvfile_find(kv, key)->line, "%s = %g must be > 0", key, *out);
    return RQ_OK;
}

const char *const solver_sampling_names[2] = {"knots", "exact"};

int solver_keys_sampling(struct kvfile *kv, const char *integrator, const char **out)
{
    int rc = solver_keys_choice(kv, "sampling", solver_sampling_names, 2, out);
    if (rc == RQ_OK && kvfile_find(kv, "sampling") && !strcmp(integrator, "zhai"))
        return error_input(kv->path, kvfile_find(kv, "sampling")->line, "sampling applies to CVODE's "
                           "steps: Zhai's method samples at its own (leave the key out)");
    return rc;
}

int solver_keys_choice(struct kvfile *kv, const char *key, const char *const *names, int n, const char **out)
{
    int index;
    const char *given;
    int rc = kvfile_get_string(kv, key, &given, 0);   /* asked for: a misspelling's suggestion */
    if (rc != 0)
        return rc < 0 ? rc : RQ_OK;
    rc = kvfile_get_choice(kv, key, NULL, names, n, &index);
    if (rc < 0)
        return rc;
    *out = names[index];
    return RQ_OK;
}

/* A profile file the job names, findable as the model will look for it (profile_path). */
static int profile_key(struct kvfile *kv, const char *key, const char *params_path, const char **out)
{
    int rc = kvfile_get_string(kv, key, out, 0);
    if (rc != 0 || !strcmp(*out, "cone"))
        return rc < 0 ? rc : RQ_OK;
    char buf[1024];
    if (access(profile_path(*out, params_path, buf, sizeof buf), R_OK) != 0)
        return error_input(kv->path, kvfile_find(kv, key)->line, "%s '%s': no such profile file (looked "
                           "for from here, beside %s and among the program's data)", key, *out, params_path);
    return RQ_OK;
}

int solver_keys_pair(struct kvfile *kv, const char *params_path, struct contact_pair_choice *pair)
{
    int rc;
    if ((rc = profile_key(kv, "wheel_profile", params_path, &pair->wheel)) < 0 ||
        (rc = profile_key(kv, "rail_profile", params_path, &pair->rail)) < 0 ||
        (rc = solver_keys_choice(kv, "tread", contact_tread_names, 2, &pair->tread)) < 0 ||
        (rc = solver_keys_choice(kv, "relative_roll", contact_relative_roll_names, 2, &pair->relative_roll)) < 0 ||
        (rc = solver_keys_choice(kv, "valley_law", contact_valley_law_names, 2, &pair->valley_law)) < 0)
        return rc;
    return RQ_OK;
}

/* The window of the record that is run: the job's duration_s, else the manifest's
 * (the paper's cut), else the whole record; the motion is trimmed to it BEFORE it is
 * scaled and measured, so pga_g, PGV and SI are those of what the vehicle feels. */
static long key_line(const struct kvfile *kv, const char *key)
{
    const struct kv_entry *e = kvfile_find(kv, key);
    return e ? e->line : 0;
}

/* value within [lo, hi], else an input error at the key (its default when absent) */
static int within(const struct kvfile *kv, const char *key, double v, double lo, double hi,
                  const char *unit)
{
    if (v >= lo && v <= hi)
        return RQ_OK;
    return error_input(kv->path, key_line(kv, key), "%s = %g%s is outside [%g, %g]%s%s", key, v,
                       unit, lo, hi, unit, kvfile_find(kv, key) ? "" : " (its default)");
}

/* count = span / step within max, else an input error at the key */
static int count_within(const struct kvfile *kv, const char *key, double span, double step,
                        double max, const char *what)
{
    if (span / step <= max)
        return RQ_OK;
    return error_input(kv->path, key_line(kv, key), "%s = %g s over %g s is %.3g %s, over the limit of %.0f",
                       key, step, span, span / step, what, max);
}

/* The loosest atol (m) either model is right at. The wheel-rail contact's static approach
 * is about 60 um, so an error of a micrometre in it is a large error in the wheel load:
 * on El Centro at 0.1 g, 300 km/h, seed 1 (1 s, the lumped track) atol 1e-7 m moved max
 * Q/P by 0.13 % and Delta P / Pbar by 1.0 % from the default 1e-8, but 1e-6 by +50 % and
 * to 0.99, and 1e-4 gave a 2,041 kN wheel load with exit 0; on the FE track (0.3 s) 1e-7
 * moved them by 0.16 % and 1.4 %, where 1e-3 gave 54,858 kN called a derailment; the 2D
 * model (El Centro 0.2 g, 30 s) at 1e-7 by 0.2 %, at 1e-5 max P by 6 %. */
#define ATOL_MAX_M 1e-7

int solver_keys_limits(const struct kvfile *kv, const struct solver_limits *l)
{
    int zhai = !strcmp(l->integrator, "zhai"), rc;
    if ((rc = within(kv, "rtol", l->rtol, 1e-12, 1e-2, "")) < 0 ||
        (rc = within(kv, "atol", l->atol, 1e-14, ATOL_MAX_M, " m")) < 0 ||
        (zhai && (rc = within(kv, "dt_s", l->dt_s, 1e-7, 1e-4, " s")) < 0) ||
        (rc = within(kv, "sample_dt_s", l->sample_dt_s, 1e-5, 1e-2, " s")) < 0 ||
        (rc = within(kv, "history_dt_s", l->history_dt_s, 1e-5, 1.0, " s")) < 0)
        return rc;
    if (!(l->t_end_s <= JOB_MAX_DURATION_S))
        return error_input(kv->path, key_line(kv, kvfile_find(kv, "tail_s") ? "tail_s" : "duration_s"),
                           "a run of %g s is over the limit of %g s", l->t_end_s, JOB_MAX_DURATION_S);
    if ((rc = count_within(kv, "sample_dt_s", l->t_end_s, l->sample_dt_s, 2e7, "samples")) < 0 ||
        (zhai && (rc = count_within(kv, "dt_s", l->t_end_s, l->dt_s, 1e8, "Zhai steps")) < 0) ||
        (l->history && (rc = count_within(kv, "history_dt_s", l->t_end_s, l->history_dt_s, 2e6,
                                          "history rows")) < 0))
        return rc;
    return RQ_OK;
}

int solver_check_keys(struct job *job)
{
    int rc = !strcmp(job->model, "2d")   ? solver_read_keys_2d(job)
             : !strcmp(job->model, "3d") ? solver_read_keys_3d(job)
                                         : testjob_read_keys(job);
    return rc < 0 ? rc : kvfile_check_unused(&job->keys);
}

int solver_check_limits(struct job *job, double motion_s)
{
    struct solver_limits lim;
    int rc = !strcmp(job->model, "2d")   ? solver_limits_2d(job, motion_s, &lim)
             : !strcmp(job->model, "3d") ? solver_limits_3d(job, motion_s, &lim)
                                         : 1;   /* model=test: no limits */
    return rc == RQ_OK ? solver_keys_limits(&job->keys, &lim) : rc > 0 ? RQ_OK : rc;
}

int solver_check_params(struct job *job)
{
    return !strcmp(job->model, "2d")   ? solver_check_params_2d(job)
           : !strcmp(job->model, "3d") ? solver_check_params_3d(job)
                                       : RQ_OK;
}

/* How a job's motion named by its key 'key' is read: cut to the job's window (a
 * manifest's cut when the job has no duration_s), a bad spec named at the key's line. */
static struct record_options motion_options(const struct job *job, const char *key)
{
    const struct kv_entry *e = kvfile_find(&job->keys, key);
    return (struct record_options){.trim_s = job->duration_s, .use_cut = 1, .spec_file = job->keys.path,
                                   .spec_line = e ? e->line : 0};
}

int solver_check_motion(struct job *job, double *motion_s)
{
    struct record rec = {0}, vrec = {0};
    struct record_options ropt = motion_options(job, "record");
    const struct record *src;
    double factor;
    *motion_s = NAN;
    if (strcmp(job->model, "2d") && strcmp(job->model, "3d"))
        return RQ_OK;   /* model=test reads no motion */
    int rc = job->record ? record_load(&rec, job->record, &ropt) : RQ_OK;
    if (rc == RQ_OK && job->record) {
        *motion_s = record_duration_s(&rec);
        rc = solver_keys_vertical(job, &rec, &vrec, &src, &factor);
    }
    record_release(&vrec);
    record_release(&rec);
    return rc;
}

double solver_keys_max_step(const struct record *ground)
{
    return ground && ground->npts ? fmin(ground->dt_s, 0.01) : 0.01;
}

int solver_keys_motion(struct job *job, struct record *rec, struct peaks *out)
{
    struct record_options ropt = motion_options(job, "record");
    int rc = record_load(rec, job->record, &ropt);
    if (rc < 0)
        return rc;
    /* a job's duration_s on a manifest whose cut starts later runs from that start */
    const char *from = !isnan(job->duration_s) ? (rec->cut_start_s > 0 ? "start_s+duration_s" : "duration_s")
                       : isfinite(rec->cut_s)  ? "manifest"
                                               : "record";
    snprintf(out->window, sizeof out->window, "%s", from);
    out->motion_s = record_duration_s(rec);
    if (!isnan(job->pga_g) && (rc = record_scale_to_pga(rec, job->pga_g * RQ_G_M_S2)) < 0)
        return rc;
    if (isnan(out->pga_g)) {
        out->pga_g = record_pga(rec, NULL, NULL) / RQ_G_M_S2;
        out->pga_gal = out->pga_g * 100.0 * RQ_G_M_S2;
    }
    struct intensity im;
    if ((rc = intensity_compute(rec, &im)) < 0)
        return rc;
    out->pgv_cm_s = 100.0 * im.pgv_m_s;
    out->pgd_cm = 100.0 * im.pgd_m;
    out->arias_m_s = im.arias_m_s;
    out->cav_m_s = im.cav_m_s;
    out->si_cm = 100.0 * im.si_m;
    return RQ_OK;
}

int solver_keys_vertical(struct job *job, const struct record *rec, struct record *vrec,
                         const struct record **src, double *factor)
{
    const char *spec = NULL;
    double ratio = NAN;
    *src = NULL;
    *factor = 0;
    int rc = kvfile_get_string(&job->keys, "vertical", &spec, 0);
    if (rc >= 0)
        rc = kvfile_get_double(&job->keys, "vertical_ratio", &ratio, 0);
    if (rc < 0)
        return rc;
    if (spec && !strcmp(spec, "none"))
        spec = NULL;    /* a campaign axis "none, RECORD": with and without */
    if (spec && !isnan(ratio))
        return error_input(job->keys.path, kvfile_find(&job->keys, "vertical_ratio")->line,
                           "give vertical or vertical_ratio, not both");
    if (!isnan(ratio) && !(ratio >= 0 && ratio <= 2))
        return error_input(job->keys.path, kvfile_find(&job->keys, "vertical_ratio")->line,
                           "vertical_ratio = %g: expected 0 ... 2", ratio);
    if (!rec)
        return RQ_OK;   /* the keys' check alone (before any work) */
    if (!isnan(ratio)) {
        *src = ratio > 0 ? rec : NULL;
        *factor = ratio;
        return RQ_OK;
    }
    if (!spec)
        return RQ_OK;
    /* the horizontal's own scale: its scaled peak over its peak as recorded */
    struct record raw = {0};
    struct record_options ropt = motion_options(job, "record"), vopt = motion_options(job, "vertical");
    rc = record_load(&raw, job->record, &ropt);
    double peak = rc < 0 ? 0 : record_pga(&raw, NULL, NULL);
    record_release(&raw);
    if (rc == RQ_OK)
        rc = record_load(vrec, spec, &vopt);
    if (rc < 0)
        return rc;
    *src = vrec;
    *factor = peak > 0 ? record_pga(rec, NULL, NULL) / peak : 1.0;
    return RQ_OK;
}
