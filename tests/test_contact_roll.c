/* test_contact_roll.c — the scan of the rolled gap profiles (contact_roll_scan.h): the
 * blocks its bounds skip change nothing. The valleys and the ridge's start against a
 * brute-force scan of every sample (the lookup's search before the blocks, kept here
 * only), and whole lookups against the same lookups evaluating every sample, byte for
 * byte, over a dense (ds, dphi) grid of S1002 / 60E1 and of the cone-and-flange wheel.
 * And the gap profiles' samples against the plain evaluation of wheel and rail, bit for
 * bit. */
#include "contact.h"
#include "contact_roll.h"
#include "contact_roll_scan.h"
#include "contact_table_point.h"
#include "error.h"
#include "profile.h"
#include "tap.h"

#include <math.h>
#include <string.h>

/* The valleys of every sample by their definition (contact_roll_scan.h): all interior
 * local minima with both neighbours over the wheel, the CONTACT_ROLL_MAX_VALLEYS lowest
 * by (G, k), then the lowest sample (first of equals) in the last place if it is none
 * of them. */
static size_t brute_valleys(const double *G, size_t nx, size_t *j)
{
    static size_t all[CONTACT_ROLL_MAX_SAMPLES];
    size_t n_all = 0, m = nx;
    for (size_t k = 0; k < nx; k++) {
        if (!isnan(G[k]) && (m == nx || G[k] < G[m]))
            m = k;
        if (k > 0 && k + 1 < nx && !isnan(G[k - 1]) && !isnan(G[k]) && !isnan(G[k + 1]) &&
            G[k] < G[k - 1] && G[k] <= G[k + 1])
            all[n_all++] = k;
    }
    if (m == nx)
        return 0;
    size_t n = 0;
    /* selection by (G, k): the lowest of the rest, n times */
    for (; n < CONTACT_ROLL_MAX_VALLEYS && n < n_all; n++) {
        size_t best = n;
        for (size_t i = n + 1; i < n_all; i++)
            if (G[all[i]] < G[all[best]] || (G[all[i]] == G[all[best]] && all[i] < all[best]))
                best = i;
        size_t t = all[n];
        all[n] = all[best];
        all[best] = t;
        j[n] = all[n];
    }
    for (size_t i = 0; i < n; i++)
        if (j[i] == m)
            return n;
    j[n < CONTACT_ROLL_MAX_VALLEYS ? n++ : n - 1] = m;
    return n;
}

/* The first highest sample strictly between lo and hi, or nx. */
static size_t brute_ridge(const double *G, size_t nx, size_t lo, size_t hi)
{
    size_t jr = nx;
    for (size_t k = lo + 1; k < hi; k++)
        if (!isnan(G[k]) && (jr == nx || G[k] > G[jr]))
            jr = k;
    return jr;
}

struct tally {
    long points, scans_wrong, ridges, ridges_wrong, lookups_wrong, open_cells, overlaps, overlaps_wrong;
    double evaluated, samples;
};

/* One (ds, dphi): the scan against the brute force (valleys, and the ridge between each
 * pair of them and over a few fixed spans), the lookup against the full scan's. */
static void compare_at(struct contact_table *t, double ds, double dphi, struct tally *y)
{
    struct contact_roll *r = t->roll;
    static struct contact_roll_scan s;
    static double G[CONTACT_ROLL_MAX_SAMPLES];
    double fu, b[4];
    int cds;
    size_t i = contact_cell_of(ds, r->ds_min_m, r->ds_step_m, r->n_ds, &fu, &cds);
    profile_hermite_basis(fu, b, NULL);
    contact_roll_scan_start(&s, r, i, b, dphi);
    for (size_t k = 0; k < r->nx; k++)
        G[k] = contact_roll_scan_gap(&s, k);
    size_t jf[CONTACT_ROLL_MAX_VALLEYS], jb[CONTACT_ROLL_MAX_VALLEYS];
    size_t nf = contact_roll_scan_valleys(&s, jf), nb = brute_valleys(G, r->nx, jb);
    y->points++;
    y->evaluated += (double)s.evaluated;
    y->samples += (double)r->nx;
    if (nf != nb || memcmp(jf, jb, nb * sizeof jb[0]) != 0)
        y->scans_wrong++;
    /* the ridge between each two valleys, and over a few fixed spans */
    size_t span[CONTACT_ROLL_MAX_VALLEYS * CONTACT_ROLL_MAX_VALLEYS + 4][2], n_span = 0;
    for (size_t a = 0; a < nb; a++)
        for (size_t c = a + 1; c < nb; c++) {
            span[n_span][0] = jb[a] < jb[c] ? jb[a] : jb[c];
            span[n_span++][1] = jb[a] < jb[c] ? jb[c] : jb[a];
        }
    size_t fixed[4][2] = {{0, r->nx - 1}, {r->nx / 5, r->nx / 2}, {17, 18}, {31, 50}};
    memcpy(span[n_span], fixed, sizeof fixed);
    n_span += 4;
    for (size_t a = 0; a < n_span; a++) {
        y->ridges++;
        if (contact_roll_scan_ridge(&s, span[a][0], span[a][1]) != brute_ridge(G, r->nx, span[a][0], span[a][1]))
            y->ridges_wrong++;
    }
    struct contact_geometry fast, full;
    contact_table_lookup(t, ds, dphi, &fast);
    r->full_scan = 1;
    contact_table_lookup(t, ds, dphi, &full);
    r->full_scan = 0;
    if (memcmp(&fast, &full, sizeof fast) != 0)
        y->lookups_wrong++;
    /* the overlap law's basins (contact_roll.c, basin_best) at 20 um and 0.3 mm of
     * overlap, where the wheel is over the rail */
    if (!(fast.gap0_m < 0.01))
        return;
    r->valley_law = CONTACT_VALLEY_OVERLAP;
    for (int k = 0; k < 2; k++) {
        double dz = -fast.gap0_m - (k ? 3e-4 : 2e-5);
        contact_table_lookup_at(t, ds, dphi, 0.0, dz, &fast);
        r->full_scan = 1;
        contact_table_lookup_at(t, ds, dphi, 0.0, dz, &full);
        r->full_scan = 0;
        y->overlaps++;
        if (memcmp(&fast, &full, sizeof fast) != 0)
            y->overlaps_wrong++;
    }
    r->valley_law = CONTACT_VALLEY_GAP;
}

