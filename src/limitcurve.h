/* limitcurve.h — running-safety limit curves: the amplitude of a sinusoidal ground
 * motion at which a derailment index first reaches its limit, against the motion's
 * period (the railway field's limit diagram of sinusoidal shaking: rocking-governed at
 * long periods, lateral-force-governed near the car body's sway modes; Miyamoto et al.,
 * RTRI, 1997-2004).
 *
 * Input: the State C threshold table (threshold.h) of a campaign whose records include
 * sine:CYCLES:FREQ_HZ[:DT_S] motions; each such record is one frequency, its PGA ladder
 * (and 'reduce --refine', which bisects it) the amplitude search. Every record row of
 * the table on a sine becomes one point: frequency f (Hz), period 1/f (s), the amplitude
 * A at the crossing (gal, g) and the displacement amplitude A / (2 pi f)^2 (mm) of the
 * steady sinusoid a = A sin(2 pi f t) (the n-cycle motion from rest also drifts: its
 * velocity starts at zero, so this is the amplitude of the oscillation, not the peak
 * ground displacement). Points are ordered by parameter set (model, params, options),
 * basis, limit and frequency. A crossing at the lowest level bounds the amplitude from
 * above; one not reached gives no amplitude (the CSV row says so, the figure leaves it
 * out). The points borrow the table's strings: release the curve first. */
#ifndef RQ_LIMITCURVE_H
#define RQ_LIMITCURVE_H

#include "threshold.h"

#include <stddef.h>
#include <stdio.h>

struct limitcurve_point {
    const char *model, *params, *options;   /* borrowed from the threshold table */
    double speed_kmh;                       /* its State C curves' speed: a set of its own */
    const char *record;
    enum threshold_index index;
    double limit;
    double cycles, freq_hz, period_s;
    double amplitude_gal, amplitude_g, displacement_mm;  /* NaN unless reached / at lowest */
    struct threshold_crossing c;
};

struct limitcurve {
    struct limitcurve_point *pts;
    size_t count, alloc;
    size_t sets;            /* parameter sets (model, params, options, speed) with points */
};

/* "sine:CYCLES:FREQ_HZ[:DT_S]": 0 and the cycles and frequency, or 1 when the record
 * key is not such a sine (informative, no message). */
int limitcurve_parse_sine(const char *record, double *cycles, double *freq_hz);
/* The points of t's record rows on sine motions (none: lc->count = 0). */
int limitcurve_compute(struct limitcurve *lc, const struct threshold_table *t);
/* limitcurve.csv: one row per point. */
void limitcurve_write_csv(const struct limitcurve *lc, FILE *fp);
/* The limits of the limit-curve table: lim's Q/P-type headline basis, dP/P and lift,
 * with lim's limits (the warning Q/P 0.20 added by threshold_compute). */
void limitcurve_limits(const struct threshold_limits *lim, struct threshold_limits *out);
/* Same parameter set: same model, params, options. */
int limitcurve_same_set(const struct limitcurve_point *a, const struct limitcurve_point *b);
/* Same curve: same set, basis and limit. */
int limitcurve_same_curve(const struct limitcurve_point *a, const struct limitcurve_point *b);
void limitcurve_release(struct limitcurve *lc);

#endif
