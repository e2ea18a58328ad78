/* test_model3d.c — the 3D vehicle on the rigid track: static wheel loads (weight / 8,
 * left-right symmetry, Q'/P' in the rolled rail's frame), the centred running wheelset
 * on a smooth straight track, the decay of a lateral offset, the linear critical speed,
 * the wheelsets riding the vertical profile at walking pace, the car body's bounce and
 * pitch against the closed form of a two-stage suspension, and the lumped rail section
 * against the 2D model's. The sway and roll, the bump stop, the friction at rest, the
 * runs under the sine and the Jacobian's pattern: test_model3d_dynamics.c. Each run is a
 * few simulated seconds. */
#include "error.h"
#include "integrator.h"
#include "irregularity.h"
#include "job.h"
#include "model2d.h"
#include "model3d.h"
#include "model3d_static.h"
#include "solver.h"
#include "model3d_test.h"
#include "tap.h"
#include "solve3d.h"

#include <lapacke.h>

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* Q' / P' of the left wheel in the frame of its rolled rail (the table's frame; the
 * rail rolls at rest on the lumped track, 0 on the rigid one): the force (Q, -P) turned
 * back by the rail's roll into *qr, *pr; returns the hand value. The normal force is
 * -N grad(delta) with delta = -gap C(ds, dphi) (model3d_contact.c), so Q'_N / (N C) =
 * -d gap0/d ds + delta C' / C^2 (-d gap0/d ds = tan(a) by the envelope theorem; the
 * second term counts where S1002 on 60E1 rests, between the crown and the gauge
 * shoulder); a tangential force ft along the contact tangent (cos a, sin a) toward the
 * field side subtracts ft cos a: Q'/P' = (N C (-gap0' + delta C'/C^2) - ft cos a) / P'. */
static double rail_frame_qp(const struct model3d *m, const double *y, const struct model3d_wheel *w,
                            double ft, double *qr, double *pr)
{
    double phr = y[MODEL3D_RAIL_DOF(0, 2)], cr = cos(phr), sr = sin(phr);
    *qr = cr * w->q_n - sr * w->p_n;
    *pr = sr * w->q_n + cr * w->p_n;
    struct contact_geometry g;
    contact_table_lookup(&m->table, w->ds_m, w->dphi_rad, &g);
    const struct contact_point *c = &g.tread;
    double cn = c->cos_angle, slope = -c->dgap0_dds + w->delta_m[0] * c->dcos_dds / (cn * cn);
    return (w->normal_n[0] * cn * slope - ft * cos(c->angle_rad)) / *pr;
}

static void test_static(void)
{
    struct kvfile kv;
    struct model3d m;
    struct model3d_static_info info;
    double y[MODEL3D_NY];
    if (model3d_test_load(&m, &kv, NULL) < 0 || model3d_static_solve(&m, y, &info) < 0) {
        ok(0, "static equilibrium");
        return;
    }
    double want = m.vehicle_weight_n / MODEL3D_WHEELS, worst = 0, asym = 0;
    for (int w = 0; w < MODEL3D_WHEELS; w++)
        worst = fmax(worst, fabs(info.wheels[w].p_n / want - 1));
    for (int j = 0; j < MODEL3D_WHEELSETS; j++)
        asym = fmax(asym, fabs(info.wheels[2 * j].p_n - info.wheels[2 * j + 1].p_n) / want +
                              fabs(info.wheels[2 * j].q_n - info.wheels[2 * j + 1].q_n) / want);
    ok(worst < 1e-6, "static wheel loads = weight / 8 = %.3f kN within %.2g (%ld Newton iterations)",
       want * 1e-3, worst, info.iterations);
    ok(asym < 1e-9, "left and right wheels carry the same P and Q (%.2g)", asym);
    double qr, pr, want_qp = rail_frame_qp(&m, y, &info.wheels[0], 0.0, &qr, &pr);
    ok(fabs(qr / pr - want_qp) < 1e-3 * want_qp,
       "static Q'/P' %.6f in the rolled rail's frame = -d gap0/d ds + delta C' / C^2 = %.6f "
       "(rail rolled %.3f mrad; track-axes Q/P %.6f)", qr / pr, want_qp,
       y[MODEL3D_RAIL_DOF(0, 2)] * 1e3, info.wheels[0].q_n / info.wheels[0].p_n);
    model3d_release(&m);
    kvfile_release(&kv);
}

