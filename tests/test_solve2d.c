/* test_solve2d.c — the 2D model under base motion: linearity, integrators, tolerances,
 * stick and slip.
 *   V4 where nothing slips and no stop is touched, the DYNAMIC INCREMENTS of the wheel
 *      forces are linear in the PGA: max |Q - Qbar| and max |P - Pbar| at 0.02 g are
 *      twice those at 0.01 g within 3 %. Q/P itself is not: its static part is
 *      tan(contact angle) (0.023 here), so max Q/P doubles only in its increment
 *      max(Q/P) - Qbar/Pbar, also checked (it is linear to first order: the
 *      denominator P moves by ~1 %).
 *   V5 CVODE (BDF) and Zhai's explicit method agree on max Q/P within 1 %.
 *   V6 rtol 1e-6 against 1e-8 changes max Q/P by less than 0.5 %.
 *   Quasi-static: a one-cycle 0.01 Hz sine at 0.05 g (far below the 0.3 Hz sway mode)
 *      gives Delta P / Pbar and Q/P within 3 % of the hand formula of the overturning
 *      moment (rigid heights, the lean of car body and bogie, below).
 *   Bump stop: sine:5:1 at 0.1 g drives the car body into the secondary lateral stop:
 *      the peaks row counts the impacts and the largest stop force; bump_stop = none
 *      removes the stop (no impacts, no force).
 *   Stick and slip in the full model: at 0.02 g every loaded contact sticks (the
 *      bristle follows the slip exactly); at 0.3 g the wheels slide, |T| never exceeds
 *      mu N, and while sliding |T| is at mu N. */
#include "error.h"
#include "integrator.h"
#include "job.h"
#include "kvfile.h"
#include "model2d.h"
#include "model2d_static.h"
#include "params_variant.h"
#include "peaks.h"
#include "record.h"
#include "solver.h"
#include "tap.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

struct watch {
    const struct model2d *m;
    double q0[MODEL2D_WHEELS], p0[MODEL2D_WHEELS];
    double dq, dp, qp_max, slide_t_over_mun_min, t_over_mun_max, stop_travel_max;
    long samples, sliding, loaded;
};

static int rhs(double t, const double *y, double *ydot, void *user)
{
    model2d_eval(user, t, y, ydot, NULL);
    return 0;
}

static int watch_sample(double t, const double *y, void *user)
{
    struct watch *w = user;
    struct model2d_wheel wh[MODEL2D_WHEELS];
    double g[MODEL2D_EVENTS];
    model2d_eval(w->m, t, y, NULL, wh);
    model2d_events(w->m, y, g);
    w->stop_travel_max = fmax(w->stop_travel_max, g[MODEL2D_CONTACTS]);
    w->samples++;
    for (int k = 0; k < MODEL2D_WHEELS; k++) {
        w->dq = fmax(w->dq, fabs(wh[k].q_n - w->q0[k]));
        w->dp = fmax(w->dp, fabs(wh[k].p_n - w->p0[k]));
        if (!wh[k].lifted)
            w->qp_max = fmax(w->qp_max, wh[k].q_n / wh[k].p_n);
        for (int z = 0; z < MODEL2D_ZONES; z++) {
            double n = wh[k].normal_n[z];
            if (!(n > 1.0))
                continue;
            double r = fabs(wh[k].tangential_n[z]) / (w->m->friction_law.mu * n);
            w->loaded++;
            w->t_over_mun_max = fmax(w->t_over_mun_max, r);
            if (fabs(wh[k].bristle_rate_m_s[z] - wh[k].slip_m_s[z]) > 1e-12 + 1e-6 * fabs(wh[k].slip_m_s[z])) {
                w->sliding++;
                if (fabs(wh[k].bristle_rate_m_s[z]) < 1e-3 * fabs(wh[k].slip_m_s[z]))
                    w->slide_t_over_mun_min = fmin(w->slide_t_over_mun_min, r);
            }
        }
    }
    return 0;
}

