/* bench_contact.c — contact table build time and lookup cost, S1002 on 60E1 1:40.
 * Goals: a table of 801 ds x 9 dphi (0.05 mm over +-20 mm, +-0.02 rad) built in
 * <= 50 ms (it is built once per solver run, whose whole budget is 0.2 s CPU);
 * lookup <= 100 ns (several per right-hand side evaluation). */
#include "contact.h"
#include "error.h"
#include "bench.h"

#include <stdio.h>

int main(void)
{
    struct profile w = {0}, r = {0};
    struct contact_table t = {0};
    if (bench_profiles(&w, &r) != RQ_OK)
        return 1;
    double t0 = bench_cpu_s();
    if (contact_table_build(&t, &w, &r, 0.46, -0.020, 0.020, 801, 0.02, 9) != RQ_OK)
        return 1;
    double t1 = bench_cpu_s();
    const long n = 2000000;
    double sink = 0;
    struct contact_geometry g;
    for (long i = 0; i < n; i++) {
        double ds = -0.015 + 0.03 * (double)(i % 1000) / 1000.0;
        double dphi = -0.01 + 0.02 * (double)(i % 997) / 997.0;
        contact_table_lookup(&t, ds, dphi, &g);
        sink += g.gap0_m;
    }
    double t2 = bench_cpu_s();
    printf("contact table build (801 x 9 cells): %.1f ms   goal <= 50 ms\n", (t1 - t0) * 1e3);
    printf("contact table lookup: %.1f ns   goal <= 100 ns   (checksum %.3g)\n",
           (t2 - t1) / (double)n * 1e9, sink);
    contact_table_release(&t);
    profile_release(&w);
    profile_release(&r);
    return 0;
}