/* ---- runs through the solver ----------------------------------------------------------- */

/* On the smooth straight track the running wheelsets stay centred and their Q/P is
 * steady: the static tan(angle) less the spin creep of the coned contact, which pushes
 * each wheel toward its flange by f23 sin(angle) / r (Kalker), reduced by the
 * Shen-Hedrick-Elkins factor k(beta) = 1 - beta / 3 + beta^2 / 27 at beta = f / (mu N)
 * (no longitudinal creep: the wheelset rolls at the centred radius), in the rolled
 * rail's frame (rail_frame_qp): Q'/P' = (N C (-gap0' + delta C'/C^2) - k f23 sin a / r
 * cos a) / P'. Returns the equilibrium's track-axes Q/P, which the running model must
 * hold. */
static double rolling_qp(const char *track)
{
    struct kvfile kv;
    struct model3d m;
    struct model3d_options opt = {.track = track, .dampers = 1, .creep = 1};
    struct model3d_static_info info;
    double y[MODEL3D_NY], want = NAN;
    if (model3d_test_load(&m, &kv, &opt) == 0 && (m.speed_m_s = 300 / 3.6) > 0 &&
        model3d_static_solve(&m, y, &info) == 0) {
        const struct model3d_wheel *w = &info.wheels[0];
        double a = w->angle_rad[0], spin = m.f23_ref_n_m * (w->normal_n[0] / m.n_ref_n) * sin(a) /
                                            m.radius_ref_m;
        double beta = spin / (m.mu * w->normal_n[0]);
        spin *= 1 - beta / 3 + beta * beta / 27;
        double qr, pr, want_r = rail_frame_qp(&m, y, w, spin, &qr, &pr);
        ok(fabs(qr / pr - want_r) < 1e-4, "rolling equilibrium at 300 km/h (%s track): Q'/P' %.5f in the "
           "rail's frame, expected %.5f", track, qr / pr, want_r);
        want = w->q_n / w->p_n;
        model3d_release(&m);
    }
    kvfile_release(&kv);
    return want;
}

static void test_smooth_track(void)
{
    double want = rolling_qp("lumped"), want_rigid = rolling_qp("rigid");
    struct peaks p;
    int rc = solve(&p, "state=B", "speed_kmh=300", "irregularity=off", "duration_s=2", NULL);
    ok(rc == 0 && p.max_rel_lat_mm < 1e-6 && fabs(p.max_unloading) < 1e-4,
       "smooth straight track at 300 km/h: the wheelsets stay centred (rel. lateral %.2g mm, dP/P %.2g)",
       p.max_rel_lat_mm, p.max_unloading);
    ok(rc == 0 && fabs(p.max_qp - p.max_qp_005) < 1e-6 && fabs(p.max_qp - want) < 2e-4,
       "  Q/P steady at %.5f (0.05 s rule %.5f): tan(angle) less the spin creep, %.5f", p.max_qp,
       p.max_qp_005, want);
    rc = solve(&p, "state=B", "speed_kmh=300", "irregularity=off", "duration_s=1", "track=rigid", NULL);
    ok(rc == 0 && p.max_rel_lat_mm < 1e-6 && fabs(p.max_qp - want_rigid) < 2e-4,
       "  the same on the rigid track (Q/P %.5f, expected %.5f, rel. lateral %.2g mm)", p.max_qp,
       want_rigid, p.max_rel_lat_mm);
}

/* ---- direct runs of the model -------------------------------------------------------- */

#define MAX_SAMPLES 20001

struct series {
    int dof;
    long n;
    double t[MAX_SAMPLES], x[MAX_SAMPLES];
};

