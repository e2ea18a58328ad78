/* report_sure.c — the report's "Threshold bases" and "How sure is this threshold"
 * sections (report_sure.h). */
#include "report_sure.h"
#include "report.h"

#include <math.h>
#include <string.h>

/* State C, El Centro at 0.1 g, as the paper gives it (PAPER.md): the text (Figs. 24-31)
 * and Table 6 disagree; both are the paper's. */
#define PAPER_TEXT_QP 0.16
#define PAPER_TABLE6_QP 0.33
#define PAPER_TEXT_UNLOADING 0.33
#define PAPER_TABLE6_UNLOADING 0.85

static const char *basis_label(enum threshold_index ix)
{
    switch (ix) {
    case THRESHOLD_QP: return "Q/P per wheel, raw peak";
    case THRESHOLD_UNLOADING: return "\xce\x94P/P\xcc\x84 wheel load reduction";
    case THRESHOLD_QP_005: return "Q/P held 0.05 s";
    case THRESHOLD_QP_2M: return "Q/P, 2 m running mean (at speed)";
    case THRESHOLD_HP: return "H/P wheelset lateral force / wheel load";
    case THRESHOLD_LIFT: return "wheel lift (mm)";
    case THRESHOLD_NINDEX: break;
    }
    return "?";
}


static const char *opt(const char *s) { return s ? s : ""; }

static const struct threshold_row *governing(const struct threshold_table *t,
                                             const struct threshold_row *w,
                                             enum threshold_index ix, double limit)
{
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *r = &t->rows[i];
        if (r->governing && r->index == ix && fabs(r->limit - limit) < 1e-12 && threshold_same_set(w, r))
            return r;
    }
    return NULL;
}

static int elcentro_row_of_set(const struct reduce_row *r, const struct threshold_row *w)
{
    return !strcmp(r->p.state, "C") && !strcmp(r->p.model, w->model) &&
           !strcmp(r->params, w->params) && !strcmp(r->options, opt(w->options)) &&
           r->p.speed_kmh == w->speed_kmh && strstr(r->p.record, "elcentro-1940-ns");
}

/* Our State C value at El Centro (the paper's record slot) at the level nearest 0.1 g,
 * as Table 6 takes it, when that level is within 5 % of 0.1 g; else NaN. */
static double elcentro_value(const struct reduce_set *s, const struct threshold_row *w,
                             enum threshold_index ix)
{
    double v = NAN, nearest = NAN;
    for (size_t i = 0; i < s->count; i++)
        if (elcentro_row_of_set(&s->rows[i], w) &&
            (isnan(nearest) || fabs(s->rows[i].p.pga_g - 0.1) < fabs(nearest - 0.1)))
            nearest = s->rows[i].p.pga_g;
    if (!(fabs(nearest - 0.1) <= 0.005))
        return NAN;
    for (size_t i = 0; i < s->count; i++) {
        const struct reduce_row *r = &s->rows[i];
        if (!elcentro_row_of_set(r, w) || fabs(r->p.pga_g - nearest) > 1e-12)
            continue;
        double x = threshold_index_value(&r->p, ix);
        if (!isnan(x) && (isnan(v) || x > v))
            v = x;
    }
    return v;
}

/* The crossing's PGA: interpolated, at most the lowest level, or not reached. */
static void crossing_pga(FILE *fp, const struct threshold_crossing *c)
{
    if (threshold_unreached(c->status))
        report_put_unreached(fp, c);
    else
        report_put_number(fp, c->status == THRESHOLD_AT_LOWEST ? "&le; %.1f" : "%.1f", c->pga_gal);
}

static void threshold_cell(FILE *fp, const struct threshold_row *g)
{
    if (!g || g->c.status == THRESHOLD_NO_DATA) {
        fputs("<td>no data</td><td></td><td></td>", fp);
        return;
    }
    fputs("<td>", fp);
    crossing_pga(fp, &g->c);
    fputs("</td><td>", fp);
    if (g->record[0])
        report_put_record(fp, g->record);
    fputs("</td><td>", fp);
    double si = g->c.stop_impacts;
    fputs(threshold_unreached(g->c.status) ? "\xe2\x80\x94"
          : isnan(si) ? "not known" : si > 0 ? "<b>yes</b>" : "no", fp);
    fputs("</td>", fp);
}

