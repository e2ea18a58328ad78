/* cmd_reduce.c — the 'reduce' verb: a campaign's job results to peaks.csv,
 * thresholds.csv, superposition.csv, table6.csv, the SVG figures and report.html.
 *
 * Every input is read and checked before anything is written; every output goes to a
 * temporary name and is renamed into place only when all of them are complete, the
 * report last (so it never names a figure that is not there). */
#include "cli.h"
#include "commands.h"
#include "error.h"
#include "project.h"
#include "figure.h"
#include "fragility_figure.h"
#include "fragility_table.h"
#include "limitcurve.h"
#include "limitcurve_report.h"
#include "sensitivity.h"
#include "sensitivity_report.h"
#include "reduce.h"
#include "refine.h"
#include "report.h"
#include "spool.h"
#include "superposition.h"
#include "textfile.h"
#include "threshold.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char reduce_usage[] =
    "usage: railquake reduce NAME|DIR [--qp-limits L,...] [--unloading-limits L,...]\n"
    "                        [--basis B] [--lift-limits MM,...] [--at-probability P]\n"
    "                        [--bootstrap N] [--refine [-j N] [--retries N] [--timeout S]\n"
    "                        [--refine-tol GAL|P%] [--refine-bases B,...] [--keep-going]]\n"
    "\n"
    "Reduces the job results of campaign NAME (results/NAME/jobs/*.csv, with the keys of\n"
    "jobs/NAME/queue/*/ID.job) into results/NAME/:\n"
    "  peaks.csv          one row per job, sorted by record, state, speed, PGA\n"
    "  thresholds.csv     per record, the PGA (gal, g; and PGV, SI) at which max Q/P and\n"
    "                     max dP/P of State C first reach each limit, interpolated between\n"
    "                     levels; the governing (minimum) rows; Q/P 0.20 = warning threshold\n"
    "  superposition.csv  State A against B + C per record, PGA and speed, with the errors\n"
    "  table6.csv         the paper's Table 6 summary of the complete A, B, C sets (C at\n"
    "                     0 km/h; B and A per speed), the largest and least peak over the\n"
    "                     runs (seeds): empty without State A and B runs\n"
    "  fragility.csv      per parameter set, state, speed, index and limit: the lognormal\n"
    "                     fragility (median theta, dispersion beta) fitted by maximum\n"
    "                     likelihood to the stripe counts over the motions, in PGA, PGV\n"
    "                     and SI, with a 95 % band and the IM at --at-probability\n"
    "  limitcurve.csv     when the campaign has sine:CYCLES:FREQ records: per parameter\n"
    "                     set, basis (the headline Q/P basis, max_unloading, max_lift_mm)\n"
    "                     and limit, the sine amplitude (gal, g; displacement mm) first\n"
    "                     reaching the limit against frequency and period\n"
    "  sensitivity.csv    when the campaign varies parameters (vary.NAME = LOW, HIGH): the\n"
    "                     threshold at each one's low, base and high value, per basis and\n"
    "                     record, with the swing; fig_tornado.svg\n"
    "  report.html        the thresholds beside the published ones, figures (SVG, gnuplot)\n"
    "DIR is a campaign directory jobs/NAME (as for 'run') or a results directory holding\n"
    "jobs/ (an archived copy too: each result file names its params, seed and options).\n"
    "The results root is $RAILQUAKE_RESULTS, else results/.\n"
    "  --qp-limits L,...         Q/P limits (default 0.10,0.15,0.20,0.25,0.30; 0.20 is\n"
    "                            always computed: it defines the warning threshold)\n"
    "  --unloading-limits L,...  dP/P limits (default 0.3,0.4,0.5,0.6)\n"
    "  --lift-limits MM,...      wheel lift limits in mm (default 1)\n"
    "  --basis B                 the index of the headline (warning) threshold and of the\n"
    "                            report's Q/P tables: max_qp (raw, default), max_qp_005\n"
    "                            (0.05 s rule), max_qp_2m (2 m running mean, at speed),\n"
    "                            max_hp (wheelset lateral force / wheel load); every basis\n"
    "                            (also max_unloading, max_lift_mm) is in thresholds.csv\n"
    "  --at-probability P        fragility.csv: the IM at which the fitted probability of\n"
    "                            reaching the limit is P (default 0.05)\n"
    "  --bootstrap N             resamples of the motions for the bands (default 1000,\n"
    "                            seeded: the same campaign gives the same band; 0: none\n"
    "                            in PGA, the asymptotic one in PGV and SI)\n"
    "  --refine                  first narrow every first crossing with extra jobs at 3\n"
    "                            levels inside its bracket per round (never past a lower\n"
    "                            crossing), run through the campaign's queue (as 'run'\n"
    "                            does, -j N at a time; --retries, --timeout, --grace,\n"
    "                            --halt, --joblog, --quiet as for 'run'), until the\n"
    "                            levels around it are <= 0.1 gal apart\n"
    "  --refine-tol GAL|P%       the bracket width --refine stops at: in gal (default\n"
    "                            0.1), or P per cent of the bracket's upper level\n"
    "  --refine-bases B,...      the bases whose crossings --refine narrows (default\n"
    "                            max_qp,max_unloading: the headline basis and dP/P; e.g.\n"
    "                            max_qp,max_unloading,max_lift_mm for limit curves)\n"
    "  --keep-going              a refinement job that fails (a strong motion beyond the\n"
    "                            model) leaves its level out instead of stopping --refine\n"
    "Exit: 0 ok (gnuplot missing: a warning, and a report that says its figures were\n"
    "not drawn), 1 a write failed or gnuplot failed on a figure, 2 bad input (a malformed\n"
    "result file is named FILE:LINE, and nothing is written).\n";

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int valid_name(const char *s)
{
    if (!*s || !strcmp(s, ".") || !strcmp(s, ".."))
        return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              *s == '_' || *s == '-' || *s == '.'))
            return 0;
    return 1;
}