static int sample(double t, const double *y, void *user)
{
    struct series *s = user;
    if (s->n < MAX_SAMPLES) {
        s->t[s->n] = t;
        s->x[s->n++] = y[s->dof];
    }
    return 0;
}

static int run(struct model3d *m, double *y, double t_end, struct series *s)
{
    struct integrator_system sys = model3d_test_system(m, 1e-9);
    struct integrator_options o = {.t0 = 0, .t_end = t_end, .rtol = 1e-8, .sample_dt_s = 1e-3,
                                   .sample = sample, .sample_user = s};
    struct integrator_stats st;
    s->n = 0;
    return integrator_cvode_run(&sys, &o, y, &st);
}

static double max_abs(const struct series *s, double t0, double t1, double ref)
{
    double m = 0;
    for (long i = 0; i < s->n; i++)
        if (s->t[i] >= t0 && s->t[i] < t1)
            m = fmax(m, fabs(s->x[i] - ref));
    return m;
}

static struct series series_buf;

/* Hunting: a 3 mm lateral offset of every wheelset on the smooth straight track. With
 * Table 5's suspension and S1002 on 60E1 (equivalent conicity 0.18 at 3 mm) the offset
 * decays at 100 km/h; at 300 km/h, below this model's critical speed
 * (test_critical_speed), it decays more slowly (Re -0.22 1/s): the check there is
 * that the wheelsets stay off the flanges (below 4 mm). */
static void test_lateral_decay(void)
{
    struct kvfile kv;
    struct model3d m;
    double y0[MODEL3D_NY], y[MODEL3D_NY];
    if (model3d_test_load(&m, &kv, NULL) < 0 || model3d_static_solve(&m, y0, NULL) < 0) {
        ok(0, "model");
        return;
    }
    struct series *s = &series_buf;
    s->dof = MODEL3D_DOF_PER_BODY * MODEL3D_WHEELSET_0 + MODEL3D_Y;
    double amp[2][2];
    const double speeds[2] = {100, 300};
    for (int k = 0; k < 2; k++) {
        memcpy(y, y0, sizeof y);
        for (int j = 0; j < MODEL3D_WHEELSETS; j++)
            y[MODEL3D_DOF_PER_BODY * (MODEL3D_WHEELSET_0 + j) + MODEL3D_Y] = 0.003;
        m.speed_m_s = speeds[k] / 3.6;
        int rc = run(&m, y, 8.0, s);
        amp[k][0] = rc == 0 ? max_abs(s, 0, 1, 0) : NAN;
        amp[k][1] = rc == 0 ? max_abs(s, 7, 8, 0) : NAN;
    }
    ok(amp[0][1] < 0.15 * amp[0][0], "100 km/h: a 3 mm lateral offset decays to %.3f mm in 8 s",
       amp[0][1] * 1e3);
    ok(amp[1][1] < 0.004, "300 km/h: the wheelsets stay off the flanges (%.3f mm in the 8th second)",
       amp[1][1] * 1e3);
    printf("# note: leading wheelset lateral amplitude, first and 8th second: 100 km/h %.2f / %.2f mm, "
           "300 km/h %.2f / %.2f mm\n",
           amp[0][0] * 1e3, amp[0][1] * 1e3, amp[1][0] * 1e3, amp[1][1] * 1e3);
    model3d_release(&m);
    kvfile_release(&kv);
}

/* Largest real part (1/s) of the eigenvalues of the linearised model about its rolling
 * equilibrium at speed_kmh (forward-difference Jacobian of the right-hand side; LAPACKE
 * dgeev), and the frequency of that mode (Hz). */
