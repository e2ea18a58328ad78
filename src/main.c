/* main.c — the railquake program: verb dispatch, top-level help, exit codes.
 * The only place that exits. */
#include "commands.h"
#include "error.h"
#include "suggest.h"
#include "version.h"

#include <signal.h>
#include <stdio.h>
#include <string.h>

static const char usage[] =
    "usage: railquake VERB [options]\n"
    "\n"
    "Earthquake early-warning thresholds for high-speed trains.\n"
    "\n"
    "verbs:\n"
    "  record info FILE|MANIFEST   format, npts, dt, PGA (gal, g), PGV, PGD, Arias, CAV, SI\n"
    "  solve JOB.job | key=value... one run; peaks CSV to stdout or --out FILE\n"
    "  plan CAMPAIGN.campaign      expand a campaign into jobs/NAME/queue/pending/\n"
    "  run NAME|DIR [-j N]         run the queue with N worker processes; resumes by itself\n"
    "  status NAME|DIR             counts, failures with reasons, ETA\n"
    "  worker DIR JOB_ID|--index K claim and run one queued job (used by Slurm tasks)\n"
    "  submit --slurm NAME|DIR     the pending jobs as a Slurm job array\n"
    "  reduce NAME|DIR             peaks.csv, thresholds.csv, superposition.csv, report.html\n"
    "\n"
    "'railquake help VERB' (or 'railquake VERB --help') describes a verb; 'man railquake'\n"
    "describes them all. Options may come anywhere: -j2, -j 2, --jobs=2, --jobs 2.\n"
    "\n"
    "exit codes:\n"
    "  0  success\n"
    "  1  the run failed (solver diverged, job timed out, jobs failed, I/O error)\n"
    "  2  bad input (usage, malformed record, job or campaign file); the message\n"
    "     names FILE:LINE\n";

struct verb {
    const char *name;
    int (*fn)(int, char **);
};

static const struct verb verbs[] = {
    {"record", cmd_record}, {"solve", cmd_solve},   {"plan", cmd_plan},
    {"run", cmd_run},       {"status", cmd_status}, {"worker", cmd_worker},
    {"submit", cmd_submit}, {"reduce", cmd_reduce},
};

static const struct verb *find_verb(const char *name)
{
    for (size_t i = 0; i < sizeof verbs / sizeof verbs[0]; i++)
        if (!strcmp(name, verbs[i].name))
            return &verbs[i];
    return NULL;
}

static int unknown_verb(const char *name)
{
    const char *names[sizeof verbs / sizeof verbs[0] + 1];
    size_t n = 0;
    for (; n < sizeof verbs / sizeof verbs[0]; n++)
        names[n] = verbs[n].name;
    names[n++] = "help";
    const char *near = suggest_closest(name, names, n);
    if (near)
        error_input("command line", 0, "unknown verb '%s' (did you mean '%s'?)", name, near);
    else if (name[0] == '-')
        error_input("command line", 0, "unknown verb '%s': the verb comes first, its options "
                    "anywhere after it (railquake run demo %s)", name, name);
    else
        error_input("command line", 0, "unknown verb '%s'", name);
    fputs("See 'railquake --help' for the verbs.\n", stderr);
    return RQ_ERR_INPUT;
}

/* 'railquake help [VERB]': the verb's own --help. */
static int help(int argc, char **argv)
{
    if (argc < 2) {
        fputs(usage, stdout);
        return RQ_OK;
    }
    const struct verb *v = find_verb(argv[1]);
    if (!v)
        return unknown_verb(argv[1]);
    char *args[] = {argv[1], "--help", NULL};
    return v->fn(2, args);
}

int main(int argc, char **argv)
{
    /* A write past RLIMIT_FSIZE must fail with EFBIG, not kill us with SIGXFSZ:
     * results are then discarded cleanly (textfile.h). */
    signal(SIGXFSZ, SIG_IGN);
    if (argc < 2) {
        fputs(usage, stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))
        return fputs(usage, stdout) < 0;
    if (!strcmp(argv[1], "help"))
        return error_exit_code(help(argc - 1, argv + 1));
    if (!strcmp(argv[1], "--version")) {
        printf("railquake %s (%s)\n", RQ_VERSION, RQ_SOLVER_VERSION);
        return 0;
    }
    const struct verb *v = find_verb(argv[1]);
    if (v)
        return error_exit_code(v->fn(argc - 1, argv + 1));
    return error_exit_code(unknown_verb(argv[1]));
}
