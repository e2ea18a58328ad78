/* sensitivity_report.c — fig_tornado.svg and the report section of the sensitivity
 * (sensitivity_report.h). */
#include "sensitivity_report.h"
#include "error.h"
#include "plot.h"
#include "report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The rows the tornado and the table show: governing, the headline basis, Q/P 0.20. */
static int headline(const struct sensitivity_row *r, enum threshold_index basis)
{
    return r->base->governing && r->base->index == basis &&
           fabs(r->base->limit - THRESHOLD_WARNING_QP) < 1e-12;
}

/* A bar of the tornado: both sides and the base have a threshold. */
static int bar(const struct sensitivity_row *r)
{
    return !isnan(r->swing_gal) && !isnan(r->mid.gal);
}

static int same_set(const struct sensitivity_row *a, const struct sensitivity_row *b)
{
    return !strcmp(a->base->model, b->base->model) && !strcmp(a->low->base, b->low->base) &&
           !strcmp(a->base->options ? a->base->options : "", b->base->options ? b->base->options : "");
}

static const char *base_name(const char *params)
{
    const char *b = strrchr(params, '/');
    return b ? b + 1 : params;
}

struct panel {
    size_t first, last;     /* rows [first, last) of the set's headline rows */
    int bars;               /* with a swing */
};

static size_t find_panels(const struct sensitivity *s, enum threshold_index basis, struct panel *p)
{
    size_t n = 0;
    for (size_t i = 0; i < s->count; i++) {
        if (!headline(&s->rows[i], basis))
            continue;
        if (n == 0 || !same_set(&s->rows[p[n - 1].last - 1], &s->rows[i]))
            p[n++] = (struct panel){i, i + 1, 0};
        else
            p[n - 1].last = i + 1;
        p[n - 1].bars += bar(&s->rows[i]);
    }
    return n;
}

struct draw_ctx {
    struct sensitivity_figure *f;
    const struct sensitivity *s;
    enum threshold_index basis;
    struct panel *p;
    size_t n;
};

/* Per panel two indexes: the low bars and the high bars, "y base threshold". */
static int draw_data(FILE *fp, void *ctx)
{
    struct draw_ctx *d = ctx;
    int drawn = 0;
    for (size_t k = 0; k < d->n; k++) {
        for (int side = 0; side < 2; side++) {
            int y = 0, any = 0;
            for (size_t i = d->p[k].first; i < d->p[k].last; i++) {
                const struct sensitivity_row *r = &d->s->rows[i];
                if (!headline(r, d->basis) || !bar(r))
                    continue;
                y++;
                fprintf(fp, "%d %.10g %.10g\n", y, r->mid.gal, side ? r->hi.gal : r->lo.gal);
                any = 1;
            }
            if (!any)
                fputs("nan nan nan\n", fp);
            fputs("\n\n", fp);
        }
        drawn += d->p[k].bars;
    }
    return drawn;
}

