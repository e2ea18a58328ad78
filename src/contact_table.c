/* contact_table.c — wheel-rail contact geometry tables (see contact.h for the exact
 * meaning of ds, dphi, gap0 and angle, and for the two-point contact rule).
 *
 * Owns: struct contact_table cells (contact_table_release frees them).
 *
 * Build: for each (ds, dphi) the vertical gap between the two profiles,
 *   g(x) = z_w(x - offset - ds) - z_r(x),
 * in the pair frame (x lateral toward the field side, z up, origin at the rail
 * profile origin), with z_r the rail profile rotated by the cant and z_w the wheel
 * profile rotated by dphi about its tape-circle point. g is scanned over the wheel's
 * width on a SCAN_STEP_M grid, separately in the tread and flange zones; each zone's
 * discrete minimum is refined by golden-section search on the C1 interpolants of
 * profile.c to GOLDEN_TOL_M. At an interior minimum g' = 0: the two surfaces share
 * a tangent, and the contact angle is the angle of that common slope (the rail's
 * slope is used, which also holds at a zone edge). Beyond the rail profile's ends the
 * rail is extended along its end tangents (the steep head sides), so a flange beside
 * the head has a finite, large vertical gap rather than none.
 * The interpolants' node derivatives and the lookup: contact_table_lookup.c. */
#include "contact.h"
#include "contact_roll.h"
#include "contact_table_point.h"
#include "error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SCAN_STEP_M 1e-4          /* largest gap scan step, m */
#define REFINE_TOL_M 1e-11        /* refinement of the contact point, m */

void contact_table_track_default(struct contact_track *trk)
{
    trk->gauge_m = 1.435;
    trk->gauge_depth_m = 0.014;   /* EN 13848-1: 60E1 gauge 14 mm below the top */
    trk->back_to_back_m = 1.360;  /* EN 13260 / UIC 510-2: S1002's back-to-back */
    trk->tape_to_back_m = 0.070;  /* EN 13715: S1002's tape circle from the back face */
    trk->cant_rad = atan(1.0 / 40.0);
    trk->flange_zone_rad = 45.0 * M_PI / 180.0;
}

void contact_table_release(struct contact_table *t)
{
    if (!t)
        return;
    free(t->cells);
    contact_roll_release(t->roll);
    free(t->roll);
    memset(t, 0, sizeof *t);
}

int contact_table_offset(const struct contact_track *trk, const struct profile *rail,
                         double *offset_m)
{
    struct profile r;
    int rc = profile_rotated(&r, rail, trk->cant_rad);
    if (rc != RQ_OK)
        return rc;
    size_t top = 0;
    for (size_t i = 1; i < r.n; i++)
        if (r.z_m[i] > r.z_m[top])
            top = i;
    double zg = r.z_m[top] - trk->gauge_depth_m;
    size_t i = top;
    while (i > 0 && r.z_m[i - 1] > zg)
        i--;
    if (i == 0) {
        profile_release(&r);
        return error_run("rail profile %s does not reach %g m below its top on the gauge side",
                         rail->name ? rail->name : "", trk->gauge_depth_m);
    }
    double lo = r.s_m[i - 1], hi = r.s_m[i];   /* z(lo) <= zg < z(hi) */
    for (int k = 0; k < 100 && hi - lo > 1e-13; k++) {
        double mid = 0.5 * (lo + hi);
        if (profile_height(&r, mid, NULL) > zg)
            hi = mid;
        else
            lo = mid;
    }
    double s_gauge = 0.5 * (lo + hi);
    profile_release(&r);
    *offset_m = 0.5 * trk->back_to_back_m + trk->tape_to_back_m - 0.5 * trk->gauge_m + s_gauge;
    return RQ_OK;
}

/* ---- one cell ------------------------------------------------------------------ */

/* Uniform samples of the canted rail (R, at x = x0 + k h) and of the rotated wheel
 * (W, at u = m h). Choosing x0 = offset + ds_min and h = ds_step / kstep makes the
 * two grids coincide at every tabulated ds: at node i the wheel sample m faces the
 * rail sample k = m + i kstep, so the scan is array arithmetic. */
