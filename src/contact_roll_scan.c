/* contact_roll_scan.c — the scan of the rolled gap over the samples of a ds cell, with
 * the blocks' bounds that skip the monotone stretches (contact_roll_scan.h says why and
 * what, and why the skipped samples cannot change the answer). */
#include "contact_roll_scan.h"
#include "error.h"

#include <math.h>
#include <stdlib.h>

/* One block of one cell: the computed G rises through all its pairs where up0 + |p| up
 * > 0, and falls where down0 + |p| down > 0, up and down the coefficients of |p| for the
 * sign of p (contact_roll_scan.h; block_bounds). */
struct contact_roll_block {
    double up0, down0, c_lo, c_hi;   /* up: c_lo for p >= 0, c_hi below; down: the reverse */
};

/* Rounding of G: |fl(G) - G| <= gamma_6 sum |terms| < 6.7e-16 sum |terms| (at most six
 * roundings along each term); taken as 1e-15. */
#define SCAN_ROUND 1e-15
/* Rounding of the stored quotients (3u), of the weights (w0 + w2 = 1 and w0, w2 >= 0 to
 * 4u) and of the bounds' own sums, relative to the magnitude of their terms (chosen far
 * above all). */
#define SCAN_SLACK 1e-13

static size_t blocks_of(size_t nx)
{
    return (nx - 1 + CONTACT_ROLL_BLOCK - 1) / CONTACT_ROLL_BLOCK;
}

/* The ranges over one block (pairs k0..k1-1, samples k0..k1) of a node's samples (then
 * of both nodes of a cell): the difference quotients of g and A (lo, hi), of g_s and A_s
 * (largest magnitude), the largest |g|, |g_s|, |A|, |A_s| and the shortest pair; open
 * if a sample has no wheel over it. */
struct block_range {
    double dg_lo, dg_hi, da_lo, da_hi, dgs, das, g, gs, a, as, dx_min;
    int open;
};

static double max_of(double a, double b)
{
    return b > a ? b : a;
}

static double min_of(double a, double b)
{
    return b < a ? b : a;
}

/* Of node i, samples k0..k1 (at most CONTACT_ROLL_BLOCK + 1). */
static void node_range(const struct contact_roll *r, size_t i, size_t k0, size_t k1, struct block_range *q)
{
    const double *x = r->x;
    struct contact_roll_fields f[CONTACT_ROLL_BLOCK + 1], *n = f - k0;
    *q = (struct block_range){.dg_lo = INFINITY, .dg_hi = -INFINITY, .da_lo = INFINITY,
                              .da_hi = -INFINITY, .dx_min = INFINITY};
    for (size_t k = k0; k <= k1; k++) {
        if (isnan(r->node[i * r->nx + k].w)) {
            q->open = 1;
            return;
        }
        contact_roll_fields(r, i, k, &n[k]);
        q->g = max_of(q->g, fabs(n[k].g));
        q->gs = max_of(q->gs, fabs(n[k].gs));
        q->a = max_of(q->a, fabs(n[k].a));
        q->as = max_of(q->as, fabs(n[k].as));
    }
    for (size_t k = k0; k < k1; k++) {
        const struct contact_roll_fields *s0 = &n[k], *s1 = s0 + 1;
        double dx = x[k + 1] - x[k], dg = (s1->g - s0->g) / dx, da = (s1->a - s0->a) / dx;
        q->dg_lo = min_of(q->dg_lo, dg);
        q->dg_hi = max_of(q->dg_hi, dg);
        q->da_lo = min_of(q->da_lo, da);
        q->da_hi = max_of(q->da_hi, da);
        q->dgs = max_of(q->dgs, fabs((s1->gs - s0->gs) / dx));
        q->das = max_of(q->das, fabs((s1->as - s0->as) / dx));
        q->dx_min = min_of(q->dx_min, dx);
    }
    q->open = !(q->dx_min > 0) || !isfinite(q->dg_lo + q->dg_hi + q->da_lo + q->da_hi + q->dgs + q->das);
}

