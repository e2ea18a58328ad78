/* fragility_table.c — stripes, fits and bootstrap bands of a campaign
 * (fragility_table.h). */
#include "fragility_table.h"
#include "csv.h"
#include "error.h"
#include "rng.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const fragility_im_name[FRAGILITY_NIM] = {"pga_gal", "pgv_cm_s", "si_cm"};

void fragility_options_default(struct fragility_options *o)
{
    o->probability = FRAGILITY_DEFAULT_PROBABILITY;
    o->bootstrap = FRAGILITY_DEFAULT_BOOTSTRAP;
    o->seed = FRAGILITY_DEFAULT_SEED;
}

/* ---- one group: its motions and stripes ---------------------------------------------- */

struct motion {
    const struct reduce_row *const *rows;   /* sorted by PGA */
    size_t n;
    double per_gal[FRAGILITY_NIM];          /* IM per gal of PGA (PGA: 1) */
    struct threshold_point *pts;            /* the levels of the current index */
    size_t npts;
    struct threshold_crossing c;            /* first crossing of the current limit */
};

struct group {
    struct motion *m;
    size_t nm;
    double *stripe;         /* stripe PGA levels (gal), ascending */
    size_t ns;
    signed char *out;       /* nm x ns outcomes: 1 reached, 0 not, -1 unknown */
    struct fragility_point *pts;    /* nm x ns + ns scratch points */
    double *boot;           /* 3 x bootstrap scratch */
    size_t *draw;           /* bootstrap multiplicities, nm */
};

static int same_level(double a, double b) { return fabs(a - b) <= 1e-6 * fmax(1.0, fabs(a)); }

static int text_cmp(const char *a, const char *b) { return strcmp(a, b); }

static int group_cmp(const struct reduce_row *a, const struct reduce_row *b)
{
    int c = reduce_set_cmp(a, b);
    if (!c)
        c = text_cmp(a->p.state, b->p.state);
    if (!c)
        c = (a->p.speed_kmh > b->p.speed_kmh) - (a->p.speed_kmh < b->p.speed_kmh);
    return c;
}

static int motion_cmp(const struct reduce_row *a, const struct reduce_row *b)
{
    int c = text_cmp(a->p.record, b->p.record);
    return c ? c : text_cmp(a->seed, b->seed);
}

static int row_qsort(const void *pa, const void *pb)
{
    const struct reduce_row *a = *(const struct reduce_row *const *)pa;
    const struct reduce_row *b = *(const struct reduce_row *const *)pb;
    int c = group_cmp(a, b);
    if (!c)
        c = motion_cmp(a, b);
    if (!c)
        c = (a->p.pga_gal > b->p.pga_gal) - (a->p.pga_gal < b->p.pga_gal);
    return c;
}

static int dbl_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void per_gal(struct motion *m)
{
    m->per_gal[FRAGILITY_PGA] = 1.0;
    m->per_gal[FRAGILITY_PGV] = m->per_gal[FRAGILITY_SI] = NAN;
    for (size_t i = 0; i < m->n; i++) {
        const struct peaks *p = &m->rows[i]->p;
        if (!(p->pga_gal > 0))
            continue;
        if (isnan(m->per_gal[FRAGILITY_PGV]) && p->pgv_cm_s > 0)
            m->per_gal[FRAGILITY_PGV] = p->pgv_cm_s / p->pga_gal;
        if (isnan(m->per_gal[FRAGILITY_SI]) && p->si_cm > 0)
            m->per_gal[FRAGILITY_SI] = p->si_cm / p->pga_gal;
    }
}

