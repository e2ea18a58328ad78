/* contact_roll_build.c — the gap profiles of a one-row contact table's ds nodes, with
 * their samples' blocks (contact_roll.h says why and what; contact_roll.c searches
 * them at the lookup). */
#include "contact_roll.h"
#include "contact_roll_scan.h"
#include "contact_table_point.h"
#include "error.h"

#include <math.h>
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
    r->radius_m = t->nominal_radius_m;
    r->ds_min_m = t->ds_min_m;
    r->ds_step_m = t->ds_step_m;
    for (size_t j = 0; j < nx; j++) {
        r->z_rail[j] = profile_height(rail_canted, r->x[j], &r->slope_rail[j]);
        r->sec_rail[j] = sqrt(1 + r->slope_rail[j] * r->slope_rail[j]);
    }
    double u_lo = wheel->s_m[0], u_hi = wheel->s_m[wheel->n - 1];
    struct profile_walk walk;
    int rc = profile_walk_start(&walk, wheel);
    if (rc != RQ_OK) {
        contact_roll_release(r);
        return rc;
    }
    for (size_t i = 0; i < t->n_ds; i++) {
        double shift = contact_roll_shift(r, i);
        for (size_t j = 0; j < nx; j++) {
            double u = r->x[j] - shift, w[4];
            struct contact_roll_sample *n = &r->node[i * nx + j];
            if (u < u_lo || u > u_hi) {
                *n = (struct contact_roll_sample){.w = NAN};
                continue;
            }
            wheel_at(&walk, u, w);
            *n = (struct contact_roll_sample){w[0], w[1], w[2], w[3]};
        }
    }
    profile_walk_release(&walk);
    rc = contact_roll_scan_build(r);
    if (rc != RQ_OK)
        contact_roll_release(r);
    return rc;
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
