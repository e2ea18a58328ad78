/* contact_roll.c — the contact of a one-row table at any relative roll: the gap
 * profiles of the ds nodes and their search at the lookup (contact_roll.h says why and
 * what). */
#include "contact_roll.h"
#include "contact_roll_scan.h"
#include "contact_table_point.h"
#include "error.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void contact_roll_release(struct contact_roll *r)
{
    if (!r)
        return;
    free(r->z_rail);
    free(r->node);
    free(r->block);
    free(r->sec_block);
    free(r->node_ready);
    free(r->cell_ready);
    profile_walk_release(&r->walk);
    profile_release(&r->wheel);
    memset(r, 0, sizeof *r);
}

/* The wheel's height and its first three derivatives at u (central differences of the
 * slope of profile.c's C1 cubic for the higher two), by a walk along the wheel: the
 * nodes' u rise along the rail, and each node's start near the last one's. */
static void wheel_at(struct profile_walk *w, double u, double d[4])
{
    const double e = 1e-5;
    double sm = profile_walk_slope(w, u - e);
    d[0] = profile_walk_height(w, u, &d[1]);
    double sp = profile_walk_slope(w, u + e);
    d[2] = (sp - sm) / (2 * e);
    d[3] = (sp - 2 * d[1] + sm) / (e * e);
}

/* The rail abscissae from x_lo to x_hi: CONTACT_ROLL_FINE_M apart where the canted rail
 * is steeper than CONTACT_ROLL_STEEP (at either end of a coarse step), else
 * CONTACT_ROLL_STEP_M; into x (when not NULL); returns how many (0 beyond max). */
static size_t rail_grid(const struct profile *rail_canted, double x_lo, double x_hi, double *x, size_t max)
{
    size_t n = 0;
    double at = x_lo, s0, s1;
    for (;;) {
        if (n >= max)
            return 0;
        if (x)
            x[n] = at;
        n++;
        if (at >= x_hi)
            return n;
        profile_height(rail_canted, at, &s0);
        profile_height(rail_canted, fmin(at + CONTACT_ROLL_STEP_M, x_hi), &s1);
        int steep = fabs(s0) > CONTACT_ROLL_STEEP || fabs(s1) > CONTACT_ROLL_STEEP;
        double next = at + (steep ? CONTACT_ROLL_FINE_M : CONTACT_ROLL_STEP_M);
        at = next > x_hi - 0.5 * CONTACT_ROLL_FINE_M ? x_hi : next;
    }
}

static int roll_build(struct contact_roll *r, const struct profile *wheel,
                      const struct profile *rail_canted, const struct contact_table *t,
                      double x_lo_m, double x_hi_m)
{
    memset(r, 0, sizeof *r);
    size_t nx = x_hi_m > x_lo_m ? rail_grid(rail_canted, x_lo_m, x_hi_m, NULL, CONTACT_ROLL_MAX_SAMPLES) : 0;
    if (nx < 3)
        return error_run("contact gap profile: the rail window %.1f-%.1f mm needs 3 to %d samples",
                         x_lo_m * 1e3, x_hi_m * 1e3, CONTACT_ROLL_MAX_SAMPLES);
    r->z_rail = malloc(4 * nx * sizeof *r->z_rail);
    r->node = malloc(nx * t->n_ds * sizeof *r->node);
    if (!r->z_rail || !r->node) {
        contact_roll_release(r);
        return error_run("out of memory for the contact gap profiles (%zu x %zu)", t->n_ds, nx);
    }
    r->slope_rail = r->z_rail + nx;
    r->x = r->z_rail + 2 * nx;
    r->sec_rail = r->z_rail + 3 * nx;
    rail_grid(rail_canted, x_lo_m, x_hi_m, r->x, nx);
    r->nx = nx;
    r->n_ds = t->n_ds;
    r->offset_m = t->offset_m;
    r->cant_rad = t->cant_rad;
    r->cos_cant = cos(t->cant_rad);
    r->sin_cant = sin(t->cant_rad);
    r->radius_m = t->nominal_radius_m;
    r->ds_min_m = t->ds_min_m;
    r->ds_step_m = t->ds_step_m;
    for (size_t j = 0; j < nx; j++) {
        r->z_rail[j] = profile_height(rail_canted, r->x[j], &r->slope_rail[j]);
        r->sec_rail[j] = sqrt(1 + r->slope_rail[j] * r->slope_rail[j]);
    }
    int rc = profile_copy(&r->wheel, wheel);
    if (rc == RQ_OK)
        rc = profile_walk_start(&r->walk, &r->wheel);
    r->node_ready = calloc(t->n_ds, 1);
    r->cell_ready = calloc(t->n_ds, 1);
    if (rc == RQ_OK && (!r->node_ready || !r->cell_ready))
        rc = error_run("out of memory for the contact gap profiles");
    if (rc == RQ_OK)
        rc = contact_roll_scan_build(r);
    if (rc != RQ_OK)
        contact_roll_release(r);
    return rc;
}

