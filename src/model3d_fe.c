/* model3d_fe.c — the 3D vehicle on the finite-element track: the coupled state, the
 * moving window, the fixed Jacobian pattern and the static track (model3d_fe.h). */
#include "model3d_fe.h"
#include "error.h"
#include "track_fe_response.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RAIL_UNKNOWNS (MODEL3D_WHEELS * MODEL3D_RAIL_DOF_PER_WHEEL)

int model3d_fe_states(const struct model3d *m)
{
    return MODEL3D_NY + 2 * m->fe.n_dof;
}

double model3d_fe_xi(const struct model3d *m, int wheelset, double t)
{
    return m->fe_xi0_m[wheelset] + m->speed_m_s * t - (double)m->fe_shifts * m->fe.slab_length_m;
}

static int range_node(const struct model3d *m, int wheelset)
{
    return (int)floor(m->fe_xi0_m[wheelset] / m->fe.le_m + 1e-9);
}

/* The nodes a wheel crosses between two shifts of the window (a slab's elements and
 * their end node) and one more, the element after the range (model3d_fe_jac.h's lead_m):
 * from the mesh, not a number for one mesh (18 held 2 elements per fastener alone). */
static int range_nodes(const struct model3d *m)
{
    return m->fe.fasteners_per_slab * m->fe.elements_per_fastener + 2;
}

/* Invert the 24 x 24 flexibility in place (Gauss-Jordan, partial pivoting). */
static int invert(double *a, int n)
{
    double inv[RAIL_UNKNOWNS * RAIL_UNKNOWNS] = {0};
    for (int i = 0; i < n; i++)
        inv[n * i + i] = 1;
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(a[n * r + c]) > fabs(a[n * p + c]))
                p = r;
        if (!(fabs(a[n * p + c]) > 0))
            return error_run("track: the condensed track flexibility is singular");
        for (int k = 0; k < n; k++) {
            double s = a[n * c + k];
            a[n * c + k] = a[n * p + k];
            a[n * p + k] = s;
            s = inv[n * c + k];
            inv[n * c + k] = inv[n * p + k];
            inv[n * p + k] = s;
        }
        double d = a[n * c + c];
        for (int k = 0; k < n; k++) {
            a[n * c + k] /= d;
            inv[n * c + k] /= d;
        }
        for (int r = 0; r < n; r++)
            if (r != c) {
                double f = a[n * r + c];
                for (int k = 0; k < n; k++) {
                    a[n * r + k] -= f * a[n * c + k];
                    inv[n * r + k] -= f * inv[n * c + k];
                }
            }
    }
    memcpy(a, inv, sizeof inv);
    return RQ_OK;
}

/* The track's static stiffness at the eight wheel points (rail section y, z, roll):
 * the inverse of the flexibility G, G(:, j) the sections' response to a unit load j. */
static int condense(struct model3d *m)
{
    const struct track_fe *t = &m->fe;
    double *F = calloc((size_t)t->n_dof, sizeof *F), *q = calloc((size_t)t->n_dof, sizeof *q);
    double *g = m->fe_condensed;
    int rc = F && q ? RQ_OK : error_run("out of memory");
    for (int j = 0; j < RAIL_UNKNOWNS && rc >= 0; j++) {
        int w = j / 3;
        double load[3] = {0, 0, 0};
        load[j % 3] = 1.0;
        memset(F, 0, sizeof(double) * (size_t)t->n_dof);
        track_fe_add_load(t, w % 2, m->fe_xi0_m[w / 2], load, F);
        if ((rc = track_fe_response_static(t, F, q)) < 0)
            break;
        for (int i = 0; i < MODEL3D_WHEELS; i++) {
            double u[3];
            track_fe_rail_at(t, q, NULL, i % 2, m->fe_xi0_m[i / 2], u, NULL);
            for (int c = 0; c < 3; c++)
                g[RAIL_UNKNOWNS * (3 * i + c) + j] = u[c];
        }
    }
    if (rc >= 0)
        rc = invert(g, RAIL_UNKNOWNS);
    free(F);
    free(q);
    return rc;
}

