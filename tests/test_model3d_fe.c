/* test_model3d_fe.c — the 3D vehicle on the finite-element track (model3d_fe.h): the
 * static wheel loads (weight / 8) and the track's condensed solution against its full
 * one; the window's shift re-indexes the same track; a constant wheel load moving at low
 * speed over the FE track (CVODE) against the static deflection at its place, fastener
 * by fastener; at rest under the earthquake the FE and lumped tracks against each other;
 * doubling the window. Each run is a fraction of a simulated second. */
#include "error.h"
#include "integrator.h"
#include "job.h"
#include "model3d.h"
#include "model3d_fe.h"
#include "model3d_static.h"
#include "params_variant.h"
#include "solver.h"
#include "tap.h"
#include "solve3d.h"
#include "track_fe_response.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static int load(struct model3d *m, struct kvfile *kv, const char *track)
{
    struct model3d_options opt = {.track = track, .dampers = 1, .creep = 1};
    memset(kv, 0, sizeof *kv);
    return kvfile_read(kv, "models/crh-3d.params") < 0 ? -1 : model3d_init(m, kv, &opt);
}

static void test_static(void)
{
    struct kvfile kv;
    struct model3d m;
    struct model3d_static_info info;
    double yv[MODEL3D_NY];
    if (!ok(load(&m, &kv, "fe") == 0, "3D model on the FE track loads")) {
        kvfile_release(&kv);
        return;
    }
    int n = model3d_fe_states(&m);
    double *y = malloc(sizeof(double) * (size_t)n);
    int rc = y ? model3d_static_solve(&m, yv, &info) : -1;
    ok(rc == 0 && model3d_fe_static_track(&m, yv, y) == 0,
       "static equilibrium on the FE track (%d states): the FE rails at the wheels are the "
       "condensed solution's", n);
    /* the wheels share the rails: they no longer carry exactly weight / 8 each (the
     * fasteners and slab joints stand differently under each) but their sum is the weight */
    double want = m.vehicle_weight_n / MODEL3D_WHEELS, worst = 0, sum = 0;
    for (int w = 0; w < MODEL3D_WHEELS && rc == 0; w++) {
        worst = fmax(worst, fabs(info.wheels[w].p_n / want - 1));
        sum += info.wheels[w].p_n;
    }
    ok(rc == 0 && fabs(sum / m.vehicle_weight_n - 1) < 1e-9 && worst < 1e-4,
       "static wheel loads sum to the weight (%.1e) and are weight / 8 within %.2g",
       fabs(sum / m.vehicle_weight_n - 1), worst);
    /* the shift: the rail at x before is the rail at x - L after (all but the front slab) */
    double L = m.fe.slab_length_m, err = 0, u0[3], u1[3];
    double *y2 = y ? malloc(sizeof(double) * (size_t)n) : NULL;
    if (y2 && rc == 0) {
        memcpy(y2, y, sizeof(double) * (size_t)n);
        model3d_fe_shift(&m, y2);
        for (double x = L + 0.1; x < m.fe.length_m - L; x += 0.37)
            for (int rail = 0; rail < 2; rail++) {
                track_fe_rail_at(&m.fe, y + MODEL3D_NY, NULL, rail, x, u0, NULL);
                track_fe_rail_at(&m.fe, y2 + MODEL3D_NY, NULL, rail, x - L, u1, NULL);
                for (int c = 0; c < 3; c++)
                    err = fmax(err, fabs(u0[c] - u1[c]));
            }
    }
    ok(y2 && err < 1e-15 && m.fe_shifts == 1, "the window's shift by a slab re-indexes the same "
       "rails (largest difference %.3g m)", err);
    tap_diag("static rail deflection under the wheels: %.4f mm (condensed FE track)",
             -yv[MODEL3D_RAIL_DOF(0, 1)] * 1e3);
    free(y);
    free(y2);
    model3d_release(&m);
    kvfile_release(&kv);
}

/* The vertical base motion on the FE track (track_fe.h): -M iota_z a_z with iota_z 1 on
 * the rails' w and the slabs' z, so the window takes -(2 m' length + the slabs' mass) a_z
 * in all (the HRZ masses of the translations sum to m' per metre of rail), and the
 * slopes, rolls, lateral DOF and the slabs' rotations none. */
