/* contact_table_point.h — the small operations on one contact point (contact.h) that
 * the table's build (contact_table.c) and its lookup (contact_table_lookup.c) share:
 * the empty point, the main point at the head of a cell, and the tread / flange
 * labels. Private to those two files. */
#ifndef RQ_CONTACT_TABLE_POINT_H
#define RQ_CONTACT_TABLE_POINT_H

#include "contact.h"

#include <string.h>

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

#endif