/* Node i's samples: the wheel over each rail abscissa (NAN where it is not). */
static void fill_node(struct contact_roll *r, size_t i)
{
    double u_lo = r->wheel.s_m[0], u_hi = r->wheel.s_m[r->wheel.n - 1], shift = contact_roll_shift(r, i);
    for (size_t j = 0; j < r->nx; j++) {
        double u = r->x[j] - shift, w[4];
        struct contact_roll_sample *n = &r->node[i * r->nx + j];
        if (u < u_lo || u > u_hi) {
            *n = (struct contact_roll_sample){.w = NAN};
            continue;
        }
        wheel_at(&r->walk, u, w);
        *n = (struct contact_roll_sample){w[0], w[1], w[2], w[3]};
    }
    r->node_ready[i] = 1;
}

void contact_roll_cell(const struct contact_roll *table, size_t i)
{
    if (table->cell_ready[i])
        return;
    struct contact_roll *r = (struct contact_roll *)table;   /* the cache (contact_roll.h) */
    for (size_t k = i; k <= i + 1; k++)
        if (!r->node_ready[k])
            fill_node(r, k);
    contact_roll_scan_build_cell(r, i);
    r->cell_ready[i] = 1;
}

void contact_roll_fill_all(const struct contact_roll *r)
{
    for (size_t i = 0; i + 1 < r->n_ds; i++)
        contact_roll_cell(r, i);
}

int contact_table_add_roll(struct contact_table *t, const struct profile *wheel,
                           const struct profile *rail)
{
    if (t->n_dphi != 1 || t->roll)
        return error_run("contact gap profiles: only for a one-row table, once");
    struct profile rail_c = {0};
    struct contact_roll *r = malloc(sizeof *r);
    int rc = r ? profile_rotated(&rail_c, rail, t->cant_rad)
               : error_run("out of memory for the contact gap profiles");
    if (rc == RQ_OK)
        rc = roll_build(r, wheel, &rail_c, t, rail_c.s_m[0] - CONTACT_RAIL_MARGIN_M,
                        rail_c.s_m[rail_c.n - 1] + CONTACT_RAIL_MARGIN_M);
    profile_release(&rail_c);
    if (rc != RQ_OK) {
        free(r);
        return rc;
    }
    r->valley_law = CONTACT_VALLEY_GAP;   /* the models set their params file's */
    t->roll = r;
    return RQ_OK;
}

/* ---- the lookup ------------------------------------------------------------------- */

/* G at sample j interpolated in ds (Hermite), with its x slope Gx, the ds derivatives
 * Gs, Gxs, and the dphi derivatives A, Ax. */
struct exact_sample {
    double G, Gx, Gs, Gxs, A, Ax;
};

/* The exact samples one lookup has computed (the valleys' searches meet the same
 * samples again), by j modulo ROLL_MEMO: within one lookup only, so the lookup stays a
 * function of (ds, dphi) alone. */
#define ROLL_MEMO 16
struct roll_memo {
    size_t j[ROLL_MEMO];           /* the sample held, or SIZE_MAX */
    int over[ROLL_MEMO];           /* exact_at's return */
    int full[ROLL_MEMO];           /* its ds derivatives too */
    struct exact_sample e[ROLL_MEMO];
};

/* One lookup's state: the cell along ds (its nodes' samples and shifts), its Hermite
 * weights (those of the slopes times the node step h, bh and dbh), the roll, the memo. */
struct roll_at {
    const struct contact_roll *r;
    const struct contact_roll_sample *n0, *n1;
    double shift0, shift1;
    size_t i;
    double ds, dphi, cos_dphi, sin_dphi, on_ds, fu, b[4], db[4], bh[4], dbh[4];
    struct roll_memo *memo;
};

/* The Hermite combination along ds (weights w, the slopes' times h) of a node field f0,
 * f1 and its ds slope. */
static double along_ds(const double *w, double f0, double fs0, double f1, double fs1)
{
    return w[0] * f0 + w[1] * fs0 + w[2] * f1 + w[3] * fs1;
}

/* The exact sample j without its ds derivatives (Gs, Gxs NAN); returns 0 where the
 * wheel is not over x_j at either node. */
static int exact_values(const struct roll_at *a, size_t j, struct exact_sample *e)
{
    const struct contact_roll *r = a->r;
    if (isnan(a->n0[j].w) || isnan(a->n1[j].w))
        return 0;
    struct contact_roll_fields n0, n1;
    double x = r->x[j], zr = r->z_rail[j], sr = r->slope_rail[j], p = a->dphi;
    contact_roll_fields_of(&a->n0[j], x - a->shift0, zr, sr, &n0);
    contact_roll_fields_of(&a->n1[j], x - a->shift1, zr, sr, &n1);
    double g = along_ds(a->bh, n0.g, n0.gs, n1.g, n1.gs);
    double gx = along_ds(a->bh, n0.gx, n0.gxs, n1.gx, n1.gxs);
    e->A = along_ds(a->bh, n0.a, n0.as, n1.a, n1.as);
    e->Ax = along_ds(a->bh, n0.ax, n0.axs, n1.ax, n1.axs);
    e->G = g + p * e->A;
    e->Gx = gx + p * e->Ax;
    e->Gs = e->Gxs = NAN;
    return 1;
}