static void draw_script(FILE *gp, const char *dat_path, void *ctx)
{
    struct draw_ctx *d = ctx;
    fprintf(gp, "set terminal svg size %d,%d fixed enhanced font 'Sans,11' background rgb 'white'\n",
            SENSITIVITY_FIGURE_WIDTH_PX, d->f->height_px);
    fputs("set encoding utf8\nset output ", gp);
    plot_put_string(gp, d->f->tmp);
    fputs("\nset multiplot\nset grid xtics lc rgb '#dddddd'\nset style fill solid 0.8 border -1\n"
          "set lmargin 44\nset rmargin 4\nset xlabel 'threshold (gal)' offset 0,0.5\n"
          "set key outside top right horizontal samplen 1 font ',9'\n", gp);
    double top = 1.0;
    for (size_t k = 0; k < d->n; k++) {
        const struct panel *p = &d->p[k];
        if (p->bars == 0)
            continue;
        double h = (double)(SENSITIVITY_PANEL_HEIGHT_PX + 24 * p->bars) / d->f->height_px;
        fprintf(gp, "set origin 0,%.6f\nset size 1,%.6f\n", top - h, h);
        top -= h;
        const struct sensitivity_row *r0 = &d->s->rows[p->first];
        char title[1400];
        snprintf(title, sizeof title, "%s %s%s%s: base %.1f gal (%s)", r0->base->model,
                 base_name(r0->low->base), r0->base->options && r0->base->options[0] ? " " : "",
                 r0->base->options ? r0->base->options : "", r0->mid.gal,
                 r0->mid.row ? r0->mid.row->record : "");
        fputs("set title ", gp);
        plot_put_string(gp, title);
        fprintf(gp, " noenhanced\nset yrange [%d.5:0.5]\nset ytics (", p->bars);
        int y = 0;
        for (size_t i = p->first; i < p->last; i++) {
            const struct sensitivity_row *r = &d->s->rows[i];
            if (!headline(r, d->basis) || !bar(r))
                continue;
            char label[1200];
            snprintf(label, sizeof label, "%s %s / %s", r->low->name, r->low->value, r->high->value);
            fputs(y ? ", " : "", gp);
            plot_put_string(gp, label);
            fprintf(gp, " %d", ++y);
        }
        fprintf(gp, ") noenhanced font ',9'\nset arrow 1 from first %.6g, graph 0 to first %.6g, "
                    "graph 1 nohead lw 1.5 lc rgb '#333333' front\n", r0->mid.gal, r0->mid.gal);
        fputs("plot ", gp);
        plot_put_string(gp, dat_path);
        fprintf(gp, " index %zu using (($2+$3)/2):1:2:3:($1-0.32):($1+0.32) with boxxyerror "
                    "lc rgb '#1f77b4' title 'low value', \\\n     ", 2 * k);
        plot_put_string(gp, dat_path);
        fprintf(gp, " index %zu using (($2+$3)/2):1:2:3:($1-0.32):($1+0.32) with boxxyerror "
                    "lc rgb '#d62728' title 'high value'\n", 2 * k + 1);
    }
    fputs("unset multiplot\n", gp);
}

int sensitivity_report_draw(struct sensitivity_figure *f, const char *out_dir,
                            const struct sensitivity *s, enum threshold_index basis)
{
    memset(f, 0, sizeof *f);
    char gnuplot[4096];
    if (plot_svg_begin(out_dir, SENSITIVITY_FIGURE_FILE, f->path, f->tmp, sizeof f->path, gnuplot,
                       sizeof gnuplot, f->note, sizeof f->note) != 0)
        return RQ_OK;
    if (s->count == 0) {
        snprintf(f->note, sizeof f->note, "no vary.NAME in the campaign");
        return RQ_OK;
    }
    struct panel *p = malloc(s->count * sizeof *p);
    if (!p)
        return error_run("out of memory drawing the tornado");
    struct draw_ctx d = {f, s, basis, p, find_panels(s, basis, p)};
    f->height_px = 40;
    for (size_t k = 0; k < d.n; k++)
        f->height_px += d.p[k].bars ? SENSITIVITY_PANEL_HEIGHT_PX + 24 * d.p[k].bars : 0;
    struct plot_io io = {draw_data, draw_script, &d};
    int drawn = 0, rc = plot_draw(gnuplot, "tornado", &io, &drawn);
    free(p);
    return plot_svg_end(rc, drawn, &f->drawn, f->note, sizeof f->note,
                        "no variation has a threshold at both its values", f->tmp);
}

int sensitivity_report_commit(struct sensitivity_figure *f)
{
    return plot_svg_commit(&f->drawn, f->tmp, f->path);
}

void sensitivity_report_abort(struct sensitivity_figure *f)
{
    plot_svg_abort(f->drawn, f->tmp);
}

static void gal_cell(FILE *fp, const struct sensitivity_side *x)
{
    fputs("<td>", fp);
    if (!x->row)
        fputs("not run", fp);
    else if (isnan(x->gal))
        report_put_html(fp, threshold_status_name(x->row->c.status));
    else
        fprintf(fp, "%s%.1f", x->row->c.status == THRESHOLD_AT_LOWEST ? "&le; " : "", x->gal);
    fputs("</td>", fp);
}