struct grids {
    double h, x0;
    long kstep;
    const double *R;
    long k_lo, k_hi;           /* R[k - k_lo], the rail window */
    const double *W;
    long m_lo, m_hi;           /* W[m - m_lo], the wheel's extent */
};

struct scan {
    const struct profile *wheel;   /* rotated by dphi */
    const struct profile *rail;    /* rotated by the cant */
    double shift;                  /* offset + ds: wheel origin in the pair frame */
    double split;                  /* wheel zones: u < split is flange (rotated frame) */
    double zone_rad;               /* flange-zone angle, for tread / flange labels */
    double dphi, cant, radius;
    double x_lo, x_hi;             /* rail window: where the rail can be the closest */
    const struct grids *gr;        /* NULL: evaluate the interpolants directly */
    long inode;                    /* table node of ds when gr is set */
};

static double gap_at(const struct scan *sc, double x)
{
    return profile_height(sc->wheel, x - sc->shift, NULL) - profile_height(sc->rail, x, NULL);
}

static double dgap_at(const struct scan *sc, double x)
{
    double sw, sr;
    profile_height(sc->wheel, x - sc->shift, &sw);
    profile_height(sc->rail, x, &sr);
    return sw - sr;
}

/* Where g' = 0 in [a, b] (Illinois false position on the C1 slope difference), or the
 * end of [a, b] where g is smaller when g' keeps one sign (a minimum at an edge). */
static double refine(const struct scan *sc, double a, double b)
{
    double fa = dgap_at(sc, a), fb = dgap_at(sc, b);
    if (!(fa < 0 && fb > 0))
        return gap_at(sc, a) <= gap_at(sc, b) ? a : b;
    int side = 0;
    for (int it = 0; it < 200 && b - a > REFINE_TOL_M; it++) {
        double x = (a * fb - b * fa) / (fb - fa), fx = dgap_at(sc, x);
        if (fx == 0)
            return x;
        if (fx < 0) {
            a = x;
            fa = fx;
            if (side < 0)
                fb *= 0.5;
            side = -1;
        } else {
            b = x;
            fb = fx;
            if (side > 0)
                fa *= 0.5;
            side = 1;
        }
    }
    return (a * fb - b * fa) / (fb - fa);
}

static void fill_point(const struct scan *sc, double x, struct contact_point *pt)
{
    double slope;
    double zr = profile_height(sc->rail, x, &slope);
    double zw = profile_height(sc->wheel, x - sc->shift, NULL);
    memset(pt, 0, sizeof *pt);
    pt->gap0_m = zw - zr;
    pt->angle_rad = atan(slope);
    pt->cos_angle = cos(pt->angle_rad);
    pt->x_m = x;
    pt->z_m = zr;
    /* Back to the rail's own frame (undo the cant) and the wheel's (undo dphi). */
    double cc = cos(sc->cant), sn = sin(sc->cant);
    pt->s_rail_m = cc * x + sn * zr;
    pt->z_rail_m = -sn * x + cc * zr;
    double cw = cos(sc->dphi), sw = sin(sc->dphi), uw = x - sc->shift;
    pt->radius_m = sc->radius - (-sw * uw + cw * zw);
    /* Envelope theorem at the minimum x* (or at a zone edge fixed on the wheel): the
     * rail's slope is the common tangent. d/dds min g = -z_r'(x*); rotating the wheel
     * by d(dphi) about its tape-circle point moves its point (X, Z) by (-Z, X) d(dphi),
     * so d/ddphi min g = X + Z z_r'(x*): the moment arm of a vertical force. */
    pt->dgap0_dds = -slope;
    pt->dgap0_ddphi = uw + zw * slope;
}

/* The gap sampled on the scan grid across the rail window: g[j] at x = xa + j h. */
struct samples {
    double xa, h;
    size_t n, cap;
    double *g;
};

