/* report.h — report.html: the thresholds beside the published ones, the records (and
 * which are substitutes), the figures, the superposition check.
 *
 * The page is offline: no script, no remote resource; the figures are the SVG files
 * beside it, referenced by relative name. Each figure image sits in a frame of the
 * colour REPORT_FRAME_RGB (a colour used nowhere else on the page) so that a screenshot
 * can find every figure's region. Record names, parameters and notes are HTML-escaped.
 * The caller writes it to a temporary name and renames it after the figures. */
#ifndef RQ_REPORT_H
#define RQ_REPORT_H

#include "figure.h"
#include "limitcurve_report.h"
#include "sensitivity_report.h"
#include "report_sure.h"
#include "reduce.h"
#include "superposition.h"
#include "threshold.h"

#include <stdio.h>

#define REPORT_FRAME_RGB "#3d6e99"   /* (61, 110, 153) */

/* Published thresholds (PAPER.md): the paper's, and others in use. */
struct report_published {
    const char *who, *basis;
    double pga_gal;
};
extern const struct report_published report_published[];
extern const int report_published_count;

struct report_input {
    const char *name;                   /* campaign name */
    const char *jobs_dir;               /* where the job results were read */
    const struct reduce_set *set;
    const struct threshold_table *thr;
    const struct superposition *sp;
    const struct figure_set *fig;
    const struct threshold_limits *lim;
    const struct report_sure_input *sure;   /* bases and fragility (NULL: not shown) */
    const struct limitcurve *lc;            /* limit curves (NULL or empty: not shown) */
    const struct limitcurve_figure *lc_fig;
    const struct sensitivity *sens;         /* sensitivity (NULL or empty: not shown) */
    const struct sensitivity_figure *sens_fig;
    enum threshold_index sens_basis;
};

/* Helpers shared with report_sure.c: HTML-escaped text; a number or an em dash when it
 * is NaN; a record's label with its paper slot. */
void report_put_html(FILE *fp, const char *s);
void report_put_number(FILE *fp, const char *fmt, double v);
/* A crossing not reached or not known: "not reached (&gt; 98.1)", or for a record
 * without any result "incomplete (no result: 3 levels failed or not done)". */
void report_put_unreached(FILE *fp, const struct threshold_crossing *c);
void report_put_record(FILE *fp, const char *key);
/* A shipped campaign's make target, with its campaign file for an installed program,
 * which has no make targets. */
void report_put_shipped(FILE *fp, const char *name);
/* "model M, parameters P[, options O]": a set of curves named so that two sets that
 * differ only by a solver option (solver.track = rigid, lumped) read apart. */
void report_put_set_name(FILE *fp, const char *model, const char *params, const char *options);
/* "State C", on the 3D model "State C at rest", or "State C at 300 km/h". */
void report_put_state_c(FILE *fp, const char *model, double speed_kmh);
/* A threshold row's set (report_put_set_name) and, on the 3D model, the speed of its
 * State C curves: "..., State C at 300 km/h". */
void report_put_threshold_set(FILE *fp, const struct threshold_row *r);

/* A figure of the set, framed, with its caption, or the note why it was not drawn. */
void report_put_figure(FILE *fp, const struct figure_set *f, enum figure_id id, const char *anchor,
                       const char *caption);
/* The superposition section (report_superposition.c). */
void report_superposition_write(FILE *fp, const struct superposition *sp, const struct figure_set *fig);

void report_write_html(FILE *fp, const struct report_input *in);

#endif
