/* contact_table_point.h — the small operations on one contact point (contact.h) that
 * the table's build (contact_table.c) and its lookup (contact_table_lookup.c) share:
 * the empty point, the main point at the head of a cell, the tread / flange
 * labels, the fade of a second point and the cell of a lookup. Private to the
 * contact table's files. */
#ifndef RQ_CONTACT_TABLE_POINT_H
#define RQ_CONTACT_TABLE_POINT_H

#include "contact.h"

#include <string.h>

/* Contact is sought this far beyond the rail profile's ends (m). */
#define CONTACT_RAIL_MARGIN_M 1e-3

/* No contact point: far open (a penetration -(gap0 + dz) C far below zero). */
static inline void contact_point_none(struct contact_point *pt)
{
    memset(pt, 0, sizeof *pt);
    pt->gap0_m = CONTACT_NO_POINT_GAP_M;
    pt->cos_angle = 1.0;
}

/* The head of struct contact_geometry is a struct contact_point (contact.h). */
#define RQ_POINT_FIELDS(X) X(gap0_m) X(angle_rad) X(s_rail_m) X(z_rail_m) X(radius_m) \
    X(dgap0_dds) X(dangle_dds) X(dgap0_ddphi) X(x_m) X(z_m) X(cos_angle) X(dcos_dds) X(dcos_ddphi)

static inline void contact_point_main(const struct contact_geometry *g, struct contact_point *p)
{
#define RQ_GET(f) p->f = g->f;
    RQ_POINT_FIELDS(RQ_GET)
#undef RQ_GET
}

static inline void contact_point_set_main(struct contact_geometry *g, const struct contact_point *p)
{
#define RQ_SET(f) g->f = p->f;
    RQ_POINT_FIELDS(RQ_SET)
#undef RQ_SET
}

/* tread and flange from the main and second points: the main point is flange from
 * zone_rad up and tread below it, the second point takes the other label (whatever
 * its own angle: contact.h). */
static inline void contact_point_classify(const struct contact_point *m, const struct contact_point *sec,
                            double zone_rad, struct contact_point *tread,
                            struct contact_point *flange)
{
    static const struct contact_point none = {.gap0_m = CONTACT_NO_POINT_GAP_M, .cos_angle = 1.0};
    int fl = m->angle_rad >= zone_rad, two = sec->gap0_m < 0.5 * CONTACT_NO_POINT_GAP_M;
    *tread = fl ? (two ? *sec : none) : *m;
    *flange = fl ? *m : (two ? *sec : none);
}

/* The fade height H (1 - r)^2 / r of a second point for r = x / scale below 1
 * (contact.h): 0 and C1 at r = 1, growing without bound as r -> 0, capped at 1 mm
 * (some ten approaches: the point is off; a bounded value keeps the interpolants from
 * overshooting). Its derivative in x in *dfdx (may be NULL; 0 where capped). */
static inline double contact_fade(double x, double scale, double height, double *dfdx)
{
    double r = x / scale, f = 1e-3, d = 0.0;
    if (!(r < 1)) {
        f = 0.0;
    } else if (r > 1e-9 && height * (1 - r) * (1 - r) / r < 1e-3) {
        f = height * (1 - r) * (1 - r) / r;
        d = -height * (1 - r) * (1 + r) / (r * r) / scale;
    }
    if (dfdx)
        *dfdx = d;
    return f;
}

/* Cell index and fraction of x on a grid (n nodes from x0 by h); *clamped set when x
 * lies outside (or is NaN). */
static inline size_t contact_cell_of(double x, double x0, double h, size_t n, double *frac, int *clamped)
{
    double u = (x - x0) / h, umax = (double)(n - 1);
    *clamped = 0;
    if (!(u >= 0)) {        /* also catches NaN */
        u = 0;
        *clamped = 1;
    } else if (u > umax) {
        u = umax;
        *clamped = 1;
    }
    size_t i = (size_t)u;
    if (i > n - 2)
        i = n - 2;
    *frac = u - (double)i;
    return i;
}

#endif
