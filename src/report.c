/* report.c — report.html (report.h). Sections: warning threshold beside the published
 * ones, records, thresholds per record, figures, superposition, notes. */
#include "report.h"

#include <math.h>
#include <string.h>

const struct report_published report_published[] = {
    {"the paper (2D model, State C, Q/P 0.20; El Centro governing)", "Q/P 0.20 reached at 0.05 g", 50},
    {"Shinkansen (Japan)", "in use", 40},
    {"France, Mediterranean line", "in use", 65},
    {"Beijing\xe2\x80\x93Shanghai high-speed railway", "proposal", 45},
};
const int report_published_count = (int)(sizeof report_published / sizeof report_published[0]);

static void html(FILE *fp, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", fp); break;
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '"': fputs("&quot;", fp); break;
        case '\'': fputs("&#39;", fp); break;
        default: fputc(*s, fp);
        }
    }
}

/* A number, or an em dash when undefined. */
static void num(FILE *fp, const char *fmt, double v)
{
    if (isnan(v))
        fputs("\xe2\x80\x94", fp);
    else
        fprintf(fp, fmt, v);
}

static const char *index_label(enum threshold_index ix)
{
    return ix == THRESHOLD_QP ? "Q/P" : "\xce\x94P/P";
}

static const char style[] =
    "body{font-family:sans-serif;max-width:1000px;margin:1em auto;padding:0 1em;color:#222}\n"
    "h1{font-size:1.5em}h2{font-size:1.2em;margin-top:1.6em;border-bottom:1px solid #bbb}\n"
    "table{border-collapse:collapse;margin:0.6em 0;font-size:0.9em}\n"
    "th,td{border:1px solid #bbb;padding:2px 6px;text-align:right;vertical-align:top}\n"
    "th:first-child,td:first-child{text-align:left}table.text td,table.text th{text-align:left}\n"
    "tr.gov td{font-weight:bold;background:#f3f3f3}td.warn{background:#fde2e2}\n"
    "p.verdict{font-size:1.15em;background:#fde2e2;padding:0.5em}\n"
    "p.note{background:#f6f6e8;padding:0.4em}\n"
    "img.plot{display:block;border:2px solid " REPORT_FRAME_RGB ";margin:0.5em 0}\n"
    "figure{margin:1em 0}figcaption{font-size:0.9em}a{color:#1a4f8b}small{color:#555}\n";

/* ---- the warning threshold and the published ones ------------------------------------ */

void report_put_set_name(FILE *fp, const char *model, const char *params, const char *options)
{
    fputs("model ", fp);
    html(fp, model);
    fputs(", parameters ", fp);
    html(fp, params[0] ? params : "(the model's default)");
    if (options && options[0]) {
        fputs(", ", fp);
        html(fp, options);
    }
}

void report_put_state_c(FILE *fp, const char *model, double speed_kmh)
{
    if (speed_kmh > 0)
        fprintf(fp, "State C at %g km/h", speed_kmh);
    else
        fputs(strcmp(model, "3d") ? "State C" : "State C at rest", fp);
}

void report_put_threshold_set(FILE *fp, const struct threshold_row *r)
{
    report_put_set_name(fp, r->model, r->params, r->options);
    if (r->speed_kmh > 0 || !strcmp(r->model, "3d")) {
        fputs(", ", fp);
        report_put_state_c(fp, r->model, r->speed_kmh);
    }
}

static void record_label(FILE *fp, const char *key)
{
    struct reduce_record_info info;
    reduce_record_info(key, &info);
    html(fp, info.label);
    if (info.paper_slot[0]) {
        fputs(" (", fp);
        html(fp, info.paper_slot);
        fputc(')', fp);
    }
}

/* An interpolated crossing's bracket: the levels run below and above it. */
static void bracket(FILE *fp, const struct threshold_crossing *c)
{
    if (c->status == THRESHOLD_REACHED && isfinite(c->lower_gal) && isfinite(c->upper_gal))
        fprintf(fp, " <small class=\"bracket\">(%.1f&ndash;%.1f)</small>", c->lower_gal,
                c->upper_gal);
}