/* snprintf into a path buffer; a path that does not fit is refused, never cut. */
static int pathf(char *buf, size_t size, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int pathf(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, size, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= size)
        return error_input("command line", 0, "path too long: %.60s...", buf);
    return RQ_OK;
}

struct reduce_paths {
    char name[256];
    char out[4096];     /* results/NAME */
    char jobs[4096];    /* results/NAME/jobs */
    char queue[4096];   /* jobs/NAME/queue (may be absent) */
    char campaign[4096];/* jobs/NAME */
};

/* NAME, a campaign directory (with queue/) or a results directory (with jobs/). */
static int resolve(const char *arg, struct reduce_paths *p)
{
    char buf[4096];
    size_t len = strlen(arg);
    while (len > 1 && arg[len - 1] == '/')
        len--;
    if (len == 0 || len >= 3000)
        return error_input("command line", 0, "bad campaign name or directory '%s'", arg);
    snprintf(buf, sizeof buf, "%.*s", (int)len, arg);
    const char *slash = strrchr(buf, '/');
    const char *name = slash ? slash + 1 : buf;
    if (!valid_name(name) || strlen(name) >= sizeof p->name)
        return error_input("command line", 0,
                           "campaign name '%s': use letters, digits, '_', '-', '.'", name);
    memcpy(p->name, name, strlen(name) + 1);
    const char *root = getenv("RAILQUAKE_RESULTS");
    if (!root || !*root)
        root = "results";
    char queue_sub[4200], jobs_sub[4200];
    int rc = pathf(queue_sub, sizeof queue_sub, "%s/queue", buf);
    if (rc == RQ_OK)
        rc = pathf(jobs_sub, sizeof jobs_sub, "%s/jobs", buf);
    if (rc < 0)
        return rc;
    if (!slash || is_dir(queue_sub)) {
        /* NAME, or the campaign directory jobs/NAME that 'plan' and 'run' use */
        rc = pathf(p->out, sizeof p->out, "%s/%s", root, name);
        if (rc == RQ_OK && slash)
            rc = pathf(p->queue, sizeof p->queue, "%s", queue_sub);
        else if (rc == RQ_OK)
            rc = pathf(p->queue, sizeof p->queue, "jobs/%s/queue", name);
    } else if (is_dir(jobs_sub)) {
        rc = pathf(p->out, sizeof p->out, "%s", buf);
        if (rc == RQ_OK)
            rc = pathf(p->queue, sizeof p->queue, "jobs/%s/queue", name);
    } else {
        return error_input(buf, 0, "neither a campaign directory (with queue/) nor a results "
                                   "directory (with jobs/)");
    }
    if (rc == RQ_OK)
        rc = pathf(p->jobs, sizeof p->jobs, "%s/jobs", p->out);
    if (rc == RQ_OK)
        rc = pathf(p->campaign, sizeof p->campaign, "%.*s", (int)(strlen(p->queue) - 6), p->queue);
    if (rc < 0)
        return rc;
    if (!is_dir(p->jobs))
        return error_input(p->jobs, 0, "no job results here; run 'railquake run %s' first", name);
    return RQ_OK;
}