/* The model under sine:5:2 (or spec) at pga_g, watched. */
static int run_watched(const char *params, const char *spec, double pga_g, double t_end,
                       struct watch *w)
{
    struct kvfile kv = {0};
    struct model2d m;
    struct record rec = {0};
    struct record_options ro = {0};
    struct model2d_static_info info;
    static int col_ptr[MODEL2D_MAX_STATE + 1], row_idx[MODEL2D_MAX_STATE * MODEL2D_MAX_STATE];
    double y[MODEL2D_MAX_STATE], at[MODEL2D_MAX_STATE], typ[MODEL2D_MAX_STATE];
    int nnz, rc = kvfile_read(&kv, params);
    if (rc == 0)
        rc = model2d_init(&m, &kv, NULL);
    kvfile_release(&kv);
    if (rc != 0)
        return rc;
    if ((rc = record_load(&rec, spec, &ro)) == 0 && (rc = record_scale_to_pga(&rec, pga_g * RQ_G_M_S2)) == 0 &&
        (rc = model2d_static_solve(&m, y, &info)) == 0) {
        memset(w, 0, sizeof *w);
        w->m = &m;
        w->slide_t_over_mun_min = INFINITY;
        w->stop_travel_max = -INFINITY;
        for (int k = 0; k < MODEL2D_WHEELS; k++) {
            w->q0[k] = info.wheels[k].q_n;
            w->p0[k] = info.wheels[k].p_n;
        }
        m.ground = &rec;
        model2d_pattern(&m, col_ptr, row_idx, &nnz);
        model2d_scales(&m, 1e-9, at, typ);
        struct integrator_system sys = {.n = m.ny, .n_q = m.nq, .rhs = rhs, .col_ptr = col_ptr,
                                        .row_idx = row_idx, .nnz = nnz, .atol = at,
                                        .typical = typ, .user = &m};
        struct integrator_options o = {.t0 = 0, .t_end = t_end, .rtol = 1e-8, .sample_dt_s = 2.5e-4,
                                       .sample = watch_sample, .sample_user = w};
        struct integrator_stats st;
        rc = integrator_cvode_run(&sys, &o, y, &st);
        w->m = NULL;
    }
    record_release(&rec);
    model2d_release(&m);
    return rc;
}

static void test_linearity(void)
{
    struct watch a, b;
    int rc = run_watched("models/crh-2d.params", "sine:5:2", 0.01, 3.0, &a);
    rc |= run_watched("models/crh-2d.params", "sine:5:2", 0.02, 3.0, &b);
    if (!ok(rc == 0, "V4: sine:5:2 at 0.01 g and 0.02 g run"))
        return;
    ok(a.sliding == 0 && b.sliding == 0 && a.loaded > 0,
       "V4 premise: every loaded contact sticks at 0.01 and 0.02 g (%ld / %ld sliding samples)",
       a.sliding, b.sliding);
    ok(b.stop_travel_max < 0, "V4 premise: the bump stop stays open (%.1f mm short)",
       -b.stop_travel_max * 1e3);
    double rq = b.dq / a.dq, rp = b.dp / a.dp;
    double qp0 = a.q0[0] / a.p0[0], rqp = (b.qp_max - qp0) / (a.qp_max - qp0);
    ok(fabs(rq - 2) < 0.06, "V4: max |Q - Qbar| %.1f N -> %.1f N, ratio %.4f = 2 within 3 %%", a.dq,
       b.dq, rq);
    ok(fabs(rp - 2) < 0.06, "V4: max |P - Pbar| %.1f N -> %.1f N, ratio %.4f = 2 within 3 %%", a.dp,
       b.dp, rp);
    ok(fabs(rqp - 2) < 0.06, "V4: max Q/P - Qbar/Pbar %.5f -> %.5f, ratio %.4f = 2 within 3 %%",
       a.qp_max - qp0, b.qp_max - qp0, rqp);
    tap_diag("total max Q/P %.5f -> %.5f: ratio %.3f, not 2 (static part %.5f)", a.qp_max,
             b.qp_max, b.qp_max / a.qp_max, qp0);
    ok(a.t_over_mun_max < 0.95, "stick: |T| / mu N stays below the breakaway ratio (max %.3f)",
       b.t_over_mun_max);
}