static void table_row(FILE *fp, const struct sensitivity_row *r, int with_record)
{
    fputs("<tr><td>", fp);
    if (with_record) {
        report_put_record(fp, r->base->record);
        fputs("</td><td>", fp);
    }
    report_put_html(fp, r->low->name);
    fputs("</td><td>", fp);
    report_put_html(fp, r->low->value);
    fputs("</td><td>", fp);
    report_put_html(fp, r->low->base_value);
    fputs("</td><td>", fp);
    report_put_html(fp, r->high->value);
    fputs("</td>", fp);
    gal_cell(fp, &r->lo);
    gal_cell(fp, &r->mid);
    gal_cell(fp, &r->hi);
    fputs("<td>", fp);
    report_put_number(fp, "%.1f", r->swing_gal);
    fputs("</td></tr>\n", fp);
}

static const char table_head[] =
    "<th>parameter</th><th>low</th><th>base</th><th>high</th><th>threshold at low (gal)</th>"
    "<th>at base</th><th>at high</th><th>swing (gal)</th></tr>\n";

/* Per record of the set, its largest swing (rows are sorted by falling swing). */
/* Row i of the per-record table: a record's own Q/P 0.20 row with a swing. */
static int per_record_row(const struct sensitivity_row *r, enum threshold_index basis)
{
    return !r->base->governing && r->base->index == basis &&
           fabs(r->base->limit - THRESHOLD_WARNING_QP) <= 1e-12 && !isnan(r->swing_gal);
}

static void per_record(FILE *fp, const struct sensitivity *s, size_t first, size_t last,
                       enum threshold_index basis)
{
    size_t shown = 0;
    for (size_t i = first; i < last; i++)
        shown += per_record_row(&s->rows[i], basis);
    if (!shown) {   /* a header alone would read as a table that lost its rows */
        fputs("<p>Per record, no parameter has a swing: no variation gives a record a Q/P 0.20 "
              "threshold at both its values (a value whose curve does not reach the limit at "
              "the levels run has none; a wider PGA grid or <code>extend</code> finds it).</p>\n", fp);
        return;
    }
    fputs("<p>Per record, the parameter that moves its own Q/P 0.20 threshold most:</p>\n"
          "<table><tr><th>record</th>", fp);
    fputs(table_head, fp);
    const char *seen = NULL;
    for (size_t i = first; i < last; i++) {
        const struct sensitivity_row *r = &s->rows[i];
        if (!per_record_row(r, basis) || (seen && !strcmp(seen, r->base->record)))
            continue;
        seen = r->base->record;
        table_row(fp, r, 1);
    }
    fputs("</table>\n", fp);
}

static int step_shown(const struct sensitivity_step *st, enum threshold_index basis)
{
    return st->base->index == basis && fabs(st->base->limit - THRESHOLD_WARNING_QP) < 1e-12;
}

/* The threshold of step k of base row b's set and record (governing when rec is NULL). */
static const struct sensitivity_step *step_at(const struct sensitivity *s, const char *params,
                                              const char *rec, long k, enum threshold_index basis)
{
    for (size_t i = 0; i < s->nsteps; i++) {
        const struct sensitivity_step *st = &s->steps[i];
        if (st->step == k && step_shown(st, basis) && !strcmp(st->base->params, params) &&
            (rec ? !st->base->governing && !strcmp(st->base->record, rec) : st->base->governing))
            return st;
    }
    return NULL;
}

static void step_cell(FILE *fp, const struct sensitivity_step *st)
{
    if (st)
        gal_cell(fp, &st->at);
    else
        fputs("<td>&mdash;</td>", fp);
}

