/* test_fragility.c — the lognormal fragility fit (fragility.h) against answers known
 * without it:
 *   - two stripes: the MLE passes exactly through both observed fractions (two
 *     parameters, two points), so theta and beta follow by hand from Phi^-1;
 *   - three stripes: the MLE against a brute-force search of ln L over a fine grid;
 *   - data drawn from a known lognormal (theta 0.3 g, beta 0.4, 10 stripes x 40
 *     motions): theta and beta recovered within 2 standard errors, and over 400 such
 *     data sets the +-1.96 SE intervals cover the truth about 95 % of the time;
 *   - separation, all-zero and single-stripe tables give no fit, never a number;
 *   - what tables without a fit say of theta and the IM at p as limits (fragility_limits):
 *     above every level when none reached, below every level when all did. */
#include "fragility.h"
#include "rng.h"
#include "tap.h"

#include <math.h>

static void test_normal(void)
{
    is_close(fragility_norm_cdf(0.0), 0.5, 1e-15, "Phi(0) = 1/2");
    is_close(fragility_norm_cdf(1.0), 0.8413447460685429, 1e-15, "Phi(1)");
    is_close(fragility_norm_quantile(0.8413447460685429), 1.0, 1e-12, "Phi^-1(Phi(1)) = 1");
    is_close(fragility_norm_quantile(0.05), -1.6448536269514722, 1e-12, "Phi^-1(0.05)");
    ok(isnan(fragility_norm_quantile(0.0)) && isnan(fragility_norm_quantile(1.0)),
       "Phi^-1 outside (0, 1) is NaN");
}

static void test_two_stripes(void)
{
    /* 10 of 20 at 0.1 g: the median is 0.1 g. 21 of 25 at 0.2 g: Phi(ln 2 / beta) =
     * 0.84, so beta = ln 2 / Phi^-1(0.84) = 0.693147 / 0.994458 = 0.697010. */
    struct fragility_point p[2] = {{0.1, 20, 10}, {0.2, 25, 21}};
    struct fragility_fit f;
    fragility_fit_mle(p, 2, &f);
    ok(f.status == FRAGILITY_OK, "two stripes: a fit");
    is_close(f.theta, 0.1, 1e-9, "two stripes: theta = 0.1 g (10 of 20 at 0.1 g)");
    is_close(f.beta, 0.697010, 2e-6, "two stripes: beta = ln 2 / Phi^-1(0.84) = 0.697010");
    is_close(fragility_im_at(&f, 0.5), 0.1, 1e-9, "IM at 50 % is the median");
    is_close(fragility_im_at(&f, 0.05), 0.1 * exp(-1.6448536269514722 * f.beta), 1e-12,
             "IM at 5 % = theta exp(beta Phi^-1(0.05))");
}

static void test_three_stripes(void)
{
    struct fragility_point p[3] = {{0.05, 6, 1}, {0.10, 6, 3}, {0.20, 6, 4}};
    struct fragility_fit f;
    fragility_fit_mle(p, 3, &f);
    ok(f.status == FRAGILITY_OK, "three stripes: a fit");
    double best = -INFINITY, bt = NAN, bb = NAN;
    for (int i = 0; i <= 800; i++)
        for (int j = 1; j <= 800; j++) {
            double th = exp(log(0.02) + i * (log(2.0) - log(0.02)) / 800), be = j * 0.005;
            double ll = fragility_loglik(p, 3, th, be);
            if (ll > best) {
                best = ll;
                bt = th;
                bb = be;
            }
        }
    tap_diag("grid search: theta %.5f beta %.4f lnL %.6f; Newton: %.5f %.4f %.6f (%d iterations)",
         bt, bb, best, f.theta, f.beta, f.loglik, f.iterations);
    ok(f.loglik >= best - 1e-9, "three stripes: ln L at the fit >= the best of a 800 x 800 grid");
    is_close(log(f.theta), log(bt), 0.006, "three stripes: ln theta as the grid's best (one cell)");
    is_close(f.beta, bb, 0.005, "three stripes: beta as the grid's best (one cell)");
}

