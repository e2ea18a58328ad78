/* job.h — one job: its keys (a kvfile), the common keys typed, and its ID.
 *
 * A job is a small "key = value" file (or key=value words on the command line).
 * Common keys are parsed here; model-specific keys are read by the model from
 * job->keys with the kvfile getters, and solve checks at the end that every key was
 * read (a misspelt key is an error, never silently ignored).
 * The ID hashes (64-bit FNV-1a) the solver version, the sorted key = value lines
 * (identity keys only: not 'out' or 'history'), and the content of the parameter file
 * named by 'params'; a changed key or parameter is a new job. It is written as the
 * letter 'j' and the hash's top 60 bits in 15 lowercase hex digits ("j3fa0c2..."):
 * 16 characters that a spreadsheet never reads as a number (an all-digit hex ID such
 * as 0000000000001e05 became 100000). The ID names the job's files in the queue,
 * the logs and the results. */
#ifndef RQ_JOB_H
#define RQ_JOB_H

#include "kvfile.h"

struct job {
    struct kvfile keys;
    const char *model;       /* "2d", "3d", "test" */
    const char *state;       /* "A", "B", "C" */
    const char *record;      /* manifest path, data file, or sine:CYCLES:FREQ_HZ ... */
    const char *params;      /* parameter file, NULL for the model's default */
    double pga_g;            /* target |peak| ground acceleration, in g (NaN: unscaled) */
    double speed_kmh;
    double duration_s;       /* NaN: the record's length */
    long seed;
    char id[17];
};

/* Read a job file (path may be NULL) and then apply key=value words. */
int job_load(struct job *job, const char *path, int nwords, char **words);
/* The same from keys already read (a campaign's grid point): the job takes them over
 * (*keys is left empty) and checks and types its common keys as job_load does. */
int job_from_keys(struct job *job, struct kvfile *keys);
/* Hash as described above into job->id. */
int job_compute_id(struct job *job);
/* The job keys that are neither the grid's nor outputs (solver options such as
 * bump_stop, track), as sorted "key=value" words in out ("" when none); too many or too
 * long: RQ_ERR_INPUT naming path (NULL: quiet). */
int job_options(const struct kvfile *kv, const char *path, char *out, size_t size);
/* What a job is, for people: "elcentro-1940-ns crh-2d C 0.05 g", from its keys: the
 * record's and the parameter file's names without directory and extension (the model
 * when there is no params), the state, the PGA as given (g or gal), the speed and seed
 * when set ("300 km/h", "seed 3"), then its solver options (job_options: "track=fe").
 * Always a string (empty keys: "?"). */
void job_label(const struct kvfile *kv, char *buf, size_t size);
/* The same from a job file; "" when it cannot be read. */
void job_label_file(const char *path, char *buf, size_t size);
/* 1 when s[0..len) is a job ID as job_compute_id writes it, else 0. */
int job_id_valid(const char *s, size_t len);

#define JOB_ID_LEN 16           /* characters of an ID: 'j' and 15 hex digits */
/* The ID of the job whose keys are kv (its 'params' key names the parameter file). */
int job_id_of_keys(const struct kvfile *kv, char *id);
/* The ID of the curve a job lies on: job_id_of_keys without pga_g and pga_gal. Every level
 * of one record, vehicle and run has it (the grid's, the ladder's and reduce --refine's
 * alike); a job whose other keys or input files changed has another. */
int job_curve_id_of_keys(const struct kvfile *kv, char *id);
void job_release(struct job *job);

/* The longest run a job may ask for (chosen: an hour, over ten times the longest
 * earthquake record; a longer duration_s is an input error). */
#define JOB_MAX_DURATION_S 3600.0

/* 1 g in m/s^2 (standard gravity, the value used by the records' sources). */
#define RQ_G_M_S2 9.80665

#endif
