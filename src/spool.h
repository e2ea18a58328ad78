/* spool.h — runs queued jobs, one process per job, N at a time. Shared by the local
 * runner ('run', cmd_run.c) and the single-job worker of Slurm tasks ('worker').
 *
 * Each attempt is `railquake solve --reproducible --out RESULT JOBFILE`, started with
 * child.h (fork + execve of the program itself, /proc/self/exe, or $RAILQUAKE_EXE),
 * in its own process group, with the job's lock file (queue.h) as stdout and stderr,
 * and SPOOL_ENV_ATTEMPT (1, 2, ... counted over the whole journal) and SPOOL_ENV_JOB_ID
 * in its environment. The job writes RESULT itself (temporary, fsync, rename).
 * Outcome of an attempt, by its exit:
 *   0 and the result file in place      done: "done" journaled, then renamed to done/
 *   2 (bad input)                       failed at once: never retried
 *   other exit, a signal (128 + sig),   failed; retried up to 'retries' times in the
 *   the wall timeout (TERM, grace, KILL  same slot (the lock is kept)
 *   of the group)
 *   stopped by SIGINT/SIGTERM/SIGHUP    interrupted: back to pending/, not a failure
 * Signals: the handlers only count signals (volatile sig_atomic_t); the loop blocks
 * them except inside pselect(). The first stop signal stops starting jobs and sends
 * SIGTERM to every running job's group (SIGKILL after the grace); a second one sends
 * SIGKILL at once. Either way the jobs go back to pending and spool_run returns.
 * Halt (--halt soon,fail=N|P%): after N failed jobs (or P % of the source's total),
 * no new job starts; with "now" the running ones are stopped as by a signal. */
#ifndef RQ_SPOOL_H
#define RQ_SPOOL_H

#include "cli.h"
#include "journal.h"
#include "progress.h"
#include "queue.h"

#include <stddef.h>

#define SPOOL_ENV_ATTEMPT "RAILQUAKE_ATTEMPT"
#define SPOOL_ENV_JOB_ID "RAILQUAKE_JOB_ID"
#define SPOOL_ENV_EXE "RAILQUAKE_EXE"
#define SPOOL_DEFAULT_GRACE_S 5.0
#define SPOOL_MAX_JOBS 256

struct spool_options {
    int jobs;               /* worker processes, 1 ... SPOOL_MAX_JOBS */
    int retries;            /* extra attempts after a failure in this run */
    double timeout_s;       /* wall limit of one attempt; 0: none */
    double grace_s;         /* SIGTERM to SIGKILL */
    long halt_fail;         /* halt after this many failed jobs; 0: never */
    double halt_fail_pct;   /* halt after this percentage of the total failed; 0: never */
    int halt_now;           /* a halt also stops the running jobs */
    int progress;           /* enum progress_mode, or -1: a tty line if stderr is a tty */
    int write_status;       /* rewrite jobs/NAME/status.json (the runner does) */
    const char *joblog;     /* --joblog FILE (joblog.h), or NULL */
    char joblog_path[4096]; /* ... a relative FILE made absolute from the directory the
                             * command was started in (before it enters the project) */
};

/* Where the jobs come from (as git's parallel runner asks get_next_task). */
struct spool_source {
    /* Claim the next job into *j (locked and in running/): 0 one claimed, 1 no more,
     * 2 none now but maybe later (asked again in 0.1 s), < 0 error. */
    int (*next)(void *ctx, struct queue_job *j);
    void *ctx;
    size_t total;           /* jobs this run will try: for percentages and the ETA */
    size_t done_before;     /* already done when the run began (progress counts) */
    double elapsed_before_s;   /* the run's earlier waves (a ladder's), for status.json */
};

struct spool_result {
    size_t done, failed, interrupted, retried;
    int stopped;            /* by a signal */
    int halted;
    double elapsed_s;
    double cpu_self_s;      /* the spooler's own CPU time, user + system */
    double median_s;
};

void spool_options_init(struct spool_options *o);
/* Parse "soon,fail=N" | "now,fail=N" | "soon,fail=P%" into o. */
int spool_parse_halt(struct spool_options *o, const char *spec);
/* The spooler's options in the verbs' option tables (cli.h): those of one attempt
 * (run, worker, reduce --refine) and those of a run of many jobs (run, reduce). */
enum {
    SPOOL_OPT_RETRIES = CLI_LONG + 100, SPOOL_OPT_TIMEOUT, SPOOL_OPT_GRACE, SPOOL_OPT_HALT,
    SPOOL_OPT_JOBLOG
};
#define SPOOL_CLI_ATTEMPT                                                                   \
    {"retries", SPOOL_OPT_RETRIES, "N"}, {"timeout", SPOOL_OPT_TIMEOUT, "S"},               \
        {"grace", SPOOL_OPT_GRACE, "S"}, {"quiet", 'q', NULL}
#define SPOOL_CLI_RUN                                                                       \
    {"jobs", 'j', "N"}, {"halt", SPOOL_OPT_HALT, "SPEC"}, {"joblog", SPOOL_OPT_JOBLOG, "FILE"}
/* Option key with its argument into o: 1 taken, 0 not a spooler option, < 0 a bad
 * value (printed, with the verb's synopsis). */
int spool_set_option(struct spool_options *o, const struct cli *c, int key, const char *arg);
/* Run until the source is empty (or a stop/halt) and every job has finished.
 * Returns 0, or < 0 on a setup failure (the program cannot be executed, the queue
 * or journal cannot be written): then the run stops and its jobs go back to pending. */
int spool_run(struct queue *q, struct journal *jr, const struct spool_options *o,
              struct spool_source *src, struct spool_result *res);

#endif
