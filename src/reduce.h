/* reduce.h — the job results of a campaign, collected into one table.
 *
 * Input: results/NAME/jobs/ID.csv, each a header and exactly one peaks row (peaks.h),
 * as 'solve --out FILE --reproducible' writes them. A file that does not parse, lacks a
 * required column, holds no row or more than one, or whose job_id is not its file name
 * is refused with FILE:LINE (RQ_ERR_INPUT) and nothing is collected.
 * The job files jobs/NAME/queue/STATE/ID.job, when found, add the keys the peaks row
 * does not carry (params, seed): two parameter sets (the test rig and the CRH design,
 * PAPER.md "Two configurations") are two curves, never one. A result whose job file
 * is in stale/ (re-planned out of the campaign, 'plan --prune') is left out.
 * Output: peaks.csv, one row per job sorted by record, state, speed, PGA (then model,
 * params, seed, job_id so that the order is total), the peaks columns then params, seed.
 * The set owns its rows; reduce_release frees them. */
#ifndef RQ_REDUCE_H
#define RQ_REDUCE_H

#include "peaks.h"

#include <stddef.h>
#include <stdio.h>

struct reduce_row {
    struct peaks p;         /* pga_gal and pga_g both filled (one from the other) */
    char params[256];       /* the job's params key; "" when unknown or default */
    char seed[32];          /* the job's seed key; "" when unknown */
    /* The job's other keys (solver options such as bump_stop, integrator), sorted
     * "key=value" words: campaigns with several values of an option are several
     * vehicles or solvers, never one curve. "" when none or unknown. */
    char options[256];
    /* 1 when params, seed and options are known: from its job file in the queue, or from
     * the result file's own columns (written since 0.5); 0 for an older result file
     * reduced without its queue (an archived results directory) */
    int identity_known;
    int inputs_changed;     /* 1: its job file's inputs now give another ID (edited since) */
};

struct reduce_set {
    struct reduce_row *rows;
    size_t count, alloc;
    size_t with_job_file;   /* rows whose job file was found */
    size_t stale;           /* results skipped: their job is in stale/ */
    size_t old_ids;         /* results skipped: named by an all-hex ID (before 'j' IDs) */
    size_t replaced;        /* results skipped: a queued job of another ID has their grid
                             * point (a replan after their manifest or params changed) */
    size_t queue_failed;    /* jobs in the queue's failed/: levels missing from curves */
    size_t queue_unfinished;/* jobs in pending/ or running/ */
    size_t queued_a, queued_b;  /* State A and B jobs among those two (superposition.h) */
    size_t inputs_changed;      /* results whose params file or manifest changed since their plan */
    /* The State C jobs among those, from their job files (keys, no peaks: pga_gal, model,
     * record, params, options): levels missing from their curves (threshold.h). */
    struct reduce_row *missing;
    size_t n_missing, missing_alloc;
};

/* Collect every *.csv in jobs_dir (names beginning with '.' are skipped: temporaries).
 * queue_dir (jobs/NAME/queue, may be NULL or absent) is searched for ID.job files. */
int reduce_collect(struct reduce_set *s, const char *jobs_dir, const char *queue_dir);
/* Add one row (copied); used by reduce_collect and by tests. */
int reduce_add(struct reduce_set *s, const struct reduce_row *row);
/* Sort by record, state, speed, PGA, model, params, seed, job_id. */
void reduce_sort(struct reduce_set *s);
/* After reduce_sort: bad input (naming jobs_dir and both IDs) when two results are one
 * job planned twice (same record, state, speed, PGA, duration, model, params, options
 * and seed, two IDs): the inputs changed between the plans, and the two would be mixed
 * in one curve. */
int reduce_check_unique(const struct reduce_set *s, const char *jobs_dir);
int reduce_row_cmp(const struct reduce_row *a, const struct reduce_row *b);
/* Same curve: same record, model, params and options. */
int reduce_same_curve(const struct reduce_row *a, const struct reduce_row *b);
/* Same set (a vehicle and solver): same model, params and options; < 0, 0, > 0. */
int reduce_set_cmp(const struct reduce_row *a, const struct reduce_row *b);
/* peaks.csv: the header and the rows in the set's order: job_id, model, state, record,
 * params, seed, then the other peaks columns in the result files' order. */
void reduce_write_peaks(const struct reduce_set *s, FILE *fp);
/* Significant digits of peaks.csv's numbers: above the solver's accuracy (relative
 * tolerances 1e-6 ... 1e-8), readable in a spreadsheet. */
#define REDUCE_PEAKS_DIGITS 7
void reduce_release(struct reduce_set *s);

/* What a record's manifest says, when the record key names one: KEY.rec as given, else
 * on the records search path of record.h ($RAILQUAKE_RECORDS, else records/ then
 * ../shared/records), as KEY and as its base name. */
struct reduce_record_info {
    int manifest;                   /* 1 when a manifest was found and read */
    char label[128];                /* manifest 'name', else the key's base name */
    char earthquake[128], station[128], component[64], paper_slot[128];
    char match[32];                 /* exact | close | substitute | other-component | "" */
    double paper_pga_gal;           /* NaN when absent */
    double cut_s;                   /* the manifest's duration_s (its cut); NaN when none */
};
void reduce_record_info(const char *key, struct reduce_record_info *info);
/* 1 when the record key is an embedded synthetic motion (sine:..., stochastic:...),
 * not a recorded earthquake. */
int reduce_record_synthetic(const char *key);
/* 1 when every State C row of s is a synthetic motion (the demo): its thresholds are
 * the model's response to them, not to be set beside thresholds in use. */
int reduce_all_synthetic(const struct reduce_set *s);

/* Standard gravity in gal (cm/s^2) per g: 100 * RQ_G_M_S2. */
#define REDUCE_GAL_PER_G 980.665

#endif
