/* contact_table_lookup.c — the C1 interpolation of a contact table (contact.h): the
 * node derivatives the bicubic Hermite patches need, computed once after a build
 * (contact_table_lookup_prepare), and the O(1) lookup at (ds, dphi). The build of the
 * cells is contact_table.c's. */
#include "contact.h"
#include "contact_roll.h"
#include "contact_table_point.h"
#include "error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- node derivatives -------------------------------------------------------------- */

/* The fields of one point of a cell (main: the head; second) that the C1 interpolants
 * need, as pointers, and whether it exists. */
struct pview {
    double *gap, *dg[2], *cos, *dc[2], *d2;
    int has;
};

static struct pview view(struct contact_geometry *c, int second)
{
    struct pview v;
    if (second) {
        struct contact_point *p = &c->second;
        v = (struct pview){&p->gap0_m, {&p->dgap0_dds, &p->dgap0_ddphi}, &p->cos_angle,
                           {&p->dcos_dds, &p->dcos_ddphi}, &c->node_second.d2gap0_dds_ddphi,
                           p->gap0_m < CONTACT_NO_POINT_GAP_M};
    } else {
        v = (struct pview){&c->gap0_m, {&c->dgap0_dds, &c->dgap0_ddphi}, &c->cos_angle,
                           {&c->dcos_dds, &c->dcos_ddphi}, &c->node_main.d2gap0_dds_ddphi, 1};
    }
    return v;
}

/* Central difference of field f along a line at k, within the run [a, b) of nodes
 * where the point exists (one-sided at the run's ends, 0 on a single node). */
static double run_diff(double *const *f, size_t a, size_t b, size_t k, double h)
{
    size_t lo = k > a ? k - 1 : k, hi = k + 1 < b ? k + 1 : k;
    return hi > lo ? (*f[hi] - *f[lo]) / ((double)(hi - lo) * h) : 0.0;
}

/* Slopes along one line of cells (dir 0: a row, along ds; 1: a column, along dphi):
 * the monotone node slopes of C (profile_node_slope, the program's one cubic), and
 * for the second point, whose faded gap is no plain envelope, monotone gap slopes too
 * (no overshoot between a faded node and a loaded one; its cross derivative is 0).
 * With cross = 1, the main point's cross derivative of gap0 instead: the central
 * difference along this line of the slope in the other direction. */
static void line_slopes(struct contact_table *t, size_t start, size_t stride, size_t n, int dir,
                        int second, int cross, double *xs, double *vals, double *gaps,
                        double **ptrs)
{
    double h = dir == 0 ? t->ds_step_m : t->dphi_step_rad;
    for (size_t a = 0; a < n;) {
        struct pview v = view(&t->cells[start + a * stride], second);
        if (!v.has) {
            a++;
            continue;
        }
        size_t b = a;
        while (b < n && view(&t->cells[start + b * stride], second).has)
            b++;
        for (size_t k = a; k < b; k++) {
            struct pview w = view(&t->cells[start + k * stride], second);
            xs[k] = (double)k * h;
            vals[k] = *w.cos;
            gaps[k] = *w.gap;
            ptrs[k] = w.dg[1 - dir];
        }
        for (size_t k = a; k < b; k++) {
            struct pview w = view(&t->cells[start + k * stride], second);
            if (cross) {
                *w.d2 += second ? 0.0 : 0.5 * run_diff(ptrs, a, b, k, h);
                continue;
            }
            *w.dc[dir] = b - a >= 2 ? profile_node_slope(xs + a, vals + a, b - a, k - a) : 0.0;
            if (second)
                *w.dg[dir] = b - a >= 2 ? profile_node_slope(xs + a, gaps + a, b - a, k - a) : 0.0;
        }
        a = b;
    }
}

/* Node derivatives of the whole table: the angles' ds slopes (central differences),
 * then the slopes and cross derivatives of line_slopes along every row and column. */
