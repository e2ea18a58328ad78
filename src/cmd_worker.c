/* cmd_worker.c — the 'worker' verb: claim ONE queued job and run it exactly as the
 * local runner does (the same spool.h code: attempts, retries, timeout, journal,
 * result file). This is what a Slurm array task calls; its behaviour is a contract:
 *
 *   railquake worker NAME|DIR JOB_ID          [--retries N] [--timeout S] [--grace S] [-q]
 *   railquake worker NAME|DIR --index K [--list FILE]
 *
 * - Works in the campaign's project directory (project.h), wherever it is started:
 *   job files, records, params and the results directory ($RAILQUAKE_RESULTS/NAME/jobs,
 *   default results/NAME/jobs) are relative to it, as for 'run'.
 * - --index K takes the job ID on line K (0-based) of FILE (default DIR/slurm/index,
 *   the task index 'submit' writes, one ID per line), so a task can pass its global
 *   index.
 * - Claiming is the queue protocol (queue.h): lock logs/ID.log, then rename the job
 *   file from pending/ (or failed/, an orphan in running/, done/ without its result)
 *   to running/. The worker never takes the campaign lock, so it runs beside a local
 *   runner and other workers, and never rewrites status.json.
 * - Exit 0: the job is done now, OR it was already done ("already done" on stdout),
 *   OR another process holds its lock ("running elsewhere" on stdout): running a task
 *   twice is harmless, and the same job always writes the same bytes.
 * - Exit 1: the job failed (after its retries; reason in the journal and in
 *   'railquake status'), or was interrupted (SIGTERM/SIGINT, e.g. scancel: the job is
 *   put back to pending/ first), or an I/O error.
 * - Exit 2: usage error, no such queue, or no job JOB_ID in it (stale or unknown). */
#include "cli.h"
#include "commands.h"
#include "error.h"
#include "job.h"
#include "journal.h"
#include "project.h"
#include "queue.h"
#include "spool.h"
#include "textfile.h"

#include <ctype.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char worker_usage[] =
    "usage: railquake worker NAME|DIR JOB_ID [--retries N] [--timeout S] [--grace S] [--quiet]\n"
    "       railquake worker NAME|DIR --index K [--list FILE]\n"
    "\n"
    "Claims one queued job and runs it as 'railquake run' would (used by Slurm array\n"
    "tasks). --index K reads the job ID from line K (0-based) of FILE (default\n"
    "DIR/slurm/index, the task index submit writes). Exit: 0 done, already done or\n"
    "running elsewhere; 1 failed or\n"
    "interrupted; 2 bad usage or no such job.\n";

struct single {
    struct queue_job job;
    int given;
};

static int single_next(void *ctx, struct queue_job *j)
{
    struct single *s = ctx;
    if (s->given)
        return 1;
    s->given = 1;
    *j = s->job;
    return 0;
}

/* Line k (0-based) of the list file: a job ID, checked as the JOB_ID argument is (a
 * line such as ../../../../tmpx would name a file outside the campaign). */
static int id_from_list(const struct queue *q, const char *list, long k, char *id)
{
    char path[QUEUE_PATH_MAX], *text = NULL;
    size_t len = 0;
    if (!list)
        list = queue_file(q, "slurm/index", path);   /* submit's task index */
    int rc = textfile_read(list, &text, &len, (size_t)64 << 20);
    if (rc < 0)
        return rc;
    const char *line = text;
    for (long i = 0; i < k && line; i++) {
        line = strchr(line, '\n');
        if (line)
            line++;
    }
    size_t n = line ? strcspn(line, "\r\n") : 0;
    if (line && n == JOB_ID_LEN)
        memcpy(id, line, JOB_ID_LEN);
    id[n == JOB_ID_LEN ? JOB_ID_LEN : 0] = '\0';
    if (!line || n != JOB_ID_LEN || !job_id_valid(id, n)) {
        free(text);
        return error_input(list, k + 1, "no job ID ('j' and 15 hex digits) on line %ld (index %ld)",
                           k + 1, k);
    }
    free(text);
    return RQ_OK;
}

