/* superposition.h — the check A ≈ B + C (PAPER.md step 4, Table 6).
 *
 * State A: running at V on the irregular track under the earthquake; B: running at V,
 * irregularity only; C: stationary, earthquake only. For every State A job, its C is
 * the job of the same model, params, options (reduce.h: the track, ...), record and PGA
 * in State C (preferring speed 0), and its B the State B job of the same model, params,
 * options and speed (and seed, when both
 * job files give one), preferring one with the same record and PGA: B has no earthquake,
 * so any B at that speed will do. The pair compares the peaks:
 *   B + C = max_B + max_C,  abs_err = |A - (B + C)|,  rel_err = abs_err / |A|
 * for max Q/P and for max dP/P. The static Q/P of a coned tread (about 0.025 for 1:40)
 * is in every state's total, so B + C counts it twice; the paper's Table 6 compares the
 * totals, and so do we.
 * The Table 6 summary: per (model, params, options, record, PGA) with at least one pair, the
 * State C row (its speed, 0 km/h) and per speed the B and A rows, each the largest peak
 * over the pairs' runs (their irregularity seeds) and the least.
 * The per-speed summary: per set (model, params, options) and speed, over every record,
 * PGA and seed, the excess e = (B + C - A) / A of max Q/P (e > 0: the paper's sum lies
 * above the running train's peak), its median and range and the sets with A > B + C; and
 * how far one irregularity sample is from another: at each record and PGA with A run at
 * two or more seeds, the spread (max - min) / mean of A's max Q/P, its median and largest.
 * The pairs borrow the reduce_set's rows: release them first. */
#ifndef RQ_SUPERPOSITION_H
#define RQ_SUPERPOSITION_H

#include "reduce.h"

#include <stddef.h>
#include <stdio.h>

struct superposition_pair {
    const struct reduce_row *a, *b, *c;
    double qp_b_plus_c, qp_abs_err, qp_rel_err;
    double un_b_plus_c, un_abs_err, un_rel_err;
};

struct superposition_summary {
    const struct reduce_row *key;   /* record, model, params of the group */
    double pga_gal;
    char state;                     /* 'A', 'B', 'C' */
    double speed_kmh;
    double max_qp, max_unloading;   /* largest over the runs (NaN: none had a value) */
    double min_qp, min_unloading;   /* least over the runs: the seeds' spread (NaN: none) */
    size_t runs;
};

/* One set and speed of the per-speed summary (NaN: no value). */
struct superposition_speed {
    const struct reduce_row *key;   /* model, params, options of the set */
    double speed_kmh;
    size_t sets, a_above;           /* complete A, B, C sets; of them, A > B + C */
    double excess_median, excess_min, excess_max;    /* (B + C - A) / A of max Q/P */
    size_t seed_points;             /* record and PGA levels with A at 2 or more seeds */
    double spread_median, spread_max;                /* (max - min) / mean of A's max Q/P */
};

struct superposition {
    struct superposition_pair *pairs;
    size_t npairs;
    struct superposition_summary *summary;
    size_t nsummary;
    struct superposition_speed *speeds;
    size_t nspeeds;
    size_t count_a, count_b, count_c;
    char note[256];                 /* why the table is empty, or "" */
    int jobs_missing;               /* 1: because State A or B jobs failed or are not done */
};

int superposition_compute(struct superposition *sp, const struct reduce_set *s);
void superposition_write_csv(const struct superposition *sp, FILE *fp);
/* The Table 6 style summary (table6.csv). */
void superposition_write_summary_csv(const struct superposition *sp, FILE *fp);
void superposition_release(struct superposition *sp);

#endif