/* Its ds derivatives. */
static void exact_slopes(const struct roll_at *a, size_t j, struct exact_sample *e)
{
    const struct contact_roll *r = a->r;
    struct contact_roll_fields n0, n1;
    double x = r->x[j], zr = r->z_rail[j], sr = r->slope_rail[j], h = r->ds_step_m, p = a->dphi;
    contact_roll_fields_of(&a->n0[j], x - a->shift0, zr, sr, &n0);
    contact_roll_fields_of(&a->n1[j], x - a->shift1, zr, sr, &n1);
    double gs = along_ds(a->dbh, n0.g, n0.gs, n1.g, n1.gs) / h;
    double gxs = along_ds(a->dbh, n0.gx, n0.gxs, n1.gx, n1.gxs) / h;
    double as = along_ds(a->dbh, n0.a, n0.as, n1.a, n1.as) / h;
    double axs = along_ds(a->dbh, n0.ax, n0.axs, n1.ax, n1.axs) / h;
    e->Gs = a->on_ds * (gs + p * as);
    e->Gxs = a->on_ds * (gxs + p * axs);
}

/* The exact sample j, its ds derivatives too when full (the searches need them at the
 * extremum only); returns 0 where the wheel is not over x_j at either node. */
static inline int exact_at(const struct roll_at *a, size_t j, int full, struct exact_sample *e)
{
    struct roll_memo *m = a->memo;
    size_t k = j % ROLL_MEMO;
    if (m->j[k] != j) {
        m->j[k] = j;
        m->over[k] = exact_values(a, j, &m->e[k]);
        m->full[k] = 0;
    }
    if (full && m->over[k] && !m->full[k]) {
        exact_slopes(a, j, &m->e[k]);
        m->full[k] = 1;
    }
    *e = m->e[k];
    return m->over[k];
}

/* G at sample j alone, the same bits as exact_at's (read from the memo where it holds j);
 * returns 0 where the wheel is not over x_j at either node. */
static int exact_gap(const struct roll_at *a, size_t j, double *G)
{
    const struct roll_memo *m = a->memo;
    size_t k = j % ROLL_MEMO;
    if (m->j[k] == j) {
        *G = m->e[k].G;
        return m->over[k];
    }
    if (isnan(a->n0[j].w) || isnan(a->n1[j].w))
        return 0;
    const struct contact_roll *r = a->r;
    struct contact_roll_fields n0, n1;
    double x = r->x[j], zr = r->z_rail[j];
    contact_roll_gap_arm(&a->n0[j], x - a->shift0, zr, &n0);
    contact_roll_gap_arm(&a->n1[j], x - a->shift1, zr, &n1);
    double g = along_ds(a->bh, n0.g, n0.gs, n1.g, n1.gs), A = along_ds(a->bh, n0.a, n0.as, n1.a, n1.as);
    *G = g + a->dphi * A;
    return 1;
}

/* A stationary point of the cubic in x on [x_j, x_j+1] from its end samples e0, e1: a
 * minimum (sense +1) or a maximum (-1), at fraction *t; dG/dt = alpha t^2 + beta t +
 * gamma. Returns 0 if there is none in the interval. */
static int stationary(const struct exact_sample *e0, const struct exact_sample *e1, double h, int sense,
                      double *t)
{
    double alpha = 6 * e0->G + 3 * h * e0->Gx - 6 * e1->G + 3 * h * e1->Gx;
    double beta = -6 * e0->G - 4 * h * e0->Gx + 6 * e1->G - 2 * h * e1->Gx, gamma = h * e0->Gx;
    double roots[2];
    int n = 0;
    if (fabs(alpha) <= 1e-12 * (fabs(beta) + fabs(gamma))) {
        if (beta != 0)
            roots[n++] = -gamma / beta;
    } else {
        double disc = beta * beta - 4 * alpha * gamma;
        if (disc >= 0) {
            double q = -0.5 * (beta + copysign(sqrt(disc), beta));
            roots[n++] = q / alpha;
            if (q != 0)
                roots[n++] = gamma / q;
        }
    }
    for (int k = 0; k < n; k++)
        if (roots[k] >= 0 && roots[k] <= 1 && sense * (2 * alpha * roots[k] + beta) > 0) {
            *t = roots[k];
            return 1;
        }
    return 0;
}

/* A stationary (or edge) point of G: where, its value and derivatives. */
struct stat_point {
    double x, G, Gs, Gp, Gxx, Gxs, Gxp, t;
    size_t j;
    int interior;
};

static void cubic_at(const struct exact_sample *e0, const struct exact_sample *e1, double h, double t,
                     struct stat_point *sp)
{
    double b[4], db[4], d2[4] = {12 * t - 6, 6 * t - 4, 6 - 12 * t, 6 * t - 2};
    profile_hermite_basis(t, b, db);
#define RQ_H(w, f, fx) (w[0] * e0->f + w[1] * h * e0->fx + w[2] * e1->f + w[3] * h * e1->fx)
    sp->G = RQ_H(b, G, Gx);
    sp->Gs = RQ_H(b, Gs, Gxs);
    sp->Gp = RQ_H(b, A, Ax);
    sp->Gxx = RQ_H(d2, G, Gx) / (h * h);
    sp->Gxs = RQ_H(db, Gs, Gxs) / h;
    sp->Gxp = RQ_H(db, A, Ax) / h;
#undef RQ_H
}

