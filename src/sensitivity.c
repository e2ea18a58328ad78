/* sensitivity.c — the one-at-a-time sensitivity table (sensitivity.h). */
#include "sensitivity.h"
#include "csv.h"
#include "error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void sensitivity_limits(const struct threshold_limits *lim, struct threshold_limits *out)
{
    static const enum threshold_index qp_bases[] = {THRESHOLD_QP, THRESHOLD_QP_005, THRESHOLD_HP};
    *out = *lim;
    out->nqp = 1;
    out->qp[0] = THRESHOLD_WARNING_QP;
    out->nunloading = lim->nunloading ? 1 : 0;
    if (lim->nunloading)
        out->unloading[0] = lim->unloading[lim->nunloading - 1];   /* ascending: the highest */
    out->ix[0] = threshold_is_qp_basis(lim->ix[0]) ? lim->ix[0] : THRESHOLD_QP;
    out->nix = 1;
    for (size_t k = 0; k < sizeof qp_bases / sizeof qp_bases[0]; k++)
        if (qp_bases[k] != out->ix[0])
            out->ix[out->nix++] = qp_bases[k];
    if (out->nunloading)
        out->ix[out->nix++] = THRESHOLD_UNLOADING;
}

static int eq(const char *a, const char *b)
{
    return !strcmp(a ? a : "", b ? b : "");
}

/* The row of params matching base row r (same record or governing, basis, limit,
 * model, options, speed). */
static const struct threshold_row *match(const struct threshold_table *t, const char *params,
                                         const struct threshold_row *r)
{
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *x = &t->rows[i];
        if (x->governing == r->governing && x->index == r->index && x->limit == r->limit &&
            eq(x->params, params) && eq(x->model, r->model) && eq(x->options, r->options) &&
            x->speed_kmh == r->speed_kmh && (r->governing || eq(x->record, r->record)))
            return x;
    }
    return NULL;
}

static struct sensitivity_side side(const struct threshold_row *r)
{
    struct sensitivity_side s = {r, NAN};
    if (r && (r->c.status == THRESHOLD_REACHED || r->c.status == THRESHOLD_AT_LOWEST))
        s.gal = r->c.pga_gal;
    return s;
}

static int push(struct sensitivity *s, const struct sensitivity_row *r)
{
    if (s->count == s->alloc) {
        size_t n = s->alloc ? 2 * s->alloc : 64;
        struct sensitivity_row *p = realloc(s->rows, n * sizeof *p);
        if (!p)
            return error_run("out of memory building the sensitivity table");
        s->rows = p;
        s->alloc = n;
    }
    s->rows[s->count++] = *r;
    return RQ_OK;
}

/* The rows of one variation (its low and high rows of variations.csv). */
static int add_variation(struct sensitivity *s, const struct threshold_table *t,
                         const struct variation_row *lo, const struct variation_row *hi)
{
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *b = &t->rows[i];
        if (!eq(b->params, lo->base))
            continue;
        struct sensitivity_row r = {lo, hi, b, side(match(t, lo->params, b)), side(b),
                                    side(match(t, hi->params, b)), NAN};
        r.swing_gal = fabs(r.hi.gal - r.lo.gal);
        int rc = push(s, &r);
        if (rc < 0)
            return rc;
    }
    return RQ_OK;
}

static int push_step(struct sensitivity *s, const struct sensitivity_step *st)
{
    if (s->nsteps == s->steps_alloc) {
        size_t n = s->steps_alloc ? 2 * s->steps_alloc : 64;
        struct sensitivity_step *p = realloc(s->steps, n * sizeof *p);
        if (!p)
            return error_run("out of memory building the steps table");
        s->steps = p;
        s->steps_alloc = n;
    }
    s->steps[s->nsteps++] = *st;
    return RQ_OK;
}

/* The steps of vary_mode = steps: a derived file's last row names the parameter its
 * step adds. Step 0 (the base) is written before the first step of each base. */