/* "; El Centro 1940 governs as a substitute for the paper's ...": a governing record
 * that is not the paper's own says so where the threshold is given. */
static void substitute_note(FILE *fp, const char *record)
{
    struct reduce_record_info info;
    reduce_record_info(record, &info);
    if (strcmp(info.match, "substitute") && strcmp(info.match, "other-component"))
        return;
    fputs(" <b class=\"subst\">The governing record is ", fp);
    fputs(!strcmp(info.match, "substitute") ? "a substitute for" : "another component of", fp);
    fputs(" the paper's", fp);
    if (info.paper_slot[0]) {
        fputc(' ', fp);
        html(fp, info.paper_slot);
    }
    fputs(" record, not the record itself.</b>", fp);
}

static void warning_sentence(FILE *fp, const struct threshold_row *g, int several)
{
    fputs("<p class=\"verdict\">", fp);
    if (several) {
        report_put_threshold_set(fp, g);
        fputs(": ", fp);
    }
    fputs("<b>Warning threshold</b> (", fp);
    report_put_state_c(fp, g->model, g->speed_kmh);
    fputs(", max Q/P reaching 0.20): ", fp);
    switch (g->c.status) {
    case THRESHOLD_REACHED:
    case THRESHOLD_AT_LOWEST:
        fprintf(fp, "<b>%s%.1f gal</b> = %.4f g", g->c.status == THRESHOLD_AT_LOWEST ? "at most " : "",
                g->c.pga_gal, g->c.pga_g);
        if (g->c.status == THRESHOLD_REACHED && isfinite(g->c.lower_gal) && isfinite(g->c.upper_gal))
            fprintf(fp, " (interpolated between the levels %.1f and %.1f gal)", g->c.lower_gal,
                    g->c.upper_gal);
        fputs(", governed by ", fp);
        record_label(fp, g->record);
        fputc('.', fp);
        substitute_note(fp, g->record);
        fputs(" In PGV: ", fp);
        num(fp, "%.2f cm/s", g->c.pgv_cm_s);
        fputs("; in Housner SI: ", fp);
        num(fp, "%.2f cm", g->c.si_cm);
        fputc('.', fp);
        if (g->c.status == THRESHOLD_AT_LOWEST)
            fputs(" The lowest level run already reaches the limit: run lower levels.", fp);
        break;
    case THRESHOLD_NOT_REACHED:
        fprintf(fp, "not reached by any record up to %.1f gal.", g->c.max_level_gal);
        break;
    case THRESHOLD_INCOMPLETE:
        /* the note says which: a record without any result, or levels above the top */
        fprintf(fp, "not known: no record with results reaches it up to %.1f gal, and some "
                "levels failed or are not done (<code>railquake status</code>).",
                g->c.max_level_gal);
        break;
    case THRESHOLD_NO_DATA:
        fputs("no State C result with a value of max Q/P.", fp);
        break;
    }
    if (g->note[0]) {
        fputs(" <small>", fp);
        html(fp, g->note);
        fputs("</small>", fp);
    }
    fputs("</p>\n", fp);
}

/* The paper's governing record (El Centro 1940, 50 gal) as this campaign sees it. */
static void paper_record_sentence(FILE *fp, const struct threshold_table *t)
{
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *r = &t->rows[i];
        if (r->governing || r->index != THRESHOLD_QP ||
            fabs(r->limit - THRESHOLD_WARNING_QP) > 1e-12)
            continue;
        struct reduce_record_info info;
        reduce_record_info(r->record, &info);
        if (!strstr(info.paper_slot, "El Centro"))
            continue;
        fputs("<p>In the paper El Centro 1940 governs, at 50 gal. Here its record ", fp);
        html(fp, info.label);
        fprintf(fp, " (match: %s", info.match[0] ? info.match : "not given");
        if (r->params[0]) {
            fputs(", parameters ", fp);
            html(fp, r->params);
        }
        fputs(") ", fp);
        if (r->c.status == THRESHOLD_REACHED || r->c.status == THRESHOLD_AT_LOWEST)
            fprintf(fp, "reaches Q/P 0.20 at %s%.1f gal.</p>\n",
                    r->c.status == THRESHOLD_AT_LOWEST ? "at most " : "", r->c.pga_gal);
        else
            fprintf(fp, "does not reach Q/P 0.20 up to %.1f gal.</p>\n", r->c.max_level_gal);
    }
}

