/* test_contact_benchmark.c — the contact geometry against a peer's results: the
 * Manchester wheel-rail contact benchmark, case A-2.2 (S1002 wheels on canted UIC60
 * rails, wheelset lateral displacement 0 : 0.5 : 10 mm with the roll angle that keeps
 * both wheels on their rails), as solved by CONTACT (E.A.H. Vollebregt; files under
 * ../shared/reference/manchester-benchmark, read from there and never copied:
 * ../shared/reference/README.md). Benchmark: S. D. Iwnicki / P. Shackleton,
 * "Comparison of wheel-rail contact codes for railway vehicle simulation: an
 * introduction to the Manchester Contact Benchmark and initial results", Vehicle
 * System Dynamics 46 (2008), and Shackleton & Iwnicki, VSD 44 (2006) for its
 * definition.
 *
 * What is compared, per case and wheel: the contact position (lateral, track axes)
 * and the contact angle of our table lookup against CONTACT's YCP(TR), DELTCP(TR).
 * Tolerance. CONTACT solves the elastic problem at 10 kN and reports a reference
 * point of its patch; our table gives the rigid closest point. On the near-conformal
 * crown of UIC60 under S1002 the gap is flat over millimetres, so the two may lie
 * millimetres apart and still be the same contact. The test therefore asks that both
 * points lie inside the rigid interpenetration region at CONTACT's own approach
 * (the gap at each, above the profiles' minimum, below CONTACT's APPROACH): the same
 * patch. The contact angle must agree within 0.015 rad: the yaw of the benchmark
 * (0 : 1.2 : 24 mrad), which a cross-section table leaves out, tilts the flange
 * contact's angle by ~0.01 rad (CONTACT's own guide finds "the yaw angle has little
 * effect on the lateral contact position"), and the surface inclination varies by as
 * much across a conformal patch. Wheelset roll is about the axle centre, r_nom above
 * the track plane (CONTACT user guide, "Wheelset degrees of freedom"), so the tape
 * circle moves by -r_nom sin(roll) laterally. */
#include "contact.h"
#include "contact_roll.h"
#include "error.h"
#include "tap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define DIR "../shared/reference/manchester-benchmark/"
#define NCASE 21

struct ref_case {
    double y_mm, roll_rad, ycp_mm, delta_rad, approach_mm;
};

/* Per case of a CONTACT .ref_out: the wheelset's Y_WS and ROLL_WS, the first patch's
 * YCP(TR), DELTCP(TR) and APPROACH. Returns the number of cases read. */
static int read_ref(const char *path, struct ref_case *c, int max)
{
    FILE *fp = fopen(path, "r");
    char line[512];
    int n = -1, want = 0;
    if (!fp)
        return -1;
    while (fgets(line, sizeof line, fp)) {
        double a[6];
        if (!strncmp(line, " Case", 5)) {
            if (++n >= max)
                break;
            memset(&c[n], 0, sizeof c[n]);
            continue;
        }
        if (n < 0)
            continue;
        if (strstr(line, "S_WS") && strstr(line, "ROLL_WS"))
            want = 1;
        else if (strstr(line, "XCP(TR)") && strstr(line, "DELTCP(TR)"))
            want = c[n].ycp_mm == 0 ? 2 : 0;
        else if (strstr(line, "APPROACH"))
            want = c[n].approach_mm == 0 ? 3 : 0;
        else if (want && sscanf(line, "%lf %lf %lf %lf %lf %lf", &a[0], &a[1], &a[2], &a[3],
                                &a[4], &a[5]) >= 5) {
            if (want == 1) {
                c[n].y_mm = a[1];
                c[n].roll_rad = a[3];
            } else if (want == 2) {
                c[n].ycp_mm = a[1];
                c[n].delta_rad = a[3];
            } else {
                c[n].approach_mm = a[3];
            }
            want = 0;
        }
    }
    fclose(fp);
    return n + 1;
}

/* Gap at pair-frame abscissa x with the wheel's tape circle at shift. */
static double gap(const struct profile *w, const struct profile *r, double shift, double x)
{
    return profile_height(w, x - shift, NULL) - profile_height(r, x, NULL);
}

/* Every case and wheel of ref against the lookup of table t: our contact point and
 * CONTACT's in one patch, the angles within 0.015 rad; *worst_y the largest position
 * difference (mm). */
