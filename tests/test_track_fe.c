/* test_track_fe.c — the finite-element slab track (track_fe.h) against beam theory:
 * the static deflection under a wheel load against the beam on discrete elastic
 * supports (Clapeyron's three-moment equations with settlements, solved here
 * independently; Hermite cubics are the exact static solution between nodes, so the two
 * agree to rounding), vertical and lateral, at a fastener and between two; the rail's
 * roll under a moment against the discrete torsion chain's closed form; the point
 * receptance's peak against the infinite beam on a continuous damped Winkler
 * foundation (the fasteners smeared, k / a per metre) vertically, and its magnitude
 * laterally (overdamped: no peak); on the mortar, the slab's give added to the rail's
 * against the rigid slab's settlement and roll on the mortar. */
#include "error.h"
#include "kvfile.h"
#include "track_fe.h"
#include "track_fe_response.h"
#include "tap.h"

#include <complex.h>
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define WHEEL_LOAD_N 55.0e3     /* the static wheel load of crh-3d (weight / 8) */

static int read_params(struct track_fe_params *p)
{
    struct kvfile kv = {0};
    int rc = kvfile_read(&kv, "models/crh-3d.params");
    if (rc >= 0)
        rc = track_fe_read(&kv, p);
    kvfile_release(&kv);
    return rc;
}

/* The infinite beam EI on supports every h (stiffness k[j] at node j, 2 n + 1 nodes,
 * node n in the middle) under a downward P at node n: w_n by the three-moment
 * equations with settlements, M_{j-1} + 4 M_j + M_{j+1} = 6 EI / h^2 (w_{j-1} - 2 w_j +
 * w_{j+1}), and the shear jump (M_{j-1} - 2 M_j + M_{j+1}) / h + k_j w_j = P_j (up
 * positive), M = w = 0 beyond the ends (the truncation is e^{-beta n h} ~ 1e-20). */
static double three_moment(int n, double h, const double *k, double ei, double P)
{
    int N = 2 * n + 1, U = 2 * N;
    double *a = calloc((size_t)U * U, sizeof *a), *b = calloc((size_t)U, sizeof *b);
    lapack_int *piv = calloc((size_t)U, sizeof *piv);
    double w = NAN;
    if (!a || !b || !piv)
        goto done;
#define A(r, c) a[(size_t)(r) * U + (c)]
    for (int j = 0; j < N; j++) {   /* unknowns: w_j at 2 j, M_j at 2 j + 1 */
        int r1 = 2 * j, r2 = 2 * j + 1;
        A(r1, 2 * j) = k[j];
        A(r1, 2 * j + 1) = -2.0 / h;
        A(r2, 2 * j + 1) = 4.0;
        A(r2, 2 * j) = 12.0 * ei / (h * h);
        for (int s = -1; s <= 1; s += 2) {
            int i = j + s;
            if (i < 0 || i >= N)
                continue;
            A(r1, 2 * i + 1) = 1.0 / h;
            A(r2, 2 * i + 1) = 1.0;
            A(r2, 2 * i) = -6.0 * ei / (h * h);
        }
    }
#undef A
    b[2 * n] = -P;
    if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, U, 1, a, U, piv, b, 1) == 0)
        w = -b[2 * n];
done:
    free(a);
    free(b);
    free(piv);
    return w;
}

/* node index of mesh coordinate x */
static int node_at(const struct track_fe *t, double x)
{
    return (int)lround(x / t->le_m);
}

/* FE: downward (vertical) or toward +y (lateral) load P at x on rail 0: the deflection
 * there (positive along the load). */
static double fe_static(const struct track_fe *t, double x, int c, double P)
{
    double *F = calloc((size_t)t->n_dof, sizeof *F), *q = calloc((size_t)t->n_dof, sizeof *q);
    double load[3] = {0, 0, 0}, u[3] = {NAN, NAN, NAN};
    load[c] = c == 1 ? -P : P;
    if (F && q) {
        track_fe_add_load(t, 0, x, load, F);
        if (track_fe_response_static(t, F, q) == 0)
            track_fe_rail_at(t, q, q, 0, x, u, NULL);
    }
    free(F);
    free(q);
    return c == 1 ? -u[c] : u[c];
}

