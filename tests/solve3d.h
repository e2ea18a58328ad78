/* solve3d.h — the test drivers' one 3D job: solve(&peaks, "key=value", ..., NULL) runs
 * solver_run_3d on model=3d with those keys and checks that every key was read. */
#ifndef RQ_TEST_SOLVE3D_H
#define RQ_TEST_SOLVE3D_H

#include "job.h"
#include "kvfile.h"
#include "peaks.h"
#include "solver.h"

#include <stdarg.h>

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

#endif
