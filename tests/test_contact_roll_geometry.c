/* test_contact_roll_geometry.c — the contact at a relative roll of wheel and rail
 * (test_contact.c has Hertz, friction, the cone-and-flange and S1002 tables;
 * test_contact_roll.c the scan of the gap profiles): the S1002 / 60E1 table over ds and
 * relative roll against a brute-force closest point off its nodes, d gap0/d dphi the
 * moment arm, C1 across the dphi nodes, and 2 mrad taking the contact from the crown to
 * the gauge shoulder; the one-row table's first order in dphi against the exact
 * geometry, its bound, and the gap-profile search (contact_roll.h) within microns of
 * the exact geometry, C1 and continuous through the flange root; and contact_zone_share,
 * the flange bristles' share of a point's load, C1 across its band. */
#include "contact.h"
#include "contact_roll.h"
#include "error.h"
#include "tap.h"

/* ---- relative roll -------------------------------------------------------------- */

/* Brute-force closest point of the wheel (rolled dphi about its tape circle, at
 * offset + ds) over the canted rail, on a 1 um grid: its gap, abscissa and the rail's
 * slope there. gap_at (when not NULL) receives the gap at abscissa x_probe. */
static double direct_min(const struct profile *wheel, const struct profile *rail_c, double offset,
                         double ds, double dphi, double *x_min, double *slope, double x_probe,
                         double *gap_at)
{
    struct profile w;
    double gmin = INFINITY, shift = offset + ds;
    if (profile_rotated(&w, wheel, dphi) != 0)
        return NAN;
    double lo = fmax(rail_c->s_m[0], w.s_m[0] + shift), hi = fmin(rail_c->s_m[rail_c->n - 1],
                                                                  w.s_m[w.n - 1] + shift);
    for (double x = lo; x <= hi; x += 1e-6) {
        double g = profile_height(&w, x - shift, NULL) - profile_height(rail_c, x, NULL);
        if (g < gmin) {
            gmin = g;
            *x_min = x;
        }
    }
    profile_height(rail_c, *x_min, slope);
    if (gap_at)
        *gap_at = profile_height(&w, x_probe - shift, NULL) - profile_height(rail_c, x_probe, NULL);
    profile_release(&w);
    return gmin;
}

