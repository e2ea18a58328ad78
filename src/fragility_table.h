/* fragility_table.h — multiple-stripe fragility curves of a campaign: fragility.csv.
 *
 * Groups: (model, params, state, speed) over the rows that have a PGA (States A and C).
 * A motion is a curve of the group: one (record, seed), run at a ladder of PGA levels.
 * For each index and limit (threshold.h) a motion's outcome at a level x is whether its
 * first crossing lies at or below x: the threshold is the LOWEST PGA reaching the
 * limit, so a motion that reached it at a lower level counts as reaching at x too
 * (also where the adaptive ladder stopped running it), and a motion that dips back
 * below the limit above its first crossing still counts as reaching.
 * Stripes: the PGA levels at which at least two of the group's motions were run (the
 * grid and the ladder, whose levels are common to the motions it extends; the extra
 * levels of 'reduce --refine' belong to one motion each and are not stripes). At stripe j, n_j motions have a known outcome and z_j reached;
 * fragility.h fits the lognormal to these counts (Baker 2015). Only complete stripes
 * enter, those where every motion's outcome is known: a motion that has not reached
 * the limit at its last level (the ladder stops at its own limit, e.g. Q/P 0.20, so a
 * higher limit is often not reached there) has no outcome above it, and dropping it
 * there would leave only the motions that reached, a biased fraction.
 * In PGV and Housner SI every motion has its own IM at a PGA level (both scale with
 * the PGA: IM = level x IM/PGA of the motion), so each (motion, stripe) is one
 * Bernoulli trial of the same fit.
 * Band: a bootstrap over motions (resampled with replacement, 'bootstrap' times, rng.h
 * seeded with 'seed', so the same campaign gives the same band) refits the stripes (in
 * PGV and SI each drawn motion's trials, so its outcomes at the levels stay one draw);
 * the band is the 2.5 and 97.5 percentiles of theta, beta and the IM at 'probability'
 * over every resample, one without a fit at what its stripes say (fragility.h,
 * fragility_limits: above every level when none of its motions reach, so a band those
 * reach is open there: infinite, an empty cell). With no resamples ('bootstrap' 0) PGV
 * and SI take the asymptotic band (+-1.96 standard errors of ln theta and beta, delta
 * method for the IM at the probability), which counts each (motion, stripe) as an
 * independent trial; PGA takes none.
 * Beside the fit: the minimum over the motions of the interpolated first crossing,
 * the value the paper's method gives. */
#ifndef RQ_FRAGILITY_TABLE_H
#define RQ_FRAGILITY_TABLE_H

#include "fragility.h"
#include "reduce.h"
#include "threshold.h"

#include <stdint.h>
#include <stdio.h>

#define FRAGILITY_DEFAULT_PROBABILITY 0.05
#define FRAGILITY_DEFAULT_BOOTSTRAP 1000
#define FRAGILITY_DEFAULT_SEED 20150101u

enum fragility_im { FRAGILITY_PGA, FRAGILITY_PGV, FRAGILITY_SI, FRAGILITY_NIM };
extern const char *const fragility_im_name[FRAGILITY_NIM];  /* "pga_gal", "pgv_cm_s", "si_cm" */

struct fragility_options {
    double probability;     /* for im_at_p (0 < p < 1) */
    int bootstrap;          /* resamples; 0: no bootstrap band */
    uint64_t seed;
};

struct fragility_stripe {
    double pga_gal, n, z;
};

struct fragility_row {
    const char *model, *params, *state;   /* borrowed from the reduce_set */
    const char *options;
    double speed_kmh;
    enum threshold_index index;
    double limit;
    enum fragility_im im;
    size_t motions, stripes;
    double trials;                  /* sum of n over the stripes */
    struct fragility_fit fit;       /* theta in the IM's unit */
    double theta_lo, theta_hi, beta_lo, beta_hi;
    double im_at_p, im_at_p_lo, im_at_p_hi;
    int boot_total;                 /* PGA: resamples drawn */
    int boot_kind[FRAGILITY_LIMIT_KINDS];   /* of them, what each said (fragility_limits) */
    double min_over_motions;        /* lowest first crossing (IM unit); NaN if none */
    int min_at_lowest;              /* ... over the limit at its lowest level: at most that */
    size_t reached;                 /* motions that reach the limit */
    struct fragility_stripe *stripe;/* PGA rows: the stripe counts (owned) */
};

struct fragility_table {
    struct fragility_row *rows;
    size_t count, alloc;
    struct fragility_options opt;
};

void fragility_options_default(struct fragility_options *o);
int fragility_table_compute(struct fragility_table *t, const struct reduce_set *s,
                            const struct threshold_limits *lim, const struct fragility_options *o);
/* The band column of a PGA row: "bootstrap N", then, when not every resample was fitted,
 * how many said what: "bootstrap 1000: 690 fitted, 310 none reaching". */
void fragility_band_text(const struct fragility_row *r, char *buf, size_t size);
void fragility_table_write_csv(const struct fragility_table *t, FILE *fp);
void fragility_table_release(struct fragility_table *t);

#endif