static void test_slip(void)
{
    struct watch w;
    int rc = run_watched("models/crh-2d.params", "sine:5:2", 0.3, 3.0, &w);
    if (!ok(rc == 0, "slip: sine:5:2 at 0.3 g runs"))
        return;
    ok(w.sliding > 0, "slip: the wheels slide at 0.3 g (%ld of %ld loaded contact samples)", w.sliding,
       w.loaded);
    ok(w.t_over_mun_max <= 1.0 + 1e-9, "slip: |T| never exceeds mu N (max |T| / mu N = %.9f)",
       w.t_over_mun_max);
    ok(w.slide_t_over_mun_min > 0.995 && isfinite(w.slide_t_over_mun_min),
       "slip: while sliding (bristle at rest, wheel slipping) |T| = mu N (min %.5f)",
       w.slide_t_over_mun_min);
}

/* ---- quasi-static overturning, by hand ------------------------------------------------ */

/* The vehicle under a steady lateral acceleration A (the inertia -m a_g of the relative
 * frame, toward +y), wheelset stuck on rigid rails. Per side of the section: car body
 * m_c (centre of mass h_c), bogie m_b (h_b), lumped wheelset n_w m_w (h_w = r0);
 * air springs k_sy, k_sz at h_s, +-b_s; axle boxes n_w k_py, n_w k_pz at h_p, +-b_p.
 * Each spring carries its static preload in the frame of its seat (the lower body), so:
 *   secondary shear   d_s = m_c (A - g phi_b) / (2 k_sy)  (gravity along the rolled bogie)
 *   primary shear     d_p = (m_c + m_b) A / (2 n_w k_py)
 *   car body roll     K_s (phi_c - phi_b) - m_c g (h_c - h_s) phi_c = -m_c A (h_c - h_s)
 *   bogie roll        K_p phi_b - K_s (phi_c - phi_b)
 *                     - g [m_c (h_s - h_b) + (m_c + m_b)(h_b - h_p)] phi_b + m_c g d_s
 *                     = -A [m_c (h_s - h_p) + m_b (h_b - h_p)]
 *   with K_s = 2 k_sz b_s^2, K_p = 2 n_w k_pz b_p^2: the roll stiffnesses less the
 *   gravitational terms m g h of the raised centres of mass (roll equilibrium with
 *   gravity). The centres of mass then stand aside of the wheelset by
 *   y_b = d_p - (h_b - h_p) phi_b,  y_c = y_b + d_s - (h_s - h_b) phi_b - (h_c - h_s) phi_c,
 * and the rails carry the overturning moment of the whole vehicle about the rail top,
 *   M = A (m_c h_c + m_b h_b + n_w m_w r0)   (rigid, at the loaded heights)
 *     + g (m_c y_c + m_b y_b)                 (the lean),
 * so Delta P = M / (2 b0) per lumped wheel, b0 the tape circles' half spacing. The
 * lateral force F = (m_c + m_b + n_w m_w) A is shared by the stuck tangential forces
 * after the normal forces' share 2 Delta P tan(a): the loaded wheel's Q = Pbar tan(a)
 * + F / 2, so Q/P = (Pbar tan(a) + F / 2) / (Pbar + Delta P) per real wheel.
 * Track flexibility: the rails' lateral give and roll (0.1-0.2 mm, 0.7-1.8 mrad here)
 * shift the whole vehicle with its contact points, and their differential vertical
 * deflection rolls the wheelset by 6e-5 rad: together 0.3 % of Delta P, left out. */
struct overturning {
    double dpp, qp, lean, phi_c;
};

