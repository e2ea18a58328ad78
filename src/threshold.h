/* threshold.h — the PGA at which a derailment index of State C first reaches a limit.
 *
 * Method (PAPER.md step 5, Fig. 34): each record is scaled to a ladder of PGA levels and
 * run stationary (State C); max Q/P and max dP/P (max_unloading) against PGA form one
 * curve per record. The threshold for a limit L is the first PGA, walking up the levels,
 * at which the curve reaches L, interpolated linearly between the last level below L and
 * the first at or above it. The same crossing expressed in the scaled record's PGV and
 * Housner SI interpolates pgv_cm_s and si_cm between the same two levels (both scale
 * with the PGA, so the interpolation is exact for one record).
 *   reached            crossing between two levels
 *   at lowest level    the lowest level already reaches L: the threshold is at most it
 *   not reached        no level reaches L (up to max_level_gal)
 *   incomplete         no level reaches L up to max_level_gal, and levels of the curve
 *                      above it failed or are not done (reduce_set's missing): the curve
 *                      may cross there, so it is not "not reached"
 *   no data            no level has a value
 * Per parameter set (model, params) the governing row is the minimum over records: the
 * warning threshold for that limit. The paper's design limit Q/P = 0.20 (half the 0.4
 * margin between 0.8 and the UIC 1.2) is always computed; its governing row is flagged
 * as the warning threshold.
 * A run whose status is "derailed" reaches every limit, whatever its peaks (the crossing
 * is then put at the level below it, the conservative end of the bracket).
 * A curve is (record, model, params); levels with the same PGA keep the larger value
 * (the conservative one). The table borrows the strings of the reduce_set it was built
 * from: release the table first. */
#ifndef RQ_THRESHOLD_H
#define RQ_THRESHOLD_H

#include "reduce.h"

#include <stddef.h>
#include <stdio.h>

#define THRESHOLD_WARNING_QP 0.20   /* PAPER.md step 5 */
#define THRESHOLD_MAX_LIMITS 32

enum threshold_status {
    THRESHOLD_REACHED,
    THRESHOLD_AT_LOWEST,
    THRESHOLD_NOT_REACHED,
    THRESHOLD_NO_DATA,
    THRESHOLD_INCOMPLETE,
};
/* not reached or incomplete: no crossing up to max_level_gal */
int threshold_unreached(enum threshold_status st);

/* The threshold bases: the index a threshold is read from (peaks.h columns).
 *   max_qp         Q/P per wheel, raw peak (the paper's)
 *   max_unloading  dP/P = (Pbar - P) / Pbar
 *   max_qp_005     Q/P held for 0.05 s (the duration rule)
 *   max_qp_2m      Q/P as a 2 m running mean (a running train; empty at rest)
 *   max_hp         wheelset lateral force over the wheel load |Q_0 - Q_1| / Pbar
 *   max_lift_mm    wheel lift (mm)
 * The Q/P-type bases (max_qp, max_qp_005, max_qp_2m, max_hp) take the Q/P limits;
 * lift takes the lift limits (mm). */
enum threshold_index { THRESHOLD_QP, THRESHOLD_UNLOADING, THRESHOLD_QP_005, THRESHOLD_QP_2M,
                       THRESHOLD_HP, THRESHOLD_LIFT, THRESHOLD_NINDEX };

/* One PGA level of a curve. */
struct threshold_point {
    double pga_gal, value, pgv_cm_s, si_cm;
    double stop_impacts;    /* bump-stop impacts of the run (NaN: not known) */
};

struct threshold_crossing {
    enum threshold_status status;
    double pga_gal, pga_g, pgv_cm_s, si_cm;   /* NaN unless reached / at lowest */
    double lower_gal, upper_gal;              /* the bracketing levels (NaN if none) */
    double max_level_gal;                     /* highest level with a value */
    size_t levels;                            /* levels with a value */
    double stop_impacts;    /* of the first level reaching the limit: > 0 stop-governed */
    size_t missing_above;   /* incomplete: the levels above max_level_gal without a result */
};

/* pts sorted by pga_gal ascending; levels whose value is NaN are skipped. */
void threshold_cross(const struct threshold_point *pts, size_t n, double limit,
                     struct threshold_crossing *out);

