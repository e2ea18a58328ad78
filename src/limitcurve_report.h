/* limitcurve_report.h — the limit curves in the report: fig_limitcurve.svg (the sine
 * amplitude in gal, and its displacement amplitude in mm, against the period, log-log,
 * one line per parameter set, basis and limit: a limit is a colour and a marker, a
 * parameter set a dash pattern), drawn by gnuplot (plot.h), and the report section
 * "Running-safety limit curves" with the figure and the lowest amplitude of each curve.
 *
 * The data and script go to a scratch directory (mkdtemp under $TMPDIR or /tmp),
 * removed afterwards; gnuplot writes the SVG under a hidden temporary name in out_dir,
 * limitcurve_report_commit renames it into place, limitcurve_report_abort removes it.
 * Nothing to draw or no gnuplot: not drawn, and note says why. */
#ifndef RQ_LIMITCURVE_REPORT_H
#define RQ_LIMITCURVE_REPORT_H

#include "limitcurve.h"

#include <stdio.h>

#define LIMITCURVE_FIGURE_FILE "fig_limitcurve.svg"
#define LIMITCURVE_FIGURE_TITLE "Running-safety limit curves: sine amplitude reaching each limit against the period"
#define LIMITCURVE_FIGURE_WIDTH_PX 860
#define LIMITCURVE_FIGURE_HEIGHT_PX 820

struct limitcurve_figure {
    int drawn;                  /* 1 drawn, 2 committed */
    char tmp[4096], path[4096];
    char note[320];
};

int limitcurve_report_draw(struct limitcurve_figure *f, const char *out_dir,
                           const struct limitcurve *lc);
int limitcurve_report_commit(struct limitcurve_figure *f);
void limitcurve_report_abort(struct limitcurve_figure *f);
/* The report section (nothing when lc has no point). */
void limitcurve_report_write_html(FILE *fp, const struct limitcurve *lc,
                                  const struct limitcurve_figure *f);

#endif
