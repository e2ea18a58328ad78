/* test_model3d_numerics.c — the 3D model's numerics and its agreement with the 2D model:
 * at rest against the 2D cross-section model on El Centro and the 1 Hz sine (the same
 * vehicle), convergence of the raw and 0.05 s peaks at 300 km/h on the rigid and lumped
 * tracks when the tolerances are tightened, and CVODE against Zhai's explicit method. */
#include "solver.h"
#include "tap.h"
#include "solve3d.h"

#include <math.h>
#include <stdlib.h>

/* The paper's step 2 and the same vehicle: the 3D model at rest on the smooth track
 * against the 2D cross-section model (the paper's State C, the 3D car halved) under
 * the same motion: max Q/P, max dP/P, lift and relative lateral displacement within 3 %
 * (lift and relative lateral displacement below 0.01 mm, a bristle's elastic
 * deflection, compared absolutely), on El Centro (its first 10 s, with the real records)
 * and the five-cycle 1 Hz sine at 0.05, 0.1 and 0.3 g, flange contact included (the
 * wheels reach the gauge shoulder on the sine from 0.1 g and on El Centro at 0.3 g;
 * with the vertical component: test_model3d_vertical.c). */
static void test_against_2d(void)
{
    static const char *const recs[2] = {"records/elcentro-1940-ns.rec", "sine:5:1"};
    static const char *const durs[2] = {"duration_s=10", "duration_s=5"};
    static const double pga[3] = {0.05, 0.1, 0.3};
    const char *shared = getenv("RQ_SHARED");
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 3; j++) {
            if (i == 0 && !(shared && *shared)) {
                ok(1, "# SKIP El Centro at %g g: ../shared/records not found", pga[j]);
                continue;
            }
            struct peaks p3, p2;
            /* the 1 Hz sine at 0.3 g climbs the flange to 13.4 mm, across the root-to-flank
             * passage (models/README.md): under solver-10's gap law its raw max Q/P, one
             * sample of the passage, was converged in neither model and the 3D run at its
             * default atol took over 14 min of CPU; under the overlap law (solver-11) the
             * raw peaks agree within 0.01 % at the default tolerances (1.0433 / 1.0435) */
            int rc = solve_pair(recs[i], durs[i], pga[j], NULL, &p3, &p2);
            double q3 = p3.max_qp, q2 = p2.max_qp;
            double d[4] = {solve_rel_diff(q3, q2, 0),
                           solve_rel_diff(p3.max_unloading, p2.max_unloading, 0),
                           solve_rel_diff(p3.max_lift_mm, p2.max_lift_mm, 0.01),
                           solve_rel_diff(p3.max_rel_lat_mm, p2.max_rel_lat_mm, 0.01)};
            double worst = fmax(fmax(d[0], d[1]), fmax(d[2], d[3]));
            const char *name = i == 0 ? "El Centro" : "1 Hz sine";
            ok(rc == 0 && worst < 0.03, "%s at %g g at rest, 3D / 2D: max Q/P %.4f / %.4f, dP/P %.4f / %.4f, "
               "lift %.3f / %.3f mm, rel. lateral %.3f / %.3f mm (%.1f %% at most)", name, pga[j],
               q3, q2, p3.max_unloading, p2.max_unloading, p3.max_lift_mm, p2.max_lift_mm,
               p3.max_rel_lat_mm, p2.max_rel_lat_mm, 100 * worst);
        }
}

/* Convergence on the rigid track at 300 km/h (State A, class-6 track at +-4 mm, the
 * 2 Hz sine at 0.1 g): raw max Q/P and its 0.05 s value move less than 2 % when the
 * tolerances are tightened tenfold (rtol 1e-6 -> 1e-7, atol 1e-8 -> 1e-9 m). Without the
 * contact damping and the restarts at contact events the 0.05 s value moved 4.4 %. The
 * rigid track takes relative_roll = first_order (model3d.c, build_contact): only the
 * wheelset rolls there (below the 1 mrad bound here), and the table's cells spread the
 * passage of the flange contact from the root to the flank over 0.1 mm of lateral shift.
 * The exact search passes within ~10 um there (the flank valley is born at the passage),
 * and on this rigid track its flange impacts do not converge (0.05 s rule 0.140 / 0.296 /
 * 0.140 at rtol 1e-6 / 1e-7 / 1e-8 when measured); on the lumped track they do
 * (test_tolerance_kinds). At
 * 0.3 g, where the wheels lift and strike their flanges, the figures are printed: the
 * 0.05 s value converges, the raw peak (a sample in a flange impact with the tread
 * unloaded, P ~ 4 kN) moves by a few %. */
