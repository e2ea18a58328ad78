/* test_model3d_dynamics.c — the 3D vehicle's suspension, stops and friction, and whole
 * runs on a smooth track (test_model3d.c has the static wheel loads, the running
 * wheelsets, stability, the profile and the bounce and pitch): the car body's lower
 * sway-roll mode and its quasi-static lean against a hand calculation, the rubber bump
 * stop, at rest the bristle law's stick and slip and its blend with creep continuous in
 * speed, speed (in)dependence on a smooth track under the 0.3 g sine, the States A, B, C
 * figures for A ~ B + C, and the zeros of model3d_pattern. Each run is a few simulated
 * seconds. */
#include "integrator.h"
#include "job.h"
#include "model3d.h"
#include "model3d_static.h"
#include "solver.h"
#include "model3d_test.h"
#include "tap.h"
#include "solve3d.h"

#include <lapacke.h>

#include <math.h>
#include <string.h>

/* ---- the car body's sway and roll against a hand calculation ----------------------------- */

#define SUB_N (3 * MODEL3D_DOF_PER_BODY)    /* car body and both bogie frames */

/* K of the car body and bogies (wheelsets and rails held at the static equilibrium),
 * from central differences of the model's forces, symmetrised; *asym its relative
 * asymmetry. */
static void sub_stiffness(struct model3d *m, const double *y0, double *k, double *asym)
{
    static double y[MODEL3D_NY];
    double fp[MODEL3D_NQ], fm[MODEL3D_NQ], kmax = 0;
    *asym = 0;
    for (int j = 0; j < SUB_N; j++) {
        memcpy(y, y0, sizeof y);
        y[j] += 1e-7;
        model3d_forces(m, 0, y, 0.0, 0.0, fp, NULL, NULL);
        y[j] -= 2e-7;
        model3d_forces(m, 0, y, 0.0, 0.0, fm, NULL, NULL);
        for (int i = 0; i < SUB_N; i++)
            k[i * SUB_N + j] = -(fp[i] - fm[i]) / 2e-7;
    }
    for (int i = 0; i < SUB_N * SUB_N; i++)
        kmax = fmax(kmax, fabs(k[i]));
    for (int i = 0; i < SUB_N; i++)
        for (int j = 0; j < i; j++) {
            *asym = fmax(*asym, fabs(k[i * SUB_N + j] - k[j * SUB_N + i]) / kmax);
            k[i * SUB_N + j] = k[j * SUB_N + i] = 0.5 * (k[i * SUB_N + j] + k[j * SUB_N + i]);
        }
}

/* The hand calculation: half the car body (y_c, phi_c) on one bogie frame (y_b, phi_b)
 * whose wheelsets are held, both bogies moving alike. With a = h_c - h_s, e = h_s - h_b,
 * c = h_b - h_p, the air springs' shear Ds = y_c + a phi_c - y_b + e phi_b and the axle
 * boxes' Dp = y_b + c phi_b (small rotations, z up, roll lifting the left side):
 *   2 V = Ky Ds^2 + Kps (phi_c - phi_b)^2 + Kyp Dp^2 + Kpp phi_b^2
 *         - Wc a phi_c^2 - (Wc e + Wp c) phi_b^2,
 *         + 2 Wc phi_b Ds,
 * Ky = 2 k_sy, Kps = 2 k_sz b_s^2, Kyp = 4 k_py, Kpp = 4 k_pz b_p^2, Wc = m_c g / 2 on
 * the air springs, Wp = (m_c / 2 + m_b) g on the axle boxes; the last three terms are
 * the gravitational (preload) stiffness of the raised masses (gravity = 0 drops them),
 * the last one that of the air springs' preload carried in the frame of their seat,
 * the bogie: the car body's weight, shifted by the shear Ds, rolls the bogie.
 * M = diag(m_c / 2, I_c / 2, m_b, I_b). Fills k and mm (4 x 4, row major). */