static void bases_row(FILE *fp, const struct report_sure_input *in, const struct threshold_row *w,
                      enum threshold_index ix, double limit)
{
    const struct threshold_row *g = governing(in->thr, w, ix, limit);
    if (!g)
        g = governing(in->bases, w, ix, limit);
    int qp = threshold_is_qp_basis(ix);
    fprintf(fp, "<tr%s><td>%s <small>(%s)</small></td><td>%g</td>",
            g && g->warning ? " class=\"gov\"" : "", basis_label(ix), threshold_index_name(ix),
            limit);
    threshold_cell(fp, g);
    fputs("<td>", fp);
    report_put_number(fp, "%.3f", elcentro_value(in->set, w, ix));
    fputs("</td><td>", fp);
    report_put_number(fp, "%.2f", ix == THRESHOLD_UNLOADING ? PAPER_TEXT_UNLOADING
                                  : qp ? PAPER_TEXT_QP : NAN);
    fputs("</td><td>", fp);
    report_put_number(fp, "%.2f", ix == THRESHOLD_UNLOADING ? PAPER_TABLE6_UNLOADING
                                  : qp ? PAPER_TABLE6_QP : NAN);
    fputs("</td></tr>\n", fp);
}

static void section_bases(FILE *fp, const struct report_sure_input *in)
{
    fputs("<h2 id=\"bases\">Threshold bases</h2>\n<p>The threshold depends on how the index is "
          "defined. Per parameter set, the governing (lowest over the records) PGA at which "
          "each definition reaches its limit (all limits in <a href=\"thresholds.csv\">"
          "thresholds.csv</a>, column <code>index</code>), whether the run at that first level "
          "struck the secondary lateral bump stop, and our State C maximum for El Centro at "
          "0.1 g beside the paper's two values for it: the text (Figs. 24-31: Q/P 0.16, "
          "\xce\x94P/P 0.33) and Table 6 (Q/P 0.33, \xce\x94P/P 0.85). Table 6's Q/P 0.33 is "
          "the tread's sliding limit (\xce\xbc + tan \xce\xb3) / (1 \xe2\x88\x92 \xce\xbc tan "
          "\xce\xb3) = 0.325 for \xce\xbc = 0.3 on the crown (tan \xce\xb3 = 0.023): a wheel "
          "that slides laterally; the Q/P-type bases are compared with both. H/P is "
          "|Q<sub>0</sub> \xe2\x88\x92 Q<sub>1</sub>| / P\xcc\x84 per wheelset (zero at rest, "
          "where Q/P is tan \xce\xb3). The 2 m running mean needs a running train: it has no "
          "data at rest. The highlighted row is the headline basis "
          "(<code>--basis</code>).</p>\n", fp);
    const struct threshold_table *t = in->thr;
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *w = &t->rows[i];
        if (!w->warning)
            continue;
        fputs("<p><b>", fp);
        report_put_threshold_set(fp, w);
        fputs("</b></p>\n<table><tr><th>basis</th><th>limit</th><th>PGA (gal)</th>"
              "<th>governed by</th><th>stop-governed</th><th>ours: El Centro, the level "
              "nearest 0.1 g</th>"
              "<th>paper text</th><th>paper Table 6</th></tr>\n", fp);
        for (int ix = 0; ix < THRESHOLD_NINDEX; ix++) {
            size_t nl;
            const double *limits = threshold_limits_of(in->lim, (enum threshold_index)ix, &nl);
            if (threshold_is_qp_basis((enum threshold_index)ix)) {
                bases_row(fp, in, w, (enum threshold_index)ix, THRESHOLD_WARNING_QP);
                continue;
            }
            for (size_t k = 0; k < nl; k++)
                bases_row(fp, in, w, (enum threshold_index)ix, limits[k]);
        }
        fputs("</table>\n", fp);
    }
}

/* ---- how sure ---------------------------------------------------------------------------- */

