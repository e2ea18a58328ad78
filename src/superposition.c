/* superposition.c — pair every State A job with its B and C, and summarise
 * (superposition.h). */
#include "superposition.h"
#include "csv.h"
#include "error.h"
#include "progress.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int same_level(double a, double b) { return fabs(a - b) <= 1e-9 * fmax(1.0, fabs(a)); }

/* options less the words that begin with one of the prefixes (NULL-terminated) */
static void options_without(const char *options, const char *const *prefixes, char *out, size_t size)
{
    size_t n = 0;
    out[0] = '\0';
    for (const char *w = options; *w;) {
        size_t len = strcspn(w, " ");
        int drop = 0;
        for (const char *const *p = prefixes; *p && !drop; p++)
            drop = !strncmp(w, *p, strlen(*p));
        if (!drop && n + len + 2 <= size)
            n += (size_t)snprintf(out + n, size - n, "%s%.*s", n ? " " : "", (int)len, w);
        w += len;
        while (*w == ' ')
            w++;
    }
}

/* The same vehicle and solver: model, params and options (reduce.h), so an A on one
 * track is never paired with a B or C on another (solver.track = lumped, fe), but for
 * the options the partner's state has none of (campaign.h): B runs without the
 * earthquake (vertical=, vertical_ratio=), C on the smooth track (irregularity_*=). */
static int same_set_but(const struct reduce_row *x, const struct reduce_row *a,
                        const char *const *prefixes)
{
    char ox[sizeof x->options], oa[sizeof a->options];
    options_without(x->options, prefixes, ox, sizeof ox);
    options_without(a->options, prefixes, oa, sizeof oa);
    return !strcmp(x->p.model, a->p.model) && !strcmp(x->params, a->params) && !strcmp(ox, oa);
}

static const char *const motion_words[] = {"vertical=", "vertical_ratio=", NULL};
static const char *const irregularity_words[] = {"irregularity_", NULL};

/* The C of an A: the same record and PGA at rest (the paper's State C), else on the
 * smooth track at A's own speed; never at a third speed. */
static const struct reduce_row *find_c(const struct reduce_set *s, const struct reduce_row *a)
{
    const struct reduce_row *best = NULL;
    for (size_t i = 0; i < s->count; i++) {
        const struct reduce_row *r = &s->rows[i];
        if (strcmp(r->p.state, "C") || !same_set_but(r, a, irregularity_words) ||
            strcmp(r->p.record, a->p.record) ||
            !same_level(r->p.pga_gal, a->p.pga_gal) ||
            (r->p.speed_kmh != 0.0 && !same_level(r->p.speed_kmh, a->p.speed_kmh)))
            continue;
        if (!best || (r->p.speed_kmh == 0.0 && best->p.speed_kmh != 0.0))
            best = r;
    }
    return best;
}

static const struct reduce_row *find_b(const struct reduce_set *s, const struct reduce_row *a)
{
    const struct reduce_row *best = NULL;
    for (size_t i = 0; i < s->count; i++) {
        const struct reduce_row *r = &s->rows[i];
        if (strcmp(r->p.state, "B") || !same_set_but(r, a, motion_words) ||
            !same_level(r->p.speed_kmh, a->p.speed_kmh))
            continue;
        if (r->seed[0] && a->seed[0] && strcmp(r->seed, a->seed))
            continue; /* another irregularity sample */
        int exact = !strcmp(r->p.record, a->p.record) && same_level(r->p.pga_gal, a->p.pga_gal);
        if (!best || exact)
            best = r;
        if (exact)
            break;
    }
    return best;
}

static void errors(double a, double b, double c, double *bc, double *abs_err, double *rel_err)
{
    *bc = b + c;
    *abs_err = fabs(a - *bc);
    *rel_err = a != 0.0 ? *abs_err / fabs(a) : NAN;
}

static int pair_cmp(const void *pa, const void *pb)
{
    const struct superposition_pair *x = pa, *y = pb;
    return reduce_row_cmp(x->a, y->a);
}

/* Summary entry for (group of key, pga, state, speed); created when absent. */
static struct superposition_summary *summary_slot(struct superposition *sp,
                                                  const struct reduce_row *key, double pga,
                                                  char state, double speed)
{
    for (size_t i = 0; i < sp->nsummary; i++) {
        struct superposition_summary *e = &sp->summary[i];
        if (e->state == state && same_level(e->pga_gal, pga) &&
            same_level(e->speed_kmh, speed) && reduce_same_curve(e->key, key))
            return e;
    }
    struct superposition_summary *e = &sp->summary[sp->nsummary++];
    e->key = key;
    e->pga_gal = pga;
    e->state = state;
    e->speed_kmh = speed;
    e->max_qp = e->max_unloading = e->min_qp = e->min_unloading = NAN;
    e->runs = 0;
    return e;
}

