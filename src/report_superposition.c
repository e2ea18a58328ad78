/* report_superposition.c — the report's superposition section: State A against B + C
 * per record, PGA, speed and seed, its figure, and the paper's Table 6 beside ours
 * (report.h). */
#include "report.h"

#include <math.h>
#include <string.h>

/* Rows of the A, B, C table in the page; the CSV has them all. */
#define REPORT_MAX_PAIRS 300

/* The paper's Table 6 (0.1 g El Centro): ranges 0 to the value given. */
static const struct {
    char state;
    double speed_kmh, qp, unloading;
} table6[] = {
    {'C', 0, 0.33, 0.85}, {'B', 300, 0.32, 0.29},
    {'A', 100, 0.76, 0.64}, {'A', 200, 0.85, 0.77}, {'A', 300, 0.92, 0.99},
};

static void pair_row(FILE *fp, const struct superposition_pair *p)
{
    fputs("<tr><td>", fp);
    report_put_record(fp, p->a->p.record);
    fprintf(fp, "</td><td>%.1f</td><td>%.0f</td><td>", p->a->p.pga_gal, p->a->p.speed_kmh);
    report_put_html(fp, p->a->seed[0] ? p->a->seed : "\xe2\x80\x94");   /* the irregularity sample of A and B */
    fputs("</td>", fp);
    const double v[] = {
        p->a->p.max_qp, p->b->p.max_qp, p->c->p.max_qp, p->qp_b_plus_c, p->qp_abs_err,
        p->a->p.max_unloading, p->b->p.max_unloading, p->c->p.max_unloading, p->un_b_plus_c,
        p->un_abs_err,
    };
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
        fputs("<td>", fp);
        report_put_number(fp, "%.3f", v[k]);
        fputs("</td>", fp);
        if (k == 4 || k == 9) {
            fputs("<td>", fp);
            report_put_number(fp, "%.1f %%", 100.0 * (k == 4 ? p->qp_rel_err : p->un_rel_err));
            fputs("</td>", fp);
        }
    }
    fputs("<td>", fp);   /* a set that differs by a solver option (track) reads apart */
    report_put_html(fp, p->a->options[0] ? p->a->options : "(defaults)");
    fputs("</td></tr>\n", fp);
}

/* Our Table 6 rows at the level nearest 0.1 g (the paper's), beside the paper's. */
static void table6_ours(FILE *fp, const struct superposition *sp)
{
    fputs("<table><tr><th>record</th><th>PGA (gal)</th><th>state</th><th>speed (km/h)</th>"
          "<th>max Q/P</th><th>max &Delta;P/P</th><th>paper: Q/P</th><th>paper: &Delta;P/P</th>"
          "<th>runs</th><th>least of the runs: Q/P</th><th>&Delta;P/P</th>"
          "<th>options (track, ...)</th></tr>\n", fp);
    const double target = 0.1 * REDUCE_GAL_PER_G;
    for (size_t i = 0; i < sp->nsummary; i++) {
        const struct superposition_summary *e = &sp->summary[i];
        /* nearest level to 0.1 g for this record and parameter set */
        int nearest = 1;
        for (size_t k = 0; k < sp->nsummary && nearest; k++)
            if (reduce_same_curve(sp->summary[k].key, e->key) &&
                fabs(sp->summary[k].pga_gal - target) < fabs(e->pga_gal - target) - 1e-9)
                nearest = 0;
        if (!nearest)
            continue;
        fputs("<tr><td>", fp);
        report_put_record(fp, e->key->p.record);
        fprintf(fp, "</td><td>%.1f</td><td>%c</td><td>%.0f</td><td>", e->pga_gal, e->state,
                e->speed_kmh);
        report_put_number(fp, "%.3f", e->max_qp);
        fputs("</td><td>", fp);
        report_put_number(fp, "%.3f", e->max_unloading);
        fputs("</td>", fp);
        int found = 0;
        for (size_t k = 0; k < sizeof table6 / sizeof table6[0]; k++)
            if (table6[k].state == e->state && table6[k].speed_kmh == e->speed_kmh) {
                fprintf(fp, "<td>0&ndash;%.2f</td><td>0&ndash;%.2f</td>", table6[k].qp,
                        table6[k].unloading);
                found = 1;
            }
        if (!found)
            fputs("<td></td><td></td>", fp);
        fprintf(fp, "<td>%zu</td><td>", e->runs);
        /* one run has no spread: a dash, not its own peak again */
        report_put_number(fp, "%.3f", e->runs > 1 ? e->min_qp : NAN);
        fputs("</td><td>", fp);
        report_put_number(fp, "%.3f", e->runs > 1 ? e->min_unloading : NAN);
        fputs("</td><td>", fp);
        report_put_html(fp, e->key->options[0] ? e->key->options : "(defaults)");
        fputs("</td></tr>\n", fp);
    }
    fputs("</table>\n", fp);
}