static void section_threshold(FILE *fp, const struct report_input *in)
{
    const struct threshold_table *t = in->thr;
    int nwarn = 0;
    for (size_t i = 0; i < t->count; i++)
        nwarn += t->rows[i].warning;
    fputs("<h2 id=\"threshold\">Warning threshold</h2>\n", fp);
    if (nwarn == 0) {
        fputs("<p class=\"note\">No State C results: no threshold can be given. The threshold "
              "comes from State C (the stationary train under the earthquake): give the campaign "
              "<code>states = C</code> (the default) and a PGA ladder, then <code>railquake plan "
              "jobs/NAME.campaign</code>, <code>railquake run NAME</code> and <code>railquake "
              "reduce NAME</code>; ", fp);
        report_put_shipped(fp, "paper");
        fputs(" does it for the paper's records.</p>\n", fp);
    }
    for (size_t i = 0; i < t->count; i++)
        if (t->rows[i].warning)
            warning_sentence(fp, &t->rows[i], nwarn > 1);
    fputs("<table><tr><th>threshold</th><th>basis</th><th>PGA (gal)</th><th>PGA (g)</th>"
          "<th>this campaign minus it (gal", fp);
    fputs(nwarn > 1 ? "; each set, in the order above)</th></tr>\n" : ")</th></tr>\n", fp);
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *g = &t->rows[i];
        if (!g->warning)
            continue;
        fputs("<tr class=\"gov\"><td>this campaign", fp);
        if (nwarn > 1) {
            fputs(" <small>", fp);
            report_put_threshold_set(fp, g);
            fputs("</small>", fp);
        }
        fputs("</td><td>", fp);
        fputs(g->c.status == THRESHOLD_REACHED   ? "Q/P 0.20, interpolated"
              : g->c.status == THRESHOLD_AT_LOWEST ? "Q/P 0.20, at the lowest level"
                                                   : threshold_status_name(g->c.status), fp);
        fputs("</td><td>", fp);
        num(fp, "%.1f", g->c.pga_gal);
        fputs("</td><td>", fp);
        num(fp, "%.4f", g->c.pga_g);
        fputs("</td><td></td></tr>\n", fp);
    }
    int synthetic = reduce_all_synthetic(in->set);
    for (int k = 0; !synthetic && k < report_published_count; k++) {
        const struct report_published *p = &report_published[k];
        fputs("<tr><td>", fp);
        html(fp, p->who);
        fputs("</td><td>", fp);
        html(fp, p->basis);
        fprintf(fp, "</td><td>%.0f</td><td>%.4f</td><td>", p->pga_gal, p->pga_gal / REDUCE_GAL_PER_G);
        /* each set's difference, in the order of the rows above (one set: just it) */
        int put = 0;
        for (size_t i = 0; i < t->count; i++) {
            const struct threshold_row *g = &t->rows[i];
            if (!g->warning)
                continue;
            fputs(put++ ? " / " : "", fp);
            if (g->c.status == THRESHOLD_REACHED)
                fprintf(fp, "%+.1f", g->c.pga_gal - p->pga_gal);
            else if (nwarn > 1)
                fputs("\xe2\x80\x94", fp);
        }
        fputs("</td></tr>\n", fp);
    }
    fputs("</table>\n", fp);
    if (synthetic) {
        fputs("<p class=\"note\">Every motion of this campaign is synthetic (the embedded sine "
              "and stochastic motions): the threshold is the model's response to them, not one "
              "a line could use, so it is not set beside the paper's 50 gal or the thresholds "
              "in use. ", fp);
        report_put_shipped(fp, "paper");
        fputs(" runs the paper's six recorded earthquakes.</p>\n", fp);
    } else {
        paper_record_sentence(fp, t);
    }
}