/* The stripes: levels that at least two motions were run at (one, for one motion). */
static int find_stripes(struct group *g)
{
    size_t total = 0;
    for (size_t r = 0; r < g->nm; r++)
        total += g->m[r].n;
    double *lv = malloc((total ? total : 1) * sizeof *lv);
    if (!lv)
        return error_run("out of memory finding the fragility stripes");
    size_t n = 0;
    for (size_t r = 0; r < g->nm; r++)
        for (size_t i = 0; i < g->m[r].n; i++)
            if (i == 0 || !same_level(g->m[r].rows[i]->p.pga_gal, g->m[r].rows[i - 1]->p.pga_gal))
                lv[n++] = g->m[r].rows[i]->p.pga_gal;   /* once per motion */
    qsort(lv, n, sizeof *lv, dbl_cmp);
    g->ns = 0;
    for (size_t i = 0; i < n;) {
        size_t j = i;
        while (j < n && same_level(lv[j], lv[i]))
            j++;
        if (j - i >= (g->nm < 2 ? 1 : 2) && lv[i] > 0)
            lv[g->ns++] = lv[i];
        i = j;
    }
    g->stripe = lv;
    return RQ_OK;
}

/* The levels of motion m for index ix (same level twice: the larger value). */
static void motion_points(struct motion *m, enum threshold_index ix)
{
    m->npts = 0;
    for (size_t i = 0; i < m->n; i++) {
        const struct peaks *p = &m->rows[i]->p;
        double v = threshold_index_value(p, ix);
        if (!strcmp(p->status, "derailed"))
            v = INFINITY; /* a derailed run reaches every limit */
        if (m->npts && same_level(m->pts[m->npts - 1].pga_gal, p->pga_gal)) {
            double *w = &m->pts[m->npts - 1].value;
            if (isnan(*w) || v > *w)
                *w = v;
            continue;
        }
        struct threshold_point *q = &m->pts[m->npts++];
        q->pga_gal = p->pga_gal;
        q->value = v;
        q->pgv_cm_s = p->pgv_cm_s;
        q->si_cm = p->si_cm;
        q->stop_impacts = m->rows[i]->p.stop_impacts;
    }
}

/* Outcome of motion m at stripe level x for its current crossing. */
static signed char outcome(const struct motion *m, double x)
{
    int reached = m->c.status == THRESHOLD_REACHED || m->c.status == THRESHOLD_AT_LOWEST;
    double first = m->c.upper_gal;
    if (reached && (x > first || same_level(x, first)))
        return 1;
    for (size_t i = 0; i < m->npts; i++)
        if (same_level(m->pts[i].pga_gal, x))
            return isnan(m->pts[i].value) ? -1 : 0;
    return -1;
}

/* ---- fits -------------------------------------------------------------------------------- */

static size_t stripe_points(const struct group *g, const size_t *mult, struct fragility_point *pts)
{
    for (size_t j = 0; j < g->ns; j++) {
        pts[j].im = g->stripe[j];
        pts[j].n = pts[j].z = 0;
        for (size_t r = 0; r < g->nm; r++) {
            signed char o = g->out[r * g->ns + j];
            double w = mult ? (double)mult[r] : 1.0;
            if (o >= 0) {
                pts[j].n += w;
                pts[j].z += w * o;
            }
        }
    }
    return g->ns;
}

/* Each motion's trials at the stripes in the IM's units, weighted by its multiplicity
 * (NULL: 1 each; a motion drawn 0 times adds none). */
static size_t bernoulli_points(const struct group *g, enum fragility_im im, const size_t *mult,
                               struct fragility_point *pts)
{
    size_t k = 0;
    for (size_t r = 0; r < g->nm; r++) {
        double f = g->m[r].per_gal[im], w = mult ? (double)mult[r] : 1.0;
        if (!(f > 0) || !(w > 0))
            continue;
        for (size_t j = 0; j < g->ns; j++) {
            signed char o = g->out[r * g->ns + j];
            if (o < 0)
                continue;
            pts[k].im = g->stripe[j] * f;
            pts[k].n = w;
            pts[k].z = w * o;
            k++;
        }
    }
    return k;
}

