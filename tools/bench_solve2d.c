/* bench_solve2d.c — one 30 s El Centro run of the 2D model (crh-2d) at 0.05 g.
 * Goals: <= 0.06 s CPU on one core and <= 16 MB peak RSS (getrusage) at the default
 * tolerances; >= 5x less CPU than Zhai's explicit reference at the largest step (of a
 * ladder 400, 300, 200, 150, 100, 75, 50 ... us) whose max Q/P is within 1 % of a
 * tight CVODE solution (rtol 1e-9), measured side by side in this run. Prints CVODE's
 * steps, right-hand-side and Jacobian evaluations, KLU's fill with both orderings, and
 * the same run at BDF order 5 (the wheelset's ringing, solver_2d.c) and with every index
 * sample observed (sampling=exact: sample_knots.h) beside it.
 * Each CPU figure is the best of 3 runs (CPU time varies with the machine's load). */
#include "error.h"
#include "job.h"
#include "peaks.h"
#include "solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

static double cpu_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

static double peak_rss_mb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_maxrss / 1024.0;   /* Linux: kB */
}

/* One solve; returns its CPU seconds (best of 'repeat') and fills *p. */
static double solve(int nwords, char **words, int repeat, struct peaks *p)
{
    double best = INFINITY;
    for (int r = 0; r < repeat; r++) {
        struct job job;
        if (job_load(&job, NULL, nwords, words) != 0)
            return NAN;
        peaks_init(p);
        double t0 = cpu_s();
        int rc = solver_run_2d(&job, NULL, p);
        double t = cpu_s() - t0;
        job_release(&job);
        if (rc != 0)
            return NAN;
        if (t < best)
            best = t;
    }
    return best;
}

int main(void)
{
    const char *shared = getenv("RQ_SHARED");
    if (!shared || !*shared) {
        printf("bench_solve2d: skipped: ../shared/records not found (El Centro is read from there)\n");
        return 0;
    }
    char *base[] = {"model=2d", "state=C", "record=records/elcentro-1940-ns.rec", "pga_g=0.05",
                    NULL, NULL, NULL};
    struct peaks p, ref;
    double t_cv = solve(4, base, 3, &p);
    double rss = peak_rss_mb();
    if (isnan(t_cv)) {
        printf("bench_solve2d: the CVODE run failed\n");
        return 1;
    }
    printf("CVODE BDF2 + KLU, default tolerances: %.3f s CPU (goal <= 0.06 s: %s), peak RSS %.1f MB "
           "(goal <= 16 MB: %s)\n", t_cv, t_cv <= 0.06 ? "met" : "NOT met", rss,
           rss <= 16 ? "met" : "NOT met");
    printf("  steps %.0f, right-hand sides %.0f (incl. finite-difference columns), Jacobians %.0f, "
           "max Q/P %.5f; KLU fill AMD %.0f, COLAMD %.0f\n", p.steps, p.rhs_evals, p.jac_evals,
           p.max_qp, p.klu_fill_amd, p.klu_fill_colamd);
    struct peaks pe;
    base[4] = "sampling=exact";
    double t_ex = solve(5, base, 3, &pe);
    printf("  every sample observed (sampling=exact): %.3f s CPU, %.0f observations against the knots' %.0f "
           "(%.0f %% less CPU), max Q/P %.3g apart\n", t_ex, pe.observations, p.observations,
           100 * (1 - t_cv / t_ex), fabs(p.max_qp - pe.max_qp) / pe.max_qp);
    struct peaks p5;
    base[4] = "max_order=5";
    base[5] = "atol=1e-8";
    double t_5 = solve(6, base, 1, &p5);
    printf("  BDF order 5, atol 1e-8 (the former default): %.3f s CPU, steps %.0f, max Q/P %.5f\n", t_5,
           p5.steps, p5.max_qp);
    base[4] = "rtol=1e-9";
    base[5] = "atol=1e-11";
    double t_ref = solve(6, base, 1, &ref);
    printf("  reference rtol 1e-9: max Q/P %.5f (%.3f s CPU); the default is %.3f %% off, order 5 "
           "%.3f %%\n", ref.max_qp, t_ref, 100 * fabs(p.max_qp - ref.max_qp) / ref.max_qp,
           100 * fabs(p5.max_qp - ref.max_qp) / ref.max_qp);
    char dt[32];
    base[4] = "integrator=zhai";
    base[5] = dt;
    /* from the largest step a job may ask of Zhai's method (solver_keys_limits: 1e-4 s,
     * its stability limit on these models; a larger dt_s is bad input, not a run) */
    static const double ladder[] = {1e-4, 7.5e-5, 5e-5, 2.5e-5, 1e-5};
    for (size_t i = 0; i < sizeof ladder / sizeof ladder[0]; i++) {
        double h = ladder[i];
        snprintf(dt, sizeof dt, "dt_s=%.3g", h);
        struct peaks z;
        double t = solve(6, base, 1, &z);
        double err = fabs(z.max_qp - ref.max_qp) / ref.max_qp;
        int good = !isnan(t) && !strcmp(z.status, "ok") && err < 0.01;
        if (!good) {
            printf("  Zhai dt %.3g s: %s\n", h,
                   isnan(t) ? "the run failed" : strcmp(z.status, "ok") ? z.status : "not within 1 %");
            continue;
        }
        t = solve(6, base, 3, &z);
        printf("Zhai explicit, dt %.3g s (largest on the ladder within 1 %%): %.3f s CPU, "
               "steps %.0f = right-hand sides, max Q/P %.5f (%.3f %% off)\n",
               h, t, z.steps, z.max_qp, 100 * err);
        printf("  side by side: CVODE %.3f s / %.0f steps  vs  Zhai %.3f s / %.0f steps: CVODE %.1fx "
               "less CPU (goal >= 5x: %s), max Q/P %.3f %% apart\n", t_cv, p.steps, t, z.steps,
               t / t_cv, t / t_cv >= 5 ? "met" : "NOT met", 100 * fabs(p.max_qp - z.max_qp) / z.max_qp);
        return 0;
    }
    printf("Zhai explicit: no step on the ladder agreed within 1 %%\n");
    return 0;
}
