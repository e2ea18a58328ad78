/* solver.h — entry points of the models, called by 'solve' once per job.
 *
 * Each reads its own keys from job->keys (kvfile getters mark them used), runs, and
 * fills out (peaks_init'ed by the caller, identity columns already set). history_path,
 * when not NULL, receives the time history CSV (written atomically). Returns a status
 * (error.h): RQ_ERR_INPUT for bad keys/parameters/records, RQ_ERR_RUN when the run
 * fails (diverged, interrupted). Physics callbacks inside do no I/O. */
#ifndef RQ_SOLVER_H
#define RQ_SOLVER_H

#include "job.h"
#include "peaks.h"
#include "record.h"

int solver_run_2d(struct job *job, const char *history_path, struct peaks *out);
int solver_run_3d(struct job *job, const char *history_path, struct peaks *out);
/* Shared by the solvers (solver_keys.c): an optional on|off key, an optional key that
 * must be > 0 (missing: *out unchanged), and the job's ground motion: record loaded,
 * scaled to pga_g, its PGA and intensity measures into out. */
int solver_keys_switch(struct kvfile *kv, const char *key, int *out);
int solver_keys_positive(struct kvfile *kv, const char *key, double *out);
/* A word of a closed set names[n] (a choice of the params file the job overrides):
 * *out left as it is when the key is absent, else one of names, else an input error at
 * the key's line (the job file's, the campaign's at plan, or the command line). */
int solver_keys_choice(struct kvfile *kv, const char *key, const char *const *names, int n, const char **out);
/* The 'sampling' key's choices: knots (the default: the samples within a CVODE step
 * interpolated between exact observations, sample_knots.h) | exact (every sample observed) */
extern const char *const solver_sampling_names[2];
/* The job's 'sampling' into *out (left as it is when not given); bad input at its line
 * with integrator zhai, whose samples fall on its own steps (the key would change the
 * job's ID and nothing else). */
int solver_keys_sampling(struct kvfile *kv, const char *integrator, const char **out);
/* The job's choices of the wheel-rail pair (contact.h's contact_pair_choice): the
 * profiles' files (cone, or a file found as the model of params file params_path will
 * look for it: profile.h's profile_path), and tread, relative_roll and valley_law
 * checked as solver_keys_choice. */
struct contact_pair_choice;
int solver_keys_pair(struct kvfile *kv, const char *params_path, struct contact_pair_choice *pair);
/* The optional max_order key (CVODE's BDF order limit): 1 ... 5, else bad input naming
 * FILE:LINE; *out is left as it is when the key is absent. */
int solver_keys_max_order(struct kvfile *kv, long *out);
int solver_keys_motion(struct job *job, struct record *rec, struct peaks *out);
/* The optional vertical component of a job, with its horizontal rec already loaded and
 * scaled: 'vertical = RECORD' ('none': no vertical; a manifest or file, cut as the
 * horizontal one and scaled
 * by the horizontal's own factor, so the recorded V/H ratio is kept) into *vrec, *src =
 * vrec and *factor the scale; or 'vertical_ratio = R' (0 ... 2; 2/3 is the usual ratio
 * of vertical to horizontal peak ground acceleration when a record has no vertical
 * component, e.g. Eurocode 8's 0.9 of type 1 rounded to the older 2/3 rule): *src = rec,
 * *factor = R. Neither: *src = NULL. Both, or R out of range: bad input. rec = NULL:
 * only check the keys. */
int solver_keys_vertical(struct job *job, const struct record *rec, struct record *vrec,
                         const struct record **src, double *factor);
/* The bounds of a run, checked before it starts (chosen; each value outside is an input
 * error naming the key's FILE:LINE): rtol in [1e-12, 1e-2], atol in [1e-14, 1e-3] m;
 * Zhai's dt_s in [1e-7, 1e-4] s (its stability limit on these models is about 1e-4 s:
 * beyond, it diverges or "derails" by kilometres); sample_dt_s in [1e-5, 1e-2] s (the
 * 0.05 s duration rule keeps at least five samples); history_dt_s in [1e-5, 1] s; and
 * over the run of t_end_s (at most JOB_MAX_DURATION_S): at most 2e7 index samples,
 * 1e8 Zhai steps and 2e6 history rows, so no job runs for hours or fills the disk. */
struct solver_limits {
    const char *integrator;
    double rtol, atol, dt_s, sample_dt_s, history_dt_s, t_end_s;
    int history;            /* 1: --history rows are written */
};
int solver_keys_limits(const struct kvfile *kv, const struct solver_limits *l);
/* CVODE's largest step: the record's dt (a step never jumps over the motion, which a
 * first step sized from a long t_end did: the run ended at rest, status ok), and at
 * most 0.01 s without a record. */
double solver_keys_max_step(const struct record *ground);
/* model=test: deterministic fake jobs for the spooler's tests (testjob.c). */
int testjob_run(struct job *job, struct peaks *out);
/* Every job key of the job's model read and checked, and none left unknown (misspelt),
 * without running anything: solve calls it before the run and plan for every grid
 * point, so a bad key is an input error at once, naming its FILE:LINE (the campaign's
 * line for a planned job). The models' own readers: */
int solver_check_keys(struct job *job);
/* The job's params files read and its model built as the run would build it (every value
 * checked, the profile files loaded, no key of the file unused; in 3D also the
 * irregularity spectrum of States A and B), nothing run: a bad value is bad input at the
 * params file's FILE:LINE. plan calls it once per model a campaign's grid builds, so a
 * bad file fails plan instead of every job at run time. */
int solver_check_params(struct job *job);
int solver_check_params_2d(struct job *job);
/* The job's ground motion read as the run reads it (the horizontal record, cut to its
 * window, and a vertical record when the job gives one), nothing run: a data file that
 * is missing or has a bad line is bad input at its FILE:LINE. plan calls it once per
 * motion a campaign's grid reads (cmd_plan.c). *motion_s: the window's seconds of motion
 * (NAN without a record). */
int solver_check_motion(struct job *job, double *motion_s);
/* The job's run within the limits of solver_keys_limits (tolerances, sample, history and
 * Zhai steps, the run's length from its duration_s, else the motion's motion_s (NAN for
 * none: solver_check_motion's) and tail_s, else a State B run's track), nothing run: plan
 * calls it for every grid point, so a job the run would refuse is refused at the
 * campaign's line. */
int solver_check_limits(struct job *job, double motion_s);
/* The models' own: the job's keys read and its run's limits into *lim. */
int solver_limits_2d(struct job *job, double motion_s, struct solver_limits *lim);
int solver_limits_3d(struct job *job, double motion_s, struct solver_limits *lim);
int solver_check_params_3d(struct job *job);
int solver_read_keys_2d(struct job *job);
int solver_read_keys_3d(struct job *job);
int testjob_read_keys(struct job *job);

#endif
