/* figure_history.c — time histories of the governing job of each parameter set
 * (figure.h: fig_history_K.svg).
 *
 * The governing job is the governing record's State C job at the first level that
 * reaches Q/P 0.20 (the upper level of the bracket; the lowest level when it already
 * reaches it). It is run again, as the queue ran it, with solve --history into the
 * scratch directory (the same job gives the same peaks: the run is reproducible), and
 * its history drawn in four panels against time: the ground acceleration (gal), and
 * over the wheels the largest Q/P = Q/P, wheel load reduction dP/P = (P0 - P) / P0 (P0
 * the wheel's load in the first row, the static equilibrium) and lift (mm). The wheel
 * columns are found by name, q_*_kn, p_*_kn and lift_*_mm, so the 2D and 3D histories
 * are read alike. */
#include "figure.h"
#include "child.h"
#include "csv.h"
#include "error.h"
#include "plot.h"

#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MAX_WHEELS 16

/* The governing job of warning row g: its row in s, or NULL. */
static const struct reduce_row *governing_job(const struct reduce_set *s,
                                              const struct threshold_row *g)
{
    const struct reduce_row *best = NULL;
    double want = g->c.status == THRESHOLD_REACHED ? g->c.upper_gal : g->c.pga_gal;
    for (size_t i = 0; i < s->count; i++) {
        const struct reduce_row *r = &s->rows[i];
        if (strcmp(r->p.state, "C") || strcmp(r->p.record, g->record) ||
            strcmp(r->p.model, g->model) || strcmp(r->params, g->params))
            continue;
        if (!best || fabs(r->p.pga_gal - want) < fabs(best->p.pga_gal - want))
            best = r;
    }
    return best;
}

/* solve --history for the job file; 0 ok, else a note in why. */
static int run_history(const char *job, const char *hist, const char *out, char *why,
                       size_t size)
{
    char *argv[] = {"railquake", "solve", "--reproducible", "--history", (char *)hist,
                    "--out", (char *)out, (char *)job, NULL};
    extern char **environ;
    struct child c;
    int devnull = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (devnull < 0) {
        snprintf(why, size, "cannot open /dev/null");
        return -1;
    }
    memset(&c, 0, sizeof c);
    int rc = child_start(&c, "/proc/self/exe", argv, environ, devnull);
    if (rc == RQ_OK)
        rc = child_wait(&c) < 0 ? RQ_ERR_RUN : RQ_OK;
    close(devnull);
    if (rc == RQ_OK && child_exit_code(&c) != 0)
        rc = RQ_ERR_RUN;
    if (rc != RQ_OK)
        snprintf(why, size, "the governing job (%.200s) did not run again with --history", job);
    return rc;
}

/* The history's wheel columns: Q, P, lift per wheel. */
struct wheels {
    int q[MAX_WHEELS], p[MAX_WHEELS], lift[MAX_WHEELS];
    int n;
    int t, ground;
};

static int find_wheels(const struct csv_table *t, struct wheels *w)
{
    memset(w, 0, sizeof *w);
    w->t = csv_column(t, "t_s");
    w->ground = csv_column(t, "ground_accel_m_s2");
    for (size_t c = 0; c < t->cols && w->n < MAX_WHEELS; c++) {
        const char *h = t->header[c];
        size_t n = strlen(h);
        if (strncmp(h, "q_", 2) || n < 6 || strcmp(h + n - 3, "_kn"))
            continue;
        char name[96];
        snprintf(name, sizeof name, "p_%.*s_kn", (int)(n - 5), h + 2);
        int p = csv_column(t, name);
        snprintf(name, sizeof name, "lift_%.*s_mm", (int)(n - 5), h + 2);
        int l = csv_column(t, name);
        if (p < 0 || l < 0)
            continue;
        w->q[w->n] = (int)c;
        w->p[w->n] = p;
        w->lift[w->n++] = l;
    }
    return w->t >= 0 && w->ground >= 0 && w->n > 0;
}