static int add_steps(struct sensitivity *s, const struct threshold_table *t)
{
    int rc = RQ_OK;
    for (size_t i = 0; i < s->nvars && rc == RQ_OK; i++) {
        const struct variation_row *v = &s->vars[i];
        if (v->mode != VARIATION_STEPS ||
            (i + 1 < s->nvars && !strcmp(s->vars[i + 1].params, v->params)))
            continue;
        for (size_t j = 0; j < t->count && rc == RQ_OK; j++) {
            const struct threshold_row *b = &t->rows[j];
            if (!eq(b->params, v->base))
                continue;
            if (v->sample == 1) {
                struct sensitivity_step zero = {NULL, 0, b, side(b)};
                rc = push_step(s, &zero);
            }
            struct sensitivity_step st = {v, v->sample, b, side(match(t, v->params, b))};
            if (rc == RQ_OK)
                rc = push_step(s, &st);
        }
    }
    return rc;
}

/* steps.csv's order: each threshold row's steps together (the rows in the threshold
 * table's order), step 0 first; they are found step by step. */
static int step_cmp(const void *pa, const void *pb)
{
    const struct sensitivity_step *a = pa, *b = pb;
    if (a->base != b->base)
        return a->base < b->base ? -1 : 1;
    return (a->step > b->step) - (a->step < b->step);
}

/* Set, record (governing first), basis, limit, falling swing (NaN last), name. */
static int row_cmp(const void *pa, const void *pb)
{
    const struct sensitivity_row *a = pa, *b = pb;
    int c = strcmp(a->base->model, b->base->model);
    if (!c)
        c = strcmp(a->low->base, b->low->base);
    if (!c)
        c = strcmp(a->base->options ? a->base->options : "", b->base->options ? b->base->options : "");
    if (!c)
        c = b->base->governing - a->base->governing;
    if (!c && !a->base->governing)
        c = strcmp(a->base->record, b->base->record);
    if (!c)
        c = (int)a->base->index - (int)b->base->index;
    if (!c)
        c = (a->base->limit > b->base->limit) - (a->base->limit < b->base->limit);
    if (!c)
        c = isnan(a->swing_gal) - isnan(b->swing_gal);
    if (!c && !isnan(a->swing_gal))
        c = (a->swing_gal < b->swing_gal) - (a->swing_gal > b->swing_gal);
    if (!c)
        c = strcmp(a->low->name, b->low->name);
    return c;
}

int sensitivity_compute(struct sensitivity *s, const char *variations,
                        const struct threshold_table *t)
{
    memset(s, 0, sizeof *s);
    int rc = variation_read(variations, &s->vars, &s->nvars);
    if (rc != RQ_OK)
        return rc > 0 ? RQ_OK : rc;
    for (size_t i = 0; i < s->nvars && rc == RQ_OK; i++) {
        const struct variation_row *lo = &s->vars[i];
        if (lo->mode != VARIATION_OAT) {
            s->samples += i == 0 || strcmp(s->vars[i - 1].params, lo->params) != 0;
            continue;
        }
        if (strcmp(lo->role, "low") != 0)
            continue;
        for (size_t j = 0; j < s->nvars; j++) {
            const struct variation_row *hi = &s->vars[j];
            if (hi->mode == VARIATION_OAT && !strcmp(hi->role, "high") &&
                !strcmp(hi->base, lo->base) && !strcmp(hi->name, lo->name)) {
                rc = add_variation(s, t, lo, hi);
                break;
            }
        }
    }
    if (rc == RQ_OK)
        rc = add_steps(s, t);
    if (rc == RQ_OK && s->nsteps > 1)
        qsort(s->steps, s->nsteps, sizeof *s->steps, step_cmp);
    if (rc < 0) {
        sensitivity_release(s);
        return rc;
    }
    if (s->count)
        qsort(s->rows, s->count, sizeof *s->rows, row_cmp);
    return RQ_OK;
}