/* The per-speed summary (superposition.h): how far the paper's B + C lies from A over the
 * records and levels, and how far one irregularity sample lies from another. */
static void speeds_table(FILE *fp, const struct superposition *sp)
{
    fputs("<p>Per speed, over every record, PGA level and seed: the excess (B + C &minus; A) / A "
          "of max Q/P (above 0: the paper's sum lies above the running train's peak), and, at "
          "each record and level with A run at two or more irregularity seeds, A's spread "
          "(largest &minus; least) / mean from seed to seed.</p>\n", fp);
    fputs("<table><tr><th>speed (km/h)</th><th>sets</th><th>excess: median</th><th>least</th>"
          "<th>largest</th><th>A &gt; B + C (sets)</th><th>points at &ge; 2 seeds</th>"
          "<th>A's spread: median</th><th>largest</th><th>options (track, ...)</th></tr>\n", fp);
    for (size_t i = 0; i < sp->nspeeds; i++) {
        const struct superposition_speed *e = &sp->speeds[i];
        fprintf(fp, "<tr><td>%.0f</td><td>%zu</td>", e->speed_kmh, e->sets);
        const double v[] = {e->excess_median, e->excess_min, e->excess_max};
        for (size_t k = 0; k < 3; k++) {
            fputs("<td>", fp);
            report_put_number(fp, "%+.1f %%", 100.0 * v[k]);
            fputs("</td>", fp);
        }
        fprintf(fp, "<td>%zu</td><td>%zu</td><td>", e->a_above, e->seed_points);
        report_put_number(fp, "%.1f %%", 100.0 * e->spread_median);
        fputs("</td><td>", fp);
        report_put_number(fp, "%.1f %%", 100.0 * e->spread_max);
        fputs("</td><td>", fp);
        report_put_html(fp, e->key->options[0] ? e->key->options : "(defaults)");
        fputs("</td></tr>\n", fp);
    }
    fputs("</table>\n", fp);
}

/* Why the superposition table is empty and what fills it: the campaign's own jobs when
 * they failed or are not done, else a campaign with States A, B and C. */
static void empty_superposition_note(FILE *fp, const struct superposition *sp)
{
    fputs("<p class=\"note\">The superposition table is empty: ", fp);
    report_put_html(fp, sp->note);
    if (sp->jobs_missing) {
        fputs(". Run them (<code>railquake run NAME</code> resumes the campaign; "
              "<code>railquake status NAME</code> gives each failure's reason), then reduce "
              "again.</p>\n", fp);
        return;
    }
    fputs(". To fill it, run the same records and PGA in States A, B and C at the same "
          "speeds on the 3D model (<code>model = 3d</code>, <code>states = A, B, C</code>, "
          "<code>speeds_kmh = ...</code>): ", fp);
    report_put_shipped(fp, "paper3d");
    fputs(" runs such a campaign, ", fp);
    report_put_shipped(fp, "table6");
    fputs(" the paper's Table 6 alone.</p>\n", fp);
}