enum { OUT_PEAKS, OUT_THRESHOLDS, OUT_SUPERPOSITION, OUT_TABLE6, OUT_FRAGILITY, OUT_REPORT,
       OUT_COUNT };
static const char *const out_names[OUT_COUNT] = {
    "peaks.csv", "thresholds.csv", "superposition.csv", "table6.csv", "fragility.csv",
    "report.html",
};

/* A reduce that wrote nothing leaves an earlier one's outputs in place: say they are
 * not of the campaign as it is (nothing is deleted: they may be all a user has). */
static void earlier_report_note(const struct reduce_paths *p)
{
    char path[4200];
    if (pathf(path, sizeof path, "%s/report.html", p->out) == RQ_OK && access(path, F_OK) == 0)
        fprintf(stderr, "railquake: note: %s and the tables beside it are of an earlier reduce, "
                        "not of the campaign as it is now\n", path);
}

static void summary(const struct reduce_paths *p, const struct reduce_set *s,
                    const struct threshold_table *t, const struct superposition *sp,
                    const struct figure_set *f, const struct fragility_figure *ffig)
{
    size_t n[3] = {0, 0, 0};
    for (size_t i = 0; i < s->count; i++)
        n[s->rows[i].p.state[0] - 'A']++;
    printf("reduce %s: %zu job results (A %zu, B %zu, C %zu), %zu State C curve%s", p->name,
           s->count, n[0], n[1], n[2], t->curves, t->curves == 1 ? "" : "s");
    if (t->unrun_curves)
        printf(" and %zu record%s without any result (failed or not done)", t->unrun_curves,
               t->unrun_curves == 1 ? "" : "s");
    putchar('\n');
    if (s->stale)
        printf("%zu results of stale jobs (in the queue's stale/) left out\n", s->stale);
    if (s->replaced)
        error_warn("%zu results left out: the campaign was planned again after their inputs "
                   "changed (a manifest or params file), and their grid points wait for the new "
                   "jobs ('railquake run %s'; plan --prune moves the old ones to stale/)", s->replaced, p->name);
    if (s->old_ids)
        printf("%zu results under old all-hex IDs left out (plan and run the campaign again:"
               " its jobs now have 'j' IDs)\n", s->old_ids);
    if (s->inputs_changed)
        error_warn("%zu result%s of %s: %s inputs or solver changed since %s planned (a params "
                   "file or record manifest edited, another railquake version): the report names "
                   "the files as they are now; 'railquake plan %s' plans %s again",
                   s->inputs_changed, s->inputs_changed == 1 ? "" : "s", p->name,
                   s->inputs_changed == 1 ? "its" : "their",
                   s->inputs_changed == 1 ? "it was" : "they were", p->name,
                   s->inputs_changed == 1 ? "it" : "them");
    if (s->queue_failed || s->queue_unfinished)
        error_warn("%zu job%s of %s failed and %zu %s not done: their levels are missing from "
                   "the curves ('railquake status %s')", s->queue_failed,
                   s->queue_failed == 1 ? "" : "s", p->name, s->queue_unfinished,
                   s->queue_unfinished == 1 ? "is" : "are", p->name);
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *g = &t->rows[i];
        if (!g->warning)
            continue;
        printf("warning threshold (State C");
        if (g->speed_kmh > 0)
            printf(" at %g km/h", g->speed_kmh);
        printf(", %s %.2f", g->index == THRESHOLD_QP ? "Q/P" : threshold_index_name(g->index), g->limit);
        if (g->params[0])
            printf(", %s", g->params);
        if (g->options && g->options[0])
            printf(", %s", g->options);
        if (g->c.status == THRESHOLD_REACHED || g->c.status == THRESHOLD_AT_LOWEST)
            printf("): %s%.1f gal = %.4f g, governed by %s",
                   g->c.status == THRESHOLD_AT_LOWEST ? "at most " : "", g->c.pga_gal,
                   g->c.pga_g, g->record);
        else
            printf("): %s", threshold_status_name(g->c.status));
        /* what may lower it (a record not run, or run only below it) belongs beside it */
        if (g->note[0])
            printf(" (%s)", g->note);
        putchar('\n');
    }
    if (sp->npairs)
        printf("superposition: %zu A, B, C sets\n", sp->npairs);
    for (size_t i = 0; i < sp->nspeeds; i++) {
        const struct superposition_speed *e = &sp->speeds[i];
        if (isnan(e->excess_median))
            continue; /* no A with a max Q/P: nothing to say */
        printf("  %.0f km/h%s%s%s: B + C - A of max Q/P %+.1f %% of A (median; %+.1f to %+.1f %%) "
               "over %zu sets, A above B + C in %zu",
               e->speed_kmh, e->key->options[0] ? " (" : "", e->key->options,
               e->key->options[0] ? ")" : "", 100.0 * e->excess_median,
               100.0 * e->excess_min, 100.0 * e->excess_max, e->sets, e->a_above);
        if (e->seed_points)
            printf("; A from seed to seed %.1f %% of its mean (median; at most %.1f %%) over %zu "
                   "points", 100.0 * e->spread_median, 100.0 * e->spread_max, e->seed_points);
        putchar('\n');
    }
    if (!sp->npairs)
        printf("superposition: empty: %s\n", sp->note);
    int drawn = 0;
    for (int id = 0; id < FIGURE_COUNT; id++)
        drawn += f->drawn[id] != 0;
    for (int k = 0; k < f->nhist; k++)
        drawn += f->hist[k].drawn != 0;
    drawn += ffig->drawn != 0;
    printf("wrote %s/{peaks,thresholds,superposition,table6,fragility}.csv, report.html and %d"
           " figure%s\n",
           p->out, drawn, drawn == 1 ? "" : "s");
}

