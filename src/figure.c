/* figure.c — gnuplot data and scripts for the report's figures (figure.h). */
#include "figure.h"
#include "error.h"
#include "plot.h"
#include "report.h"
#include "textfile.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

const char *const figure_file[FIGURE_COUNT] = {
    "fig_qp_vs_pga.svg", "fig_unloading_vs_pga.svg", "fig_superposition.svg",
};
const char *const figure_title[FIGURE_COUNT] = {
    "Max Q/P of State C against PGA (cf. the paper's Fig. 34)",
    "Max wheel load reduction dP/P of State C against PGA",
    "Superposition: State A against B + C, per speed",
};
const int figure_width_px[FIGURE_COUNT] = {860, 860, 900};
const int figure_height_px[FIGURE_COUNT] = {460, 460, 430};

/* A record is a colour and a marker, a parameter set a dash pattern, so that every
 * curve can be told apart (12 records x 2 sets: 24 distinct lines). The colours are
 * Paul Tol's "muted" and "bright" qualitative schemes (distinct for colour-blind
 * readers, and in print), fixed so that figures are stable; the markers are
 * gnuplot's point types, filled and open. */
static const char *const colours[] = {
    "#4477AA", "#EE6677", "#228833", "#AA3377", "#CCBB44", "#66CCEE",
    "#332288", "#882255", "#117733", "#999933", "#44AA99", "#DDCC77",
};
#define NCOLOURS (sizeof colours / sizeof colours[0])
static const int points[] = {7, 5, 9, 11, 13, 15, 6, 4, 8, 10, 12, 14};
#define NPOINTS (sizeof points / sizeof points[0])
static const int dashes[] = {1, 2, 4, 5, 3};
#define NDASHES (sizeof dashes / sizeof dashes[0])

/* The scratch directory and the files made in it. */
struct scratch {
    char dir[4096];
    char files[8][4200];
    int nfiles;
};