static double max_present(double a, double b) { return isnan(a) ? b : isnan(b) ? a : fmax(a, b); }
static double min_present(double a, double b) { return isnan(a) ? b : isnan(b) ? a : fmin(a, b); }

static void summary_add(struct superposition *sp, const struct reduce_row *key, double pga,
                        const struct reduce_row *r)
{
    struct superposition_summary *e = summary_slot(sp, key, pga, r->p.state[0], r->p.speed_kmh);
    e->max_qp = max_present(e->max_qp, r->p.max_qp);
    e->max_unloading = max_present(e->max_unloading, r->p.max_unloading);
    e->min_qp = min_present(e->min_qp, r->p.max_qp);
    e->min_unloading = min_present(e->min_unloading, r->p.max_unloading);
    e->runs++;
}

/* C once per group and PGA; B and A per speed. Pairs are sorted (record, A, speed, ...). */
static void build_summary(struct superposition *sp)
{
    for (size_t i = 0; i < sp->npairs; i++) {
        const struct superposition_pair *p = &sp->pairs[i];
        double pga = p->a->p.pga_gal;
        int c_seen = 0;
        for (size_t k = 0; k < i; k++)
            c_seen |= sp->pairs[k].c == p->c;
        if (!c_seen)
            summary_add(sp, p->a, pga, p->c);
        int b_seen = 0;
        for (size_t k = 0; k < i; k++)
            b_seen |= sp->pairs[k].b == p->b && reduce_same_curve(sp->pairs[k].a, p->a) &&
                      same_level(sp->pairs[k].a->p.pga_gal, pga);
        if (!b_seen)
            summary_add(sp, p->a, pga, p->b);
        summary_add(sp, p->a, pga, p->a);
    }
}

static int summary_cmp(const void *pa, const void *pb)
{
    const struct superposition_summary *x = pa, *y = pb;
    int c = strcmp(x->key->p.model, y->key->p.model);
    if (c == 0)
        c = strcmp(x->key->params, y->key->params);
    if (c == 0)
        c = strcmp(x->key->options, y->key->options);
    if (c == 0)
        c = strcmp(x->key->p.record, y->key->p.record);
    if (c == 0)
        c = (x->pga_gal > y->pga_gal) - (x->pga_gal < y->pga_gal);
    /* Table 6 order: C, then B and A per speed */
    if (c == 0)
        c = (x->state != 'C') - (y->state != 'C');
    if (c == 0)
        c = (x->speed_kmh > y->speed_kmh) - (x->speed_kmh < y->speed_kmh);
    if (c == 0)
        c = (x->state == 'A') - (y->state == 'A');
    return c;
}

/* One record, PGA and speed of one set: A at another seed is another sample of it. */
static int same_point(const struct reduce_row *x, const struct reduce_row *y)
{
    return reduce_same_curve(x, y) && same_level(x->p.speed_kmh, y->p.speed_kmh) &&
           same_level(x->p.pga_gal, y->p.pga_gal);
}

static struct superposition_speed *speed_slot(struct superposition *sp, const struct reduce_row *a)
{
    for (size_t i = 0; i < sp->nspeeds; i++) {
        struct superposition_speed *e = &sp->speeds[i];
        if (same_level(e->speed_kmh, a->p.speed_kmh) && reduce_set_cmp(e->key, a) == 0)
            return e;
    }
    struct superposition_speed *e = &sp->speeds[sp->nspeeds++];
    memset(e, 0, sizeof *e);
    e->key = a;
    e->speed_kmh = a->p.speed_kmh;
    return e;
}

/* (max - min) / mean of A's max Q/P over the pairs from first on that are its point (the
 * pairs are sorted by record, state, speed, PGA, set and then seed, so they are
 * consecutive); NaN with fewer than two values. */
static double seed_spread(const struct superposition *sp, size_t first)
{
    double lo = INFINITY, hi = -INFINITY, sum = 0.0;
    size_t n = 0;
    for (size_t i = first; i < sp->npairs && same_point(sp->pairs[i].a, sp->pairs[first].a); i++) {
        double q = sp->pairs[i].a->p.max_qp;
        if (isnan(q))
            continue;
        lo = fmin(lo, q);
        hi = fmax(hi, q);
        sum += q;
        n++;
    }
    double mean = n ? sum / (double)n : 0.0;
    return n >= 2 && mean > 0.0 ? (hi - lo) / mean : NAN;
}

/* The least of v (sign 1) or the largest (sign -1); NaN when n is 0. */
static double extreme_of(const double *v, size_t n, double sign)
{
    double m = NAN;
    for (size_t i = 0; i < n; i++)
        m = isnan(m) || sign * v[i] < sign * m ? v[i] : m;
    return m;
}

