/* bench.h — the benchmarks' process CPU clock and their S1002 on 60E1 profile pair. */
#ifndef RQ_TOOLS_BENCH_H
#define RQ_TOOLS_BENCH_H

#include "error.h"
#include "profile.h"

#include <time.h>

static inline double bench_cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* S1002 (wheel) and 60E1 (rail) from the tree's models/profiles; RQ_OK or an error. */
static inline int bench_profiles(struct profile *wheel, struct profile *rail)
{
    int rc = profile_load(wheel, "models/profiles/s1002.prof");
    return rc == RQ_OK ? profile_load(rail, "models/profiles/60e1.prof") : rc;
}

#endif