static long count_open_cells(const struct contact_roll *r)
{
    long open = 0;
    for (size_t i = 0; i < r->n_ds; i++)
        for (size_t k = 0; k < r->nx; k++)
            if (isnan(r->node[i * r->nx + k].w)) {
                open++;
                break;
            }
    return open;
}

/* The 2D model's one-row table over +-half_m with its gap profiles; 0 (released) if not. */
static int roll_table(struct contact_table *t, const struct profile *wheel, const struct profile *rail, double half_m)
{
    if (contact_table_build(t, wheel, rail, 0.46, -half_m, half_m, 601, 0.0, 1) == RQ_OK &&
        contact_table_add_roll(t, wheel, rail) == RQ_OK)
        return 1;
    contact_table_release(t);
    return 0;
}

/* Cells filled on first use (contact_roll_cell) in a scattered order of lookups give the
 * bytes of a table filled whole beforehand, in node order (as the build once did), and a
 * fresh table holds no filled cell. */
static void lazy_order(const char *name, const struct profile *wheel, const struct profile *rail, double half_m,
                       struct contact_table *fresh)
{
    struct contact_table t = {0};
    if (!ok(roll_table(&t, wheel, rail, half_m), "%s: a second table", name))
        return;
    size_t filled = 0, cells = fresh->roll->n_ds - 1;
    for (size_t i = 0; i < cells; i++)
        filled += fresh->roll->cell_ready[i];
    ok(filled == 0, "%s: a new table has no cell filled (%zu)", name, filled);
    contact_roll_fill_all(t.roll);
    long differ = 0, n = 0;
    for (int law = 0; law < 2; law++) {
        fresh->roll->valley_law = t.roll->valley_law = law ? CONTACT_VALLEY_OVERLAP : CONTACT_VALLEY_GAP;
        for (int m = 0; m < 600; m++, n++) {
            int k = (m * 7919) % 600;
            double ds = half_m * (-0.95 + 1.9 * k / 600.0), dphi = 1e-3 * (m % 9 - 4);
            struct contact_geometry a, b;
            contact_table_lookup_at(fresh, ds, dphi, 0.0, -2e-5, &a);
            contact_table_lookup_at(&t, ds, dphi, 0.0, -2e-5, &b);
            differ += memcmp(&a, &b, sizeof a) != 0;
        }
    }
    fresh->roll->valley_law = CONTACT_VALLEY_GAP;
    filled = 0;
    for (size_t i = 0; i < cells; i++)
        filled += fresh->roll->cell_ready[i];
    ok(differ == 0 && filled > 0 && filled < cells, "%s: %ld lookups in a scattered order, filling %zu of %zu "
       "cells as they go, are those of the table filled whole, byte for byte (%ld differ)", name, n, filled,
       cells, differ);
    contact_table_release(&t);
}

/* The samples of every node against the wheel's and canted rail's heights by
 * profile_height alone (bisection, node slopes anew: the evaluation before profile.h's
 * walk), bit for bit: every field as contact_roll_fields derives it (contact_roll.h's
 * formulas, z_w'' and z_w''' the central differences of the slope over 1e-5 m,
 * contact_roll.c's wheel_at). Returns how many differ. */
