/* cmd_record.c — the 'record' verb: 'record info' prints what a record is and its
 * intensity measures. */
#include "cli.h"
#include "commands.h"
#include "error.h"
#include "intensity.h"
#include "job.h"
#include "record.h"
#include "suggest.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage[] =
    "usage: railquake record info FILE|MANIFEST|sine:CYCLES:FREQ_HZ|stochastic:SITE[:SEED]\n"
    "                             [--records DIR[:DIR]] [--pga-g X] [--baseline none|mean|linear]\n"
    "                             [--duration S] [--cut] [--format LAYOUT] [--units g|gal|m/s2]\n"
    "                             [--dt S]\n"
    "\n"
    "Reads a ground motion and prints its layout, npts, dt, duration, PGA (gal and g, signed,\n"
    "with its time), PGV, PGD, Arias intensity, CAV and Housner SI (5 %, 0.1-2.5 s).\n"
    "\n"
    "  --records DIR[:DIR]  where a manifest's data file is looked for (default: the\n"
    "                       manifest's directory, $RAILQUAKE_RECORDS, else records/ and\n"
    "                       ../shared/records, also relative to the manifest's directory)\n"
    "  --pga-g X            scale so that |peak| = X g (after trimming and baseline)\n"
    "  --baseline M         none (default), mean (subtract the mean) or linear (subtract the\n"
    "                       least-squares straight line of a(t))\n"
    "  --duration S         keep the first S seconds (t <= S; of the cut, with --cut)\n"
    "  --cut                the window a job runs: the manifest's cut (start_s, duration_s)\n"
    "  --format, --units, --dt   override the layout detection / the manifest\n"
    "\n"
    "exit codes: 0 ok, 1 failure, 2 bad input (the message names FILE:LINE)\n";

static void print_info(const struct record *r, const struct record_options *o, double pga_g)
{
    struct intensity im;
    intensity_compute(r, &im);
    printf("record %s\n", r->name);
    if (r->manifest)
        printf("manifest %s\n", r->manifest);
    if (r->path)
        printf("file %s\n", r->path);
    printf("format %s", r->format);
    if (r->units)
        printf(" (units %s)", r->units);
    printf("\n");
    if (r->earthquake)
        printf("earthquake %s\n", r->earthquake);
    if (r->station || r->component)
        printf("station %s, component %s\n", r->station ? r->station : "?", r->component ? r->component : "?");
    if (r->paper_slot)
        printf("paper slot %s (%s), paper PGA %+.1f gal, match %s\n", r->paper_slot,
               r->role ? r->role : "?", r->paper_pga_gal, r->match ? r->match : "?");
    if (r->source)
        printf("source %s\n", r->source);
    if (r->licence)
        printf("licence %s\n", r->licence);
    printf("npts %zu", r->npts);
    /* the window's own line (duration) says where a cut starts and how long it runs */
    if (r->npts != r->npts_file && o->trim_s > 0)
        printf(" (of %zu, trimmed to %g s)", r->npts_file, o->trim_s);
    else if (r->npts != r->npts_file)
        printf(" (of %zu)", r->npts_file);
    if (r->pad_rows && !(o->use_cut && r->cut_start_s > 0))   /* a cut from later leaves it out */
        printf(" (the first row, t = 0, a = 0, is a padding row, kept as the t = 0 sample)");
    printf("\ndt %g s\nduration %g s", r->dt_s, record_duration_s(r));
    if (isfinite(r->cut_s))
        printf(" (the paper's cut: %g s)", r->cut_s);
    if (r->cut_start_s > 0)
        printf(" (the cut starts at %g s of the file)", r->cut_start_s);
    if (r->t0_file_s != 0)
        printf(" (the file's time column starts at %g s; times here start at 0)", r->t0_file_s);
    static const char *const bl[] = {"none", "mean", "linear"};
    printf("\nbaseline %s\n", bl[o->baseline]);
    if (pga_g > 0)
        printf("scaled to |peak| = %g g\n", pga_g);
    printf("PGA %.1f gal = %.4f g; signed %+.2f gal at t = %.3f s\n", im.pga_m_s2 * 100,
           im.pga_m_s2 / RQ_G_M_S2, im.pga_signed_m_s2 * 100, im.t_pga_s);
    printf("PGV %.2f cm/s at t = %.3f s\n", im.pgv_m_s * 100, im.t_pgv_s);
    printf("PGD %.2f cm at t = %.3f s%s\n", im.pgd_m * 100, im.t_pgd_s,
           o->baseline == RECORD_BASELINE_NONE ? " (no baseline correction: drift included)" : "");
    printf("Arias %.4f m/s\n", im.arias_m_s);
    printf("CAV %.4f m/s\n", im.cav_m_s);
    printf("SI %.2f cm (5 %%, T = 0.1-2.5 s)\n", im.si_m * 100);
}