int model3d_fe_build(struct model3d *m, const struct kvfile *kv, double rail_semi_spacing_m)
{
    int rc = track_fe_init(&m->fe, &m->fe_params, rail_semi_spacing_m);
    if (rc < 0)
        return rc;
    const struct track_fe *t = &m->fe;
    double front = -INFINITY, rear = INFINITY, slab = t->slab_length_m;
    for (int j = 0; j < MODEL3D_WHEELSETS; j++) {
        front = fmax(front, m->x_body_m[MODEL3D_WHEELSET_0 + j]);
        rear = fmin(rear, m->x_body_m[MODEL3D_WHEELSET_0 + j]);
    }
    /* the leading wheelset three slabs from the front end (two once it has run one),
     * on a node; the trailing one at least a slab from the rear end */
    double lead = floor((t->length_m - 3 * slab) / t->le_m) * t->le_m;
    if (lead - (front - rear) < slab) {
        const struct kv_entry *e = kvfile_find(kv, "track_fe_slabs");
        int n_slabs = t->n_slabs;   /* before the release clears them */
        double length = t->length_m, need = ceil((front - rear) / slab + 4.0 - 1e-9);
        track_fe_release(&m->fe);
        return error_input(kv->path, e ? e->line : 0, "track_fe_slabs: a window of %d slabs (%g m) "
                           "does not hold the train (%g m) with three slabs ahead and one behind: "
                           "at least %.0f slabs of %g m", n_slabs, length, front - rear, need, slab);
    }
    for (int j = 0; j < MODEL3D_WHEELSETS; j++)
        m->fe_xi0_m[j] = lead - (front - m->x_body_m[MODEL3D_WHEELSET_0 + j]);
    m->fe_shifts = 0;
    if ((rc = condense(m)) < 0)
        track_fe_release(&m->fe);
    return rc;
}

/* ---- the coupled right-hand side ------------------------------------------------------- */

void model3d_fe_vehicle_state(const struct model3d *m, double t, const double *y, double *yb)
{
    const double *qf = y + MODEL3D_NY, *vf = qf + m->fe.n_dof;
    memcpy(yb, y, sizeof(double) * MODEL3D_NY);
    for (int w = 0; w < MODEL3D_WHEELS; w++) {
        double u[3], ud[3];
        track_fe_rail_at(&m->fe, qf, vf, w % 2, model3d_fe_xi(m, w / 2, t), u, ud);
        for (int c = 0; c < 3; c++) {
            yb[MODEL3D_RAIL_DOF(w, c)] = u[c];
            yb[MODEL3D_NQ + MODEL3D_RAIL_DOF(w, c)] = ud[c];
        }
    }
}

int model3d_fe_eval(const struct model3d *m, double t, const double *y, double *ydot,
                    struct model3d_wheel wheels[MODEL3D_WHEELS])
{
    double yb[MODEL3D_NY], f[MODEL3D_NQ];
    int n = m->fe.n_dof;
    const double *qf = y + MODEL3D_NY, *vf = qf + n;
    model3d_fe_vehicle_state(m, t, y, yb);
    double ag = m->ground ? record_accel_at(m->ground, t) : 0.0;
    double az = record_accel_scaled_at(m->ground_z, m->ground_z_factor, t);
    int rc = model3d_forces(m, t, yb, ag, az, f, ydot ? ydot + 2 * MODEL3D_NQ : NULL, wheels);
    if (!ydot)
        return rc;
    for (int i = 0; i < MODEL3D_NQ; i++) {
        int rail = i >= MODEL3D_VEHICLE_DOF;    /* the held sections */
        ydot[i] = rail ? 0.0 : y[MODEL3D_NQ + i];
        ydot[MODEL3D_NQ + i] = rail ? 0.0 : f[i] / m->mass[i];
    }
    double *acc = ydot + MODEL3D_NY + n;
    track_fe_forces(&m->fe, qf, vf, ag, az, acc);
    for (int w = 0; w < MODEL3D_WHEELS; w++)
        track_fe_add_load(&m->fe, w % 2, model3d_fe_xi(m, w / 2, t), &f[MODEL3D_RAIL_DOF(w, 0)], acc);
    for (int i = 0; i < n; i++) {
        ydot[MODEL3D_NY + i] = vf[i];
        acc[i] /= m->fe.mass[i];
    }
    return rc;
}

void model3d_fe_events(const struct model3d *m, double t, const double *y, double g[MODEL3D_EVENTS])
{
    double yb[MODEL3D_NY];
    model3d_fe_vehicle_state(m, t, y, yb);
    model3d_events(m, t, yb, g);
}

