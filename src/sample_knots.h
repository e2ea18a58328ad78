/* sample_knots.h — the index samples between exact observations, by interpolation in time.
 *
 * Why: a 2D job's samples (every 0.5 ms) cost more than its integration: each is a full
 * contact evaluation at a state no right-hand side saw (60 % of the instructions of a
 * 30 s run), while CVODE's steps are 1.5-3 ms long, so that three to six samples fall
 * in a step. Observed exactly at the step's end instead (a knot), the samples within
 * the step are read from the cubic through the last four knots (Lagrange, over their
 * own times): an error of order h^4 in the observation's fourth time derivative, below
 * BDF2's own h^3 in the state it comes from, where the observation is smooth.
 *
 * Where it is not — a contact opening or closing, a zone's point appearing, a bristle
 * starting to slide, a wheel leaving the table — the observation has a kink or a jump,
 * and a cubic across it would ring. The caller gives each knot a regime (its flags as one
 * word): a sample is interpolated only when the four knots around it share one regime,
 * otherwise the caller observes it exactly (sample_knots_interpolate returns 0).
 * What is measured of the difference to exact samples is in solver_2d.c. */
#ifndef RQ_SAMPLE_KNOTS_H
#define RQ_SAMPLE_KNOTS_H

#include <stdint.h>

#define SAMPLE_KNOTS 4                  /* a cubic */
/* The models' tolerances (sample_knots_init): Q and P SAMPLE_KNOTS_FORCE_TOL of the static
 * wheel load (so Q/P within about that: at 1e-5 the 3D model at 100 km/h, whose P carries
 * the irregularities' 50-100 Hz, failed the check in almost every step; at 3e-4 its max
 * Q/P was 5e-3 low on one Northridge job), the wheel's ds and lift SAMPLE_KNOTS_LENGTH_TOL_M;
 * the others follow them (no index reads them; the energy's check has a share of the
 * work as its margin). */
#define SAMPLE_KNOTS_FORCE_TOL 1e-4
#define SAMPLE_KNOTS_LENGTH_TOL_M 1e-7
#define SAMPLE_KNOTS_MAX_VALUES 64

struct sample_knots {
    int n_values;                       /* doubles per knot */
    int count;                          /* knots held, up to SAMPLE_KNOTS, oldest first */
    double t[SAMPLE_KNOTS];
    uint64_t regime[SAMPLE_KNOTS];
    double v[SAMPLE_KNOTS][SAMPLE_KNOTS_MAX_VALUES];
    double tol[SAMPLE_KNOTS_MAX_VALUES];   /* the interpolation's tolerance per value */
    int smooth;                         /* the last interval passed the check below */
    int backoff;                        /* steps left without knots (sample_knots_wanted) */
    long observations;                  /* knots pushed (the exact observations) */
};

/* Empty, for n_values (1 ... SAMPLE_KNOTS_MAX_VALUES) doubles a knot, each with its
 * tolerance tol[c] (INFINITY: not checked). Where the observation turns faster than its
 * state (a contact point passing from the crown to the shoulder moves the contact angle,
 * and so Q, within a step), a cubic through knots one step apart misses a peak although
 * no flag changes: so at each new knot the cubic through the last four and the quadratic
 * through the last three are compared at the middle of the last interval (their
 * difference is the quadratic's error there, to leading order, and bounds the cubic's),
 * and the interval's samples are interpolated only if every value agrees within its
 * tolerance. Returns RQ_OK or RQ_ERR_RUN (too many values). */
int sample_knots_init(struct sample_knots *k, int n_values, const double *tol);
/* The time of the last knot; -INFINITY when there is none. */
double sample_knots_last_t(const struct sample_knots *k);
/* Appends a knot at t (after the last one; an earlier or equal t is ignored: knots stay
 * in strictly increasing time), dropping the oldest of a full set; counts an observation. */
void sample_knots_push(struct sample_knots *k, double t, const double *v, uint64_t regime);
/* Whether a knot at this step's end is worth its observation: not for SAMPLE_KNOTS_BACKOFF
 * steps after one failed the check (sample_knots_knot_taken), since the step's samples
 * are then observed as well (on the 3D model at 200 km/h half the knots failed: more
 * observations than samples); counts those steps down. */
#define SAMPLE_KNOTS_BACKOFF 4
int sample_knots_wanted(struct sample_knots *k);
/* After a knot at a step's end was pushed: a failed check starts the backoff. */
void sample_knots_knot_taken(struct sample_knots *k);
/* 1 and out[n_values] the cubic's values at t, *regime the knots' one, when t lies in
 * (t[2], t[3]] of four knots of one regime that passed the tolerance check; 0 otherwise
 * (out untouched). */
int sample_knots_interpolate(const struct sample_knots *k, double t, double *out, uint64_t *regime);

#endif