static void test_roll_table(void)
{
    struct profile wheel = {0}, rail = {0}, rail_c = {0};
    struct contact_table t = {0};
    if (profile_load(&wheel, "models/profiles/s1002.prof") != RQ_OK
        || profile_load(&rail, "models/profiles/60e1.prof") != RQ_OK) {
        ok(0, "models/profiles/s1002.prof and 60e1.prof load");
        goto done;
    }
    int rc = contact_table_build(&t, &wheel, &rail, 0.46, -0.030, 0.030, 601,
                                 CONTACT_TABLE_DPHI_MAX_RAD, CONTACT_TABLE_DPHI_POINTS);
    ok(rc == RQ_OK && profile_rotated(&rail_c, &rail, t.cant_rad) == 0,
       "S1002 / 60E1 table over ds and relative roll (%zu x %zu)", t.n_ds, t.n_dphi);
    if (rc != RQ_OK)
        goto done;
    /* Off-node (ds, dphi) against a direct computation: gap0 within 1 um (the static
     * Hertz approach is 61 um), the table's contact point within the patch (its direct
     * gap within 2 um of the minimum) and the angle within 5 mrad. */
    const double at[][2] = {{-3.33e-3, -7.3e-3}, {2.47e-3, 3.7e-3}, {0.21e-3, 13.1e-3},
                            {-0.71e-3, -25.9e-3}, {8.21e-3, 5.5e-3}, {4.43e-3, -1.1e-3},
                            {-9.87e-3, 31.3e-3}, {0.05e-3, 1.9e-3}};
    double wg = 0, wx = 0, wa = 0;
    for (size_t k = 0; k < sizeof at / sizeof at[0]; k++) {
        struct contact_geometry g;
        double x, slope, gx;
        contact_table_lookup(&t, at[k][0], at[k][1], &g);
        double gmin = direct_min(&wheel, &rail_c, t.offset_m, at[k][0], at[k][1], &x, &slope,
                                 g.x_m, &gx);
        wg = fmax(wg, fabs(g.gap0_m - gmin));
        wx = fmax(wx, gx - gmin);
        wa = fmax(wa, fabs(g.angle_rad - atan(slope)));
        tap_diag("ds %6.2f mm dphi %6.1f mrad: gap0 %.4f / %.4f mm, x %.2f / %.2f mm, angle %.4f / %.4f",
                 at[k][0] * 1e3, at[k][1] * 1e3, g.gap0_m * 1e3, gmin * 1e3, g.x_m * 1e3, x * 1e3,
                 g.angle_rad, atan(slope));
    }
    ok(wg < 1e-6, "off-node gap0 = direct minimum within %.2g m", wg);
    ok(wx < 2e-6, "off-node contact point in the patch: its direct gap %.2g m above the minimum", wx);
    ok(wa < 5e-3, "off-node contact angle within %.2g rad of the direct one", wa);

    /* Envelope theorem in dphi: at a node d gap0/d dphi is the moment arm X + Z z_r'
     * about the tape circle; against central differences of direct minima. */
    const size_t i0 = 330, j0 = 24;   /* ds = 0.0030 m, dphi = +8 mrad */
    const struct contact_geometry *c = &t.cells[j0 * t.n_ds + i0];
    double ds = t.ds_min_m + (double)i0 * t.ds_step_m, dp = t.dphi_min_rad + (double)j0 * t.dphi_step_rad;
    double x, slope, h = 2e-4;
    double fd = (direct_min(&wheel, &rail_c, t.offset_m, ds, dp + h, &x, &slope, 0, NULL)
                 - direct_min(&wheel, &rail_c, t.offset_m, ds, dp - h, &x, &slope, 0, NULL)) / (2 * h);
    tap_diag("node ds %.1f mm dphi %.0f mrad: d gap0/d dphi %.5f m (arm), direct %.5f m",
             ds * 1e3, dp * 1e3, c->dgap0_ddphi, fd);
    ok(fabs(c->dgap0_ddphi - fd) < 2e-5, "d gap0 / d dphi at a node is the moment arm (%.3f mm)",
       c->dgap0_ddphi * 1e3);

    /* C1 in dphi: the returned derivatives are those of the returned values, and they
     * do not jump across a node. Where the contact point jumps, C turns by 0.0024 in
     * one 2 mrad cell (curvature ~4e3 per rad^2), hence the 1e-9 rad differences. */
    struct contact_geometry g, a, b;
    double dmax = 0, cmax = 0, jump = 0;
    for (double d = -0.0183; d < 0.02; d += 0.0041) {
        const double e = 1e-9;
        contact_table_lookup(&t, 0.0017, d, &g);
        contact_table_lookup(&t, 0.0017, d - e, &a);
        contact_table_lookup(&t, 0.0017, d + e, &b);
        dmax = fmax(dmax, fabs((b.gap0_m - a.gap0_m) / (2 * e) - g.dgap0_ddphi));
        cmax = fmax(cmax, fabs((b.cos_angle - a.cos_angle) / (2 * e) - g.dcos_ddphi));
    }
    for (size_t j = 1; j + 1 < t.n_dphi; j++) {
        double node = t.dphi_min_rad + (double)j * t.dphi_step_rad;
        contact_table_lookup(&t, 0.0017, node - 1e-11, &a);
        contact_table_lookup(&t, 0.0017, node + 1e-11, &b);
        jump = fmax(jump, fabs(b.dgap0_ddphi - a.dgap0_ddphi) + fabs(b.dcos_ddphi - a.dcos_ddphi));
    }
    ok(dmax < 1e-5 && cmax < 1e-5, "lookup d/d dphi of gap0 (%.2g) and C (%.2g) are the "
       "derivatives of the returned values", dmax, cmax);
    ok(jump < 1e-6, "gap0 and C are C1 across the dphi nodes (largest slope jump %.2g)", jump);

    /* The near-conformal case: centred, a relative roll of 2 mrad (the rail's
     * field side down) takes the contact from the crown to the gauge shoulder. */
    struct contact_geometry g0, g2;
    contact_table_lookup(&t, 0.0, 0.0, &g0);
    contact_table_lookup(&t, 0.0, 0.002, &g2);
    tap_diag("centred: crown %.4f rad at x %.2f mm; rolled 2 mrad: %.4f rad at x %.2f mm",
             g0.angle_rad, g0.x_m * 1e3, g2.angle_rad, g2.x_m * 1e3);
    ok(g0.angle_rad < 0.03 && g2.angle_rad > 0.055 && g2.x_m < g0.x_m - 0.008,
       "2 mrad of relative roll moves the contact from the crown (%.3f rad) to the gauge "
       "shoulder (%.3f rad, %.1f mm toward the gauge)", g0.angle_rad, g2.angle_rad,
       (g0.x_m - g2.x_m) * 1e3);
done:
    contact_table_release(&t);
    profile_release(&wheel);
    profile_release(&rail);
    profile_release(&rail_c);
}