static void sample_gap(const struct scan *sc, double xa, double xb, struct samples *smp)
{
    const struct grids *gr = sc->gr;
    smp->n = 0;
    if (gr) {
        long stride = lround(fmax(1.0, floor(SCAN_STEP_M / gr->h + 1e-9)));
        long k0 = (long)ceil((xa - gr->x0) / gr->h - 1e-9);
        long k1 = (long)floor((xb - gr->x0) / gr->h + 1e-9);
        long off = sc->inode * gr->kstep;
        if (k0 < gr->k_lo)
            k0 = gr->k_lo;
        if (k1 > gr->k_hi)
            k1 = gr->k_hi;
        if (k0 - off < gr->m_lo)
            k0 = gr->m_lo + off;
        if (k1 - off > gr->m_hi)
            k1 = gr->m_hi + off;
        smp->xa = gr->x0 + (double)k0 * gr->h;
        smp->h = gr->h * (double)stride;
        for (long k = k0; k <= k1 && smp->n < smp->cap; k += stride)
            smp->g[smp->n++] = gr->W[k - off - gr->m_lo] - gr->R[k - gr->k_lo];
    } else {
        size_t n = (size_t)ceil((xb - xa) / SCAN_STEP_M);
        smp->xa = xa;
        smp->h = (xb - xa) / (double)(n > 0 ? n : 1);
        for (size_t j = 0; j <= n && smp->n < smp->cap; j++)
            smp->g[smp->n++] = gap_at(sc, xa + (double)j * smp->h);
    }
}

/* The closest sample jb of [j0, j1) refined between its neighbours, or out to the
 * range's true ends x_lo, x_hi beyond the first and last samples. */
static void range_point(const struct scan *sc, const struct samples *smp, size_t jb,
                        size_t j0, size_t j1, double x_lo, double x_hi,
                        struct contact_point *pt)
{
    double a = jb > j0 ? smp->xa + (double)(jb - 1) * smp->h : x_lo;
    double b = jb + 1 < j1 ? smp->xa + (double)(jb + 1) * smp->h : x_hi;
    fill_point(sc, a < b ? refine(sc, a, b) : a, pt);
}

/* Local wheel coordinate (unrotated) where the flange zone starts: the first point,
 * going from the tape circle toward the flange, where the slope reaches tan(zone). */
static double flange_split(const struct profile *w, double zone_rad)
{
    double want = tan(zone_rad), slope;
    for (double s = 0.0; s >= w->s_m[0]; s -= 0.5 * SCAN_STEP_M) {
        profile_height(w, s, &slope);
        if (slope >= want)
            return s;
    }
    return -INFINITY;
}

/* Zone points (tread: wheel u > split, flange: u <= split, each the zone's minimum,
 * edges included), the global minimum (main fields) and the second contact point
 * (the lowest interior local minimum of the gap other than the global one). */
