/* track_fe.c — the finite-element slab track (track = fe): keys, assembly of M, K, C,
 * the track's forces, and the rails' interpolation at a wheel (model and conventions:
 * track_fe.h). */
#include "track_fe.h"
#include "error.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#define P(k, f) {k, offsetof(struct track_fe_params, f), 1}
#define P0(k, f) {k, offsetof(struct track_fe_params, f), 0}
static const struct kvfile_number fe_keys[] = {
    P("rail_youngs_modulus_pa", e), P("rail_poisson_ratio", nu),
    P("rail_density_kg_per_m3", rho), P("rail_area_m2", area),
    P("rail_inertia_vertical_m4", i_v), P("rail_inertia_lateral_m4", i_l),
    P("rail_torsion_constant_m4", j_t), P("rail_height_m", h_rail),
    P("rail_foot_width_m", w_foot), P("rail_neutral_axis_height_m", h_na),
    P("fastener_vertical_stiffness_n_per_m", kfv), P0("fastener_vertical_damping_ns_per_m", cfv),
    P("fastener_lateral_stiffness_n_per_m", kfl), P0("fastener_lateral_damping_ns_per_m", cfl),
    P("fastener_spacing_m", a_f),
    P("track_slab_length_m", slab_length), P("track_slab_width_m", slab_width),
    P("track_slab_thickness_m", slab_thickness), P("track_slab_density_kg_per_m3", slab_density),
    P("mortar_vertical_stiffness_n_per_m3", mortar_kv),
    P("mortar_lateral_stiffness_n_per_m3", mortar_kl), P0("mortar_damping_ns_per_m3", mortar_c),
    P0("rail_damping_stiffness_s", rail_beta),
    P("track_fe_slabs", n_slabs), P("track_fe_elements_per_fastener", elements_per_fastener),
};
#undef P
#undef P0

int track_fe_read(const struct kvfile *kv, struct track_fe_params *p)
{
    static const char *const slab_names[] = {"bolted", "mortar"};
    int rc = kvfile_get_numbers(kv, fe_keys, sizeof fe_keys / sizeof fe_keys[0], p);
    if (rc < 0 || (rc = kvfile_get_choice(kv, "track_slab", NULL, slab_names, 2, &p->mortar)) < 0)
        return rc;
    static const char *const counts[] = {"track_fe_slabs", "track_fe_elements_per_fastener"};
    const double values[] = {p->n_slabs, p->elements_per_fastener}, top[] = {400, 8};
    for (int i = 0; i < 2; i++)
        if (values[i] != floor(values[i]) || values[i] < 1 || values[i] > top[i] ||
            (i == 1 && fmod(values[i], 2.0) != 0))
            return error_input(kv->path, kvfile_find(kv, counts[i])->line, "%s must be %s",
                               counts[i], i == 1 ? "2, 4, 6 or 8 (even: a node at every fastener)"
                                                 : "a whole number in 1 ... 400");
    if (p->slab_length < 0.5 * p->a_f)
        return error_input(kv->path, kvfile_find(kv, "track_slab_length_m")->line,
                           "track_slab_length_m must hold a fastener (fastener_spacing_m %g m)", p->a_f);
    /* a slab holds a whole number of equally spaced fasteners (track_fe.h): the spacing
     * run is the slab's length over that number, within 10 % of the one asked for */
    double per_slab = fmax(1.0, round(p->slab_length / p->a_f)), spacing = p->slab_length / per_slab;
    if (fabs(spacing / p->a_f - 1) > TRACK_FE_SPACING_TOLERANCE)
        return error_input(kv->path, kvfile_find(kv, "fastener_spacing_m")->line,
                           "fastener_spacing_m = %g m: a %g m slab (track_slab_length_m) holds %.0f "
                           "fasteners, %g m apart, more than %.0f %% from it; give a slab length "
                           "of a whole number of spacings", p->a_f, p->slab_length, per_slab,
                           spacing, 100 * TRACK_FE_SPACING_TOLERANCE);
    return RQ_OK;
}

/* ---- assembly: triplets (row, column, stiffness, damping), summed into CSC --------- */

struct triplets {
    int *r, *c;
    double *k, *d;
    size_t n, alloc;
};