/* The exact local minimum (sense +1) or maximum (-1) of G nearest sample j: downhill
 * (uphill) along the exact slopes to the interval where the slope changes sign and the
 * stationary point there; an edge of the window or of the wheel reached first is the
 * point itself (its derivatives those at fixed x). */
static void local_extremum(const struct roll_at *a, size_t j, int sense, struct stat_point *sp)
{
    const struct contact_roll *r = a->r;
    struct exact_sample e0, e1;
    memset(sp, 0, sizeof *sp);
    if (!exact_at(a, j, 0, &e0)) {
        sp->G = NAN;
        return;
    }
    int dir = sense * e0.Gx < 0 ? 1 : -1;
    for (;;) {
        if ((dir < 0 && j == 0) || (dir > 0 && j + 1 >= r->nx))
            break;
        size_t k = dir > 0 ? j + 1 : j - 1;
        if (!exact_at(a, k, 0, &e1))
            break;
        const struct exact_sample *lo = dir > 0 ? &e0 : &e1, *hi = dir > 0 ? &e1 : &e0;
        size_t jl = dir > 0 ? j : k;
        double t, h = r->x[jl + 1] - r->x[jl];
        if (stationary(lo, hi, h, sense, &t)) {
            exact_at(a, jl, 1, &e0);
            exact_at(a, jl + 1, 1, &e1);
            cubic_at(&e0, &e1, h, t, sp);
            sp->j = jl;
            sp->t = t;
            sp->x = r->x[jl] + t * h;
            sp->interior = 1;
            return;
        }
        if (dir * sense * e1.Gx >= 0)
            break;   /* the slope turned at the sample itself */
        j = k;
        e0 = e1;
    }
    exact_at(a, j, 1, &e0);
    sp->G = e0.G;
    sp->Gs = e0.Gs;
    sp->Gp = e0.A;
    sp->j = j;
    sp->x = r->x[j];
}

/* The contact point at a minimum of G (contact.h's fields): the angle that of the
 * rail's slope there (the common tangent), C1 in x by the rail's cubic; the point's
 * motion dx/dp = -G_xp / G_xx carries the angle and C. slope: the rail's slope there
 * and its derivatives in (ds, dphi). */
static void point_of(const struct roll_at *a, const struct stat_point *sp, struct contact_point *pt,
                     double slope[3])
{
    const struct contact_roll *r = a->r;
    size_t k = sp->j + 1 < r->nx ? sp->j : sp->j - 1;
    double t = sp->j + 1 < r->nx ? sp->t : 1.0, h = r->x[k + 1] - r->x[k], b[4], db[4];
    double d2[4] = {12 * t - 6, 6 * t - 4, 6 - 12 * t, 6 * t - 2};
    profile_hermite_basis(t, b, db);
    const double *z = r->z_rail, *sl = r->slope_rail;
#define RQ_H(w) (w[0] * z[k] + w[1] * h * sl[k] + w[2] * z[k + 1] + w[3] * h * sl[k + 1])
    double zr = RQ_H(b), s = RQ_H(db) / h, s_x = RQ_H(d2) / (h * h);
#undef RQ_H
    double dx_ds = 0, dx_dp = 0, q = 1.0 + s * s;
    if (sp->interior && sp->Gxx > 0) {
        dx_ds = -sp->Gxs / sp->Gxx;
        dx_dp = -sp->Gxp / sp->Gxx;
    }
    slope[0] = s;
    slope[1] = s_x * dx_ds;
    slope[2] = s_x * dx_dp;
    double cc = r->cos_cant, sn = r->sin_cant;
    *pt = (struct contact_point){
        .gap0_m = sp->G,
        .dgap0_dds = sp->Gs,
        .dgap0_ddphi = sp->Gp,
        .angle_rad = atan(s),
        .cos_angle = 1.0 / sqrt(q),
        .dangle_dds = s_x / q * dx_ds,
        .dcos_dds = -s / (q * sqrt(q)) * s_x * dx_ds,
        .dcos_ddphi = -s / (q * sqrt(q)) * s_x * dx_dp,
        .x_m = sp->x,
        .z_m = zr,
        .s_rail_m = cc * sp->x + sn * zr,
        .z_rail_m = -sn * sp->x + cc * zr,
    };
    /* the turned wheel's point (uw, zw) back in the wheel's frame: its rolling radius */
    double uw = sp->x - r->offset_m - a->ds, zw = sp->G + zr;
    pt->radius_m = r->radius_m - (-a->sin_dphi * uw + a->cos_dphi * zw);
}

/* The second point: hi faded by its ridge's height above it and by its angle's distance
 * from the flange zone's (choose's first part, all the overlap law's lookup needs). */
