/* test_model2d.c — the 2D model against closed forms and invariants.
 *   beam on elastic foundation: effective fasteners and Ritz masses by hand;
 *   V1 static wheel loads = weight / 4 per real wheel (two wheelsets), rel. error < 1e-6,
 *      for both parameter sets and both slab options; static Q/P = tan(contact angle);
 *   V2 small-amplitude free vibration in a mode of the linearised system oscillates at
 *      sqrt(lambda) of K phi = lambda M phi (LAPACKE_dsygv on K, M built here by
 *      differencing the force function about the equilibrium), within 0.3 %;
 *   V3 dampers and friction off, no base motion: total energy drift < 1e-4 of the
 *      vibration energy over 10 s;
 *   the same vehicle: models/crh-2d.params is models/crh-3d.params halved (every quantity
 *      both files hold: masses and inertias of the car body / 2, the rest equal);
 *   bump stop: the rubber stop's force k e + k3 e^3 + c de/dt by hand from the params
 *      file, pushing only; bump_stop = none: no force and no impact event;
 *   derailment: the criterion of derailment.h from the S1002 / 60E1 geometry by hand
 *      (flange height 28 mm, flange tip at the gauge line at ds 22.6 mm), and a wheel
 *      riding its flange at ds 25 mm flagged derailed, at 20 mm not;
 *   heights: after the static solve the bodies stand at the heights of the params file
 *      (the loaded, design heights) within 0.5 mm and every connector's two ends
 *      coincide within 0.5 mm (the preload is carried as a force, not by a sag). */
#include "error.h"
#include "integrator.h"
#include "job.h"
#include "kvfile.h"
#include "model2d.h"
#include "model2d_body.h"
#include "model2d_connector.h"
#include "model2d_contact.h"
#include "model2d_static.h"
#include "tap.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

static int load(struct model2d *m, const char *params, const struct model2d_options *opt)
{
    struct kvfile kv = {0};
    int rc = kvfile_read(&kv, params);
    if (rc == 0)
        rc = model2d_init(m, &kv, opt);
    kvfile_release(&kv);
    return rc;
}

/* ---- the system for the integrators --------------------------------------------- */

static int rhs(double t, const double *y, double *ydot, void *user)
{
    model2d_eval(user, t, y, ydot, NULL);
    return 0;
}

struct trace {
    const struct model2d *m;
    const double *y_eq, *mode;    /* modal projection (V2) */
    double t_prev, eta_prev, crossings[64];
    int n_cross;
    double e0, e_max_dev;         /* energy (V3) */
    double ds_min, ds_max;        /* range of the wheel-rail ds over both wheels (V3) */
};

static int sample(double t, const double *y, void *user)
{
    struct trace *tr = user;
    if (tr->mode) {
        double eta = 0, norm = 0;
        for (int i = 0; i < tr->m->nq; i++) {
            eta += tr->mode[i] * tr->m->mass[i] * (y[i] - tr->y_eq[i]);
            norm += tr->mode[i] * tr->m->mass[i] * tr->mode[i];
        }
        eta /= norm;
        if (t > 0 && (eta > 0) != (tr->eta_prev > 0) && tr->n_cross < 64)
            tr->crossings[tr->n_cross++] = tr->t_prev + (t - tr->t_prev) * tr->eta_prev /
                                                            (tr->eta_prev - eta);
        tr->eta_prev = eta;
        tr->t_prev = t;
    } else {
        double dev = fabs(model2d_energy(tr->m, y) - tr->e0);
        if (dev > tr->e_max_dev)
            tr->e_max_dev = dev;
        struct model2d_wheel w[MODEL2D_WHEELS];
        model2d_eval(tr->m, t, y, NULL, w);
        for (int k = 0; k < MODEL2D_WHEELS; k++) {
            tr->ds_min = fmin(tr->ds_min, w[k].ds_m);
            tr->ds_max = fmax(tr->ds_max, w[k].ds_m);
        }
    }
    return 0;
}

static int run_cvode(const struct model2d *m, double *y, double t_end, double rtol, double atol,
                     double sample_dt, struct trace *tr)
{
    static int col_ptr[MODEL2D_MAX_STATE + 1], row_idx[MODEL2D_MAX_STATE * MODEL2D_MAX_STATE];
    double at[MODEL2D_MAX_STATE], typ[MODEL2D_MAX_STATE];
    int nnz;
    model2d_pattern(m, col_ptr, row_idx, &nnz);
    model2d_scales(m, atol, at, typ);
    struct integrator_system sys = {.n = m->ny, .n_q = m->nq, .rhs = rhs, .col_ptr = col_ptr,
                                    .row_idx = row_idx, .nnz = nnz, .atol = at, .typical = typ,
                                    .user = (void *)m};
    struct integrator_options o = {.t0 = 0, .t_end = t_end, .rtol = rtol, .sample_dt_s = sample_dt,
                                   .sample = sample, .sample_user = tr};
    struct integrator_stats st;
    return integrator_cvode_run(&sys, &o, y, &st);
}

/* ---- beam on elastic foundation, by hand ------------------------------------------ */