/* ---- records -------------------------------------------------------------------------- */

/* The window run of record key (peaks.h's motion_s, window) over its rows: "8.0 s (set
 * by duration_s)", or "varies" when its jobs ran different windows; returns 1 when a
 * job's duration_s ran another window than the cut cut_s of the record's manifest. */
static int window_cell(FILE *fp, const struct reduce_set *s, const char *key, double cut_s)
{
    const struct peaks *first = NULL;
    int varies = 0, by_job = 0;
    for (size_t i = 0; i < s->count; i++) {
        const struct peaks *p = &s->rows[i].p;
        if (strcmp(p->record, key) || isnan(p->motion_s))
            continue;
        if (!first)
            first = p;
        varies |= fabs(p->motion_s - first->motion_s) > 1e-9 || strcmp(p->window, first->window);
        by_job |= !isnan(cut_s) && !strncmp(p->window, "duration_s", 10) &&
                  fabs(p->motion_s - cut_s) > 1e-9;
    }
    if (!first)
        fputs("no result (failed or not done)", fp);
    else if (varies)
        fputs("varies by job (peaks.csv: motion_s, window)", fp);
    else {
        fprintf(fp, "%.1f s (", first->motion_s);
        html(fp, !strcmp(first->window, "manifest")     ? "cut by its manifest"
                 : !strcmp(first->window, "record")     ? "the whole record"
                 : !strcmp(first->window, "duration_s") ? "set by duration_s"
                                                        : "set by duration_s from the start_s of its manifest");
        fputc(')', fp);
    }
    return by_job;
}

/* Record key of entry i of the results followed by the jobs without one. */
static const char *record_key_at(const struct reduce_set *s, size_t i)
{
    return i < s->count ? s->rows[i].p.record : s->missing[i - s->count].p.record;
}