static int trip_add(struct triplets *tr, int r, int c, double k, double d)
{
    if (tr->n == tr->alloc) {
        size_t na = tr->alloc ? 2 * tr->alloc : 4096;
        int *nr = realloc(tr->r, na * sizeof *nr), *nc = nr ? realloc(tr->c, na * sizeof *nc) : NULL;
        if (nr)
            tr->r = nr;
        if (nc)
            tr->c = nc;
        double *nk = nc ? realloc(tr->k, na * sizeof *nk) : NULL;
        if (nk)
            tr->k = nk;
        double *nd = nk ? realloc(tr->d, na * sizeof *nd) : NULL;
        if (!nd)
            return error_run("out of memory");
        tr->d = nd;
        tr->alloc = na;
    }
    tr->r[tr->n] = r;
    tr->c[tr->n] = c;
    tr->k[tr->n] = k;
    tr->d[tr->n] = d;
    tr->n++;
    return RQ_OK;
}

/* A spring-damper on the relative displacement s = sum_i b[i] q[dof[i]] (dof < 0: the
 * ground, skipped): energy k s^2 / 2, so K += k b b^T (and C += c b b^T). */
static int add_spring(struct triplets *tr, const int *dof, const double *b, int n, double k, double c)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            if (dof[i] >= 0 && dof[j] >= 0 && b[i] != 0 && b[j] != 0) {
                int rc = trip_add(tr, dof[i], dof[j], k * b[i] * b[j], c * b[i] * b[j]);
                if (rc < 0)
                    return rc;
            }
    return RQ_OK;
}

/* An element's stiffness kmat (n x n) and its stiffness-proportional damping beta kmat. */
static int add_matrix(struct triplets *tr, const int *dof, int n, const double *kmat, double beta)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            int rc = trip_add(tr, dof[i], dof[j], kmat[n * i + j], beta * kmat[n * i + j]);
            if (rc < 0)
                return rc;
        }
    return RQ_OK;
}

static int compress(struct track_fe *t, const struct triplets *tr)
{
    int n = t->n_dof;
    int *count = calloc((size_t)n + 1, sizeof *count), *mark = malloc((size_t)n * sizeof *mark);
    t->col_ptr = calloc((size_t)n + 1, sizeof *t->col_ptr);
    int rc = RQ_OK;
    if (!count || !mark || !t->col_ptr) {
        rc = error_run("out of memory");
        goto done;
    }
    /* bucket the triplets by column, then merge the duplicate rows of each column */
    for (size_t i = 0; i < tr->n; i++)
        count[tr->c[i] + 1]++;
    for (int j = 0; j < n; j++)
        count[j + 1] += count[j];
    int *order = malloc((tr->n ? tr->n : 1) * sizeof *order);
    t->row_idx = malloc((tr->n + (size_t)n) * sizeof *t->row_idx);
    t->k = calloc(tr->n + (size_t)n, sizeof *t->k);
    t->c = calloc(tr->n + (size_t)n, sizeof *t->c);
    if (!order || !t->row_idx || !t->k || !t->c) {
        free(order);
        rc = error_run("out of memory");
        goto done;
    }
    for (size_t i = 0; i < tr->n; i++)
        order[count[tr->c[i]]++] = (int)i;
    for (int i = 0; i < n; i++)
        mark[i] = -1;
    int nz = 0, start = 0;
    for (int j = 0; j < n; j++) {
        t->col_ptr[j] = nz;
        mark[j] = nz;                           /* the diagonal, always in the pattern */
        t->row_idx[nz++] = j;
        for (int p = start; p < count[j]; p++) {
            int i = order[p], r = tr->r[i];
            if (mark[r] < t->col_ptr[j]) {
                mark[r] = nz;
                t->row_idx[nz++] = r;
            }
            t->k[mark[r]] += tr->k[i];
            t->c[mark[r]] += tr->d[i];
        }
        start = count[j];
    }
    t->col_ptr[n] = t->nnz = nz;
    free(order);
done:
    free(count);
    free(mark);
    return rc;
}

/* ---- the parts ---------------------------------------------------------------------- */

int track_fe_dof(const struct track_fe *t, int node, int rail, int c)
{
    (void)t;
    return (2 * node + rail) * TRACK_FE_NODE_DOF + c;
}