static void test_track(void)
{
    struct model2d m;
    if (!ok(load(&m, "models/crh-2d.params", NULL) == 0, "crh-2d.params loads"))
        return;
    double e = 206e9, a = 0.63, rho_a = 7800 * 77.45e-4;
    double beta_v = pow(78e6 / a / (4 * e * 3217e-8), 0.25);
    double beta_l = pow(30e6 / a / (4 * e * 524e-8), 0.25);
    is_rel(m.track.fasteners_vertical, 2 / (beta_v * a), 1e-12, "vertical: 2 / (beta a) fasteners");
    is_close(m.track.fasteners_vertical, 2.159, 1e-3, "... = 2.16 under a wheel (60 kg/m, 78 kN/mm, 0.63 m)");
    is_rel(m.track.fasteners_lateral, 2 / (beta_l * a), 1e-12, "lateral: 2 / (beta a) fasteners");
    is_rel(m.track.rail_mass_vertical_kg, 1.5 * rho_a / beta_v, 1e-12,
           "Ritz mass of the static deflection shape 3 m' / (2 beta)");
    /* the support stiffness seen by a wheel: 2 k / beta per metre of foundation */
    double kv = 0;
    for (int i = 0; i < m.n_springs; i++)
        if (m.springs[i].a == MODEL2D_RAIL_L)
            kv += m.springs[i].k[1];
    is_rel(kv, 2 * 2 * (78e6 / a) / beta_v, 1e-12, "rail support stiffness = n_w 2 k / beta");
    model2d_release(&m);
}

/* ---- V1 ------------------------------------------------------------------------------ */

static void test_static(const char *params, const char *slab, double mass_kg)
{
    struct model2d m;
    struct model2d_options opt = {.slab = slab, .friction = 1, .dampers = 1};
    struct model2d_static_info info;
    double y[MODEL2D_MAX_STATE];
    if (!ok(load(&m, params, &opt) == 0, "%s slab=%s loads", params, slab))
        return;
    int rc = model2d_static_solve(&m, y, &info);
    ok(rc == 0, "V1 %s %s: static equilibrium (%ld Newton steps)", params, slab, info.iterations);
    double w = mass_kg * RQ_G_M_S2 / 4.0;
    for (int k = 0; k < MODEL2D_WHEELS; k++) {
        double p = info.wheels[k].p_n;
        ok(fabs(p - w) < 1e-6 * w, "V1 %s %s: wheel %d load %.6f kN = weight / 4 = %.6f kN (rel. %.1e)",
           params, slab, k, p * 1e-3, w * 1e-3, fabs(p - w) / w);
    }
    const struct model2d_wheel *l = &info.wheels[MODEL2D_LEFT];
    /* In the rail's frame: at rest the rail rolls (0.91 mrad outward for crh-2d), and
     * the table's geometry is the rolled rail's; the force on the left rail (Q, -P)
     * turned back by its roll gives (Q', -P'). */
    double phr = y[3 * MODEL2D_RAIL_L + MODEL2D_PHI], cr = cos(phr), sr = sin(phr);
    double qr = cr * l->q_n - sr * l->p_n, pr = sr * l->q_n + cr * l->p_n;
    struct contact_geometry g;
    contact_table_lookup(&m.table, l->ds_m, l->dphi_rad, &g);
    const struct contact_point *c = &g.tread;
    /* Hertz closed form: the normal load N = P' / C (no tangential force, C the
     * table's C1 cosine) compresses the contact by delta = G N^{2/3} (Zhai) */
    double n_static = pr / c->cos_angle;
    double delta = m.hertz_G * pow(n_static, 2.0 / 3.0);
    ok(fabs(l->delta_m[MODEL2D_TREAD] - delta) < 1e-6 * delta,
       "static Hertz deflection %.4f um = G N^(2/3) = %.4f um (rel. %.1e; N = P' / C in the "
       "rolled rail's frame)", l->delta_m[MODEL2D_TREAD] * 1e6, delta * 1e6,
       fabs(l->delta_m[MODEL2D_TREAD] - delta) / delta);
    /* Q' = -N d delta / d ds with delta = -gap C(ds, dphi): Q' / P' = -dgap0/dds +
     * delta C' / C^2 (-dgap0/dds = tan(a) by the envelope theorem). S1002 on 60E1
     * 1:40 (1360 mm, 14 mm) rests where its contact point sweeps from the crown to
     * the gauge shoulder (the rails' roll at rest), so the second term counts. */
    double cn = c->cos_angle, ta = -c->dgap0_dds;
    double want = ta + l->delta_m[MODEL2D_TREAD] * c->dcos_dds / (cn * cn);
    ok(fabs(qr / pr - want) < 1e-3 * want,
       "static Q'/P' %.6f = -d gap0/d ds %.6f + delta C' / C^2 %.6f = %.6f (rail rolled %.3f mrad; "
       "track-axes Q/P %.6f)", qr / pr, ta, want - ta, want, phr * 1e3, l->q_n / l->p_n);
    ok(info.wheels[0].q_n > 0 && fabs(info.wheels[0].q_n - info.wheels[1].q_n) < 1e-9 * w,
       "static Q pushes both rails outward, mirror-symmetric");
    model2d_release(&m);
}

/* ---- the same vehicle ----------------------------------------------------------------- */

/* The 2D half car stands for half of the 3D car (Table 5): half the car body on one
 * bogie of two wheelsets. What both files give must be the same vehicle: the car
 * body's mass and roll inertia halved, one bogie, its wheelsets, suspensions (per axle
 * box, per air spring), bump stop (per bogie), geometry, contact and track equal. */