static void section_records(FILE *fp, const struct report_input *in)
{
    const struct reduce_set *s = in->set;
    fputs("<h2 id=\"records\">Records</h2>\n<table class=\"text\"><tr><th>record key</th><th>name</th>"
          "<th>earthquake</th><th>station</th><th>component</th><th>paper slot</th>"
          "<th>paper PGA (gal)</th><th>match</th><th>window run</th></tr>\n", fp);
    char subs[1024] = "";
    size_t nsubs = 0, nrec = 0, cut_by_job = 0;
    /* the records of the results, then those of jobs without one (failed, not done) */
    for (size_t i = 0; i < s->count + s->n_missing; i++) {
        const char *key = record_key_at(s, i);
        if (!key[0] || (i > 0 && !strcmp(key, record_key_at(s, i - 1))))
            continue;
        int seen = 0; /* rows are sorted by record, but be safe with unsorted sets */
        for (size_t k = 0; k < i && !seen; k++)
            seen = !strcmp(record_key_at(s, k), key);
        if (seen)
            continue;
        struct reduce_record_info info;
        reduce_record_info(key, &info);
        nrec++;
        fputs("<tr><td>", fp);
        html(fp, key);
        fputs("</td><td>", fp);
        html(fp, info.label);
        const char *cells[] = {info.earthquake, info.station, info.component, info.paper_slot};
        for (int c = 0; c < 4; c++) {
            fputs("</td><td>", fp);
            html(fp, cells[c]);
        }
        fputs("</td><td>", fp);
        if (!isnan(info.paper_pga_gal))
            fprintf(fp, "%.1f", info.paper_pga_gal);
        fputs("</td><td>", fp);
        html(fp, info.manifest ? (info.match[0] ? info.match : "(not given)") : "no manifest");
        fputs("</td><td>", fp);
        cut_by_job += window_cell(fp, s, key, info.cut_s);
        fputs("</td></tr>\n", fp);
        if (!strcmp(info.match, "substitute") || !strcmp(info.match, "other-component")) {
            size_t used = strlen(subs);
            snprintf(subs + used, sizeof subs - used, "%s%s%s", nsubs ? ", " : "", info.label,
                     !strcmp(info.match, "other-component") ? " (another component)" : "");
            nsubs++;
        }
    }
    fputs("</table>\n", fp);
    if (nrec == 0)
        return;
    fputs("<p>", fp);
    if (nsubs) {
        fprintf(fp, "<b>%zu substitute%s</b>, not the paper's record: ", nsubs, nsubs > 1 ? "s" : "");
        html(fp, subs);
        fputs(". Their thresholds are this program's, for another motion; compare them with "
              "the paper's with care.", fp);
    } else {
        fputs("No record is marked as a substitute (match = substitute or other-component) "
              "in its manifest.", fp);
    }
    fputs(" Match: <i>exact</i> the paper's record, <i>close</i> probably it (small PGA "
          "difference), <i>substitute</i> another record in the paper's slot, "
          "<i>other-component</i> the paper's event and station, another component.", fp);
    if (cut_by_job)
        fprintf(fp, " <b>%zu record%s run over the campaign's own window</b> (duration_s), not "
                    "the cut of its manifest (for the paper's records, the paper's 30 s): the "
                    "thresholds are for that window.", cut_by_job, cut_by_job == 1 ? "" : "s");
    fputs("</p>\n", fp);
}

/* ---- thresholds per record ------------------------------------------------------------ */

static void threshold_cell(FILE *fp, const struct threshold_row *r)
{
    fprintf(fp, "<td%s>", r->warning ? " class=\"warn\"" : "");
    switch (r->c.status) {
    case THRESHOLD_REACHED:
        fprintf(fp, "%.1f", r->c.pga_gal);
        bracket(fp, &r->c);
        break;
    case THRESHOLD_AT_LOWEST: fprintf(fp, "&le; %.1f", r->c.pga_gal); break;
    case THRESHOLD_NOT_REACHED:
        fprintf(fp, "not reached<br><small>&gt; %.1f</small>", r->c.max_level_gal);
        break;
    case THRESHOLD_INCOMPLETE:
        if (r->c.levels == 0)   /* a record without any result (threshold.c) */
            fprintf(fp, "incomplete<br><small>no result: %zu level%s failed or not done</small>",
                    r->c.missing_above, r->c.missing_above == 1 ? "" : "s");
        else
            fprintf(fp, "incomplete<br><small>&gt; %.1f; %zu level%s above failed or not done</small>",
                    r->c.max_level_gal, r->c.missing_above, r->c.missing_above == 1 ? "" : "s");
        break;
    case THRESHOLD_NO_DATA: fputs("\xe2\x80\x94", fp); break;
    }
    if (r->governing && r->record[0]) {
        fputs("<br><small>", fp);
        struct reduce_record_info info;
        reduce_record_info(r->record, &info);
        html(fp, info.label);
        fputs("</small>", fp);
    }
    fputs("</td>", fp);
}

