/* threshold.c — first crossing of a limit along PGA, per record and governing
 * (threshold.h). */
#include "threshold.h"
#include "csv.h"
#include "error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double default_qp[] = {0.10, 0.15, 0.20, 0.25, 0.30};
static const double default_unloading[] = {0.3, 0.4, 0.5, 0.6};
static const double default_lift_mm[] = {1.0};

const char *threshold_status_name(enum threshold_status st)
{
    switch (st) {
    case THRESHOLD_REACHED: return "reached";
    case THRESHOLD_AT_LOWEST: return "at lowest level";
    case THRESHOLD_NOT_REACHED: return "not reached";
    case THRESHOLD_NO_DATA: return "no data";
    case THRESHOLD_INCOMPLETE: return "incomplete";
    }
    return "?";
}

int threshold_unreached(enum threshold_status st)
{
    return st == THRESHOLD_NOT_REACHED || st == THRESHOLD_INCOMPLETE;
}

static const char *const index_names[THRESHOLD_NINDEX] = {
    "max_qp", "max_unloading", "max_qp_005", "max_qp_2m", "max_hp", "max_lift_mm",
};

const char *threshold_index_name(enum threshold_index ix)
{
    return ix < THRESHOLD_NINDEX ? index_names[ix] : "?";
}

int threshold_is_qp_basis(enum threshold_index ix)
{
    return ix != THRESHOLD_UNLOADING && ix != THRESHOLD_LIFT;
}

int threshold_parse_basis_quiet(const char *name, enum threshold_index *out)
{
    for (int i = 0; i < THRESHOLD_NINDEX; i++)
        if (!strcmp(name, index_names[i])) {
            *out = (enum threshold_index)i;
            return RQ_OK;
        }
    return RQ_ERR_INPUT;
}

int threshold_parse_basis(const char *name, const char *what, enum threshold_index *out)
{
    if (threshold_parse_basis_quiet(name, out) == RQ_OK)
        return RQ_OK;
    return error_input("command line", 0, "%s: '%s' is not max_qp, max_unloading, max_qp_005,"
                       " max_qp_2m, max_hp or max_lift_mm", what, name);
}

double threshold_index_value(const struct peaks *p, enum threshold_index ix)
{
    switch (ix) {
    case THRESHOLD_QP: return p->max_qp;
    case THRESHOLD_UNLOADING: return p->max_unloading;
    case THRESHOLD_QP_005: return p->max_qp_005;
    case THRESHOLD_QP_2M: return p->max_qp_2m;
    case THRESHOLD_HP: return p->max_hp;
    case THRESHOLD_LIFT: return p->max_lift_mm;
    case THRESHOLD_NINDEX: break;
    }
    return NAN;
}

const double *threshold_limits_of(const struct threshold_limits *lim, enum threshold_index ix,
                                  size_t *n)
{
    if (ix == THRESHOLD_LIFT) {
        *n = lim->nlift;
        return lim->lift_mm;
    }
    *n = threshold_is_qp_basis(ix) ? lim->nqp : lim->nunloading;
    return threshold_is_qp_basis(ix) ? lim->qp : lim->unloading;
}

/* Interpolation between two levels: the fraction f of the way from lo to hi. */
static double lerp(double lo, double hi, double f) { return lo + f * (hi - lo); }

void threshold_cross(const struct threshold_point *pts, size_t n, double limit,
                     struct threshold_crossing *out)
{
    out->status = THRESHOLD_NO_DATA;
    out->pga_gal = out->pga_g = out->pgv_cm_s = out->si_cm = NAN;
    out->lower_gal = out->upper_gal = out->max_level_gal = NAN;
    out->levels = 0;
    out->missing_above = 0;
    out->stop_impacts = NAN;
    const struct threshold_point *prev = NULL;
    for (size_t i = 0; i < n; i++) {
        const struct threshold_point *p = &pts[i];
        if (isnan(p->value) || isnan(p->pga_gal))
            continue;
        out->levels++;
        out->max_level_gal = p->pga_gal;
        if (out->status == THRESHOLD_REACHED || out->status == THRESHOLD_AT_LOWEST)
            continue; /* first crossing found; keep counting levels */
        if (p->value >= limit) {
            out->stop_impacts = p->stop_impacts;
            if (!prev) {
                out->status = THRESHOLD_AT_LOWEST;
                out->pga_gal = p->pga_gal;
                out->pgv_cm_s = p->pgv_cm_s;
                out->si_cm = p->si_cm;
                out->upper_gal = p->pga_gal;
            } else {
                /* prev->value < limit <= p->value, so the denominator is > 0 */
                double f = (limit - prev->value) / (p->value - prev->value);
                out->status = THRESHOLD_REACHED;
                out->pga_gal = lerp(prev->pga_gal, p->pga_gal, f);
                out->pgv_cm_s = lerp(prev->pgv_cm_s, p->pgv_cm_s, f);
                out->si_cm = lerp(prev->si_cm, p->si_cm, f);
                out->lower_gal = prev->pga_gal;
                out->upper_gal = p->pga_gal;
            }
            out->pga_g = out->pga_gal / REDUCE_GAL_PER_G;
        } else {
            out->status = THRESHOLD_NOT_REACHED;
        }
        prev = p;
    }
}