/* The excess of every set and the spread of every point of one set and speed; excess
 * and spread are scratch of npairs values. */
static void speed_fill(const struct superposition *sp, struct superposition_speed *e,
                       double *excess, double *spread)
{
    size_t n = 0, m = 0;
    for (size_t i = 0; i < sp->npairs; i++) {
        const struct superposition_pair *p = &sp->pairs[i];
        if (!same_level(p->a->p.speed_kmh, e->speed_kmh) || reduce_set_cmp(p->a, e->key))
            continue;
        e->sets++;
        double a = p->a->p.max_qp;
        if (a > 0.0 && !isnan(p->qp_b_plus_c)) {
            excess[n++] = (p->qp_b_plus_c - a) / a;
            e->a_above += a > p->qp_b_plus_c;
        }
        if (i == 0 || !same_point(sp->pairs[i - 1].a, p->a)) {
            double s = seed_spread(sp, i);
            if (!isnan(s))
                spread[m++] = s;
        }
    }
    e->excess_median = progress_median_s(excess, n);
    e->excess_min = extreme_of(excess, n, 1.0);
    e->excess_max = extreme_of(excess, n, -1.0);
    e->seed_points = m;
    e->spread_median = progress_median_s(spread, m);
    e->spread_max = extreme_of(spread, m, -1.0);
}

static int speed_cmp(const void *pa, const void *pb)
{
    const struct superposition_speed *x = pa, *y = pb;
    int c = reduce_set_cmp(x->key, y->key);
    return c ? c : (x->speed_kmh > y->speed_kmh) - (x->speed_kmh < y->speed_kmh);
}

/* The per-speed summary of the sorted pairs (superposition.h). */
static int build_speeds(struct superposition *sp)
{
    size_t cap = sp->npairs ? sp->npairs : 1;
    double *excess = malloc(cap * sizeof *excess), *spread = malloc(cap * sizeof *spread);
    sp->speeds = malloc(cap * sizeof *sp->speeds);
    if (!excess || !spread || !sp->speeds) {
        free(excess);
        free(spread);
        return error_run("out of memory summarising the superposition per speed");
    }
    for (size_t i = 0; i < sp->npairs; i++)
        speed_slot(sp, sp->pairs[i].a);
    if (sp->nspeeds > 1)
        qsort(sp->speeds, sp->nspeeds, sizeof *sp->speeds, speed_cmp);
    for (size_t i = 0; i < sp->nspeeds; i++)
        speed_fill(sp, &sp->speeds[i], excess, spread);
    free(excess);
    free(spread);
    return RQ_OK;
}

int superposition_compute(struct superposition *sp, const struct reduce_set *s)
{
    memset(sp, 0, sizeof *sp);
    for (size_t i = 0; i < s->count; i++) {
        char st = s->rows[i].p.state[0];
        sp->count_a += st == 'A';
        sp->count_b += st == 'B';
        sp->count_c += st == 'C';
    }
    size_t cap = sp->count_a ? sp->count_a : 1;
    sp->pairs = malloc(cap * sizeof *sp->pairs);
    sp->summary = malloc(3 * cap * sizeof *sp->summary);
    if (!sp->pairs || !sp->summary) {
        superposition_release(sp);
        return error_run("out of memory building the superposition table");
    }
    for (size_t i = 0; i < s->count; i++) {
        const struct reduce_row *a = &s->rows[i];
        if (strcmp(a->p.state, "A"))
            continue;
        const struct reduce_row *b = find_b(s, a), *c = find_c(s, a);
        if (!b || !c)
            continue;
        struct superposition_pair *p = &sp->pairs[sp->npairs++];
        p->a = a;
        p->b = b;
        p->c = c;
        errors(a->p.max_qp, b->p.max_qp, c->p.max_qp, &p->qp_b_plus_c, &p->qp_abs_err,
               &p->qp_rel_err);
        errors(a->p.max_unloading, b->p.max_unloading, c->p.max_unloading, &p->un_b_plus_c,
               &p->un_abs_err, &p->un_rel_err);
    }
    if (sp->npairs > 1)
        qsort(sp->pairs, sp->npairs, sizeof *sp->pairs, pair_cmp);
    build_summary(sp);
    if (sp->nsummary > 1)
        qsort(sp->summary, sp->nsummary, sizeof *sp->summary, summary_cmp);
    if (build_speeds(sp) != RQ_OK) {
        superposition_release(sp);
        return RQ_ERR_RUN;
    }
    /* jobs of the campaign that failed or are not done are not missing from it */
    sp->jobs_missing = sp->npairs == 0 && (s->queued_a || s->queued_b);
    if (sp->count_a == 0 && s->queued_a)
        snprintf(sp->note, sizeof sp->note,
                 "no State A (running train under the earthquake) results: the campaign's "
                 "%zu State A job%s failed or %s not done ('railquake status' says which)",
                 s->queued_a, s->queued_a == 1 ? "" : "s", s->queued_a == 1 ? "is" : "are");
    else if (sp->count_a == 0)
        snprintf(sp->note, sizeof sp->note,
                 "no State A (running train under the earthquake) results: the 3D runs "
                 "of States A and B are not in this campaign, so A against B + C cannot be checked");
    else if (sp->npairs == 0)
        snprintf(sp->note, sizeof sp->note,
                 "%zu State A results, but none has both a State B run (same speed) and a "
                 "State C run (same record and PGA) of the same model and parameters%s",
                 sp->count_a, s->queued_b ? "; State B jobs of the campaign failed or are not "
                                            "done ('railquake status' says which)" : "");
    return RQ_OK;
}