/* One table per parameter set: a row per record, a column per (index, limit). */
static void threshold_group(FILE *fp, const struct threshold_table *t, size_t first, size_t last,
                            int several)
{
    if (several) {
        fputs("<p><b>", fp);
        report_put_threshold_set(fp, &t->rows[first]);
        fputs("</b></p>\n", fp);
    }
    fputs("<table><tr><th>record</th>", fp);
    for (size_t i = first; i < last && !strcmp(t->rows[i].record, t->rows[first].record) &&
                           !t->rows[i].governing; i++)
        fprintf(fp, "<th>%s &ge; %.2f</th>", index_label(t->rows[i].index), t->rows[i].limit);
    fputs("<th>levels</th></tr>\n", fp);
    for (size_t i = first; i < last; i++) {
        const struct threshold_row *r = &t->rows[i];
        int new_row = i == first || r->governing != t->rows[i - 1].governing ||
                      (!r->governing && strcmp(r->record, t->rows[i - 1].record));
        if (new_row) {
            if (i != first)
                fprintf(fp, "<td>%zu</td></tr>\n", t->rows[i - 1].c.levels);
            fputs(r->governing ? "<tr class=\"gov\"><td>governing (minimum)</td>" : "<tr><td>", fp);
            if (!r->governing) {
                record_label(fp, r->record);
                fputs("</td>", fp);
            }
        }
        threshold_cell(fp, r);
    }
    fputs("<td></td></tr>\n</table>\n", fp);
    /* the warning limit in the other intensity measures */
    fputs("<table><tr><th>Q/P &ge; 0.20 in</th><th>PGA (gal)</th><th>PGA (g)</th>"
          "<th>PGV (cm/s)</th><th>Housner SI (cm)</th></tr>\n", fp);
    for (size_t i = first; i < last; i++) {
        const struct threshold_row *r = &t->rows[i];
        if (r->index != THRESHOLD_QP || fabs(r->limit - THRESHOLD_WARNING_QP) > 1e-12)
            continue;
        fputs(r->governing ? "<tr class=\"gov\"><td>governing (minimum of each)" : "<tr><td>", fp);
        if (!r->governing)
            record_label(fp, r->record);
        fputs("</td><td>", fp);
        if (threshold_unreached(r->c.status))
            report_put_unreached(fp, &r->c);
        else
            num(fp, r->c.status == THRESHOLD_AT_LOWEST ? "&le; %.1f" : "%.1f", r->c.pga_gal);
        fputs("</td><td>", fp);
        num(fp, "%.4f", r->c.pga_g);
        fputs("</td><td>", fp);
        num(fp, "%.2f", r->c.pgv_cm_s);
        fputs("</td><td>", fp);
        num(fp, "%.2f", r->c.si_cm);
        fputs("</td></tr>\n", fp);
    }
    fputs("</table>\n", fp);
}

static void section_thresholds(FILE *fp, const struct report_input *in)
{
    const struct threshold_table *t = in->thr;
    fputs("<h2 id=\"per-record\">Thresholds per record (State C)</h2>\n", fp);
    if (t->count == 0) {
        fputs("<p class=\"note\">No State C results: run State C jobs (<code>states = C</code> "
              "in the campaign; ", fp);
        report_put_shipped(fp, "paper");
        fputs(" for the paper's records).</p>\n", fp);
        return;
    }
    int several = 0;
    for (size_t i = 1; i < t->count; i++)
        several |= !threshold_same_set(&t->rows[0], &t->rows[i]);
    fputs("<p>PGA in gal at which the index first reaches the limit, interpolated linearly "
          "between the two levels around the crossing; &le;: the lowest level run already "
          "reaches it; not reached: up to the highest level run. All values in "
          "<a href=\"thresholds.csv\">thresholds.csv</a>.</p>\n", fp);
    size_t first = 0;
    for (size_t i = 1; i <= t->count; i++)
        if (i == t->count || !threshold_same_set(&t->rows[first], &t->rows[i])) {
            threshold_group(fp, t, first, i, several);
            first = i;
        }
}

/* ---- figures -------------------------------------------------------------------------- */