static void test_same_vehicle(void)
{
    static const struct { const char *key; double ratio_2d_3d; } num[] = {
        {"car_body_mass_kg", 0.5}, {"car_body_roll_inertia_kg_m2", 0.5},
        {"bogie_mass_kg", 1}, {"bogie_roll_inertia_kg_m2", 1},
        {"wheelset_mass_kg", 1}, {"wheelset_roll_inertia_kg_m2", 1},
        {"primary_lateral_stiffness_n_per_m", 1}, {"primary_vertical_stiffness_n_per_m", 1},
        {"primary_lateral_damping_ns_per_m", 1}, {"primary_vertical_damping_ns_per_m", 1},
        {"secondary_lateral_stiffness_n_per_m", 1}, {"secondary_vertical_stiffness_n_per_m", 1},
        {"secondary_lateral_damping_ns_per_m", 1}, {"secondary_vertical_damping_ns_per_m", 1},
        {"bump_stop_clearance_m", 1}, {"bump_stop_stiffness_n_per_m", 1},
        {"bump_stop_cubic_n_per_m3", 1},
        {"wheel_radius_m", 1}, {"primary_semi_spacing_m", 1}, {"primary_height_m", 1},
        {"secondary_semi_spacing_m", 1}, {"secondary_height_m", 1}, {"bogie_cg_height_m", 1},
        {"car_body_cg_height_m", 1},
        {"track_gauge_m", 1}, {"gauge_depth_m", 1}, {"wheel_back_to_back_m", 1},
        {"tape_to_back_m", 1}, {"rail_cant_inv", 1}, {"flange_zone_deg", 1},
        {"friction_coefficient", 1},
        {"rail_youngs_modulus_pa", 1}, {"rail_density_kg_per_m3", 1}, {"rail_area_m2", 1},
        {"rail_inertia_vertical_m4", 1}, {"rail_inertia_lateral_m4", 1},
        {"fastener_vertical_stiffness_n_per_m", 1}, {"fastener_vertical_damping_ns_per_m", 1},
        {"fastener_lateral_stiffness_n_per_m", 1}, {"fastener_lateral_damping_ns_per_m", 1},
        {"fastener_spacing_m", 1},
    };
    static const char *const words[] = {"wheel_profile", "rail_profile", "tread"};
    struct kvfile k2 = {0}, k3 = {0};
    if (!ok(kvfile_read(&k2, "models/crh-2d.params") == 0 &&
            kvfile_read(&k3, "models/crh-3d.params") == 0, "same vehicle: both files read"))
        goto done;
    int bad = 0, n = (int)(sizeof num / sizeof num[0]);
    for (int i = 0; i < n; i++) {
        double a = NAN, b = NAN;
        kvfile_get_double(&k2, num[i].key, &a, 0);
        kvfile_get_double(&k3, num[i].key, &b, 0);
        if (!(fabs(a - num[i].ratio_2d_3d * b) <= 1e-12 * fabs(b))) {
            tap_diag("same vehicle: %s 2D %g, 3D %g (2D should be %g x 3D)", num[i].key, a, b,
                     num[i].ratio_2d_3d);
            bad++;
        }
    }
    ok(bad == 0, "same vehicle: %d shared quantities (car body mass and roll inertia halved, the "
       "rest equal), %d differ", n, bad);
    bad = 0;
    for (int i = 0; i < 3; i++) {
        const char *a = NULL, *b = NULL;
        kvfile_get_string(&k2, words[i], &a, 0);
        kvfile_get_string(&k3, words[i], &b, 0);
        if (!a || !b || strcmp(a, b) != 0) {
            tap_diag("same vehicle: %s 2D '%s', 3D '%s'", words[i], a ? a : "", b ? b : "");
            bad++;
        }
    }
    ok(bad == 0, "same vehicle: the same contact set (wheel and rail profiles, tread)");
    /* the damped rubber stop (models/README.md): the 3D file once it carries it */
    double c2 = NAN, c3 = NAN;
    const char *s2 = NULL, *s3 = NULL;
    kvfile_get_double(&k2, "bump_stop_damping_ns_per_m", &c2, 0);
    kvfile_get_string(&k2, "bump_stop", &s2, 0);
    if (kvfile_find(&k3, "bump_stop_damping_ns_per_m") || kvfile_find(&k3, "bump_stop")) {
        kvfile_get_double(&k3, "bump_stop_damping_ns_per_m", &c3, 0);
        kvfile_get_string(&k3, "bump_stop", &s3, 0);
        ok(c2 == c3 && s2 && s3 && !strcmp(s2, s3), "same vehicle: the same bump stop (%s, %g N s/m "
           "in 2D; %s, %g N s/m in 3D)", s2 ? s2 : "", c2, s3 ? s3 : "", c3);
    } else {
        tap_diag("same vehicle: crh-3d.params has no bump_stop / bump_stop_damping_ns_per_m yet "
                 "(2D: %s, %g N s/m)", s2 ? s2 : "", c2);
    }
    double n_w = NAN;
    kvfile_get_double(&k2, "wheelsets_per_section", &n_w, 0);
    ok(n_w == 2, "same vehicle: the half car stands on one bogie of two wheelsets (%g)", n_w);
done:
    kvfile_release(&k2);
    kvfile_release(&k3);
}

/* ---- bump stop -------------------------------------------------------------------------- */