void report_superposition_write(FILE *fp, const struct superposition *sp, const struct figure_set *fig)
{
    fputs("<h2 id=\"superposition\">Superposition: A &asymp; B + C</h2>\n", fp);
    fprintf(fp, "<p>State A: running under the earthquake on the irregular track; B: running, "
                "irregularity only; C: stationary, earthquake only. Results: %zu A, %zu B, "
                "%zu C; %zu complete A, B, C sets "
                "(<a href=\"superposition.csv\">superposition.csv</a>, "
                "<a href=\"table6.csv\">table6.csv</a>).", sp->count_a, sp->count_b,
            sp->count_c, sp->npairs);
    if (sp->npairs > 0 && sp->count_a > sp->npairs)
        fprintf(fp, " <b>%zu State A result%s no B of %s speed and seed or no C of %s record "
                    "and PGA: %s in neither table.</b>", sp->count_a - sp->npairs,
                sp->count_a - sp->npairs == 1 ? " has" : "s have",
                sp->count_a - sp->npairs == 1 ? "its" : "their",
                sp->count_a - sp->npairs == 1 ? "its" : "their",
                sp->count_a - sp->npairs == 1 ? "it is" : "they are");
    fputs("</p>\n", fp);
    if (sp->npairs == 0) {
        empty_superposition_note(fp, sp);
    } else {
        speeds_table(fp, sp);
        fputs("<table><tr><th>record</th><th>PGA (gal)</th><th>speed (km/h)</th>"
              "<th>seed</th><th>Q/P A</th><th>B</th><th>C</th><th>B + C</th><th>|A &minus; (B + C)|</th>"
              "<th>rel.</th><th>&Delta;P/P A</th><th>B</th><th>C</th><th>B + C</th>"
              "<th>|A &minus; (B + C)|</th><th>rel.</th><th>options (track, ...)</th></tr>\n", fp);
        for (size_t i = 0; i < sp->npairs && i < REPORT_MAX_PAIRS; i++)
            pair_row(fp, &sp->pairs[i]);
        fputs("</table>\n", fp);
        if (sp->npairs > REPORT_MAX_PAIRS)
            fprintf(fp, "<p>The first %d of %zu sets; all of them are in "
                        "<a href=\"superposition.csv\">superposition.csv</a>.</p>\n",
                    REPORT_MAX_PAIRS, sp->npairs);
        report_put_figure(fp, fig, FIGURE_SUPERPOSITION, "fig-superposition",
               "Each point is one record, PGA, speed and irregularity seed; on the dashed "
               "line A = B + C.");
    }
    fputs("<h3>Table 6 of the paper, and ours</h3>\n", fp);
    fputs("<p>The paper's Table 6 is for El Centro at 0.1 g; its ranges run from 0 to the "
          "peak. Ours: the peaks at the level nearest 0.1 g of each record, the largest over the "
          "runs (the irregularity seeds of A and B), and with several runs the least of them. The paper's text "
          "(Figs. 24&ndash;31) gives other ranges for C (Q/P 0&ndash;0.16, &Delta;P/P "
          "0&ndash;0.33) and A (0&ndash;0.58, 0&ndash;0.65) than its Table 6; both are "
          "the paper's.</p>\n", fp);
    if (sp->nsummary == 0)
        fputs("<p class=\"note\">No complete A, B, C set: only the paper's values can be "
              "shown (C 0 km/h: Q/P 0&ndash;0.33, &Delta;P/P 0&ndash;0.85; B 300 km/h: "
              "0&ndash;0.32, 0&ndash;0.29; A 100/200/300 km/h: Q/P 0&ndash;0.76/0.85/0.92, "
              "&Delta;P/P 0&ndash;0.64/0.77/0.99).</p>\n", fp);
    else
        table6_ours(fp, sp);
}
