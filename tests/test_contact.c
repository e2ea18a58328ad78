/* test_contact.c — Hertz normal force against its closed form and against Hertz
 * theory, stick and slip of the elasto-plastic friction law (integrated), the
 * cone-and-flange contact table on an analytic 60 kg/m-like rail head, and S1002 on
 * 60E1 (flangeway clearance, equivalent conicity, the two-point force, the gauge sets).
 * The contact at a relative roll of wheel and rail: test_contact_roll_geometry.c. */
#include "contact.h"
#include "error.h"
#include "tap.h"

#include <string.h>

/* ---- Hertz ------------------------------------------------------------------- */

/* Complete elliptic integrals K(e), E(e) by the arithmetic-geometric mean. */
static void elliptic_KE(double e, double *K, double *E)
{
    double a = 1.0, b = sqrt(1.0 - e * e), sum = 0.5 * e * e, pow2 = 0.5;
    while (fabs(a - b) > 1e-15 * a) {
        double an = 0.5 * (a + b), c = 0.5 * (a - b);
        b = sqrt(a * b);
        a = an;
        pow2 *= 2.0;
        sum += pow2 * c * c;
    }
    *K = M_PI / (2.0 * a);
    *E = *K * (1.0 - sum);
}

/* Hertz elliptical contact (K. L. Johnson, Contact Mechanics, 1985, sec. 4.2 /
 * eqs. 3.58-3.60): approach delta of two steel bodies with relative curvatures
 * A < B under load N. */
static double hertz_delta(double A, double B, double Estar, double N)
{
    double lo = 1e-9, hi = 1.0 - 1e-12, K, E;
    for (int i = 0; i < 200; i++) {          /* B/A = (E/(1-e^2) - K) / (K - E) */
        double e = 0.5 * (lo + hi);
        elliptic_KE(e, &K, &E);
        double ratio = (E / (1.0 - e * e) - K) / (K - E);
        if (ratio < B / A)
            lo = e;
        else
            hi = e;
    }
    double e = 0.5 * (lo + hi);
    elliptic_KE(e, &K, &E);
    double a = cbrt(3.0 * N * (K - E) / (2.0 * M_PI * Estar * A * e * e));
    double b = a * sqrt(1.0 - e * e);
    double p0 = 3.0 * N / (2.0 * M_PI * a * b);
    return p0 * b * K / Estar;
}

static void test_hertz(void)
{
    double G = contact_hertz_G(0.43, CONTACT_TREAD_CONED);
    is_rel(G, 5.182381737e-8, 1e-9, "Zhai coned G(R = 0.43 m) = 4.57e-8 * 0.43^-0.149 = 5.1824e-8");
    is_rel(contact_hertz_G(0.43, CONTACT_TREAD_WORN), 4.253421601e-8, 1e-9,
           "Zhai worn G(R = 0.43 m) = 3.86e-8 * 0.43^-0.115 = 4.2534e-8");
    ok(contact_hertz_G(0.46, CONTACT_TREAD_CONED) < G, "G decreases with the wheel radius");

    double worst = 0.0, worst_k = 0.0;
    for (double N = 1e2; N <= 4e5; N *= 1.7) {
        double delta = G * pow(N, 2.0 / 3.0);         /* closed form delta = G N^{2/3} */
        double k, back = contact_hertz_force(delta, G, &k);
        worst = fmax(worst, fabs(back - N) / N);
        double h = 1e-6 * delta;
        double fd = (contact_hertz_force(delta + h, G, NULL)
                     - contact_hertz_force(delta - h, G, NULL)) / (2 * h);
        worst_k = fmax(worst_k, fabs(fd - k) / k);
    }
    ok(worst < 1e-12, "Hertz round trip N -> delta = G N^(2/3) -> N, worst rel. error %.2g", worst);
    ok(worst_k < 1e-7, "Hertz stiffness dN/ddelta against central differences, worst %.2g", worst_k);
    double k = 1;
    ok(contact_hertz_force(-1e-6, G, &k) == 0 && k == 0, "no force, no stiffness in separation");
    ok(contact_hertz_force(0.0, G, &k) == 0 && k == 0, "no force at first touch");

    /* Zhai's fit against Hertz theory for a coned wheel of R = 0.43 m on the R300
     * crown of a 60 kg/m rail, E = 206 GPa, nu = 0.3 (PAPER.md, Table 3): the fit
     * was made for such pairs, so they agree within its stated scatter (10 %). */
    double Estar = 206e9 / (2.0 * (1.0 - 0.3 * 0.3));
    double A = 1.0 / (2.0 * 0.43), B = 1.0 / (2.0 * 0.300);
    double Gh = hertz_delta(A, B, Estar, 7e4) / pow(7e4, 2.0 / 3.0);
    tap_diag("Hertz theory G = %.4g m/N^(2/3), Zhai coned G = %.4g (ratio %.3f)", Gh, G, G / Gh);
    ok(fabs(G / Gh - 1.0) < 0.10, "Zhai's G within 10 %% of Hertz theory for R 0.43 m on R300");
    double Gh2 = hertz_delta(A, B, Estar, 2e4) / pow(2e4, 2.0 / 3.0);
    is_rel(Gh2, Gh, 1e-9, "Hertz theory: delta proportional to N^(2/3)");
}