/* ---- the contact at a relative roll (contact_roll.h) ------------------------------- */

/* The closest point of a one-row table at relative roll dphi, against the exact
 * geometry: a table over (ds, dphi) whose nodes at +-dphi are built directly. The
 * first order about the closest points of zero roll misses the valleys the roll
 * brings (the gauge shoulder of 60E1 under S1002, the gauge corner at the flange);
 * the gap-profile search must not, within the smooth minimum's depth below the closer
 * valley (CONTACT_MERGE_DS_M |tan a_1 - tan a_2| / 4: 1 um crown to shoulder, up to
 * 9 um shoulder to gauge corner, 0.3 apart) plus the turn's second order. */
static double worst_roll_error(const struct contact_table *one, const struct profile *wheel,
                               const struct profile *rail, double dphi, double *at_ds)
{
    struct contact_table ex = {0};
    double worst = -1;
    if (contact_table_build(&ex, wheel, rail, 0.46, -0.030, 0.030, 601, dphi, 3) != RQ_OK)
        return NAN;
    for (int sgn = -1; sgn <= 1; sgn += 2)
        for (int k = 0; k <= 146; k++) {
            double ds = -0.008 + 1e-4 * k;
            struct contact_geometry a, b;
            contact_table_lookup(one, ds, sgn * dphi, &a);
            contact_table_lookup(&ex, ds, sgn * dphi, &b);
            double e = fabs(fmin(a.gap0_m, a.second.gap0_m) - b.gap0_m);
            if (e > worst) {
                worst = e;
                *at_ds = ds;
            }
        }
    contact_table_release(&ex);
    return worst;
}