static double cell(const struct csv_table *t, size_t row, int col)
{
    const char *s = csv_cell(t, row, col);
    return s && *s ? strtod(s, NULL) : NAN;
}

/* t, ground (gal), max Q/P, max dP/P, max lift (mm), one row per history row; the
 * largest lift into *lift_max (0: no wheel left its rail). */
static int write_dat(const struct csv_table *t, const struct wheels *w, FILE *dat, double *lift_max)
{
    *lift_max = 0;
    double p0[MAX_WHEELS];
    for (int k = 0; k < w->n; k++)
        p0[k] = cell(t, 0, w->p[k]);
    for (size_t r = 0; r < t->rows; r++) {
        double qp = NAN, un = NAN, lift = NAN;
        for (int k = 0; k < w->n; k++) {
            double q = cell(t, r, w->q[k]), p = cell(t, r, w->p[k]), l = cell(t, r, w->lift[k]);
            if (p > 0 && !(fabs(q / p) <= qp))
                qp = fabs(q / p);
            if (p0[k] > 0 && !((p0[k] - p) / p0[k] <= un))
                un = (p0[k] - p) / p0[k];
            if (!(l <= lift))
                lift = l;
        }
        if (lift > *lift_max)
            *lift_max = lift;
        fprintf(dat, "%.6g %.6g %.6g %.6g %.6g\n", cell(t, r, w->t), 100.0 * cell(t, r, w->ground),
                qp, un, lift);
    }
    return ferror(dat) ? RQ_ERR_RUN : RQ_OK;
}

static void write_script(FILE *gp, const char *dat, const char *out, const char *title,
                         const struct threshold_limits *lim, double lift_max)
{
    fprintf(gp, "set terminal svg size %d,%d fixed enhanced font 'Sans,11' background rgb 'white'\n"
                "set encoding utf8\nset output ", FIGURE_HISTORY_WIDTH_PX, FIGURE_HISTORY_HEIGHT_PX);
    plot_put_string(gp, out);
    fputs("\nset grid lc rgb '#dddddd'\nset multiplot layout 4,1 title ", gp);
    plot_put_string(gp, title);
    fputs(" noenhanced\nset lmargin 10\nset key off\n", gp);
    static const char *const ylabel[] = {"ground (gal)", "max Q/P", "max dP/P", "lift (mm)"};
    static const char *const colour[] = {"#555555", "#4477AA", "#EE6677", "#228833"};
    for (int k = 0; k < 4; k++) {
        fprintf(gp, "set ylabel '%s'\n", ylabel[k]);
        fputs(k == 3 ? "set xlabel 't (s)'\nset format x '%g'\n" : "unset xlabel\nset format x ''\n", gp);
        fputs("unset arrow\n", gp);
        if (k == 3 && !(lift_max > 0))
            fputs("set yrange [0:1]\n", gp);   /* no lift: an axis, not gnuplot's empty range */
        if (k == 1)
            fprintf(gp, "set arrow from graph 0, first %.6g to graph 1, first %.6g nohead dt 2 "
                        "lc rgb '#d62728'\n", THRESHOLD_WARNING_QP, THRESHOLD_WARNING_QP);
        if (k == 2 && lim->nunloading)
            fprintf(gp, "set arrow from graph 0, first %.6g to graph 1, first %.6g nohead dt 2 "
                        "lc rgb '#888888'\n", lim->unloading[0], lim->unloading[0]);
        fputs("plot ", gp);
        plot_put_string(gp, dat);
        fprintf(gp, " using 1:%d with lines lw 1.2 lc rgb '%s'\n", k + 2, colour[k]);
    }
    fputs("unset multiplot\n", gp);
}