void threshold_limits_default(struct threshold_limits *lim)
{
    memset(lim, 0, sizeof *lim);
    lim->nqp = sizeof default_qp / sizeof default_qp[0];
    memcpy(lim->qp, default_qp, sizeof default_qp);
    lim->nunloading = sizeof default_unloading / sizeof default_unloading[0];
    memcpy(lim->unloading, default_unloading, sizeof default_unloading);
    lim->nlift = sizeof default_lift_mm / sizeof default_lift_mm[0];
    memcpy(lim->lift_mm, default_lift_mm, sizeof default_lift_mm);
    lim->ix[0] = THRESHOLD_QP;
    lim->ix[1] = THRESHOLD_UNLOADING;
    lim->nix = 2;
}

static int double_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int threshold_parse_limits(const char *arg, const char *what, double *out, size_t *n)
{
    size_t k = 0;
    const char *s = arg;
    for (;;) {
        char *end;
        double v = strtod(s, &end);
        if (end == s || (*end && *end != ',') || !isfinite(v) || v <= 0)
            return error_input("command line", 0, "%s: '%s' is not a list of numbers > 0",
                               what, arg);
        if (k == THRESHOLD_MAX_LIMITS)
            return error_input("command line", 0, "%s: more than %d limits", what,
                               THRESHOLD_MAX_LIMITS);
        out[k++] = v;
        if (!*end)
            break;
        s = end + 1;
    }
    qsort(out, k, sizeof *out, double_cmp);
    size_t m = 0;
    for (size_t i = 0; i < k; i++)
        if (m == 0 || out[i] != out[m - 1])
            out[m++] = out[i];
    *n = m;
    return RQ_OK;
}

/* ---- building the table ------------------------------------------------------------ */

static int push_row(struct threshold_table *t, const struct threshold_row *row)
{
    if (t->count == t->alloc) {
        size_t n = t->alloc ? 2 * t->alloc : 64;
        struct threshold_row *p = realloc(t->rows, n * sizeof *p);
        if (!p)
            return error_run("out of memory building the threshold table");
        t->rows = p;
        t->alloc = n;
    }
    t->rows[t->count++] = *row;
    return RQ_OK;
}

/* A group: a set (model, params, options) at one speed (threshold_same_set). */
static int group_cmp(const struct reduce_row *a, const struct reduce_row *b)
{
    int c = reduce_set_cmp(a, b);
    return c ? c : (a->p.speed_kmh > b->p.speed_kmh) - (a->p.speed_kmh < b->p.speed_kmh);
}

/* One State C curve: a record of one group. The queue's missing levels (s->missing)
 * are of every state: those of the other states are not this curve's. */
static int same_c_curve(const struct reduce_row *a, const struct reduce_row *b)
{
    return !strcmp(a->p.state, "C") && !strcmp(b->p.state, "C") && group_cmp(a, b) == 0 &&
           !strcmp(a->p.record, b->p.record);
}

static const char *opt_of(const char *s) { return s ? s : ""; }

int threshold_same_set(const struct threshold_row *a, const struct threshold_row *b)
{
    return !strcmp(a->model, b->model) && !strcmp(a->params, b->params) &&
           !strcmp(opt_of(a->options), opt_of(b->options)) && a->speed_kmh == b->speed_kmh;
}

static int curve_qsort_cmp(const void *pa, const void *pb)
{
    const struct reduce_row *a = *(const struct reduce_row *const *)pa;
    const struct reduce_row *b = *(const struct reduce_row *const *)pb;
    int c = group_cmp(a, b);
    if (c == 0)
        c = strcmp(a->p.record, b->p.record);
    if (c == 0)
        c = (a->p.pga_gal > b->p.pga_gal) - (a->p.pga_gal < b->p.pga_gal);
    return c;
}