int contact_table_lookup_prepare(struct contact_table *t)
{
    size_t nmax = t->n_ds > t->n_dphi ? t->n_ds : t->n_dphi;
    double *xs = malloc(3 * nmax * sizeof *xs);
    double **ptrs = malloc(nmax * sizeof *ptrs);
    if (!xs || !ptrs) {
        free(xs);
        free(ptrs);
        return error_run("out of memory for the contact table's slopes");
    }
    for (size_t j = 0; j < t->n_dphi; j++) {
        struct contact_geometry *row = t->cells + j * t->n_ds;
        for (size_t i = 0; i < t->n_ds; i++) {
            size_t a = i > 0 ? i - 1 : 0, c = i + 1 < t->n_ds ? i + 1 : i;
            double h = (double)(c - a) * t->ds_step_m;
            row[i].dangle_dds = (row[c].angle_rad - row[a].angle_rad) / h;
            row[i].tread.dangle_dds = (row[c].tread.angle_rad - row[a].tread.angle_rad) / h;
            row[i].flange.dangle_dds = (row[c].flange.angle_rad - row[a].flange.angle_rad) / h;
            row[i].second.dangle_dds = (row[c].second.angle_rad - row[a].second.angle_rad) / h;
            row[i].node_main.d2gap0_dds_ddphi = row[i].node_second.d2gap0_dds_ddphi = 0.0;
        }
    }
    /* one row: the moment arms' slopes along ds (monotone), so that the first-order
     * roll term dphi * arm(ds) of the lookup is smooth between the nodes */
    if (t->n_dphi == 1) {
        for (size_t i = 0; i < t->n_ds; i++) {
            xs[i] = (double)i * t->ds_step_m;
            xs[nmax + i] = t->cells[i].dgap0_ddphi;
        }
        for (size_t i = 0; i < t->n_ds; i++)
            t->cells[i].node_main.d2gap0_dds_ddphi = profile_node_slope(xs, xs + nmax, t->n_ds, i);
    }
    for (int cross = 0; cross <= (t->n_dphi > 1); cross++)
        for (int second = 0; second <= 1; second++) {
            for (size_t j = 0; j < t->n_dphi; j++)
                line_slopes(t, j * t->n_ds, 1, t->n_ds, 0, second, cross, xs, xs + nmax,
                            xs + 2 * nmax, ptrs);
            for (size_t i = 0; i < t->n_ds && t->n_dphi > 1; i++)
                line_slopes(t, i, t->n_ds, t->n_dphi, 1, second, cross, xs, xs + nmax,
                            xs + 2 * nmax, ptrs);
        }
    free(xs);
    free(ptrs);
    return RQ_OK;
}

/* ---- lookup ------------------------------------------------------------------------ */

/* One bicubic Hermite patch (profile_hermite_basis in both directions): corner values
 * f[k], slopes fx[k] (ds), fy[k] (dphi) and cross derivatives fxy[k], corners k =
 * (i,j), (i+1,j), (i,j+1), (i+1,j+1); fractions u, v, steps hx, hy. hy = 0 (a table
 * of one row, dphi = 0): cubic in ds and first order in dphi, v then being dphi
 * itself: f + dphi f_dphi, the rigid turn of the profiles by a small relative roll
 * (the node slopes f_dphi are the moment arms). Returns the value; its derivatives
 * in *dx, *dy. */
static double patch(const double f[4], const double fx[4], const double fy[4],
                    const double fxy[4], double u, double v, double hx, double hy,
                    double *dx, double *dy)
{
    double bu[4], dbu[4], bv[4], dbv[4];
    profile_hermite_basis(u, bu, dbu);
    if (hy > 0) {
        profile_hermite_basis(v, bv, dbv);
    } else {
        bv[0] = 1, bv[1] = bv[2] = bv[3] = 0;
        dbv[0] = dbv[1] = dbv[2] = dbv[3] = 0;
    }
    /* along ds on the two rows (value and dphi-slope lines), then across them */
    double val = 0, ddx = 0, ddy = 0;
    for (int r = 0; r < 2; r++) {
        int k0 = 2 * r, k1 = 2 * r + 1;
        double g = bu[0] * f[k0] + bu[1] * hx * fx[k0] + bu[2] * f[k1] + bu[3] * hx * fx[k1];
        double gx = (dbu[0] * f[k0] + dbu[1] * hx * fx[k0] + dbu[2] * f[k1]
                     + dbu[3] * hx * fx[k1]) / hx;
        double s = bu[0] * fy[k0] + bu[1] * hx * fxy[k0] + bu[2] * fy[k1] + bu[3] * hx * fxy[k1];
        double sx = (dbu[0] * fy[k0] + dbu[1] * hx * fxy[k0] + dbu[2] * fy[k1]
                     + dbu[3] * hx * fxy[k1]) / hx;
        if (!(hy > 0)) {   /* one row: first order in dphi (v is dphi itself here) */
            val = g + v * s;
            ddx = gx + v * sx;
            ddy = s;
            break;
        }
        double wv = bv[2 * r], ws = bv[2 * r + 1] * hy;
        val += wv * g + ws * s;
        ddx += wv * gx + ws * sx;
        ddy += (dbv[2 * r] * g + dbv[2 * r + 1] * hy * s) / hy;
    }
    *dx = ddx;
    *dy = ddy;
    return val;
}

/* Interpolates one point from the four corner points c[k] (with their node data n[k])
 * at fractions fu, fv: on_ds, on_dphi = 0 zero the derivatives across a clamped edge. */
