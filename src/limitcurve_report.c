/* limitcurve_report.c — fig_limitcurve.svg and the report section of the limit curves
 * (limitcurve_report.h). */
#include "limitcurve_report.h"
#include "error.h"
#include "plot.h"
#include "report.h"
#include "textfile.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                      "#8c564b", "#17becf", "#7f7f7f"};
#define NCOLOURS (sizeof colours / sizeof colours[0])
static const int points[] = {7, 5, 9, 11, 13, 4, 6, 8};
#define NPOINTS (sizeof points / sizeof points[0])

static const char *basis_label(enum threshold_index ix)
{
    switch (ix) {
    case THRESHOLD_UNLOADING:
        return "dP/P";
    case THRESHOLD_LIFT:
        return "lift mm";
    default:
        return threshold_index_name(ix);
    }
}

static const char *base_name(const char *params)
{
    const char *b = params ? strrchr(params, '/') : NULL;
    return b ? b + 1 : params && params[0] ? params : "default";
}

/* The curves: runs of points with limitcurve_same_curve; set_ix numbers the parameter
 * sets, lim_ix the distinct (basis, limit) pairs, in order of appearance. */
struct curve {
    size_t first, last;     /* [first, last) */
    int set_ix, lim_ix, drawn;
};

static size_t find_curves(const struct limitcurve *lc, struct curve *cv)
{
    size_t n = 0;
    int sets = -1;
    for (size_t i = 0; i < lc->count; i++) {
        const struct limitcurve_point *p = &lc->pts[i];
        if (i > 0 && limitcurve_same_curve(&lc->pts[i - 1], p)) {
            cv[n - 1].last = i + 1;
            continue;
        }
        if (i == 0 || !limitcurve_same_set(&lc->pts[i - 1], p))
            sets++;
        int lim_ix = -1, pairs = 0;
        for (size_t k = 0; k < n && lim_ix < 0; k++) {
            const struct limitcurve_point *q = &lc->pts[cv[k].first];
            if (q->index == p->index && q->limit == p->limit)
                lim_ix = cv[k].lim_ix;
            pairs = cv[k].lim_ix + 1 > pairs ? cv[k].lim_ix + 1 : pairs;
        }
        cv[n++] = (struct curve){i, i + 1, sets, lim_ix >= 0 ? lim_ix : pairs, 0};
    }
    return n;
}

static void curve_label(const struct limitcurve *lc, const struct curve *c, char *buf, size_t size)
{
    const struct limitcurve_point *p = &lc->pts[c->first];
    char speed[32] = "";
    if (p->speed_kmh > 0)
        snprintf(speed, sizeof speed, " %g km/h", p->speed_kmh);
    snprintf(buf, size, "%.60s %s%s%.60s%s: %s %g", p->model, base_name(p->params),
             p->options && p->options[0] ? " " : "", p->options ? p->options : "", speed,
             basis_label(p->index), p->limit);
}

/* Per curve one gnuplot index: period_s amplitude_gal displacement_mm; a frequency not
 * reached breaks the line (a blank line). *tmin, *tmax: the periods drawn; lo, hi: the
 * amplitudes' (0) and displacements' (1) range. */
static int write_data(FILE *dat, const struct limitcurve *lc, struct curve *cv, size_t n,
                      double *tmin, double *tmax, double lo[2], double hi[2])
{
    int drawn = 0;
    *tmin = INFINITY;
    *tmax = 0;
    lo[0] = lo[1] = INFINITY;
    hi[0] = hi[1] = 0;
    for (size_t k = 0; k < n; k++) {
        int gap = 0;    /* one blank line between points only: two would end the index */
        for (size_t i = cv[k].first; i < cv[k].last; i++) {
            const struct limitcurve_point *p = &lc->pts[i];
            if (isnan(p->amplitude_gal)) {
                gap = cv[k].drawn;
                continue;
            }
            if (gap)
                fputc('\n', dat);
            gap = 0;
            *tmin = fmin(*tmin, p->period_s);
            *tmax = fmax(*tmax, p->period_s);
            const double v[2] = {p->amplitude_gal, p->displacement_mm};
            for (int c = 0; c < 2; c++) {
                lo[c] = fmin(lo[c], v[c]);
                hi[c] = fmax(hi[c], v[c]);
            }
            fprintf(dat, "%.10g %.10g %.10g\n", p->period_s, p->amplitude_gal, p->displacement_mm);
            cv[k].drawn = 1;
        }
        if (!cv[k].drawn)
            fputs("nan nan nan\n", dat);    /* keeps the index numbering */
        fputs("\n\n", dat);
        drawn += cv[k].drawn;
    }
    return drawn;
}