/* Binomial counts drawn from (theta, beta) at 10 stripes of n motions. */
static void draw(struct rng *g, double theta, double beta, double n, struct fragility_point *p)
{
    for (int j = 0; j < 10; j++) {
        p[j].im = 0.05 * (j + 1) * 1.2;
        p[j].n = n;
        double prob = fragility_norm_cdf(log(p[j].im / theta) / beta);
        p[j].z = 0;
        for (int k = 0; k < (int)n; k++)
            p[j].z += rng_uniform(g) < prob;
    }
}

static void test_known_lognormal(void)
{
    struct rng g;
    struct fragility_point p[10];
    struct fragility_fit f;
    rng_seed(&g, 20150101);
    draw(&g, 0.3, 0.4, 40, p);
    fragility_fit_mle(p, 10, &f);
    tap_diag("drawn: theta %.4f +- %.4f (ln), beta %.4f +- %.4f", f.theta, f.se_ln_theta, f.beta,
         f.se_beta);
    ok(f.status == FRAGILITY_OK, "drawn data: a fit");
    ok(fabs(log(f.theta / 0.3)) < 2 * f.se_ln_theta, "drawn data: theta within 2 SE of 0.3 g");
    ok(fabs(f.beta - 0.4) < 2 * f.se_beta, "drawn data: beta within 2 SE of 0.4");
    int cover_t = 0, cover_b = 0, fits = 0;
    for (int s = 0; s < 400; s++) {
        draw(&g, 0.3, 0.4, 40, p);
        fragility_fit_mle(p, 10, &f);
        if (f.status != FRAGILITY_OK)
            continue;
        fits++;
        cover_t += fabs(log(f.theta / 0.3)) < 1.96 * f.se_ln_theta;
        cover_b += fabs(f.beta - 0.4) < 1.96 * f.se_beta;
    }
    tap_diag("400 data sets: %d fits; 95 %% intervals cover theta %d, beta %d times", fits, cover_t,
         cover_b);
    ok(fits == 400, "every drawn data set gives a fit");
    ok(cover_t >= 360 && cover_t <= 396, "theta: +-1.96 SE covers the truth 90-99 %% of the time");
    ok(cover_b >= 360 && cover_b <= 396, "beta: +-1.96 SE covers the truth 90-99 %% of the time");
}

/* The dispersion's asymptotic band stays positive where the fit is loose (beta - 1.96 se
 * went to -0.100 for a beta of 0.067), brackets beta log-symmetrically, and is beta -+ 1.96
 * se to first order where se is small. */
static void test_beta_band(void)
{
    double lo, hi;
    fragility_beta_band(0.0669, 0.0850, &lo, &hi);
    ok(lo > 0 && lo < 0.0669 && hi > 0.0669 && fabs(lo * hi - 0.0669 * 0.0669) < 1e-12,
       "beta 0.067, se 0.085: band [%.4f, %.4f], positive, log-symmetric", lo, hi);
    fragility_beta_band(0.5, 0.001, &lo, &hi);
    ok(fabs(lo - (0.5 - 1.96e-3)) < 1e-5 && fabs(hi - (0.5 + 1.96e-3)) < 1e-5,
       "beta 0.5, se 0.001: [%.6f, %.6f], beta -+ 1.96 se to first order", lo, hi);
}

