/* bench_contact_roll.c — the gap profiles of relative_roll = exact (contact_roll.h): build
 * time and lookup cost, S1002 on 60E1 1:40, the 2D model's one-row table (601 ds nodes
 * over +-30 mm). Goals: the profiles built in <= 20 ms (once per solver run and per
 * campaign worker; 100 ms when each wheel height bisected for its segment and took its
 * node slopes anew, before profile.h's walk; 30 ms with every node filled at the build,
 * before contact_roll_cell) and a lookup <= 1 us (called for every
 * wheel at every right-hand side; 3.5 us when every sample was evaluated, before
 * contact_roll_scan.h). */
#include "contact.h"
#include "contact_roll.h"
#include "error.h"
#include "bench.h"

#include <stdio.h>

int main(void)
{
    struct profile w = {0}, r = {0};
    struct contact_table t = {0};
    if (bench_profiles(&w, &r) != RQ_OK
        || contact_table_build(&t, &w, &r, 0.46, -0.030, 0.030, 601, 0.0, 1) != RQ_OK)
        return 1;
    double t0 = bench_cpu_s();
    if (contact_table_add_roll(&t, &w, &r) != RQ_OK)
        return 1;
    double t_lazy = bench_cpu_s();
    contact_roll_fill_all(t.roll);   /* every cell, as a run meeting all of them would */
    double t1 = bench_cpu_s();
    /* the range of the 2D El Centro run at 0.155 g (ds within 0.2 mm of centre, the
     * rails' roll within 4 mrad, 0.75 mrad rms: mostly the crown and the gauge shoulder,
     * two valleys) and, one lookup in four, of a run at the flange (ds within 8 mm) */
    const long n = 200000;
    double sink = 0;
    struct contact_geometry g;
    for (long i = 0; i < n; i++) {
        int flange = i % 4 == 3;
        double ds = (flange ? 0.008 : 0.0002) * (-1.0 + 2.0 * (double)(i % 1000) / 1000.0);
        double dphi = (flange ? 0.006 : 0.002) * (-1.0 + 2.0 * (double)(i % 997) / 997.0);
        contact_table_lookup(&t, ds, dphi, &g);
        sink += g.gap0_m + g.second.gap0_m;
    }
    double t2 = bench_cpu_s();
    printf("exact-roll gap profiles (601 nodes x %zu samples): built in %.1f ms   goal <= 20 ms: %s "
           "(the cells filled on a lookup's first use; all 600 filled: %.1f ms)\n", t.roll->nx,
           (t_lazy - t0) * 1e3, t_lazy - t0 <= 0.020 ? "met" : "NOT met", (t1 - t0) * 1e3);
    printf("exact-roll lookup: %.2f us   goal <= 1 us   (checksum %.6g)\n", (t2 - t1) / (double)n * 1e6, sink);
    /* the profiles' node samples, the bulk of a 2D job's memory (4 doubles a sample; 8
     * when every derived field was stored: 19.9 MB, a 2D job's peak 23.6 MB) */
    printf("exact-roll node samples: %.1f MB\n",
           (double)(t.roll->n_ds * t.roll->nx * sizeof *t.roll->node) / 1e6);
    contact_table_release(&t);
    profile_release(&w);
    profile_release(&r);
    return 0;
}