/* One end of a band: an IM's end at 0 or infinity lies beyond the levels run (resamples
 * in which all or none of the motions reach, fragility_table.h). */
static void band_end(FILE *fp, const char *fmt, double v, int is_im)
{
    if (is_im && v == 0)
        fputs("below the levels run", fp);
    else if (isinf(v))
        fputs(is_im ? "above the levels run" : "unbounded", fp);
    else
        report_put_number(fp, fmt, v);
}

static void band_cell(FILE *fp, const char *fmt, double v, double lo, double hi, int is_im)
{
    fputs("<td>", fp);
    report_put_number(fp, fmt, v);
    if (!isnan(lo) && !isnan(hi)) {
        fputs(" <small>[", fp);
        band_end(fp, fmt, lo, is_im);
        fputs(", ", fp);
        band_end(fp, fmt, hi, is_im);
        fputs("]</small>", fp);
    }
    fputs("</td>", fp);
}

static void fit_row(FILE *fp, const struct fragility_row *r, const char *first_cell)
{
    static const char *const unit[FRAGILITY_NIM] = {"gal", "cm/s", "cm"};
    static const char *const status[] = {"fitted", "separated", "no fit"};
    fprintf(fp, "<tr><td>%s</td><td>%zu of %zu</td><td>%zu</td><td>%s</td>", first_cell,
            r->reached, r->motions, r->stripes, status[r->fit.status]);
    char fmt[16];
    snprintf(fmt, sizeof fmt, "%%.%df %s", r->im == FRAGILITY_PGA ? 1 : 2, unit[r->im]);
    band_cell(fp, fmt, r->fit.theta, r->theta_lo, r->theta_hi, 1);
    band_cell(fp, "%.3f", r->fit.beta, r->beta_lo, r->beta_hi, 0);
    band_cell(fp, fmt, r->im_at_p, r->im_at_p_lo, r->im_at_p_hi, 1);
    fputs(r->min_at_lowest ? "<td>\xe2\x89\xa4 " : "<td>", fp);   /* at most: over at its lowest level */
    report_put_number(fp, fmt, r->min_over_motions);
    fprintf(fp, "</td><td>%s</td></tr>\n",
            r->boot_total ? "bootstrap" : r->im == FRAGILITY_PGA || r->fit.status != FRAGILITY_OK ? "none" : "asymptotic");
}

static void fits_table(FILE *fp, const struct fragility_table *f, size_t first, size_t last,
                       enum threshold_index basis)
{
    fprintf(fp, "<table><tr><th>limit, IM</th><th>motions reaching</th><th>stripes</th>"
                "<th>fit</th><th>median &theta; [95 %%]</th><th>&beta; [95 %%]</th>"
                "<th>IM at %g %% [95 %%]</th><th>minimum over the motions</th><th>band</th>"
                "</tr>\n", 100 * f->opt.probability);
    for (size_t i = first; i < last; i++) {
        const struct fragility_row *r = &f->rows[i];
        int headline = r->index == basis && fabs(r->limit - THRESHOLD_WARNING_QP) < 1e-12;
        if (!headline && r->im != FRAGILITY_PGA)
            continue;
        char cell[128];
        snprintf(cell, sizeof cell, "%s %s %g, %s", headline ? "<b>" : "",
                 threshold_index_name(r->index), r->limit, fragility_im_name[r->im]);
        if (headline)
            strncat(cell, "</b>", sizeof cell - strlen(cell) - 1);
        fit_row(fp, r, cell);
    }
    fputs("</table>\n", fp);
}

