/* figure.h — the report's SVG figures, drawn by gnuplot's svg terminal (plot.h).
 *
 *   fig_qp_vs_pga.svg         max Q/P of State C against PGA, one line per curve (a
 *                             record, parameter set and speed: a record is a colour and
 *                             a marker, a parameter set a dash pattern), the Q/P limits
 *                             as lines (0.20 in bold), the 0.20 crossings marked, the
 *                             paper's 50 gal and the thresholds in use as vertical lines
 *                             (not for synthetic motions alone): the paper's Fig. 34
 *   fig_unloading_vs_pga.svg  max dP/P against PGA with the dP/P limits
 *   fig_superposition.svg     A against B + C (Q/P and dP/P), one point set per speed,
 *                             with the line A = B + C
 *   fig_history_K.svg         the time histories of the governing job of parameter set
 *                             K (ground motion, Q/P, dP/P, lift), run again with
 *                             solve --history (figure_history.c)
 * Data and scripts go to a fresh scratch directory (mkdtemp under $TMPDIR or /tmp),
 * removed afterwards. gnuplot writes each SVG under a hidden temporary name in out_dir;
 * figure_commit renames them into place, figure_abort removes them. A figure with no
 * data is not drawn and note[] says why; so is every figure when gnuplot is not found
 * (a warning, the report says so), while a gnuplot that fails is an error. */
#ifndef RQ_FIGURE_H
#define RQ_FIGURE_H

#include "reduce.h"
#include "superposition.h"
#include "threshold.h"

enum figure_id { FIGURE_QP, FIGURE_UNLOADING, FIGURE_SUPERPOSITION, FIGURE_COUNT };

#define FIGURE_MAX_HISTORIES 8
#define FIGURE_HISTORY_WIDTH_PX 860
#define FIGURE_HISTORY_HEIGHT_PX 640

/* The time histories of one parameter set's governing job. */
struct figure_history {
    int drawn;
    char tmp[4096], path[4096];
    char title[400];
    char note[320];                 /* why it was not drawn */
};

struct figure_set {
    int drawn[FIGURE_COUNT];
    int height_px[FIGURE_COUNT];    /* as drawn: figure_height_px, or taller (figure_key_height) */
    char tmp[FIGURE_COUNT][4096];   /* gnuplot's output, until committed */
    char path[FIGURE_COUNT][4096];  /* out_dir/NAME.svg */
    char note[FIGURE_COUNT][320];   /* why a figure was not drawn */
    struct figure_history hist[FIGURE_MAX_HISTORIES];
    int nhist;
};

extern const char *const figure_file[FIGURE_COUNT];  /* "fig_qp_vs_pga.svg", ... */
extern const char *const figure_title[FIGURE_COUNT];
extern const int figure_width_px[FIGURE_COUNT], figure_height_px[FIGURE_COUNT];
/* The height of an index figure whose key holds entries lines: figure_height_px while the
 * key fits beside the plot (FIGURE_KEY_LINES), else the key goes below it in two columns
 * and the figure is taller by its rows (FIGURE_KEY_LINE_PX each). Beside the plot gnuplot
 * drew only the lines that fit, over the curves (make fragility's 21 motions on two
 * parameter sets: 12 of 43 shown). */
#define FIGURE_KEY_LINES 16
#define FIGURE_KEY_LINE_PX 18
int figure_key_height(enum figure_id id, size_t entries);

/* queue_dir: the campaign's queue (the governing jobs' files), or NULL. */
int figure_draw(struct figure_set *f, const char *out_dir, const char *queue_dir,
                const struct reduce_set *s, const struct threshold_table *t,
                const struct superposition *sp, const struct threshold_limits *lim);
/* figure_history.c: f->hist[] for each warning row of t, drawn in scratch. */
int figure_history_draw(struct figure_set *f, const char *scratch,
                        const char *queue_dir, const struct reduce_set *s,
                        const struct threshold_table *t, const struct threshold_limits *lim,
                        const char *gnuplot);
int figure_commit(struct figure_set *f);
void figure_abort(struct figure_set *f);

#endif