int track_fe_slab_dof(const struct track_fe *t, int slab, int c)
{
    return t->slabs_free ? t->n_rail_dof + TRACK_FE_SLAB_DOF * slab + c : -1;
}

/* Rail elements: Euler-Bernoulli bending in both planes (Hermite cubics on (v, dv/dx)
 * and (w, dw/dx): the classical 12 EI / L^3 matrix), St Venant torsion G J / L (linear);
 * HRZ-lumped mass. */
static int add_rail(struct track_fe *t, struct triplets *tr, const struct track_fe_params *p)
{
    double L = t->le_m, shear = p->e / (2.0 * (1.0 + p->nu)), ip = p->i_v + p->i_l;
    for (int e = 0; e + 1 < t->n_nodes; e++)
        for (int rail = 0; rail < 2; rail++) {
            for (int plane = 0; plane < 2; plane++) {
                double ei = p->e * (plane ? p->i_v : p->i_l), a = ei / (L * L * L);
                int c0 = plane ? TRACK_FE_W : TRACK_FE_V;
                int dof[4] = {track_fe_dof(t, e, rail, c0), track_fe_dof(t, e, rail, c0 + 1),
                              track_fe_dof(t, e + 1, rail, c0), track_fe_dof(t, e + 1, rail, c0 + 1)};
                double k[16] = {12 * a, 6 * L * a, -12 * a, 6 * L * a,
                                6 * L * a, 4 * L * L * a, -6 * L * a, 2 * L * L * a,
                                -12 * a, -6 * L * a, 12 * a, -6 * L * a,
                                6 * L * a, 2 * L * L * a, -6 * L * a, 4 * L * L * a};
                int rc = add_matrix(tr, dof, 4, k, p->rail_beta);
                if (rc < 0)
                    return rc;
            }
            double gj = shear * p->j_t / L;
            int dof[2] = {track_fe_dof(t, e, rail, TRACK_FE_PHI), track_fe_dof(t, e + 1, rail, TRACK_FE_PHI)};
            double k[4] = {gj, -gj, -gj, gj};
            int rc = add_matrix(tr, dof, 2, k, p->rail_beta);
            if (rc < 0)
                return rc;
            for (int s = 0; s < 2; s++) {
                double *m = &t->mass[track_fe_dof(t, e + s, rail, 0)];
                m[TRACK_FE_V] += 0.5 * t->mass_per_m * L;
                m[TRACK_FE_W] += 0.5 * t->mass_per_m * L;
                m[TRACK_FE_VX] += t->mass_per_m * L * L * L / 78.0;
                m[TRACK_FE_WX] += t->mass_per_m * L * L * L / 78.0;
                m[TRACK_FE_PHI] += 0.5 * p->rho * ip * L;
                t->lateral[track_fe_dof(t, e + s, rail, TRACK_FE_V)] = 1.0;
                t->vertical[track_fe_dof(t, e + s, rail, TRACK_FE_W)] = 1.0;
            }
        }
    return RQ_OK;
}

/* Fastener f of slab s on both rails: the lateral spring at the foot, the pad as two
 * vertical springs at +-d (track_fe.h); the slab end at its top surface. */
static int add_fastener(struct track_fe *t, struct triplets *tr, const struct track_fe_params *p,
                        int s, int f)
{
    int node = (s * t->fasteners_per_slab + f) * t->elements_per_fastener + t->elements_per_fastener / 2;
    double rx = (f + 0.5) * t->spacing_m - 0.5 * t->slab_length_m, rz = 0.5 * p->slab_thickness;
    double d = p->w_foot / sqrt(12.0);
    int sy = track_fe_slab_dof(t, s, 0), sz = track_fe_slab_dof(t, s, 1);
    int sr = track_fe_slab_dof(t, s, 2), sp = track_fe_slab_dof(t, s, 3), sw = track_fe_slab_dof(t, s, 4);
    for (int rail = 0; rail < 2; rail++) {
        int v = track_fe_dof(t, node, rail, TRACK_FE_V), w = track_fe_dof(t, node, rail, TRACK_FE_W);
        int phi = track_fe_dof(t, node, rail, TRACK_FE_PHI);
        /* lateral: rail foot v + h_na phi against the slab top y + yaw rx - roll rz */
        int dl[5] = {v, phi, sy, sw, sr};
        double bl[5] = {1.0, p->h_na, -1.0, -rx, rz};
        int rc = add_spring(tr, dl, bl, 5, p->kfl, p->cfl);
        for (int side = -1; side <= 1 && rc >= 0; side += 2) {
            /* vertical: w + y_off phi against z + roll y - pitch x */
            double ry = t->rail_y_m[rail] + side * d;
            int dv[5] = {w, phi, sz, sr, sp};
            double bv[5] = {1.0, side * d, -1.0, -ry, rx};
            rc = add_spring(tr, dv, bv, 5, 0.5 * p->kfv, 0.5 * p->cfv);
        }
        if (rc < 0)
            return rc;
    }
    return RQ_OK;
}