void report_put_figure(FILE *fp, const struct figure_set *f, enum figure_id id, const char *anchor,
                       const char *caption)
{
    fprintf(fp, "<figure id=\"%s\">\n", anchor);
    if (f->drawn[id]) {
        fprintf(fp, "<img class=\"plot\" src=\"%s\" width=\"%d\" height=\"%d\" alt=\"", figure_file[id],
                figure_width_px[id], f->height_px[id]);
        html(fp, figure_title[id]);
        fputs("\">\n", fp);
    } else {
        fputs("<p class=\"note\">Figure not drawn: ", fp);
        html(fp, f->note[id]);
        fputs("</p>\n", fp);
    }
    fputs("<figcaption>", fp);
    html(fp, figure_title[id]);
    fputs(". ", fp);
    fputs(caption, fp);
    fputs("</figcaption>\n</figure>\n", fp);
}

/* The governing job of each parameter set against time. */
static void history_figures(FILE *fp, const struct figure_set *f)
{
    if (f->nhist == 0)
        return;
    fputs("<h3 id=\"histories\">The governing jobs against time</h3>\n<p>For each parameter "
          "set, its governing record at the first level reaching Q/P 0.20, run again with "
          "<code>solve --history</code>: the ground acceleration, and over the wheels the "
          "largest Q/P, &Delta;P/P (from each wheel's static load) and lift.</p>\n", fp);
    for (int k = 0; k < f->nhist; k++) {
        const struct figure_history *h = &f->hist[k];
        fprintf(fp, "<figure id=\"fig-history-%d\">\n", k + 1);
        if (h->drawn) {
            const char *base = strrchr(h->path, '/');
            fputs("<img class=\"plot\" src=\"", fp);
            html(fp, base ? base + 1 : h->path);
            fprintf(fp, "\" width=\"%d\" height=\"%d\" alt=\"", FIGURE_HISTORY_WIDTH_PX,
                    FIGURE_HISTORY_HEIGHT_PX);
            html(fp, h->title);
            fputs("\">\n", fp);
        } else {
            fputs("<p class=\"note\">Figure not drawn: ", fp);
            html(fp, h->note);
            fputs(".</p>\n", fp);
        }
        fputs("<figcaption>", fp);
        html(fp, h->title);
        fputs(". Dashed: Q/P 0.20 and the first &Delta;P/P limit.</figcaption>\n</figure>\n", fp);
    }
}

static void section_figures(FILE *fp, const struct report_input *in)
{
    fputs("<h2 id=\"figures\">Derailment indices against PGA (State C)</h2>\n", fp);
    report_put_figure(fp, in->fig, FIGURE_QP, "fig-qp",
           "Dashed lines: the Q/P limits; red: 0.20, the State C limit (half the 0.4 margin "
           "between the design limit 0.8 and the UIC limit 1.2); crosses: where each record "
           "first reaches it. Static Q/P on a coned tread is not zero (tangent of the contact "
           "angle): the curves show the total.");
    report_put_figure(fp, in->fig, FIGURE_UNLOADING, "fig-unloading",
           "Dashed lines: the &Delta;P/P limits. &Delta;P/P = (P&#772; &minus; P) / P&#772;, "
           "P&#772; the static wheel load.");
    history_figures(fp, in->fig);
}

/* ---- superposition (report_superposition.c) --------------------------------------- */

static void section_superposition(FILE *fp, const struct report_input *in)
{
    report_superposition_write(fp, in->sp, in->fig);
}

static void section_notes(FILE *fp)
{
    fputs("<h2 id=\"notes\">Notes</h2>\n<ul>\n"
          "<li>Method (the paper's step 5): each record is scaled to a ladder of PGA levels "
          "and run with the stationary train (State C); the threshold is the first PGA at "
          "which the index reaches the limit. The warning threshold is the minimum over "
          "records for Q/P 0.20.</li>\n"
          "<li>Between two levels the crossing is interpolated linearly; a finer ladder near "
          "the crossing narrows the bracket shown in thresholds.csv (lower_level_gal, "
          "upper_level_gal).</li>\n"
          "<li>PGV and Housner SI thresholds are those of the scaled records at the "
          "crossing; the governing value of each measure is its own minimum over records, "
          "so it may come from another record than the PGA's.</li>\n"
          "<li>On a coned tread the static Q/P is the tangent of the contact angle (about "
          "0.025 for 1:40); all Q/P are totals. B + C counts this static part twice, as the "
          "paper's comparison does.</li>\n"
          "<li>Parameter sets (model, params file) are reduced separately: the test rig and "
          "the CRH design give different thresholds (PAPER.md, two configurations).</li>\n"
          "</ul>\n", fp);
}