/* The fit's points of one IM (mult as above). */
static size_t im_points(const struct group *g, enum fragility_im im, const size_t *mult,
                        struct fragility_point *pts)
{
    return im == FRAGILITY_PGA ? stripe_points(g, mult, pts) : bernoulli_points(g, im, mult, pts);
}

/* The q-th percentile of v[0..n) (sorted here), linear between ranks; an infinite end
 * of the pair is the value wherever the rank lies past the finite one. */
static double percentile(double *v, size_t n, double q)
{
    if (n == 0)
        return NAN;
    qsort(v, n, sizeof *v, dbl_cmp);
    double pos = q * (double)(n - 1), f;
    size_t i = (size_t)pos;
    if (i + 1 >= n)
        return v[n - 1];
    f = pos - (double)i;
    if (isinf(v[i]) || isinf(v[i + 1]))
        return f > 0 ? v[i + 1] : v[i];
    return v[i] + f * (v[i + 1] - v[i]);
}

/* Bootstrap over motions (in every IM: a motion's outcomes at the levels are one draw, not
 * independent trials): the 95 % percentile band of theta, beta and the IM at p over
 * every resample, each at what its stripes say (fragility_limits): a resample in which
 * no motion reaches puts theta and the IM above every level run, so a band that such
 * resamples reach has an open end (infinite; empty in fragility.csv). Resamples that say
 * nothing of a value (beta where none or all reached) are left out of its band. */
static void bootstrap(struct group *g, const struct fragility_options *o, struct fragility_row *row)
{
    struct rng rng;
    rng_seed(&rng, o->seed);
    double *th = g->boot, *be = g->boot + o->bootstrap, *xp = g->boot + 2 * o->bootstrap;
    size_t nth = 0, nbe = 0, nxp = 0;
    memset(row->boot_kind, 0, sizeof row->boot_kind);
    for (int b = 0; b < o->bootstrap; b++) {
        memset(g->draw, 0, g->nm * sizeof *g->draw);
        for (size_t k = 0; k < g->nm; k++)
            g->draw[(size_t)(rng_uniform(&rng) * (double)g->nm)]++;
        size_t n = im_points(g, row->im, g->draw, g->pts);
        struct fragility_fit f;
        double t, bb, x;
        fragility_fit_mle(g->pts, n, &f);
        row->boot_kind[fragility_limits(g->pts, n, &f, o->probability, &t, &bb, &x)]++;
        if (!isnan(t))
            th[nth++] = t;
        if (!isnan(bb))
            be[nbe++] = bb;
        if (!isnan(x))
            xp[nxp++] = x;
    }
    row->boot_total = o->bootstrap;
    row->theta_lo = percentile(th, nth, 0.025);
    row->theta_hi = percentile(th, nth, 0.975);
    row->beta_lo = percentile(be, nbe, 0.025);
    row->beta_hi = percentile(be, nbe, 0.975);
    row->im_at_p_lo = percentile(xp, nxp, 0.025);
    row->im_at_p_hi = percentile(xp, nxp, 0.975);
}

/* The asymptotic band: +-1.96 SE of ln theta and of ln beta (fragility_beta_band). */
static void fisher_band(const struct fragility_options *o, struct fragility_row *row)
{
    const struct fragility_fit *f = &row->fit;
    if (f->status != FRAGILITY_OK)
        return;
    double zq = fragility_norm_quantile(o->probability);
    row->theta_lo = f->theta * exp(-1.96 * f->se_ln_theta);
    row->theta_hi = f->theta * exp(1.96 * f->se_ln_theta);
    fragility_beta_band(f->beta, f->se_beta, &row->beta_lo, &row->beta_hi);
    double sd = sqrt(fmax(0.0, f->se_ln_theta * f->se_ln_theta + zq * zq * f->se_beta * f->se_beta +
                                   2 * zq * f->cov_ln_theta_beta));
    row->im_at_p_lo = row->im_at_p * exp(-1.96 * sd);
    row->im_at_p_hi = row->im_at_p * exp(1.96 * sd);
}