static int work(struct queue *q, const char *id, const struct spool_options *o)
{
    char path[QUEUE_PATH_MAX];
    struct journal jr;
    struct single s;
    struct spool_result res;
    memset(&s, 0, sizeof s);
    int rc = queue_make_results(q);
    if (rc < 0)
        return rc;
    rc = queue_claim(q, id, &s.job);
    if (rc < 0)
        return rc;
    if (rc == 1) {
        printf("worker: job %s is running elsewhere (its lock is held): nothing to do\n", id);
        return RQ_OK;
    }
    if (rc == 2) {
        printf("worker: job %s is already done: nothing to do\n", id);
        return RQ_OK;
    }
    if (rc == 3)
        return error_input(q->dir, 0, "no job %s in the queue (unknown or stale)", id);
    if ((rc = journal_open(&jr, queue_file(q, "journal", path))) < 0) {
        queue_job_unlock(&s.job);
        return rc;
    }
    struct spool_source src = {single_next, &s, 1, 0, 0};
    rc = spool_run(q, &jr, o, &src, &res);
    journal_close(&jr);
    if (rc < 0)
        return rc;
    if (res.stopped)
        return error_run("job %s interrupted: put back to pending", id);
    if (res.failed)
        return error_run("job %s failed; see 'railquake status %s'", id, q->name);
    printf("worker: job %s done\n", id);
    return RQ_OK;
}

enum { OPT_INDEX = CLI_LONG, OPT_LIST };

static const struct cli_option worker_options[] = {
    SPOOL_CLI_ATTEMPT, {"index", OPT_INDEX, "K"}, {"list", OPT_LIST, "FILE"}, {0}};

int cmd_worker(int argc, char **argv)
{
    struct spool_options o;
    struct cli c;
    const char *target, *id_arg, *list = NULL, *arg;
    long index = -1;
    int opt, rc;
    spool_options_init(&o);
    o.jobs = 1;
    o.progress = PROGRESS_QUIET;
    cli_init(&c, "worker", worker_usage, worker_options, argc, argv);
    while ((opt = cli_next(&c, &arg)) > CLI_HELP) {
        if ((rc = spool_set_option(&o, &c, opt, arg)) < 0)
            return rc;
        if (opt == OPT_INDEX && (rc = cli_integer(&c, opt, arg, 0, LONG_MAX, &index)) < 0)
            return rc;
        if (opt == OPT_LIST)
            list = arg;
    }
    if ((rc = cli_finish(&c, opt, 1, 2, "campaign NAME|DIR")) != RQ_OK)
        return rc;
    if ((c.nargs == 2) == (index >= 0))
        return cli_error(&c, "give NAME|DIR and one of JOB_ID or --index K");
    target = c.args[0];
    id_arg = c.nargs == 2 ? c.args[1] : NULL;
    o.jobs = 1;
    struct queue q;
    char id[17], target_buf[PROJECT_PATH_MAX], list_buf[PROJECT_PATH_MAX];
    if (list && (rc = project_absolute(list, list_buf, sizeof list_buf)) < 0)
        return rc;
    if (list)
        list = list_buf;
    if ((rc = project_enter_queue(target, target_buf, sizeof target_buf)) < 0 ||
        (rc = queue_open(&q, target_buf, 0)) < 0)
        return rc;
    if (id_arg && !job_id_valid(id_arg, strlen(id_arg)))
        rc = error_input("command line", 0, "'%s' is not a job ID ('j' and 15 hex digits)", id_arg);
    else if (id_arg)
        snprintf(id, sizeof id, "%s", id_arg);
    else
        rc = id_from_list(&q, list, index, id);
    if (rc == RQ_OK)
        rc = work(&q, id, &o);
    queue_release(&q);
    return rc;
}