static double least_damped(struct model3d *m, double speed_kmh, double *freq_hz)
{
    static double J[MODEL3D_NY * MODEL3D_NY];
    double y0[MODEL3D_NY], y[MODEL3D_NY], f0[MODEL3D_NY], f1[MODEL3D_NY];
    double wr[MODEL3D_NY], wi[MODEL3D_NY];
    int n = MODEL3D_NY;
    m->speed_m_s = speed_kmh / 3.6;
    if (model3d_static_solve(m, y0, NULL) < 0)
        return NAN;
    model3d_eval(m, 0, y0, f0, NULL);
    for (int j = 0; j < n; j++) {
        memcpy(y, y0, sizeof y);
        double h = j < MODEL3D_NQ ? 1e-7 : 1e-6;
        y[j] += h;
        model3d_eval(m, 0, y, f1, NULL);
        for (int i = 0; i < n; i++)
            J[i * n + j] = (f1[i] - f0[i]) / h;
    }
    if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n, J, n, wr, wi, NULL, 1, NULL, 1) != 0)
        return NAN;
    double best = -INFINITY;
    for (int i = 0; i < n; i++)   /* oscillatory modes below 30 Hz (the vehicle's) */
        if (wi[i] > 0.5 && wi[i] < 2 * M_PI * 30 && wr[i] > best) {
            best = wr[i];
            *freq_hz = wi[i] / (2 * M_PI);
        }
    return best;
}

/* Linear stability against speed: the critical speed by bisection between 100 and
 * 600 km/h, the mode that loses its damping there. */
static void test_critical_speed(void)
{
    struct kvfile kv;
    struct model3d m;
    if (model3d_test_load(&m, &kv, NULL) < 0) {
        ok(0, "model");
        return;
    }
    double f_lo = NAN, f_hi = NAN, lo = 100, hi = 600;
    double re_lo = least_damped(&m, lo, &f_lo), re_hi = least_damped(&m, hi, &f_hi);
    ok(re_lo < 0, "linearised at 100 km/h every vehicle mode is damped (largest Re %.3f 1/s at %.2f Hz)",
       re_lo, f_lo);
    if (re_hi > 0) {
        double f = NAN;
        for (int it = 0; it < 12; it++) {
            double mid = 0.5 * (lo + hi), fm = NAN;
            if (least_damped(&m, mid, &fm) < 0)
                lo = mid;
            else {
                hi = mid;
                f = fm;
            }
        }
        printf("# note: linear critical speed %.0f km/h (mode %.2f Hz; Re %.3f 1/s at 600 km/h)\n",
               0.5 * (lo + hi), f, re_hi);
    } else {
        printf("# note: linearly stable up to 600 km/h\n");
    }
    model3d_release(&m);
    kvfile_release(&kv);
}

/* The irregularity under each wheel at x = x0 + V t + x_wheelset: at walking pace on the
 * rigid track each wheelset rides the vertical profile, its height following the rail
 * under it to within the change of its Hertz deflection; the rear wheelset sees the
 * same profile as the front one (2 l_c + 2 l_w) / V later. */
