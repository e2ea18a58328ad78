/* contact_roll.h — the contact of a one-row table (contact.h) at any relative roll.
 *
 * Why: on S1002 / 60E1 the gap between the profiles is nearly flat across the tread
 * (the crown and the gauge shoulder 10 mm apart, 20-60 um apart in height), so a roll
 * of the wheel relative to its rail of 0.5-2 mrad moves the closest point from one to
 * the other, and a valley of the gap that does not exist at zero roll can take the
 * load (a valley born by the roll). A table over (ds, dphi) interpolated across that
 * overshoots; the closest points of zero roll turned to first order miss the valleys
 * born by the roll (20 um of gap at 3 mrad against a 61 um static approach).
 *
 * What: for each ds node, the gap profile over the rail, g(x) = z_w(u) - z_r(x) with
 * u = x - offset - ds (pair frame, cant included), and the moment arm A(x) = u + z_w
 * z_w'(u) of a wheel point turned by dphi about the tape circle (it moves to (u - z_w
 * dphi, z_w + u dphi): the turned wheel's height over x is z_w + A dphi, its error
 * dphi^2 z / 2 below 0.05 um at 10 mrad on the tread), sampled every
 * CONTACT_ROLL_STEP_M with their x, ds and cross derivatives. The rolled gap
 * G(x; ds, dphi) = g + A dphi is then one C1 function, bicubic Hermite in (x, ds) on
 * the samples and nodes. A lookup finds its global minimum over x (the main point) and
 * the lowest other local minimum (the second point) with the ridge between them, each
 * at the exact stationary point of the cubic in x, and differentiates them by the
 * envelope theorem (dV/dp = dG/dp there): the geometry and its derivatives are those
 * of one smooth function at every (ds, dphi), so the normal force stays the gradient
 * of a potential. The two points then make one conformal patch while the ridge is low
 * or two contacts once it is high (contact_roll.c, choose). */
#ifndef RQ_CONTACT_ROLL_H
#define RQ_CONTACT_ROLL_H

#include "contact.h"
#include "profile.h"

/* Lateral sample steps of the gap profiles (m): the cubic Hermite with exact slopes
 * errs by step^4 |G''''| / 384, and over x a profile's curvature grows by (1 + z'^2)^(3/2)
 * (25 times on the flank's 70 degrees). A valley of the gap lies where the wheel's slope
 * is the rail's, so the rail's slope says where the samples must be close: every
 * CONTACT_ROLL_STEP_M where the canted rail is flatter than CONTACT_ROLL_STEEP (the crown),
 * every CONTACT_ROLL_FINE_M elsewhere (the shoulders, the gauge corner and face). At 0.5 mm
 * throughout, the flank valley lay 2.4 um too deep and the closest gap jumped by that much
 * where it took over from the root; so refined, the search is within 1.5 um of the exact
 * geometry up to 3 mrad. */
#define CONTACT_ROLL_STEP_M 0.5e-3
#define CONTACT_ROLL_FINE_M 0.1e-3
#define CONTACT_ROLL_STEEP 0.1
/* The passage of the main point from one valley of the gap to another (contact_roll.c,
 * choose) is spread over CONTACT_MERGE_DS_M of lateral shift: chosen, the 0.1 mm cell
 * of the contact tables that smoothed it before (a crown-to-shoulder exchange on
 * S1002 / 60E1, 0.04 apart in slope, then blends over 4 um of gap, the smooth minimum
 * at most 1 um below the closer valley against the 61 um static approach; shoulder to
 * gauge corner, 0.3 apart, over 30 um, at most 8 um below). A valley born or dying
 * enters the blend over CONTACT_MERGE_BIRTH_M of ridge height (chosen, 1 um). */
#define CONTACT_MERGE_DS_M 0.1e-3
#define CONTACT_MERGE_BIRTH_M 1e-6
/* The smooth minimum lies at most k / 4 below the closer valley: k is capped at
 * CONTACT_MERGE_MAX_M (chosen: 4 um, at most 1 um deeper, against the 61 um static
 * approach), since between the flange root and the flank (0.9 and 2.6 in slope) the
 * uncapped k of 170 um put the closest gap 25 um below both valleys. */
#define CONTACT_MERGE_MAX_M 4e-6
/* Most samples a gap profile may have (a rail head with its margins is ~80 mm: 800). */
#define CONTACT_ROLL_MAX_SAMPLES 1000

/* Node data of one sample: the wheel's height z_w and its first three derivatives in u
 * at u = x_j - shift_i (contact_roll_shift); w = NAN: no wheel over x_j. The gap g, the
 * arm A and their derivatives are derived where they are read (contact_roll_gap_arm,
 * contact_roll_fields) by the expressions that once filled a table of all eight (20 MB
 * at 601 x 517, against 10 MB so): the same bits. */
struct contact_roll_sample {
    double w, w1, w2, w3;
};