/* Slab s: rigid body on the mortar, per m^2 of its base, integrated by 2 x 2 Gauss
 * points (the base displacement is linear in x, y: exact). */
static int add_slab(struct track_fe *t, struct triplets *tr, const struct track_fe_params *p, int s)
{
    double L = t->slab_length_m, W = p->slab_width, H = p->slab_thickness;
    double m = p->slab_density * L * W * H, area = L * W, g = 1.0 / sqrt(3.0);
    double inertia[5] = {m, m, m * (W * W + H * H) / 12, m * (L * L + H * H) / 12, m * (L * L + W * W) / 12};
    for (int c = 0; c < TRACK_FE_SLAB_DOF; c++)
        t->mass[track_fe_slab_dof(t, s, c)] = inertia[c];
    t->lateral[track_fe_slab_dof(t, s, 0)] = 1.0;
    t->vertical[track_fe_slab_dof(t, s, 1)] = 1.0;
    int y = track_fe_slab_dof(t, s, 0), z = track_fe_slab_dof(t, s, 1), r = track_fe_slab_dof(t, s, 2);
    int pi = track_fe_slab_dof(t, s, 3), yw = track_fe_slab_dof(t, s, 4);
    for (int i = -1; i <= 1; i += 2)
        for (int j = -1; j <= 1; j += 2) {
            double x = 0.5 * L * g * i, yy = 0.5 * W * g * j, a = 0.25 * area;
            int dl[3] = {y, yw, r}, dv[3] = {z, r, pi};
            double bl[3] = {1.0, x, 0.5 * H}, bv[3] = {1.0, yy, -x};
            int rc = add_spring(tr, dl, bl, 3, p->mortar_kl * a, p->mortar_c * a);
            if (rc >= 0)
                rc = add_spring(tr, dv, bv, 3, p->mortar_kv * a, p->mortar_c * a);
            if (rc < 0)
                return rc;
        }
    return RQ_OK;
}

int track_fe_init(struct track_fe *t, const struct track_fe_params *p, double rail_semi_spacing_m)
{
    *t = (struct track_fe){0};
    struct triplets tr = {0};
    t->n_slabs = (int)p->n_slabs;
    t->elements_per_fastener = (int)p->elements_per_fastener;
    t->fasteners_per_slab = (int)fmax(1.0, round(p->slab_length / p->a_f));
    t->slab_length_m = p->slab_length;
    t->spacing_m = p->slab_length / t->fasteners_per_slab;
    t->le_m = t->spacing_m / t->elements_per_fastener;
    t->length_m = t->n_slabs * t->slab_length_m;
    t->n_nodes = t->n_slabs * t->fasteners_per_slab * t->elements_per_fastener + 1;
    t->n_rail_dof = 2 * TRACK_FE_NODE_DOF * t->n_nodes;
    t->slabs_free = p->mortar;
    t->n_dof = t->n_rail_dof + (t->slabs_free ? TRACK_FE_SLAB_DOF * t->n_slabs : 0);
    t->rail_y_m[0] = rail_semi_spacing_m;
    t->rail_y_m[1] = -rail_semi_spacing_m;
    t->mass_per_m = p->rho * p->area;
    t->mass = calloc((size_t)t->n_dof, sizeof *t->mass);
    t->lateral = calloc((size_t)t->n_dof, sizeof *t->lateral);
    t->vertical = calloc((size_t)t->n_dof, sizeof *t->vertical);
    int rc = t->mass && t->lateral && t->vertical ? RQ_OK : error_run("out of memory");
    if (rc >= 0)
        rc = add_rail(t, &tr, p);
    for (int s = 0; s < t->n_slabs && rc >= 0; s++) {
        for (int f = 0; f < t->fasteners_per_slab && rc >= 0; f++)
            rc = add_fastener(t, &tr, p, s, f);
        if (rc >= 0 && t->slabs_free)
            rc = add_slab(t, &tr, p, s);
    }
    if (rc >= 0)
        rc = compress(t, &tr);
    free(tr.r);
    free(tr.c);
    free(tr.k);
    free(tr.d);
    if (rc < 0)
        track_fe_release(t);
    return rc;
}