static void test_static(const struct track_fe_params *p0)
{
    struct track_fe_params p = *p0;
    p.mortar = 0;
    p.h_na = 0;             /* the lateral spring at the centroid: bending alone */
    struct track_fe t;
    if (!ok(track_fe_init(&t, &p, 0.75) == 0, "FE track builds (bolted)"))
        return;
    tap_diag("%d nodes per rail, elements %.4f m, fasteners %.4f m apart, %d DOF, %d nonzeros",
         t.n_nodes, t.le_m, t.spacing_m, t.n_dof, t.nnz);
    ok(t.le_m <= 0.5 * t.spacing_m + 1e-12, "elements no longer than half the fastener spacing");
    int n = 80;             /* supports each side: 80 half spacings = 25 m */
    double *k = calloc(2 * (size_t)n + 1, sizeof *k);
    double mid = 0.5 * t.length_m;          /* between two fasteners */
    for (int c = 0; c < 2; c++) {
        double ei = p.e * (c ? p.i_v : p.i_l), kf = c ? p.kfv : p.kfl;
        for (int shift = 0; shift < 2; shift++) {       /* 0 midspan, 1 at a fastener */
            double x = mid + shift * t.le_m;
            int first = node_at(&t, x) - n;
            for (int j = 0; j <= 2 * n; j++)
                k[j] = (first + j) % 2 ? kf : 0.0;      /* fasteners at the odd nodes */
            double want = three_moment(n, t.le_m, k, ei, WHEEL_LOAD_N);
            double got = fe_static(&t, x, c, WHEEL_LOAD_N);
            double s = kf / t.spacing_m, beta = pow(s / (4 * ei), 0.25);
            double winkler = WHEEL_LOAD_N * beta / (2 * s);
            ok(fabs(got / want - 1) < 0.03,
               "%s static deflection %s under 55 kN: FE %.4f mm, discrete supports %.4f mm "
               "(%.1e; continuous Winkler %.4f mm, %+.1f %%)", c ? "vertical" : "lateral",
               shift ? "at a fastener" : "between fasteners", got * 1e3, want * 1e3,
               fabs(got / want - 1), winkler * 1e3, 100 * (winkler / want - 1));
        }
    }
    free(k);
    /* roll: with d the pads' half spacing, k_r = k_v d^2 per fastener; between fasteners
     * phi is linear (G J / a), so phi_j = phi_0 r^|j|, r + 1/r = 2 + k_r a / (G J), and
     * phi_0 = M / (k_r + 2 G J (1 - r) / a) */
    double gj = p.e / (2 * (1 + p.nu)) * p.j_t, kr = p.kfv * p.w_foot * p.w_foot / 12.0;
    double b = 2 + kr * t.spacing_m / gj, r = 0.5 * (b - sqrt(b * b - 4));
    double M = 1e3, want = M / (kr + 2 * gj * (1 - r) / t.spacing_m);
    double *F = calloc((size_t)t.n_dof, sizeof *F), *q = calloc((size_t)t.n_dof, sizeof *q);
    double load[3] = {0, 0, M}, u[3] = {NAN, NAN, NAN};
    double x = mid + t.le_m;
    if (F && q) {
        track_fe_add_load(&t, 0, x, load, F);
        if (track_fe_response_static(&t, F, q) == 0)
            track_fe_rail_at(&t, q, NULL, 0, x, u, NULL);
    }
    ok(fabs(u[2] / want - 1) < 0.03, "roll under 1 kN m at a fastener: FE %.4f mrad, discrete "
       "torsion chain %.4f mrad (%.1e)", u[2] * 1e3, want * 1e3, fabs(u[2] / want - 1));
    free(F);
    free(q);
    track_fe_release(&t);
}

/* |w / F| of the infinite beam on a continuous damped foundation: EI w'''' + (s + i w c
 * - m w^2) w = F delta, w(0) = F / (8 EI beta^3), beta^4 = (s + i w c - m w^2) / (4 EI)
 * (the principal root: the decaying one). */
static double winkler_receptance(double ei, double s, double c, double m, double f_hz)
{
    double w = 2 * PI * f_hz;
    double complex beta = cpow((s + I * w * c - m * w * w) / (4 * ei), 0.25);
    return cabs(1.0 / (8 * ei * beta * beta * beta));
}

/* the frequency of the largest of g over [lo, hi] by a scan, then golden section */
static double peak_of(double (*g)(void *, double), void *u, double lo, double hi, double step)
{
    double best = lo, gb = -1;
    for (double f = lo; f <= hi; f += step) {
        double v = g(u, f);
        if (v > gb) {
            gb = v;
            best = f;
        }
    }
    double a = best - step, b = best + step, phi = 0.5 * (sqrt(5.0) - 1);
    for (int i = 0; i < 30; i++) {
        double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
        if (g(u, x1) > g(u, x2))
            b = x2;
        else
            a = x1;
    }
    return 0.5 * (a + b);
}

struct rec_case {
    const struct track_fe *t;
    double x, ei, s, c, m;
    int dir, failed;
};

static double fe_mag(void *u, double f)
{
    struct rec_case *r = u;
    double mag = NAN, ph;
    if (track_fe_response_receptance(r->t, 0, r->x, r->dir, &f, 1, &mag, &ph) < 0)
        r->failed = 1;
    return mag;
}

static double winkler_mag(void *u, double f)
{
    struct rec_case *r = u;
    return winkler_receptance(r->ei, r->s, r->c, r->m, f);
}