static int hand_sway_roll(const struct kvfile *kv, double gravity, double k[16], double mm[16])
{
    static const char *const keys[] = {
        "car_body_mass_kg", "car_body_roll_inertia_kg_m2", "bogie_mass_kg", "bogie_roll_inertia_kg_m2",
        "secondary_lateral_stiffness_n_per_m", "secondary_vertical_stiffness_n_per_m",
        "secondary_semi_spacing_m", "primary_lateral_stiffness_n_per_m",
        "primary_vertical_stiffness_n_per_m", "primary_semi_spacing_m", "car_body_cg_height_m",
        "secondary_height_m", "bogie_cg_height_m", "primary_height_m"};
    double v[14];
    for (int i = 0; i < 14; i++)
        if (kvfile_get_double(kv, keys[i], &v[i], 1) < 0)
            return -1;
    double mc = v[0], ic = v[1], mb = v[2], ib = v[3];
    double ky = 2 * v[4], kps = 2 * v[5] * v[6] * v[6], kyp = 4 * v[7], kpp = 4 * v[8] * v[9] * v[9];
    double a = v[10] - v[11], e = v[11] - v[12], c = v[12] - v[13];
    double wc = gravity * mc / 2, wp = gravity * (mc / 2 + mb);
    double gs[4] = {1, a, -1, e}, gp[4] = {0, 0, 1, c}, gr[4] = {0, 1, 0, -1};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            k[4 * i + j] = ky * gs[i] * gs[j] + kyp * gp[i] * gp[j] + kps * gr[i] * gr[j];
            mm[4 * i + j] = 0;
        }
    k[15] += kpp;
    k[5] -= wc * a;
    k[15] -= wc * e + wp * c;
    for (int i = 0; i < 4; i++) {
        k[4 * i + 3] += wc * gs[i];
        k[12 + i] += wc * gs[i];
    }
    mm[0] = mc / 2;
    mm[5] = ic / 2;
    mm[10] = mb;
    mm[15] = ib;
    return 0;
}