static void test_stop_law(void)
{
    struct kvfile kv = {0};
    struct model2d m;
    double k = NAN, k3 = NAN, c = NAN, gap = NAN;
    if (!ok(kvfile_read(&kv, "models/crh-2d.params") == 0 && model2d_init(&m, &kv, NULL) == 0,
            "bump stop: crh-2d.params loads")) {
        kvfile_release(&kv);
        return;
    }
    kvfile_get_double(&kv, "bump_stop_stiffness_n_per_m", &k, 1);
    kvfile_get_double(&kv, "bump_stop_cubic_n_per_m3", &k3, 1);
    kvfile_get_double(&kv, "bump_stop_damping_ns_per_m", &c, 0);
    kvfile_get_double(&kv, "bump_stop_clearance_m", &gap, 1);
    kvfile_release(&kv);
    /* the car body 5 mm into the stop (bogie at rest), closing at 0.2 m/s, then opening */
    double y[MODEL2D_MAX_STATE] = {0}, *v = y + m.nq, e = 0.005;
    y[3 * MODEL2D_CAR + MODEL2D_Y] = gap + e;
    v[3 * MODEL2D_CAR + MODEL2D_Y] = 0.2;
    double want = k * e + k3 * e * e * e + c * 0.2;
    struct model2d_pose ps;
    model2d_pose_init(&ps, &m, y, v);
    double f = model2d_connector_stop_force(&m, &ps, NULL);
    ok(isfinite(c) && c > 0 && fabs(f - want) < 1e-9 * want, "bump stop: closing at 0.2 m/s, "
       "5 mm in: F %.1f N = k e + k3 e^3 + c de/dt = %.1f N (c %.0f N s/m)", f, want, c);
    v[3 * MODEL2D_CAR + MODEL2D_Y] = -2.0;
    f = model2d_connector_stop_force(&m, &ps, NULL);
    ok(f == 0, "bump stop: opening fast (2 m/s) it pushes nothing, never pulls (%g N)", f);
    model2d_release(&m);
    struct model2d_options opt = {.bump_stop = "none", .friction = 1, .dampers = 1};
    if (!ok(load(&m, "models/crh-2d.params", &opt) == 0, "bump stop none: loads"))
        return;
    double g[MODEL2D_EVENTS];
    v[3 * MODEL2D_CAR + MODEL2D_Y] = 0.2;
    model2d_events(&m, y, g);
    model2d_pose_init(&ps, &m, y, v);
    ok(model2d_connector_stop_force(&m, &ps, NULL) == 0 && g[MODEL2D_CONTACTS] < 0,
       "bump stop none: no force and no impact event 5 mm past the clearance");
    model2d_release(&m);
}

/* ---- derailment ------------------------------------------------------------------------- */

static void test_derailment(void)
{
    struct model2d m;
    if (!ok(load(&m, "models/crh-2d.params", NULL) == 0, "derailment: crh-2d.params loads"))
        return;
    const struct derailment_limit *d = &m.derail;
    /* S1002 (EN 13715): flange 28 mm below the tape circle, its tip 55.05 mm inward of it
     * (models/profiles/s1002.prof); tip from the track centre 0.680 + 0.070 - 0.05505 m
     * against the gauge line at 1.435 / 2, 14 mm below the rail top */
    is_close(d->flange_height_m, 0.028, 1e-5, "derailment: flange height 28.0 mm (S1002)");
    is_close(d->ds_over_m, 0.7175 - (0.68 + 0.07 - 0.05505), 2e-5,
             "derailment: the flange tip passes the gauge line at ds = 22.55 mm");
    is_close(d->climb_rise_m, 0.028 - 0.014, 1e-5, "derailment: climbed when the tip is over the "
             "gauge point, 14 mm below the top");
    ok(derailment_reached(d, 0.0, 0.0281) && !derailment_reached(d, 0.0, 0.0279),
       "derailment: lift-off at the flange height, not below it");
    ok(derailment_reached(d, 0.023, 0.015) && !derailment_reached(d, 0.022, 0.02) &&
       !derailment_reached(d, 0.023, 0.013), "derailment: climb past the gauge line and over the "
       "gauge point, not short of either");
    /* a wheel riding on its flange: touching at ds, i.e. risen by gap_ref - gap0(ds) */
    for (int k = 0; k < 2; k++) {
        double ds = k ? 0.025 : 0.020, y[MODEL2D_MAX_STATE] = {0};
        struct contact_geometry g;
        struct model2d_wheel w[MODEL2D_WHEELS];
        contact_table_lookup(&m.table, ds, 0.0, &g);
        y[3 * MODEL2D_WHEELSET + MODEL2D_Y] = ds;                    /* left wheel: +ds */
        y[3 * MODEL2D_WHEELSET + MODEL2D_Z] = m.gap_ref_m - g.gap0_m;
        model2d_eval(&m, 0.0, y, NULL, w);
        ok(w[MODEL2D_LEFT].derailed == k, "derailment: a wheel riding its flange at ds %.0f mm, "
           "risen %.1f mm, is %sderailed", ds * 1e3, w[MODEL2D_LEFT].dz_m * 1e3, k ? "" : "not ");
    }
    model2d_release(&m);
}

/* ---- heights at rest ------------------------------------------------------------------ */

static void test_heights(const char *params)
{
    struct kvfile kv = {0};
    struct model2d m;
    double y[MODEL2D_MAX_STATE], h_car = NAN, h_bogie = NAN;
    if (!ok(kvfile_read(&kv, params) == 0 && model2d_init(&m, &kv, NULL) == 0,
            "heights: %s loads", params)) {
        kvfile_release(&kv);
        return;
    }
    kvfile_get_double(&kv, "car_body_cg_height_m", &h_car, 1);
    kvfile_get_double(&kv, "bogie_cg_height_m", &h_bogie, 1);
    kvfile_release(&kv);
    if (!ok(model2d_static_solve(&m, y, NULL) == 0, "heights %s: static equilibrium", params)) {
        model2d_release(&m);
        return;
    }
    double z_car = m.cg_ref[MODEL2D_CAR][1] + y[3 * MODEL2D_CAR + MODEL2D_Z];
    double z_bogie = m.cg_ref[MODEL2D_BOGIE][1] + y[3 * MODEL2D_BOGIE + MODEL2D_Z];
    ok(fabs(z_car - h_car) < 0.5e-3, "heights %s: car body centre of mass at rest %.5f m = "
       "car_body_cg_height_m %.3f m (+-0.5 mm)", params, z_car, h_car);
    ok(fabs(z_bogie - h_bogie) < 0.5e-3, "heights %s: bogie centre of mass at rest %.5f m = "
       "bogie_cg_height_m %.3f m (+-0.5 mm)", params, z_bogie, h_bogie);
    double worst = 0;
    int worst_i = 0;
    struct model2d_pose ps;
    model2d_pose_init(&ps, &m, y, y + m.nq);
    for (int i = 0; i < m.n_springs; i++) {
        const struct model2d_spring *s = &m.springs[i];
        double ua[2], va[2], ra[2], ub[2], vb[2], rb[2];
        model2d_body_point_motion(&ps, s->a, s->ra, ua, va, ra);
        model2d_body_point_motion(&ps, s->b, s->rb, ub, vb, rb);
        double d = hypot(ua[0] - ub[0], ua[1] - ub[1]);
        if (d > worst) {
            worst = d;
            worst_i = i;
        }
    }
    ok(worst < 0.5e-3, "heights %s: every connector's ends coincide at rest (largest gap %.4f mm, "
       "connector %d of %d)", params, worst * 1e3, worst_i, m.n_springs);
    model2d_release(&m);
}

