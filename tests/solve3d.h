/* solve3d.h — the test drivers' one 3D job: solve(&peaks, "key=value", ..., NULL) runs
 * solver_run_3d on model=3d with those keys and checks that every key was read;
 * solve_pair runs the 3D model at rest and the 2D model on the same motion. */
#ifndef RQ_TEST_SOLVE3D_H
#define RQ_TEST_SOLVE3D_H

#include "job.h"
#include "kvfile.h"
#include "peaks.h"
#include "solver.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static inline int solve(struct peaks *p, ...)
{
    char *words[16];
    int n = 0, rc = -1;
    words[n++] = "model=3d";
    va_list ap;
    va_start(ap, p);
    for (const char *w = va_arg(ap, const char *); w && n < 16; w = va_arg(ap, const char *))
        words[n++] = (char *)w;
    va_end(ap);
    struct job job;
    if (job_load(&job, NULL, n, words) == 0) {
        peaks_init(p);
        rc = solver_run_3d(&job, NULL, p);
        if (rc == 0)
            rc = kvfile_check_unused(&job.keys);
    }
    job_release(&job);
    return rc;
}

/* The paper's step 2 and the same vehicle: the 3D model at rest on the smooth track
 * (State C) into p3 and the 2D cross-section model (the 3D car halved) into p2, under
 * the record rec, cut by dur ("duration_s=S"), at pga_g, with one more job key for both
 * (e.g. "vertical=RECORD"; NULL: none). */
static inline int solve_pair(const char *rec, const char *dur, double pga_g, const char *extra,
                             struct peaks *p3, struct peaks *p2)
{
    char pga[32], r[256];
    snprintf(pga, sizeof pga, "pga_g=%g", pga_g);
    snprintf(r, sizeof r, "record=%s", rec);
    int rc = solve(p3, "state=C", "speed_kmh=0", r, pga, dur, extra, NULL);
    char *words[] = {"model=2d", "state=C", r, pga, (char *)dur, (char *)extra};
    struct job job;
    if (job_load(&job, NULL, extra ? 6 : 5, words) == 0) {
        peaks_init(p2);
        rc |= solver_run_2d(&job, NULL, p2);
    } else {
        rc = -1;
    }
    job_release(&job);
    return rc;
}

/* |a - b| / max(|a|, |b|), 0 when both are below floor_abs (compared absolutely) */
static inline double solve_rel_diff(double a, double b, double floor_abs)
{
    if (fabs(a) < floor_abs && fabs(b) < floor_abs)
        return 0.0;
    return fabs(a - b) / fmax(fabs(a), fabs(b));
}

#endif