/* The ranges of a cell from those of its nodes. */
static void cell_range(const struct block_range *q0, const struct block_range *q1, struct block_range *q)
{
    q->dg_lo = min_of(q0->dg_lo, q1->dg_lo);
    q->dg_hi = max_of(q0->dg_hi, q1->dg_hi);
    q->da_lo = min_of(q0->da_lo, q1->da_lo);
    q->da_hi = max_of(q0->da_hi, q1->da_hi);
    q->dgs = max_of(q0->dgs, q1->dgs);
    q->das = max_of(q0->das, q1->das);
    q->g = max_of(q0->g, q1->g);
    q->gs = max_of(q0->gs, q1->gs);
    q->a = max_of(q0->a, q1->a);
    q->as = max_of(q0->as, q1->as);
    q->dx_min = min_of(q0->dx_min, q1->dx_min);
    q->open = q0->open || q1->open;
}

/* The block's coefficients. Over a pair, (G_k+1 - G_k) / dx is w0 and w2 times a
 * quotient of g + p A (within [dg_lo + p da, dg_hi + p da]) plus w1 h and w3 h times one
 * of g_s + p A_s (at most dgs + |p| das), w0 + w2 = 1, |w1| + |w3| = t (1 - t) <= 1/4
 * (t the fraction along ds): so it exceeds dg_lo + p da_lo - (h / 4) (dgs + |p| das)
 * for p >= 0 (da_hi for p < 0), less the slack; times the shortest pair, beyond twice
 * the rounding of G (at most SCAN_ROUND ((|g| + |p| |A|) + (h / 4) (|g_s| + |p| |A_s|)))
 * the computed samples rise. Each part is linear in |p| on either side of 0. */
static void block_bounds(const struct block_range *q, double h, struct contact_roll_block *bl)
{
    double hq = 0.26 * h;     /* h / 4, rounded up */
    double dg = max_of(fabs(q->dg_lo), fabs(q->dg_hi)), da = max_of(fabs(q->da_lo), fabs(q->da_hi));
    double cut0 = q->dx_min * (hq * q->dgs + SCAN_SLACK * (dg + hq * q->dgs)) + 2 * SCAN_ROUND * (q->g + hq * q->gs);
    double cut1 = q->dx_min * (hq * q->das + SCAN_SLACK * (da + hq * q->das)) + 2 * SCAN_ROUND * (q->a + hq * q->as);
    bl->up0 = q->dx_min * q->dg_lo - cut0;
    bl->down0 = -q->dx_min * q->dg_hi - cut0;
    bl->c_lo = q->dx_min * q->da_lo - cut1;
    bl->c_hi = -q->dx_min * q->da_hi - cut1;
}

int contact_roll_scan_build(struct contact_roll *r)
{
    size_t nx = r->nx, nb = blocks_of(nx), n_cells = r->n_ds - 1;
    r->block = malloc(n_cells * nb * sizeof *r->block);
    r->sec_block = malloc(nb * sizeof *r->sec_block);
    if (!r->block || !r->sec_block)
        return error_run("out of memory for the contact gap profiles' blocks (%zu x %zu)", n_cells, nb);
    for (size_t b = 0; b < nb; b++) {
        size_t k0 = b * CONTACT_ROLL_BLOCK, k1 = k0 + CONTACT_ROLL_BLOCK < nx - 1 ? k0 + CONTACT_ROLL_BLOCK : nx - 1;
        r->sec_block[b] = r->sec_rail[k0];
        for (size_t k = k0 + 1; k <= k1; k++)
            r->sec_block[b] = min_of(r->sec_block[b], r->sec_rail[k]);
    }
    return RQ_OK;
}

void contact_roll_scan_build_cell(struct contact_roll *r, size_t c)
{
    size_t nx = r->nx, nb = blocks_of(nx);
    for (size_t b = 0; b < nb; b++) {
        size_t k0 = b * CONTACT_ROLL_BLOCK, k1 = k0 + CONTACT_ROLL_BLOCK < nx - 1 ? k0 + CONTACT_ROLL_BLOCK : nx - 1;
        struct block_range q0, q1, q;
        struct contact_roll_block *bl = &r->block[c * nb + b];
        node_range(r, c, k0, k1, &q0);
        node_range(r, c + 1, k0, k1, &q1);
        cell_range(&q0, &q1, &q);
        if (!q.open)
            block_bounds(&q, r->ds_step_m, bl);
        else   /* never decided: always evaluated */
            *bl = (struct contact_roll_block){.up0 = -INFINITY, .down0 = -INFINITY};
    }
}