static void second_of(const struct contact_point *hi, const struct stat_point *ridge, double zone_rad,
                      struct contact_point *sec)
{
    *sec = *hi;
    double h = ridge->G - hi->gap0_m, dh[2] = {ridge->Gs - hi->dgap0_dds, ridge->Gp - hi->dgap0_ddphi};
    double df_r, df_z, da = hi->angle_rad - zone_rad;
    sec->gap0_m += contact_fade(h, CONTACT_RIDGE_M, CONTACT_RIDGE_M, &df_r) +
                   contact_fade(fabs(da), CONTACT_ZONE_FADE_RAD, CONTACT_ZONE_FADE_M, &df_z);
    sec->dgap0_dds += df_r * dh[0] + df_z * (da < 0 ? -1.0 : 1.0) * hi->dangle_dds;
    sec->dgap0_ddphi += df_r * dh[1];
}

/* The main point (the closer) and the second (the farther, faded by its ridge and the
 * flange-zone angle; sl_lo, sl_hi their slopes with derivatives, point_of); while the
 * ridge is low the main point is their C1 smooth minimum min(a, b) - q^2 / (4 k), q =
 * max(k - |a - b|, 0): one conformal patch whose point passes from one valley to the
 * other while their gaps differ by less than k, instead of jumping where they are
 * equal. Their gap difference changes by |tan a_hi - tan a_lo| per metre of lateral
 * shift, so k = CONTACT_MERGE_DS_M |tan a_hi - tan a_lo| psi spreads the passage over
 * that much lateral shift; psi = h / (h + CONTACT_MERGE_BIRTH_M) (1 - h /
 * CONTACT_RIDGE_M)^2, h the ridge's height above the second point, is 0 when a valley
 * is born or dies (h = 0, so the main point does not jump) and once the ridge is high
 * (two separate contacts). */
static void choose(const struct contact_point *lo, const struct contact_point *hi, const double sl_lo[3],
                   const double sl_hi[3], const struct stat_point *ridge, double zone_rad,
                   struct contact_point *m, struct contact_point *sec)
{
    *m = *lo;
    second_of(hi, ridge, zone_rad, sec);
    double h = ridge->G - hi->gap0_m, dh[2] = {ridge->Gs - hi->dgap0_dds, ridge->Gp - hi->dgap0_ddphi};
    double rr = h / CONTACT_RIDGE_M, b = CONTACT_MERGE_BIRTH_M;
    if (!(h > 0) || !(rr < 1))
        return;
    double ds_sl = sl_hi[0] - sl_lo[0], sg = ds_sl < 0 ? -1.0 : 1.0;
    double psi = h / (h + b) * (1 - rr) * (1 - rr);
    double dpsi_dh = b / ((h + b) * (h + b)) * (1 - rr) * (1 - rr) - h / (h + b) * 2 * (1 - rr) / CONTACT_RIDGE_M;
    double k = CONTACT_MERGE_DS_M * fabs(ds_sl) * psi, q;
    int capped = k > CONTACT_MERGE_MAX_M;
    if (capped)
        k = CONTACT_MERGE_MAX_M;
    q = k - (hi->gap0_m - lo->gap0_m);
    if (!(q > 0) || !(k > 0))
        return;
    double w = q / (2 * k), ds_dk = -q * (2 * k - q) / (4 * k * k);
    double gk[2], gw[2];
    double dlo[2] = {lo->dgap0_dds, lo->dgap0_ddphi}, dhi[2] = {hi->dgap0_dds, hi->dgap0_ddphi};
    for (int p = 0; p < 2; p++) {
        gk[p] = capped ? 0.0
                       : CONTACT_MERGE_DS_M * (sg * (sl_hi[1 + p] - sl_lo[1 + p]) * psi + fabs(ds_sl) * dpsi_dh * dh[p]);
        gw[p] = (gk[p] - (dhi[p] - dlo[p])) / (2 * k) - q * gk[p] / (2 * k * k);
    }
    double v = 1.0 - w;
#define RQ_MIX(fl) m->fl = v * lo->fl + w * hi->fl;
    RQ_POINT_FIELDS(RQ_MIX)
#undef RQ_MIX
    m->gap0_m = lo->gap0_m - q * q / (4 * k);
    m->dgap0_dds = v * dlo[0] + w * dhi[0] + ds_dk * gk[0];
    m->dgap0_ddphi = v * dlo[1] + w * dhi[1] + ds_dk * gk[1];
    m->dcos_dds += (hi->cos_angle - lo->cos_angle) * gw[0];
    m->dcos_ddphi += (hi->cos_angle - lo->cos_angle) * gw[1];
    m->dangle_dds += (hi->angle_rad - lo->angle_rad) * gw[0];
}

/* The lowest minimum of the cubics within CONTACT_ROLL_NEAR samples of the minimum *sp
 * found by the downhill search, in its place: the profiles' cubics leave shallow
 * minima a fraction of a sample apart (on the flange flank against the gauge corner
 * two 0.17 mm apart, 2.4 um below the samples), and a search that stops in the upper
 * one makes the closest gap jump by the difference as the lower one takes over. */