void model3d_fe_shift(struct model3d *m, double *y)
{
    const struct track_fe *t = &m->fe;
    int n = t->n_dof, rail = t->n_rail_dof;
    int step = 2 * TRACK_FE_NODE_DOF * t->fasteners_per_slab * t->elements_per_fastener;
    for (int part = 0; part < 2; part++) {
        double *x = y + MODEL3D_NY + (size_t)part * n;
        memmove(x, x + step, sizeof(double) * (size_t)(rail - step));
        memset(x + rail - step, 0, sizeof(double) * (size_t)step);
        if (t->slabs_free) {
            memmove(x + rail, x + rail + TRACK_FE_SLAB_DOF, sizeof(double) * (size_t)(n - rail - TRACK_FE_SLAB_DOF));
            memset(x + n - TRACK_FE_SLAB_DOF, 0, sizeof(double) * TRACK_FE_SLAB_DOF);
        }
    }
    m->fe_shifts++;
}

/* ---- the fixed pattern ------------------------------------------------------------------ */

struct pairs {
    long long *key;             /* col * n + row */
    size_t count, alloc;
    long long n;
};

static int pair_add(struct pairs *p, int row, int col)
{
    if (p->count == p->alloc) {
        size_t na = p->alloc ? 2 * p->alloc : 65536;
        long long *k = realloc(p->key, na * sizeof *k);
        if (!k)
            return error_run("out of memory");
        p->key = k;
        p->alloc = na;
    }
    p->key[p->count++] = (long long)col * p->n + row;
    return RQ_OK;
}

static int cmp_key(const void *a, const void *b)
{
    long long x = *(const long long *)a, y = *(const long long *)b;
    return (x > y) - (x < y);
}

/* The FE block: dq/dt = v, dv/dt from K and C's pattern. */
static int track_block(const struct model3d *m, struct pairs *p)
{
    const struct track_fe *t = &m->fe;
    int n = t->n_dof, o = MODEL3D_NY, rc = RQ_OK;
    for (int j = 0; j < n && rc >= 0; j++) {
        rc = pair_add(p, o + j, o + j);
        if (rc >= 0)
            rc = pair_add(p, o + j, o + n + j);
        for (int k = t->col_ptr[j]; k < t->col_ptr[j + 1] && rc >= 0; k++) {
            rc = pair_add(p, o + n + t->row_idx[k], o + j);
            if (rc >= 0)
                rc = pair_add(p, o + n + t->row_idx[k], o + n + j);
        }
    }
    return rc;
}

/* Wheel w: the vehicle rows its rail section's columns reach (rows) and the columns its
 * section's force rows depend on (cols), both from the vehicle's pattern, against the
 * FE DOF of the nodes it crosses; the contact couples the rail's components at the
 * nodes of one element. */
static int wheel_block(const struct model3d *m, struct pairs *p, const int *cp, const int *ri, int w)
{
    const struct track_fe *t = &m->fe;
    int n = t->n_dof, o = MODEL3D_NY, rc = RQ_OK, first = range_node(m, w / 2);
    int last = first + range_nodes(m) - 1 < t->n_nodes - 1 ? first + range_nodes(m) - 1 : t->n_nodes - 1;
    static unsigned char row_in[MODEL3D_NY], col_in[MODEL3D_NY];
    memset(row_in, 0, sizeof row_in);
    memset(col_in, 0, sizeof col_in);
    for (int c = 0; c < 3; c++)
        for (int s = 0; s < 2; s++) {
            int col = s * MODEL3D_NQ + MODEL3D_RAIL_DOF(w, c);
            for (int k = cp[col]; k < cp[col + 1]; k++)
                row_in[ri[k]] = 1;
        }
    for (int col = 0; col < MODEL3D_NY; col++)
        for (int k = cp[col]; k < cp[col + 1]; k++)
            for (int c = 0; c < 3; c++)
                col_in[col] |= ri[k] == MODEL3D_NQ + MODEL3D_RAIL_DOF(w, c);
    for (int node = first; node <= last && rc >= 0; node++)
        for (int c = 0; c < TRACK_FE_NODE_DOF && rc >= 0; c++) {
            int d = track_fe_dof(t, node, w % 2, c);
            for (int i = 0; i < MODEL3D_NY && rc >= 0; i++) {
                if (row_in[i] && (rc = pair_add(p, i, o + d)) >= 0)
                    rc = pair_add(p, i, o + n + d);
                if (rc >= 0 && col_in[i])
                    rc = pair_add(p, o + n + d, i);
            }
            for (int nb = node - 1; nb <= node + 1 && rc >= 0; nb++)
                for (int c2 = 0; c2 < TRACK_FE_NODE_DOF && nb >= first && nb <= last && rc >= 0; c2++) {
                    int d2 = track_fe_dof(t, nb, w % 2, c2);
                    if ((rc = pair_add(p, o + n + d, o + d2)) >= 0)
                        rc = pair_add(p, o + n + d, o + n + d2);
                }
        }
    return rc;
}