static void interp_point(const struct contact_point *const c[4],
                         const struct contact_node *const nd[4], const struct contact_table *t,
                         double fu, double fv, double on_ds, double on_dphi,
                         struct contact_point *out)
{
    double f[4], fx[4], fy[4], fxy[4], dx, dy;
    double hx = t->ds_step_m, hy = t->n_dphi > 1 ? t->dphi_step_rad : 0.0;
    memset(out, 0, sizeof *out);
    for (int k = 0; k < 4; k++) {
        f[k] = c[k]->gap0_m;
        fx[k] = c[k]->dgap0_dds;
        fy[k] = c[k]->dgap0_ddphi;
        fxy[k] = nd[k]->d2gap0_dds_ddphi;
    }
    out->gap0_m = patch(f, fx, fy, fxy, fu, fv, hx, hy, &dx, &dy);
    out->dgap0_dds = on_ds * dx;
    out->dgap0_ddphi = on_dphi * dy;
    for (int k = 0; k < 4; k++) {
        f[k] = c[k]->cos_angle;
        fx[k] = c[k]->dcos_dds;
        fy[k] = c[k]->dcos_ddphi;
        fxy[k] = 0.0;   /* any shared node value keeps the patches C1 */
    }
    out->cos_angle = patch(f, fx, fy, fxy, fu, fv, hx, hy, &dx, &dy);
    out->dcos_dds = on_ds * dx;
    out->dcos_ddphi = on_dphi * dy;
    double wa = 1.0 - fv, wb = fv;
#define RQ_LIN(fl) (wa * (c[0]->fl + fu * (c[1]->fl - c[0]->fl)) + wb * (c[2]->fl + fu * (c[3]->fl - c[2]->fl)))
    out->angle_rad = RQ_LIN(angle_rad);
    out->s_rail_m = RQ_LIN(s_rail_m);
    out->z_rail_m = RQ_LIN(z_rail_m);
    out->radius_m = RQ_LIN(radius_m);
    out->x_m = RQ_LIN(x_m);
    out->z_m = RQ_LIN(z_m);
#undef RQ_LIN
    out->dangle_dds = on_ds * (wa * (c[1]->angle_rad - c[0]->angle_rad)
                               + wb * (c[3]->angle_rad - c[2]->angle_rad)) / hx;
}

int contact_table_roll_beyond(const struct contact_table *t, double dphi_rad)
{
    return t->n_dphi == 1 && !t->roll && !(fabs(dphi_rad) <= CONTACT_FIRST_ORDER_MAX_RAD);
}

int contact_table_lookup(const struct contact_table *t, double ds_m, double dphi_rad,
                         struct contact_geometry *g)
{
    if (t->roll)
        return contact_roll_lookup(t->roll, t->flange_zone_rad, ds_m, dphi_rad, NAN, g);
    int cds = 0, cdp = 0;
    double fu, fv = 0.0;
    size_t i = contact_cell_of(ds_m, t->ds_min_m, t->ds_step_m, t->n_ds, &fu, &cds), j = 0, dj = 0;
    if (t->n_dphi > 1) {
        j = contact_cell_of(dphi_rad, t->dphi_min_rad, t->dphi_step_rad, t->n_dphi, &fv, &cdp);
        dj = t->n_ds;
    } else {
        fv = isfinite(dphi_rad) ? dphi_rad : 0.0;   /* first order about dphi = 0 */
    }
    const struct contact_geometry *a = t->cells + j * t->n_ds + i;
    const struct contact_geometry *cg[4] = {a, a + 1, a + dj, a + dj + 1};
    struct contact_point pc[4], m;
    const struct contact_point *cp[4];
    const struct contact_node *nd[4];
    for (int k = 0; k < 4; k++) {
        contact_point_main(cg[k], &pc[k]);
        cp[k] = &pc[k];
        nd[k] = &cg[k]->node_main;
    }
    double on_ds = cds ? 0.0 : 1.0, on_dphi = cdp ? 0.0 : 1.0;
    interp_point(cp, nd, t, fu, fv, on_ds, on_dphi, &m);
    memset(g, 0, sizeof *g);
    contact_point_set_main(g, &m);
    /* The second point where any corner has one: a corner without stands in as a
     * point CONTACT_FILL_GAP_M above its main point (flat there), so a second point
     * that is born or dies between two nodes enters or leaves within the cell with a
     * continuous force instead of at its edge. */
    static const struct contact_node flat = {0};
    struct contact_point fill[4];
    int any = 0;
    double xs = 0, zs = 0, as = 0;
    for (int k = 0; k < 4; k++)
        if (cg[k]->second.gap0_m < CONTACT_NO_POINT_GAP_M) {
            any++;
            xs += cg[k]->second.x_m;
            zs += cg[k]->second.z_m;
            as += cg[k]->second.angle_rad;
        }
    for (int k = 0; k < 4; k++) {
        cp[k] = &cg[k]->second;
        nd[k] = &cg[k]->node_second;
        if (any && !(cg[k]->second.gap0_m < CONTACT_NO_POINT_GAP_M)) {
            fill[k] = cg[k]->second;
            fill[k].gap0_m = cg[k]->gap0_m + CONTACT_FILL_GAP_M;
            fill[k].dgap0_dds = fill[k].dgap0_ddphi = fill[k].dcos_dds = fill[k].dcos_ddphi = 0;
            fill[k].cos_angle = 1.0;
            fill[k].x_m = xs / any;
            fill[k].z_m = zs / any;
            fill[k].angle_rad = as / any;
            cp[k] = &fill[k];
            nd[k] = &flat;
        }
    }
    if (any)
        interp_point(cp, nd, t, fu, fv, on_ds, on_dphi, &g->second);
    else
        contact_point_none(&g->second);
    contact_point_classify(&m, &g->second, t->flange_zone_rad, &g->tread, &g->flange);
    return (cds ? CONTACT_CLAMPED_DS : 0) | (cdp ? CONTACT_CLAMPED_DPHI : 0);
}