#define CONTACT_ROLL_NEAR 3
static void deepest_near(const struct roll_at *a, struct stat_point *sp)
{
    const struct contact_roll *r = a->r;
    if (!sp->interior)
        return;
    size_t from = sp->j > CONTACT_ROLL_NEAR ? sp->j - CONTACT_ROLL_NEAR : 0;
    size_t to = sp->j + CONTACT_ROLL_NEAR + 1 < r->nx ? sp->j + CONTACT_ROLL_NEAR : r->nx - 1;
    struct exact_sample e0, e1;
    int have = exact_at(a, from, 0, &e0);
    for (size_t k = from; k < to; k++) {
        int next = exact_at(a, k + 1, 0, &e1);
        double t;
        /* only a bracketed minimum (slope - to +): a cubic with steep end slopes of one
         * sign can dip far below both samples, which no profile does */
        if (have && next && k != sp->j && e0.Gx < 0 && e1.Gx > 0 &&
            stationary(&e0, &e1, r->x[k + 1] - r->x[k], 1, &t)) {
            struct stat_point c = {0};
            struct exact_sample f0, f1;
            exact_at(a, k, 1, &f0);
            exact_at(a, k + 1, 1, &f1);
            cubic_at(&f0, &f1, r->x[k + 1] - r->x[k], t, &c);
            if (c.G < sp->G) {
                c.j = k;
                c.t = t;
                c.x = r->x[k] + t * (r->x[k + 1] - r->x[k]);
                c.interior = 1;
                *sp = c;
            }
        }
        e0 = e1;
        have = next;
    }
}

/* The normal overlap n(x) = -(G(x) + dz) C(x) of the overlap law (contact.h), C the cosine
 * of the rail's slope: its x slope and curvature at fraction t of cell k (0: the wheel is
 * not over both samples). n is C1 within a cell; across a sample its slope may jump (the
 * rail's cubic is C1, so its curvature is not continuous). */
static int overlap_slopes(const struct roll_at *a, size_t k, double t, double dz, double *nx, double *nxx)
{
    const struct contact_roll *r = a->r;
    struct exact_sample e0, e1;
    if (k + 1 >= r->nx || !exact_at(a, k, 0, &e0) || !exact_at(a, k + 1, 0, &e1))
        return 0;
    double h = r->x[k + 1] - r->x[k], b[4], db[4], d2[4] = {12 * t - 6, 6 * t - 4, 6 - 12 * t, 6 * t - 2};
    static const double d3[4] = {12, 6, -12, 6};
    profile_hermite_basis(t, b, db);
    const double *z = r->z_rail, *sl = r->slope_rail;
#define RQ_G(w) (w[0] * e0.G + w[1] * h * e0.Gx + w[2] * e1.G + w[3] * h * e1.Gx)
#define RQ_R(w) (w[0] * z[k] + w[1] * h * sl[k] + w[2] * z[k + 1] + w[3] * h * sl[k + 1])
    double G = RQ_G(b), Gx = RQ_G(db) / h, Gxx = RQ_G(d2) / (h * h);
    double s = RQ_R(db) / h, sx = RQ_R(d2) / (h * h), sxx = RQ_R(d3) / (h * h * h);
#undef RQ_G
#undef RQ_R
    double q = 1 + s * s, C = 1 / sqrt(q), C3 = C / q, C5 = C3 / q;
    double Cx = -s * sx * C3, Cxx = -(sx * sx + s * sxx) * C3 + 3 * s * s * sx * sx * C5;
    *nx = -(Gx * C + (G + dz) * Cx);
    *nxx = -(Gxx * C + 2 * Gx * Cx + (G + dz) * Cxx);
    return 1;
}

/* Valley *sp moved to the maximum of n nearby by Newton's steps on the cells' cubics (at
 * most OVERLAP_NEWTON): a stationary point, or a sample where n's slope turns from rising
 * to falling (a kink: the point stays there). Either way the penetration's gradient is
 * n's partial derivatives at the point (the envelope theorem): -G_s C, -C, -G_p C, the
 * force along the rail's normal and exactly a potential's. */
#define OVERLAP_NEWTON 12
static void overlap_refine(const struct roll_at *a, double dz, struct stat_point *sp)
{
    const struct contact_roll *r = a->r;
    if (!sp->interior || !isfinite(dz))
        return;
    size_t k = sp->j;
    double t = sp->t, nx, nxx;
    for (int it = 0; it < OVERLAP_NEWTON && overlap_slopes(a, k, t, dz, &nx, &nxx); it++) {
        if (!(nxx < 0))
            break;   /* no maximum of n here: the point stays */
        double h = r->x[k + 1] - r->x[k], dx = -nx / nxx, tn = t + dx / h, nx2, nxx2;
        if (tn < 0) {   /* on into the cell before, if n still rises there */
            if (k > 0 && overlap_slopes(a, k - 1, 1.0, dz, &nx2, &nxx2) && nx2 < 0) {
                k--;
                t = 1.0;
                continue;
            }
            t = 0.0;
            break;
        }
        if (tn > 1) {
            if (overlap_slopes(a, k + 1, 0.0, dz, &nx2, &nxx2) && nx2 > 0) {
                k++;
                t = 0.0;
                continue;
            }
            t = 1.0;
            break;
        }
        t = tn;
        if (fabs(dx) < 1e-13)
            break;
    }
    struct exact_sample e0, e1;
    exact_at(a, k, 1, &e0);
    exact_at(a, k + 1, 1, &e1);
    double h = r->x[k + 1] - r->x[k];
    cubic_at(&e0, &e1, h, t, sp);
    sp->j = k;
    sp->t = t;
    sp->x = r->x[k] + t * h;
    sp->interior = 1;
}