static void test_base_force(void)
{
    struct kvfile kv;
    struct model3d m;
    if (!ok(load(&m, &kv, "fe") == 0, "3D model on the FE track loads (base force)")) {
        kvfile_release(&kv);
        return;
    }
    const struct track_fe *t = &m.fe;
    const struct track_fe_params *p = &m.fe_params;
    int n = t->n_dof;
    double *zero = calloc(2 * (size_t)n, sizeof(double)), *f = malloc(sizeof(double) * (size_t)n);
    double az = 1.5, sum = 0, other = 0;
    if (zero && f) {
        track_fe_forces(t, zero, zero + n, 0.0, az, f);
        for (int i = 0; i < n; i++)
            sum += f[i];
        for (int node = 0; node < t->n_nodes; node++)
            for (int rail = 0; rail < 2; rail++)
                for (int c = 0; c < TRACK_FE_NODE_DOF; c++)
                    if (c != TRACK_FE_W)
                        other = fmax(other, fabs(f[track_fe_dof(t, node, rail, c)]));
        for (int s = 0; s < t->n_slabs && t->slabs_free; s++)
            for (int c = 0; c < TRACK_FE_SLAB_DOF; c++)
                if (c != 1)
                    other = fmax(other, fabs(f[track_fe_slab_dof(t, s, c)]));
    }
    double slabs = t->slabs_free ? t->n_slabs * p->slab_density * p->slab_length * p->slab_width *
                                       p->slab_thickness : 0.0;
    double hand = -(2 * t->mass_per_m * t->length_m + slabs) * az;
    ok(zero && f && fabs(sum / hand - 1) < 1e-12 && other == 0.0,
       "FE track: a_z = %g m/s^2 is -M iota_z a_z: %.1f N in all against -(rails %.0f kg + slabs %.0f kg) "
       "a_z, none on the other DOF", az, sum, 2 * t->mass_per_m * t->length_m, slabs);
    free(zero);
    free(f);
    model3d_release(&m);
    kvfile_release(&kv);
}

/* ---- a constant load moving over the track alone --------------------------------------- */

struct moving {
    const struct track_fe *t;
    double P, x0, V, worst;
    double *F, *q;
    int n_samples;
};

static void load_at(const struct moving *mv, double t, double *f)
{
    double F[3] = {0, -mv->P, 0};
    track_fe_add_load(mv->t, 0, mv->x0 + mv->V * t, F, f);
}

static int moving_rhs(double t, const double *y, double *ydot, void *user)
{
    struct moving *mv = user;
    int n = mv->t->n_dof;
    track_fe_forces(mv->t, y, y + n, 0.0, 0.0, ydot + n);
    load_at(mv, t, ydot + n);
    for (int i = 0; i < n; i++) {
        ydot[i] = y[n + i];
        ydot[n + i] /= mv->t->mass[i];
    }
    return 0;
}

/* the deflection under the load against the static one with the load at that place */
static int moving_sample(double t, const double *y, void *user)
{
    struct moving *mv = user;
    int n = mv->t->n_dof;
    memset(mv->F, 0, sizeof(double) * (size_t)n);
    load_at(mv, t, mv->F);
    if (track_fe_response_static(mv->t, mv->F, mv->q) < 0)
        return -1;
    double x = mv->x0 + mv->V * t, ud[3], us[3];
    track_fe_rail_at(mv->t, y, NULL, 0, x, ud, NULL);
    track_fe_rail_at(mv->t, mv->q, NULL, 0, x, us, NULL);
    mv->worst = fmax(mv->worst, fabs(ud[1] / us[1] - 1));
    mv->n_samples++;
    return 0;
}

/* dq/dt = v; dv/dt from K and C's pattern */
static int moving_pattern(const struct track_fe *t, int **cp, int **ri)
{
    int n = t->n_dof, k = 0;
    *cp = malloc(sizeof(int) * (2 * (size_t)n + 1));
    *ri = malloc(sizeof(int) * (2 * (size_t)t->nnz + 2 * (size_t)n));
    if (!*cp || !*ri)
        return -1;
    for (int part = 0; part < 2; part++)
        for (int j = 0; j < n; j++) {
            (*cp)[part * n + j] = k;
            if (part == 0)
                (*ri)[k++] = j;
            else
                (*ri)[k++] = j;     /* dq_j/dt = v_j */
            for (int p = t->col_ptr[j]; p < t->col_ptr[j + 1]; p++)
                (*ri)[k++] = n + t->row_idx[p];
        }
    (*cp)[2 * n] = k;
    return k;
}