struct threshold_limits {
    double qp[THRESHOLD_MAX_LIMITS];
    size_t nqp;
    double unloading[THRESHOLD_MAX_LIMITS];
    size_t nunloading;
    double lift_mm[THRESHOLD_MAX_LIMITS];
    size_t nlift;
    /* the bases threshold_compute tabulates, in this order; the first is the headline
     * basis (its Q/P 0.20 governing row is the warning threshold) */
    enum threshold_index ix[THRESHOLD_NINDEX];
    size_t nix;
    int no_headline;        /* 1: no warning threshold in this table */
};
/* Is ix a Q/P-type basis (Q/P limits, may be the headline)? */
int threshold_is_qp_basis(enum threshold_index ix);
/* The basis named name ("max_qp", ...): 0, or RQ_ERR_INPUT naming what; _quiet
 * without a message. */
int threshold_parse_basis(const char *name, const char *what, enum threshold_index *out);
int threshold_parse_basis_quiet(const char *name, enum threshold_index *out);

/* The value of index ix in a peaks row (NaN when the row lacks it). */
double threshold_index_value(const struct peaks *p, enum threshold_index ix);
/* The limits of index ix in lim, *n of them. */
const double *threshold_limits_of(const struct threshold_limits *lim, enum threshold_index ix,
                                  size_t *n);
/* lim with the warning limit Q/P THRESHOLD_WARNING_QP added when missing. */
void threshold_limits_with_warning(const struct threshold_limits *in, struct threshold_limits *out);

/* Defaults: Q/P 0.10 0.15 0.20 0.25 0.30; dP/P 0.3 0.4 0.5 0.6; lift 1 mm (chosen: a
 * wheel off the rail by more than the Hertz approach); bases max_qp, max_unloading. */
void threshold_limits_default(struct threshold_limits *lim);
/* "0.1,0.15,..." -> ascending, duplicates removed; each finite and > 0. what names
 * the option in messages. */
int threshold_parse_limits(const char *arg, const char *what, double *out, size_t *n);

struct threshold_row {
    int governing;                  /* 0: one record; 1: minimum over records */
    int warning;                    /* governing row of Q/P THRESHOLD_WARNING_QP */
    const char *record;             /* the record, or for governing the record that governs */
    const char *model, *params;
    const char *options;            /* the set's solver options (reduce.h) */
    double speed_kmh;               /* the curves' speed: 0 at rest (3D State C may run) */
    enum threshold_index index;
    double limit;
    struct threshold_crossing c;
    const char *pgv_record, *si_record;  /* governing: records giving the min PGV, SI */
    char note[320];
};

struct threshold_table {
    struct threshold_row *rows;
    size_t count, alloc;
    size_t curves;                  /* State C curves found */
    size_t unrun_curves;            /* ... and records of a set without any result (failed) */
};

/* Rows: per group (model, params, options and speed: threshold_same_set), the record
 * rows (record, index, limit ascending), then the governing rows. s need not be sorted. */
int threshold_compute(struct threshold_table *t, const struct reduce_set *s,
                      const struct threshold_limits *lim);
/* The State C rows of s that have a PGA, sorted by model, params, record and PGA, so
 * that each curve is a run of rows with reduce_same_curve. *out is malloc'ed (caller
 * frees; NULL when n = 0). */
int threshold_curve_rows(const struct reduce_set *s, const struct reduce_row ***out, size_t *n);
void threshold_write_csv(const struct threshold_table *t, FILE *fp);
/* 1 when two rows are of one group: model, params, options and speed. A State C curve at
 * 300 km/h is another train than at rest, never one curve with it (the largest value of
 * the two at each level crosses a limit where neither curve does). */
int threshold_same_set(const struct threshold_row *a, const struct threshold_row *b);
/* The rows alone (no header): a second table of other bases after the first. */
void threshold_write_csv_rows(const struct threshold_table *t, FILE *fp);
/* The bases lim does not tabulate, as limits for a second table (same limits). */
void threshold_other_bases(const struct threshold_limits *lim, struct threshold_limits *out);
const char *threshold_status_name(enum threshold_status st);
const char *threshold_index_name(enum threshold_index ix);
void threshold_release(struct threshold_table *t);

#endif