static int same_level(double a, double b) { return fabs(a - b) <= 1e-9 * fmax(1.0, fabs(a)); }

/* Larger of two values, NaN counting as absent. */
static double max_present(double a, double b) { return isnan(a) ? b : isnan(b) ? a : fmax(a, b); }

/* The levels of one curve (rows[0..n), sorted by PGA) for one index. */
static size_t curve_points(const struct reduce_row *const *rows, size_t n,
                           enum threshold_index ix, struct threshold_point *pts)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        const struct peaks *p = &rows[i]->p;
        double v = threshold_index_value(p, ix);
        /* a derailed run reaches every limit (the ladder stops there too), of an index the
         * run has: a train at rest has no 2 m average (max_qp_2m empty: no data) */
        if (!strcmp(p->status, "derailed") && !(ix == THRESHOLD_QP_2M && !(p->speed_kmh > 0)))
            v = INFINITY;
        if (m > 0 && same_level(pts[m - 1].pga_gal, p->pga_gal)) {
            pts[m - 1].value = max_present(pts[m - 1].value, v);
            pts[m - 1].stop_impacts = max_present(pts[m - 1].stop_impacts, rows[i]->p.stop_impacts);
            continue;
        }
        pts[m].pga_gal = p->pga_gal;
        pts[m].value = v;
        pts[m].pgv_cm_s = p->pgv_cm_s;
        pts[m].si_cm = p->si_cm;
        pts[m].stop_impacts = rows[i]->p.stop_impacts;
        m++;
    }
    return m;
}

/* A curve not reached up to its highest level is incomplete when levels of it above
 * that failed or are not done (s->missing). */
static void mark_incomplete(const struct reduce_set *s, const struct reduce_row *curve, struct threshold_row *row)
{
    if (row->c.status == THRESHOLD_REACHED) {
        /* a bracket across levels that failed or are not done holds, but its
         * interpolation spans them: the note says so (the status stays) */
        size_t inside = 0;
        for (size_t i = 0; i < s->n_missing; i++)
            inside += same_c_curve(curve, &s->missing[i]) && s->missing[i].p.pga_gal > row->c.lower_gal &&
                      s->missing[i].p.pga_gal < row->c.upper_gal;
        if (inside)
            snprintf(row->note, sizeof row->note, "%zu level%s between %.4g and %.4g gal failed or not done",
                     inside, inside == 1 ? "" : "s", row->c.lower_gal, row->c.upper_gal);
        return;
    }
    if (row->c.status != THRESHOLD_NOT_REACHED)
        return;
    for (size_t i = 0; i < s->n_missing; i++)
        row->c.missing_above += same_c_curve(curve, &s->missing[i]) &&
                                s->missing[i].p.pga_gal > row->c.max_level_gal;
    if (!row->c.missing_above)
        return;
    row->c.status = THRESHOLD_INCOMPLETE;
    snprintf(row->note, sizeof row->note, "%zu level%s above %.4g gal failed or not done",
             row->c.missing_above, row->c.missing_above == 1 ? "" : "s", row->c.max_level_gal);
}

static int add_curve(struct threshold_table *t, const struct reduce_set *s, const struct reduce_row *const *rows,
                     size_t n, const struct threshold_limits *lim, struct threshold_point *pts)
{
    for (size_t b = 0; b < lim->nix; b++) {
        enum threshold_index ix = lim->ix[b];
        size_t m = curve_points(rows, n, ix, pts);
        size_t nl;
        const double *limits = threshold_limits_of(lim, ix, &nl);
        for (size_t k = 0; k < nl; k++) {
            struct threshold_row row;
            memset(&row, 0, sizeof row);
            row.record = rows[0]->p.record;
            row.model = rows[0]->p.model;
            row.params = rows[0]->params;
            row.options = rows[0]->options;
            row.speed_kmh = rows[0]->p.speed_kmh;
            row.index = ix;
            row.limit = limits[k];
            threshold_cross(pts, m, limits[k], &row.c);
            mark_incomplete(s, rows[0], &row);
            int rc = push_row(t, &row);
            if (rc < 0)
                return rc;
        }
    }
    t->curves++;
    return RQ_OK;
}

/* The records of group rep (a set) whose every level failed or is not done (s->missing, no
 * result at all): a row per index and limit, no data, its missing levels counted, so the
 * record stays in thresholds.csv and the governing row names it (it was dropped: the
 * minimum over the other records read as the warning threshold). */
