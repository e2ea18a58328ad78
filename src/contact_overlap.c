/* contact_overlap.c — the overlap valley law's lookup (contact.h, contact_table_lookup_at):
 * the two valleys that contact_roll.c has moved to their basins' largest normal overlap,
 * mixed into the main and the second point by a smooth maximum and minimum of their
 * penetrations, with the gradients that keep the normal force a potential's. */
#include "contact.h"
#include "contact_roll.h"
#include "contact_table_point.h"

#include <math.h>

/* The smooth maximum max(a, b) + q^2 / (4 k), q = max(k - |a - b|, 0): C1, its gradient
 * (1 - w) grad a + w grad b with *w the weight of b. */
static double smooth_max(double a, double b, double k, double *w)
{
    double q = k - fabs(a - b);
    if (!(q > 0)) {
        *w = a >= b ? 0.0 : 1.0;
        return fmax(a, b);
    }
    *w = a >= b ? q / (2 * k) : 1.0 - q / (2 * k);
    return fmax(a, b) + q * q / (4 * k);
}

/* Point *out of the valleys' fields mixed with weight a on v[0], carrying penetration
 * delta and its gradient dd in (ds, dz, dphi) so that contact_point_delta gives them
 * back: its cosine is -dd[1] (the mixed cosine), its gap -delta / C, no C slope. */
static void overlap_point(const struct contact_valleys *v, double a, double delta, const double dd[3],
                          double gap_ref_m, double dz_m, struct contact_point *out)
{
    const struct contact_point *p0 = &v->v[0], *p1 = &v->v[1];
    double b = 1.0 - a, c = -dd[1];
#define RQ_MIX(fl) out->fl = a * p0->fl + b * p1->fl;
    RQ_POINT_FIELDS(RQ_MIX)
#undef RQ_MIX
    out->cos_angle = c;
    out->gap0_m = -delta / c + gap_ref_m - dz_m;
    out->dgap0_dds = -dd[0] / c;
    out->dgap0_ddphi = -dd[2] / c;
    out->dcos_dds = out->dcos_ddphi = 0.0;
}

int contact_table_lookup_at(const struct contact_table *t, double ds_m, double dphi_rad,
                            double gap_ref_m, double dz_m, struct contact_geometry *g)
{
    if (!t->roll || t->roll->valley_law != CONTACT_VALLEY_OVERLAP)
        return contact_table_lookup(t, ds_m, dphi_rad, g);
    int rc = contact_roll_lookup(t->roll, t->flange_zone_rad, ds_m, dphi_rad, dz_m - gap_ref_m, g);
    struct contact_valleys *v = &g->valleys;
    /* the normal along the rail's normal at each valley's point: no C slope */
    struct contact_point *pts[] = {&g->tread, &g->flange, &g->second, &v->v[0], &v->v[1]};
    for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++)
        pts[i]->dcos_dds = pts[i]->dcos_ddphi = 0.0;
    g->dcos_dds = g->dcos_ddphi = 0.0;
    if (!v->two)
        return rc;
    double d[2], dd[2][3], gap, w;
    for (int i = 0; i < 2; i++)
        d[i] = contact_point_delta(&v->v[i], gap_ref_m, dz_m, &gap, dd[i]);
    /* main: the smooth maximum; second: the smooth minimum d0 + d1 - S less the fade f
     * (a gap in (ds, dphi) alone, so the gradient stays exact) */
    double S = smooth_max(d[0], d[1], CONTACT_OVERLAP_MERGE_M, &w), f = v->fade_m;
    double dm[3], dsec[3];
    for (int k = 0; k < 3; k++) {
        dm[k] = (1 - w) * dd[0][k] + w * dd[1][k];
        dsec[k] = w * dd[0][k] + (1 - w) * dd[1][k];
    }
    dsec[0] -= v->dfade_dds;
    dsec[2] -= v->dfade_ddphi;
    struct contact_point m, sec;
    overlap_point(v, 1 - w, S, dm, gap_ref_m, dz_m, &m);
    overlap_point(v, w, d[0] + d[1] - S - f, dsec, gap_ref_m, dz_m, &sec);
    contact_point_set_main(g, &m);
    g->second = sec;
    contact_point_classify(&m, &sec, t->flange_zone_rad, &g->tread, &g->flange);
    return rc;
}