static int hand_overturning(const char *params, double a, double pbar_n, double tan_a,
                            double b0, struct overturning *o)
{
    static const char *const keys[] = {
        "car_body_mass_kg", "bogie_mass_kg", "wheelset_mass_kg", "wheelsets_per_section",
        "car_body_cg_height_m", "bogie_cg_height_m", "secondary_height_m", "primary_height_m",
        "wheel_radius_m", "secondary_semi_spacing_m", "primary_semi_spacing_m",
        "secondary_lateral_stiffness_n_per_m", "secondary_vertical_stiffness_n_per_m",
        "primary_lateral_stiffness_n_per_m", "primary_vertical_stiffness_n_per_m",
    };
    double v[15];
    struct kvfile kv = {0};
    int rc = kvfile_read(&kv, params);
    for (int i = 0; i < 15 && rc == 0; i++)
        rc = kvfile_get_double(&kv, keys[i], &v[i], 1);
    kvfile_release(&kv);
    if (rc != 0)
        return rc;
    double g = RQ_G_M_S2, mc = v[0], mb = v[1], nw = v[3], mw = nw * v[2];
    double hc = v[4], hb = v[5], hs = v[6], hp = v[7], r0 = v[8];
    double ksy = v[11], kpy = nw * v[13];
    double ks = 2 * v[12] * v[9] * v[9], kp = 2 * nw * v[14] * v[10] * v[10];
    double cs = mc * mc * g / (2 * ksy);        /* m_c g d_s = cs (A - g phi_b) */
    double k11 = ks - mc * g * (hc - hs), k12 = -ks;
    double k22 = ks + kp - g * (mc * (hs - hb) + (mc + mb) * (hb - hp)) - cs * g;
    double r1 = -a * mc * (hc - hs), r2 = -a * (mc * (hs - hp) + mb * (hb - hp)) - cs * a;
    double det = k11 * k22 - k12 * k12;
    double phc = (r1 * k22 - k12 * r2) / det, phb = (k11 * r2 - k12 * r1) / det;
    double ds = mc * (a - g * phb) / (2 * ksy), dp = (mc + mb) * a / (2 * kpy);
    double yb = dp - (hb - hp) * phb, yc = yb + ds - (hs - hb) * phb - (hc - hs) * phc;
    double m_rigid = a * (mc * hc + mb * hb + mw * r0), m_lean = g * (mc * yc + mb * yb);
    double dP = (m_rigid + m_lean) / (2 * b0) / nw, f = (mc + mb + mw) * a / nw;
    o->dpp = dP / pbar_n;
    o->qp = (pbar_n * tan_a + 0.5 * f) / (pbar_n + dP);
    o->lean = m_lean / m_rigid;
    o->phi_c = phc;
    return 0;
}

/* crh-2d with rails that neither roll nor give (the hand formula's rigid rails): pad
 * width 1.5 m, torsion constant x 1000, lateral fasteners x 100, written to path. */
static int write_stiff_rails(const char *path)
{
    static const char *const keys[] = {"rail_foot_width_m", "1.5", "rail_torsion_constant_m4", "215e-5",
                                       "fastener_lateral_stiffness_n_per_m", "30e8"};
    return params_variant_write("models/crh-2d.params", path, keys, 3);
}