static void test_follows_profile(void)
{
    struct kvfile kv, ikv = {0};
    struct model3d m;
    struct model3d_options opt = {.track = "rigid"};
    struct irregularity_spectrum spec;
    struct irregularity irr = {0};
    double y0[MODEL3D_NY], y[MODEL3D_NY];
    if (model3d_test_load(&m, &kv, &opt) < 0 || kvfile_read(&ikv, "models/irregularity-class6.params") < 0 ||
        irregularity_spectrum_read(&spec, &ikv) < 0 || irregularity_generate(&irr, &spec, 5) < 0) {
        ok(0, "model and irregularity");
        return;
    }
    m.speed_m_s = 10 / 3.6;
    if (model3d_static_solve(&m, y0, NULL) < 0) {
        ok(0, "static");
        return;
    }
    m.irr = &irr;
    m.irr_ramp_m = 2.0;
    m.x0_m = -m.x_body_m[MODEL3D_WHEELSET_0];
    struct series *s = &series_buf;
    double worst[2] = {0, 0}, range[2] = {0, 0};
    for (int k = 0; k < 2; k++) {
        int body = MODEL3D_WHEELSET_0 + (k == 0 ? 0 : 3);
        s->dof = MODEL3D_DOF_PER_BODY * body + MODEL3D_Z;
        memcpy(y, y0, sizeof y);
        if (run(&m, y, 12.0, s) < 0) {
            ok(0, "run");
            return;
        }
        double lo = INFINITY, hi = -INFINITY;
        for (long i = 0; i < s->n; i++) {
            double x = m.x0_m + m.speed_m_s * s->t[i] + m.x_body_m[body];
            if (x < m.irr_ramp_m)
                continue;
            double v = irregularity_at(&irr, IRREGULARITY_VERTICAL, x);
            worst[k] = fmax(worst[k], fabs(s->x[i] - y0[s->dof] - v));
            lo = fmin(lo, v);
            hi = fmax(hi, v);
        }
        range[k] = hi - lo;
    }
    ok(worst[0] < 0.05 * range[0] && worst[1] < 0.05 * range[1],
       "10 km/h, rigid track: the leading and trailing wheelsets ride the profile under them "
       "(%.4f / %.4f mm off over a %.2f / %.2f mm range)", worst[0] * 1e3, worst[1] * 1e3,
       range[0] * 1e3, range[1] * 1e3);
    irregularity_release(&irr);
    kvfile_release(&ikv);
    model3d_release(&m);
    kvfile_release(&kv);
}

/* Mean period from the upward zero crossings of x - ref (linear interpolation). */
static double frequency(const struct series *s, double ref)
{
    double first = NAN, last = NAN;
    int count = 0;
    for (long i = 1; i < s->n; i++) {
        double a = s->x[i - 1] - ref, b = s->x[i] - ref;
        if (a < 0 && b >= 0) {
            double tc = s->t[i - 1] + (s->t[i] - s->t[i - 1]) * a / (a - b);
            if (count == 0)
                first = tc;
            last = tc;
            count++;
        }
    }
    return count >= 2 ? (count - 1) / (last - first) : NAN;
}

/* Two-stage suspension, wheelsets fixed: car mass mc (or pitch inertia / l^2) on the
 * secondary Ks over the bogies 2 mb on the primary Kp; the lower root of
 * mc M w^4 - (mc (Ks + Kp) + M Ks) w^2 + Ks Kp = 0, M = 2 mb. */
static double two_stage_low(double mc, double mb2, double ks, double kp)
{
    double a = mc * mb2, b = -(mc * (ks + kp) + mb2 * ks), c = ks * kp;
    return sqrt((-b - sqrt(b * b - 4 * a * c)) / (2 * a));
}

static void test_bounce_pitch(void)
{
    struct kvfile kv;
    struct model3d m;
    struct model3d_options opt = {.dampers = 0, .creep = 0};
    double y0[MODEL3D_NY], y[MODEL3D_NY];
    if (model3d_test_load(&m, &kv, &opt) < 0 || model3d_static_solve(&m, y0, NULL) < 0) {
        ok(0, "model");
        return;
    }
    double ks = 0, kp = 0, l = m.x_body_m[MODEL3D_BOGIE_FRONT];
    for (int i = 0; i < m.n_springs; i++) {
        if (m.springs[i].a == MODEL3D_CAR)
            ks += m.springs[i].k[2];
        else if (m.springs[i].a < MODEL3D_WHEELSET_0)
            kp += m.springs[i].k[2];
    }
    double mc = m.mass[MODEL3D_Z], mb2 = 2 * m.mass[MODEL3D_DOF_PER_BODY + MODEL3D_Z];
    double jc = m.mass[MODEL3D_PITCH] / (l * l);
    struct series *s = &series_buf;
    for (int mode = 0; mode < 2; mode++) {
        double mass = mode == 0 ? mc : jc, w = two_stage_low(mass, mb2, ks, kp);
        double a = 0.01, ratio = 1 - w * w * mass / ks;     /* bogie / car in the mode */
        memcpy(y, y0, sizeof y);
        int zf = MODEL3D_DOF_PER_BODY * MODEL3D_BOGIE_FRONT + MODEL3D_Z;
        int zr = MODEL3D_DOF_PER_BODY * MODEL3D_BOGIE_REAR + MODEL3D_Z;
        if (mode == 0) {
            y[MODEL3D_Z] += a;
            y[zf] += a * ratio;
            y[zr] += a * ratio;
        } else {            /* pitch beta: the front end moves by -l beta */
            y[MODEL3D_PITCH] += a / l;
            y[zf] -= a * ratio;
            y[zr] += a * ratio;
        }
        s->dof = mode == 0 ? MODEL3D_Z : MODEL3D_PITCH;
        double ref = y0[s->dof];
        int rc = run(&m, y, 6.0, s);
        double f = rc == 0 ? frequency(s, ref) : NAN, want = w / (2 * M_PI);
        ok(fabs(f / want - 1) < 0.02, "car body %s: %.4f Hz, two-stage closed form %.4f Hz (%+.2f %%)",
           mode == 0 ? "bounce" : "pitch", f, want, 100 * (f / want - 1));
    }
    model3d_release(&m);
    kvfile_release(&kv);
}