int model3d_fe_pattern(const struct model3d *m, int **col_ptr, int **row_idx, int *nnz)
{
    int N = model3d_fe_states(m), vnnz, rc = RQ_OK;
    int *vcp = malloc(sizeof(int) * (MODEL3D_NY + 1)), *vri = malloc(sizeof(int) * MODEL3D_NY * MODEL3D_NY);
    struct pairs p = {.n = N};
    *col_ptr = calloc((size_t)N + 1, sizeof **col_ptr);
    *row_idx = NULL;
    if (!vcp || !vri || !*col_ptr) {
        rc = error_run("out of memory");
        goto done;
    }
    model3d_pattern(vcp, vri, &vnnz, NULL);
    for (int j = 0; j < MODEL3D_NY && rc >= 0; j++)
        for (int k = vcp[j]; k < vcp[j + 1] && rc >= 0; k++)
            rc = pair_add(&p, vri[k], j);
    if (rc >= 0)
        rc = track_block(m, &p);
    for (int w = 0; w < MODEL3D_WHEELS && rc >= 0; w++)
        rc = wheel_block(m, &p, vcp, vri, w);
    if (rc < 0)
        goto done;
    qsort(p.key, p.count, sizeof *p.key, cmp_key);
    if (!(*row_idx = malloc(sizeof(int) * (p.count ? p.count : 1)))) {
        rc = error_run("out of memory");
        goto done;
    }
    int count = 0;
    for (size_t i = 0; i < p.count; i++) {
        if (i > 0 && p.key[i] == p.key[i - 1])
            continue;
        int col = (int)(p.key[i] / N), row = (int)(p.key[i] % N);
        (*col_ptr)[col + 1] = count + 1;
        (*row_idx)[count++] = row;
    }
    for (int j = 0; j < N; j++)         /* columns without entries keep the previous end */
        if ((*col_ptr)[j + 1] < (*col_ptr)[j])
            (*col_ptr)[j + 1] = (*col_ptr)[j];
    *nnz = count;
done:
    if (rc < 0) {
        free(*col_ptr);
        free(*row_idx);
        *col_ptr = *row_idx = NULL;
    }
    free(p.key);
    free(vcp);
    free(vri);
    return rc;
}

/* The vehicle's scales (model3d_scales); the track: rail_factor times atol on the
 * displacements, and on the slopes that times 27 / (4 Le) (Le the element length): a
 * slope reaches the rail's height under a wheel through its Hermite weight, at most
 * 4 Le / 27 (0.046 m), so the slope's tolerance moves that height by the displacement's
 * tolerance. (The slopes had atol / 1 m before solver-12: under solver-10's gap law a
 * tenfold looser slope put a spurious 0.72 for 0.55 into max Q/P, State A at 300 km/h,
 * 1 s; under the overlap law that 1 s run gives max Q/P 0.27539 against 0.27540 at
 * atol / 1 m and 0.27538 at rtol 1e-7, atol 1e-9, Delta P / Pbar 0.2692 / 0.2699 /
 * 0.2699, in 3,702 steps against 5,441), atol / 0.1 m on the rails' roll (their head lever) and
 * rail_factor atol / 2.5 m on the slabs' rotations (their width); velocities 1000 times
 * (model3d_scales' rate) but the roll's, ROLL_RATE_FACTOR times that. The roll takes no
 * rail_factor: the wheel sees the rails' roll through linear torsion elements, whose rate
 * jumps at every node the wheel crosses, and with the factor max Q/P of State A at 300
 * km/h (0.3 s, +-4 mm, seed 1) was 3.3 % off the converged value (0.2334 against 0.2260
 * at rtol 1e-8, atol 1e-10), without it 0.1 % (0.2257), at 28 % more steps (tightening
 * the slopes instead: 78 %). */