static void crossings_table(FILE *fp, const struct threshold_table *t,
                            const struct fragility_row *a, enum threshold_index basis)
{
    fputs("<table><tr><th>motion</th><th>first crossing of 0.20 (gal)</th><th>between levels "
          "(gal)</th><th>levels run</th><th>stop-governed</th></tr>\n", fp);
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *r = &t->rows[i];
        if (r->governing || r->index != basis || fabs(r->limit - THRESHOLD_WARNING_QP) > 1e-12 ||
            strcmp(r->model, a->model) || strcmp(r->params, a->params) ||
            strcmp(opt(r->options), opt(a->options)) || r->speed_kmh != a->speed_kmh)
            continue;
        fputs("<tr><td>", fp);
        report_put_record(fp, r->record);
        fputs("</td><td>", fp);
        crossing_pga(fp, &r->c);
        fputs("</td><td>", fp);
        report_put_number(fp, "%.1f", r->c.lower_gal);
        fputs(" \xe2\x80\x93 ", fp);
        report_put_number(fp, "%.1f", r->c.upper_gal);
        double si = r->c.stop_impacts;
        fprintf(fp, "</td><td>%zu</td><td>%s</td></tr>\n", r->c.levels,
                threshold_unreached(r->c.status) ? "\xe2\x80\x94"
                : isnan(si) ? "not known" : si > 0 ? "<b>yes</b>" : "no");
    }
    fputs("</table>\n", fp);
}

/* A PGA outside the stripes run (r->stripe, ascending) is read off the fitted curve
 * beyond its data: say so beside it. */
static void beyond_levels(FILE *fp, const struct fragility_row *r, double pga_gal)
{
    if (!r->stripe || r->stripes == 0 || isnan(pga_gal))
        return;
    double lo = r->stripe[0].pga_gal, hi = r->stripe[r->stripes - 1].pga_gal;
    if (pga_gal < lo)
        fprintf(fp, " (below the lowest level run, %.1f gal: extrapolated)", lo);
    else if (pga_gal > hi)
        fprintf(fp, " (above the highest level run, %.1f gal: extrapolated)", hi);
}

static void group_sentence(FILE *fp, const struct fragility_row *r, double p)
{
    fputs("<p class=\"verdict\">", fp);
    const char *s = r->motions == 1 ? "" : "s";
    if (r->fit.status != FRAGILITY_OK && isnan(r->min_over_motions)) {
        fprintf(fp, "No fragility could be fitted (%zu motion%s, none reaching %s %g at the levels "
                    "run): no threshold.</p>\n", r->motions, s, threshold_index_name(r->index), r->limit);
        return;
    }
    if (r->fit.status != FRAGILITY_OK) {
        fprintf(fp, "No fragility could be fitted (%zu motion%s, %zu reaching): the threshold is "
                    "the minimum over the motions alone, %s%.1f gal.</p>\n", r->motions, s, r->reached,
                r->min_at_lowest ? "at most " : "", r->min_over_motions);
        return;
    }
    fprintf(fp, "Read as a fragility, the PGA at which %g %% of motions reach %s %g is "
                "<b>%.1f gal</b>", 100 * p, threshold_index_name(r->index), r->limit, r->im_at_p);
    beyond_levels(fp, r, r->im_at_p);
    if (!isnan(r->im_at_p_lo)) {
        fputs(" (95 % band from ", fp);
        band_end(fp, "%.1f gal", r->im_at_p_lo, 1);
        fputs(" to ", fp);
        band_end(fp, "%.1f gal", r->im_at_p_hi, 1);
        fprintf(fp, ", over %d resamples of the motions", r->boot_total);
        int none = r->boot_kind[FRAGILITY_NONE], all = r->boot_kind[FRAGILITY_ALL];
        if (none)
            fprintf(fp, ", %d of them with no motion reaching at the levels run", none);
        if (all)
            fprintf(fp, none ? " and %d with every motion reaching at the lowest level"
                             : ", %d of them with every motion reaching at the lowest level", all);
        fputc(')', fp);
    }
    fprintf(fp, "; the minimum over the %zu motions is %s%.1f gal; the median is %.1f gal",
            r->motions, r->min_at_lowest ? "at most " : "", r->min_over_motions, r->fit.theta);
    beyond_levels(fp, r, r->fit.theta);
    fprintf(fp, ", &beta; = %.2f.</p>\n", r->fit.beta);
    if (r->motions < 20) {
        fprintf(fp, "<p class=\"note\">%zu motions: fewer than the 20 a fragility fit wants; the "
                    "band is wide and a single motion moves it, and each limit is fitted on its "
                    "own, so the fits of two limits may cross (a higher limit reached at a lower "
                    "PGA). ", r->motions);
        report_put_shipped(fp, "fragility");
        fputs(" runs the paper's records, the alternates and stochastic motions of two site "
              "classes.</p>\n", fp);
    }
}