/* One parameter set's figure into f->hist[k]; a job that cannot be drawn leaves a note. */
static int draw_one(struct figure_set *f, const char *scratch, const char *queue_dir,
                    const struct reduce_set *s, const struct threshold_row *g,
                    const struct threshold_limits *lim, const char *gnuplot)
{
    struct figure_history *h = &f->hist[f->nhist];
    const struct reduce_row *r = governing_job(s, g);
    char job[4200], hist[4200], out[4200], dat[4200], gpp[4200];
    const char *opts = g->options ? g->options : "";
    snprintf(h->title, sizeof h->title, "%s%s%.120s%s%.120s: %.120s, %.1f gal (the first level "
             "reaching Q/P 0.20), State C", g->model, g->params[0] ? " " : "", g->params,
             opts[0] ? ", " : "", opts, r ? r->p.record : g->record, r ? r->p.pga_gal : g->c.pga_gal);
    if (!r || !queue_dir) {
        snprintf(h->note, sizeof h->note, "no job of the governing record at that level");
        f->nhist++;
        return RQ_OK;
    }
    snprintf(job, sizeof job, "%s/done/%s.job", queue_dir, r->p.job_id);
    if (access(job, R_OK) != 0) {
        snprintf(h->note, sizeof h->note, "the governing job's file %.200s is not in the queue",
                 job);
        f->nhist++;
        return RQ_OK;
    }
    snprintf(hist, sizeof hist, "%s/history.csv", scratch);
    snprintf(out, sizeof out, "%s/peaks.csv", scratch);
    snprintf(dat, sizeof dat, "%s/history.dat", scratch);
    snprintf(gpp, sizeof gpp, "%s/history.gp", scratch);
    f->nhist++;
    if (run_history(job, hist, out, h->note, sizeof h->note) != RQ_OK)
        return RQ_OK;
    struct csv_table t = {0};
    struct wheels w;
    if (access(hist, R_OK) != 0) {
        snprintf(h->note, sizeof h->note, "model %s writes no time history", r->p.model);
        unlink(out);
        return RQ_OK;
    }
    /* a history that cannot be read or drawn is a note, never a failed reduce */
    int rc = csv_read(&t, hist) < 0 ? 1 : RQ_OK;
    if (rc == RQ_OK && (t.rows == 0 || !find_wheels(&t, &w)))
        rc = 1;
    if (rc == 1)
        snprintf(h->note, sizeof h->note, "the history has no wheel forces (q_*_kn, p_*_kn, "
                 "lift_*_mm)");
    FILE *fd = rc == RQ_OK ? fopen(dat, "w") : NULL;
    FILE *fg = fd ? fopen(gpp, "w") : NULL;
    if (rc == RQ_OK && (!fd || !fg))
        rc = error_run("cannot write the history figure's files in %s", scratch);
    double lift_max = 0;
    if (rc == RQ_OK)
        rc = write_dat(&t, &w, fd, &lift_max);
    if (rc == RQ_OK)
        write_script(fg, dat, h->tmp, h->title, lim, lift_max);
    if (fd && fclose(fd) != 0 && rc == RQ_OK)
        rc = RQ_ERR_RUN;
    if (fg && fclose(fg) != 0 && rc == RQ_OK)
        rc = RQ_ERR_RUN;
    if (rc == RQ_OK)
        rc = plot_run(gnuplot, gpp, scratch);
    if (rc == RQ_OK)
        h->drawn = 1;
    unlink(hist);
    unlink(out);
    unlink(dat);
    unlink(gpp);
    csv_release(&t);
    return rc < 0 ? rc : RQ_OK;
}

int figure_history_draw(struct figure_set *f, const char *scratch,
                        const char *queue_dir, const struct reduce_set *s,
                        const struct threshold_table *t, const struct threshold_limits *lim,
                        const char *gnuplot)
{
    int rc = RQ_OK;
    for (size_t i = 0; i < t->count && rc == RQ_OK && f->nhist < FIGURE_MAX_HISTORIES; i++) {
        const struct threshold_row *g = &t->rows[i];
        if (!g->warning || (g->c.status != THRESHOLD_REACHED && g->c.status != THRESHOLD_AT_LOWEST))
            continue;
        rc = draw_one(f, scratch, queue_dir, s, g, lim, gnuplot);
    }
    return rc;
}