/* ---- V2 ------------------------------------------------------------------------------ */

/* Forces at displacement q with the stuck bristles following the tangential relative
 * displacement from the equilibrium (the linearised stick: z = cos(a) dds + sin(a) ddz). */
static void forces_stuck(const struct model2d *m, const double *y_eq,
                         const struct model2d_wheel *w_eq, const double *q, double *f, double *y)
{
    struct model2d_wheel w[MODEL2D_WHEELS];
    double zdot[MODEL2D_CONTACTS];
    memset(y, 0, sizeof(double) * (size_t)m->ny);
    memcpy(y, q, sizeof(double) * (size_t)m->nq);
    model2d_forces(m, y, 0.0, f, zdot, w);
    /* the tangential displacement of the wheel's contact point over the rail's: the
     * tape circle's (ds, dz) and the turn dphi of the arm (X, Z) from it */
    for (int k = 0; k < MODEL2D_WHEELS; k++) {
        struct contact_geometry g;
        contact_table_lookup(&m->table, w_eq[k].ds_m, w_eq[k].dphi_rad, &g);
        for (int z = 0; z < MODEL2D_ZONES; z++) {
            const struct contact_point *c = z == MODEL2D_TREAD ? &g.tread : &g.flange;
            double a = w_eq[k].angle_rad[z], dp = w[k].dphi_rad - w_eq[k].dphi_rad;
            double X = c->x_m - m->table.offset_m - w_eq[k].ds_m, Z = c->z_m + c->gap0_m;
            y[2 * m->nq + 2 * k + z] = cos(a) * (w[k].ds_m - w_eq[k].ds_m - Z * dp) +
                                       sin(a) * (w[k].dz_m - w_eq[k].dz_m + X * dp);
        }
    }
    model2d_forces(m, y, 0.0, f, zdot, NULL);
    (void)y_eq;
}

static void test_modes(void)
{
    struct model2d m;
    struct model2d_options opt = {.friction = 1, .dampers = 0};
    double y_eq[MODEL2D_MAX_STATE], y[MODEL2D_MAX_STATE];
    struct model2d_static_info info;
    if (load(&m, "models/crh-2d.params", &opt) != 0 || model2d_static_solve(&m, y_eq, &info) != 0) {
        ok(0, "V2: model and equilibrium");
        return;
    }
    int n = m.nq;
    double k[MODEL2D_MAX_DOF * MODEL2D_MAX_DOF], mm[MODEL2D_MAX_DOF * MODEL2D_MAX_DOF] = {0};
    double q[MODEL2D_MAX_DOF], fp[MODEL2D_MAX_DOF], fm[MODEL2D_MAX_DOF], ytmp[MODEL2D_MAX_STATE];
    for (int j = 0; j < n; j++) {
        double h = 1e-8;   /* m or rad; K from central differences */
        memcpy(q, y_eq, sizeof(double) * (size_t)n);
        q[j] += h;
        forces_stuck(&m, y_eq, info.wheels, q, fp, ytmp);
        q[j] -= 2 * h;
        forces_stuck(&m, y_eq, info.wheels, q, fm, ytmp);
        for (int i = 0; i < n; i++)
            k[i * n + j] = -(fp[i] - fm[i]) / (2 * h);
    }
    double asym = 0, kmax = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            kmax = fmax(kmax, fabs(k[i * n + j]));
            asym = fmax(asym, fabs(k[i * n + j] - k[j * n + i]));
        }
    ok(asym < 1e-5 * kmax, "V2: K is symmetric (conservative forces): %.1e of max |K|", asym / kmax);
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < i; j++)
            k[i * n + j] = k[j * n + i] = 0.5 * (k[i * n + j] + k[j * n + i]);
        mm[i * n + i] = m.mass[i];
    }
    double lambda[MODEL2D_MAX_DOF];
    int info_l = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', n, k, n, mm, n, lambda);
    ok(info_l == 0, "V2: LAPACKE_dsygv (K phi = lambda M phi) info %d", info_l);
    ok(lambda[0] > 0, "V2: the equilibrium is stable (lowest lambda %.3g > 0)", lambda[0]);
    for (int mode = 0; mode < 4 && info_l == 0; mode++) {
        double f_hz = sqrt(lambda[mode]) / (2 * M_PI), phi[MODEL2D_MAX_DOF], amax = 0;
        for (int i = 0; i < n; i++) {
            phi[i] = k[i * n + mode];   /* column 'mode' of the eigenvectors (row major) */
            amax = fmax(amax, fabs(phi[i]));
        }
        int top = 0;
        for (int i = 0; i < n; i++)
            if (m.mass[i] * phi[i] * phi[i] > m.mass[top] * phi[top] * phi[top])
                top = i;
        tap_diag("mode %d: %.4f Hz, largest kinetic share in %s", mode + 1, f_hz,
                 model2d_dof_name(&m, top));
        double eps = 1e-5 / amax;   /* 10 um / 10 urad peak: small amplitude */
        for (int i = 0; i < n; i++)
            q[i] = y_eq[i] + eps * phi[i];
        forces_stuck(&m, y_eq, info.wheels, q, fp, y);
        struct trace tr = {.m = &m, .y_eq = y_eq, .mode = phi, .eta_prev = 1.0};
        double period = 1.0 / f_hz;
        int rc = run_cvode(&m, y, 2.6 * period, 1e-9, 1e-13, period / 400, &tr);
        double f_meas = NAN;
        if (tr.n_cross >= 5)
            f_meas = 0.5 * (tr.n_cross - 1) / (tr.crossings[tr.n_cross - 1] - tr.crossings[0]);
        ok(rc == 0 && fabs(f_meas - f_hz) < 3e-3 * f_hz,
           "V2 mode %d: free vibration at %.5f Hz = sqrt(lambda) / 2 pi = %.5f Hz (%d zero crossings)",
           mode + 1, f_meas, f_hz, tr.n_cross);
    }
    model2d_release(&m);
}