static void section_sure(FILE *fp, const struct report_sure_input *in)
{
    const struct fragility_table *f = in->frag;
    enum threshold_index basis = in->lim->ix[0];
    fputs("<h2 id=\"how-sure\">How sure is this threshold</h2>\n<p>The warning threshold above "
          "is a minimum over a handful of records. Multiple-stripe analysis reads the same runs "
          "as a fragility function: at each PGA level (a stripe) the fraction of motions whose "
          "first crossing lies at or below it, fitted by maximum likelihood to the binomial "
          "counts with a lognormal P = &Phi;(ln(PGA/&theta;)/&beta;) (Baker 2015, Earthquake "
          "Spectra 31(1)); in PGV and Housner SI each motion is one trial at each level. ", fp);
    fputs(f->opt.bootstrap > 0 ? "The band is a seeded bootstrap over the motions, each resample "
                                 "at what its stripes say (above the levels run where none of its "
                                 "motions reach). "
                               : "No bootstrap was asked for (--bootstrap 0): PGA has no band, and "
                                 "PGV and SI the asymptotic one, which counts each motion's levels "
                                 "as independent trials and is too narrow. ", fp);
    fputs("A fit is <i>separated</i> when every level at which a motion has reached the limit "
          "lies at or above every level at which one has not (above: complete separation; one "
          "level with both: quasi-complete, e.g. 0 of 3, 2 of 3, 3 of 3): the likelihood has no "
          "maximum, so &theta; is put at the switch and &beta; at 0, a step, not a measured "
          "dispersion. ", fp);
    fputs("All rows in <a href=\"fragility.csv\">fragility.csv</a>.</p>\n", fp);
    if (f->count == 0) {
        fputs("<p class=\"note\">No State A or C results with a PGA: no fragility.</p>\n", fp);
        return;
    }
    if (in->fig->drawn) {
        fprintf(fp, "<figure id=\"fragility\">\n<img class=\"plot\" src=\"%s\" width=\"%d\" "
                    "height=\"%d\" alt=\"", FRAGILITY_FIGURE_FILE, FRAGILITY_FIGURE_WIDTH_PX,
                FRAGILITY_FIGURE_HEIGHT_PX);
        report_put_html(fp, FRAGILITY_FIGURE_TITLE);
        fputs("\">\n<figcaption>", fp);
        report_put_html(fp, FRAGILITY_FIGURE_TITLE);
        fputs(". Points: the stripe fractions; lines: the fitted lognormals.</figcaption>\n"
              "</figure>\n", fp);
    } else {
        fputs("<p class=\"note\">Figure not drawn: ", fp);
        report_put_html(fp, in->fig->note);
        fputs("</p>\n", fp);
    }
    size_t first = 0;
    for (size_t i = 1; i <= f->count; i++) {
        const struct fragility_row *a = &f->rows[first];
        if (i < f->count && !strcmp(a->model, f->rows[i].model) &&
            !strcmp(a->params, f->rows[i].params) && !strcmp(a->state, f->rows[i].state) &&
            !strcmp(opt(a->options), opt(f->rows[i].options)) &&
            a->speed_kmh == f->rows[i].speed_kmh)
            continue;
        fputs("<h3>", fp);
        report_put_set_name(fp, a->model, a->params, a->options);
        fputs(", State ", fp);
        report_put_html(fp, a->state);
        fprintf(fp, ", %g km/h</h3>\n", a->speed_kmh);
        for (size_t k = first; k < i; k++)
            if (f->rows[k].im == FRAGILITY_PGA && f->rows[k].index == basis &&
                fabs(f->rows[k].limit - THRESHOLD_WARNING_QP) < 1e-12)
                group_sentence(fp, &f->rows[k], f->opt.probability);
        fits_table(fp, f, first, i, basis);
        if (!strcmp(a->state, "C"))
            crossings_table(fp, in->thr, a, basis);
        first = i;
    }
}

void report_sure_write(FILE *fp, const struct report_sure_input *in)
{
    section_bases(fp, in);
    section_sure(fp, in);
}