/* The sample of the largest normal overlap n_j = -(G_j + dz) C_j in the basin of the valley
 * at sample j0: outward from j0 while the wheel overlaps the rail (G_j + dz < 0), never
 * beyond samples lo and hi (the ridge to the other valley, or the ends). n's maximum
 * over the basin is continuous where the valleys of G are born or die; theirs is not.
 * A block of the scan over which G rises strictly the way the walk goes
 * (contact_roll_scan_rises) is passed over to its far end when even its largest cosine
 * times the overlap at its near end, j's, is below the best: none of its samples can be
 * better, and if the overlap ends inside, it has ended at the far end too (the bound
 * holds for the computed values: the scan's trend keeps G's rise beyond its rounding,
 * and rounding is monotone). So the sample found is the full walk's bit for bit
 * (test_contact_roll.c compares the lookups with the full scan's). */
static size_t basin_best(const struct roll_at *a, const struct contact_roll_scan *scan, size_t j0, size_t lo,
                         size_t hi, double dz)
{
    const struct contact_roll *r = a->r;
    size_t best = j0;
    double nbest = -INFINITY;
    for (int dir = -1; dir <= 1; dir += 2)
        for (size_t j = j0;;) {
            double G, sec_min;
            if (!exact_gap(a, j, &G) || (j != j0 && !(G + dz < 0)))
                break;
            double n = -(G + dz) / r->sec_rail[j];
            if (n > nbest) {
                nbest = n;
                best = j;
            }
            if ((dir < 0 && j <= lo) || (dir > 0 && j >= hi))
                break;
            /* (only a block's first sample can begin one: no call for the others) */
            size_t to = j % CONTACT_ROLL_BLOCK ? j : contact_roll_scan_rises(scan, j, dir, &sec_min);
            if (to != j && nbest > 0 && -(G + dz) / sec_min < nbest * (1 - 1e-12)) {
                if ((dir < 0 && to < lo) || (dir > 0 && to > hi))
                    break;   /* the walk would have ended inside, at lo or hi */
                j = to;
                continue;
            }
            j += (size_t)dir;
        }
    return best;
}

/* Valley *sp moved to the maximum of n in its basin (basin_best, overlap_refine). */
static void overlap_point_of(const struct roll_at *a, const struct contact_roll_scan *scan, double dz, size_t lo,
                             size_t hi, struct stat_point *sp)
{
    const struct contact_roll *r = a->r;
    if (!sp->interior)
        return;
    size_t j0 = sp->t < 0.5 ? sp->j : sp->j + 1, best = basin_best(a, scan, j0, lo, hi, dz);
    if (best != j0) {
        sp->j = best + 1 < r->nx ? best : best - 1;
        sp->t = best + 1 < r->nx ? 0.0 : 1.0;
    }
    overlap_refine(a, dz, sp);
}

/* The main point: the lowest exact minimum of the valleys; the second: the lowest other
 * (more than two samples away), with the highest sample between them as the start of the
 * ridge's search (*jr). A sample's rank is not its valley's: the cubic between samples
 * dips up to step^2 |G''| / 8 (2 um on the flange root) below them. */
static int exact_valleys(const struct roll_at *a, struct contact_roll_scan *scan, struct stat_point *p1,
                         struct stat_point *p2, size_t *jr)
{
    const struct contact_roll *r = a->r;
    size_t j[CONTACT_ROLL_MAX_VALLEYS], n = contact_roll_scan_valleys(scan, j), best = n, next = n;
    struct stat_point v[CONTACT_ROLL_MAX_VALLEYS];
    for (size_t i = 0; i < n; i++) {
        local_extremum(a, j[i], 1, &v[i]);
        deepest_near(a, &v[i]);
        if (!isnan(v[i].G) && (best == n || v[i].G < v[best].G))
            best = i;
    }
    if (best == n)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (i != best && !isnan(v[i].G) && (v[i].j > v[best].j + 2 || v[best].j > v[i].j + 2) &&
            (next == n || v[i].G < v[next].G))
            next = i;
    *p1 = v[best];
    *jr = r->nx;
    if (next == n)
        return 1;
    *p2 = v[next];
    size_t lo = p1->j < p2->j ? p1->j : p2->j, hi = p1->j < p2->j ? p2->j : p1->j;
    *jr = contact_roll_scan_ridge(scan, lo, hi);
    return *jr < r->nx ? 2 : 1;
}

