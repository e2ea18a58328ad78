/* plot.h — gnuplot as a child process: found on PATH, run on a script file.
 *
 * gnuplot is started with fork + execve and an argv (never a shell), stdin and stdout
 * on /dev/null, stderr inherited so its messages reach the user. Its environment is
 * fixed (LC_ALL=C.UTF-8: UTF-8 labels, and '.' decimals, HOME set to the caller's scratch directory so no
 * ~/.gnuplot changes the figures, PATH=/usr/bin:/bin). An exec failure is reported
 * through a close-on-exec pipe; a gnuplot killed by signal N is status 128+N. */
#ifndef RQ_PLOT_H
#define RQ_PLOT_H

#include <stddef.h>
#include <stdio.h>

/* $RQ_GNUPLOT, else the first executable 'gnuplot' on $PATH, into path.
 * 0 found, 1 not found (informative). */
int plot_find_gnuplot(char *path, size_t size);
/* Run 'gnuplot script' with HOME=home. 0 ok; RQ_ERR_RUN (with a message) when it
 * cannot be started or exits non-zero. */
int plot_run(const char *gnuplot, const char *script, const char *home);
/* One figure from one data file and one script, in a fresh scratch directory (mkdtemp
 * STEM.XXXXXX under $TMPDIR or /tmp, removed afterwards): data(fp, ctx) writes the data
 * and returns how many curves it holds (0: nothing to draw, gnuplot is not run);
 * script(fp, dat_path, ctx) writes the gnuplot script. *curves = data's count; 0 or
 * RQ_ERR_RUN (a scratch file that cannot be written, gnuplot failing). */
struct plot_io {
    int (*data)(FILE *fp, void *ctx);
    void (*script)(FILE *fp, const char *dat_path, void *ctx);
    void *ctx;
};
int plot_draw(const char *gnuplot, const char *stem, const struct plot_io *io, int *curves);
/* A figure's prologue: path = OUT_DIR/FILE, tmp = OUT_DIR/.FILE.tmp.PID (each size
 * bytes), gnuplot's path (gsize bytes): 0, or 1 when gnuplot is not found (note says so;
 * the figure is not drawn). */
int plot_svg_begin(const char *out_dir, const char *file, char *path, char *tmp, size_t size,
                   char *gnuplot, size_t gsize, char *note, size_t nsize);
/* Its epilogue after plot_draw's rc and curves: *drawn = 1 when drawn, note = empty_note
 * when there was nothing to draw, tmp removed on an error. Returns rc. */
int plot_svg_end(int rc, int curves, int *drawn, char *note, size_t nsize,
                 const char *empty_note, const char *tmp);
/* An SVG that gnuplot wrote to tmp, until it is committed to path: drawn 0 (not drawn:
 * commit removes a stale path), 1 (drawn: commit renames tmp onto path and sets 2), 2
 * (committed). abort removes tmp unless committed. */
int plot_svg_commit(int *drawn, const char *tmp, const char *path);
void plot_svg_abort(int drawn, const char *tmp);
/* s as a gnuplot single-quoted string (quotes doubled, line ends as spaces). */
void plot_put_string(FILE *fp, const char *s);

#endif
