/* cmd_status.c — the 'status' verb: counts, failures with reasons and logs, ETA. It
 * reads the queue and the journal (status.h), so it tells the truth whichever backend
 * (local runner, Slurm workers) is running the jobs, and also when none is. */
#include "cli.h"
#include "commands.h"
#include "error.h"
#include "project.h"
#include "queue.h"
#include "status.h"

#include <stdio.h>
#include <string.h>

static const char status_usage[] =
    "usage: railquake status NAME|DIR\n"
    "\n"
    "Prints the jobs of jobs/NAME (or DIR) per state, whether a runner is active, the ETA\n"
    "(median job runtime x jobs left / workers), the CPU time per job (median and sum of the\n"
    "journal's cpu_s, and the median x jobs left) and every failed job with its reason and\n"
    "log file. Exit: 0, or 2 when there is no such queue.\n";

int cmd_status(int argc, char **argv)
{
    static const struct cli_option none[] = {{0}};
    struct cli c;
    const char *arg;
    int opt, rc;
    cli_init(&c, "status", status_usage, none, argc, argv);
    while ((opt = cli_next(&c, &arg)) > CLI_HELP)
        ;
    if ((rc = cli_finish(&c, opt, 1, 1, "campaign NAME or DIR")) != RQ_OK)
        return rc;
    struct queue q;
    char target[PROJECT_PATH_MAX];
    rc = project_enter_queue(c.args[0], target, sizeof target);
    if (rc == RQ_OK)
        rc = queue_open(&q, target, 0);
    if (rc < 0)
        return rc;
    rc = status_report(&q, stdout);
    if (fflush(stdout) != 0 && rc == RQ_OK)
        rc = error_run("cannot write to stdout");
    queue_release(&q);
    return rc;
}