static void test_quasi_static(void)
{
    /* the hand formula's rails are rigid: on crh-2d's rails, which roll 0.7-1.8 mrad
     * relative to the wheelset here, the exact relative roll moves the loaded contact
     * toward the gauge shoulder (contact.h): Q/P 0.0758 against the hand 0.0662, Delta P /
     * Pbar 0.1279 against 0.1239 when measured (under the first-order roll, which missed
     * the move, 0.3 % of Delta P); on the stiff rails 0.1 % from both. So the formula is checked on stiff rails, and the
     * parameter file's rails must show the move. */
    const char *tmp = getenv("RQ_TMP");
    char params[4096];
    snprintf(params, sizeof params, "%s/crh-2d-stiff-rails.params", tmp ? tmp : "/tmp");
    if (!ok(write_stiff_rails(params) == 0, "quasi-static: stiff-rail crh-2d written"))
        return;
    struct watch w;
    struct kvfile kv = {0};
    struct model2d m;
    int rc = kvfile_read(&kv, params);
    if (rc == 0)
        rc = model2d_init(&m, &kv, NULL);
    kvfile_release(&kv);
    if (!ok(rc == 0, "quasi-static: %s loads", params))
        return;
    double b0 = m.contact_semi_spacing_m;
    model2d_release(&m);
    rc = run_watched(params, "sine:1:0.01", 0.05, 100.0, &w);
    if (!ok(rc == 0, "quasi-static: sine:1:0.01 at 0.05 g runs"))
        return;
    struct overturning o = {NAN, NAN, NAN, NAN};
    double pbar = w.p0[0], tan_a = w.q0[0] / w.p0[0];
    if (!ok(hand_overturning(params, 0.05 * RQ_G_M_S2, pbar, tan_a, b0, &o) == 0,
            "quasi-static: the hand formula reads %s", params))
        return;
    double dpp = w.dp / pbar;
    tap_diag("quasi-static by hand: car body roll %.2f mrad, the lean adds %.1f %% to the rigid "
             "overturning moment", -o.phi_c * 1e3, 100 * o.lean);
    ok(fabs(dpp - o.dpp) < 0.03 * o.dpp, "quasi-static 0.05 g: Delta P / Pbar %.5f = hand %.5f "
       "(%.2f %%, within 3 %%)", dpp, o.dpp, 100 * (dpp - o.dpp) / o.dpp);
    ok(fabs(w.qp_max - o.qp) < 0.03 * o.qp, "quasi-static 0.05 g: max Q/P %.5f = hand %.5f "
       "(%.2f %%, within 3 %%)", w.qp_max, o.qp, 100 * (w.qp_max - o.qp) / o.qp);
    struct watch wd;
    rc = run_watched("models/crh-2d.params", "sine:1:0.01", 0.05, 100.0, &wd);
    ok(rc == 0 && wd.qp_max > 1.05 * o.qp, "quasi-static 0.05 g on crh-2d's own rails: max Q/P %.5f, "
       "above the rigid rails' hand %.5f by %.1f %% (the rails' roll moves the contact to the gauge "
       "shoulder); Delta P / Pbar %.5f", wd.qp_max, o.qp, 100 * (wd.qp_max / o.qp - 1), wd.dp / wd.p0[0]);
    ok(w.sliding == 0 && w.stop_travel_max < 0,
       "quasi-static premise: every contact sticks, the bump stop stays open (%.1f mm short)",
       -w.stop_travel_max * 1e3);
}

/* ---- through the solver: V5, V6 ------------------------------------------------------ */

/* max Q/P of a solve at 0.1 g with the given extra key=value words (NULL-terminated). */
static double solve_qp(const char *record, const char *duration, ...)
{
    char *words[12];
    int n = 0;
    words[n++] = "model=2d";
    words[n++] = (char *)record;
    words[n++] = "pga_g=0.1";
    if (duration)
        words[n++] = (char *)duration;
    va_list ap;
    va_start(ap, duration);
    for (const char *w = va_arg(ap, const char *); w && n < 12; w = va_arg(ap, const char *))
        words[n++] = (char *)w;
    va_end(ap);
    struct job job;
    struct peaks p;
    double qp = NAN;
    if (job_load(&job, NULL, n, words) == 0) {
        peaks_init(&p);
        if (solver_run_2d(&job, NULL, &p) == 0 && kvfile_check_unused(&job.keys) == 0)
            qp = p.max_qp;
    }
    job_release(&job);
    return qp;
}

/* Peaks of a solve with the given key=value words. */
static int solve_peaks(int n, const char *const *words, struct peaks *p)
{
    struct job job;
    int rc = job_load(&job, NULL, n, (char **)words);
    if (rc == 0) {
        peaks_init(p);
        rc = solver_run_2d(&job, NULL, p);
        if (rc == 0)
            rc = kvfile_check_unused(&job.keys);
    }
    job_release(&job);
    return rc;
}

static void test_bump_stop(void)
{
    const char *rubber[] = {"model=2d", "record=sine:5:1", "pga_g=0.1"};
    const char *none[] = {"model=2d", "record=sine:5:1", "pga_g=0.1", "bump_stop=none"};
    struct peaks a, b;
    if (!ok(solve_peaks(3, rubber, &a) == 0 && solve_peaks(4, none, &b) == 0,
            "bump stop: sine:5:1 at 0.1 g runs with the rubber stop and with bump_stop=none"))
        return;
    ok(a.stop_impacts >= 1 && a.max_stop_force_kn > 1.0,
       "bump stop: the car body strikes the stop (%g impacts, largest force %.1f kN)",
       a.stop_impacts, a.max_stop_force_kn);
    ok(b.stop_impacts == 0 && b.max_stop_force_kn == 0,
       "bump stop none: no impacts (%g), no stop force (%g kN)", b.stop_impacts,
       b.max_stop_force_kn);
    tap_diag("bump stop at sine:5:1 0.1 g: max Q/P %.4f with the rubber stop, %.4f without",
             a.max_qp, b.max_qp);
}