static int scratch_open(struct scratch *sc)
{
    memset(sc, 0, sizeof *sc);
    const char *tmp = getenv("TMPDIR");
    snprintf(sc->dir, sizeof sc->dir, "%s/rq-figures.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(sc->dir))
        return error_run("cannot create a scratch directory %s: %s", sc->dir, strerror(errno));
    return RQ_OK;
}

static FILE *scratch_file(struct scratch *sc, const char *name, const char **path)
{
    if (sc->nfiles == (int)(sizeof sc->files / sizeof sc->files[0]))
        return NULL;
    char buf[sizeof sc->files[0]];
    snprintf(buf, sizeof buf, "%s/%s", sc->dir, name);
    char *p = sc->files[sc->nfiles++];
    memcpy(p, buf, sizeof buf);
    *path = p;
    FILE *fp = fopen(p, "w");
    if (!fp)
        error_run("cannot create %s: %s", p, strerror(errno));
    return fp;
}

static int scratch_close_file(FILE *fp, const char *path)
{
    int bad = ferror(fp);
    if (fclose(fp) != 0 || bad)
        return error_run("cannot write %s", path);
    return RQ_OK;
}

static void scratch_remove(struct scratch *sc)
{
    for (int i = 0; i < sc->nfiles; i++)
        unlink(sc->files[i]);
    if (sc->dir[0])
        rmdir(sc->dir);
    memset(sc, 0, sizeof *sc);
}

/* ---- the curves of State C ---------------------------------------------------------- */

struct curves {
    const struct reduce_row **rows;
    size_t n;
    size_t *start;              /* first row of curve k; start[ncurves] = n */
    size_t ncurves;
    size_t *record_ix, *set_ix; /* curve k's record and parameter set, numbered from 0 */
    int several_sets;           /* more than one (model, params): say which in labels */
    int several_speeds;         /* State C at several speeds: one curve per speed */
};

/* A curve: one record, parameter set and speed (a State C campaign run at several
 * speeds, as paper3d's, gives one curve per speed, never one line through them all). */
static int same_curve(const struct reduce_row *a, const struct reduce_row *b)
{
    return reduce_same_curve(a, b) && a->p.speed_kmh == b->p.speed_kmh;
}

static int cmp_curve_row(const void *x, const void *y)
{
    const struct reduce_row *a = *(const struct reduce_row *const *)x;
    const struct reduce_row *b = *(const struct reduce_row *const *)y;
    int c = reduce_set_cmp(a, b);   /* model, params, options: a set's curves together */
    if (!c)
        c = strcmp(a->p.record, b->p.record);
    if (!c && a->p.speed_kmh != b->p.speed_kmh)
        c = a->p.speed_kmh < b->p.speed_kmh ? -1 : 1;
    if (!c && a->p.pga_gal != b->p.pga_gal)
        c = a->p.pga_gal < b->p.pga_gal ? -1 : 1;
    return c;
}

/* Number curve k's record and set by first appearance. */
static void curves_number(struct curves *cv)
{
    size_t nrec = 0, nset = 0;
    for (size_t k = 0; k < cv->ncurves; k++) {
        const struct reduce_row *r = cv->rows[cv->start[k]];
        size_t rec = nrec, set = nset;
        for (size_t j = 0; j < k; j++) {
            const struct reduce_row *q = cv->rows[cv->start[j]];
            if (!strcmp(q->p.record, r->p.record))
                rec = cv->record_ix[j];
            if (reduce_set_cmp(q, r) == 0)
                set = cv->set_ix[j];
        }
        cv->record_ix[k] = rec;
        cv->set_ix[k] = set;
        nrec += rec == nrec;
        nset += set == nset;
    }
}

static int curves_build(struct curves *cv, const struct reduce_set *s)
{
    memset(cv, 0, sizeof *cv);
    int rc = threshold_curve_rows(s, &cv->rows, &cv->n);
    if (rc < 0)
        return rc;
    cv->start = malloc((cv->n + 1) * sizeof *cv->start);
    cv->record_ix = malloc((cv->n + 1) * sizeof *cv->record_ix);
    cv->set_ix = malloc((cv->n + 1) * sizeof *cv->set_ix);
    if (!cv->start || !cv->record_ix || !cv->set_ix) {
        free(cv->rows);
        free(cv->start);
        free(cv->record_ix);
        free(cv->set_ix);
        memset(cv, 0, sizeof *cv);
        return error_run("out of memory drawing the figures");
    }
    if (cv->n > 1)
        qsort(cv->rows, cv->n, sizeof *cv->rows, cmp_curve_row);
    for (size_t i = 0; i < cv->n; i++) {
        if (i == 0 || !same_curve(cv->rows[i - 1], cv->rows[i]))
            cv->start[cv->ncurves++] = i;
        if (i > 0 && reduce_set_cmp(cv->rows[0], cv->rows[i]))
            cv->several_sets = 1;
        if (i > 0 && cv->rows[0]->p.speed_kmh != cv->rows[i]->p.speed_kmh)
            cv->several_speeds = 1;
    }
    cv->start[cv->ncurves] = cv->n;
    curves_number(cv);
    return RQ_OK;
}

static void curves_release(struct curves *cv)
{
    free(cv->rows);
    free(cv->start);
    free(cv->record_ix);
    free(cv->set_ix);
    memset(cv, 0, sizeof *cv);
}

static void curve_label(const struct curves *cv, size_t k, char *buf, size_t size)
{
    const struct reduce_row *r = cv->rows[cv->start[k]];
    struct reduce_record_info info;
    reduce_record_info(r->p.record, &info);
    size_t n;
    if (cv->several_sets) {
        const char *base = strrchr(r->params, '/');
        n = (size_t)snprintf(buf, size, "%.100s (%s %.100s%s%.100s)", info.label, r->p.model,
                             base ? base + 1 : r->params[0] ? r->params : "default",
                             r->options[0] ? ", " : "", r->options);
    } else {
        n = (size_t)snprintf(buf, size, "%s", info.label);
    }
    if (cv->several_speeds && n < size)
        snprintf(buf + n, size - n, ", %.6g km/h", r->p.speed_kmh);
}

static double index_value(const struct reduce_row *r, enum threshold_index ix)
{
    return ix == THRESHOLD_QP ? r->p.max_qp : r->p.max_unloading;
}

/* ---- scripts -------------------------------------------------------------------------- */

/* A tic step of 1, 2 or 5 times a power of ten, near raw. */
static double nice_step(double raw)
{
    if (!(raw > 0))
        return 0.01;
    double p = pow(10.0, floor(log10(raw))), m = raw / p;
    return p * (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10);
}

int figure_key_height(enum figure_id id, size_t entries)
{
    if (entries <= FIGURE_KEY_LINES)
        return figure_height_px[id];
    return figure_height_px[id] + FIGURE_KEY_LINE_PX * (int)((entries + 1) / 2 + 1);
}

static void script_head(FILE *gp, enum figure_id id, int height_px, const char *out)
{
    fprintf(gp, "set terminal svg size %d,%d fixed enhanced font 'Sans,12' background rgb 'white'\n",
            figure_width_px[id], height_px);
    fputs("set encoding utf8\nset output ", gp);
    plot_put_string(gp, out);
    fputs("\nset grid lc rgb '#dddddd'\nset border lw 1\n", gp);
}

/* Q/P or dP/P against PGA. */
static int draw_index(struct figure_set *f, enum figure_id id, struct scratch *sc,
                      const struct reduce_set *s, const struct curves *cv,
                      const struct threshold_table *t,
                      const double *limits, size_t nlimits, enum threshold_index ix,
                      const char *gnuplot)
{
    const char *dat_path, *gp_path;
    double xmax = 0, ymax = 0;
    FILE *dat = scratch_file(sc, ix == THRESHOLD_QP ? "qp.dat" : "unloading.dat", &dat_path);
    if (!dat)
        return RQ_ERR_RUN;
    int *has = calloc(cv->ncurves + 1, sizeof *has);
    if (!has) {
        fclose(dat);
        return error_run("out of memory drawing the figures");
    }
    for (size_t k = 0; k < cv->ncurves; k++) {
        for (size_t i = cv->start[k]; i < cv->start[k + 1]; i++) {
            double v = index_value(cv->rows[i], ix), x = cv->rows[i]->p.pga_gal;
            if (isnan(v))
                continue;
            fprintf(dat, "%.10g %.10g\n", x, v);
            has[k] = 1;
            xmax = fmax(xmax, x);
            ymax = fmax(ymax, v);
        }
        fputs("\n\n", dat); /* one gnuplot index per curve, empty ones included */
    }
    /* the warning-limit crossings, for Q/P */
    size_t ncross = 0;
    for (size_t i = 0; ix == THRESHOLD_QP && i < t->count; i++) {
        const struct threshold_row *r = &t->rows[i];
        if (!r->governing && r->index == ix && fabs(r->limit - THRESHOLD_WARNING_QP) < 1e-12 &&
            r->c.status == THRESHOLD_REACHED) {
            fprintf(dat, "%.10g %.10g\n", r->c.pga_gal, r->limit);
            ncross++;
        }
    }
    int rc = scratch_close_file(dat, dat_path);
    int any = 0;
    for (size_t k = 0; k < cv->ncurves; k++)
        any |= has[k];
    if (rc < 0 || !any) {
        if (rc == RQ_OK)
            snprintf(f->note[id], sizeof f->note[id], "no State C result has a value of %s",
                     threshold_index_name(ix));
        free(has);
        return rc;
    }
    for (size_t k = 0; k < nlimits; k++)
        ymax = fmax(ymax, limits[k]);
    FILE *gp = scratch_file(sc, ix == THRESHOLD_QP ? "qp.gp" : "unloading.gp", &gp_path);
    if (!gp) {
        free(has);
        return RQ_ERR_RUN;
    }
    size_t entries = ncross ? 1 : 0;
    for (size_t k = 0; k < cv->ncurves; k++)
        entries += (size_t)has[k];
    f->height_px[id] = figure_key_height(id, entries);
    script_head(gp, id, f->height_px[id], f->tmp[id]);
    fputs("set title ", gp);
    plot_put_string(gp, figure_title[id]);
    fputs(" noenhanced\nset xlabel 'PGA (gal)'\nset x2label 'PGA (g)'\n", gp);
    fprintf(gp, "set ylabel %s noenhanced\n", ix == THRESHOLD_QP ? "'max Q/P'" : "'max dP/P'");
    fprintf(gp, "set link x2 via x/980.665 inverse x*980.665\nset x2tics %.6g format '%%.3g'\n"
                "set xtics nomirror\n", nice_step(xmax / REDUCE_GAL_PER_G / 5));
    /* The paper's threshold and those in use as vertical lines (not beside synthetic
     * motions: the demo is not a line's threshold). */
    int published = !reduce_all_synthetic(s);
    for (int k = 0; published && k < report_published_count; k++)
        xmax = fmax(xmax, report_published[k].pga_gal);
    fprintf(gp, "set xrange [0:%.6g]\nset yrange [0:%.6g]\n", 1.05 * xmax, 1.12 * ymax);
    for (int k = 0; published && k < report_published_count; k++) {
        const struct report_published *p = &report_published[k];
        int paper = k == 0;
        /* the name up to its first detail: "Shinkansen", "France", "the paper" */
        size_t n = strcspn(p->who, "(,");
        const char *hs = strstr(p->who, " high-speed");
        if (hs && (size_t)(hs - p->who) < n)
            n = (size_t)(hs - p->who);
        while (n > 0 && p->who[n - 1] == ' ')
            n--;
        fprintf(gp, "set arrow from first %.6g, graph 0 to first %.6g, graph 1 nohead lw %s dt %d "
                    "lc rgb '%s' back\n", p->pga_gal, p->pga_gal, paper ? "2" : "1.2",
                paper ? 1 : 3, paper ? "#555555" : "#999999");
        fprintf(gp, "set label '%.*s %.0f gal' at first %.6g, graph %.2f rotate by 90 right "
                    "offset -0.4,0 textcolor rgb '#555555' font ',9' noenhanced\n",
                (int)n, p->who, p->pga_gal, p->pga_gal, 0.98);
    }
    if (entries <= FIGURE_KEY_LINES)
        fputs("set key outside right top Left reverse samplen 2 noenhanced\n", gp);
    else
        fprintf(gp, "set key outside below left vertical maxrows %zu Left reverse samplen 2 "
                    "noenhanced font ',10'\n", (entries + 1) / 2);
    for (size_t k = 0; k < nlimits; k++) {
        int warn = ix == THRESHOLD_QP && fabs(limits[k] - THRESHOLD_WARNING_QP) < 1e-12;
        fprintf(gp, "set arrow from graph 0, first %.6g to graph 1, first %.6g nohead "
                    "lw %s dt %d lc rgb '%s' back\n",
                limits[k], limits[k], warn ? "2.5" : "1", warn ? 2 : 3, warn ? "#d62728" : "#888888");
        fprintf(gp, "set label '%s = %.2f' at graph 0.01, first %.6g left offset 0,0.6 "
                    "textcolor rgb '%s' noenhanced\n",
                ix == THRESHOLD_QP ? "Q/P" : "dP/P", limits[k], limits[k],
                warn ? "#d62728" : "#666666");
    }
    fputs("plot", gp);
    int first = 1;
    for (size_t k = 0; k < cv->ncurves; k++) {
        if (!has[k])
            continue;
        char label[300];
        curve_label(cv, k, label, sizeof label);
        fputs(first ? " " : ", \\\n     ", gp);
        plot_put_string(gp, dat_path);
        fprintf(gp, " index %zu with linespoints lw 2 dt %d pt %d ps 0.7 lc rgb '%s' title ", k,
                dashes[cv->set_ix[k] % NDASHES], points[cv->record_ix[k] % NPOINTS],
                colours[cv->record_ix[k] % NCOLOURS]);
        plot_put_string(gp, label);
        first = 0;
    }
    if (ncross) {
        fputs(", \\\n     ", gp);
        plot_put_string(gp, dat_path);
        fprintf(gp, " index %zu with points pt 2 ps 1.6 lw 2 lc rgb 'black' "
                    "title 'crossings of Q/P = 0.20'", cv->ncurves);
    }
    fputc('\n', gp);
    free(has);
    rc = scratch_close_file(gp, gp_path);
    if (rc == RQ_OK)
        rc = plot_run(gnuplot, gp_path, sc->dir);
    if (rc == RQ_OK)
        f->drawn[id] = 1;
    return rc;
}

/* A against B + C, per speed, Q/P on the left and dP/P on the right. */
static int draw_superposition(struct figure_set *f, struct scratch *sc,
                              const struct superposition *sp, const char *gnuplot)
{
    enum figure_id id = FIGURE_SUPERPOSITION;
    if (sp->npairs == 0) {
        snprintf(f->note[id], sizeof f->note[id], "%s", sp->note);
        return RQ_OK;
    }
    double *speeds = malloc(sp->npairs * sizeof *speeds);
    if (!speeds)
        return error_run("out of memory drawing the figures");
    size_t ns = 0;
    for (size_t i = 0; i < sp->npairs; i++) {
        double v = sp->pairs[i].a->p.speed_kmh;
        size_t k = 0;
        while (k < ns && speeds[k] != v)
            k++;
        if (k == ns)
            speeds[ns++] = v;
    }
    for (size_t i = 1; i < ns; i++) /* few speeds: insertion sort */
        for (size_t k = i; k > 0 && speeds[k - 1] > speeds[k]; k--) {
            double tmp = speeds[k];
            speeds[k] = speeds[k - 1];
            speeds[k - 1] = tmp;
        }
    const char *dat_path, *gp_path;
    double qmax = 0, umax = 0;
    int rc = RQ_ERR_RUN;
    FILE *gp = NULL, *dat = scratch_file(sc, "superposition.dat", &dat_path);
    if (!dat)
        goto done;
    for (size_t k = 0; k < ns; k++) {
        for (size_t i = 0; i < sp->npairs; i++) {
            const struct superposition_pair *p = &sp->pairs[i];
            if (p->a->p.speed_kmh != speeds[k])
                continue;
            double v[4] = {p->qp_b_plus_c, p->a->p.max_qp, p->un_b_plus_c, p->a->p.max_unloading};
            for (int j = 0; j < 4; j++)
                fprintf(dat, j ? " %.10g" : "%.10g", isnan(v[j]) ? NAN : v[j]);
            fputc('\n', dat);
            if (!isnan(v[0]) && !isnan(v[1]))
                qmax = fmax(qmax, fmax(v[0], v[1]));
            if (!isnan(v[2]) && !isnan(v[3]))
                umax = fmax(umax, fmax(v[2], v[3]));
        }
        fputs("\n\n", dat);
    }
    rc = scratch_close_file(dat, dat_path);
    if (rc < 0)
        goto done;
    rc = RQ_ERR_RUN;
    gp = scratch_file(sc, "superposition.gp", &gp_path);
    if (!gp)
        goto done;
    f->height_px[id] = figure_height_px[id];
    script_head(gp, id, f->height_px[id], f->tmp[id]);
    fputs("set multiplot layout 1,2 title ", gp);
    plot_put_string(gp, figure_title[id]);
    fputs(" noenhanced\nset size ratio -1\nset key top left opaque box noenhanced\n", gp);
    for (int panel = 0; panel < 2; panel++) {
        double m = 1.1 * (panel ? umax : qmax);
        if (m <= 0)
            m = 1;
        fprintf(gp, "set title '%s'\nset xlabel 'B + C'\nset ylabel 'A'\n",
                panel ? "max dP/P" : "max Q/P");
        fprintf(gp, "set xrange [0:%.6g]\nset yrange [0:%.6g]\nplot", m, m);
        for (size_t k = 0; k < ns; k++) {
            fputs(k ? ", \\\n     " : " ", gp);
            plot_put_string(gp, dat_path);
            fprintf(gp, " index %zu using %d:%d with points pt 7 ps 0.8 lc rgb '%s' "
                        "title '%.6g km/h'",
                    k, panel ? 3 : 1, panel ? 4 : 2, colours[k % NCOLOURS], speeds[k]);
        }
        fputs(", x with lines dt 2 lc rgb '#444444' title 'A = B + C'\n", gp);
    }
    fputs("unset multiplot\n", gp);
    rc = scratch_close_file(gp, gp_path);
    gp = NULL;
    if (rc == RQ_OK)
        rc = plot_run(gnuplot, gp_path, sc->dir);
    if (rc == RQ_OK)
        f->drawn[id] = 1;
done:
    if (gp)
        fclose(gp);
    free(speeds);
    return rc;
}

int figure_draw(struct figure_set *f, const char *out_dir, const char *queue_dir,
                const struct reduce_set *s, const struct threshold_table *t,
                const struct superposition *sp, const struct threshold_limits *lim)
{
    memset(f, 0, sizeof *f);
    for (int id = 0; id < FIGURE_COUNT; id++) {
        snprintf(f->path[id], sizeof f->path[id], "%s/%s", out_dir, figure_file[id]);
        snprintf(f->tmp[id], sizeof f->tmp[id], "%s/.%s.tmp.%ld", out_dir, figure_file[id],
                 (long)getpid());
    }
    for (int k = 0; k < FIGURE_MAX_HISTORIES; k++) {
        snprintf(f->hist[k].path, sizeof f->hist[k].path, "%s/fig_history_%d.svg", out_dir, k + 1);
        snprintf(f->hist[k].tmp, sizeof f->hist[k].tmp, "%s/.fig_history_%d.svg.tmp.%ld", out_dir,
                 k + 1, (long)getpid());
    }
    char gnuplot[4096];
    if (plot_find_gnuplot(gnuplot, sizeof gnuplot) != 0) {
        error_warn("gnuplot not found (install gnuplot-nox, or set RQ_GNUPLOT): "
                   "the report has no figures");
        for (int id = 0; id < FIGURE_COUNT; id++)
            snprintf(f->note[id], sizeof f->note[id],
                     "gnuplot was not found when the report was made");
        return RQ_OK;
    }
    struct scratch sc;
    struct curves cv;
    int rc = scratch_open(&sc);
    if (rc < 0)
        return rc;
    rc = curves_build(&cv, s);
    if (rc < 0)
        goto done;
    rc = draw_index(f, FIGURE_QP, &sc, s, &cv, t, lim->qp, lim->nqp, THRESHOLD_QP, gnuplot);
    if (rc == RQ_OK)
        rc = draw_index(f, FIGURE_UNLOADING, &sc, s, &cv, t, lim->unloading, lim->nunloading,
                        THRESHOLD_UNLOADING, gnuplot);
    if (rc == RQ_OK)
        rc = draw_superposition(f, &sc, sp, gnuplot);
    if (rc == RQ_OK)
        rc = figure_history_draw(f, sc.dir, queue_dir, s, t, lim, gnuplot);
    curves_release(&cv);
done:
    scratch_remove(&sc);
    if (rc < 0)
        figure_abort(f);
    return rc;
}

int figure_commit(struct figure_set *f)
{
    int rc = RQ_OK;
    for (int id = 0; id < FIGURE_COUNT; id++) {
        if (!f->drawn[id]) {
            unlink(f->path[id]); /* no stale figure from an earlier reduce */
            continue;
        }
        if (rename(f->tmp[id], f->path[id]) != 0) {
            rc = error_run("cannot rename %s to %s: %s", f->tmp[id], f->path[id], strerror(errno));
            break;
        }
        f->drawn[id] = 2; /* committed */
        rc = textfile_sync_dir(f->path[id]);
        if (rc < 0)
            break;
    }
    for (int k = 0; k < FIGURE_MAX_HISTORIES && rc == RQ_OK; k++) {
        struct figure_history *h = &f->hist[k];
        if (!h->drawn) {
            unlink(h->path); /* no stale figure from an earlier reduce */
            continue;
        }
        if (rename(h->tmp, h->path) != 0)
            rc = error_run("cannot rename %s to %s: %s", h->tmp, h->path, strerror(errno));
        else
            h->drawn = 2;
    }
    if (rc < 0)
        figure_abort(f);
    return rc;
}

void figure_abort(struct figure_set *f)
{
    for (int id = 0; id < FIGURE_COUNT; id++)
        if (f->tmp[id][0] && f->drawn[id] != 2)
            unlink(f->tmp[id]);
    for (int k = 0; k < f->nhist; k++)
        if (f->hist[k].tmp[0] && f->hist[k].drawn != 2)
            unlink(f->hist[k].tmp);
}