/* ---- V3 ------------------------------------------------------------------------------ */

static void test_energy(void)
{
    struct model2d m;
    struct model2d_options opt = {.friction = 0, .dampers = 0};
    double y[MODEL2D_MAX_STATE];
    if (load(&m, "models/crh-2d.params", &opt) != 0 || model2d_static_solve(&m, y, NULL) != 0) {
        ok(0, "V3: model and equilibrium");
        return;
    }
    double e_eq = model2d_energy(&m, y);
    /* car body 0.6 mm aside, 3 mm up, 0.3 mrad; bogie 0.15 mm aside: the frictionless
     * wheels then swing over ds -0.4 to +0.12 mm, on the crown of 60E1 (contact angle
     * 0.021 to 0.026 rad). S1002 on 60E1 1:40 (1360 mm, 14 mm) rests on the crown
     * 0.2-0.5 mm short of the jump of the tread contact point to the rail's shoulder
     * (the table's gap0 has a kink there, smoothed over one 0.1 mm cell): still
     * conservative, but resolving it costs BDF numerical dissipation of ~1e-3 to 1e-2,
     * which would measure the integrator, not the model. With relative_roll = exact
     * the rolled gap's passages (contact_roll.c's smooth minimum) add curvature the
     * integrator must resolve: the drift was 2.7e-4 at rtol 1e-9 and 1.3e-5 at 1e-11,
     * falling with the tolerance (integrator error, not a model that makes energy). */
    y[3 * MODEL2D_CAR + MODEL2D_Y] += 0.6e-3;
    y[3 * MODEL2D_CAR + MODEL2D_Z] += 3e-3;
    y[3 * MODEL2D_CAR + MODEL2D_PHI] += 0.3e-3;
    y[3 * MODEL2D_BOGIE + MODEL2D_Y] += 0.15e-3;
    struct trace tr = {.m = &m, .e0 = model2d_energy(&m, y), .ds_min = INFINITY, .ds_max = -INFINITY};
    double e_vib = tr.e0 - e_eq;
    int rc = run_cvode(&m, y, 10.0, 1e-11, 1e-13, 1e-3, &tr);
    ok(rc == 0 && tr.e_max_dev < 1e-4 * e_vib,
       "V3: energy drift %.2e J over 10 s = %.1e of the vibration energy %.3f J (< 1e-4)",
       tr.e_max_dev, tr.e_max_dev / e_vib, e_vib);
    ok(tr.ds_max - tr.ds_min > 0.1e-3 && tr.ds_max < 0.2e-3,
       "V3: the wheels swing across the crown, short of the shoulder jump (ds %.3f to %.3f mm)",
       tr.ds_min * 1e3, tr.ds_max * 1e3);
    model2d_release(&m);
}

/* ---- relative roll: contact point and moments ------------------------------------- */

/* Normal load (N, per lumped wheel) of one table point at penetration dz. */
static double point_load(const struct model2d *m, const struct contact_point *c, double dz)
{
    if (!(c->gap0_m < 0.5 * CONTACT_NO_POINT_GAP_M))
        return 0.0;
    return m->n_w * contact_hertz_force(-(c->gap0_m - m->gap_ref_m + dz) * c->cos_angle,
                                        m->hertz_G, NULL);
}

/* The left rail rolled 2 mrad outward (its field side down) from the static
 * equilibrium: the contact forces act at the contact points, so the roll moments on
 * the rail and the wheelset are those of the wheel-rail forces there (on 60E1 under
 * S1002 the crown contact lies ~1 mm from the head's centre line and the rail's
 * centroid 0.1 m below: the vertical load's arm matters as much as the lateral's). */
