/* test_model3d_vertical.c — the 3D model under the vertical component of the ground
 * motion (model3d.h ground_z, solver.h solver_keys_vertical, as the 2D model's):
 *  - the base force of a vertical ground acceleration a_z is -m a_z on every vertical
 *    DOF of the vehicle (car body, bogies, wheelsets) and of the lumped rail sections,
 *    on no other DOF, and none on the rigid track's rails (they move with the base);
 *    summed, -(vehicle mass + rail sections' mass) a_z;
 *  - hand calculation: a slow vertical base motion alone is a change of the effective
 *    gravity to g + a_z, so at rest every wheel load is P = Pbar (1 + a_z / g) (the
 *    vehicle's vertical equilibrium; the rail sections lie below the contact, and the
 *    track's flexibility and the Hertz contact move the wheels, not the loads); checked
 *    on the rigid and the lumped track with a one-cycle 0.02 Hz sine at 0.05 g, from 5 s
 *    (past the start's transient) within 0.2 % of the change (the car body's bounce,
 *    0.85 Hz, amplifies it by (0.02 / 0.85)^2 = 6e-4; measured 0.042 %);
 *  - at rest the 3D model and the 2D model (the 3D car halved) under El Centro Array #9
 *    180 + UP (NGA-West2 RSN6, the real bidirectional case; its first 10 s, with the
 *    real records): max Q/P and Delta P / Pbar within the 3 % of test_model3d.c's
 *    horizontal comparison. */
#include "error.h"
#include "integrator.h"
#include "job.h"
#include "model3d.h"
#include "model3d_static.h"
#include "record.h"
#include "solver.h"
#include "tap.h"
#include "solve3d.h"

#include <stdlib.h>
#include <string.h>

static int load(struct model3d *m, struct kvfile *kv, const char *track)
{
    struct model3d_options opt = {.track = track, .dampers = 1, .creep = 1};
    memset(kv, 0, sizeof *kv);
    return kvfile_read(kv, "models/crh-3d.params") < 0 ? -1 : model3d_init(m, kv, &opt);
}

static int is_vertical_dof(int i, int lumped)
{
    if (i < MODEL3D_VEHICLE_DOF)
        return i % MODEL3D_DOF_PER_BODY == MODEL3D_Z;
    return lumped && (i - MODEL3D_VEHICLE_DOF) % MODEL3D_RAIL_DOF_PER_WHEEL == 1;
}

static void test_base_force(void)
{
    static const char *const tracks[2] = {"rigid", "lumped"};
    for (int k = 0; k < 2; k++) {
        struct kvfile kv;
        struct model3d m;
        double y[MODEL3D_NY], f0[MODEL3D_NQ], f1[MODEL3D_NQ];
        int lumped = k == 1, rc = load(&m, &kv, tracks[k]), ready = rc == 0;
        if (rc == 0)
            rc = model3d_static_solve(&m, y, NULL);
        double az = 1.5, worst = 0, sum = 0, rails = 0;
        if (rc == 0) {
            model3d_forces(&m, 0, y, 0.0, 0.0, f0, NULL, NULL);
            model3d_forces(&m, 0, y, 0.0, az, f1, NULL, NULL);
            for (int i = 0; i < MODEL3D_NQ; i++) {
                double want = is_vertical_dof(i, lumped) ? -m.mass[i] * az : 0.0;
                worst = fmax(worst, fabs(f1[i] - f0[i] - want));
                sum += f1[i] - f0[i];
            }
            for (int w = 0; w < MODEL3D_WHEELS && lumped; w++)
                rails += m.mass[MODEL3D_RAIL_DOF(w, 1)];
        }
        double mass = ready ? m.vehicle_weight_n / RQ_G_M_S2 : NAN, hand = -(mass + rails) * az;
        ok(rc == 0 && worst < 1e-6 && fabs(sum / hand - 1) < 1e-12,
           "%s track: a_z = %g m/s^2 adds -m a_z on every vertical DOF and none else (%.1e N off); "
           "%.1f N in all against -(vehicle %.0f kg + rail sections %.1f kg) a_z", tracks[k], az,
           worst, sum, mass, rails);
        if (ready)
            model3d_release(&m);
        kvfile_release(&kv);
    }
}

/* ---- quasi-static wheel loads -------------------------------------------------------- */

struct loads {
    const struct model3d *m;
    double t_from, worst;       /* max |P / Pbar - 1 - a_z / g| over the wheels, t >= t_from */
    double p_max, p_min, pbar;  /* kN */
};

static int rhs(double t, const double *y, double *ydot, void *user)
{
    const struct loads *o = user;
    model3d_eval(o->m, t, y, ydot, NULL);
    return 0;
}

static int loads_sample(double t, const double *y, void *user)
{
    struct loads *o = user;
    struct model3d_wheel wh[MODEL3D_WHEELS];
    model3d_eval(o->m, t, y, NULL, wh);
    double g = record_accel_scaled_at(o->m->ground_z, o->m->ground_z_factor, t) / RQ_G_M_S2;
    for (int w = 0; w < MODEL3D_WHEELS && t >= o->t_from; w++) {
        double p = wh[w].p_n / o->m->static_wheel_load_n;
        o->worst = fmax(o->worst, fabs(p - 1 - g));
        o->p_max = fmax(o->p_max, 1e-3 * wh[w].p_n);
        o->p_min = fmin(o->p_min, 1e-3 * wh[w].p_n);
    }
    return 0;
}