static void plot_panel(FILE *gp, const char *dat_path, const struct limitcurve *lc,
                       const struct curve *cv, size_t n, int column, int key)
{
    fputs("plot", gp);
    int first = 1;
    for (size_t k = 0; k < n; k++) {
        if (!cv[k].drawn)
            continue;
        char label[300];
        curve_label(lc, &cv[k], label, sizeof label);
        fputs(first ? " " : ", \\\n     ", gp);
        plot_put_string(gp, dat_path);
        fprintf(gp, " index %zu using 1:%d with linespoints lw 2 dt %d pt %d ps 0.7 lc rgb '%s' ",
                k, column, cv[k].set_ix % 5 + 1, points[cv[k].lim_ix % NPOINTS],
                colours[cv[k].lim_ix % NCOLOURS]);
        if (key) {
            fputs("title ", gp);
            plot_put_string(gp, label);
        } else {
            fputs("notitle", gp);
        }
        first = 0;
    }
    fputc('\n', gp);
}

static void write_script(FILE *gp, const struct limitcurve_figure *f, const char *dat_path,
                         const struct limitcurve *lc, const struct curve *cv, size_t n,
                         double tmin, double tmax, const double lo[2], const double hi[2])
{
    fprintf(gp, "set terminal svg size %d,%d fixed enhanced font 'Sans,12' background rgb 'white'\n",
            LIMITCURVE_FIGURE_WIDTH_PX, LIMITCURVE_FIGURE_HEIGHT_PX);
    fputs("set encoding utf8\nset output ", gp);
    plot_put_string(gp, f->tmp);
    fputs("\nset multiplot layout 2,1 title ", gp);
    plot_put_string(gp, LIMITCURVE_FIGURE_TITLE);
    fputs(" noenhanced\nset grid lc rgb '#dddddd'\nset logscale xy\n"
          "set xlabel 'period of the sine (s)'\n"
          "set key outside right top Left reverse samplen 2 noenhanced font ',10'\n"
          "set ylabel 'amplitude (gal)'\nset lmargin 10\nset rmargin 34\n", gp);
    fprintf(gp, "set xrange [%.6g:%.6g]\nset xtics (0.1, 0.2, 0.3, 0.5, 0.7, 1, 2, 3, 5, 10)\n",
            tmin / 1.25, tmax * 1.25);
    for (int c = 0; c < 2; c++) {
        if (c == 1)
            fputs("set ylabel 'displacement amplitude A/(2 pi f)^2 (mm)' noenhanced\n", gp);
        /* a single value (one level, one frequency): a range around it, not gnuplot's
         * "empty range" warning */
        if (lo[c] == hi[c] && hi[c] > 0)
            fprintf(gp, "set yrange [%.6g:%.6g]\n", lo[c] / 1.5, hi[c] * 1.5);
        else
            fputs("set autoscale y\n", gp);
        plot_panel(gp, dat_path, lc, cv, n, 2 + c, c == 0);
    }
    fputs("unset multiplot\n", gp);
}

struct draw_ctx {
    struct limitcurve_figure *f;
    const struct limitcurve *lc;
    struct curve *cv;
    size_t n;
    double tmin, tmax, lo[2], hi[2];
};

static int draw_data(FILE *fp, void *ctx)
{
    struct draw_ctx *d = ctx;
    return write_data(fp, d->lc, d->cv, d->n, &d->tmin, &d->tmax, d->lo, d->hi);
}

static void draw_script(FILE *fp, const char *dat_path, void *ctx)
{
    struct draw_ctx *d = ctx;
    write_script(fp, d->f, dat_path, d->lc, d->cv, d->n, d->tmin, d->tmax, d->lo, d->hi);
}

int limitcurve_report_draw(struct limitcurve_figure *f, const char *out_dir,
                           const struct limitcurve *lc)
{
    memset(f, 0, sizeof *f);
    char gnuplot[4096];
    if (plot_svg_begin(out_dir, LIMITCURVE_FIGURE_FILE, f->path, f->tmp, sizeof f->path, gnuplot,
                       sizeof gnuplot, f->note, sizeof f->note) != 0)
        return RQ_OK;
    if (lc->count == 0) {
        snprintf(f->note, sizeof f->note, "no sine:CYCLES:FREQ motion in the campaign");
        return RQ_OK;
    }
    struct curve *cv = malloc(lc->count * sizeof *cv);
    if (!cv)
        return error_run("out of memory drawing the limit curves");
    struct draw_ctx d = {f, lc, cv, find_curves(lc, cv), 0, 0, {0, 0}, {0, 0}};
    struct plot_io io = {draw_data, draw_script, &d};
    int drawn = 0, rc = plot_draw(gnuplot, "limitcurve", &io, &drawn);
    free(cv);
    return plot_svg_end(rc, drawn, &f->drawn, f->note, sizeof f->note,
                        "no limit was reached at any frequency", f->tmp);
}

