/* bench_solve3d_fe.c — the 3D model on the finite-element track (model3d_fe.h): one 27 s
 * State A run at 300 km/h under El Centro at 0.1 g (the "must show" job, default
 * irregularity sample), and one at rest (State C), each once (a run takes minutes).
 * Goals (the issue): State A <= 18 s CPU on one core (1.5 times real time), <= 256 MB
 * peak RSS; prints KLU's share of the CPU, the steps and the estimated wall time of the
 * paper's 3D campaign on the design's grid with one seed on two cores (goal <= 1 h), as
 * jobs/paper3d.campaign: six records x ten PGA levels x State A at 100, 200, 300 km/h,
 * State B at 100, 200, 250, 300, 350, 400 km/h (no motion: one per speed), State C at
 * rest x six records x ten levels, every A and B job costed as the 300 km/h
 * one (an upper bound: the element-crossing rate, and so the steps, fall with speed).
 * Skips without the record (../shared/records or records/). */
#include "job.h"
#include "peaks.h"
#include "solver.h"

#include <math.h>
#include <stdio.h>
#include <sys/resource.h>
#include <unistd.h>

static double cpu_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

static int run(char **words, int n, struct peaks *p, double *cpu)
{
    struct job job;
    if (job_load(&job, NULL, n, words) != 0)
        return 1;
    peaks_init(p);
    double t0 = cpu_s();
    int rc = solver_run_3d(&job, NULL, p);
    *cpu = cpu_s() - t0;
    job_release(&job);
    return rc != 0;
}

int main(void)
{
    if (access("records/elcentro-1940-ns.rec", R_OK) != 0) {
        printf("solve3d_fe: records/elcentro-1940-ns.rec not found: skipped\n");
        return 0;
    }
    char *a[] = {"model=3d", "track=fe", "state=A", "speed_kmh=300", "pga_g=0.1",
                 "record=records/elcentro-1940-ns.rec", "duration_s=27"};
    char *c[] = {"model=3d", "track=fe", "state=C", "speed_kmh=0", "pga_g=0.1",
                 "record=records/elcentro-1940-ns.rec", "duration_s=27"};
    struct peaks pa, pc;
    double ta, tc;
    if (run(a, 7, &pa, &ta) || run(c, 7, &pc, &tc))
        return 1;
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    double rss = (double)ru.ru_maxrss / 1024.0;
    double campaign_h = ((6 * 10 * 3 + 6) * ta + 6 * 10 * tc) / 2 / 3600;
    printf("solve3d_fe: 27 s State A at 300 km/h on the FE track (%.0f states, %.0f nonzeros, "
           "KLU fill AMD %.0f, COLAMD %.0f): %.1f s CPU (goal <= 18 s: %s), peak RSS %.1f MB "
           "(goal <= 256 MB: %s), KLU %.0f %% of the CPU; CVODE %.0f steps, %.0f rhs, %.0f "
           "Jacobians; max Q/P %.4f\n", pa.states, pa.jac_nnz, pa.klu_fill_amd, pa.klu_fill_colamd,
           ta, ta <= 18 ? "met" : "NOT met", rss, rss <= 256 ? "met" : "NOT met",
           100 * pa.klu_cpu_s / ta, pa.steps, pa.rhs_evals, pa.jac_evals, pa.max_qp);
    printf("solve3d_fe: State C at rest, 27 s: %.1f s CPU, %.0f steps; the paper's 3D campaign "
           "(246 jobs, one seed) on two cores: %.1f h estimated (goal <= 1 h: %s)\n", tc, pc.steps,
           campaign_h, campaign_h <= 1 ? "met" : "NOT met");
    return 0;
}