/* The roll's rate: the roll moment reaches the nodes through the linear elements' hat
 * functions, whose slope flips at every node the wheel crosses, so the nodes' roll
 * accelerations kink there and their roll rates led CVODE's error estimate in 83 % of
 * the steps (State A at 300 km/h on El Centro 0.1 g, 1 s, BDF order 2). At ten times
 * the rate's tolerance, 1e-3 rad/s, the roll stays at atol / 0.1 m and is the tighter of
 * the two for any motion below 1.6 kHz (1e-7 rad against 1e-3 rad/s), far above the
 * track's 174 Hz resonance; the rate reaches the wheel through the contact point's
 * velocity (creepage, contact damping) at the head's 0.1 m lever, where 1e-3 rad/s is
 * 1e-4 m/s, the rails' own lateral and vertical rate tolerance (rail_factor 10 x 1000 x
 * 1e-8 m). Over 3 s of that run the steps fell from 27,088 to 20,807 (19,473 with
 * solver_3d.c's FE_NEWTON_ITERS), max Q/P, its 0.05 s value and Delta P / Pbar within
 * 0.02 % (convergence: tests/test_model3d_fe.c). */
#define ROLL_RATE_FACTOR 10.0
void model3d_fe_scales(const struct model3d *m, double atol, double rail_factor, double *atol_vec,
                       double *typical)
{
    const struct track_fe *t = &m->fe;
    int n = t->n_dof;
    model3d_scales(atol, atol_vec, typical);
    for (int i = 0; i < n; i++) {
        double a = rail_factor * atol, rate = 1000.0;
        if (i < t->n_rail_dof) {
            int kind = i % TRACK_FE_NODE_DOF;
            if (kind == TRACK_FE_VX || kind == TRACK_FE_WX)
                a *= 27.0 / (4.0 * t->le_m);
            if (kind == TRACK_FE_PHI) {
                a = atol / 0.1;
                rate *= ROLL_RATE_FACTOR;
            }
        } else if ((i - t->n_rail_dof) % TRACK_FE_SLAB_DOF >= 2) {
            a = rail_factor * atol / 2.5;
        }
        atol_vec[MODEL3D_NY + i] = a;
        atol_vec[MODEL3D_NY + n + i] = rate * a;
        typical[MODEL3D_NY + i] = 1e-4;
        typical[MODEL3D_NY + n + i] = 1e-2;
    }
}

int model3d_fe_static_track(const struct model3d *m, const double *y_vehicle, double *y)
{
    const struct track_fe *t = &m->fe;
    int n = t->n_dof;
    double f[MODEL3D_NQ];
    memcpy(y, y_vehicle, sizeof(double) * MODEL3D_NY);
    memset(y + MODEL3D_NY, 0, sizeof(double) * 2 * (size_t)n);
    model3d_forces(m, 0.0, y_vehicle, 0.0, 0.0, f, NULL, NULL);
    double *F = calloc((size_t)n, sizeof *F);
    if (!F)
        return error_run("out of memory");
    for (int w = 0; w < MODEL3D_WHEELS; w++)
        track_fe_add_load(t, w % 2, model3d_fe_xi(m, w / 2, 0.0), &f[MODEL3D_RAIL_DOF(w, 0)], F);
    int rc = track_fe_response_static(t, F, y + MODEL3D_NY);
    free(F);
    /* the FE rails at the wheels must be the condensed solution's sections */
    double worst = 0, yb[MODEL3D_NY];
    if (rc >= 0)
        model3d_fe_vehicle_state(m, 0.0, y, yb);
    for (int i = MODEL3D_VEHICLE_DOF; i < MODEL3D_NQ && rc >= 0; i++) {
        worst = fmax(worst, fabs(yb[i] - y_vehicle[i]) / fmax(1e-3, fabs(y_vehicle[i])));
        y[i] = y[MODEL3D_NQ + i] = 0.0;
    }
    if (rc >= 0 && !(worst < 1e-8))
        rc = error_run("3D static equilibrium on the FE track: the rails at the wheels differ from "
                       "the condensed solution by %.3g", worst);
    return rc;
}
