/* fragility.c — maximum-likelihood fit of a lognormal fragility function to stripe
 * counts (fragility.h). */
#include "fragility.h"

#include <math.h>

#define SQRT_2 1.41421356237309504880
#define LN_SQRT_2PI 0.91893853320467274178 /* ln sqrt(2 pi) */
#define MAX_ITER 100
#define MAX_HALVINGS 40
/* A fit whose probit moves by less than this over the data's range of ln IM (the fitted
 * probability by under 4 %) holds no median: the same share reaches the limit at every
 * level (one motion over it from the lowest, one never), and the likelihood climbs as
 * beta grows without bound (a beta of 6e15 was reported as fitted). No fit. */
#define MIN_PROBIT_SPAN 0.1

double fragility_norm_cdf(double u) { return 0.5 * erfc(-u / SQRT_2); }

double fragility_norm_quantile(double p)
{
    if (!(p > 0.0 && p < 1.0))
        return NAN;
    /* bisection on the monotone CDF to a bracket of 1e-15, then one Newton step */
    double lo = -40.0, hi = 40.0;
    for (int i = 0; i < 200 && hi - lo > 1e-15; i++) {
        double mid = 0.5 * (lo + hi);
        if (fragility_norm_cdf(mid) < p)
            lo = mid;
        else
            hi = mid;
    }
    double u = 0.5 * (lo + hi);
    double pdf = exp(-0.5 * u * u - LN_SQRT_2PI);
    return pdf > 0 ? u - (fragility_norm_cdf(u) - p) / pdf : u;
}

/* ln Phi(u) and the inverse Mills ratio r(u) = phi(u) / Phi(u). Below u = -30, Phi
 * underflows soon after; there the asymptotic series of Phi(u) / phi(u) (Abramowitz &
 * Stegun 26.2.12) is used instead. */
static void log_cdf_mills(double u, double *log_cdf, double *mills)
{
    double log_pdf = -0.5 * u * u - LN_SQRT_2PI;
    if (u > -30.0) {
        double cdf = fragility_norm_cdf(u);
        *log_cdf = log(cdf);
        *mills = exp(log_pdf - *log_cdf);
        return;
    }
    double v = 1.0 / (u * u);
    double ratio = -(1.0 - v + 3.0 * v * v - 15.0 * v * v * v) / u; /* Phi / phi */
    *log_cdf = log_pdf + log(ratio);
    *mills = 1.0 / ratio;
}

double fragility_loglik(const struct fragility_point *pts, size_t n, double theta, double beta)
{
    double sum = 0.0, lt = log(theta);
    for (size_t i = 0; i < n; i++) {
        if (!(pts[i].n > 0) || !(pts[i].im > 0))
            continue;
        double u = (log(pts[i].im) - lt) / beta, lp, lq, r;
        log_cdf_mills(u, &lp, &r);
        log_cdf_mills(-u, &lq, &r);
        double z = pts[i].z, f = pts[i].n - pts[i].z;
        sum += (z > 0 ? z * lp : 0.0) + (f > 0 ? f * lq : 0.0);
    }
    return sum;
}

/* ln L, gradient and Hessian of the probit model Phi(a + b t), t = ln x. */
static double probit_terms(const struct fragility_point *pts, size_t n, double a, double b,
                           double g[2], double h[3])
{
    double ll = 0.0;
    g[0] = g[1] = h[0] = h[1] = h[2] = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!(pts[i].n > 0) || !(pts[i].im > 0))
            continue;
        double t = log(pts[i].im), eta = a + b * t;
        double lp, lq, rp, rq;
        log_cdf_mills(eta, &lp, &rp);
        log_cdf_mills(-eta, &lq, &rq);
        double s = pts[i].z, f = pts[i].n - pts[i].z;
        ll += (s > 0 ? s * lp : 0.0) + (f > 0 ? f * lq : 0.0);
        /* d ln L / d eta and d2 ln L / d eta2 (r' = -r (eta + r)) */
        double d1 = s * rp - f * rq;
        double d2 = -s * rp * (eta + rp) - f * rq * (rq - eta);
        g[0] += d1;
        g[1] += d1 * t;
        h[0] += d2;
        h[1] += d2 * t;
        h[2] += d2 * t * t;
    }
    return ll;
}

/* Separation: no trial that reached lies below a trial that did not (quasi-complete
 * when they meet at one IM). Then the likelihood grows as beta -> 0 and has no
 * maximum; the median is put midway (in ln IM) where the outcomes switch. */
static int separated(const struct fragility_point *pts, size_t n, double *ln_switch)
{
    double min_hit = INFINITY, max_miss = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        if (!(pts[i].n > 0) || !(pts[i].im > 0))
            continue;
        double t = log(pts[i].im);
        if (pts[i].z > 0 && t < min_hit)
            min_hit = t;
        if (pts[i].n - pts[i].z > 0 && t > max_miss)
            max_miss = t;
    }
    *ln_switch = 0.5 * (min_hit + max_miss);
    return max_miss <= min_hit;
}

static void no_fit(struct fragility_fit *out, enum fragility_status st)
{
    out->status = st;
    out->theta = out->beta = out->se_ln_theta = out->se_beta = out->loglik = NAN;
    out->cov_ln_theta_beta = NAN;
    out->iterations = 0;
}

/* The points' sums: trials, hits, trials x ln IM and the range of ln IM (the points with
 * trials and an IM > 0). */
struct point_sums {
    double trials, hits, trials_ln_im, ln_im_min, ln_im_max;
};