static void cell_at(const struct scan *sc, double u_min, double u_max, struct samples *smp,
                    struct contact_geometry *g)
{
    double xa = fmax(u_min + sc->shift, sc->x_lo), xb = fmin(u_max + sc->shift, sc->x_hi);
    double xs = sc->split + sc->shift;            /* zone split in the pair frame */
    memset(g, 0, sizeof *g);
    smp->n = 0;
    if (xb > xa)
        sample_gap(sc, xa, xb, smp);
    size_t n = smp->n, js = 0;
    if (n > 0 && xs >= smp->xa)
        js = (size_t)fmin((double)n, floor((xs - smp->xa) / smp->h) + 1.0);
    /* One pass: each zone's closest sample and the two lowest interior local minima. */
    size_t jf = 0, jt = js, l1 = n, l2 = n;
    const double *gs = smp->g;
    for (size_t j = 0; j < n; j++) {
        if (j < js) {
            if (gs[j] < gs[jf])
                jf = j;
        } else if (gs[j] < gs[jt]) {
            jt = j;
        }
        if (j > 0 && j + 1 < n && gs[j] < gs[j - 1] && gs[j] <= gs[j + 1]) {
            if (l1 == n || gs[j] < gs[l1]) {
                l2 = l1;
                l1 = j;
            } else if (l2 == n || gs[j] < gs[l2]) {
                l2 = j;
            }
        }
    }
    if (n == 0) {   /* the whole wheel beside the rail: its end nearest the head */
        double xe = u_max + sc->shift < sc->x_lo ? u_max + sc->shift : u_min + sc->shift;
        fill_point(sc, xe, &g->tread);
        g->flange = g->tread;
        if (!(sc->split > u_min))
            contact_point_none(&g->flange);
    } else {
        /* A zone with no sample lies beyond the split side of the samples: its end
         * at the split is the one nearest the rail head. */
        if (!(sc->split > u_min))
            contact_point_none(&g->flange);
        else if (js == 0)
            fill_point(sc, xs, &g->flange);
        else
            range_point(sc, smp, jf, 0, js, xa, fmin(xs, xb), &g->flange);
        if (!(u_max > sc->split))
            contact_point_none(&g->tread);
        else if (js >= n)
            fill_point(sc, xs, &g->tread);
        else
            range_point(sc, smp, jt, js, n, fmax(xs, xa), xb, &g->tread);
    }
    contact_point_set_main(g, g->flange.gap0_m < g->tread.gap0_m ? &g->flange : &g->tread);
    /* Second point: the lowest local minimum farther than two samples from the main
     * point's sample. */
    contact_point_none(&g->second);
    size_t jm = js < n && (js == 0 || gs[jt] <= gs[jf]) ? jt : jf;
    size_t j2 = l1 < n && (l1 + 2 < jm || l1 > jm + 2) ? l1 : l2;
    if (j2 < n && (j2 + 2 < jm || j2 > jm + 2)) {
        double a = smp->xa + (double)(j2 - 1) * smp->h, b = smp->xa + (double)(j2 + 1) * smp->h;
        fill_point(sc, refine(sc, a, b), &g->second);
        /* Fade-in (contact.h): at its birth (a low ridge) and where it crosses the
         * flange-zone angle (its friction state changes hands there). */
        double ridge = -INFINITY;
        for (size_t j = j2 < jm ? j2 : jm; j <= (j2 < jm ? jm : j2); j++)
            ridge = fmax(ridge, gs[j]);
        g->second.gap0_m += contact_fade(ridge - g->second.gap0_m, CONTACT_RIDGE_M, CONTACT_RIDGE_M, NULL)
                            + contact_fade(fabs(g->second.angle_rad - sc->zone_rad), CONTACT_ZONE_FADE_RAD,
                                           CONTACT_ZONE_FADE_M, NULL);
    }
    struct contact_point mp;
    contact_point_main(g, &mp);
    contact_point_classify(&mp, &g->second, sc->zone_rad, &g->tread, &g->flange);
}

/* ---- build ---------------------------------------------------------------------- */

struct build {
    const struct profile *wheel0;  /* as given (dphi = 0) */
    struct profile rail;           /* canted */
    double offset, cant, radius, split0, zone;
    double x_lo, x_hi;             /* rail window */
    struct samples *smp;           /* scratch for the gap samples of one cell */
};

/* One cell at (ds, dphi); wrot is the wheel rotated by dphi; gr (may be NULL) holds
 * the grids when ds is table node inode. */
static void build_cell(const struct build *b, const struct profile *wrot, double ds,
                       double dphi, const struct grids *gr, long inode,
                       struct contact_geometry *g)
{
    double zs = isfinite(b->split0) ? profile_height(b->wheel0, b->split0, NULL) : 0.0;
    struct scan sc = {
        .wheel = wrot, .rail = &b->rail, .shift = b->offset + ds,
        .split = isfinite(b->split0) ? cos(dphi) * b->split0 - sin(dphi) * zs : -INFINITY,
        .zone_rad = b->zone, .dphi = dphi, .cant = b->cant, .radius = b->radius,
        .x_lo = b->x_lo, .x_hi = b->x_hi,
        .gr = gr, .inode = inode,
    };
    cell_at(&sc, wrot->s_m[0], wrot->s_m[wrot->n - 1], b->smp, g);
}
/* Flangeway clearance at dphi = 0: the first ds >= 0 where the main contact angle
 * reaches the flange-zone angle. The tabulated dphi = 0 row (when there is one) brackets it
 * between two nodes; bisection on directly computed cells then locates it. */