static int add_missing_curves(struct threshold_table *t, const struct reduce_set *s,
                              const struct reduce_row *rep, size_t group_first_row,
                              const struct threshold_limits *lim)
{
    for (size_t i = 0; i < s->n_missing; i++) {
        const struct reduce_row *m = &s->missing[i];
        if (strcmp(m->p.state, "C") || isnan(m->p.pga_gal) || group_cmp(m, rep))
            continue;
        int seen = 0;   /* a curve of results, or added already */
        for (size_t k = group_first_row; k < t->count && !seen; k++)
            seen = !strcmp(t->rows[k].record, m->p.record);
        if (seen)
            continue;
        size_t levels = 0;
        for (size_t k = 0; k < s->n_missing; k++)
            levels += same_c_curve(&s->missing[k], m);
        t->unrun_curves++;
        for (size_t b = 0; b < lim->nix; b++) {
            size_t nl;
            const double *limits = threshold_limits_of(lim, lim->ix[b], &nl);
            for (size_t k = 0; k < nl; k++) {
                struct threshold_row row;
                memset(&row, 0, sizeof row);
                row.record = m->p.record;
                row.model = m->p.model;
                row.params = m->params;
                row.options = m->options;
                row.speed_kmh = m->p.speed_kmh;
                row.index = lim->ix[b];
                row.limit = limits[k];
                threshold_cross(NULL, 0, limits[k], &row.c);
                row.c.status = THRESHOLD_INCOMPLETE;    /* it may cross at any level */
                row.c.missing_above = levels;
                snprintf(row.note, sizeof row.note, "all %zu level%s failed or not done", levels,
                         levels == 1 ? "" : "s");
                int rc = push_row(t, &row);
                if (rc < 0)
                    return rc;
            }
        }
    }
    return RQ_OK;
}

static int is_bound(enum threshold_status st)
{
    return st == THRESHOLD_REACHED || st == THRESHOLD_AT_LOWEST;
}