static void test_integrators(const char *record, const char *duration, const char *what)
{
    double zhai = solve_qp(record, duration, "integrator=zhai", "dt_s=4e-5", NULL);
    double cv6 = solve_qp(record, duration, "rtol=1e-6", NULL);
    double cv8 = solve_qp(record, duration, "rtol=1e-8", NULL);
    ok(fabs(cv6 - zhai) < 0.01 * zhai, "V5 %s at 0.1 g: CVODE max Q/P %.5f, Zhai (dt 40 us) %.5f: %.3f %% apart",
       what, cv6, zhai, 100 * fabs(cv6 - zhai) / zhai);
    ok(fabs(cv6 - cv8) < 0.005 * cv8, "V6 %s at 0.1 g: max Q/P rtol 1e-6 %.6f, rtol 1e-8 %.6f: %.3f %% apart",
       what, cv6, cv8, 100 * fabs(cv6 - cv8) / cv8);
    double tight = solve_qp(record, duration, "rtol=1e-9", "atol=1e-11", NULL);
    ok(fabs(cv6 - tight) < 0.01 * tight, "V6 %s at 0.1 g: max Q/P at the default tolerances (BDF2, "
       "rtol 1e-6, atol 5e-8 m) %.6f, at rtol 1e-9 / atol 1e-11 %.6f: %.3f %% apart", what, cv6, tight,
       100 * fabs(cv6 - tight) / tight);
}

/* The step follows the tolerance at BDF order 2: ten times the atol, fewer than 0.6 times
 * the steps (El Centro, first 8 s at 0.05 g). At order 5 the wheelset's bounce and roll
 * on the pads (64-67 Hz, damping ratio 0.12-0.14, outside the order's stability sector)
 * rang at about the tolerance and held the step at 2.2-2.5 ms whatever the atol
 * (solver_2d.c): its counts are printed beside. */
static void test_step_follows_tolerance(void)
{
    const char *w[] = {"model=2d", "record=records/elcentro-1940-ns.rec", "duration_s=8", "pga_g=0.05",
                       NULL, NULL};
    static const char *const orders[] = {"max_order=2", "max_order=5"}, *atols[] = {"atol=1e-8", "atol=1e-7"};
    double steps[2][2] = {{NAN, NAN}, {NAN, NAN}};
    for (int o = 0; o < 2; o++)
        for (int a = 0; a < 2; a++) {
            struct peaks p;
            w[4] = orders[o];
            w[5] = atols[a];
            if (solve_peaks(6, w, &p) == 0)
                steps[o][a] = p.steps;
        }
    tap_diag("steps at atol 1e-8 / 1e-7: BDF2 %.0f / %.0f, BDF5 %.0f / %.0f", steps[0][0], steps[0][1],
             steps[1][0], steps[1][1]);
    ok(steps[0][1] < 0.6 * steps[0][0], "BDF2: ten times the atol takes %.2f times the steps (< 0.6)",
       steps[0][1] / steps[0][0]);
}

int main(void)
{
    test_linearity();
    test_slip();
    test_quasi_static();
    test_bump_stop();
    test_integrators("record=sine:5:2", NULL, "sine:5:2");
    const char *shared = getenv("RQ_SHARED");
    if (shared && *shared)
    {
        test_integrators("record=records/elcentro-1940-ns.rec", "duration_s=10", "El Centro (first 10 s)");
        test_step_follows_tolerance();
    }
    else
        tap_diag("../shared/records absent: V5/V6 on El Centro skipped (sine:5:2 above)");
    return tap_done();
}