static double flange_clearance(const struct build *b, const struct contact_table *t)
{
    struct contact_geometry g;
    double ds_max = t->ds_min_m + (double)(t->n_ds - 1) * t->ds_step_m;
    double lo = fmax(0.0, t->ds_min_m), hi = NAN;
    build_cell(b, b->wheel0, lo, 0.0, NULL, 0, &g);
    if (g.angle_rad >= b->zone)
        return lo;
    size_t j0 = t->n_dphi;
    for (size_t j = 0; j < t->n_dphi; j++)
        if (t->dphi_min_rad + (double)j * t->dphi_step_rad == 0.0)
            j0 = j;
    for (size_t i = 0; i < t->n_ds; i++) {
        double ds = t->ds_min_m + (double)i * t->ds_step_m;
        if (ds <= lo)
            continue;
        if (j0 < t->n_dphi)
            g = t->cells[j0 * t->n_ds + i];
        else
            build_cell(b, b->wheel0, ds, 0.0, NULL, 0, &g);
        if (g.angle_rad >= b->zone) {
            hi = ds;
            break;
        }
        lo = ds;
    }
    if (isnan(hi) || hi > ds_max)
        return NAN;
    for (int k = 0; k < 50 && hi - lo > 1e-10; k++) {
        double mid = 0.5 * (lo + hi);
        build_cell(b, b->wheel0, mid, 0.0, NULL, 0, &g);
        if (g.angle_rad >= b->zone)
            hi = mid;
        else
            lo = mid;
    }
    return 0.5 * (lo + hi);
}

/* Samples profile p at x0 + k h for k in [k_lo, k_hi] into a new array. */
static double *sample(const struct profile *p, double x0, double h, long k_lo, long k_hi)
{
    double *v = malloc((size_t)(k_hi - k_lo + 1) * sizeof *v);
    if (!v)
        return NULL;
    for (long k = k_lo; k <= k_hi; k++)
        v[k - k_lo] = profile_height(p, x0 + (double)k * h, NULL);
    return v;
}

/* Fills row j (one dphi) of the table on the aligned grids. */
static int build_row(const struct build *b, struct contact_table *t, struct grids *gr,
                     size_t j)
{
    double dphi = t->dphi_min_rad + (double)j * t->dphi_step_rad;
    struct profile wrot = {0};
    int rc = profile_rotated(&wrot, b->wheel0, dphi);
    if (rc != RQ_OK)
        return rc;
    gr->m_lo = (long)ceil(wrot.s_m[0] / gr->h);
    gr->m_hi = (long)floor(wrot.s_m[wrot.n - 1] / gr->h);
    double *W = sample(&wrot, 0.0, gr->h, gr->m_lo, gr->m_hi);
    if (!W) {
        profile_release(&wrot);
        return error_run("out of memory sampling the wheel profile");
    }
    gr->W = W;
    for (size_t i = 0; i < t->n_ds; i++)
        build_cell(b, &wrot, t->ds_min_m + (double)i * t->ds_step_m, dphi, gr, (long)i,
                   &t->cells[j * t->n_ds + i]);
    gr->W = NULL;
    free(W);
    profile_release(&wrot);
    return RQ_OK;
}