/* The lookup's state at (ds, dphi): every field set (no zeroing: the lookup is called at
 * every right-hand side); *cds set when ds lies outside the nodes. */
static void roll_at_start(struct roll_at *a, const struct contact_roll *r, double ds_m, double dphi_rad,
                          struct roll_memo *memo, int *cds)
{
    double fu;
    a->r = r;
    a->dphi = isfinite(dphi_rad) ? dphi_rad : 0.0;
    a->cos_dphi = cos(a->dphi);
    a->sin_dphi = sin(a->dphi);
    a->i = contact_cell_of(ds_m, r->ds_min_m, r->ds_step_m, r->n_ds, &fu, cds);
    a->ds = r->ds_min_m + ((double)a->i + fu) * r->ds_step_m;
    contact_roll_cell(r, a->i);
    a->n0 = &r->node[a->i * r->nx];
    a->n1 = a->n0 + r->nx;
    a->shift0 = contact_roll_shift(r, a->i);
    a->shift1 = contact_roll_shift(r, a->i + 1);
    a->on_ds = *cds ? 0.0 : 1.0;
    a->fu = fu;
    profile_hermite_basis(fu, a->b, a->db);
    for (int k = 0; k < 4; k++) {
        a->bh[k] = k % 2 ? a->b[k] * r->ds_step_m : a->b[k];
        a->dbh[k] = k % 2 ? a->db[k] * r->ds_step_m : a->db[k];
    }
    for (int k = 0; k < ROLL_MEMO; k++)
        memo->j[k] = SIZE_MAX;
    a->memo = memo;
}

/* The lookup; under the overlap law with dz finite (dz - gap_ref of contact_point_delta)
 * the valleys moved to the maxima of the normal overlap (overlap_refine). */
static int roll_lookup(const struct contact_roll *r, double flange_zone_rad, double ds_m,
                       double dphi_rad, double dz, struct contact_geometry *g)
{
    int cds = 0;
    struct contact_roll_scan scan;
    struct roll_memo memo;
    struct roll_at a;
    roll_at_start(&a, r, ds_m, dphi_rad, &memo, &cds);
    contact_roll_scan_start(&scan, r, a.i, a.b, a.dphi);
    struct contact_point m, sec;
    struct stat_point p1 = {0}, p2 = {0}, ridge;
    size_t jr = 0;
    g->valleys = (struct contact_valleys){0};
    int found = exact_valleys(&a, &scan, &p1, &p2, &jr), two = 0;
    int refine = r->valley_law == CONTACT_VALLEY_OVERLAP && isfinite(dz);
    double sl1[3], sl2[3];
    contact_point_none(&m);
    contact_point_none(&sec);
    if (found && !refine)
        point_of(&a, &p1, &m, sl1);
    if (found == 2) {
        local_extremum(&a, jr, -1, &ridge);
        /* two valleys with a ridge between them */
        if (ridge.G > fmax(p1.G, p2.G)) {
            struct contact_point hi, lo = m;
            point_of(&a, &p2, &hi, sl2);
            two = 1;
            if (!refine) {
                choose(&lo, &hi, sl1, sl2, &ridge, flange_zone_rad, &m, &sec);
            } else {
                /* the valleys, which contact_table_lookup_at mixes into the main and the
                 * second point (so m and sec stay none here: that work would be lost) */
                double sl[3];
                int left = p1.j < p2.j;
                second_of(&hi, &ridge, flange_zone_rad, &sec);
                g->valleys = (struct contact_valleys){
                    .two = 1, .fade_m = sec.gap0_m - hi.gap0_m,
                    .dfade_dds = sec.dgap0_dds - hi.dgap0_dds,
                    .dfade_ddphi = sec.dgap0_ddphi - hi.dgap0_ddphi};
                contact_point_none(&sec);
                overlap_point_of(&a, &scan, dz, left ? 0 : jr, left ? jr : r->nx - 1, &p1);
                overlap_point_of(&a, &scan, dz, left ? jr : 0, left ? r->nx - 1 : jr, &p2);
                point_of(&a, &p1, &g->valleys.v[0], sl);
                point_of(&a, &p2, &g->valleys.v[1], sl);
            }
        }
    }
    if (found && !two && refine) {
        double sl[3];
        overlap_point_of(&a, &scan, dz, 0, r->nx - 1, &p1);
        point_of(&a, &p1, &m, sl);
    }
    /* every field of *g set (the nodes are the tables' only) */
    g->node_main = (struct contact_node){0};
    g->node_second = (struct contact_node){0};
    contact_point_set_main(g, &m);
    g->second = sec;
    contact_point_classify(&m, &sec, flange_zone_rad, &g->tread, &g->flange);
    return cds ? CONTACT_CLAMPED_DS : 0;
}

int contact_roll_lookup(const struct contact_roll *r, double flange_zone_rad, double ds_m,
                        double dphi_rad, double dz_m, struct contact_geometry *g)
{
    return roll_lookup(r, flange_zone_rad, ds_m, dphi_rad, dz_m, g);
}