static int push(struct fragility_table *t, const struct fragility_row *row)
{
    if (t->count == t->alloc) {
        size_t n = t->alloc ? 2 * t->alloc : 32;
        struct fragility_row *p = realloc(t->rows, n * sizeof *p);
        if (!p)
            return error_run("out of memory building the fragility table");
        t->rows = p;
        t->alloc = n;
    }
    t->rows[t->count++] = *row;
    return RQ_OK;
}

/* The three rows (PGA, PGV, SI) of one index and limit. */
static int fit_limit(struct fragility_table *t, struct group *g, enum threshold_index ix, double limit)
{
    const struct reduce_row *first = g->m[0].rows[0];
    double min_im[FRAGILITY_NIM] = {NAN, NAN, NAN};
    int min_at_lowest[FRAGILITY_NIM] = {0, 0, 0};
    size_t reached = 0;
    for (size_t r = 0; r < g->nm; r++) {
        struct motion *m = &g->m[r];
        threshold_cross(m->pts, m->npts, limit, &m->c);
        if (m->c.status == THRESHOLD_REACHED || m->c.status == THRESHOLD_AT_LOWEST) {
            reached++;
            double v[FRAGILITY_NIM] = {m->c.pga_gal, m->c.pgv_cm_s, m->c.si_cm};
            for (int k = 0; k < FRAGILITY_NIM; k++)
                if (!isnan(v[k]) && (isnan(min_im[k]) || v[k] < min_im[k])) {
                    min_im[k] = v[k];
                    min_at_lowest[k] = m->c.status == THRESHOLD_AT_LOWEST;
                }
        }
        for (size_t j = 0; j < g->ns; j++)
            g->out[r * g->ns + j] = outcome(m, g->stripe[j]);
    }
    /* Only complete stripes: a motion's outcome is unknown above its last level when it
     * has not reached this limit there (the ladder stops at its own limit), and leaving
     * it out would keep only the motions that reached: a biased fraction. */
    size_t complete = 0;
    for (size_t j = 0; j < g->ns; j++) {
        int all = 1;
        for (size_t r = 0; r < g->nm; r++)
            all &= g->out[r * g->ns + j] >= 0;
        for (size_t r = 0; !all && r < g->nm; r++)
            g->out[r * g->ns + j] = -1;
        complete += (size_t)all;
    }
    for (int im = 0; im < FRAGILITY_NIM; im++) {
        struct fragility_row row;
        memset(&row, 0, sizeof row);
        row.model = first->p.model;
        row.params = first->params;
        row.state = first->p.state;
        row.options = first->options;
        row.speed_kmh = first->p.speed_kmh;
        row.index = ix;
        row.limit = limit;
        row.im = (enum fragility_im)im;
        row.motions = g->nm;
        row.stripes = complete;
        row.reached = reached;
        row.min_over_motions = min_im[im];
        row.min_at_lowest = min_at_lowest[im];
        row.theta_lo = row.theta_hi = row.beta_lo = row.beta_hi = NAN;
        row.im_at_p_lo = row.im_at_p_hi = NAN;
        size_t n = im_points(g, (enum fragility_im)im, NULL, g->pts);
        size_t used = 0;
        for (size_t k = 0; k < n; k++)
            if (g->pts[k].n > 0)
                g->pts[used++] = g->pts[k];
        n = used;
        for (size_t k = 0; k < n; k++)
            row.trials += g->pts[k].n;
        fragility_fit_mle(g->pts, n, &row.fit);
        row.im_at_p = fragility_im_at(&row.fit, t->opt.probability);
        if (im == FRAGILITY_PGA) {
            row.stripe = malloc((n ? n : 1) * sizeof *row.stripe);
            if (!row.stripe)
                return error_run("out of memory building the fragility table");
            for (size_t k = 0; k < n; k++)
                row.stripe[k] = (struct fragility_stripe){g->pts[k].im, g->pts[k].n, g->pts[k].z};
        }
        if (row.fit.status == FRAGILITY_OK && t->opt.bootstrap > 0)
            bootstrap(g, &t->opt, &row);
        else if (im != FRAGILITY_PGA)
            fisher_band(&t->opt, &row);
        int rc = push(t, &row);
        if (rc < 0) {
            free(row.stripe);
            return rc;
        }
    }
    return RQ_OK;
}