static void test_moving_load(void)
{
    struct kvfile kv = {0};
    struct track_fe_params p;
    struct track_fe t;
    if (kvfile_read(&kv, "models/crh-3d.params") < 0 || track_fe_read(&kv, &p) < 0 ||
        track_fe_init(&t, &p, 0.75) < 0) {
        ok(0, "FE track for the moving load");
        kvfile_release(&kv);
        return;
    }
    int n = t.n_dof, *cp = NULL, *ri = NULL;
    struct moving mv = {.t = &t, .P = 55e3, .x0 = 0.5 * t.length_m, .V = 1.0};
    mv.F = calloc((size_t)n, sizeof(double));
    mv.q = calloc((size_t)n, sizeof(double));
    double *y = calloc(2 * (size_t)n, sizeof(double)), *atol = malloc(2 * sizeof(double) * (size_t)n);
    double *typ = malloc(2 * sizeof(double) * (size_t)n);
    int nnz = moving_pattern(&t, &cp, &ri), rc = -1;
    if (mv.F && mv.q && y && atol && typ && nnz > 0) {
        load_at(&mv, 0.0, mv.F);        /* start from the static deflection: no transient */
        rc = track_fe_response_static(&t, mv.F, y);
        for (int i = 0; i < 2 * n; i++) {
            atol[i] = i < n ? 1e-10 : 1e-7;
            typ[i] = i < n ? 1e-4 : 1e-2;
        }
    }
    struct integrator_system sys = {.n = 2 * n, .n_q = n, .rhs = moving_rhs, .col_ptr = cp,
                                    .row_idx = ri, .nnz = nnz, .atol = atol, .typical = typ,
                                    .user = &mv};
    struct integrator_options o = {.t0 = 0, .t_end = 1.25, .rtol = 1e-6, .sample_dt_s = 0.0390625,
                                   .sample = moving_sample, .sample_user = &mv};
    struct integrator_stats st;
    if (rc == 0)
        rc = integrator_cvode_run(&sys, &o, y, &st);
    ok(rc == 0 && mv.n_samples > 30 && mv.worst < 0.03,
       "a 55 kN load moving at 1 m/s over two fastener spacings: the deflection under it "
       "within %.2g %% of the static deflection at its place (%d samples, fastener and "
       "midspan alike)", 100 * mv.worst, mv.n_samples);
    free(mv.F);
    free(mv.q);
    free(y);
    free(atol);
    free(typ);
    free(cp);
    free(ri);
    track_fe_release(&t);
    kvfile_release(&kv);
}

/* ---- runs through the solver ------------------------------------------------------------ */

static void test_runs(void)
{
    struct peaks fe, lumped;
    int a = solve(&fe, "state=C", "track=fe", "record=sine:2:1", "pga_g=0.1", "duration_s=0.5", NULL);
    int b = solve(&lumped, "state=C", "track=lumped", "record=sine:2:1", "pga_g=0.1", "duration_s=0.5", NULL);
    ok(a == 0 && b == 0 && fabs(fe.max_qp / lumped.max_qp - 1) < 0.05,
       "at rest, 2 Hz sine at 0.1 g for 0.5 s: max Q/P on the FE track %.4f, lumped %.4f (%+.2f %%)",
       fe.max_qp, lumped.max_qp, 100 * (fe.max_qp / lumped.max_qp - 1));
    /* with the vertical component (vertical_ratio = 1): the wheel loads alike */
    struct peaks fe_z, lumped_z;
    a = solve(&fe_z, "state=C", "track=fe", "record=sine:2:1", "pga_g=0.1", "duration_s=0.5",
              "vertical_ratio=1", NULL);
    b = solve(&lumped_z, "state=C", "track=lumped", "record=sine:2:1", "pga_g=0.1", "duration_s=0.5",
              "vertical_ratio=1", NULL);
    ok(a == 0 && b == 0 && fabs(fe_z.max_p_kn / lumped_z.max_p_kn - 1) < 0.01 &&
       fabs(fe_z.min_p_kn / lumped_z.min_p_kn - 1) < 0.01,
       "with a vertical of the same motion: max P on the FE track %.3f kN, lumped %.3f; min P %.3f, %.3f "
       "(without: max P %.3f, %.3f)", fe_z.max_p_kn, lumped_z.max_p_kn, fe_z.min_p_kn, lumped_z.min_p_kn,
       fe.max_p_kn, lumped.max_p_kn);
    /* KLU factors the iteration matrix reduced by its kinematic rows (linsol_reduced.h):
     * half the states, each row at least its diagonal */
    double fill = fmin(fe.klu_fill_amd, fe.klu_fill_colamd);
    ok(a == 0 && fe.states > 5000 && fe.jac_nnz > fe.states && fill >= fe.states / 2,
       "the peaks row reports the system: %.0f states, %.0f nonzeros, KLU's factors of the "
       "reduced matrix %.0f (AMD) and %.0f (COLAMD) entries", fe.states, fe.jac_nnz,
       fe.klu_fill_amd, fe.klu_fill_colamd);
}