static struct point_sums point_sums(const struct fragility_point *pts, size_t n)
{
    struct point_sums s = {0, 0, 0, INFINITY, -INFINITY};
    for (size_t i = 0; i < n; i++) {
        if (!(pts[i].n > 0) || !(pts[i].im > 0))
            continue;
        double t = log(pts[i].im);
        s.trials += pts[i].n;
        s.hits += pts[i].z;
        s.trials_ln_im += pts[i].n * t;
        s.ln_im_min = fmin(s.ln_im_min, t);
        s.ln_im_max = fmax(s.ln_im_max, t);
    }
    return s;
}

void fragility_fit_mle(const struct fragility_point *pts, size_t n, struct fragility_fit *out)
{
    struct point_sums s = point_sums(pts, n);
    double sw = s.trials, sz = s.hits, st = s.trials_ln_im, tmin = s.ln_im_min, tmax = s.ln_im_max;
    no_fit(out, FRAGILITY_NO_FIT);
    if (!(sw > 0) || sz <= 0 || sz >= sw || !(tmax > tmin))
        return;
    double ln_switch;
    if (separated(pts, n, &ln_switch)) {
        out->status = FRAGILITY_SEPARATED;
        out->theta = exp(ln_switch);
        return;
    }
    /* start: the median at the weighted mean of ln x, beta a quarter of the range */
    double b = 4.0 / (tmax - tmin), a = -b * st / sw, g[2], h[3];
    double ll = probit_terms(pts, n, a, b, g, h);
    int it;
    for (it = 1; it <= MAX_ITER; it++) {
        double det = h[0] * h[2] - h[1] * h[1];
        if (!(det > 0) || !(h[0] < 0))
            break; /* not negative definite: cannot happen without separation */
        double da = -(h[2] * g[0] - h[1] * g[1]) / det;
        double db = -(h[0] * g[1] - h[1] * g[0]) / det;
        double step = 1.0, na = a, nb = b, nll = ll, ng[2], nh[3];
        for (int k = 0; k < MAX_HALVINGS; k++, step *= 0.5) {
            na = a + step * da;
            nb = b + step * db;
            if (nb > 0 && (nll = probit_terms(pts, n, na, nb, ng, nh)) >= ll - 1e-12 * fabs(ll))
                break;
        }
        double change = fabs(na - a) + fabs(nb - b) * fmax(fabs(tmin), fabs(tmax));
        a = na;
        b = nb;
        ll = nll;
        g[0] = ng[0], g[1] = ng[1], h[0] = nh[0], h[1] = nh[1], h[2] = nh[2];
        if (change < 1e-12 * (1.0 + fabs(a) + fabs(b)))
            break;
    }
    double det = h[0] * h[2] - h[1] * h[1];
    if (!(b > 0) || !(det > 0) || it > MAX_ITER || b * (tmax - tmin) < MIN_PROBIT_SPAN)
        return; /* FRAGILITY_NO_FIT */
    out->status = FRAGILITY_OK;
    out->beta = 1.0 / b;
    out->theta = exp(-a / b);
    out->loglik = ll;
    out->iterations = it;
    /* covariance of (a, b) = (-H)^-1; ln theta = -a/b, beta = 1/b (delta method) */
    double caa = -h[2] / det, cab = h[1] / det, cbb = -h[0] / det;
    double ja = -1.0 / b, jb = a / (b * b);
    out->se_ln_theta = sqrt(fmax(0.0, ja * ja * caa + 2 * ja * jb * cab + jb * jb * cbb));
    out->se_beta = sqrt(fmax(0.0, cbb)) / (b * b);
    out->cov_ln_theta_beta = -(ja * cab + jb * cbb) / (b * b);
}

double fragility_im_at(const struct fragility_fit *f, double p)
{
    if (f->status != FRAGILITY_OK)
        return NAN;
    return f->theta * exp(f->beta * fragility_norm_quantile(p));
}

enum fragility_limit_kind fragility_limits(const struct fragility_point *pts, size_t n,
                                           const struct fragility_fit *f, double p, double *theta,
                                           double *beta, double *im)
{
    *theta = *beta = *im = NAN;
    if (f->status == FRAGILITY_OK) {
        *theta = f->theta;
        *beta = f->beta;
        *im = fragility_im_at(f, p);
        return FRAGILITY_FITTED;
    }
    if (f->status == FRAGILITY_SEPARATED) {
        *theta = *im = f->theta;
        *beta = 0.0;
        return FRAGILITY_STEP;
    }
    struct point_sums s = point_sums(pts, n);
    double sw = s.trials, sz = s.hits;
    if (!(sw > 0))
        return FRAGILITY_UNKNOWN;
    if (sz <= 0) {
        *theta = *im = INFINITY;
        return FRAGILITY_NONE;
    }
    if (sz >= sw) {
        *theta = *im = 0.0;
        return FRAGILITY_ALL;
    }
    if (!(s.ln_im_max > s.ln_im_min))
        return FRAGILITY_UNKNOWN;
    double share = sz / sw;
    *beta = INFINITY;
    *theta = share < 0.5 ? INFINITY : share > 0.5 ? 0.0 : NAN;
    *im = p < share ? 0.0 : p > share ? INFINITY : NAN;
    return FRAGILITY_FLAT;
}

void fragility_beta_band(double beta, double se_beta, double *lo, double *hi)
{
    double w = 1.96 * se_beta / beta;
    *lo = beta * exp(-w);
    *hi = beta * exp(w);
}