/* At rest on track 'track' under the vertical motion a_z = a_g_z g sin(2 pi 0.02 t) alone
 * (one cycle, 50 s), from the static equilibrium. */
static int vertical_alone(const char *track, double a_g_z, struct loads *o)
{
    struct kvfile kv;
    struct model3d m;
    struct record rec = {0};
    struct record_options ropt = {0};
    static double y[MODEL3D_NY], atol[MODEL3D_NY], typical[MODEL3D_NY];
    static int col_ptr[MODEL3D_NY + 1], row_idx[MODEL3D_NY * MODEL3D_NY];
    int nnz, rc = load(&m, &kv, track), ready = rc == 0;
    if (rc == 0)
        rc = model3d_static_solve(&m, y, NULL);
    if (rc == 0)
        rc = record_load(&rec, "sine:1:0.02", &ropt);
    if (rc == 0) {
        m.ground_z = &rec;
        m.ground_z_factor = a_g_z * RQ_G_M_S2;     /* the sine's peak is 1 m/s^2 */
        model3d_pattern(col_ptr, row_idx, &nnz, NULL);
        model3d_scales(1e-8, atol, typical);     /* solver_3d.c's default on the vehicle */
        struct integrator_system sys = {.n = MODEL3D_NY, .n_q = MODEL3D_NQ, .rhs = rhs,
                                        .col_ptr = col_ptr, .row_idx = row_idx, .nnz = nnz,
                                        .atol = atol, .typical = typical, .user = o};
        /* BDF2, A-stable (integrator.h): at CVODE's order 5 the rigid track's 197 Hz
         * wheelset bounce on its Hertz contacts rings under this slow motion (max P 60.5
         * kN against the hand 57.7), which is the solver's matter, not the load's */
        struct integrator_options io = {.t0 = 0, .t_end = 50, .rtol = 1e-6, .sample_dt_s = 5e-3,
                                        .max_step_s = 0.01, .max_order = 2,
                                        .sample = loads_sample, .sample_user = o};
        struct integrator_stats st;
        *o = (struct loads){.m = &m, .t_from = 5, .p_max = -INFINITY, .p_min = INFINITY,
                            .pbar = 1e-3 * m.static_wheel_load_n};
        rc = integrator_cvode_run(&sys, &io, y, &st);
    }
    record_release(&rec);
    if (ready)
        model3d_release(&m);
    kvfile_release(&kv);
    return rc;
}

static void test_quasi_static(void)
{
    static const char *const tracks[2] = {"rigid", "lumped"};
    double a = 0.05;
    for (int k = 0; k < 2; k++) {
        struct loads o = {0};
        int rc = vertical_alone(tracks[k], a, &o);
        ok(rc == 0 && o.worst < 0.002 * a,
           "%s track, at rest, a 0.02 Hz vertical sine of %g g alone: every wheel load P = Pbar (1 + a_z / g) "
           "within %.3f %% of the change (max P %.3f kN, min P %.3f kN, hand %.3f / %.3f)", tracks[k], a,
           100 * o.worst / a, o.p_max, o.p_min, o.pbar * (1 + a), o.pbar * (1 - a));
    }
}

/* ---- against the 2D model ------------------------------------------------------------- */

static void test_against_2d_vertical(void)
{
    static const double pga[3] = {0.05, 0.1, 0.3};
    const char *shared = getenv("RQ_SHARED");
    for (int j = 0; j < 3; j++) {
        if (!(shared && *shared)) {
            ok(1, "# SKIP El Centro RSN6 180 + UP at %g g: ../shared/records not found", pga[j]);
            continue;
        }
        struct peaks p3, p2;
        int rc = solve_pair("records/elcentro-1940-rsn6-180.rec", "duration_s=10", pga[j],
                            "vertical=records/elcentro-1940-rsn6-up.rec", &p3, &p2);
        double d[2] = {solve_rel_diff(p3.max_qp, p2.max_qp, 0),
                       solve_rel_diff(p3.max_unloading, p2.max_unloading, 0)};
        double worst = fmax(d[0], d[1]);
        ok(rc == 0 && worst < 0.03, "El Centro RSN6 180 + UP at %g g at rest, 3D / 2D: max Q/P %.4f / %.4f, "
           "dP/P %.4f / %.4f, max P %.2f / %.2f kN, min P %.2f / %.2f kN (%.1f %% at most)", pga[j],
           p3.max_qp, p2.max_qp, p3.max_unloading, p2.max_unloading, p3.max_p_kn, p2.max_p_kn,
           p3.min_p_kn, p2.min_p_kn, 100 * worst);
    }
}

int main(void)
{
    test_base_force();
    test_quasi_static();
    test_against_2d_vertical();
    return tap_done();
}