/* Lowest frequency (Hz) of K x = w^2 M x (n x n, row major; destroyed). */
static double lowest_hz(int n, double *k, double *mm)
{
    double lambda[SUB_N];
    if (LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', n, k, n, mm, n, lambda) != 0)
        return NAN;
    return sqrt(lambda[0]) / (2 * M_PI);
}

/* The lower sway-roll mode of the car body (the lowest mode of car body and bogies on
 * held wheelsets) and its quasi-static lean under a steady lateral acceleration of
 * 0.05 g (K x = -M iota a: the car body's roll relative to the track), the model
 * against the hand calculation with and without the gravitational stiffness. */
static void test_sway_roll(void)
{
    struct kvfile kv;
    struct model3d m;
    struct model3d_options opt = {.dampers = 0, .creep = 0};
    static double y0[MODEL3D_NY], k[SUB_N * SUB_N], mm[SUB_N * SUB_N];
    double kh[16], mh[16], asym;
    if (model3d_test_load(&m, &kv, &opt) < 0 || model3d_static_solve(&m, y0, NULL) < 0 ||
        hand_sway_roll(&kv, RQ_G_M_S2, kh, mh) < 0) {
        ok(0, "model");
        return;
    }
    sub_stiffness(&m, y0, k, &asym);
    /* quasi-static lean first (k is destroyed by the eigensolver) */
    double a_y = 0.05 * RQ_G_M_S2, x[SUB_N], xh[4];
    for (int i = 0; i < SUB_N; i++)
        x[i] = i % MODEL3D_DOF_PER_BODY == MODEL3D_Y ? -m.mass[i] * a_y : 0.0;
    static double kc[SUB_N * SUB_N];
    memcpy(kc, k, sizeof kc);
    int piv[SUB_N], piv4[4];
    double khc[16];
    memcpy(khc, kh, sizeof khc);
    for (int i = 0; i < 4; i++)
        xh[i] = i % 2 == 0 ? -mh[5 * i] * a_y : 0.0;
    int rc = LAPACKE_dgesv(LAPACK_ROW_MAJOR, SUB_N, 1, kc, SUB_N, piv, x, 1);
    rc |= LAPACKE_dgesv(LAPACK_ROW_MAJOR, 4, 1, khc, 4, piv4, xh, 1);
    double lean = x[MODEL3D_ROLL], lean_h = xh[1];
    for (int i = 0; i < SUB_N; i++)
        mm[i * SUB_N + i] = m.mass[i];
    double f = lowest_hz(SUB_N, k, mm), fh = lowest_hz(4, kh, mh);
    hand_sway_roll(&kv, 0.0, kh, mh);
    double f0 = lowest_hz(4, kh, mh);
    ok(asym < 1e-6, "car body and bogies: K symmetric to %.1e (the preloads at rotated points)", asym);
    ok(fabs(f / fh - 1) < 0.02, "lower sway-roll mode %.4f Hz, hand calculation %.4f Hz (%+.2f %%; "
       "%.4f Hz without m g h)", f, fh, 100 * (f / fh - 1), f0);
    ok(rc == 0 && fabs(lean / lean_h - 1) < 0.02, "quasi-static lean at 0.05 g: car body roll %.3f mrad, "
       "hand calculation %.3f mrad (%+.2f %%)", lean * 1e3, lean_h * 1e3, 100 * (lean / lean_h - 1));
    model3d_release(&m);
    kvfile_release(&kv);
}

/* The rubber bump stop (as the 2D model's): F = max(0, k e + k3 e^3 + c de/dt) beyond the
 * clearance; bump_stop = none removes it. */
static void test_bump_stop(void)
{
    struct kvfile kv;
    struct model3d m;
    static double y[MODEL3D_NY];
    if (model3d_test_load(&m, &kv, NULL) < 0) {
        ok(0, "model");
        return;
    }
    double e = 0.005, push[3], rate[3] = {0.1, 0.0, -2.0};
    for (int i = 0; i < 3; i++) {
        memset(y, 0, sizeof y);
        y[MODEL3D_Y] = m.stop_clearance_m + e;      /* the car body over both bogies */
        y[MODEL3D_NQ + MODEL3D_Y] = rate[i];
        push[i] = model3d_stop_force(&m, 0, y);
    }
    double elastic = m.stop_k_n_per_m * e + m.stop_k3_n_per_m3 * e * e * e;
    ok(fabs(push[0] - (elastic + 0.1 * m.stop_c_ns_per_m)) < 1e-6 * elastic && fabs(push[1] - elastic) < 1e-9 &&
       push[2] == 0.0, "rubber stop at 5 mm: %.2f kN closing at 0.1 m/s, %.2f kN at rest, %.2f kN opening "
       "at 2 m/s (pushing only; c = %.1f kN s/m)", push[0] * 1e-3, push[1] * 1e-3, push[2] * 1e-3,
       m.stop_c_ns_per_m * 1e-3);
    model3d_release(&m);
    struct model3d_options opt = {.bump_stop = "none", .dampers = 1, .creep = 1};
    if (model3d_init(&m, &kv, &opt) < 0) {
        ok(0, "model without a stop");
        return;
    }
    ok(model3d_stop_force(&m, 0, y) == 0.0 && model3d_stop_force(&m, 1, y) == 0.0,
       "bump_stop = none: no stop force at any travel");
    model3d_release(&m);
    kvfile_release(&kv);
}

/* ---- low speed: the bristle law, and its blend with creep ---------------------------------- */

struct stick_obs {
    const struct model3d *m;
    double t_from, ds0, ds_drift, ratio_max, ratio_sliding;
    int sliding;
};

static int stick_sample(double t, const double *y, void *user)
{
    struct stick_obs *o = user;
    struct model3d_wheel wh[MODEL3D_WHEELS];
    model3d_eval(o->m, t, y, NULL, wh);
    if (t < o->t_from)
        return 0;
    if (isnan(o->ds0))
        o->ds0 = wh[0].ds_m;
    o->ds_drift = fmax(o->ds_drift, fabs(wh[0].ds_m - o->ds0));
    for (int w = 0; w < MODEL3D_WHEELS; w++) {
        double n = wh[w].normal_n[0] + wh[w].normal_n[1];
        double r = n > 0 ? hypot(wh[w].creep_x_n, wh[w].creep_t_n) / (o->m->mu * n) : 0;
        o->ratio_max = fmax(o->ratio_max, r);
        if (wh[w].sliding) {
            o->sliding = 1;
            o->ratio_sliding = fmax(o->ratio_sliding, r);
        }
    }
    return 0;
}

/* At rest under a steady lateral ground acceleration a (faded in over 1 s, then held),
 * dampers on, on the params file's track or the named one: observed from t_from to
 * t_end. */
static int steady_push(double a_g, double t_end, const char *track, struct stick_obs *o)
{
    static double accel[401];
    struct record rec = {.npts = 401, .dt_s = 0.01, .accel_m_s2 = accel};
    for (int i = 0; i < 401; i++) {
        double u = fmin(1.0, i * 0.01);
        accel[i] = a_g * RQ_G_M_S2 * u * u * (3 - 2 * u);
    }
    struct kvfile kv;
    struct model3d m;
    static double y[MODEL3D_NY];
    struct model3d_options opt = {.track = track, .dampers = 1, .creep = 1};
    if (model3d_test_load(&m, &kv, &opt) < 0 || model3d_static_solve(&m, y, NULL) < 0)
        return -1;
    m.ground = &rec;
    struct integrator_system sys = model3d_test_system(&m, 1e-8);
    struct integrator_options io = {.t0 = 0, .t_end = t_end, .rtol = 1e-6, .sample_dt_s = 1e-3,
                                    .sample = stick_sample, .sample_user = o};
    struct integrator_stats st;
    o->m = &m;
    o->ds0 = NAN;
    int rc = integrator_cvode_run(&sys, &io, y, &st);
    model3d_release(&m);
    kvfile_release(&kv);
    return rc;
}

static void test_stick_slip(void)
{
    struct stick_obs lo = {.t_from = 1.5}, hi = {.t_from = 0};
    int rc = steady_push(0.1, 4.0, NULL, &lo);
    ok(rc == 0 && !lo.sliding && lo.ds_drift < 2e-5,
       "at rest under a steady 0.1 g: every contact sticks (largest |T| %.2f mu N), wheel 1 moves %.1f um "
       "over its rail from 1.5 to 4 s (no drift)", lo.ratio_max, lo.ds_drift * 1e6);
    /* 2.5 s: the wheels slide from ~1 s. On the rigid track: on the lumped one the rails
     * roll with the wheels pressed against them, which the friction law does not need
     * (and the exact relative roll makes slow to integrate: over 5 min of CPU) */
    rc = steady_push(0.5, 2.5, "rigid", &hi);
    ok(rc == 0 && hi.sliding && hi.ratio_sliding > 0.999 && hi.ratio_max < 1 + 1e-9,
       "at rest under a steady 0.5 g: the contacts slide at mu N (largest |T| while sliding %.4f mu N, "
       "never above: %.6f)", hi.ratio_sliding, hi.ratio_max);
}

/* The tangential force of one loaded wheel at a fixed state (a lateral slip of 1 mm/s
 * and strained bristles) as the running speed crosses the blend band: continuous. */
static void test_blend_continuous(void)
{
    struct kvfile kv;
    struct model3d m;
    static double y[MODEL3D_NY];
    if (model3d_test_load(&m, &kv, NULL) < 0 || model3d_static_solve(&m, y, NULL) < 0) {
        ok(0, "model");
        return;
    }
    y[MODEL3D_NQ + MODEL3D_DOF_PER_BODY * MODEL3D_WHEELSET_0 + MODEL3D_Y] = 1e-3;
    for (int d = 0; d < 2; d++)
        y[MODEL3D_BRISTLE(0, 0, d)] = 3e-6;
    double f[MODEL3D_NQ], prev = NAN, jump = 0, edge = 0, lo = m.creep_blend_low_m_s;
    double hi = m.creep_blend_high_m_s, mu_n = NAN;
    struct model3d_wheel wh[MODEL3D_WHEELS];
    for (double V = lo - 0.1; V <= hi + 0.1; V += 1e-3) {
        m.speed_m_s = V;
        model3d_forces(&m, 0, y, 0, 0, f, NULL, wh);
        double t = wh[0].creep_t_n;
        mu_n = m.mu * wh[0].normal_n[0];
        if (!isnan(prev))
            jump = fmax(jump, fabs(t - prev));
        prev = t;
    }
    for (int e = 0; e < 2; e++) {     /* either side of each edge */
        double V = e == 0 ? lo : hi, t[2];
        for (int k = 0; k < 2; k++) {
            m.speed_m_s = V + (k == 0 ? -1e-9 : 1e-9);
            model3d_forces(&m, 0, y, 0, 0, f, NULL, wh);
            t[k] = wh[0].creep_t_n;
        }
        edge = fmax(edge, fabs(t[1] - t[0]));
    }
    ok(edge < 1e-6 * mu_n && jump < 0.01 * mu_n,
       "tangential force continuous in V across the %.0f-%.0f m/s band: %.2g N at its edges, largest "
       "step %.3g mu N per mm/s", lo, hi, edge, jump / mu_n);
    model3d_release(&m);
    kvfile_release(&kv);
}

/* The paper (Figs. 10-13): on a smooth track under the 0.3 g five-cycle sine, speed
 * barely changes the wheel-rail response. Here the wheelsets' own lateral dynamics
 * (creep damping falls as 1/V: test_model3d.c, test_lateral_decay) add to the
 * response: the stated tolerance on the 0.05 s Q/P is 35 %. */
static void test_speed_smooth_sine(void)
{
    struct peaks a, b;
    int rc = solve(&a, "state=C", "speed_kmh=100", "record=sine:5:2", "pga_g=0.3", "duration_s=3", NULL);
    rc |= solve(&b, "state=C", "speed_kmh=300", "record=sine:5:2", "pga_g=0.3", "duration_s=3", NULL);
    double d = fabs(a.max_qp_005 - b.max_qp_005) / fmax(a.max_qp_005, b.max_qp_005);
    ok(rc == 0 && d < 0.35, "smooth track, 0.3 g 2 Hz sine: Q/P (0.05 s) %.3f at 100 km/h, %.3f at 300 km/h (%.0f %% apart, tolerance 35 %%)",
       a.max_qp_005, b.max_qp_005, 100 * d);
    printf("# note: smooth track, 0.3 g sine, 100 / 300 km/h: max Q %.1f / %.1f kN, max P %.1f / %.1f kN, "
           "lift %.2f / %.2f mm, rel. lateral %.2f / %.2f mm, raw Q/P %.3f / %.3f\n",
           a.max_q_kn, b.max_q_kn, a.max_p_kn, b.max_p_kn, a.max_lift_mm, b.max_lift_mm,
           a.max_rel_lat_mm, b.max_rel_lat_mm, a.max_qp, b.max_qp);
}

/* States A, B, C at 300 km/h under a 0.1 g sine (the records are not needed), on the
 * class-6 track at the paper's +-4 mm (jobs/table6.campaign): the Table 6 figures of
 * this model. */
static void test_superposition(void)
{
    struct peaks a, b, c;
    int rc = solve(&a, "state=A", "speed_kmh=300", "seed=1", "record=sine:5:2", "pga_g=0.1", "duration_s=3",
                   "irregularity_peak_mm=4", NULL);
    rc |= solve(&b, "state=B", "speed_kmh=300", "seed=1", "duration_s=3", "irregularity_peak_mm=4", NULL);
    rc |= solve(&c, "state=C", "speed_kmh=300", "record=sine:5:2", "pga_g=0.1", "duration_s=3", NULL);
    ok(rc == 0 && isfinite(a.max_qp_005) && isfinite(b.max_qp_005) && isfinite(c.max_qp_005),
       "States A, B, C run");
    printf("# note: 0.1 g 2 Hz sine, 300 km/h, seed 1, 3 s: Q/P (0.05 s) A %.3f, B %.3f, C %.3f, B + C %.3f; "
           "dP/P A %.3f, B %.3f, C %.3f, B + C %.3f\n", a.max_qp_005, b.max_qp_005, c.max_qp_005,
           b.max_qp_005 + c.max_qp_005, a.max_unloading, b.max_unloading, c.max_unloading,
           b.max_unloading + c.max_unloading);
}

/* model3d_pattern's zeros mark only entries the right-hand side does not depend on: on the
 * lumped track at 300 km/h, every state moved off equilibrium (suspension, creep, the
 * bristles, the rails' pads all acting), each column perturbed alone leaves the marked
 * rows' values the same bits; and leaving the marked entries out colours the FD
 * Jacobian's columns into fewer groups. */
static void test_pattern_zeros(void)
{
    struct kvfile kv;
    struct model3d m;
    static int col_ptr[MODEL3D_NY + 1], row_idx[MODEL3D_NY * MODEL3D_NY], colour[MODEL3D_NY];
    static unsigned char zero[MODEL3D_NY * MODEL3D_NY];
    double y0[MODEL3D_NY], y[MODEL3D_NY], f0[MODEL3D_NY], f1[MODEL3D_NY];
    struct model3d_options opt = {.track = "lumped", .dampers = 1, .creep = 1};
    if (model3d_test_load(&m, &kv, &opt) < 0 || model3d_static_solve(&m, y0, NULL) < 0) {
        ok(0, "model");
        return;
    }
    m.speed_m_s = 300 / 3.6;
    for (int i = 0; i < MODEL3D_NY; i++)   /* a state off equilibrium, every DOF moved */
        y0[i] += (i < MODEL3D_NQ ? 2e-4 : i < 2 * MODEL3D_NQ ? 2e-3 : 1e-6) * sin(1.7 * i + 0.3);
    int nnz, marked = 0, moved = 0;
    model3d_pattern(col_ptr, row_idx, &nnz, zero);
    model3d_eval(&m, 0, y0, f0, NULL);
    for (int j = 0; j < MODEL3D_NY; j++) {
        memcpy(y, y0, sizeof y);
        y[j] += fmax(fabs(y0[j]), 1e-4) * 1e-3;
        model3d_eval(&m, 0, y, f1, NULL);
        for (int k = col_ptr[j]; k < col_ptr[j + 1]; k++)
            if (zero[k]) {
                marked++;
                moved += memcmp(&f0[row_idx[k]], &f1[row_idx[k]], sizeof(double)) != 0;
            }
    }
    int all = integrator_cvode_colour(MODEL3D_NY, col_ptr, row_idx, NULL, colour);
    int fewer = integrator_cvode_colour(MODEL3D_NY, col_ptr, row_idx, zero, colour);
    ok(marked > 0 && moved == 0, "pattern zeros: %d entries marked, %d of them moved by their column", marked,
       moved);
    ok(fewer < all, "the FD colouring without them: %d colours, against %d", fewer, all);
    model3d_release(&m);
    kvfile_release(&kv);
}

int main(void)
{
    test_pattern_zeros();
    test_sway_roll();
    test_stick_slip();
    test_bump_stop();
    test_blend_continuous();
    test_speed_smooth_sine();
    test_superposition();
    return tap_done();
}