enum { OPT_RECORDS = CLI_LONG, OPT_PGA_G, OPT_DURATION, OPT_DT, OPT_FORMAT, OPT_UNITS, OPT_BASELINE,
       OPT_CUT };

static const struct cli_option info_options[] = {
    {"records", OPT_RECORDS, "DIR[:DIR]"}, {"pga-g", OPT_PGA_G, "X"},
    {"duration", OPT_DURATION, "S"},       {"dt", OPT_DT, "S"},
    {"format", OPT_FORMAT, "LAYOUT"},      {"units", OPT_UNITS, "g|gal|m/s2"},
    {"baseline", OPT_BASELINE, "none|mean|linear"}, {"cut", OPT_CUT, NULL}, {0}};

static int info_option(const struct cli *c, int opt, const char *v, struct record_options *o,
                       double *pga_g)
{
    static const char *const baselines[] = {"none", "mean", "linear"};
    static const enum record_baseline baseline_of[] = {
        RECORD_BASELINE_NONE, RECORD_BASELINE_MEAN, RECORD_BASELINE_LINEAR};
    switch (opt) {
    case OPT_RECORDS:
        o->search_path = v;
        return RQ_OK;
    case OPT_PGA_G:
        return cli_number(c, opt, v, 1e-12, 100, pga_g);
    case OPT_DURATION:
        return cli_number(c, opt, v, 1e-12, 1e9, &o->trim_s);
    case OPT_DT:
        return cli_number(c, opt, v, 1e-12, 1e3, &o->dt_s);
    case OPT_FORMAT:
        o->format = v;
        return RQ_OK;
    case OPT_CUT:
        o->use_cut = 1;
        return RQ_OK;
    case OPT_UNITS:
        if (record_units_factor(v) == 0)
            return cli_error(c, "unknown units '%s' (g, gal, m/s2)", v);
        o->units = v;
        return RQ_OK;
    default:
        for (size_t i = 0; i < 3; i++)
            if (!strcmp(v, baselines[i])) {
                o->baseline = baseline_of[i];
                return RQ_OK;
            }
        return cli_error(c, "--baseline none|mean|linear, got '%s'", v);
    }
}

static int record_info(int argc, char **argv)
{
    struct record_options o = {NULL, 0, RECORD_BASELINE_NONE, NULL, NULL, 0, 0, NULL, 0};
    struct cli c;
    const char *arg;
    double pga_g = 0;
    int opt, rc = RQ_OK;
    cli_init(&c, "record", usage, info_options, argc, argv);
    while ((opt = cli_next(&c, &arg)) > CLI_HELP)
        if ((rc = info_option(&c, opt, arg, &o, &pga_g)) < 0)
            return rc;
    if ((rc = cli_finish(&c, opt, 1, 1, "record (FILE or MANIFEST)")) != RQ_OK)
        return rc;
    const char *spec = c.args[0];
    struct record r;
    rc = record_load(&r, spec, &o);
    if (rc < 0)
        return rc;
    if (pga_g > 0)
        rc = record_scale_to_pga(&r, pga_g * RQ_G_M_S2);
    if (rc == RQ_OK)
        print_info(&r, &o, pga_g);
    record_release(&r);
    return rc;
}

int cmd_record(int argc, char **argv)
{
    static const char *const subverbs[] = {"info"};
    if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        fputs(usage, stdout);
        return RQ_OK;
    }
    if (argc >= 2 && !strcmp(argv[1], "info"))
        return record_info(argc - 1, argv + 1);
    const char *near = argc >= 2 ? suggest_closest(argv[1], subverbs, 1) : NULL;
    if (near)
        error_input("command line", 0, "unknown 'record %s' (did you mean 'record %s'?)", argv[1],
                    near);
    else
        error_input("command line", 0, "expected 'record info'");
    const struct cli hint = {.verb = "record", .usage = usage};   /* the synopsis, as every verb */
    cli_hint(&hint);
    return RQ_ERR_INPUT;
}