struct reduce_options {
    const char *target;
    struct threshold_limits lim;
    int refine;
    double refine_tol_gal;          /* 0: REFINE_TOL_GAL */
    double refine_tol_rel;          /* > 0: a fraction of the upper level instead */
    enum threshold_index refine_ix[THRESHOLD_NINDEX];
    size_t refine_nix;              /* 0: lim's bases */
    int keep_going;
    int refine_option;              /* an option of --refine's given (0: none) */
    struct spool_options spool;     /* for --refine */
    struct fragility_options frag;
};

enum { OPT_QP_LIMITS = CLI_LONG, OPT_UNLOADING_LIMITS, OPT_REFINE, OPT_AT_PROBABILITY,
       OPT_BOOTSTRAP, OPT_LIFT_LIMITS, OPT_BASIS, OPT_REFINE_TOL, OPT_REFINE_BASES,
       OPT_KEEP_GOING };

static const struct cli_option reduce_options[] = {
    {"qp-limits", OPT_QP_LIMITS, "L,..."}, {"unloading-limits", OPT_UNLOADING_LIMITS, "L,..."},
    {"refine", OPT_REFINE, NULL}, {"at-probability", OPT_AT_PROBABILITY, "P"},
    {"bootstrap", OPT_BOOTSTRAP, "N"}, {"lift-limits", OPT_LIFT_LIMITS, "MM,..."},
    {"basis", OPT_BASIS, "B"}, {"refine-tol", OPT_REFINE_TOL, "GAL"},
    {"refine-bases", OPT_REFINE_BASES, "B,..."}, {"keep-going", OPT_KEEP_GOING, NULL},
    SPOOL_CLI_RUN, SPOOL_CLI_ATTEMPT, {0}};