static void test_roll_search(void)
{
    struct profile wheel = {0}, rail = {0};
    struct contact_table first = {0}, search = {0};
    if (profile_load(&wheel, "models/profiles/s1002.prof") != RQ_OK
        || profile_load(&rail, "models/profiles/60e1.prof") != RQ_OK
        || contact_table_build(&first, &wheel, &rail, 0.46, -0.030, 0.030, 601, 0.0, 1) != RQ_OK
        || contact_table_build(&search, &wheel, &rail, 0.46, -0.030, 0.030, 601, 0.0, 1) != RQ_OK) {
        ok(0, "S1002 / 60E1 one-row tables");
        goto done;
    }
    int rc = contact_table_add_roll(&search, &wheel, &rail);
    ok(rc == RQ_OK && search.roll, "gap profiles of the one-row table built (%zu samples per node, "
       "%.1f mm apart on the crown, %.1f mm elsewhere)", search.roll ? search.roll->nx : 0,
       CONTACT_ROLL_STEP_M * 1e3, CONTACT_ROLL_FINE_M * 1e3);
    if (rc != RQ_OK)
        goto done;
    double ds_f = 0, ds_s = 0, e_first = worst_roll_error(&first, &wheel, &rail, 3e-3, &ds_f);
    ok(e_first > 15e-6, "first order about zero roll, 3 mrad: the closest gap off by %.1f um "
       "(at ds %+.1f mm; the valley the roll brings is missed)", e_first * 1e6, ds_f * 1e3);
    /* the first order's bound (CONTACT_FIRST_ORDER_MAX_RAD, contact.h): within it the
     * gap stays within tens of um; the solvers stop a run that rolls beyond it */
    double e_bound = worst_roll_error(&first, &wheel, &rail, CONTACT_FIRST_ORDER_MAX_RAD, &ds_f);
    ok(e_bound < 15e-6, "first order at its bound, +-%.1f mrad: the closest gap within %.1f um of the "
       "exact geometry (at ds %+.1f mm; contact.h says 13 um)",
       CONTACT_FIRST_ORDER_MAX_RAD * 1e3, e_bound * 1e6, ds_f * 1e3);
    ok(!contact_table_roll_beyond(&first, 0.99 * CONTACT_FIRST_ORDER_MAX_RAD) &&
           contact_table_roll_beyond(&first, -1.01 * CONTACT_FIRST_ORDER_MAX_RAD) &&
           contact_table_roll_beyond(&first, NAN) && !contact_table_roll_beyond(&search, 0.03),
       "contact_table_roll_beyond: the first order beyond +-%.1f mrad (and NaN), the search never",
       CONTACT_FIRST_ORDER_MAX_RAD * 1e3);
    static const double rolls[] = {0.5e-3, 1e-3, 2e-3, 3e-3, 5e-3};
    for (size_t k = 0; k < sizeof rolls / sizeof rolls[0]; k++) {
        double e = worst_roll_error(&search, &wheel, &rail, rolls[k], &ds_s);
        double bound = rolls[k] <= 3e-3 ? 4e-6 : 10e-6;
        ok(e < bound, "gap-profile search at +-%.1f mrad: the closest gap within %.2f um of the exact "
           "geometry over ds -8..6.6 mm (worst at %+.1f mm; bound %.0f um)", rolls[k] * 1e3, e * 1e6,
           ds_s * 1e3, bound * 1e6);
    }
    /* the derivatives are those of the returned gap (one C1 function: the normal force
     * is the gradient of a potential): central differences over 1e-7 m and 1e-7 rad */
    double worst = 0;
    for (int k = 0; k < 400; k++) {
        double ds = -0.008 + 0.0146 * ((k * 37) % 400) / 400.0, dphi = -6e-3 + 12e-3 * ((k * 91) % 400) / 400.0;
        struct contact_geometry g, a, b, c, d;
        contact_table_lookup(&search, ds, dphi, &g);
        contact_table_lookup(&search, ds - 1e-7, dphi, &a);
        contact_table_lookup(&search, ds + 1e-7, dphi, &b);
        contact_table_lookup(&search, ds, dphi - 1e-7, &c);
        contact_table_lookup(&search, ds, dphi + 1e-7, &d);
        double e1 = fabs((b.gap0_m - a.gap0_m) / 2e-7 - g.dgap0_dds);
        double e2 = fabs((d.gap0_m - c.gap0_m) / 2e-7 - g.dgap0_ddphi);
        worst = fmax(worst, fmax(e1, e2 / 0.01));
    }
    ok(worst < 2e-3, "d gap0/d ds and d gap0/d dphi are the derivatives of gap0 (400 points, "
       "worst %.1e; d/d dphi per 10 mm of arm)", worst);
    /* At the flange root (ds 6.5-6.75 mm) the closest point passes from the root to the
     * flank, 3-4 mm apart, through a nearly flat gap (two valleys within 1 um): the
     * search once ranked the valleys by a linear estimate (d gap0/d ds off by 3.8 at
     * 6.61 mm), sampled the steep gauge corner too coarsely (the flank valley 2.4 um
     * too deep) and smoothed the passage 25 um below both valleys; each made the
     * closest gap jump by 2-30 um within 1 um of lateral shift. Every 1 um there, at
     * -6 ... 6 mrad: no jump beyond the slope's (1.5 um of slack), and the derivative
     * that of the gap (central differences, outside the passages' kinks). */
    double jump = 0, jump_at = 0, jump_roll = 0, root_worst = 0, root_at = 0;
    for (int r = -6; r <= 6; r++) {
        double dphi = 1e-3 * r;
        struct contact_geometry g0, g1, a, b;
        contact_table_lookup(&search, 6.5e-3, dphi, &g0);
        for (int k = 1; k <= 250; k++) {
            double ds = 6.5e-3 + 1e-6 * k;
            contact_table_lookup(&search, ds, dphi, &g1);
            double ex = fabs(g1.gap0_m - g0.gap0_m) - 1e-6 * fmax(fabs(g0.dgap0_dds), fabs(g1.dgap0_dds));
            if (ex > jump) {
                jump = ex;
                jump_at = ds;
                jump_roll = dphi;
            }
            contact_table_lookup(&search, ds - 1e-7, dphi, &a);
            contact_table_lookup(&search, ds + 1e-7, dphi, &b);
            double e = fabs((b.gap0_m - a.gap0_m) / 2e-7 - g1.dgap0_dds);
            if (r == 0 && e > root_worst) {
                root_worst = e;
                root_at = ds;
            }
            g0 = g1;
        }
    }
    ok(jump < 1.5e-6, "flange root, ds 6.5-6.75 mm, -6 ... 6 mrad: the closest gap continuous (the "
       "largest step beyond its slope %.2f um, at %.3f mm and %+.0f mrad)", jump * 1e6,
       jump_at * 1e3, jump_roll * 1e3);
    ok(root_worst < 5e-2, "... and at zero roll d gap0/d ds its derivative (worst %.1e at %.3f mm)",
       root_worst, root_at * 1e3);
    struct contact_geometry g;
    contact_table_lookup(&search, 0.0, 2e-3, &g);
    ok(g.angle_rad > 0.055 && g.x_m < -0.009, "centred, the rail rolled 2 mrad outward: contact on "
       "the gauge shoulder (%.4f rad at x %.2f mm; the crown is 0.024 rad)", g.angle_rad, g.x_m * 1e3);
done:
    contact_table_release(&first);
    contact_table_release(&search);
    profile_release(&wheel);
    profile_release(&rail);
}