/* Ranked by G Hermite along ds as exact_at in contact_roll.c, the valleys keep their true
 * order (a linear estimate along ds errs by up to 0.5 um, and on the flange root of
 * S1002 / 60E1 two valleys 4 mm apart lie within 1 um of each other: ranked by the
 * estimate, the lookup took the wrong one for the closest point and the gap jumped by
 * 2.5 um within 1 um of lateral shift). */
static inline double gap_at(const struct contact_roll_scan *s, size_t j)
{
    const struct contact_roll *r = s->r;
    struct contact_roll_fields n0, n1;
    double x = r->x[j], zr = r->z_rail[j], p = s->p;
    contact_roll_gap_arm(&s->n0[j], x - s->shift0, zr, &n0);
    contact_roll_gap_arm(&s->n1[j], x - s->shift1, zr, &n1);
    return s->w0 * (n0.g + p * n0.a) + s->w1h * (n0.gs + p * n0.as) + s->w2 * (n1.g + p * n1.a) +
           s->w3h * (n1.gs + p * n1.as);
}

double contact_roll_scan_gap(const struct contact_roll_scan *s, size_t j)
{
    return gap_at(s, j);
}

/* +1 if the computed G rises strictly over every pair of the block, -1 if it falls, 0
 * if the bounds cannot tell. */
static int block_trend(const struct contact_roll_block *bl, double p)
{
    double ap = fabs(p);
    if (bl->up0 + ap * (p >= 0 ? bl->c_lo : bl->c_hi) > 0)
        return 1;
    if (bl->down0 + ap * (p >= 0 ? bl->c_hi : bl->c_lo) > 0)
        return -1;
    return 0;
}

/* The samples of block b where G is evaluated, from its first to the one returned
 * (excluded): all of an undecided block; the first of a decided one after an undecided
 * one or where the trend turns (the only places of a decided block where a valley, the
 * lowest sample or a ridge's highest can lie); none otherwise. The row's last sample is
 * evaluated besides. Once a lookup, into s->end (the trends of blocks b - 1 and b set). */
static size_t evaluated_end(const struct contact_roll_scan *s, size_t b)
{
    size_t k0 = b * CONTACT_ROLL_BLOCK, nx = s->r->nx;
    if (s->trend[b] == 0)
        return k0 + CONTACT_ROLL_BLOCK < nx - 1 ? k0 + CONTACT_ROLL_BLOCK : nx - 1;
    return b == 0 || s->trend[b - 1] != s->trend[b] ? k0 + 1 : k0;
}

static int evaluated(const struct contact_roll_scan *s, size_t j)
{
    return j + 1 == s->r->nx || j < s->end[j / CONTACT_ROLL_BLOCK];
}

void contact_roll_scan_start(struct contact_roll_scan *s, const struct contact_roll *r, size_t i,
                             const double b[4], double p)
{
    size_t nx = r->nx;
    contact_roll_cell(r, i);
    s->r = r;
    s->n0 = &r->node[i * nx];
    s->n1 = s->n0 + nx;
    s->shift0 = contact_roll_shift(r, i);
    s->shift1 = contact_roll_shift(r, i + 1);
    s->w0 = b[0];
    s->w1h = b[1] * r->ds_step_m;
    s->w2 = b[2];
    s->w3h = b[3] * r->ds_step_m;
    s->p = p;
    s->nb = blocks_of(nx);
    s->evaluated = 0;
    const struct contact_roll_block *bl = &r->block[i * s->nb];
    for (size_t k = 0; k < s->nb; k++) {
        s->trend[k] = (signed char)(r->full_scan ? 0 : block_trend(&bl[k], p));
        size_t k0 = k * CONTACT_ROLL_BLOCK, k1 = s->end[k] = evaluated_end(s, k);
        for (size_t j = k0; j < k1; j++)
            s->G[j] = gap_at(s, j);
        s->evaluated += k1 - k0;
    }
    s->G[nx - 1] = contact_roll_scan_gap(s, nx - 1);
    s->evaluated++;
}

/* Pair (k, k + 1) over the wheel and falling (G_k+1 < G_k), or not falling (>=). */
static int pair_falls(const struct contact_roll_scan *s, size_t k)
{
    int t = s->trend[k / CONTACT_ROLL_BLOCK];
    return t ? t < 0 : s->G[k + 1] < s->G[k];
}