/* "max_qp,max_lift_mm": each basis once. */
static int parse_bases(const struct cli *c, const char *arg, struct reduce_options *ro)
{
    char buf[256];
    if (strlen(arg) >= sizeof buf)
        return cli_error(c, "--refine-bases: too long");
    memcpy(buf, arg, strlen(arg) + 1);
    ro->refine_nix = 0;
    for (char *save = NULL, *w = strtok_r(buf, ",", &save); w; w = strtok_r(NULL, ",", &save)) {
        enum threshold_index b = THRESHOLD_QP;
        int rc = cli_check(c, threshold_parse_basis(w, "--refine-bases", &b));
        if (rc < 0)
            return rc;
        for (size_t k = 0; k < ro->refine_nix; k++)
            if (ro->refine_ix[k] == b)
                return cli_error(c, "--refine-bases: %s given twice", w);
        ro->refine_ix[ro->refine_nix++] = b;
    }
    if (ro->refine_nix == 0)
        return cli_error(c, "--refine-bases: no basis");
    return RQ_OK;
}

/* --refine's own options (its queue's, the spooler's too): alone they would do nothing */
static int refine_only(int opt)
{
    return opt == OPT_REFINE_TOL || opt == OPT_REFINE_BASES || opt == OPT_KEEP_GOING ||
           opt == 'j' || opt == 'q' || opt >= SPOOL_OPT_RETRIES;
}

static const char *option_name(int opt)
{
    for (const struct cli_option *o = reduce_options; o->name; o++)
        if (o->key == opt)
            return o->name;
    return "?";
}

static int reduce_option(const struct cli *c, int opt, const char *arg, struct reduce_options *ro)
{
    long n = 0;
    int rc;
    if (refine_only(opt) && !ro->refine_option)
        ro->refine_option = opt;
    switch (opt) {
    case OPT_QP_LIMITS:
        return cli_check(c, threshold_parse_limits(arg, "--qp-limits", ro->lim.qp, &ro->lim.nqp));
    case OPT_UNLOADING_LIMITS:
        if ((rc = threshold_parse_limits(arg, "--unloading-limits", ro->lim.unloading,
                                         &ro->lim.nunloading)) < 0)
            return cli_check(c, rc);
        /* (Pbar - P) / Pbar is 1 at P = 0, the wheel off the rail: a limit above never reads */
        if (ro->lim.unloading[ro->lim.nunloading - 1] > 1)
            return cli_check(c, error_input("command line", 0, "--unloading-limits: %g is above "
                                            "1, the complete unloading (P = 0) that dP/P cannot "
                                            "exceed", ro->lim.unloading[ro->lim.nunloading - 1]));
        return RQ_OK;
    case OPT_REFINE:
        ro->refine = 1;
        return RQ_OK;
    case OPT_REFINE_TOL: {
        size_t len = strlen(arg);
        if (len == 0 || arg[len - 1] != '%')
            return cli_number(c, opt, arg, 1e-3, 1e4, &ro->refine_tol_gal);
        char pct[64];
        if (len >= sizeof pct)
            return cli_error(c, "--refine-tol: '%s' is too long", arg);
        memcpy(pct, arg, len - 1);
        pct[len - 1] = '\0';
        rc = cli_number(c, opt, pct, 0.01, 50, &ro->refine_tol_rel);
        ro->refine_tol_rel /= 100;
        return rc;
    }
    case OPT_REFINE_BASES:
        return parse_bases(c, arg, ro);
    case OPT_KEEP_GOING:
        ro->keep_going = 1;
        return RQ_OK;
    case OPT_LIFT_LIMITS:
        return cli_check(c, threshold_parse_limits(arg, "--lift-limits", ro->lim.lift_mm,
                                                   &ro->lim.nlift));
    case OPT_BASIS: {
        enum threshold_index b = THRESHOLD_QP;
        if (threshold_parse_basis_quiet(arg, &b) < 0 || !threshold_is_qp_basis(b))
            return cli_error(c, "--basis '%s': expected max_qp, max_qp_005, max_qp_2m or max_hp "
                             "(the headline is a Q/P-type basis; dP/P and lift have their limits)", arg);
        ro->lim.ix[0] = b;
        return RQ_OK;
    }
    case OPT_AT_PROBABILITY:
    {   /* one message for a word and for every value outside the open interval */
        char *end;
        ro->frag.probability = strtod(arg, &end);
        if (end == arg || *end || !(ro->frag.probability > 0 && ro->frag.probability < 1))
            return cli_error(c, "--at-probability '%s': needs a probability in (0, 1), e.g. 0.05 "
                             "for 5 %%", arg);
        return RQ_OK;
    }
    case OPT_BOOTSTRAP:
        rc = cli_integer(c, opt, arg, 0, 1000000, &n);
        ro->frag.bootstrap = (int)n;
        /* the 2.5 and 97.5 percentiles of a handful of resamples are no band */
        if (rc == RQ_OK && n > 0 && n < 100)
            rc = cli_error(c, "--bootstrap %ld: too few resamples for a 95 %% band (0: none, "
                           "or at least 100; default 1000)", n);
        return rc;
    default:
        return spool_set_option(&ro->spool, c, opt, arg);
    }
}