/* The governing row of one index and limit over the record rows [first, last). */
static void governing_row(const struct threshold_table *t, size_t first, size_t last,
                          enum threshold_index ix, double limit, struct threshold_row *g,
                          enum threshold_index headline)
{
    memset(g, 0, sizeof *g);
    const struct threshold_row *best = NULL, *untested = NULL, *unrun = NULL;
    double min_pgv = NAN, min_si = NAN, top = NAN;
    size_t most_levels = 0;
    int any_data = 0, incomplete = 0;
    for (size_t i = first; i < last; i++) {
        const struct threshold_row *r = &t->rows[i];
        if (r->index != ix || r->limit != limit)
            continue;
        g->model = r->model;
        g->params = r->params;
        g->options = r->options;
        g->speed_kmh = r->speed_kmh;
        if (r->c.status == THRESHOLD_INCOMPLETE && r->c.levels == 0) {
            unrun = r;      /* add_missing_curves: no level of it has a result */
            continue;
        }
        any_data |= r->c.status != THRESHOLD_NO_DATA;
        incomplete |= r->c.status == THRESHOLD_INCOMPLETE;
        if (!isnan(r->c.max_level_gal))
            top = isnan(top) ? r->c.max_level_gal : fmax(top, r->c.max_level_gal);
        if (r->c.levels > most_levels)
            most_levels = r->c.levels;
        if (!is_bound(r->c.status))
            continue;
        if (!best || r->c.pga_gal < best->c.pga_gal)
            best = r;
        if (!isnan(r->c.pgv_cm_s) && (isnan(min_pgv) || r->c.pgv_cm_s < min_pgv)) {
            min_pgv = r->c.pgv_cm_s;
            g->pgv_record = r->record;
        }
        if (!isnan(r->c.si_cm) && (isnan(min_si) || r->c.si_cm < min_si)) {
            min_si = r->c.si_cm;
            g->si_record = r->record;
        }
    }
    g->governing = 1;
    g->index = ix;
    g->limit = limit;
    g->warning = ix == headline && fabs(limit - THRESHOLD_WARNING_QP) < 1e-12;
    if (!best) {
        g->record = "";
        threshold_cross(NULL, 0, limit, &g->c);
        /* an index no record defines (the 2 m mean at rest) stays no data, results or not */
        g->c.status = !any_data ? THRESHOLD_NO_DATA
                      : incomplete || unrun ? THRESHOLD_INCOMPLETE : THRESHOLD_NOT_REACHED;
        g->c.max_level_gal = top;
        g->c.levels = most_levels;      /* the most any record ran (was 0) */
        if (unrun && any_data)
            snprintf(g->note, sizeof g->note, "%.80s may govern: none of its %zu level%s has a "
                     "result (failed or not done); no other record reaches %.3g up to %.4g gal",
                     unrun->record, unrun->c.missing_above, unrun->c.missing_above == 1 ? "" : "s",
                     limit, top);
        else if (any_data)
            snprintf(g->note, sizeof g->note, "no record reaches %g up to %.4g gal%s", limit, top,
                     incomplete ? "; levels of some failed or are not done" : "");
        return;
    }
    if (unrun) {
        /* a record without any result may govern at any level: said first */
        g->record = best->record;
        g->c = best->c;
        g->c.pgv_cm_s = min_pgv;
        g->c.si_cm = min_si;
        snprintf(g->note, sizeof g->note, "%.120s may govern: none of its %zu level%s has a result "
                 "(failed or not done)", unrun->record, unrun->c.missing_above,
                 unrun->c.missing_above == 1 ? "" : "s");
        return;
    }
    g->record = best->record;
    g->c = best->c;
    g->c.pgv_cm_s = min_pgv;
    g->c.si_cm = min_si;
    /* A record stopped below the governing PGA might have crossed before it. */
    for (size_t i = first; i < last; i++) {
        const struct threshold_row *r = &t->rows[i];
        if (r->index == ix && r->limit == limit && threshold_unreached(r->c.status) &&
            r->c.max_level_gal < best->c.pga_gal)
            untested = r;
    }
    if (untested)
        snprintf(g->note, sizeof g->note, "%.120s was run only up to %.4g gal and may govern",
                 untested->record, untested->c.max_level_gal);
    /* A record over the limit at its lowest level crossed somewhere below that level: where
     * that level is above the governing value (in PGA, PGV or SI), it may govern too. */
    const struct threshold_row *below = NULL;
    for (size_t i = first; i < last && !untested; i++) {
        const struct threshold_row *r = &t->rows[i];
        if (r != best && r->index == ix && r->limit == limit && r->c.status == THRESHOLD_AT_LOWEST &&
            (r->c.pga_gal > best->c.pga_gal || r->c.pgv_cm_s > min_pgv || r->c.si_cm > min_si))
            below = r;
    }
    if (below)
        snprintf(g->note, sizeof g->note, "%.120s was over the limit at its lowest level, %.4g gal, and may "
                 "govern", below->record, below->c.pga_gal);
}

static int add_governing(struct threshold_table *t, size_t first, const struct threshold_limits *lim)
{
    size_t last = t->count;
    for (size_t b = 0; b < lim->nix; b++) {
        enum threshold_index ix = lim->ix[b];
        size_t nl;
        const double *limits = threshold_limits_of(lim, ix, &nl);
        for (size_t k = 0; k < nl; k++) {
            struct threshold_row g;
            governing_row(t, first, last, ix, limits[k], &g,
                          lim->no_headline ? THRESHOLD_NINDEX : lim->ix[0]);
            int rc = push_row(t, &g);
            if (rc < 0)
                return rc;
        }
    }
    return RQ_OK;
}

void threshold_limits_with_warning(const struct threshold_limits *in, struct threshold_limits *out)
{
    *out = *in;
    for (size_t k = 0; k < out->nqp; k++)
        if (fabs(out->qp[k] - THRESHOLD_WARNING_QP) < 1e-12)
            return;
    if (out->nqp == THRESHOLD_MAX_LIMITS)
        out->nqp--;
    out->qp[out->nqp++] = THRESHOLD_WARNING_QP;
    qsort(out->qp, out->nqp, sizeof out->qp[0], double_cmp);
}

int threshold_curve_rows(const struct reduce_set *s, const struct reduce_row ***out, size_t *n)
{
    *out = NULL;
    *n = 0;
    const struct reduce_row **c = malloc((s->count ? s->count : 1) * sizeof *c);
    if (!c)
        return error_run("out of memory sorting the State C curves");
    size_t m = 0;
    for (size_t i = 0; i < s->count; i++)
        if (!strcmp(s->rows[i].p.state, "C") && !isnan(s->rows[i].p.pga_gal))
            c[m++] = &s->rows[i];
    if (m == 0) {
        free(c);
        return RQ_OK;
    }
    qsort(c, m, sizeof *c, curve_qsort_cmp);
    *out = c;
    *n = m;
    return RQ_OK;
}