static void put_side(FILE *fp, const struct sensitivity_side *x)
{
    csv_put_number(fp, x->gal, 10, 0);
    csv_put_text(fp, x->row ? threshold_status_name(x->row->c.status) : "not run", 0);
}

void sensitivity_write_csv(const struct sensitivity *s, FILE *fp)
{
    static const char *const header[] = {
        "model", "base", "options", "record", "index", "limit", "parameter", "low",
        "base_value", "high", "threshold_low_gal", "status_low", "threshold_base_gal",
        "status_base", "threshold_high_gal", "status_high", "swing_gal", "governing_record_low",
        "governing_record_base", "governing_record_high",
    };
    for (size_t k = 0; k < sizeof header / sizeof header[0]; k++)
        csv_put_text(fp, header[k], k == 0);
    csv_end_row(fp);
    for (size_t i = 0; i < s->count; i++) {
        const struct sensitivity_row *r = &s->rows[i];
        const struct threshold_row *b = r->base;
        csv_put_text(fp, b->model, 1);
        csv_put_text(fp, r->low->base, 0);
        csv_put_text(fp, b->options ? b->options : "", 0);
        csv_put_text(fp, b->governing ? "governing" : b->record, 0);
        csv_put_text(fp, threshold_index_name(b->index), 0);
        csv_put_number(fp, b->limit, 10, 0);
        csv_put_text(fp, r->low->name, 0);
        csv_put_text(fp, r->low->value, 0);
        csv_put_text(fp, r->low->base_value, 0);
        csv_put_text(fp, r->high->value, 0);
        put_side(fp, &r->lo);
        put_side(fp, &r->mid);
        put_side(fp, &r->hi);
        csv_put_number(fp, r->swing_gal, 10, 0);
        const struct sensitivity_side *sides[3] = {&r->lo, &r->mid, &r->hi};
        for (int k = 0; k < 3; k++)
            csv_put_text(fp, b->governing && sides[k]->row ? sides[k]->row->record : "", 0);
        csv_end_row(fp);
    }
}

void sensitivity_write_steps_csv(const struct sensitivity *s, FILE *fp)
{
    static const char *const header[] = {
        "model", "base", "options", "record", "index", "limit", "step", "parameter", "value",
        "base_value", "threshold_gal", "status", "change_gal",
    };
    for (size_t k = 0; k < sizeof header / sizeof header[0]; k++)
        csv_put_text(fp, header[k], k == 0);
    csv_end_row(fp);
    for (size_t i = 0; i < s->nsteps; i++) {
        const struct sensitivity_step *st = &s->steps[i];
        const struct threshold_row *b = st->base;
        double before = NAN;
        for (size_t j = 0; j < s->nsteps; j++)    /* the same base row, one step before */
            if (s->steps[j].base == b && s->steps[j].step == st->step - 1)
                before = s->steps[j].at.gal;
        csv_put_text(fp, b->model, 1);
        csv_put_text(fp, b->params, 0);
        csv_put_text(fp, b->options ? b->options : "", 0);
        csv_put_text(fp, b->governing ? "governing" : b->record, 0);
        csv_put_text(fp, threshold_index_name(b->index), 0);
        csv_put_number(fp, b->limit, 10, 0);
        csv_put_number(fp, (double)st->step, 10, 0);
        csv_put_text(fp, st->added ? st->added->name : "", 0);
        csv_put_text(fp, st->added ? st->added->value : "", 0);
        csv_put_text(fp, st->added ? st->added->base_value : "", 0);
        put_side(fp, &st->at);
        csv_put_number(fp, st->at.gal - before, 10, 0);
        csv_end_row(fp);
    }
}

void sensitivity_release(struct sensitivity *s)
{
    free(s->vars);
    free(s->rows);
    free(s->steps);
    memset(s, 0, sizeof *s);
}