/* g = z_w - z_r, its ds slope g_s = -z_w', A = u + z_w z_w' and A_s = -(1 + z_w'^2 +
 * z_w z_w'') (d/ds = -d/du at fixed x), with their x slopes g_x = z_w' - z_r', g_xs =
 * -z_w'', A_x = -A_s, A_xs = -(3 z_w' z_w'' + z_w z_w'''). */
struct contact_roll_fields {
    double g, gs, a, as, gx, gxs, ax, axs;
};

struct contact_roll_block;   /* contact_roll_scan.h */

struct contact_roll {
    double *x;                 /* rail abscissae x_j (pair frame), nx of them */
    size_t nx, n_ds;
    double *z_rail, *slope_rail;         /* per sample */
    double *sec_rail;                    /* per sample: sqrt(1 + slope_rail^2), 1 / the rail's cosine */
    struct contact_roll_sample *node;    /* [i * nx + j]; w = NAN: no wheel over x_j */
    struct contact_roll_block *block;    /* per ds cell, the bounds of its sample blocks */
    double *sec_block;         /* per sample block: the least sec_rail of its samples */
    double offset_m, cant_rad, radius_m, ds_min_m, ds_step_m;
    double cos_cant, sin_cant;           /* of cant_rad, once (every point turns by it) */
    int full_scan;             /* tests only: 1 evaluates every sample (no block skipped) */
    /* The nodes' samples and the cells' blocks are filled on a lookup's first use of a
     * cell (contact_roll_cell): a run meets a few of the 600 ds cells, and filling all
     * of them was 7-11 % of a 2D job. The wheel's copy and its walk for that; per node
     * and per cell, 1 once filled. The same bits as filling all at the build: a node's
     * samples and a cell's blocks are functions of their index alone. */
    struct profile wheel;
    struct profile_walk walk;
    unsigned char *node_ready, *cell_ready;
    enum contact_valley_law valley_law;   /* contact.h */
};

/* The wheel's lateral shift at ds node i: u = x_j - shift at its samples. */
static inline double contact_roll_shift(const struct contact_roll *r, size_t i)
{
    return r->offset_m + r->ds_min_m + (double)i * r->ds_step_m;
}

/* g, g_s, A, A_s of sample n (u = x_j - shift, zr the rail's height at x_j): the four the
 * scan reads (contact_roll_scan.h). */
static inline void contact_roll_gap_arm(const struct contact_roll_sample *n, double u, double zr,
                                        struct contact_roll_fields *f)
{
    f->g = n->w - zr;
    f->gs = -n->w1;
    f->a = u + n->w * n->w1;
    f->as = -(1.0 + n->w1 * n->w1 + n->w * n->w2);
}

/* Every field of sample n (u, zr as contact_roll_gap_arm, sr the rail's slope at x_j). */
static inline void contact_roll_fields_of(const struct contact_roll_sample *n, double u, double zr, double sr,
                                          struct contact_roll_fields *f)
{
    contact_roll_gap_arm(n, u, zr, f);
    f->gx = n->w1 - sr;
    f->gxs = -n->w2;
    f->ax = -f->as;
    f->axs = -(3.0 * n->w1 * n->w2 + n->w * n->w3);
}

/* Every field of sample j of node i. */
static inline void contact_roll_fields(const struct contact_roll *r, size_t i, size_t j,
                                       struct contact_roll_fields *f)
{
    contact_roll_fields_of(&r->node[i * r->nx + j], r->x[j] - contact_roll_shift(r, i), r->z_rail[j],
                           r->slope_rail[j], f);
}

/* Gives the one-row table t (built from wheel and rail, contact.h) its gap profiles:
 * its lookups then search them at the relative roll. Errors return RQ_ERR_RUN and
 * leave t as it was. contact_table_release frees them. */
int contact_table_add_roll(struct contact_table *t, const struct profile *wheel,
                           const struct profile *rail);
void contact_roll_release(struct contact_roll *r);
/* Fills cell i (0 ... n_ds - 2: nodes i and i + 1 and the cell's blocks) if it is not yet:
 * a cache behind a table that is otherwise read only (the program runs one thread). */
void contact_roll_cell(const struct contact_roll *r, size_t i);
/* Fills every cell (tests and benchmarks that read the nodes themselves). */
void contact_roll_fill_all(const struct contact_roll *r);
/* The geometry at (ds, dphi) in the fields of contact.h (main, second, tread, flange),
 * derivatives included; returns CONTACT_CLAMPED_DS when ds lies outside the nodes. Under
 * the overlap law with dz_m finite (the wheel's dz less gap_ref, contact_point_delta) it
 * also fills g->valleys, each moved to its basin's largest normal overlap (which
 * contact_overlap.c mixes); NAN: the plain lookup. */
int contact_roll_lookup(const struct contact_roll *r, double flange_zone_rad, double ds_m,
                        double dphi_rad, double dz_m, struct contact_geometry *g);

#endif