/* CLI_HELP when the usage was printed, RQ_OK, or < 0 (printed). */
static int parse_args(int argc, char **argv, struct reduce_options *ro)
{
    struct cli c;
    const char *arg;
    int opt = CLI_END, rc = RQ_OK;
    threshold_limits_default(&ro->lim);
    spool_options_init(&ro->spool);
    ro->target = NULL;
    ro->refine = 0;
    ro->refine_tol_gal = 0;
    ro->refine_tol_rel = 0;
    ro->refine_nix = 0;
    ro->keep_going = 0;
    ro->refine_option = 0;
    fragility_options_default(&ro->frag);
    cli_init(&c, "reduce", reduce_usage, reduce_options, argc, argv);
    while (rc >= 0 && (opt = cli_next(&c, &arg)) > CLI_HELP)
        rc = reduce_option(&c, opt, arg, ro);
    if (rc < 0)
        return rc;
    if ((rc = cli_finish(&c, opt, 1, 1, "campaign")) != RQ_OK)
        return rc;
    if (ro->refine_option && !ro->refine)
        return cli_error(&c, "--%s is an option of --refine's: without --refine it does nothing",
                         option_name(ro->refine_option));
    ro->target = c.args[0];
    return RQ_OK;
}

int cmd_reduce(int argc, char **argv)
{
    struct reduce_options ro;
    struct reduce_paths paths;
    char target[PROJECT_PATH_MAX];
    char before[PROJECT_PATH_MAX], after[PROJECT_PATH_MAX];
    int rc = parse_args(argc, argv, &ro), here = getcwd(before, sizeof before) != NULL;
    if (rc == RQ_OK)
        rc = project_enter_queue(ro.target, target, sizeof target);
    /* the paths it prints are the project's: say where that is when it is not here */
    if (rc == RQ_OK && here && getcwd(after, sizeof after) && strcmp(before, after))
        printf("reduce: in the project %s (the paths below are relative to it)\n", after);
    if (rc == RQ_OK)
        rc = resolve(target, &paths);
    if (rc != RQ_OK)
        return rc;      /* CLI_HELP, or the error */
    struct threshold_limits lim = ro.lim;
    if (ro.refine) {
        struct refine_target rt = {paths.campaign, paths.jobs, paths.queue, ro.refine_tol_gal,
                                   ro.refine_tol_rel, ro.keep_going};
        struct threshold_limits rlim = lim;
        if (ro.refine_nix) {
            memcpy(rlim.ix, ro.refine_ix, sizeof rlim.ix);
            rlim.nix = ro.refine_nix;
        }
        size_t extra = 0;
        rc = refine_run(&rt, &rlim, &ro.spool, &extra);
        if (rc < 0)
            return rc;
        if (ro.refine_tol_rel > 0)
            printf("refine %s: %zu extra job%s; every bracketed crossing within %.4g %% of its "
                   "upper level\n", paths.name, extra, extra == 1 ? "" : "s",
                   100 * ro.refine_tol_rel);
        else
            printf("refine %s: %zu extra job%s; every bracketed crossing within %.4g gal\n",
                   paths.name, extra, extra == 1 ? "" : "s",
                   ro.refine_tol_gal > 0 ? ro.refine_tol_gal : REFINE_TOL_GAL);
    }

    struct reduce_set set = {0};
    struct threshold_table thr = {0}, bases = {0};
    struct threshold_limits lim_bases;
    struct superposition sp = {0};
    struct fragility_table frag = {0};
    struct threshold_table lct = {0};
    struct threshold_limits lim_lc;
    struct limitcurve lc = {0};
    struct limitcurve_figure lfig;
    struct textfile_out lc_out = {0}, sens_out = {0}, steps_out = {0};
    struct threshold_table sct = {0};
    struct threshold_limits lim_sens;
    struct sensitivity sens = {0};
    struct sensitivity_figure sfig;
    char variations[4200];
    struct figure_set fig;
    struct fragility_figure ffig;
    struct textfile_out out[OUT_COUNT];
    memset(&fig, 0, sizeof fig);
    memset(&ffig, 0, sizeof ffig);
    memset(&lfig, 0, sizeof lfig);
    memset(&sfig, 0, sizeof sfig);
    memset(out, 0, sizeof out);
    rc = reduce_collect(&set, paths.jobs, paths.queue);
    if (rc < 0)
        goto done;
    if (set.count == 0) {
        rc = set.replaced ? error_input(paths.jobs, 0, "every result (%zu) is of a job planned again "
                                        "since its inputs changed; run 'railquake run %s' first",
                                        set.replaced, paths.name)
                          : set.stale ? error_input(paths.jobs, 0, "no job results of the campaign: "
                                                    "the %zu here are of stale jobs (no longer in it); "
                                                    "run 'railquake run %s' first", set.stale, paths.name)
                          : set.queue_failed ? error_input(paths.jobs, 0, "no job results: %zu "
                                                           "job%s of the campaign failed and %zu "
                                                           "%s not done ('railquake status %s' "
                                                           "gives each failure's reason)",
                                                           set.queue_failed, set.queue_failed == 1 ? "" : "s",
                                                           set.queue_unfinished,
                                                           set.queue_unfinished == 1 ? "is" : "are", paths.name)
                          : error_input(paths.jobs, 0, "no job results (*.csv); run 'railquake run "
                                        "%s' first", paths.name);
        earlier_report_note(&paths);
        goto done;
    }
    reduce_sort(&set);
    if ((rc = reduce_check_unique(&set, paths.jobs)) < 0)
        goto done;
    threshold_other_bases(&lim, &lim_bases);
    rc = threshold_compute(&thr, &set, &lim);
    if (rc == RQ_OK)
        rc = threshold_compute(&bases, &set, &lim_bases);
    if (rc == RQ_OK)
        rc = superposition_compute(&sp, &set);
    if (rc == RQ_OK)
        rc = fragility_table_compute(&frag, &set, &lim, &ro.frag);
    limitcurve_limits(&lim, &lim_lc);
    if (rc == RQ_OK)
        rc = threshold_compute(&lct, &set, &lim_lc);
    if (rc == RQ_OK)
        rc = limitcurve_compute(&lc, &lct);
    sensitivity_limits(&lim, &lim_sens);
    if (rc == RQ_OK)
        rc = pathf(variations, sizeof variations, "%s/%s", paths.campaign, VARIATION_FILE);
    if (rc == RQ_OK && access(variations, F_OK) == 0)
        rc = threshold_compute(&sct, &set, &lim_sens);
    if (rc == RQ_OK && access(variations, F_OK) == 0)
        rc = sensitivity_compute(&sens, variations, &sct);
    if (rc < 0)
        goto done;

    for (int k = 0; k < OUT_COUNT && rc == RQ_OK; k++) {
        char path[4200];
        rc = pathf(path, sizeof path, "%s/%s", paths.out, out_names[k]);
        if (rc == RQ_OK)
            rc = textfile_open(&out[k], path);
    }
    if (rc == RQ_OK && lc.count) {
        char path[4200];
        rc = pathf(path, sizeof path, "%s/limitcurve.csv", paths.out);
        if (rc == RQ_OK)
            rc = textfile_open(&lc_out, path);
    }
    if (rc == RQ_OK && sens.count) {
        char path[4200];
        rc = pathf(path, sizeof path, "%s/sensitivity.csv", paths.out);
        if (rc == RQ_OK)
            rc = textfile_open(&sens_out, path);
    }
    if (rc == RQ_OK && sens.nsteps) {
        char path[4200];
        rc = pathf(path, sizeof path, "%s/steps.csv", paths.out);
        if (rc == RQ_OK)
            rc = textfile_open(&steps_out, path);
    }
    if (rc < 0)
        goto done;
    reduce_write_peaks(&set, out[OUT_PEAKS].fp);
    if (sens.nsteps)
        sensitivity_write_steps_csv(&sens, steps_out.fp);
    if (sens.count)
        sensitivity_write_csv(&sens, sens_out.fp);
    if (lc.count)
        limitcurve_write_csv(&lc, lc_out.fp);
    threshold_write_csv(&thr, out[OUT_THRESHOLDS].fp);
    threshold_write_csv_rows(&bases, out[OUT_THRESHOLDS].fp);
    superposition_write_csv(&sp, out[OUT_SUPERPOSITION].fp);
    superposition_write_summary_csv(&sp, out[OUT_TABLE6].fp);
    fragility_table_write_csv(&frag, out[OUT_FRAGILITY].fp);
    rc = figure_draw(&fig, paths.out, is_dir(paths.queue) ? paths.queue : NULL, &set, &thr, &sp,
                     &lim);
    if (rc == RQ_OK)
        rc = fragility_figure_draw(&ffig, paths.out, &frag, lim.ix[0]);
    if (rc == RQ_OK)
        rc = limitcurve_report_draw(&lfig, paths.out, &lc);
    if (rc == RQ_OK)
        rc = sensitivity_report_draw(&sfig, paths.out, &sens, lim_sens.ix[0]);
    if (rc < 0)
        goto done;
    struct report_sure_input sure = {&set, &thr, &bases, &lim, &frag, &ffig};
    struct report_input in = {paths.name, paths.jobs, &set, &thr, &sp, &fig, &lim, &sure,
                              &lc, &lfig, &sens, &sfig, lim_sens.ix[0]};
    report_write_html(out[OUT_REPORT].fp, &in);

    for (int k = 0; k < OUT_REPORT && rc == RQ_OK; k++)
        rc = textfile_commit(&out[k]);
    if (rc == RQ_OK)
        rc = figure_commit(&fig);
    if (rc == RQ_OK)
        rc = fragility_figure_commit(&ffig);
    if (rc == RQ_OK && lc.count)
        rc = textfile_commit(&lc_out);
    if (rc == RQ_OK)
        rc = limitcurve_report_commit(&lfig);
    if (rc == RQ_OK && sens.count)
        rc = textfile_commit(&sens_out);
    if (rc == RQ_OK && sens.nsteps)
        rc = textfile_commit(&steps_out);
    if (rc == RQ_OK)
        rc = sensitivity_report_commit(&sfig);
    if (rc == RQ_OK)
        rc = textfile_commit(&out[OUT_REPORT]);
    if (rc == RQ_OK)
        summary(&paths, &set, &thr, &sp, &fig, &ffig);
    if (rc == RQ_OK && lc.count)
        printf("wrote %s/limitcurve.csv: %zu points, %zu set%s of parameters and speed%s\n",
               paths.out, lc.count, lc.sets, lc.sets == 1 ? "" : "s",
               lfig.drawn ? ", fig_limitcurve.svg" : "");
    if (rc == RQ_OK && sens.count)
        printf("wrote %s/sensitivity.csv: %zu rows%s\n", paths.out, sens.count,
               sfig.drawn ? ", fig_tornado.svg" : "");
    if (rc == RQ_OK && sens.nsteps)
        printf("wrote %s/steps.csv: %zu rows\n", paths.out, sens.nsteps);
done:
    for (int k = 0; k < OUT_COUNT; k++)
        textfile_abort(&out[k]); /* no-op for committed ones */
    figure_abort(&fig);
    fragility_figure_abort(&ffig);
    textfile_abort(&lc_out);
    limitcurve_report_abort(&lfig);
    limitcurve_release(&lc);
    textfile_abort(&sens_out);
    textfile_abort(&steps_out);
    sensitivity_report_abort(&sfig);
    sensitivity_release(&sens);
    threshold_release(&sct);
    threshold_release(&lct);
    fragility_table_release(&frag);
    superposition_release(&sp);
    threshold_release(&bases);
    threshold_release(&thr);
    reduce_release(&set);
    return rc;
}