void track_fe_release(struct track_fe *t)
{
    free(t->mass);
    free(t->lateral);
    free(t->vertical);
    free(t->col_ptr);
    free(t->row_idx);
    free(t->k);
    free(t->c);
    *t = (struct track_fe){0};
}

void track_fe_forces(const struct track_fe *t, const double *q, const double *v, double ag,
                     double az, double *f)
{
    for (int i = 0; i < t->n_dof; i++)
        f[i] = -t->mass[i] * (t->lateral[i] * ag + t->vertical[i] * az);
    for (int j = 0; j < t->n_dof; j++)      /* K and C symmetric: column j gives row j */
        for (int p = t->col_ptr[j]; p < t->col_ptr[j + 1]; p++)
            f[t->row_idx[p]] -= t->k[p] * q[j] + t->c[p] * v[j];
}

/* ---- the rail at a point: the element's shape functions ------------------------------ */

struct shape {
    int node;                   /* the element's first node */
    double h[4];                /* Hermite: v1, dv1/dx, v2, dv2/dx */
    double lin[2];              /* linear: phi1, phi2 */
};

static struct shape shape_at(const struct track_fe *t, double x)
{
    struct shape s;
    double e = floor(x / t->le_m);
    if (e < 0)
        e = 0;
    if (e > t->n_nodes - 2)
        e = t->n_nodes - 2;
    s.node = (int)e;
    double xi = x / t->le_m - e, L = t->le_m;
    s.h[0] = 1 - 3 * xi * xi + 2 * xi * xi * xi;
    s.h[1] = L * (xi - 2 * xi * xi + xi * xi * xi);
    s.h[2] = 3 * xi * xi - 2 * xi * xi * xi;
    s.h[3] = L * (xi * xi * xi - xi * xi);
    s.lin[0] = 1 - xi;
    s.lin[1] = xi;
    return s;
}

/* the DOF and weights of component c (0 lateral, 1 vertical, 2 roll) at shape s */
static int component(const struct track_fe *t, const struct shape *s, int rail, int c, int dof[4],
                     double wgt[4])
{
    if (c == 2) {
        for (int k = 0; k < 2; k++) {
            dof[k] = track_fe_dof(t, s->node + k, rail, TRACK_FE_PHI);
            wgt[k] = s->lin[k];
        }
        return 2;
    }
    int c0 = c == 0 ? TRACK_FE_V : TRACK_FE_W;
    for (int k = 0; k < 4; k++) {
        dof[k] = track_fe_dof(t, s->node + k / 2, rail, c0 + k % 2);
        wgt[k] = s->h[k];
    }
    return 4;
}

int track_fe_weights(const struct track_fe *t, int rail, double x, int c, int dof[4], double w[4])
{
    struct shape s = shape_at(t, x);
    return component(t, &s, rail, c, dof, w);
}

void track_fe_rail_at(const struct track_fe *t, const double *q, const double *v, int rail,
                      double x, double u[3], double ud[3])
{
    struct shape s = shape_at(t, x);
    for (int c = 0; c < 3; c++) {
        int dof[4];
        double w[4];
        int n = component(t, &s, rail, c, dof, w);
        u[c] = 0;
        if (ud)
            ud[c] = 0;
        for (int k = 0; k < n; k++) {
            u[c] += w[k] * q[dof[k]];
            if (ud)
                ud[c] += w[k] * v[dof[k]];
        }
    }
}

void track_fe_add_load(const struct track_fe *t, int rail, double x, const double F[3], double *f)
{
    struct shape s = shape_at(t, x);
    for (int c = 0; c < 3; c++) {
        int dof[4];
        double w[4];
        int n = component(t, &s, rail, c, dof, w);
        for (int k = 0; k < n; k++)
            f[dof[k]] += w[k] * F[c];
    }
}