static void group_release(struct group *g)
{
    for (size_t r = 0; r < g->nm; r++)
        free(g->m[r].pts);
    free(g->m);
    free(g->stripe);
    free(g->out);
    free(g->pts);
    free(g->boot);
    free(g->draw);
    memset(g, 0, sizeof *g);
}

/* rows[0..n) are one group, sorted by motion then PGA. */
static int fit_group(struct fragility_table *t, const struct reduce_row *const *rows, size_t n,
                     const struct threshold_limits *lim)
{
    struct group g;
    memset(&g, 0, sizeof g);
    int rc = RQ_OK;
    size_t nm = 0;
    for (size_t i = 0; i < n; i++)
        nm += i == 0 || motion_cmp(rows[i], rows[i - 1]) != 0;
    g.m = calloc(nm, sizeof *g.m);
    if (!g.m)
        goto oom;
    for (size_t i = 0; i < n;) {
        size_t j = i;
        while (j < n && motion_cmp(rows[i], rows[j]) == 0)
            j++;
        struct motion *m = &g.m[g.nm++];
        m->rows = rows + i;
        m->n = j - i;
        per_gal(m);
        if (!(m->pts = malloc(m->n * sizeof *m->pts)))
            goto oom;
        i = j;
    }
    if ((rc = find_stripes(&g)) < 0)
        goto done;
    size_t cells = g.nm * (g.ns ? g.ns : 1);
    g.out = malloc(cells);
    g.pts = malloc((cells + g.ns + 1) * sizeof *g.pts);
    g.boot = malloc((3 * (size_t)t->opt.bootstrap + 1) * sizeof *g.boot);
    g.draw = malloc(g.nm * sizeof *g.draw);
    if (!g.out || !g.pts || !g.boot || !g.draw)
        goto oom;
    for (size_t b = 0; b < lim->nix && rc == RQ_OK; b++) {
        enum threshold_index ix = lim->ix[b];
        for (size_t r = 0; r < g.nm; r++)
            motion_points(&g.m[r], ix);
        size_t nl;
        const double *limits = threshold_limits_of(lim, ix, &nl);
        for (size_t k = 0; k < nl && rc == RQ_OK; k++)
            rc = fit_limit(t, &g, ix, limits[k]);
    }
done:
    group_release(&g);
    return rc;
oom:
    group_release(&g);
    return error_run("out of memory building the fragility table");
}

int fragility_table_compute(struct fragility_table *t, const struct reduce_set *s,
                            const struct threshold_limits *lim_in, const struct fragility_options *o)
{
    memset(t, 0, sizeof *t);
    t->opt = *o;
    if (!(o->probability > 0 && o->probability < 1) || o->bootstrap < 0)
        return error_input("command line", 0, "fragility: probability %g outside (0, 1) or "
                           "bootstrap %d < 0", o->probability, o->bootstrap);
    struct threshold_limits lim;
    threshold_limits_with_warning(lim_in, &lim);
    const struct reduce_row **rows = malloc((s->count ? s->count : 1) * sizeof *rows);
    if (!rows)
        return error_run("out of memory building the fragility table");
    size_t n = 0;
    for (size_t i = 0; i < s->count; i++) {
        const struct peaks *p = &s->rows[i].p;
        if ((p->state[0] == 'A' || p->state[0] == 'C') && p->pga_gal > 0)
            rows[n++] = &s->rows[i];
    }
    qsort(rows, n, sizeof *rows, row_qsort);
    int rc = RQ_OK;
    for (size_t i = 0; i < n && rc == RQ_OK;) {
        size_t j = i;
        while (j < n && group_cmp(rows[i], rows[j]) == 0)
            j++;
        rc = fit_group(t, rows + i, j - i, &lim);
        i = j;
    }
    free(rows);
    if (rc < 0)
        fragility_table_release(t);
    return rc;
}