int limitcurve_report_commit(struct limitcurve_figure *f)
{
    return plot_svg_commit(&f->drawn, f->tmp, f->path);
}

void limitcurve_report_abort(struct limitcurve_figure *f)
{
    plot_svg_abort(f->drawn, f->tmp);
}

/* One table row per curve: its lowest amplitude, at which period, and the
 * low-frequency end (the longest period). */
static void curve_row(FILE *fp, const struct limitcurve *lc, size_t first, size_t last)
{
    const struct limitcurve_point *p = &lc->pts[first], *low = NULL, *end = NULL;
    size_t reached = 0;
    for (size_t i = first; i < last; i++) {
        const struct limitcurve_point *q = &lc->pts[i];
        if (isnan(q->amplitude_gal))
            continue;
        reached++;
        if (!low || q->amplitude_gal < low->amplitude_gal)
            low = q;
        if (!end || q->freq_hz < end->freq_hz)
            end = q;
    }
    fputs("<tr><td>", fp);
    report_put_html(fp, p->model);
    fputs(" ", fp);
    report_put_html(fp, base_name(p->params));
    if (p->options && p->options[0]) {
        fputs(" ", fp);
        report_put_html(fp, p->options);
    }
    if (p->speed_kmh > 0)
        fprintf(fp, " %g km/h", p->speed_kmh);
    fprintf(fp, "</td><td>%s %g</td><td>%zu / %zu</td><td>", basis_label(p->index), p->limit,
            reached, last - first);
    report_put_number(fp, "%.1f", low ? low->amplitude_gal : NAN);
    fputs("</td><td>", fp);
    report_put_number(fp, "%.3g", low ? low->period_s : NAN);
    fputs("</td><td>", fp);
    report_put_number(fp, "%.1f", low ? low->displacement_mm : NAN);
    fputs("</td><td>", fp);
    report_put_number(fp, "%.3g", end ? end->period_s : NAN);
    fputs("</td><td>", fp);
    report_put_number(fp, "%.1f", end ? end->amplitude_gal : NAN);
    fputs("</td></tr>\n", fp);
}

void limitcurve_report_write_html(FILE *fp, const struct limitcurve *lc,
                                  const struct limitcurve_figure *f)
{
    if (lc->count == 0)
        return;
    fputs("<h2 id=\"limitcurve\">Running-safety limit curves</h2>\n<p>Each frequency is a "
          "sine:CYCLES:FREQ motion (from rest, State C); a point is the first PGA level at "
          "which an index reaches its limit (a derailed run reaches every limit), found "
          "among the levels run (a campaign's PGA ladder, <code>extend</code>, and "
          "<code>reduce --refine</code> search it closer: ", fp);
    report_put_shipped(fp, "limitcurve");
    fputs("). The displacement amplitude is A / (2&pi;f)&sup2;. Every point: "
          "<a href=\"limitcurve.csv\">limitcurve.csv</a>.</p>\n", fp);
    fputs("<figure id=\"fig-limitcurve\">\n", fp);
    if (f->drawn) {
        fprintf(fp, "<img class=\"plot\" src=\"%s\" width=\"%d\" height=\"%d\" alt=\"",
                LIMITCURVE_FIGURE_FILE, LIMITCURVE_FIGURE_WIDTH_PX, LIMITCURVE_FIGURE_HEIGHT_PX);
        report_put_html(fp, LIMITCURVE_FIGURE_TITLE);
        fputs("\">\n", fp);
    } else {
        fputs("<p class=\"note\">Figure not drawn: ", fp);
        report_put_html(fp, f->note);
        fputs("</p>\n", fp);
    }
    fputs("<figcaption>", fp);
    report_put_html(fp, LIMITCURVE_FIGURE_TITLE);
    fputs(". A limit is a colour and a marker, a parameter set a dash pattern; a frequency "
          "at which the limit was not reached up to the ladder's cap has no point."
          "</figcaption>\n</figure>\n", fp);
    fputs("<table><tr><th>parameter set</th><th>limit</th><th>frequencies reached</th>"
          "<th>lowest amplitude (gal)</th><th>at period (s)</th><th>its displacement (mm)"
          "</th><th>longest period (s)</th><th>amplitude there (gal)</th></tr>\n", fp);
    size_t i = 0;
    while (i < lc->count) {
        size_t j = i + 1;
        while (j < lc->count && limitcurve_same_curve(&lc->pts[i], &lc->pts[j]))
            j++;
        curve_row(fp, lc, i, j);
        i = j;
    }
    fputs("</table>\n", fp);
}