/* ---- friction -------------------------------------------------------------------- */

/* A wheel of mass m on a fixed rail, pushed along s by load(t), held by the bristle:
 * y = (x, v, z). Integrated by classical RK4. */
struct slider {
    struct contact_friction f;
    double m, N;
    double (*load)(double t, const struct slider *s);
    double mean, amp, freq, ramp;
};

static double smooth_ramp(double t, double T)
{
    double u = t >= T ? 1.0 : t / T;
    return u * u * (3.0 - 2.0 * u);
}

static double load_static(double t, const struct slider *s)
{
    return s->mean * smooth_ramp(t, s->ramp);
}

static double load_wave(double t, const struct slider *s)
{
    double r = smooth_ramp(t, s->ramp);
    return r * (s->mean + s->amp * sin(2.0 * M_PI * s->freq * t));
}

static void slider_rhs(const struct slider *s, double t, const double y[3], double dy[3])
{
    double rate, T = contact_friction_force(&s->f, s->N, y[1], y[2], &rate);
    dy[0] = y[1];
    dy[1] = (s->load(t, s) - T) / s->m;    /* the force on the wheel is -T */
    dy[2] = rate;
}

static void slider_run(const struct slider *s, double t_end, double dt, double y[3])
{
    size_t steps = (size_t)llround(t_end / dt);
    for (size_t i = 0; i < steps; i++) {
        double t = (double)i * dt, k1[3], k2[3], k3[3], k4[3], tmp[3];
        slider_rhs(s, t, y, k1);
        for (int j = 0; j < 3; j++)
            tmp[j] = y[j] + 0.5 * dt * k1[j];
        slider_rhs(s, t + 0.5 * dt, tmp, k2);
        for (int j = 0; j < 3; j++)
            tmp[j] = y[j] + 0.5 * dt * k2[j];
        slider_rhs(s, t + 0.5 * dt, tmp, k3);
        for (int j = 0; j < 3; j++)
            tmp[j] = y[j] + dt * k3[j];
        slider_rhs(s, t + dt, tmp, k4);
        for (int j = 0; j < 3; j++)
            y[j] += dt / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
}

static void test_friction(void)
{
    /* A wheel-sized mass under a 70 kN wheel load; k_t 1e8 N/m, damping ratio 0.5. */
    struct slider s = {.m = 1000.0, .N = 7e4, .ramp = 1.0};
    s.f.mu = 0.3;
    s.f.k_t_n_per_m = 1e8;
    s.f.c_t_ns_per_m = 2.0 * 0.5 * sqrt(1e8 * 1000.0);
    double muN = s.f.mu * s.N, zss = muN / s.f.k_t_n_per_m;

    /* Static load 0.9 mu N, ramped in over 1 s, held to 10 s. */
    s.load = load_static;
    s.mean = 0.9 * muN;
    double y[3] = {0, 0, 0}, y5[3];
    slider_run(&s, 5.0, 1e-4, y);
    memcpy(y5, y, sizeof y);
    slider_run(&s, 5.0, 1e-4, y);     /* the load is constant from 1 s; t = 5 -> 10 s */
    double slip = y[0] - y[2];
    ok(fabs(slip) < 1e-9, "0.9 mu N static: slip (x - z) after 10 s = %.3g m (< 1e-9)", slip);
    ok(fabs(y[0] - y5[0]) < 1e-9, "0.9 mu N static: drift from 5 s to 10 s = %.3g m (< 1e-9)",
       y[0] - y5[0]);
    is_rel(y[0], s.mean / s.f.k_t_n_per_m, 1e-6, "0.9 mu N static: elastic deflection F / k_t");

    /* Oscillating load 0.5 +- 0.4 mu N at 2 Hz for 10 s: a LuGre bristle creeps here;
     * the elasto-plastic one does not. */
    s.load = load_wave;
    s.mean = 0.5 * muN;
    s.amp = 0.4 * muN;
    s.freq = 2.0;
    double w[3] = {0, 0, 0};
    slider_run(&s, 10.0, 1e-4, w);
    ok(fabs(w[0] - w[2]) < 1e-9, "0.5 +- 0.4 mu N at 2 Hz, 10 s: slip %.3g m (< 1e-9)", w[0] - w[2]);

    /* 1.1 mu N: slides, with T = mu N. */
    s.load = load_static;
    s.mean = 1.1 * muN;
    s.ramp = 0.5;
    double q[3] = {0, 0, 0};
    slider_run(&s, 3.0, 1e-4, q);
    double rate, T = contact_friction_force(&s.f, s.N, q[1], q[2], &rate);
    is_rel(T, muN, 1e-6, "1.1 mu N: sliding friction force equals mu N");
    ok(q[0] - q[2] > 0.1 && q[1] > 0, "1.1 mu N: the wheel slides (slip %.3g m, v %.3g m/s)",
       q[0] - q[2], q[1]);
    /* From the end of the ramp (0.5 s) the wheel accelerates at 0.1 mu N / m; during
     * the ramp it gains less than 0.1 mu N / m * 0.5 s. */
    double acc = 0.1 * muN / s.m;
    ok(q[1] >= acc * 2.5 && q[1] <= acc * 3.0,
       "1.1 mu N: slip velocity %.4g m/s within [%.4g, %.4g] of (F - mu N)/m", q[1], acc * 2.5,
       acc * 3.0);

    /* Sign and continuity. */
    double T1 = contact_friction_force(&s.f, s.N, 1e-3, 0.0, NULL);
    double T2 = contact_friction_force(&s.f, s.N, -1e-3, 0.0, NULL);
    ok(T1 > 0 && T2 < 0, "the rail is dragged the way the wheel slips");
    double zt = 0.97 * zss, ra, rb;
    double Ta = contact_friction_force(&s.f, s.N, 1e-12, zt, &ra);
    double Tb = contact_friction_force(&s.f, s.N, -1e-12, zt, &rb);
    ok(fabs(Ta - Tb) < 1e-6 && fabs(ra - rb) < 1e-11,
       "force and bristle rate continuous through v = 0 in the transition zone");
    double Ts = contact_friction_force(&s.f, s.N, 0.0, 0.5 * zss, &ra);
    is_rel(Ts, 0.5 * muN, 1e-12, "stick: T = k_t z at rest");
    ok(ra == 0.0, "stick: the bristle does not move at rest");
    Ts = contact_friction_force(&s.f, s.N, 0.2, zss, &ra);
    is_rel(Ts, muN, 1e-12, "steady sliding at z = zss: T = mu N");
    ok(fabs(ra) < 1e-12, "steady sliding at z = zss: dz/dt = 0");
    Ts = contact_friction_force(&s.f, 0.0, 0.3, 0.5 * zss, &ra);
    ok(Ts == 0.0, "lifted wheel (N = 0): no friction force");
    ok(ra < 0.3, "lifted wheel: the stored bristle relaxes");
    Ts = contact_friction_force(&s.f, 0.5 * s.N, 0.0, zss, &ra);
    is_rel(Ts, 0.5 * muN, 1e-12, "unloading to N/2 with the bristle at the old limit: T = mu N/2");
}

/* ---- contact table: cone and flange on a rail head -------------------------------- */

/* An analytic rail head of 60 kg/m proportions for this test: R300 crown, R13
 * corners, 1:20 sides, 73 mm wide at the corners' tangent points, down to 40 mm. */
static int rail_head(struct profile *p)
{
    const double R = 0.300, r = 0.013, half = 0.0365, depth = 0.040;
    double xc = half - r, zc = -R + sqrt((R - r) * (R - r) - xc * xc);
    double x1 = xc * R / (R - r);                       /* crown meets corner */
    double nx = 20.0 / sqrt(401.0), nz = 1.0 / sqrt(401.0);
    double xt = xc + r * nx, zt = zc + r * nz;          /* corner meets 1:20 side */
    double xe = xt + (zt + depth) / 20.0;
    size_t cap = (size_t)(2 * xe / 1e-4) + 8;
    p->name = strdup("test-head");
    p->s_m = malloc(cap * sizeof(double));
    p->z_m = malloc(cap * sizeof(double));
    p->n = 0;
    if (!p->name || !p->s_m || !p->z_m)
        return -1;
    for (size_t i = 0;; i++) {
        double s = -xe + (double)i * 1e-4, a = fabs(s), z;
        if (s > xe + 1e-12)
            break;
        if (a <= x1)
            z = -R + sqrt(R * R - s * s);
        else if (a <= xt)
            z = zc + sqrt(r * r - (a - xc) * (a - xc));
        else
            z = zt - 20.0 * (a - xt);
        p->s_m[p->n] = s;
        p->z_m[p->n] = z;
        p->n++;
    }
    return 0;
}

static int mirror(struct profile *dst, const struct profile *src)
{
    dst->name = strdup("mirror");
    dst->n = src->n;
    dst->s_m = malloc(src->n * sizeof(double));
    dst->z_m = malloc(src->n * sizeof(double));
    if (!dst->name || !dst->s_m || !dst->z_m)
        return -1;
    for (size_t i = 0; i < src->n; i++) {
        dst->s_m[i] = -src->s_m[src->n - 1 - i];
        dst->z_m[i] = src->z_m[src->n - 1 - i];
    }
    return 0;
}

static void test_cone_table(void)
{
    struct cone_flange cf = {.tread_slope_inv = 40, .flange_offset_m = 0.034,
                             .flange_angle_rad = 70 * M_PI / 180, .flange_height_m = 0.028,
                             .root_radius_m = 0.015};
    struct profile wheel = {0}, rail = {0}, mw = {0}, mr = {0};
    struct contact_table t = {0}, tm = {0};
    ok(profile_cone_flange(&wheel, &cf) == RQ_OK, "cone-and-flange wheel generated");
    ok(rail_head(&rail) == 0, "analytic rail head");
    const double ds0 = -0.012, ds1 = 0.016;
    const size_t n = 561;                               /* 0.05 mm steps */
    int rc = contact_table_build(&t, &wheel, &rail, 0.43, ds0, ds1, n, 0.01, 5);
    ok(rc == RQ_OK, "contact table built (%zu x %zu)", t.n_ds, t.n_dphi);
    if (rc != RQ_OK)
        goto done;
    double a40 = atan(1.0 / 40.0);
    tap_diag("cone-flange on the head: offset %.3f mm, flangeway clearance %.3f mm",
             t.offset_m * 1e3, t.flange_ds_m * 1e3);
    ok(t.flange_ds_m > 0.004 && t.flange_ds_m < 0.012,
       "flangeway clearance %.2f mm in the 4-12 mm of a 1360 mm wheelset in 1435 gauge",
       t.flange_ds_m * 1e3);

    /* Tread: a 1:40 cone on a 1:40 canted rail touches the crown's centre (the rail's
     * own slope 0) at a contact angle atan(1/40) = 1.432 degrees in track axes. */
    double worst_a = 0, worst_s = 0, worst_d = 0;
    const size_t jm = 2;                                /* dphi = 0 row */
    for (size_t i = 0; i < n; i++) {
        double ds = ds0 + (double)i * t.ds_step_m;
        if (ds > t.flange_ds_m - 0.001 || ds < -0.010)
            continue;
        const struct contact_geometry *c = &t.cells[jm * n + i];
        worst_a = fmax(worst_a, fabs(c->angle_rad - a40));
        worst_s = fmax(worst_s, fabs(c->s_rail_m));
        if (i + 1 < n) {
            double fd = (t.cells[jm * n + i + 1].gap0_m - c->gap0_m) / t.ds_step_m;
            worst_d = fmax(worst_d, fabs(fd + 1.0 / 40.0));
        }
    }
    ok(worst_a < 1e-5, "tread contact angle = atan(1/40) on the tread, worst %.2g rad", worst_a);
    ok(worst_s < 1e-4, "tread contact at the crown centre of the canted rail, worst %.2g m", worst_s);
    ok(worst_d < 1e-6, "d gap0 / d ds = -1/40 on the tread, worst %.2g", worst_d);

    /* Roll: the cone rotated by dphi touches at atan(1/40) + dphi. */
    double worst_r = 0;
    for (size_t j = 0; j < t.n_dphi; j++) {
        double dphi = t.dphi_min_rad + (double)j * t.dphi_step_rad;
        struct contact_geometry g;
        contact_table_lookup(&t, 0.0, dphi, &g);
        worst_r = fmax(worst_r, fabs(g.angle_rad - (a40 + dphi)));
    }
    ok(worst_r < 1e-5, "rolled cone: angle atan(1/40) + dphi, worst %.2g rad", worst_r);

    /* Flange: beyond the clearance the closest point is on the 70 degree flank. */
    struct contact_geometry g;
    contact_table_lookup(&t, t.flange_ds_m + 0.0015, 0.0, &g);
    ok(fabs(g.angle_rad - cf.flange_angle_rad) < 2e-3,
       "flange contact at the flange angle: %.3f deg", g.angle_rad * 180 / M_PI);
    ok(g.flange.gap0_m == g.gap0_m && g.tread.gap0_m > g.gap0_m,
       "two-point: the flange point is the closest beyond the clearance, labelled flange");
    contact_table_lookup(&t, t.flange_ds_m - 0.0005, 0.0, &g);
    ok(fabs(g.angle_rad - a40) < 1e-4 && g.tread.gap0_m == g.gap0_m
       && g.second.gap0_m > g.gap0_m && g.flange.gap0_m == g.second.gap0_m
       && g.flange.angle_rad > 20 * M_PI / 180,
       "two-point: 0.5 mm before the clearance the tread carries, the flange root is the "
       "second point (%.3g mm farther, %.1f deg)", (g.second.gap0_m - g.gap0_m) * 1e3,
       g.flange.angle_rad * 180 / M_PI);
    contact_table_lookup(&t, t.flange_ds_m + 0.0015, 0.0, &g);
    ok(g.second.gap0_m < CONTACT_NO_POINT_GAP_M && fabs(g.tread.angle_rad - a40) < 1e-4
       && g.tread.gap0_m == g.second.gap0_m,
       "two-point: beyond the clearance the crown contact is the second point, labelled tread");
    double jump = 0, prev = t.cells[jm * n].gap0_m;
    for (size_t i = 1; i < n; i++) {
        double gi = t.cells[jm * n + i].gap0_m;
        jump = fmax(jump, fabs(gi - prev));
        prev = gi;
    }
    ok(jump <= t.ds_step_m * tan(cf.flange_angle_rad) * 1.01,
       "gap0 continuous through the flange contact (largest step %.3g m per %.3g m)", jump,
       t.ds_step_m);

    /* Lookup: exact at nodes, cubic Hermite exact on the linear tread, clamped outside. */
    const struct contact_geometry *c = &t.cells[jm * n + 100];
    rc = contact_table_lookup(&t, ds0 + 100 * t.ds_step_m, 0.0, &g);
    ok(rc == 0 && fabs(g.gap0_m - c->gap0_m) < 1e-15 && fabs(g.angle_rad - c->angle_rad) < 1e-15,
       "lookup at a node returns the node");
    struct contact_geometry g0, g1;
    contact_table_lookup(&t, 0.00123, 0.0, &g);
    contact_table_lookup(&t, 0.00123 - 1e-7, 0.0, &g0);
    contact_table_lookup(&t, 0.00123 + 1e-7, 0.0, &g1);
    ok(fabs((g1.gap0_m - g0.gap0_m) / 2e-7 - g.dgap0_dds) < 1e-6,
       "lookup dgap0_dds is the derivative of the returned gap0");
    ok(contact_table_lookup(&t, 0.5, 0.0, &g) == CONTACT_CLAMPED_DS
       && contact_table_lookup(&t, 0.0, 0.5, &g) == CONTACT_CLAMPED_DPHI
       && contact_table_lookup(&t, -0.5, -0.5, &g) == (CONTACT_CLAMPED_DS | CONTACT_CLAMPED_DPHI),
       "outside the table: clamped, the return says which range was left");

    /* Mirror symmetry: both profiles mirrored (s -> -s), with the offset and the cant
     * mirrored, give the mirrored geometry. */
    ok(mirror(&mw, &wheel) == 0 && mirror(&mr, &rail) == 0, "mirrored profiles");
    rc = contact_table_build_at(&tm, &mw, &mr, -t.offset_m, -t.cant_rad, M_PI / 4, 0.43, -ds1,
                                -ds0, n, 0.0, 1);
    ok(rc == RQ_OK, "mirrored table built");
    if (rc == RQ_OK) {
        double worst_m = 0;
        for (size_t i = 0; i < n; i++) {
            const struct contact_geometry *a = &t.cells[jm * n + i], *b = &tm.cells[n - 1 - i];
            worst_m = fmax(worst_m, fabs(a->gap0_m - b->gap0_m));
            worst_m = fmax(worst_m, fabs(a->angle_rad + b->angle_rad));
            worst_m = fmax(worst_m, fabs(a->s_rail_m + b->s_rail_m));
        }
        /* 1e-7: the golden-section tolerance 1e-10 m on the contact point times the
         * rate of change of the slope angle on the R13 corner (~230 rad/m). */
        ok(worst_m < 1e-7, "mirror symmetry of gap0, angle and contact point, worst %.2g", worst_m);
    }
done:
    contact_table_release(&t);
    contact_table_release(&tm);
    profile_release(&wheel);
    profile_release(&rail);
    profile_release(&mw);
    profile_release(&mr);
}

/* ---- S1002 on 60E1 ------------------------------------------------------------------ */

/* The two-point model's normal force as the wheel sweeps across the rail at a fixed
 * 0.1 mm vertical penetration of its closest point: the Hertz forces summed over
 * tread and flange must not count one contact twice, and must not jump more than the
 * main point's own force does (whose angle may sweep across one table cell).
 * Returns the largest relative change of the sum between 1 um steps; *main_step the
 * same for the main point alone; *excess the largest ratio sum / main. */
static double sweep_force(const struct contact_table *t, double ds0, double ds1,
                          double *main_step, double *excess)
{
    const double G = contact_hertz_G(0.46, CONTACT_TREAD_CONED), pen = 1e-4;
    double prev = NAN, prev_m = NAN, worst = 0;
    *excess = 0;
    *main_step = 0;
    for (double ds = ds0; ds <= ds1; ds += 1e-6) {
        struct contact_geometry g;
        contact_table_lookup(t, ds, 0.0, &g);
        double dz = -g.gap0_m - pen;
        double nm = contact_hertz_force(pen * cos(g.angle_rad), G, NULL);
        double nt = contact_hertz_force(-(g.tread.gap0_m + dz) * cos(g.tread.angle_rad), G, NULL);
        double nf = contact_hertz_force(-(g.flange.gap0_m + dz) * cos(g.flange.angle_rad), G, NULL);
        double sum = nt + nf;
        *excess = fmax(*excess, sum / nm);
        if (!isnan(prev)) {
            worst = fmax(worst, fabs(sum - prev) / prev);
            *main_step = fmax(*main_step, fabs(nm - prev_m) / prev_m);
        }
        prev = sum;
        prev_m = nm;
    }
    return worst;
}


/* Equivalent conicity by harmonic linearisation of the rolling-radius difference
 * dr(y) = r(y) - r(-y) over one cycle y = A sin(theta) (the first-harmonic fit of
 * UIC 519 / EN 15302's linearisation; wheelset roll neglected, a second-order term). */
static double conicity(const struct contact_table *t, double A)
{
    const int n = 720;
    double sum = 0;
    for (int k = 0; k < n; k++) {
        double th = 2 * M_PI * (k + 0.5) / n, y = A * sin(th);
        struct contact_geometry a, b;
        contact_table_lookup(t, y, 0.0, &a);
        contact_table_lookup(t, -y, 0.0, &b);
        sum += (a.radius_m - b.radius_m) * sin(th);
    }
    return sum / n / A;
}

static void test_s1002(void)
{
    struct profile wheel = {0}, rail = {0};
    struct contact_table t = {0}, c = {0};
    if (profile_load(&wheel, "models/profiles/s1002.prof") != RQ_OK
        || profile_load(&rail, "models/profiles/60e1.prof") != RQ_OK) {
        ok(0, "models/profiles/s1002.prof and 60e1.prof load");
        goto done;
    }
    /* The default set, S1002's own: gauge 1435 mm at 14 mm below the top (EN 13848-1),
     * back-to-back 1360 mm, cant 1:40. */
    struct contact_track trk;
    contact_table_track_default(&trk);
    ok(trk.gauge_depth_m == 0.014 && trk.back_to_back_m == 1.360 && trk.tape_to_back_m == 0.070,
       "default set: gauge at %g mm, back-to-back %g mm, tape circle %g mm from the back",
       trk.gauge_depth_m * 1e3, trk.back_to_back_m * 1e3, trk.tape_to_back_m * 1e3);
    int rc = contact_table_build(&t, &wheel, &rail, 0.46, -0.015, 0.015, 601, 0.01, 5);
    ok(rc == RQ_OK, "S1002 / 60E1 1:40 table built");
    if (rc != RQ_OK)
        goto done;
    /* Hand estimate: with the tread on the crown the gauge point (14 mm below the top)
     * faces the flank where F = 14 mm, y = -(93.5767 + 14) / 2.7475 = -39.15 mm, i.e.
     * 30.85 mm from the back face; clearance = (1435 - 1360)/2 - 30.85 = 6.65 mm. The
     * contact forms at the gauge corner within a few tenths of a millimetre of it. */
    tap_diag("S1002/60E1 1:40, 1435/1360: offset %.3f mm, flangeway clearance %.3f mm",
             t.offset_m * 1e3, t.flange_ds_m * 1e3);
    ok(fabs(t.flange_ds_m - 0.00665) < 0.0003,
       "flangeway clearance %.3f mm within 0.3 mm of the 6.65 mm hand estimate",
       t.flange_ds_m * 1e3);
    double lam3 = conicity(&t, 0.003);
    tap_diag("equivalent conicity: A 2 mm %.4f, 3 mm %.4f, 4 mm %.4f", conicity(&t, 0.002), lam3,
             conicity(&t, 0.004));
    ok(lam3 > 0.15 && lam3 < 0.20, "equivalent conicity at 3 mm %.3f in 0.15-0.20", lam3);
    struct contact_geometry g;
    contact_table_lookup(&t, t.flange_ds_m + 5e-4, 0.0, &g);
    ok(fabs(g.angle_rad - atan(2.747477419)) < 0.5 * M_PI / 180,
       "flange contact on the S1002 flank (70.0 deg): %.2f deg", g.angle_rad * 180 / M_PI);
    contact_table_lookup(&t, 0.0, 0.0, &g);
    ok(g.angle_rad > 0 && g.angle_rad < 3 * M_PI / 180 && fabs(g.radius_m - 0.46) < 0.5e-3,
       "centred: tread contact %.2f deg, rolling radius %.2f mm", g.angle_rad * 180 / M_PI,
       g.radius_m * 1e3);
    /* Envelope theorem on real profiles: d gap0 / d ds = -tan(angle) wherever the
     * contact point moves smoothly. */
    double worst = 0;
    const double at[] = {-0.010, -0.006, -0.003, 0.003, 0.0045, 0.009};
    for (size_t k = 0; k < sizeof at / sizeof at[0]; k++) {
        struct contact_geometry a, b;
        const double h = 1e-6;
        contact_table_lookup(&t, at[k], 0.0, &g);
        contact_table_lookup(&t, at[k] - h, 0.0, &a);
        contact_table_lookup(&t, at[k] + h, 0.0, &b);
        worst = fmax(worst, fabs((b.gap0_m - a.gap0_m) / (2 * h) + tan(g.angle_rad)));
    }
    ok(worst < 2e-3, "S1002: d gap0/d ds = -tan(angle), worst %.2g", worst);

    /* Across the crown-to-shoulder jump (0-1 mm), the root climb and the flange
     * (6-7 mm): at most one table cell of angle interpolation per 1 um step, and a
     * faded second point. */
    double excess, main_step, jump = sweep_force(&t, -0.003, 0.009, &main_step, &excess);
    ok(jump <= main_step + 0.005, "tread + flange Hertz force over -3..9 mm: largest 1 um step "
       "%.3g, main point alone %.3g", jump, main_step);
    ok(excess < 1.05, "tread + flange never double-counts one contact: sum / main %.3f", excess);

    /* The CHN60 / LMA set (1353 mm, 16 mm) with S1002 opens the clearance by the 3.5 mm
     * of back-to-back and the 0.1 mm of the deeper gauge point. */
    trk.gauge_depth_m = 0.016;
    trk.back_to_back_m = 1.353;
    rc = contact_table_build_track(&c, &wheel, &rail, &trk, 0.46, -0.015, 0.015, 301, 0.0, 1);
    ok(rc == RQ_OK, "1353 mm / 16 mm set table built");
    if (rc == RQ_OK) {
        tap_diag("S1002/60E1 1:40, 1435@16/1353: flangeway clearance %.3f mm, conicity 3 mm %.4f",
                 c.flange_ds_m * 1e3, conicity(&c, 0.003));
        ok(fabs(c.flange_ds_m - t.flange_ds_m - 0.0036) < 0.0003,
           "clearance grows by about 3.6 mm with 1353 mm back-to-back: %.3f mm",
           (c.flange_ds_m - t.flange_ds_m) * 1e3);
    }
done:
    contact_table_release(&t);
    contact_table_release(&c);
    profile_release(&wheel);
    profile_release(&rail);
}

int main(void)
{
    test_hertz();
    test_friction();
    test_cone_table();
    test_s1002();
    return tap_done();
}