/* "params=PATH" of models/crh-3d.params with key = value, written under RQ_TMP as name;
 * 0, or -1 when it could not be written. */
static int variant(char *params, size_t size, const char *name, const char *key, const char *value)
{
    const char *tmp = getenv("RQ_TMP");
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", tmp ? tmp : "/tmp", name);
    const char *const keys[] = {key, value};
    snprintf(params, size, "params=%s", path);
    return params_variant_write("models/crh-3d.params", path, keys, 1) == 0 ? 0 : -1;
}

/* State A at 300 km/h on the FE track over El Centro at 0.1 g (+-4 mm, seed 1) for
 * duration (s); extra and extra2 (either NULL) add words. */
static int state_a(struct peaks *p, const char *duration, const char *extra, const char *extra2)
{
    return solve(p, "state=A", "track=fe", "record=records/elcentro-1940-ns.rec", "pga_g=0.1",
                 "speed_kmh=300", duration, "irregularity_peak_mm=4", "seed=1", extra, extra2, NULL);
}

/* The window (track_fe_slabs, 16 slabs = 80 m) doubled: the track behind the train and
 * its dropped slabs do not matter. State A at 300 km/h past the first shift (0.06 s). */
static void test_window(void)
{
    char params[4200];
    struct peaks p16, p32;
    int written = variant(params, sizeof params, "crh-3d-window32.params", "track_fe_slabs", "32") == 0;
    /* at atol 1e-9: the default tolerances converge on 16 slabs (test_tolerances), but
     * CVODE's error norm is a root mean square over all states, so the 32-slab window's
     * quiet half dilutes it by sqrt(2): at the defaults its max Q/P was 2.1 % above its
     * converged value at 0.3 s (0.2304 against 0.2259), on 16 slabs 0.1 % */
    int a = state_a(&p16, "duration_s=0.08", "atol=1e-9", NULL);
    int b = written ? state_a(&p32, "duration_s=0.08", "atol=1e-9", params) : -1;
    ok(a == 0 && b == 0 && fabs(p32.max_qp / p16.max_qp - 1) < 0.01,
       "State A, 300 km/h, 0.08 s: max Q/P %.6f on 16 slabs, %.6f on 32 (%+.3f %%; %.0f and %.0f states)",
       p16.max_qp, p32.max_qp, 100 * (p32.max_qp / p16.max_qp - 1), p16.states, p32.states);
}

/* The mesh refined: four elements per fastener spacing instead of two (0.156 m). The
 * Jacobian's fixed pattern holds the nodes a wheel crosses between two shifts of the
 * window, from the mesh (it held 18 nodes, two elements per spacing's slab alone, and
 * the run failed at 0.03 s: "Jacobian entries outside the fixed pattern"); past the
 * first shift (0.06 s) max Q/P within 2 % of the default mesh's. */
static void test_mesh(void)
{
    char params[4200];
    struct peaks e2, e4, s;
    int written = variant(params, sizeof params, "crh-3d-mesh4.params", "track_fe_elements_per_fastener", "4") == 0;
    int a = state_a(&e2, "duration_s=0.08", NULL, NULL);
    int b = written ? state_a(&e4, "duration_s=0.08", params, NULL) : -1;
    ok(b == 0, "four elements per fastener spacing: the run at 300 km/h passes the window's "
       "first shift (%.0f states)", b == 0 ? e4.states : 0.0);
    ok(a == 0 && b == 0 && fabs(e4.max_qp / e2.max_qp - 1) < 0.02,
       "... max Q/P %.6f with two elements per spacing, %.6f with four (%+.3f %%)", e2.max_qp,
       e4.max_qp, 100 * (e4.max_qp / e2.max_qp - 1));
    /* 6.25 m slabs: ten fasteners, 20 elements between shifts (it failed at 0.065 s) */
    written = variant(params, sizeof params, "crh-3d-slab625.params", "track_slab_length_m", "6.25") == 0;
    int c = written ? state_a(&s, "duration_s=0.1", params, NULL) : -1;
    ok(c == 0 && s.max_qp > 0, "6.25 m slabs: the run passes the first shift (0.075 s), max Q/P %.4f",
       c == 0 ? s.max_qp : 0.0);
}