static void test_convergence(void)
{
    static const char *const pga[2] = {"pga_g=0.1", "pga_g=0.3"};
    for (int i = 0; i < 2; i++) {
        struct peaks a, b;
        int rc = solve(&a, "state=A", "speed_kmh=300", "seed=1", "record=sine:5:2", pga[i], "duration_s=2",
                       "irregularity_peak_mm=4", "track=rigid", "rtol=1e-6", "atol=1e-8", NULL);
        rc |= solve(&b, "state=A", "speed_kmh=300", "seed=1", "record=sine:5:2", pga[i], "duration_s=2",
                    "irregularity_peak_mm=4", "track=rigid", "rtol=1e-7", "atol=1e-9", NULL);
        double d_raw = fabs(a.max_qp / b.max_qp - 1), d_005 = fabs(a.max_qp_005 / b.max_qp_005 - 1);
        if (i == 0)
            ok(rc == 0 && d_raw < 0.02 && d_005 < 0.02,
               "rigid track, 300 km/h, 0.1 g: max Q/P %.4f / %.4f (%.2f %%), 0.05 s rule %.4f / %.4f "
               "(%.2f %%) at rtol 1e-6 / 1e-7", a.max_qp, b.max_qp, 100 * d_raw, a.max_qp_005,
               b.max_qp_005, 100 * d_005);
        else
            printf("# note: rigid track, 300 km/h, 0.3 g (flange impacts): max Q/P %.4f / %.4f (%.2f %%), "
                   "0.05 s rule %.4f / %.4f (%.2f %%) at rtol 1e-6 / 1e-7\n", a.max_qp, b.max_qp,
                   100 * d_raw, a.max_qp_005, b.max_qp_005, 100 * d_005);
    }
}

/* The default tolerances per state kind (solver_3d.c: 1e-8 m on the vehicle, ten times
 * that on the rails and on the wheelsets' spin rates) and BDF order 2 on the lumped track
 * at 300 km/h against rtol 1e-7 / atol 1e-9: the 0.05 s rule and Delta P / Pbar within
 * 1 %, the raw peak (an impact's) within the 2 % of tenfold tighter tolerances (issue 9,
 * item 7; 1.02 % at order 2, 0.72 % at order 5). */
static void test_tolerance_kinds(void)
{
    struct peaks a, b;
    int rc = solve(&a, "state=A", "speed_kmh=300", "seed=1", "record=sine:5:2", "pga_g=0.1",
                   "duration_s=2", "irregularity_peak_mm=4", "track=lumped", NULL);
    rc |= solve(&b, "state=A", "speed_kmh=300", "seed=1", "record=sine:5:2", "pga_g=0.1",
                "duration_s=2", "irregularity_peak_mm=4", "track=lumped", "rtol=1e-7", "atol=1e-9", NULL);
    double d_raw = fabs(a.max_qp / b.max_qp - 1), d_005 = fabs(a.max_qp_005 / b.max_qp_005 - 1);
    double d_unl = fabs(a.max_unloading / b.max_unloading - 1);
    ok(rc == 0 && d_raw < 0.02 && d_005 < 0.01 && d_unl < 0.01,
       "lumped track, 300 km/h, 0.1 g, default tolerances per state kind against rtol 1e-7 / atol "
       "1e-9: max Q/P %.4f / %.4f (%.2f %%), 0.05 s rule %.4f / %.4f (%.2f %%), Delta P / Pbar "
       "%.4f / %.4f (%.2f %%); %.0f / %.0f steps", a.max_qp, b.max_qp, 100 * d_raw, a.max_qp_005,
       b.max_qp_005, 100 * d_005, a.max_unloading, b.max_unloading, 100 * d_unl, a.steps, b.steps);
}

/* The two integrators on the same irregular-track earthquake run. */
static void test_integrators(void)
{
    struct peaks cv, zh;
    /* rtol 1e-7: with the forces at the contact points the default 1e-6 is 0.2 % off
     * here (0.10974 against 0.10997 at 1e-8) */
    int rc = solve(&cv, "state=A", "speed_kmh=200", "seed=2", "record=sine:5:2", "pga_g=0.1",
                   "duration_s=2", "irregularity_peak_mm=4", "rtol=1e-7", "atol=1e-9", NULL);
    rc |= solve(&zh, "state=A", "speed_kmh=200", "seed=2", "record=sine:5:2", "pga_g=0.1",
                "duration_s=2", "irregularity_peak_mm=4", "integrator=zhai", "dt_s=2e-5", NULL);
    double d = fabs(cv.max_qp - zh.max_qp) / zh.max_qp, e = fabs(cv.max_p_kn - zh.max_p_kn) / zh.max_p_kn;
    ok(rc == 0 && d < 1e-3 && e < 1e-3,
       "CVODE and Zhai (dt 20 us) agree: max Q/P %.5f / %.5f, max P %.3f / %.3f kN", cv.max_qp,
       zh.max_qp, cv.max_p_kn, zh.max_p_kn);
}

int main(void)
{
    test_integrators();
    test_convergence();
    test_tolerance_kinds();
    test_against_2d();
    return tap_done();
}