static void test_rolled_rail(void)
{
    struct model2d m;
    double y[MODEL2D_MAX_STATE], f[MODEL2D_MAX_DOF], zdot[MODEL2D_ZONES];
    struct model2d_wheel o;
    if (load(&m, "models/crh-2d.params", NULL) != 0 || model2d_static_solve(&m, y, NULL) != 0) {
        ok(0, "rolled rail: model and equilibrium");
        return;
    }
    const double *q = y, *v = y + m.nq, *z = y + 2 * m.nq;
    y[3 * MODEL2D_RAIL_L + MODEL2D_PHI] -= 0.002;
    memset(f, 0, sizeof f);
    struct model2d_pose ps;
    model2d_pose_init(&ps, &m, q, v);
    model2d_contact_force(&m, MODEL2D_LEFT, &ps, z, f, zdot, &o);
    struct contact_geometry g;
    contact_table_lookup(&m.table, o.ds_m, o.dphi_rad, &g);
    /* the forces on the rail at each contact point: -N grad(delta) in the pair frame
     * (track axes turned by the rail's roll, sigma = +1), no tangential force at rest */
    double ph = q[3 * MODEL2D_RAIL_L + MODEL2D_PHI], cs = cos(ph), sn = sin(ph);
    double pw = q[3 * MODEL2D_WHEELSET + MODEL2D_PHI];
    double ry = cos(pw) * m.wheel_r[MODEL2D_LEFT][0] - sin(pw) * m.wheel_r[MODEL2D_LEFT][1];
    double rz = sin(pw) * m.wheel_r[MODEL2D_LEFT][0] + cos(pw) * m.wheel_r[MODEL2D_LEFT][1];
    double want = 0, head = 0, want_w = 0;
    for (int l = 0; l < 2; l++) {
        const struct contact_point *c = l ? &g.flange : &g.tread;
        double n = point_load(&m, c, o.dz_m), gap = c->gap0_m - m.gap_ref_m + o.dz_m;
        double fy0 = -n * (c->dgap0_dds * c->cos_angle + gap * c->dcos_dds), fz0 = -n * c->cos_angle;
        double fy = cs * fy0 - sn * fz0, fz = sn * fy0 + cs * fz0;
        double ly0 = c->x_m, lz0 = c->z_m;
        double ly = -sn * m.rail_r[1] + cs * ly0 - sn * lz0, lz = cs * m.rail_r[1] + sn * ly0 + cs * lz0;
        want += ly * fz - lz * fy;
        head += (-sn * m.rail_r[1]) * fz - cs * m.rail_r[1] * fy;
        double ay0 = c->x_m - m.table.offset_m - o.ds_m, az0 = c->z_m + c->gap0_m;
        double ay = ry + cs * ay0 - sn * az0, az = rz + sn * ay0 + cs * az0;
        want_w += ay * (-fz) - az * (-fy);
    }
    double got = f[3 * MODEL2D_RAIL_L + MODEL2D_PHI], got_w = f[3 * MODEL2D_WHEELSET + MODEL2D_PHI];
    tap_diag("rail rolled 2 mrad (dphi %.2f mrad, Q/P %.4f): rail roll moment %.1f N m; the "
             "forces at the contact points %.1f N m, at the head centre %.1f N m",
             o.dphi_rad * 1e3, o.q_n / o.p_n, got, want, head);
    ok(fabs(got - want) < 0.03 * fabs(want) && fabs(head - want) > 0.2 * fabs(want),
       "the rail's roll moment is that of the forces at the contact points (%.0f / %.0f N m; "
       "at the head centre %.0f)", got, want, head);
    ok(fabs(got_w - want_w) < 0.01 * fabs(want_w),
       "the wheelset's roll moment is that of the forces at the contact points (%.0f / %.0f N m)",
       got_w, want_w);
    model2d_release(&m);
}

/* The contact forces are the gradient of the contact potential (Hertz + bristles),
 * with the rails and the wheelset rolled and shifted: the normal force derives from
 * the Hertz potential through the exact kinematics, relative roll included. */
static void test_contact_gradient(void)
{
    struct model2d m;
    struct model2d_options opt = {.friction = 0, .dampers = 0};
    double y[MODEL2D_MAX_STATE], f[MODEL2D_MAX_DOF], zdot[MODEL2D_ZONES];
    if (load(&m, "models/crh-2d.params", &opt) != 0 || model2d_static_solve(&m, y, NULL) != 0) {
        ok(0, "contact gradient: model and equilibrium");
        return;
    }
    y[3 * MODEL2D_RAIL_L + MODEL2D_PHI] -= 1.5e-3;
    y[3 * MODEL2D_RAIL_R + MODEL2D_PHI] += 0.7e-3;
    y[3 * MODEL2D_WHEELSET + MODEL2D_Y] += 0.3e-3;
    y[3 * MODEL2D_WHEELSET + MODEL2D_PHI] += 0.2e-3;
    double *q = y, *v = y + m.nq, *z = y + 2 * m.nq, worst = 0, fmax_ = 0;
    memset(f, 0, sizeof f);
    struct model2d_pose ps;
    model2d_pose_init(&ps, &m, q, v);
    for (int w = 0; w < MODEL2D_WHEELS; w++)
        model2d_contact_force(&m, w, &ps, z + MODEL2D_ZONES * w, f, zdot, NULL);
    for (int i = 0; i < m.nq; i++) {
        double h = 1e-8, s0 = y[i];
        y[i] = s0 + h;
        model2d_pose_init(&ps, &m, q, v);
        double ep = model2d_contact_energy(&m, &ps, z);
        y[i] = s0 - h;
        model2d_pose_init(&ps, &m, q, v);
        double em = model2d_contact_energy(&m, &ps, z);
        y[i] = s0;
        worst = fmax(worst, fabs(f[i] + (ep - em) / (2 * h)));
        fmax_ = fmax(fmax_, fabs(f[i]));
    }
    ok(worst < 1e-6 * fmax_, "contact forces = -grad of the contact potential, rails rolled: "
       "worst %.2g of the largest %.3g", worst / fmax_, fmax_);
    model2d_release(&m);
}

/* ---- the run's samples: model2d_observe against the full evaluation ----------------- */

struct observe_trace {
    const struct model2d *m;
    long samples, mismatches, flange, stop_closed, lifted;
};

