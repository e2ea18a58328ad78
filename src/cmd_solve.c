/* cmd_solve.c — the 'solve' verb: one job, peaks CSV to stdout or --out FILE. */
#include "cli.h"
#include "commands.h"
#include "error.h"
#include "job.h"
#include "peaks.h"
#include "project.h"
#include "solver.h"
#include "textfile.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char solve_usage[] =
    "usage: railquake solve [--out FILE] [--history FILE] [--reproducible] [JOB.job] [key=value...]\n"
    "\n"
    "Runs one job and writes its peaks row as CSV (header + one row).\n"
    "  --out FILE       write to FILE (temporary name, fsync, rename) instead of stdout\n"
    "  --history FILE   write the time history of all DOF and contact forces\n"
    "  --reproducible   leave the timing columns empty, so the same job gives the same bytes\n"
    "Job keys: model (2d|3d|test), state (A|B|C), record (manifest, data file,\n"
    "sine:CYCLES:FREQ_HZ or stochastic:SITE[:SEED]), pga_g or pga_gal, speed_kmh,\n"
    "duration_s, seed, params, and the\n"
    "model's own keys (see models/README.md); a solver key may be spelt as in a campaign,\n"
    "solver.KEY=VALUE. Options may come before or after the keys.\n"
    "Exit: 0 ok, 1 run failed, 2 bad input.\n";

static double cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

enum { OPT_OUT = CLI_LONG, OPT_HISTORY, OPT_REPRODUCIBLE };

static const struct cli_option solve_options[] = {
    {"out", OPT_OUT, "FILE"}, {"history", OPT_HISTORY, "FILE"},
    {"reproducible", OPT_REPRODUCIBLE, NULL}, {0}};

/* A job file named ID.job (as the queue names them) whose inputs now give another ID. */
static int check_planned_id(const char *path, const char *id)
{
    const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    size_t n = strlen(base);
    if (n != 20 || strcmp(base + 16, ".job") || !job_id_valid(base, 16) || !strncmp(base, id, 16))
        return RQ_OK;
    return error_input(path, 0, "its inputs changed since it was planned (its params file, record "
                       "manifest or the solver version now make it job %s): plan the campaign "
                       "again, which queues that job and reports this one stale", id);
}

int cmd_solve(int argc, char **argv)
{
    const char *out_path = NULL, *history = NULL, *job_path = NULL, *arg;
    int reproducible = 0, opt, rc;
    struct cli c;
    cli_init(&c, "solve", solve_usage, solve_options, argc, argv);
    while ((opt = cli_next(&c, &arg)) > CLI_HELP) {
        if (opt == OPT_OUT)
            out_path = arg;
        else if (opt == OPT_HISTORY)
            history = arg;
        else
            reproducible = 1;
    }
    if ((rc = cli_finish(&c, opt, 0, argc, "job")) != RQ_OK)
        return rc;
    /* The operands: key=value words and at most one job file, anywhere among them (the
     * file moved first: c.args is ours to reorder). */
    char **words = c.args;
    int nwords = c.nargs;
    for (int i = 0; i < nwords; i++) {
        if (strchr(words[i], '='))
            continue;
        if (job_path)
            return cli_error(&c, "expected key=value or one job file, got '%s' after '%s'", words[i],
                             job_path);
        job_path = words[i];
        memmove(words + 1, words, sizeof *words * (size_t)i);
        words[0] = (char *)job_path;
    }
    if (job_path) {
        words++;
        nwords--;
    }
    if (!job_path && nwords == 0)
        return cli_error(&c, "no job given");
    /* a queue's job file reads its records and params from its campaign's project, as the
     * runner runs it (project.h): the output files named from here first */
    char out_abs[PROJECT_PATH_MAX], history_abs[PROJECT_PATH_MAX], job_in_project[PROJECT_PATH_MAX];
    char here[PROJECT_PATH_MAX], there[PROJECT_PATH_MAX];
    if (job_path) {
        if ((out_path && (rc = project_absolute(out_path, out_abs, sizeof out_abs)) < 0) ||
            (history && (rc = project_absolute(history, history_abs, sizeof history_abs)) < 0) ||
            !getcwd(here, sizeof here) ||
            (rc = project_enter_job(job_path, job_in_project, sizeof job_in_project)) < 0)
            return rc < 0 ? rc : error_run("cannot read the current directory");
        job_path = job_in_project;
        if (getcwd(there, sizeof there) && strcmp(here, there) != 0) {   /* moved: named from here */
            out_path = out_path ? out_abs : NULL;
            history = history ? history_abs : NULL;
        }
    }
    struct job job;
    rc = job_load(&job, job_path, nwords, words);
    if (rc < 0)
        goto done;
    struct peaks peaks;
    peaks_init(&peaks);
    snprintf(peaks.job_id, sizeof peaks.job_id, "%s", job.id);
    snprintf(peaks.model, sizeof peaks.model, "%s", job.model);
    snprintf(peaks.state, sizeof peaks.state, "%s", job.state);
    snprintf(peaks.record, sizeof peaks.record, "%s", job.record ? job.record : "");
    peaks.pga_g = job.pga_g;
    peaks.pga_gal = job.pga_g * 100.0 * RQ_G_M_S2;
    peaks.speed_kmh = job.speed_kmh;
    peaks.duration_s = job.duration_s;
    /* every key known before any work: a misspelt one is not found after the run */
    if ((rc = solver_check_keys(&job)) < 0)
        goto done;
    /* a queued job file is named by the ID its inputs gave when it was planned: inputs
     * that changed since (a params file, a manifest, the solver) would give a result under
     * a name it does not have. Keys given on the command line make another job, with its
     * own ID, on purpose: its row goes to stdout or --out, never to the queue */
    if (job_path && nwords == 0 && (rc = check_planned_id(job_path, job.id)) < 0)
        goto done;
    /* where the row goes, before any work: a missing or read-only directory fails now,
     * not after the run (the row itself is written to a temporary name when it is done) */
    if ((out_path && (rc = textfile_check_writable(out_path)) < 0) ||
        (history && (rc = textfile_check_writable(history)) < 0))
        goto done;
    double t0 = cpu_seconds();
    if (!strcmp(job.model, "2d"))
        rc = solver_run_2d(&job, history, &peaks);
    else if (!strcmp(job.model, "3d"))
        rc = solver_run_3d(&job, history, &peaks);
    else
        rc = testjob_run(&job, &peaks);
    if (rc < 0)
        goto done;
    peaks.cpu_s = cpu_seconds() - t0;
    rc = kvfile_check_unused(&job.keys);
    if (rc < 0)
        goto done;
    /* the row names the job's params, seed and solver options, as peaks.csv does */
    char options[256];
    const char *params = "", *seed = "";
    kvfile_get_string(&job.keys, "params", &params, 0);
    kvfile_get_string(&job.keys, "seed", &seed, 0);
    if ((rc = job_options(&job.keys, NULL, options, sizeof options)) < 0)
        goto done;
    struct peaks_identity id = {params, seed, options};
    if (out_path) {
        rc = peaks_write_file(out_path, &peaks, &id, !reproducible);
    } else {
        peaks_write_identified_header(stdout);
        peaks_write_identified_row(stdout, &peaks, &id, !reproducible, 10, 0);
        if (fflush(stdout) != 0)
            rc = error_run("cannot write the peaks to stdout");
    }
done:
    job_release(&job);
    return rc;
}