/* contact_zone_share: the flange bristles' share of a point's load, 0 and 1 outside the
 * band about the flange-zone angle (the bits of the one-zone law there), C1 across it:
 * without the band the share jumped from 0 to 1 at the angle, the jump that held a
 * crh-2d flange contact at steps of 1e-8 s (models/README.md). */
static void test_zone_share(void)
{
    const double z = 45.0 * M_PI / 180.0, b = CONTACT_ZONE_BLEND_RAD, h = 1e-7;
    int outside = contact_zone_share(z - b, z) == 0.0 && contact_zone_share(z - 0.3, z) == 0.0 &&
                  contact_zone_share(z + b, z) == 1.0 && contact_zone_share(z + 0.3, z) == 1.0;
    ok(outside, "zone share: 0 below the band and 1 above it, exactly");
    double worst_sym = 0, worst_step = 0, prev = 0, slope_edge = 0;
    int monotone = 1;
    for (int i = 0; i <= 1000; i++) {
        double a = z - 1.2 * b + 2.4 * b * i / 1000.0, s = contact_zone_share(a, z);
        worst_sym = fmax(worst_sym, fabs(s + contact_zone_share(2 * z - a, z) - 1.0));
        if (i > 0) {
            monotone &= s >= prev;
            worst_step = fmax(worst_step, s - prev);
        }
        prev = s;
    }
    for (int e = -1; e <= 1; e += 2)   /* the slope at the band's edges, from inside */
        slope_edge = fmax(slope_edge, fabs(contact_zone_share(z + e * (b - h), z) -
                                           contact_zone_share(z + e * b, z)) / h);
    ok(monotone && worst_sym < 1e-15 && fabs(contact_zone_share(z, z) - 0.5) < 1e-15,
       "zone share: rises monotonically through the band, 0.5 at the angle, s(z + u) + s(z - u) = 1 "
       "(worst %.1e)", worst_sym);
    ok(worst_step < 0.01 && slope_edge < 1e-4,
       "zone share: continuous (largest step %.4f over 1/1000 of 2.4 bands, 1.5 x 2.4 / 1000 for the "
       "smoothstep) and C1 at the band's edges (slope %.1e /rad, 15 /rad at the angle)", worst_step, slope_edge);
}

int main(void)
{
    test_roll_table();
    test_roll_search();
    test_zone_share();
    return tap_done();
}