static int same_wheel(const struct model2d_wheel *a, const struct model2d_wheel *b)
{
    int same = a->ds_m == b->ds_m && a->dz_m == b->dz_m && a->dphi_rad == b->dphi_rad &&
               a->q_n == b->q_n && a->p_n == b->p_n && a->lift_m == b->lift_m &&
               a->lifted == b->lifted && a->sliding == b->sliding && a->flange == b->flange &&
               a->clamped == b->clamped && a->derailed == b->derailed;
    for (int z = 0; z < MODEL2D_ZONES; z++)
        same &= a->delta_m[z] == b->delta_m[z] && a->angle_rad[z] == b->angle_rad[z] &&
                a->normal_n[z] == b->normal_n[z] && a->tangential_n[z] == b->tangential_n[z] &&
                a->slip_m_s[z] == b->slip_m_s[z] &&
                a->bristle_rate_m_s[z] == b->bristle_rate_m_s[z];
    return same;
}

static int observe_sample(double t, const double *y, void *user)
{
    struct observe_trace *tr = user;
    const struct model2d *m = tr->m;
    struct model2d_wheel w[MODEL2D_WHEELS];
    struct model2d_observation ob;
    struct model2d_pose ps;
    double g[MODEL2D_EVENTS];
    int clamped = model2d_eval(m, t, y, NULL, w);
    model2d_events(m, y, g);
    model2d_pose_init(&ps, m, y, y + m->nq);
    double stop = model2d_connector_stop_force(m, &ps, NULL), energy = model2d_energy(m, y);
    int same = model2d_observe(m, y, &ob) == clamped && ob.energy_j == energy &&
               ob.stop_force_n == stop && ob.stop_travel_m == g[MODEL2D_CONTACTS];
    for (int k = 0; k < MODEL2D_WHEELS; k++) {
        same &= same_wheel(&w[k], &ob.wheels[k]);
        tr->flange += w[k].flange;
        tr->lifted += w[k].lifted;
    }
    tr->stop_closed += g[MODEL2D_CONTACTS] > 0;
    tr->mismatches += !same;
    tr->samples++;
    return 0;
}

/* What the run samples (model2d_observe: the wheels' forces, the energy and the bump
 * stop, without the springs' forces) is, to the last bit, what the full evaluation,
 * model2d_energy, model2d_events and the stop force give, at every sample of a run
 * that closes the stop, loads a flange and lifts a wheel. */
static void test_observe(void)
{
    struct model2d m;
    double y[MODEL2D_MAX_STATE];
    if (load(&m, "models/crh-2d.params", NULL) != 0 || model2d_static_solve(&m, y, NULL) != 0) {
        ok(0, "observe: model and equilibrium");
        return;
    }
    /* car body 45 mm aside (10 mm into the 35 mm stop) and moving, wheelset 9 mm aside (flange) */
    y[3 * MODEL2D_CAR + MODEL2D_Y] += 0.045;
    y[m.nq + 3 * MODEL2D_CAR + MODEL2D_Y] = 0.3;
    y[3 * MODEL2D_WHEELSET + MODEL2D_Y] += 0.009;
    y[m.nq + 3 * MODEL2D_WHEELSET + MODEL2D_Z] = 0.05;
    struct observe_trace tr = {.m = &m};
    static int col_ptr[MODEL2D_MAX_STATE + 1], row_idx[MODEL2D_MAX_STATE * MODEL2D_MAX_STATE];
    double at[MODEL2D_MAX_STATE], typ[MODEL2D_MAX_STATE];
    int nnz;
    model2d_pattern(&m, col_ptr, row_idx, &nnz);
    model2d_scales(&m, 1e-8, at, typ);
    struct integrator_system sys = {.n = m.ny, .n_q = m.nq, .rhs = rhs, .col_ptr = col_ptr,
                                    .row_idx = row_idx, .nnz = nnz, .atol = at, .typical = typ,
                                    .user = &m};
    struct integrator_options o = {.t0 = 0, .t_end = 0.5, .rtol = 1e-6, .sample_dt_s = 5e-4,
                                   .sample = observe_sample, .sample_user = &tr};
    struct integrator_stats st;
    int rc = integrator_cvode_run(&sys, &o, y, &st);
    ok(rc == 0 && tr.samples == 1001 && tr.mismatches == 0,
       "observe: the sampled wheels, energy and stop equal the full evaluation's at all %ld "
       "samples (%ld differ)", tr.samples, tr.mismatches);
    long n = m.ny, *fill = st.klu_fill;
    ok(fill[0] >= n && fill[0] <= n * n && fill[1] >= n && fill[1] <= n * n &&
       st.klu_ordering == (fill[0] <= fill[1] ? 0 : 1),
       "KLU: factor entries with AMD %ld, COLAMD %ld (between n = %ld and n^2); the run uses %s, "
       "the smaller", fill[0], fill[1], n, st.klu_ordering ? "COLAMD" : "AMD");
    ok(tr.flange > 0 && tr.stop_closed > 0 && tr.lifted > 0,
       "observe: the run covers flange contact (%ld), the closed stop (%ld), a lifted wheel (%ld)",
       tr.flange, tr.stop_closed, tr.lifted);
    model2d_release(&m);
}

int main(void)
{
    test_track();
    test_static("models/crh-2d.params", "bolted", 15030 + 3890 + 2 * 1755);
    test_static("models/crh-2d.params", "mortar", 15030 + 3890 + 2 * 1755);
    test_static("models/rig-2d.params", "bolted", 16600 + 1000 + 2 * 1200);
    test_same_vehicle();
    test_stop_law();
    test_derailment();
    test_heights("models/crh-2d.params");
    test_heights("models/rig-2d.params");
    test_modes();
    test_energy();
    test_rolled_rail();
    test_contact_gradient();
    test_observe();
    return tap_done();
}
