/* fragility_figure.c — gnuplot data and script of fig_fragility.svg
 * (fragility_figure.h). */
#include "fragility_figure.h"
#include "error.h"
#include "plot.h"
#include "textfile.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b"};
#define NCOLOURS (sizeof colours / sizeof colours[0])

/* The rows drawn: the basis at Q/P 0.20 in PGA, fitted. */
static int drawn_row(const struct fragility_row *r, enum threshold_index basis)
{
    return r->im == FRAGILITY_PGA && r->index == basis &&
           fabs(r->limit - THRESHOLD_WARNING_QP) < 1e-12 && r->fit.status == FRAGILITY_OK;
}

static void row_label(const struct fragility_row *r, char *buf, size_t size)
{
    const char *base = strrchr(r->params, '/');
    snprintf(buf, size, "%.60s %s%s%.80s, state %s, %g km/h: theta %.0f gal, beta %.2f", r->model,
             base ? base + 1 : r->params[0] ? r->params : "default",
             r->options && r->options[0] ? " " : "", r->options ? r->options : "", r->state,
             r->speed_kmh, r->fit.theta, r->fit.beta);
}

/* Points (stripe, z/n) then the curve, one gnuplot index each, per drawn row. */
static int write_data(FILE *dat, const struct fragility_table *t, enum threshold_index basis,
                      double *xmax)
{
    int n = 0;
    *xmax = 0;
    for (size_t i = 0; i < t->count; i++) {
        const struct fragility_row *r = &t->rows[i];
        if (!drawn_row(r, basis))
            continue;
        for (size_t j = 0; j < r->stripes; j++)
            *xmax = fmax(*xmax, r->stripe[j].pga_gal);
        *xmax = fmax(*xmax, 2.0 * r->fit.theta);
    }
    for (size_t i = 0; i < t->count; i++) {
        const struct fragility_row *r = &t->rows[i];
        if (!drawn_row(r, basis))
            continue;
        for (size_t j = 0; j < r->stripes; j++)
            if (r->stripe[j].n > 0)
                fprintf(dat, "%.10g %.10g %.10g\n", r->stripe[j].pga_gal,
                        r->stripe[j].z / r->stripe[j].n, r->stripe[j].n);
        fputs("\n\n", dat);
        for (int k = 1; k <= 200; k++) {
            double x = *xmax * k / 200.0;
            fprintf(dat, "%.10g %.10g\n", x, fragility_norm_cdf(log(x / r->fit.theta) / r->fit.beta));
        }
        fputs("\n\n", dat);
        n++;
    }
    return n;
}

static int write_script(FILE *gp, const struct fragility_figure *f, const char *dat_path,
                        const struct fragility_table *t, enum threshold_index basis, double xmax)
{
    fprintf(gp, "set terminal svg size %d,%d fixed enhanced font 'Sans,12' background rgb 'white'\n",
            FRAGILITY_FIGURE_WIDTH_PX, FRAGILITY_FIGURE_HEIGHT_PX);
    fputs("set encoding utf8\nset output ", gp);
    plot_put_string(gp, f->tmp);
    fputs("\nset grid lc rgb '#dddddd'\nset title ", gp);
    plot_put_string(gp, FRAGILITY_FIGURE_TITLE);
    fprintf(gp, " noenhanced\nset xlabel 'PGA (gal)'\nset ylabel 'P(%s >= 0.20)' noenhanced\n",
            threshold_index_name(basis));
    fprintf(gp, "set xrange [0:%.6g]\nset yrange [0:1.02]\n", xmax);
    fprintf(gp, "set arrow from graph 0, first %g to graph 1, first %g nohead dt 3 lc rgb "
                "'#888888'\n", t->opt.probability, t->opt.probability);
    fprintf(gp, "set label 'p = %g' at graph 0.01, first %g offset 0,0.6 textcolor rgb '#666666'\n",
            t->opt.probability, t->opt.probability);
    fputs("set key inside right bottom Left reverse samplen 2 noenhanced\nplot", gp);
    int k = 0;
    for (size_t i = 0; i < t->count; i++) {
        const struct fragility_row *r = &t->rows[i];
        if (!drawn_row(r, basis))
            continue;
        char label[300];
        row_label(r, label, sizeof label);
        const char *c = colours[k % NCOLOURS];
        fputs(k ? ", \\\n     " : " ", gp);
        plot_put_string(gp, dat_path);
        fprintf(gp, " index %d with points pt 7 ps 0.9 lc rgb '%s' notitle, \\\n     ", 2 * k, c);
        plot_put_string(gp, dat_path);
        fprintf(gp, " index %d with lines lw 2 lc rgb '%s' title ", 2 * k + 1, c);
        plot_put_string(gp, label);
        k++;
    }
    fputc('\n', gp);
    return RQ_OK;
}

struct draw_ctx {
    struct fragility_figure *f;
    const struct fragility_table *t;
    enum threshold_index basis;
    double xmax;
};

static int draw_data(FILE *fp, void *ctx)
{
    struct draw_ctx *d = ctx;
    return write_data(fp, d->t, d->basis, &d->xmax);
}

static void draw_script(FILE *fp, const char *dat_path, void *ctx)
{
    struct draw_ctx *d = ctx;
    write_script(fp, d->f, dat_path, d->t, d->basis, d->xmax);
}

int fragility_figure_draw(struct fragility_figure *f, const char *out_dir,
                          const struct fragility_table *t, enum threshold_index basis)
{
    memset(f, 0, sizeof *f);
    char gnuplot[4096], empty[200];
    if (plot_svg_begin(out_dir, FRAGILITY_FIGURE_FILE, f->path, f->tmp, sizeof f->path, gnuplot,
                       sizeof gnuplot, f->note, sizeof f->note) != 0)
        return RQ_OK;
    struct draw_ctx d = {f, t, basis, 0};
    struct plot_io io = {draw_data, draw_script, &d};
    int n = 0, rc = plot_draw(gnuplot, "fragility", &io, &n);
    snprintf(empty, sizeof empty, "no fragility of %s at 0.20 could be fitted (too few "
             "motions, or their outcomes do not overlap)", threshold_index_name(basis));
    return plot_svg_end(rc, n, &f->drawn, f->note, sizeof f->note, empty, f->tmp);
}

int fragility_figure_commit(struct fragility_figure *f)
{
    return plot_svg_commit(&f->drawn, f->tmp, f->path);
}

void fragility_figure_abort(struct fragility_figure *f)
{
    plot_svg_abort(f->drawn, f->tmp);
}