static long samples_differ(const struct contact_table *t, const struct profile *wheel, const struct profile *rail,
                           long *n)
{
    const struct contact_roll *r = t->roll;
    const double e = 1e-5;
    struct profile rail_c = {0};
    long bad = 0;
    if (profile_rotated(&rail_c, rail, t->cant_rad) != RQ_OK)
        return -1;
    for (size_t i = 0; i < r->n_ds; i++)
        for (size_t j = 0; j < r->nx; j++) {
            double u = r->x[j] - (r->offset_m + r->ds_min_m + (double)i * r->ds_step_m), w1, sp, sm, sr;
            if (u < wheel->s_m[0] || u > wheel->s_m[wheel->n - 1])
                continue;
            double w = profile_height(wheel, u, &w1), zr = profile_height(&rail_c, r->x[j], &sr);
            profile_height(wheel, u + e, &sp);
            profile_height(wheel, u - e, &sm);
            double w2 = (sp - sm) / (2 * e), w3 = (sp - 2 * w1 + sm) / (e * e), ax = 1.0 + w1 * w1 + w * w2;
            struct contact_roll_fields got, ref = {.g = w - zr, .gs = -w1, .a = u + w * w1, .as = -ax,
                                                   .gx = w1 - sr, .gxs = -w2, .ax = ax,
                                                   .axs = -(3.0 * w1 * w2 + w * w3)};
            contact_roll_fields(r, i, j, &got);
            bad += memcmp(&ref, &got, sizeof ref) != 0;
            (*n)++;
        }
    profile_release(&rail_c);
    return bad;
}

/* The grid (dense): ds -8..7 mm every 0.02 mm (0.0173 mm past the 0.1 mm nodes), dphi
 * -30..30 mrad every 0.5 mrad, and every 1 um across the flange root (6.5-6.75 mm) at
 * -6..6 mrad; and ds over the whole table every 0.37 mm at -30..30 mrad (the wheel's
 * edges). */
static void test_pair(const char *name, const struct profile *wheel, const struct profile *rail, double half_m,
                      int dense)
{
    struct contact_table t = {0};
    struct tally y = {0};
    if (!ok(roll_table(&t, wheel, rail, half_m), "%s: one-row table with its gap profiles", name))
        return;
    lazy_order(name, wheel, rail, half_m, &t);
    contact_roll_fill_all(t.roll);
    long n = 0, differ = samples_differ(&t, wheel, rail, &n);
    ok(differ == 0 && n > 0, "%s: the gap profiles' eight fields are profile_height's bit for bit (%ld of "
       "%ld samples differ)", name, differ, n);
    for (int k = 0; dense && k <= 750; k++)
        for (int q = -60; q <= 60; q++)
            compare_at(&t, -0.008 + 2e-5 * k + 1.73e-5, 5e-4 * q, &y);
    for (int k = 0; dense && k <= 250; k++)
        for (int q = -6; q <= 6; q++)
            compare_at(&t, 6.5e-3 + 1e-6 * k, 1e-3 * q, &y);
    for (double ds = -half_m; ds <= half_m; ds += 3.7e-4)
        for (int q = -4; q <= 4; q++)
            compare_at(&t, ds, 7.5e-3 * q, &y);
    y.open_cells = count_open_cells(t.roll);
    ok(y.scans_wrong == 0, "%s: the valleys of the blocked scan are the brute force's, in order, at "
       "%ld points of (ds, dphi) (%ld differ)", name, y.points, y.scans_wrong);
    ok(y.ridges_wrong == 0, "%s: and so is the first highest sample between two samples (%ld spans, "
       "%ld differ)", name, y.ridges, y.ridges_wrong);
    ok(y.lookups_wrong == 0, "%s: the lookups are those evaluating every sample, byte for byte "
       "(%ld differ)", name, y.lookups_wrong);
    ok(y.overlaps_wrong == 0 && y.overlaps > y.points, "%s: so are the overlap law's, its basins' walks "
       "passing over the blocks where G rises (%ld lookups at 20 um and 0.3 mm of overlap, %ld differ)",
       name, y.overlaps, y.overlaps_wrong);
    ok(y.evaluated < 0.25 * y.samples, "%s: the bounds leave %.1f %% of the samples unevaluated "
       "(%zu a cell; nodes with samples off the wheel: %ld)", name, 100 * (1 - y.evaluated / y.samples),
       t.roll->nx, y.open_cells);
    contact_table_release(&t);
}

int main(void)
{
    struct profile s1002 = {0}, e60 = {0}, cone = {0};
    struct cone_flange cf = {.tread_slope_inv = 40, .flange_offset_m = 0.034,
                             .flange_angle_rad = 70 * M_PI / 180, .flange_height_m = 0.028,
                             .root_radius_m = 0.015};
    if (profile_load(&s1002, "models/profiles/s1002.prof") != RQ_OK ||
        profile_load(&e60, "models/profiles/60e1.prof") != RQ_OK || profile_cone_flange(&cone, &cf) != RQ_OK) {
        ok(0, "S1002, 60E1 and the cone-and-flange wheel");
        return tap_done();
    }
    test_pair("S1002 / 60E1", &s1002, &e60, 0.030, 1);
    test_pair("cone-and-flange / 60E1", &cone, &e60, 0.030, 1);
    test_pair("S1002 / 60E1 over +-60 mm", &s1002, &e60, 0.060, 0);
    profile_release(&s1002);
    profile_release(&e60);
    profile_release(&cone);
    return tap_done();
}