static void compare(const struct contact_table *t, const char *what, const struct profile *wheel,
                    const struct profile *rail, struct ref_case ref[2][NCASE], double r_nom, double b,
                    double *worst_y_out)
{
    double worst_y = 0, worst_a = 0, worst_in = 0;
    int same_patch = 1, angle_ok = 1;
    tap_diag("case  Y mm  roll mrad | side  ours y mm  angle | CONTACT y mm  angle | dy mm  da rad");
    for (int side = 0; side < 2; side++) {
        double sg = side ? 1.0 : -1.0;      /* field side in CONTACT's y (to the right) */
        for (int k = 0; k < NCASE; k++) {
            const struct ref_case *c = &ref[side][k];
            double phi = c->roll_rad, Y = c->y_mm * 1e-3;
            double ds = sg * (sg * b * cos(phi) - r_nom * sin(phi) + Y) - b;
            double dphi = -sg * phi;
            struct contact_geometry g;
            contact_table_lookup(t, ds, dphi, &g);
            double y_ours = sg * (b - t->offset_m + g.x_m) * 1e3, a_ours = -sg * g.angle_rad;
            /* the same patch: both points within CONTACT's approach of the direct minimum */
            struct profile w = {0};
            if (profile_rotated(&w, wheel, dphi) != 0) {
                ok(0, "out of memory");
                return;
            }
            double shift = t->offset_m + ds, gmin = INFINITY;
            for (double x = rail->s_m[0]; x <= rail->s_m[rail->n - 1]; x += 1e-6)
                gmin = fmin(gmin, gap(&w, rail, shift, x));
            double xc = sg * c->ycp_mm * 1e-3 - (b - t->offset_m);
            double in_c = gap(&w, rail, shift, xc) - gmin, in_o = gap(&w, rail, shift, g.x_m) - gmin;
            profile_release(&w);
            double app = c->approach_mm * 1e-3;
            same_patch &= in_c < app && in_o < app;
            worst_in = fmax(worst_in, fmax(in_c, in_o) / app);
            angle_ok &= fabs(a_ours - c->delta_rad) <= 0.015;
            worst_y = fmax(worst_y, fabs(y_ours - c->ycp_mm));
            worst_a = fmax(worst_a, fabs(a_ours - c->delta_rad));
            tap_diag("%3d %5.1f %7.3f | %s %9.3f %7.4f | %9.3f %7.4f | %6.3f %7.4f", k + 1, c->y_mm,
                     phi * 1e3, side ? "R" : "L", y_ours, a_ours, c->ycp_mm, c->delta_rad,
                     y_ours - c->ycp_mm, a_ours - c->delta_rad);
        }
    }
    ok(same_patch, "%s, every case: ours and CONTACT's contact point in one patch (gap above the "
       "minimum at most %.2f of CONTACT's approach); largest position difference %.3f mm",
       what, worst_in, worst_y);
    ok(angle_ok, "%s, every case: contact angle within 0.015 rad of CONTACT's (largest %.4f rad)",
       what, worst_a);
    *worst_y_out = worst_y;
}

int main(void)
{
    struct profile wheel = {0}, rail = {0};
    struct contact_table t = {0}, one = {0};
    struct ref_case ref[2][NCASE];
    if (access(DIR "MBench_S1002_v3.prw", R_OK) != 0 || access(DIR "mbench_a22_right.ref_out", R_OK) != 0)
        tap_skip_all(DIR " is absent: the benchmark is read from ../shared, never copied");
    ok(profile_load(&wheel, DIR "MBench_S1002_v3.prw") == RQ_OK
       && profile_load(&rail, DIR "MBench_UIC60_v3.prr") == RQ_OK,
       "S1002 (.prw) and UIC60 (.prr) read from the SIMPACK tables");
    int nl = read_ref(DIR "mbench_a22_left.ref_out", ref[0], NCASE);
    int nr = read_ref(DIR "mbench_a22_right.ref_out", ref[1], NCASE);
    ok(nl == NCASE && nr == NCASE, "CONTACT's 21 cases per wheel read (%d, %d)", nl, nr);
    if (nl != NCASE || nr != NCASE || wheel.n == 0 || rail.n == 0)
        goto done;
    /* The benchmark's set (mbench_a22_*.inp): gauge 1435 mm at 14 mm below the top,
     * flange backs 1360 mm apart, tape circle 70 mm from the back, the rail canted in
     * its profile (no cant added), nominal radius 460 mm. */
    struct contact_track trk = {.gauge_m = 1.435, .gauge_depth_m = 0.014, .back_to_back_m = 1.360,
                                .tape_to_back_m = 0.070, .cant_rad = 0.0,
                                .flange_zone_rad = 45.0 * M_PI / 180.0};
    const double r_nom = 0.460, b = 0.5 * trk.back_to_back_m + trk.tape_to_back_m;
    int rc = contact_table_build_track(&t, &wheel, &rail, &trk, r_nom, -0.030, 0.030, 601,
                                       CONTACT_TABLE_DPHI_MAX_RAD, CONTACT_TABLE_DPHI_POINTS);
    ok(rc == RQ_OK, "benchmark table built (%zu x %zu)", t.n_ds, t.n_dphi);
    if (rc != RQ_OK)
        goto done;
    /* CONTACT places the rail by the same gauge point: its rail origin lies at
     * 751.8726 - (-8.6600) = 760.5326 mm from the track centre (case 1, YCP(TR) - YCP(R)). */
    is_close(b - t.offset_m, 0.7605326, 2e-6, "rail placed at the gauge point as CONTACT places it");
    double worst_table = 0, worst_exact = 0;
    compare(&t, "table over (ds, dphi)", &wheel, &rail, ref, r_nom, b, &worst_table);
    if (contact_table_build_track(&one, &wheel, &rail, &trk, r_nom, -0.030, 0.030, 601, 0.0, 1) != RQ_OK ||
        contact_table_add_roll(&one, &wheel, &rail) != RQ_OK) {
        ok(0, "one-row table with its gap profiles built");
        goto done;
    }
    compare(&one, "gap-profile search (relative_roll = exact)", &wheel, &rail, ref, r_nom, b, &worst_exact);
    /* Centred (case 1), the issue's example: CONTACT -751.87 mm, 0.0290 rad. */
    struct contact_geometry g0;
    contact_table_lookup(&t, 0.0, 0.0, &g0);
    tap_diag("centred: ours %.2f mm, %.4f rad; CONTACT %.2f mm, %.4f rad",
             -(b - t.offset_m + g0.x_m) * 1e3, g0.angle_rad, ref[0][0].ycp_mm, ref[0][0].delta_rad);
done:
    contact_table_release(&t);
    contact_table_release(&one);
    profile_release(&wheel);
    profile_release(&rail);
    return tap_done();
}