int contact_table_build_at(struct contact_table *t, const struct profile *wheel,
                           const struct profile *rail, double offset_m, double cant_rad,
                           double flange_zone_rad, double nominal_radius_m,
                           double ds_min_m, double ds_max_m, size_t n_ds,
                           double dphi_max_rad, size_t n_dphi)
{
    memset(t, 0, sizeof *t);
    if (n_ds < 2 || n_dphi < 1 || !(ds_max_m > ds_min_m) || !(dphi_max_rad >= 0)
        || (n_dphi > 1 && !(dphi_max_rad > 0)) || !(nominal_radius_m > 0)
        || !isfinite(offset_m) || !isfinite(cant_rad) || wheel->n < 2 || rail->n < 2)
        return error_run("contact table: need n_ds >= 2, n_dphi >= 1, ds_max %g > ds_min %g, "
                         "dphi_max %g > 0 when n_dphi > 1, radius %g > 0",
                         ds_max_m, ds_min_m, dphi_max_rad, nominal_radius_m);
    struct build b = {
        .wheel0 = wheel, .offset = offset_m, .cant = cant_rad, .radius = nominal_radius_m,
        .split0 = flange_split(wheel, flange_zone_rad), .zone = flange_zone_rad,
    };
    double *R = NULL;
    int rc = profile_rotated(&b.rail, rail, cant_rad);
    if (rc != RQ_OK)
        return rc;
    b.x_lo = b.rail.s_m[0] - CONTACT_RAIL_MARGIN_M;
    b.x_hi = b.rail.s_m[b.rail.n - 1] + CONTACT_RAIL_MARGIN_M;
    struct samples smp = {.cap = (size_t)((b.x_hi - b.x_lo) / (0.5 * SCAN_STEP_M)) + 8};
    smp.g = malloc(smp.cap * sizeof *smp.g);
    b.smp = &smp;
    if (!smp.g) {
        rc = error_run("out of memory for the gap scan");
        goto fail;
    }
    t->cells = calloc(n_ds * n_dphi, sizeof *t->cells);
    if (!t->cells) {
        rc = error_run("out of memory for a %zu x %zu contact table", n_ds, n_dphi);
        goto fail;
    }
    t->n_ds = n_ds;
    t->ds_min_m = ds_min_m;
    t->ds_step_m = (ds_max_m - ds_min_m) / (double)(n_ds - 1);
    t->n_dphi = n_dphi;
    t->dphi_min_rad = n_dphi > 1 ? -dphi_max_rad : 0.0;
    t->dphi_step_rad = n_dphi > 1 ? 2.0 * dphi_max_rad / (double)(n_dphi - 1) : 0.0;
    t->nominal_radius_m = nominal_radius_m;
    t->offset_m = offset_m;
    t->cant_rad = cant_rad;
    t->flange_zone_rad = flange_zone_rad;
    struct grids gr = {.x0 = offset_m + ds_min_m};
    gr.kstep = lround(ceil(t->ds_step_m / SCAN_STEP_M - 1e-9));
    if (gr.kstep < 1)
        gr.kstep = 1;
    gr.h = t->ds_step_m / (double)gr.kstep;
    gr.k_lo = (long)floor((b.x_lo - gr.x0) / gr.h);
    gr.k_hi = (long)ceil((b.x_hi - gr.x0) / gr.h);
    R = sample(&b.rail, gr.x0, gr.h, gr.k_lo, gr.k_hi);
    if (!R) {
        rc = error_run("out of memory sampling the rail profile");
        goto fail;
    }
    gr.R = R;
    for (size_t j = 0; j < n_dphi; j++) {
        rc = build_row(&b, t, &gr, j);
        if (rc != RQ_OK)
            goto fail;
    }
    if ((rc = contact_table_lookup_prepare(t)) != RQ_OK)
        goto fail;
    t->flange_ds_m = flange_clearance(&b, t);
    free(smp.g);
    free(R);
    profile_release(&b.rail);
    return RQ_OK;
fail:
    free(smp.g);
    free(R);
    profile_release(&b.rail);
    contact_table_release(t);
    return rc;
}

int contact_table_build_track(struct contact_table *t, const struct profile *wheel,
                              const struct profile *rail, const struct contact_track *trk,
                              double nominal_radius_m, double ds_min_m, double ds_max_m,
                              size_t n_ds, double dphi_max_rad, size_t n_dphi)
{
    double offset;
    memset(t, 0, sizeof *t);
    int rc = contact_table_offset(trk, rail, &offset);
    if (rc != RQ_OK)
        return rc;
    return contact_table_build_at(t, wheel, rail, offset, trk->cant_rad, trk->flange_zone_rad,
                                  nominal_radius_m, ds_min_m, ds_max_m, n_ds, dphi_max_rad,
                                  n_dphi);
}

int contact_table_build(struct contact_table *t, const struct profile *wheel,
                        const struct profile *rail, double nominal_radius_m,
                        double ds_min_m, double ds_max_m, size_t n_ds,
                        double dphi_max_rad, size_t n_dphi)
{
    struct contact_track trk;
    contact_table_track_default(&trk);
    return contact_table_build_track(t, wheel, rail, &trk, nominal_radius_m, ds_min_m,
                                     ds_max_m, n_ds, dphi_max_rad, n_dphi);
}