/* Per base file: one row per step, the governing threshold and each record's. */
static void steps_tables(FILE *fp, const struct sensitivity *s, enum threshold_index basis)
{
    fputs("<h2 id=\"steps\">Steps toward the paper's threshold</h2>\n<p>Cumulative: step k "
          "sets the first k parameters of the campaign's <code>vary.NAME</code> lines to their "
          "high value, the earlier ones kept (<code>vary_mode = steps</code>); the threshold is "
          "Q/P 0.20, State C, ", fp);
    report_put_html(fp, threshold_index_name(basis));
    fputs(", against the paper's 50 gal. Every basis and record: <a href=\"steps.csv\">"
          "steps.csv</a>.</p>\n", fp);
    for (size_t i = 0; i < s->nsteps; i++) {
        const struct sensitivity_step *first = &s->steps[i];
        if (!step_shown(first, basis) || first->step != 0 || !first->base->governing)
            continue;
        const char *params = first->base->params;
        const char *recs[64];
        size_t nrec = 0;
        for (size_t j = 0; j < s->nsteps && nrec < 64; j++) {
            const struct sensitivity_step *st = &s->steps[j];
            if (st->step == 0 && step_shown(st, basis) && !st->base->governing &&
                !strcmp(st->base->params, params))
                recs[nrec++] = st->base->record;
        }
        fputs("<h3>", fp);
        report_put_html(fp, params);
        fputs("</h3>\n<table><tr><th>step</th><th>sets</th><th>governing (gal)</th>", fp);
        for (size_t r = 0; r < nrec; r++) {
            fputs("<th>", fp);
            report_put_record(fp, recs[r]);
            fputs("</th>", fp);
        }
        fputs("</tr>\n", fp);
        for (long k = 0;; k++) {
            const struct sensitivity_step *g = step_at(s, params, NULL, k, basis);
            if (!g)
                break;
            fprintf(fp, "<tr><td>%ld</td><td>", k);
            if (g->added) {
                report_put_html(fp, g->added->name);
                fputs(" = ", fp);
                report_put_html(fp, g->added->value);
                fputs(" (base ", fp);
                report_put_html(fp, g->added->base_value);
                fputs(")", fp);
            } else {
                fputs("the base file", fp);
            }
            fputs("</td>", fp);
            step_cell(fp, g);
            for (size_t r = 0; r < nrec; r++)
                step_cell(fp, step_at(s, params, recs[r], k, basis));
            fputs("</tr>\n", fp);
        }
        fputs("</table>\n", fp);
    }
}

void sensitivity_report_write_html(FILE *fp, const struct sensitivity *s,
                                   const struct sensitivity_figure *f, enum threshold_index basis)
{
    if (s->nsteps)
        steps_tables(fp, s, basis);
    if (s->count == 0)
        return;
    fputs("<h2 id=\"sensitivity\">What the threshold depends on</h2>\n<p>Each varied parameter "
          "(<code>vary.NAME = LOW, HIGH</code>) is set to its low and to its high value in a "
          "copy of its parameter file, one at a time, the others at their base value; the "
          "tables give the warning threshold (Q/P 0.20, State C, ", fp);
    report_put_html(fp, threshold_index_name(basis));
    fputs(") at each, and the swing |high &minus; low|. Every basis, record and limit: "
          "<a href=\"sensitivity.csv\">sensitivity.csv</a>.</p>\n<figure id=\"fig-tornado\">\n",
          fp);
    if (f->drawn) {
        fprintf(fp, "<img class=\"plot\" src=\"%s\" width=\"%d\" height=\"%d\" alt=\"",
                SENSITIVITY_FIGURE_FILE, SENSITIVITY_FIGURE_WIDTH_PX, f->height_px);
        report_put_html(fp, SENSITIVITY_FIGURE_TITLE);
        fputs("\">\n", fp);
    } else {
        fputs("<p class=\"note\">Figure not drawn: ", fp);
        report_put_html(fp, f->note);
        fputs("</p>\n", fp);
    }
    fputs("<figcaption>", fp);
    report_put_html(fp, SENSITIVITY_FIGURE_TITLE);
    fputs(". Blue: at the low value; red: at the high value; the line: the base "
          "threshold.</figcaption>\n</figure>\n", fp);
    size_t i = 0;
    while (i < s->count) {
        size_t j = i + 1;
        while (j < s->count && same_set(&s->rows[i], &s->rows[j]))
            j++;
        fputs("<h3>", fp);
        report_put_html(fp, s->rows[i].base->model);
        fputs(" ", fp);
        report_put_html(fp, s->rows[i].low->base);
        fputs("</h3>\n<table><tr>", fp);
        fputs(table_head, fp);
        for (size_t k = i; k < j; k++)
            if (headline(&s->rows[k], basis))
                table_row(fp, &s->rows[k], 0);
        fputs("</table>\n", fp);
        per_record(fp, s, i, j, basis);
        i = j;
    }
}