/* The lumped rail section under each wheel against the 2D model's rail (the same
 * derivation from the same rail and fastener data, per wheel: the 2D rail carries
 * wheelsets_per_section wheels): masses, roll inertia, and the supports' stiffness in
 * lateral, vertical and roll translation about the centroid, summed over the springs. */
static void rail_supports(const struct model3d *m, double k[3])
{
    k[0] = k[1] = k[2] = 0;
    for (int i = 0; i < m->n_springs; i++) {
        const struct model3d_spring *s = &m->springs[i];
        if (s->a != MODEL3D_RAIL_BODY(0))
            continue;
        k[0] += s->k[1];
        k[1] += s->k[2];
        k[2] += s->k[2] * s->ra[1] * s->ra[1] + s->k[1] * s->ra[2] * s->ra[2];
    }
}

static void test_rail_section(void)
{
    struct kvfile kv, kv2 = {0};
    struct model3d m;
    struct model2d m2;
    if (model3d_test_load(&m, &kv, NULL) < 0 || kvfile_read(&kv2, "models/crh-2d.params") < 0 ||
        model2d_init(&m2, &kv2, NULL) < 0) {
        ok(0, "models");
        return;
    }
    double k3[3], k2[3] = {0, 0, 0};
    rail_supports(&m, k3);
    for (int i = 0; i < m2.n_springs; i++) {
        const struct model2d_spring *s = &m2.springs[i];
        if (s->a != MODEL2D_RAIL_L)
            continue;
        k2[0] += s->k[0] / m2.n_w;
        k2[1] += s->k[1] / m2.n_w;
        k2[2] += (s->k[1] * s->ra[0] * s->ra[0] + s->k[0] * s->ra[1] * s->ra[1]) / m2.n_w;
    }
    const double *ms = &m.mass[MODEL3D_RAIL_DOF(0, 0)];
    const double *m2s = &m2.mass[3 * MODEL2D_RAIL_L];
    double worst = 0;
    for (int c = 0; c < 3; c++)
        worst = fmax(worst, fmax(fabs(ms[c] / (m2s[c] / m2.n_w) - 1), fabs(k3[c] / k2[c] - 1)));
    ok(worst < 1e-12, "the 3D rail section is the 2D model's: %.1f / %.1f kg, roll %.3f kg m2; "
       "supports %.1f / %.1f MN/m, roll %.1f kN m/rad (%.1g apart)", ms[0], ms[1], ms[2], k3[0] * 1e-6,
       k3[1] * 1e-6, k3[2] * 1e-3, worst);
    model2d_release(&m2);
    kvfile_release(&kv2);
    model3d_release(&m);
    kvfile_release(&kv);
}

int main(void)
{
    test_static();
    test_smooth_track();
    test_lateral_decay();
    test_critical_speed();
    test_follows_profile();
    test_bounce_pitch();
    test_rail_section();
    return tap_done();
}
