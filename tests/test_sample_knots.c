/* test_sample_knots.c — the cubic of sample_knots.h: it reproduces any cubic in time
 * from four knots at uneven times (to rounding), gives the last knot's values exactly at
 * its time, refuses a time outside the last interval, fewer than four knots and knots of
 * two regimes, keeps knots in increasing time and drops the oldest of a full set; and
 * the 2D run sampled so gives the exact samples' indices within the documented 1e-5
 * (solver_2d.c) with the same steps, from fewer observations. */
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
    ok(sample_knots_init(&k, 2) == RQ_OK, "init");
    ok(sample_knots_init(&k, SAMPLE_KNOTS_MAX_VALUES + 1) != RQ_OK, "too many values refused");
    ok(sample_knots_init(&k, 2) == RQ_OK && isinf(sample_knots_last_t(&k)), "no knot: last t -inf");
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

static int solve(const char *sampling, struct peaks *p)
{
    char *words[] = {"model=2d", "state=C", "record=records/elcentro-1940-ns.rec", "pga_g=0.05",
                     "duration_s=6", (char *)sampling};
    struct job job;
    if (job_load(&job, NULL, 6, words) != 0)
        return -1;
    peaks_init(p);
    int rc = solver_run_2d(&job, NULL, p);
    job_release(&job);
    return rc;
}

int main(void)
{
    knots_alone();
    struct peaks ex, kn;
    ok(solve("sampling=exact", &ex) == RQ_OK && solve("sampling=knots", &kn) == RQ_OK, "2D runs");
    ok(ex.steps == kn.steps && ex.rhs_evals == kn.rhs_evals, "the same steps and right-hand sides");
    ok(kn.observations < 0.5 * ex.observations, "fewer than half the observations (%.0f of %.0f)",
       kn.observations, ex.observations);
    ok(kn.max_qp != ex.max_qp || kn.max_unloading != ex.max_unloading, "interpolated samples in use");
    double rel = 1e-5;
    is_close(kn.max_qp, ex.max_qp, rel * ex.max_qp, "max Q/P within 1e-5");
    is_close(kn.max_qp_005, ex.max_qp_005, rel * ex.max_qp_005, "its 0.05 s value within 1e-5");
    is_close(kn.max_unloading, ex.max_unloading, rel * ex.max_unloading, "Delta P / Pbar within 1e-5");
    is_close(kn.max_hp, ex.max_hp, rel * ex.max_hp, "H/P within 1e-5");
    ok(kn.t_max_qp_s == ex.t_max_qp_s, "max Q/P at the same sample");
    return tap_done();
}