static int pair_over_wheel(const struct contact_roll_scan *s, size_t k)
{
    return s->trend[k / CONTACT_ROLL_BLOCK] != 0 || (!isnan(s->G[k]) && !isnan(s->G[k + 1]));
}

/* Keeps valley k among the n lowest (at most CONTACT_ROLL_MAX_VALLEYS, sorted by G,
 * first of equals first); returns the new count. */
static size_t keep_valley(const double *G, size_t k, size_t *j, size_t n)
{
    if (n == CONTACT_ROLL_MAX_VALLEYS && G[j[n - 1]] <= G[k])
        return n;                  /* full, and no lower than the highest kept */
    size_t at = n < CONTACT_ROLL_MAX_VALLEYS ? n++ : n - 1;
    j[at] = k;
    for (size_t i = at; i > 0 && G[j[i]] < G[j[i - 1]]; i--) {
        size_t t = j[i];
        j[i] = j[i - 1];
        j[i - 1] = t;
    }
    return n;
}

/* Whether sample k (evaluated, over the wheel, 0 < k < nx - 1) is a valley: G_k < G_k-1
 * and G_k <= G_k+1, both neighbours over the wheel; the pairs' trends where decided. */
static int is_valley(const struct contact_roll_scan *s, size_t k)
{
    return pair_over_wheel(s, k - 1) && pair_over_wheel(s, k) && pair_falls(s, k - 1) && !pair_falls(s, k);
}

size_t contact_roll_scan_valleys(const struct contact_roll_scan *s, size_t *j)
{
    const double *G = s->G;
    size_t nx = s->r->nx, n = 0, m = nx;
    double low = 0;      /* G[m] */
    /* the evaluated samples in order of k (evaluated_end): the lowest and every valley
     * are among them; inside an undecided block both pairs of a sample are its own */
    for (size_t b = 0; b < s->nb; b++)
        for (size_t k0 = b * CONTACT_ROLL_BLOCK, k = k0, k1 = s->end[b]; k < k1; k++) {
            double v = G[k];
            if (isnan(v))
                continue;
            if (m == nx || v < low) {
                m = k;
                low = v;
            }
            /* (a comparison with a sample off the wheel, NAN, is false) */
            if (k == k0 ? k > 0 && is_valley(s, k) : v < G[k - 1] && v <= G[k + 1])
                n = keep_valley(G, k, j, n);
        }
    if (!isnan(G[nx - 1]) && (m == nx || G[nx - 1] < low))
        m = nx - 1;   /* the last sample: no valley, maybe the lowest */
    if (m == nx)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (j[i] == m)
            return n;
    if (n == CONTACT_ROLL_MAX_VALLEYS)
        n--;
    j[n++] = m;
    return n;
}

size_t contact_roll_scan_ridge(const struct contact_roll_scan *s, size_t lo, size_t hi)
{
    size_t nx = s->r->nx, jr = nx;
    double top = 0;
    /* the first highest is the range's first sample, its last, or one the samples rise
     * to and then do not: one of the evaluated */
    for (size_t k = lo + 1; k < hi; k++) {
        int have = evaluated(s, k);
        if (!have && k != lo + 1 && k + 1 != hi) {
            size_t next = (k / CONTACT_ROLL_BLOCK + 1) * CONTACT_ROLL_BLOCK;
            k = (next < hi - 1 ? next : hi - 1) - 1;
            continue;
        }
        double v = have ? s->G[k] : contact_roll_scan_gap(s, k);
        if (!isnan(v) && (jr == nx || v > top)) {
            jr = k;
            top = v;
        }
    }
    return jr;
}

size_t contact_roll_scan_rises(const struct contact_roll_scan *s, size_t j, int dir, double *sec_min)
{
    size_t nx = s->r->nx, b;
    if (j % CONTACT_ROLL_BLOCK != 0 || (dir < 0 && j == 0))
        return j;
    b = dir > 0 ? j / CONTACT_ROLL_BLOCK : j / CONTACT_ROLL_BLOCK - 1;
    if (b >= s->nb || s->trend[b] != dir)
        return j;
    *sec_min = s->r->sec_block[b];
    if (dir < 0)
        return j - CONTACT_ROLL_BLOCK;
    return j + CONTACT_ROLL_BLOCK < nx - 1 ? j + CONTACT_ROLL_BLOCK : nx - 1;
}