static void test_no_fit(void)
{
    struct fragility_fit f;
    struct fragility_point sep[3] = {{0.1, 5, 0}, {0.2, 5, 0}, {0.3, 5, 5}};
    fragility_fit_mle(sep, 3, &f);
    ok(f.status == FRAGILITY_SEPARATED && isnan(f.beta), "separated outcomes: no beta");
    is_close(f.theta, sqrt(0.2 * 0.3), 1e-12, "separated: the median where the outcomes switch");
    struct fragility_point quasi[2] = {{0.1, 5, 0}, {0.2, 5, 3}};
    fragility_fit_mle(quasi, 2, &f);
    ok(f.status == FRAGILITY_SEPARATED, "quasi-separated (mixed only at the top stripe): no fit");
    struct fragility_point none[2] = {{0.1, 5, 0}, {0.2, 5, 0}};
    fragility_fit_mle(none, 2, &f);
    ok(f.status == FRAGILITY_NO_FIT && isnan(f.theta), "no motion reaches: no fit");
    struct fragility_point one[1] = {{0.1, 5, 2}};
    fragility_fit_mle(one, 1, &f);
    ok(f.status == FRAGILITY_NO_FIT, "one stripe: no fit");
    ok(isnan(fragility_im_at(&f, 0.05)), "no fit: no IM at a probability");
    /* the same share reaching at every level (one motion over the limit from the lowest,
     * one never): the likelihood grows as beta -> infinity; no median to report */
    struct fragility_point flat[4] = {{0.1, 2, 1}, {0.2, 2, 1}, {0.3, 2, 1}, {0.4, 2, 1}};
    fragility_fit_mle(flat, 4, &f);
    ok(f.status == FRAGILITY_NO_FIT && isnan(f.beta), "a flat share (1 of 2 at every level): no fit (beta %g)", f.beta);
    struct fragility_point wide[3] = {{0.1, 20, 8}, {0.2, 20, 10}, {0.3, 20, 12}};
    fragility_fit_mle(wide, 3, &f);
    ok(f.status == FRAGILITY_OK && f.beta > 2, "8, 10, 12 of 20 over a factor 3 of PGA: a (wide) fit, beta %g", f.beta);
}

static void test_limits(void)
{
    struct fragility_fit f;
    double th, be, im;
    struct fragility_point none[2] = {{0.1, 5, 0}, {0.2, 5, 0}};
    fragility_fit_mle(none, 2, &f);
    ok(fragility_limits(none, 2, &f, 0.05, &th, &be, &im) == FRAGILITY_NONE && th == INFINITY &&
       im == INFINITY && isnan(be), "none reaching: theta and the IM at 5 %% above every level (%g, %g)", th, im);
    struct fragility_point all[2] = {{0.1, 5, 5}, {0.2, 5, 5}};
    fragility_fit_mle(all, 2, &f);
    ok(fragility_limits(all, 2, &f, 0.05, &th, &be, &im) == FRAGILITY_ALL && th == 0 && im == 0,
       "all reaching: theta and the IM below every level (%g, %g)", th, im);
    struct fragility_point sep[3] = {{0.1, 5, 0}, {0.2, 5, 0}, {0.3, 5, 5}};
    fragility_fit_mle(sep, 3, &f);
    ok(fragility_limits(sep, 3, &f, 0.05, &th, &be, &im) == FRAGILITY_STEP && be == 0 &&
       fabs(th - sqrt(0.06)) < 1e-12 && im == th, "separated: a step at the switch (beta 0, IM = theta)");
    struct fragility_point flat[4] = {{0.1, 2, 1}, {0.2, 2, 1}, {0.3, 2, 1}, {0.4, 2, 1}};
    fragility_fit_mle(flat, 4, &f);
    ok(fragility_limits(flat, 4, &f, 0.05, &th, &be, &im) == FRAGILITY_FLAT && be == INFINITY && im == 0 &&
       isnan(th), "a flat share of 1/2: beta infinite, 5 %% below every level, no median (%g)", th);
    fragility_limits(flat, 4, &f, 0.6, &th, &be, &im);
    ok(im == INFINITY, "... and 60 %% above every level");
    struct fragility_point one[1] = {{0.1, 5, 2}};
    fragility_fit_mle(one, 1, &f);
    ok(fragility_limits(one, 1, &f, 0.05, &th, &be, &im) == FRAGILITY_UNKNOWN && isnan(th) && isnan(im),
       "one stripe with mixed outcomes: nothing known");
    struct fragility_point two[2] = {{0.1, 20, 10}, {0.2, 25, 21}};
    fragility_fit_mle(two, 2, &f);
    ok(fragility_limits(two, 2, &f, 0.05, &th, &be, &im) == FRAGILITY_FITTED && th == f.theta &&
       im == fragility_im_at(&f, 0.05), "a fit: its own values");
}

int main(void)
{
    test_limits();
    test_beta_band();
    test_normal();
    test_two_stripes();
    test_three_stripes();
    test_known_lognormal();
    test_no_fit();
    return tap_done();
}
