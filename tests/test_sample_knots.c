/* test_sample_knots.c — the cubic of sample_knots.h: it reproduces any cubic in time
 * from four knots at uneven times (to rounding), gives the last knot's values exactly at
 * its time, refuses a time outside the last interval, fewer than four knots and knots of
 * two regimes, keeps knots in increasing time and drops the oldest of a full set; and
 * 2D and 3D runs sampled so give the exact samples' indices within 1e-5 and 1e-4 (the
 * measurements of solver_2d.c and solver_3d.c are within 2.2e-6 and 4.8e-4) with the same
 * steps, from fewer observations. */
#include "error.h"
#include "job.h"
#include "peaks.h"
#include "sample_knots.h"
#include "solver.h"
#include "tap.h"

#include <math.h>
#include <stdio.h>

static double cubic(double t, int c)
{
    return 1.5 - 2.0 * t + (3.0 + c) * t * t - 4.0 * t * t * t;
}

static void push_cubic(struct sample_knots *k, double t, uint64_t regime)
{
    double v[2] = {cubic(t, 0), cubic(t, 1)};
    sample_knots_push(k, t, v, regime);
}

static void knots_alone(void)
{
    struct sample_knots k;
    double out[2] = {0, 0};
    uint64_t word = 0;
    static const double loose[SAMPLE_KNOTS_MAX_VALUES + 1] = {INFINITY, 1.0};
    ok(sample_knots_init(&k, 2, loose) == RQ_OK, "init");
    ok(sample_knots_init(&k, SAMPLE_KNOTS_MAX_VALUES + 1, loose) != RQ_OK, "too many values refused");
    ok(sample_knots_init(&k, 2, loose) == RQ_OK && isinf(sample_knots_last_t(&k)), "no knot: last t -inf");
    const double t[] = {0.1, 0.13, 0.2, 0.27, 0.3};
    for (int i = 0; i < 3; i++)
        push_cubic(&k, t[i], 5);
    ok(!sample_knots_interpolate(&k, 0.15, out, &word), "three knots: not interpolated");
    push_cubic(&k, t[3], 5);
    ok(sample_knots_interpolate(&k, 0.23, out, &word), "four knots of one regime: interpolated");
    is_close(out[0], cubic(0.23, 0), 1e-13, "a cubic from uneven knots, first value");
    is_close(out[1], cubic(0.23, 1), 1e-13, "... second value");
    ok(word == 5, "the knots' regime returned");
    ok(sample_knots_interpolate(&k, 0.27, out, &word) && out[0] == cubic(0.27, 0),
       "at the last knot: its value exactly");
    ok(!sample_knots_interpolate(&k, 0.2, out, &word), "the interval's start is the previous knot's");
    ok(!sample_knots_interpolate(&k, 0.2701, out, &word), "beyond the last knot: not extrapolated");
    double before = sample_knots_last_t(&k);
    push_cubic(&k, 0.25, 5);
    ok(sample_knots_last_t(&k) == before, "an earlier knot is ignored");
    push_cubic(&k, t[4], 5);
    ok(k.count == SAMPLE_KNOTS && k.t[0] == t[1], "a full set drops its oldest knot");
    ok(sample_knots_interpolate(&k, 0.29, out, &word), "the new last interval");
    is_close(out[0], cubic(0.29, 0), 1e-13, "... still the cubic");
    push_cubic(&k, 0.33, 6);
    ok(!sample_knots_interpolate(&k, 0.31, out, &word), "a knot of another regime: not interpolated");
}

/* The check against the quadratic: a cubic's knots pass a tolerance above the two
 * interpolants' difference at the interval's middle and fail one below it; a quadratic's
 * pass any (the cubic through them is the quadratic). */
static void tolerance_check(void)
{
    const double t[] = {0.1, 0.13, 0.2, 0.27};
    double tm = 0.235, lq[3], quad = 0.0;
    /* the quadratic through the last three knots of cubic(., 0), at tm */
    for (int i = 0; i < 3; i++) {
        lq[i] = 1.0;
        for (int j = 0; j < 3; j++)
            if (j != i)
                lq[i] *= (tm - t[1 + j]) / (t[1 + i] - t[1 + j]);
        quad += lq[i] * cubic(t[1 + i], 0);
    }
    double gap = fabs(cubic(tm, 0) - quad), out[2];
    uint64_t word;
    for (int pass = 0; pass < 3; pass++) {
        struct sample_knots k;
        double tol[2] = {pass == 0 ? 1.1 * gap : pass == 1 ? 0.9 * gap : 1e-12, INFINITY};
        sample_knots_init(&k, 2, tol);
        for (int i = 0; i < 4; i++) {
            double v[2] = {pass == 2 ? 1.0 + 2.0 * t[i] - 3.0 * t[i] * t[i] : cubic(t[i], 0), cubic(t[i], 1)};
            sample_knots_push(&k, t[i], v, 0);
        }
        int got = sample_knots_interpolate(&k, 0.25, out, &word);
        ok(got == (pass != 1), "%s: %s (their difference %.3g)", pass == 0 ? "a cubic, tolerance 1.1 times the "
           "interpolants' difference" : pass == 1 ? "a cubic, 0.9 times it" : "a quadratic, any tolerance",
           got ? "interpolated" : "observed", gap);
    }
}

static int solve(int model3d, const char *sampling, struct peaks *p)
{
    char *words2d[] = {"model=2d", "state=C", "record=records/elcentro-1940-ns.rec", "pga_g=0.05",
                       "duration_s=6", (char *)sampling};
    char *words3d[] = {"model=3d", "state=C", "record=records/elcentro-1940-ns.rec", "pga_g=0.1",
                       "duration_s=4", "track=lumped", (char *)sampling};
    struct job job;
    if (model3d ? job_load(&job, NULL, 7, words3d) != 0 : job_load(&job, NULL, 6, words2d) != 0)
        return -1;
    peaks_init(p);
    int rc = model3d ? solver_run_3d(&job, NULL, p) : solver_run_2d(&job, NULL, p);
    job_release(&job);
    return rc;
}

/* knots against every sample observed, indices within rel of their values */
static void against_exact(int model3d, double rel)
{
    struct peaks ex, kn;
    const char *m = model3d ? "3D" : "2D";
    if (!ok(solve(model3d, "sampling=exact", &ex) == RQ_OK && solve(model3d, "sampling=knots", &kn) == RQ_OK,
            "%s runs", m))
        return;
    ok(ex.steps == kn.steps && ex.rhs_evals == kn.rhs_evals, "%s: the same steps and right-hand sides", m);
    ok(kn.observations < 0.5 * ex.observations, "%s: fewer than half the observations (%.0f of %.0f)", m,
       kn.observations, ex.observations);
    ok(kn.max_qp != ex.max_qp || kn.max_unloading != ex.max_unloading || kn.max_qp_005 != ex.max_qp_005,
       "%s: interpolated samples in use", m);
    is_close(kn.max_qp, ex.max_qp, rel * ex.max_qp, "max Q/P within the tolerance");
    is_close(kn.max_qp_005, ex.max_qp_005, rel * ex.max_qp_005, "its 0.05 s value");
    is_close(kn.max_unloading, ex.max_unloading, rel * ex.max_unloading, "Delta P / Pbar");
    is_close(kn.max_hp, ex.max_hp, rel * ex.max_hp, "H/P");
    ok(kn.t_max_qp_s == ex.t_max_qp_s, "%s: max Q/P at the same sample", m);
}

int main(void)
{
    knots_alone();
    tolerance_check();
    against_exact(0, 1e-5);
    against_exact(1, 1e-4);
    return tap_done();
}