void superposition_release(struct superposition *sp)
{
    free(sp->pairs);
    free(sp->summary);
    free(sp->speeds);
    memset(sp, 0, sizeof *sp);
}

void superposition_write_csv(const struct superposition *sp, FILE *fp)
{
    static const char *const header[] = {
        "model", "params", "record", "pga_gal", "pga_g", "speed_kmh", "seed",
        "qp_a", "qp_b", "qp_c", "qp_b_plus_c", "qp_abs_err", "qp_rel_err",
        "unloading_a", "unloading_b", "unloading_c", "unloading_b_plus_c",
        "unloading_abs_err", "unloading_rel_err", "job_a", "job_b", "job_c", "options",
    };
    for (size_t k = 0; k < sizeof header / sizeof header[0]; k++)
        csv_put_text(fp, header[k], k == 0);
    csv_end_row(fp);
    for (size_t i = 0; i < sp->npairs; i++) {
        const struct superposition_pair *p = &sp->pairs[i];
        const struct peaks *a = &p->a->p, *b = &p->b->p, *c = &p->c->p;
        csv_put_text(fp, a->model, 1);
        csv_put_text(fp, p->a->params, 0);
        csv_put_text(fp, a->record, 0);
        csv_put_number(fp, a->pga_gal, 10, 0);
        csv_put_number(fp, a->pga_g, 10, 0);
        csv_put_number(fp, a->speed_kmh, 10, 0);
        csv_put_text(fp, p->a->seed, 0);
        const double nums[] = {
            a->max_qp, b->max_qp, c->max_qp, p->qp_b_plus_c, p->qp_abs_err, p->qp_rel_err,
            a->max_unloading, b->max_unloading, c->max_unloading, p->un_b_plus_c,
            p->un_abs_err, p->un_rel_err,
        };
        for (size_t k = 0; k < sizeof nums / sizeof nums[0]; k++)
            csv_put_number(fp, nums[k], 10, 0);
        csv_put_text(fp, a->job_id, 0);
        csv_put_text(fp, b->job_id, 0);
        csv_put_text(fp, c->job_id, 0);
        csv_put_text(fp, p->a->options, 0);
        csv_end_row(fp);
    }
}

void superposition_write_summary_csv(const struct superposition *sp, FILE *fp)
{
    static const char *const header[] = {
        "model", "params", "record", "pga_gal", "pga_g", "state", "speed_kmh",
        "max_qp", "max_unloading", "min_qp", "min_unloading", "runs", "options",
    };
    for (size_t k = 0; k < sizeof header / sizeof header[0]; k++)
        csv_put_text(fp, header[k], k == 0);
    csv_end_row(fp);
    for (size_t i = 0; i < sp->nsummary; i++) {
        const struct superposition_summary *e = &sp->summary[i];
        char state[2] = {e->state, '\0'};
        csv_put_text(fp, e->key->p.model, 1);
        csv_put_text(fp, e->key->params, 0);
        csv_put_text(fp, e->key->p.record, 0);
        csv_put_number(fp, e->pga_gal, 10, 0);
        csv_put_number(fp, e->pga_gal / REDUCE_GAL_PER_G, 10, 0);
        csv_put_text(fp, state, 0);
        csv_put_number(fp, e->speed_kmh, 10, 0);
        csv_put_number(fp, e->max_qp, 10, 0);
        csv_put_number(fp, e->max_unloading, 10, 0);
        csv_put_number(fp, e->min_qp, 10, 0);
        csv_put_number(fp, e->min_unloading, 10, 0);
        csv_put_number(fp, (double)e->runs, 10, 0);
        csv_put_text(fp, e->key->options, 0);
        csv_end_row(fp);
    }
}
