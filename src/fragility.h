/* fragility.h — lognormal fragility functions fitted by maximum likelihood.
 *
 * A fragility function gives the probability that a derailment index reaches its limit
 * at a given intensity measure (IM: PGA, PGV or Housner SI):
 *     P(index >= limit | IM = x) = Phi((ln x - ln theta) / beta)                  (1)
 * with theta the median capacity and beta the dispersion (Baker 2015, "Efficient
 * analytical fragility function fitting using dynamic structural analysis", Earthquake
 * Spectra 31(1), eq. 1). Multiple-stripe analysis: at stripe j (an IM level x_j) n_j
 * motions were run and z_j of them reached the limit; the likelihood of the counts is
 * the product of binomials (Baker 2015, eq. 11)
 *     L = prod_j C(n_j, z_j) p_j^z_j (1 - p_j)^(n_j - z_j),  p_j = (1) at x_j.
 * The fit maximises ln L. With a = -ln theta / beta and b = 1 / beta, (1) is the probit
 * model Phi(a + b ln x), whose log-likelihood is concave in (a, b) (Pratt 1981), so
 * Newton's method with step halving converges to the unique maximum when it exists.
 * Counts may be fractional (bootstrap weights), and a stripe may hold one motion
 * (n = 1, a single Bernoulli trial: the PGV and SI fits, where every motion has its own
 * IM at a PGA level).
 * The maximum does not exist when the outcomes are separated (every trial below some
 * IM failed to reach, every one above reached): b grows without bound, and the fit
 * reports FRAGILITY_SEPARATED with the median where the outcomes switch. All outcomes
 * 0 or all 1, fewer than two distinct IM values, or a flat share (the same share
 * reaching at every level: beta grows without bound) is FRAGILITY_NO_FIT.
 * Standard errors come from the observed information (the inverse of minus the Hessian
 * of ln L at the maximum), carried to ln theta and beta by the delta method. */
#ifndef RQ_FRAGILITY_H
#define RQ_FRAGILITY_H

#include <stddef.h>

/* One stripe: IM value x > 0, n trials, z of them reaching the limit (0 <= z <= n). */
struct fragility_point {
    double im, n, z;
};

enum fragility_status { FRAGILITY_OK, FRAGILITY_SEPARATED, FRAGILITY_NO_FIT };

struct fragility_fit {
    enum fragility_status status;
    double theta, beta;             /* median (IM units) and dispersion; NaN when no fit */
    double se_ln_theta, se_beta;    /* standard errors; NaN unless FRAGILITY_OK */
    double cov_ln_theta_beta;       /* their covariance */
    double loglik;                  /* ln L at the estimate, without the C(n, z) terms */
    int iterations;
};

/* Standard normal CDF and its inverse (0 < p < 1; NaN outside). */
double fragility_norm_cdf(double u);
double fragility_norm_quantile(double p);
/* The asymptotic 95 % band of the dispersion beta > 0 from its standard error: on ln beta
 * (delta method, se(ln beta) = se / beta), beta exp(-+1.96 se / beta), so it stays
 * positive (beta -+ 1.96 se went below 0 where the fit is loose: -0.100 for a beta of
 * 0.067 on three motions' PGV); to first order in se / beta the same as beta -+ 1.96 se. */
void fragility_beta_band(double beta, double se_beta, double *lo, double *hi);

/* Fit (1) to the points; points with n <= 0 or x <= 0 are ignored. */
void fragility_fit_mle(const struct fragility_point *pts, size_t n, struct fragility_fit *out);
/* ln L of (1) with (theta, beta) at the points (no C(n, z) terms). */
double fragility_loglik(const struct fragility_point *pts, size_t n, double theta, double beta);
/* The IM at which (1) gives probability p: theta exp(beta Phi^-1(p)); NaN without a fit. */
double fragility_im_at(const struct fragility_fit *f, double p);

/* What points without a maximum of ln L say of theta, beta and the IM at p, as the limit
 * the likelihood climbs toward (so a bootstrap band can count every resample: dropping
 * those without a fit keeps only the resamples that hold a motion reaching the limit,
 * and drew a band that excluded everything above the levels run):
 *   FITTED      the maximum: theta, beta, theta exp(beta Phi^-1(p));
 *   SEPARATED   beta -> 0: a step at the switch, theta = IM = f->theta, beta = 0;
 *   NONE        no trial reached: theta = IM = +inf (above every level run), beta NaN;
 *   ALL         every trial reached: theta = IM = 0 (below every level run), beta NaN;
 *   FLAT        the same share s everywhere (beta -> inf): IM 0 if p < s, +inf if p > s;
 *               theta +inf if s < 1/2, 0 if s > 1/2; beta +inf;
 *   UNKNOWN     one IM level with mixed outcomes: every value NaN.
 * f: fragility_fit_mle's result for the same points. */
enum fragility_limit_kind {
    FRAGILITY_FITTED, FRAGILITY_STEP, FRAGILITY_NONE, FRAGILITY_ALL, FRAGILITY_FLAT,
    FRAGILITY_UNKNOWN, FRAGILITY_LIMIT_KINDS
};
enum fragility_limit_kind fragility_limits(const struct fragility_point *pts, size_t n,
                                           const struct fragility_fit *f, double p, double *theta,
                                           double *beta, double *im);

#endif
