/* sensitivity_report.h — the sensitivity in the report: fig_tornado.svg (per parameter
 * set, the governing threshold of the headline basis at Q/P 0.20 at each parameter's
 * low and high value, as bars from the base threshold, the parameters sorted by their
 * swing: a tornado), drawn by gnuplot (plot.h), and the report section "What the
 * threshold depends on" with the figure, the table of the governing rows and, per
 * record, the parameter that moves it most.
 * The figure is written under a hidden temporary name in out_dir and renamed into place
 * by sensitivity_report_commit (sensitivity_report_abort removes it); nothing to draw or
 * no gnuplot: not drawn, and note says why. */
#ifndef RQ_SENSITIVITY_REPORT_H
#define RQ_SENSITIVITY_REPORT_H

#include "sensitivity.h"

#include <stdio.h>

#define SENSITIVITY_FIGURE_FILE "fig_tornado.svg"
#define SENSITIVITY_FIGURE_TITLE "What the threshold depends on: the governing Q/P 0.20 threshold at each parameter's low and high value"
#define SENSITIVITY_FIGURE_WIDTH_PX 860
#define SENSITIVITY_PANEL_HEIGHT_PX 120     /* and 24 px per bar */

struct sensitivity_figure {
    int drawn;                  /* 1 drawn, 2 committed */
    int height_px;
    char tmp[4096], path[4096];
    char note[320];
};

int sensitivity_report_draw(struct sensitivity_figure *f, const char *out_dir,
                            const struct sensitivity *s, enum threshold_index basis);
int sensitivity_report_commit(struct sensitivity_figure *f);
void sensitivity_report_abort(struct sensitivity_figure *f);
/* The report section (nothing when s has no row). */
void sensitivity_report_write_html(FILE *fp, const struct sensitivity *s,
                                   const struct sensitivity_figure *f, enum threshold_index basis);

#endif
