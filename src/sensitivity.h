/* sensitivity.h — sensitivity.csv: how much each varied parameter moves the threshold
 * (one at a time about the base: the tornado).
 *
 * Input: the campaign's jobs/NAME/variations.csv (variation.h: which derived parameter
 * file holds which value) and the State C threshold table (threshold.h), computed on the
 * bases of sensitivity_limits: the headline Q/P basis and the other Q/P-type bases at
 * Q/P 0.20, and dP/P at the highest dP/P limit in use, so that every basis is a row.
 * For each base file, each variation of mode oat and each threshold row of the base
 * (the governing row, record "", and every record), the same row of the low and of the
 * high derived file: the threshold (gal) at low, base and high, its statuses, and the
 * swing |high - low| (NaN when a side has no crossing). A side whose value is the base's
 * own is the base's row. Rows are ordered by set (model, base, options), record
 * (governing first), basis, limit, then by falling swing. Factorial and lhs samples are
 * sets of their own in thresholds.csv (variations.csv names their values); they give no
 * row here. Steps (vary_mode = steps, cumulative) go to steps.csv: per base, step 0
 * (the base) and each step k (the first k parameters at HIGH), every threshold row. The rows borrow the threshold table's strings: release the sensitivity
 * first. */
#ifndef RQ_SENSITIVITY_H
#define RQ_SENSITIVITY_H

#include "threshold.h"
#include "variation.h"

#include <stddef.h>
#include <stdio.h>

struct sensitivity_side {
    const struct threshold_row *row;    /* NULL: no such row (not run) */
    double gal;                         /* NaN unless reached / at lowest */
};

struct sensitivity_row {
    const struct variation_row *low, *high;    /* in the sensitivity's table */
    const struct threshold_row *base;          /* the base file's row */
    struct sensitivity_side lo, mid, hi;
    double swing_gal;
};

/* One step of a cumulative path: its threshold row for one base row. */
struct sensitivity_step {
    const struct variation_row *added;  /* the parameter this step adds; NULL: step 0 */
    long step;
    const struct threshold_row *base;   /* the base file's row */
    struct sensitivity_side at;         /* the step's row */
};

struct sensitivity {
    struct variation_row *vars;
    size_t nvars;
    struct sensitivity_row *rows;
    size_t count, alloc;
    struct sensitivity_step *steps;
    size_t nsteps, steps_alloc;
    size_t samples;         /* factorial / lhs derived files (no row) */
};

/* The bases and limits of the sensitivity's threshold table. */
void sensitivity_limits(const struct threshold_limits *lim, struct threshold_limits *out);
/* variations: jobs/NAME/variations.csv (absent: s->count = 0, RQ_OK). */
int sensitivity_compute(struct sensitivity *s, const char *variations,
                        const struct threshold_table *t);
void sensitivity_write_csv(const struct sensitivity *s, FILE *fp);
/* steps.csv: model, base, options, record, index, limit, step, parameter, value,
 * base_value, threshold_gal, status, change_gal (against the step before). */
void sensitivity_write_steps_csv(const struct sensitivity *s, FILE *fp);
void sensitivity_release(struct sensitivity *s);

#endif