void report_put_html(FILE *fp, const char *s) { html(fp, s); }
void report_put_number(FILE *fp, const char *fmt, double v) { num(fp, fmt, v); }

void report_put_unreached(FILE *fp, const struct threshold_crossing *c)
{
    if (c->status == THRESHOLD_INCOMPLETE && c->levels == 0)
        fprintf(fp, "incomplete (no result: %zu level%s failed or not done)", c->missing_above,
                c->missing_above == 1 ? "" : "s");
    else
        fprintf(fp, "%s (&gt; %.1f)", threshold_status_name(c->status), c->max_level_gal);
}
void report_put_record(FILE *fp, const char *key) { record_label(fp, key); }

void report_put_shipped(FILE *fp, const char *name)
{
    fprintf(fp, "<code>make %s</code> (in railquake's source tree; its campaign "
                "<code>jobs/%s.campaign</code> is installed in <code>share/railquake/jobs/</code>)",
            name, name);
}

void report_write_html(FILE *fp, const struct report_input *in)
{
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>", fp);
    html(fp, in->name);
    fputs(" \xe2\x80\x94 earthquake warning thresholds</title>\n<style>\n", fp);
    fputs(style, fp);
    fputs("</style>\n</head>\n<body>\n<h1>Earthquake warning thresholds: ", fp);
    html(fp, in->name);
    fputs("</h1>\n", fp);
    fprintf(fp, "<p>%zu job results from <code>", in->set->count);
    html(fp, in->jobs_dir);
    fputs("</code>. Spreadsheets (RFC 4180 CSV, units in the column names): "
          "<a href=\"peaks.csv\">peaks.csv</a> (one row per job), "
          "<a href=\"thresholds.csv\">thresholds.csv</a>, "
          "<a href=\"superposition.csv\">superposition.csv</a>, "
          "<a href=\"table6.csv\">table6.csv</a>, "
          "<a href=\"fragility.csv\">fragility.csv</a>", fp);
    /* the ones cmd_reduce writes only when there is something to put in them */
    if (in->lc && in->lc->count)
        fputs(", <a href=\"limitcurve.csv\">limitcurve.csv</a>", fp);
    if (in->sens && in->sens->count)
        fputs(", <a href=\"sensitivity.csv\">sensitivity.csv</a>", fp);
    if (in->sens && in->sens->nsteps)
        fputs(", <a href=\"steps.csv\">steps.csv</a>", fp);
    fputs(". A job ID is the letter j and 15 hexadecimal digits, so a spreadsheet keeps it as "
          "text.</p>\n", fp);
    if (in->set->queue_failed || in->set->queue_unfinished)
        fprintf(fp, "<p class=\"note\"><b>Incomplete campaign:</b> %zu jobs failed and %zu are "
                    "not done (<code>railquake status</code> lists them). Their PGA levels are "
                    "missing from the curves, so a crossing may lie between wider levels than "
                    "planned.</p>\n", in->set->queue_failed, in->set->queue_unfinished);
    section_threshold(fp, in);
    section_records(fp, in);
    section_thresholds(fp, in);
    section_figures(fp, in);
    section_superposition(fp, in);
    if (in->sure)
        report_sure_write(fp, in->sure);
    if (in->lc && in->lc_fig)
        limitcurve_report_write_html(fp, in->lc, in->lc_fig);
    if (in->sens && in->sens_fig)
        sensitivity_report_write_html(fp, in->sens, in->sens_fig, in->sens_basis);
    section_notes(fp);
    fputs("</body>\n</html>\n", fp);
}