void fragility_table_release(struct fragility_table *t)
{
    for (size_t i = 0; i < t->count; i++)
        free(t->rows[i].stripe);
    free(t->rows);
    memset(t, 0, sizeof *t);
}

void fragility_band_text(const struct fragility_row *r, char *buf, size_t size)
{
    static const char *const kind[FRAGILITY_LIMIT_KINDS] = {
        "fitted", "separated", "none reaching", "all reaching", "a flat share", "one level"};
    int len = snprintf(buf, size, "bootstrap %d", r->boot_total);
    if (r->boot_kind[FRAGILITY_FITTED] == r->boot_total)
        return;
    for (int k = 0, first = 1; k < FRAGILITY_LIMIT_KINDS && len >= 0 && (size_t)len < size; k++)
        if (r->boot_kind[k]) {
            len += snprintf(buf + len, size - (size_t)len, "%s%d %s", first ? ": " : ", ", r->boot_kind[k], kind[k]);
            first = 0;
        }
}

static const char *status_name(enum fragility_status st)
{
    return st == FRAGILITY_OK ? "fitted" : st == FRAGILITY_SEPARATED ? "separated" : "no fit";
}

void fragility_table_write_csv(const struct fragility_table *t, FILE *fp)
{
    static const char *const header[] = {
        "model", "params", "state", "speed_kmh", "index", "limit", "im", "status", "motions",
        "reached", "stripes", "trials", "theta", "beta", "se_ln_theta", "se_beta", "theta_lo",
        "theta_hi", "beta_lo", "beta_hi", "probability", "im_at_probability",
        "im_at_probability_lo", "im_at_probability_hi", "band", "min_over_motions", "options",
    };
    for (size_t k = 0; k < sizeof header / sizeof header[0]; k++)
        csv_put_text(fp, header[k], k == 0);
    csv_end_row(fp);
    for (size_t i = 0; i < t->count; i++) {
        const struct fragility_row *r = &t->rows[i];
        char band[192] = "";
        if (r->boot_total)
            fragility_band_text(r, band, sizeof band);
        else if (r->im != FRAGILITY_PGA && r->fit.status == FRAGILITY_OK)
            snprintf(band, sizeof band, "asymptotic");
        csv_put_text(fp, r->model, 1);
        csv_put_text(fp, r->params, 0);
        csv_put_text(fp, r->state, 0);
        csv_put_number(fp, r->speed_kmh, 10, 0);
        csv_put_text(fp, threshold_index_name(r->index), 0);
        csv_put_number(fp, r->limit, 10, 0);
        csv_put_text(fp, fragility_im_name[r->im], 0);
        csv_put_text(fp, status_name(r->fit.status), 0);
        csv_put_number(fp, (double)r->motions, 10, 0);
        csv_put_number(fp, (double)r->reached, 10, 0);
        csv_put_number(fp, (double)r->stripes, 10, 0);
        csv_put_number(fp, r->trials, 10, 0);
        const double v[] = {r->fit.theta, r->fit.beta, r->fit.se_ln_theta, r->fit.se_beta,
                            r->theta_lo, r->theta_hi, r->beta_lo, r->beta_hi, t->opt.probability,
                            r->im_at_p, r->im_at_p_lo, r->im_at_p_hi};
        for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
            csv_put_number(fp, isinf(v[k]) ? NAN : v[k], 8, 0);   /* an open end: empty */
        csv_put_text(fp, band, 0);
        csv_put_number(fp, r->min_over_motions, 8, 0);
        csv_put_text(fp, r->options, 0);
        csv_end_row(fp);
    }
}
