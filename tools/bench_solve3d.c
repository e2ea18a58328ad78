/* bench_solve3d.c — the 3D model's cost: one 27 s State A run (the paper's run length) at
 * 300 km/h on the class-6 irregular track (seed 1, +-4 mm) under the 0.1 g five-cycle 2 Hz
 * sine, on the lumped track. Goals: <= 1 s CPU on one core (so a Table 6 campaign of 12
 * jobs takes seconds on two cores) and <= 32 MB peak RSS. Prints CVODE's steps,
 * right-hand-side and Jacobian evaluations and KLU's fill with both orderings (the run
 * uses the smaller). Best of 2 runs. */
#include "job.h"
#include "peaks.h"
#include "solver.h"

#include <math.h>
#include <stdio.h>
#include <sys/resource.h>

static double cpu_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

int main(void)
{
    char *words[] = {"model=3d", "state=A", "speed_kmh=300", "seed=1", "record=sine:5:2",
                     "pga_g=0.1", "duration_s=27", "irregularity_peak_mm=4"};
    double best = INFINITY;
    struct peaks p;
    for (int r = 0; r < 2; r++) {
        struct job job;
        if (job_load(&job, NULL, (int)(sizeof words / sizeof words[0]), words) != 0)
            return 1;
        peaks_init(&p);
        double t0 = cpu_s();
        int rc = solver_run_3d(&job, NULL, &p);
        double t = cpu_s() - t0;
        job_release(&job);
        if (rc != 0)
            return 1;
        best = fmin(best, t);
    }
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    double rss = (double)ru.ru_maxrss / 1024.0;
    printf("solve3d: 27 s State A at 300 km/h, lumped track (102 states): %.2f s CPU (goal <= 1 s: "
           "%s), peak RSS %.1f MB (goal <= 32 MB: %s); CVODE %.0f steps, %.0f rhs, %.0f Jacobians; "
           "KLU fill AMD %.0f, COLAMD %.0f; max Q/P %.4f\n", best, best <= 1 ? "met" : "NOT met", rss,
           rss <= 32 ? "met" : "NOT met", p.steps, p.rhs_evals, p.jac_evals, p.klu_fill_amd,
           p.klu_fill_colamd, p.max_qp);
    return 0;
}