int threshold_compute(struct threshold_table *t, const struct reduce_set *s,
                      const struct threshold_limits *lim_in)
{
    memset(t, 0, sizeof *t);
    struct threshold_limits lim;
    threshold_limits_with_warning(lim_in, &lim);
    const struct reduce_row **c = NULL;
    size_t n = 0;
    struct threshold_point *pts = NULL;
    int rc = threshold_curve_rows(s, &c, &n);
    if (rc < 0)
        return rc;
    pts = malloc((n ? n : 1) * sizeof *pts);
    if (!pts) {
        rc = error_run("out of memory building the threshold table");
        goto fail;
    }
    size_t i = 0;
    while (i < n) {
        size_t group_first_row = t->count, j = i;
        while (j < n && group_cmp(c[i], c[j]) == 0) {
            size_t k = j;
            while (k < n && same_c_curve(c[j], c[k]))
                k++;
            rc = add_curve(t, s, c + j, k - j, &lim, pts);
            if (rc < 0)
                goto fail;
            j = k;
        }
        rc = add_missing_curves(t, s, c[i], group_first_row, &lim);
        if (rc < 0)
            goto fail;
        rc = add_governing(t, group_first_row, &lim);
        if (rc < 0)
            goto fail;
        i = j;
    }
    free(c);
    free(pts);
    return RQ_OK;
fail:
    free(c);
    free(pts);
    threshold_release(t);
    return rc;
}

void threshold_release(struct threshold_table *t)
{
    free(t->rows);
    memset(t, 0, sizeof *t);
}

void threshold_write_csv(const struct threshold_table *t, FILE *fp)
{
    static const char *const header[] = {
        "row_type", "model", "params", "record", "index", "limit", "status",
        "pga_gal", "pga_g", "pgv_cm_s", "si_cm", "lower_level_gal", "upper_level_gal",
        "max_level_gal", "levels", "pgv_record", "si_record", "warning_threshold", "note",
        "stop_governed", "stop_impacts", "options", "speed_kmh",
    };
    for (size_t k = 0; k < sizeof header / sizeof header[0]; k++)
        csv_put_text(fp, header[k], k == 0);
    csv_end_row(fp);
    threshold_write_csv_rows(t, fp);
}

void threshold_other_bases(const struct threshold_limits *lim, struct threshold_limits *out)
{
    *out = *lim;
    out->nix = 0;
    out->no_headline = 1;
    for (int ix = 0; ix < THRESHOLD_NINDEX; ix++) {
        int have = 0;
        for (size_t b = 0; b < lim->nix; b++)
            have |= lim->ix[b] == (enum threshold_index)ix;
        if (!have)
            out->ix[out->nix++] = (enum threshold_index)ix;
    }
}

void threshold_write_csv_rows(const struct threshold_table *t, FILE *fp)
{
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *r = &t->rows[i];
        csv_put_text(fp, r->governing ? "governing" : "record", 1);
        csv_put_text(fp, r->model, 0);
        csv_put_text(fp, r->params, 0);
        csv_put_text(fp, r->record, 0);
        csv_put_text(fp, threshold_index_name(r->index), 0);
        csv_put_number(fp, r->limit, 10, 0);
        csv_put_text(fp, threshold_status_name(r->c.status), 0);
        csv_put_number(fp, r->c.pga_gal, 10, 0);
        csv_put_number(fp, r->c.pga_g, 10, 0);
        csv_put_number(fp, r->c.pgv_cm_s, 10, 0);
        csv_put_number(fp, r->c.si_cm, 10, 0);
        csv_put_number(fp, r->c.lower_gal, 10, 0);
        csv_put_number(fp, r->c.upper_gal, 10, 0);
        csv_put_number(fp, r->c.max_level_gal, 10, 0);
        csv_put_number(fp, (double)r->c.levels, 10, 0);
        csv_put_text(fp, r->pgv_record ? r->pgv_record : "", 0);
        csv_put_text(fp, r->si_record ? r->si_record : "", 0);
        csv_put_text(fp, r->warning ? "yes" : "", 0);
        csv_put_text(fp, r->note, 0);
        double si = r->c.stop_impacts;
        csv_put_text(fp, isnan(si) ? "" : si > 0 ? "yes" : "no", 0);
        csv_put_number(fp, si, 10, 0);
        csv_put_text(fp, r->options ? r->options : "", 0);
        csv_put_number(fp, r->speed_kmh, 10, 0);
        csv_end_row(fp);
    }
}