/* The default tolerances converge on the FE track: tightening rtol and atol tenfold
 * moves max Q/P and its 0.05 s value of State A at 300 km/h (0.3 s, +-4 mm, seed 1) by
 * less than 2 % (with the rails' roll at the rails' looser factor, 3.3 %). */
static void test_tolerances(void)
{
    struct peaks def, tight;
    int a = solve(&def, "state=A", "track=fe", "record=records/elcentro-1940-ns.rec", "pga_g=0.1",
                  "speed_kmh=300", "duration_s=0.3", "irregularity_peak_mm=4", "seed=1", NULL);
    int b = solve(&tight, "state=A", "track=fe", "record=records/elcentro-1940-ns.rec", "pga_g=0.1",
                  "speed_kmh=300", "duration_s=0.3", "irregularity_peak_mm=4", "seed=1", "rtol=1e-7",
                  "atol=1e-9", NULL);
    double d_qp = fabs(def.max_qp / tight.max_qp - 1), d_005 = fabs(def.max_qp_005 / tight.max_qp_005 - 1);
    ok(a == 0 && b == 0 && d_qp < 0.02 && d_005 < 0.02,
       "State A, 300 km/h, 0.3 s: default tolerances against tenfold tighter: max Q/P %.4f / %.4f "
       "(%.2f %%), its 0.05 s value %.4f / %.4f (%.2f %%); %.0f / %.0f steps", def.max_qp,
       tight.max_qp, 100 * d_qp, def.max_qp_005, tight.max_qp_005, 100 * d_005, def.steps, tight.steps);
}

/* The same over 1 s, through the strong motion's first peaks (El Centro cut to 1 s and
 * scaled to 0.1 g; max Q/P at 0.65 s), where the rails' roll rates at ten times their
 * tolerance (model3d_fe_scales), five Newton iterations a step and the Jacobian's
 * coupling at the wheels' place (solver_3d.c) cut the steps at BDF order 2 from 8,583 to
 * 5,949: max Q/P and Delta P / Pbar within 1 % of rtol 1e-7 / atol 1e-9 (0.00 % and
 * 0.12 % when measured). The
 * 0.05 s value is printed, not asserted: its largest window there begins at 0.62 s or,
 * when a sample in it is lifted, at 0.60 s (0.147 or 0.128); the default and rtol 1e-8
 * / atol 1e-10 give 0.1474 / 0.1475, rtol 1e-7 / atol 1e-9 0.128. */
static void test_tolerances_1s(void)
{
    struct peaks def, tight;
    int a = solve(&def, "state=A", "track=fe", "record=records/elcentro-1940-ns.rec", "pga_g=0.1",
                  "speed_kmh=300", "duration_s=1", NULL);
    int b = solve(&tight, "state=A", "track=fe", "record=records/elcentro-1940-ns.rec", "pga_g=0.1",
                  "speed_kmh=300", "duration_s=1", "rtol=1e-7", "atol=1e-9", NULL);
    double d_qp = fabs(def.max_qp / tight.max_qp - 1);
    double d_unl = fabs(def.max_unloading / tight.max_unloading - 1);
    ok(a == 0 && b == 0 && d_qp < 0.01 && d_unl < 0.01,
       "State A, 300 km/h, 1 s: default tolerances against tenfold tighter: max Q/P %.4f / %.4f "
       "(%.2f %%), Delta P / Pbar %.4f / %.4f (%.2f %%); 0.05 s value %.4f / %.4f; %.0f / %.0f "
       "steps", def.max_qp, tight.max_qp, 100 * d_qp, def.max_unloading, tight.max_unloading,
       100 * d_unl, def.max_qp_005, tight.max_qp_005, def.steps, tight.steps);
}

int main(void)
{
    test_static();
    test_base_force();
    test_moving_load();
    test_runs();
    test_window();
    test_mesh();
    test_tolerances();
    test_tolerances_1s();
    return tap_done();
}