static void test_receptance(const struct track_fe_params *p0)
{
    struct track_fe_params p = *p0;
    p.mortar = 0;
    p.h_na = 0;
    struct track_fe t;
    if (!ok(track_fe_init(&t, &p, 0.75) == 0, "FE track builds for the receptance"))
        return;
    /* vertical: the damped track resonance (the rail's mass on the pads), below the
     * pinned-pinned frequency (~1.1 kHz vertically) */
    struct rec_case r = {.t = &t, .x = 0.5 * t.length_m, .dir = 1, .ei = p.e * p.i_v,
                         .m = t.mass_per_m, .s = p.kfv / t.spacing_m, .c = p.cfv / t.spacing_m};
    double f_fe = peak_of(fe_mag, &r, 40, 600, 4);
    double a_fe = fe_mag(&r, f_fe), f_w = peak_of(winkler_mag, &r, 40, 600, 1);
    double a_w = winkler_mag(&r, f_w), f0 = sqrt(r.s / r.m) / (2 * PI);
    ok(!r.failed && fabs(f_fe / f_w - 1) < 0.10,
       "vertical receptance peak between fasteners: FE %.1f Hz, continuous Winkler %.1f Hz "
       "(%+.1f %%; undamped cut-on sqrt(s/m') %.1f Hz)", f_fe, f_w, 100 * (f_fe / f_w - 1), f0);
    ok(fabs(a_fe / a_w - 1) < 0.10, "vertical receptance at the peak: FE %.3g m/N, Winkler %.3g m/N "
       "(%+.1f %%)", a_fe, a_w, 100 * (a_fe / a_w - 1));
    /* lateral: the pads' damping ratio c' / (2 sqrt(s m')) = 0.74 leaves no resonance
     * peak (|alpha| falls from its static value); compare the magnitude below the
     * lateral pinned-pinned frequency (~540 Hz) */
    struct rec_case l = {.t = &t, .x = 0.5 * t.length_m, .dir = 0, .ei = p.e * p.i_l,
                         .m = t.mass_per_m, .s = p.kfl / t.spacing_m, .c = p.cfl / t.spacing_m};
    static const double freqs[] = {10, 50, 100, 200};
    for (size_t i = 0; i < sizeof freqs / sizeof freqs[0]; i++) {
        double fe = fe_mag(&l, freqs[i]), w = winkler_mag(&l, freqs[i]);
        ok(!l.failed && fabs(fe / w - 1) < 0.10, "lateral receptance at %g Hz: FE %.3g m/N, "
           "Winkler %.3g m/N (%+.1f %%)", freqs[i], fe, w, 100 * (fe / w - 1));
    }
    track_fe_release(&t);
}

/* On the mortar a load at a slab's centre adds the slab's rigid settlement and roll:
 * nearly the whole wheel load reaches that slab (the rail spreads it over ~1/beta =
 * 0.7 m), less what the neighbour slabs take. */
static void test_mortar(const struct track_fe_params *p0)
{
    struct track_fe_params p = *p0;
    struct track_fe tb, tm;
    p.mortar = 0;
    int rc = track_fe_init(&tb, &p, 0.75);
    p.mortar = 1;
    if (!ok(rc == 0 && track_fe_init(&tm, &p, 0.75) == 0, "FE track builds (bolted, mortar)"))
        return;
    double x = (0.5 * tm.n_slabs + 0.5) * tm.slab_length_m;    /* a slab's centre */
    double wb = fe_static(&tb, x, 1, WHEEL_LOAD_N), wm = fe_static(&tm, x, 1, WHEEL_LOAD_N);
    /* the slab's settlement and roll under the load at the rail, y = 0.75 m off its
     * centre: P / (k_m L W) + P y^2 / (k_m L W^3 / 12) */
    double L = p.slab_length, W = p.slab_width, y = 0.75;
    double settle = WHEEL_LOAD_N / (p.mortar_kv * L * W) + WHEEL_LOAD_N * y * y / (p.mortar_kv * L * W * W * W / 12);
    ok(wm > wb && fabs((wm - wb) / settle - 1) < 0.10,
       "mortar: the slab adds %.4f mm to the rail's %.4f mm, its rigid settlement and roll %.4f mm (%+.1f %%)",
       (wm - wb) * 1e3, wb * 1e3, settle * 1e3, 100 * ((wm - wb) / settle - 1));
    tap_diag("mortar track: %d DOF (%d of the slabs), %d nonzeros", tm.n_dof, tm.n_dof - tm.n_rail_dof, tm.nnz);
    track_fe_release(&tb);
    track_fe_release(&tm);
}

int main(void)
{
    struct track_fe_params p;
    if (!ok(read_params(&p) == 0, "models/crh-3d.params: the FE track's keys"))
        return tap_done();
    test_static(&p);
    test_receptance(&p);
    test_mortar(&p);
    return tap_done();
}
