/* limitcurve.c — the running-safety limit curves of a threshold table (limitcurve.h). */
#include "limitcurve.h"
#include "csv.h"
#include "error.h"
#include "reduce.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int positive(const char *s, const char *end, double *v)
{
    char buf[64], *stop;
    size_t n = (size_t)(end - s);
    if (n == 0 || n >= sizeof buf)
        return 1;
    memcpy(buf, s, n);
    buf[n] = '\0';
    *v = strtod(buf, &stop);
    return *stop || !isfinite(*v) || !(*v > 0);
}

int limitcurve_parse_sine(const char *record, double *cycles, double *freq_hz)
{
    if (strncmp(record, "sine:", 5) != 0)
        return 1;
    const char *p = record + 5, *c1 = strchr(p, ':');
    if (!c1)
        return 1;
    const char *c2 = strchr(c1 + 1, ':');
    if (positive(p, c1, cycles))
        return 1;
    return positive(c1 + 1, c2 ? c2 : c1 + 1 + strlen(c1 + 1), freq_hz);
}

void limitcurve_limits(const struct threshold_limits *lim, struct threshold_limits *out)
{
    *out = *lim;
    out->ix[0] = threshold_is_qp_basis(lim->ix[0]) ? lim->ix[0] : THRESHOLD_QP;
    out->ix[1] = THRESHOLD_UNLOADING;
    out->ix[2] = THRESHOLD_LIFT;
    out->nix = 3;
    out->no_headline = 1;
}

static int nullcmp(const char *a, const char *b)
{
    return strcmp(a ? a : "", b ? b : "");
}

int limitcurve_same_set(const struct limitcurve_point *a, const struct limitcurve_point *b)
{
    return !nullcmp(a->model, b->model) && !nullcmp(a->params, b->params) &&
           !nullcmp(a->options, b->options) && a->speed_kmh == b->speed_kmh;
}

int limitcurve_same_curve(const struct limitcurve_point *a, const struct limitcurve_point *b)
{
    return limitcurve_same_set(a, b) && a->index == b->index && a->limit == b->limit;
}

/* Set, speed, basis, limit, frequency, cycles. */
static int point_cmp(const void *pa, const void *pb)
{
    const struct limitcurve_point *a = pa, *b = pb;
    int c = nullcmp(a->model, b->model);
    if (!c)
        c = nullcmp(a->params, b->params);
    if (!c)
        c = nullcmp(a->options, b->options);
    if (!c)
        c = (a->speed_kmh > b->speed_kmh) - (a->speed_kmh < b->speed_kmh);
    if (!c)
        c = (int)a->index - (int)b->index;
    if (!c)
        c = (a->limit > b->limit) - (a->limit < b->limit);
    if (!c)
        c = (a->freq_hz > b->freq_hz) - (a->freq_hz < b->freq_hz);
    if (!c)
        c = (a->cycles > b->cycles) - (a->cycles < b->cycles);
    return c;
}

static int push(struct limitcurve *lc, const struct limitcurve_point *p)
{
    if (lc->count == lc->alloc) {
        size_t n = lc->alloc ? 2 * lc->alloc : 64;
        struct limitcurve_point *q = realloc(lc->pts, n * sizeof *q);
        if (!q)
            return error_run("out of memory building the limit curves");
        lc->pts = q;
        lc->alloc = n;
    }
    lc->pts[lc->count++] = *p;
    return RQ_OK;
}

int limitcurve_compute(struct limitcurve *lc, const struct threshold_table *t)
{
    memset(lc, 0, sizeof *lc);
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *r = &t->rows[i];
        struct limitcurve_point p;
        if (r->governing || limitcurve_parse_sine(r->record, &p.cycles, &p.freq_hz) != 0)
            continue;
        p.model = r->model;
        p.params = r->params;
        p.options = r->options;
        p.speed_kmh = r->speed_kmh;
        p.record = r->record;
        p.index = r->index;
        p.limit = r->limit;
        p.c = r->c;
        p.period_s = 1.0 / p.freq_hz;
        p.amplitude_gal = p.amplitude_g = p.displacement_mm = NAN;
        if (r->c.status == THRESHOLD_REACHED || r->c.status == THRESHOLD_AT_LOWEST) {
            double w = 2.0 * M_PI * p.freq_hz;      /* rad/s */
            p.amplitude_gal = r->c.pga_gal;
            p.amplitude_g = r->c.pga_gal / REDUCE_GAL_PER_G;
            /* A / w^2: gal = cm/s^2, so * 10 for mm */
            p.displacement_mm = 10.0 * r->c.pga_gal / (w * w);
        }
        int rc = push(lc, &p);
        if (rc < 0) {
            limitcurve_release(lc);
            return rc;
        }
    }
    if (lc->count)
        qsort(lc->pts, lc->count, sizeof *lc->pts, point_cmp);
    for (size_t i = 0; i < lc->count; i++)
        lc->sets += i == 0 || !limitcurve_same_set(&lc->pts[i - 1], &lc->pts[i]);
    return RQ_OK;
}

void limitcurve_write_csv(const struct limitcurve *lc, FILE *fp)
{
    static const char *const header[] = {
        "model", "params", "options", "index", "limit", "record", "cycles", "freq_hz",
        "period_s", "status", "amplitude_gal", "amplitude_g", "displacement_mm",
        "lower_level_gal", "upper_level_gal", "max_level_gal", "levels", "stop_governed",
        "speed_kmh",
    };
    for (size_t k = 0; k < sizeof header / sizeof header[0]; k++)
        csv_put_text(fp, header[k], k == 0);
    csv_end_row(fp);
    for (size_t i = 0; i < lc->count; i++) {
        const struct limitcurve_point *p = &lc->pts[i];
        double si = p->c.stop_impacts;
        csv_put_text(fp, p->model, 1);
        csv_put_text(fp, p->params ? p->params : "", 0);
        csv_put_text(fp, p->options ? p->options : "", 0);
        csv_put_text(fp, threshold_index_name(p->index), 0);
        csv_put_number(fp, p->limit, 10, 0);
        csv_put_text(fp, p->record, 0);
        csv_put_number(fp, p->cycles, 10, 0);
        csv_put_number(fp, p->freq_hz, 10, 0);
        csv_put_number(fp, p->period_s, 10, 0);
        csv_put_text(fp, threshold_status_name(p->c.status), 0);
        csv_put_number(fp, p->amplitude_gal, 10, 0);
        csv_put_number(fp, p->amplitude_g, 10, 0);
        csv_put_number(fp, p->displacement_mm, 10, 0);
        csv_put_number(fp, p->c.lower_gal, 10, 0);
        csv_put_number(fp, p->c.upper_gal, 10, 0);
        csv_put_number(fp, p->c.max_level_gal, 10, 0);
        csv_put_number(fp, (double)p->c.levels, 10, 0);
        csv_put_text(fp, isnan(si) ? "" : si > 0 ? "yes" : "no", 0);
        csv_put_number(fp, p->speed_kmh, 10, 0);
        csv_end_row(fp);
    }
}

void limitcurve_release(struct limitcurve *lc)
{
    free(lc->pts);
    memset(lc, 0, sizeof *lc);
}
