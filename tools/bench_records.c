/* bench_records.c — time to read the six paper records (manifests in records/, data in
 * ../shared/records) and compute every intensity measure of each; goal <= 50 ms in all
 * on one core. Prints the best of 5 passes and the split between reading and measures. */
#include "error.h"
#include "intensity.h"
#include "record.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static const char *const paper[] = {
    "records/chichi-1999-chy101-e.rec",      "records/elcentro-1940-ns.rec",
    "records/kobe-1995-kakogawa-kak090.rec", "records/tianjin-1976-ns.rec",
    "records/lomaprieta-1989-gilroy3-000.rec", "records/northridge-1994-castaic-orr090.rec",
};

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void)
{
    const char *shared = getenv("RQ_SHARED");
    if (!shared || !*shared) {
        printf("bench_records: skipped: ../shared/records not found (the paper records are read from there)\n");
        return 0;
    }
    struct record_options o = {shared, 0, RECORD_BASELINE_NONE, NULL, NULL, 0, 0, NULL, 0};
    double best = 1e30, best_read = 0, best_im = 0;
    size_t samples = 0;
    for (int pass = 0; pass < 5; pass++) {
        double t_read = 0, t_im = 0;
        samples = 0;
        for (size_t i = 0; i < sizeof paper / sizeof paper[0]; i++) {
            struct record r;
            struct intensity im;
            double t0 = now_s();
            if (record_load(&r, paper[i], &o) != RQ_OK)
                return 1;
            double t1 = now_s();
            if (intensity_compute(&r, &im) != RQ_OK)
                return 1;
            t_im += now_s() - t1;
            t_read += t1 - t0;
            samples += r.npts;
            record_release(&r);
        }
        if (t_read + t_im < best) {
            best = t_read + t_im;
            best_read = t_read;
            best_im = t_im;
        }
    }
    printf("bench_records: 6 paper records, %zu samples: read %.1f ms + intensity measures %.1f ms "
           "= %.1f ms (goal <= 50 ms, one core; best of 5)\n",
           samples, 1e3 * best_read, 1e3 * best_im, 1e3 * best);
    return 0;
}
