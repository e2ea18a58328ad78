/* cmd_run.c — the 'run' verb: the local runner of a campaign's queue.
 *
 * Holds the campaign lock for its whole life (a second runner refuses, or waits with
 * --wait). On start it repairs what an interrupted run left: orphans in running/
 * (lock free) and failed jobs go back to pending/, done jobs whose result file is
 * gone too, and temporaries of interrupted writes are removed; each repair is
 * journaled. Then it spools the pending jobs (spool.h) and, when they are all
 * claimed, waits for jobs that other processes (Slurm workers) are running, taking
 * over any whose lock frees while they are still in running/. Resuming is running
 * again. */
#include "commands.h"
#include "error.h"
#include "project.h"
#include "journal.h"
#include "kvfile.h"
#include "ladder.h"
#include "queue.h"
#include "spool.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char run_usage[] =
    "usage: railquake run NAME|DIR [-j N] [--retries N] [--timeout S] [--grace S]\n"
    "                     [--halt soon|now,fail=N|N%] [--joblog FILE] [--wait]\n"
    "                     [--no-wait-elsewhere] [--quiet]\n"
    "\n"
    "Runs the pending jobs of jobs/NAME (or DIR), N at a time (default: the number of\n"
    "cores), one process per job; resumes an interrupted run by itself. The jobs whose\n"
    "runtime the journal knows run longest first, the others a curve at a time by rising\n"
    "PGA (3D State B jobs first); a job is named by what it is (\"elcentro-1940-ns crh-2d C\n"
    "0.05 g\") and its ID.\n"
    "  --retries N    attempts after a failure (default 0); exit 2 (bad input) is final\n"
    "  --timeout S    wall limit of one attempt: SIGTERM, then SIGKILL after the grace\n"
    "  --grace S      SIGTERM to SIGKILL, for timeouts and stops (default 5)\n"
    "  --halt SPEC    soon,fail=N: start no new job after N failed (or N% of the jobs);\n"
    "                 now,fail=N: also stop the running ones\n"
    "  --joblog FILE  a tab-separated line per attempt, as GNU Parallel's: Seq, Host,\n"
    "                 Starttime, JobRuntime, CPU, Exitval, Signal, Job (its label), JobID\n"
    "  --wait         wait for another runner of the campaign to end instead of refusing\n"
    "  --no-wait-elsewhere  do not wait for jobs other processes are running\n"
    "Results: $RAILQUAKE_RESULTS/NAME/jobs/ID.csv (default results/NAME/jobs/), logs in\n"
    "jobs/NAME/logs/, journal jobs/NAME/journal, progress in jobs/NAME/status.json.\n"
    "SIGINT/SIGTERM: no new jobs, the running ones are stopped and put back to pending;\n"
    "a second SIGINT kills them at once.\n"
    "Exit: 0 all done, 1 jobs failed / interrupted / I/O error, 2 bad input.\n";

/* ---- the job source ------------------------------------------------------------------ */

struct runner {
    struct queue *q;
    struct queue_ids list;      /* the pending snapshot being worked through */
    size_t next;
    struct queue_ids handed;    /* IDs given to the spooler, sorted */
    int wait_elsewhere;
    size_t told_waiting;
};

static int cmp_id(const void *a, const void *b) { return strcmp(a, b); }

static int handed_has(const struct runner *r, const char *id)
{
    return r->handed.count &&
           bsearch(id, r->handed.id, r->handed.count, sizeof r->handed.id[0], cmp_id) != NULL;
}

static int handed_add(struct runner *r, const char *id)
{
    struct queue_ids *h = &r->handed;
    if (h->count == h->alloc) {
        size_t n = h->alloc ? 2 * h->alloc : 256;
        char (*p)[17] = realloc(h->id, n * sizeof *p);
        if (!p)
            return error_run("out of memory");
        h->id = p;
        h->alloc = n;
    }
    size_t k = h->count;
    while (k > 0 && strcmp(h->id[k - 1], id) > 0)
        k--;
    memmove(h->id + k + 1, h->id + k, (h->count - k) * sizeof h->id[0]);
    memcpy(h->id[k], id, 17);
    h->count++;
    return RQ_OK;
}

/* Claim the first claimable job of ids from *pos on: 0 claimed, 1 none, busy counted. */
static int claim_from(struct runner *r, struct queue_ids *ids, size_t *pos, struct queue_job *j,
                      size_t *busy)
{
    for (; *pos < ids->count; (*pos)++) {
        const char *id = ids->id[*pos];
        if (handed_has(r, id))
            continue;
        int rc = queue_claim(r->q, id, j);
        if (rc < 0)
            return rc;
        if (rc == 0) {
            (*pos)++;
            return handed_add(r, j->id);
        }
        if (rc == 1)
            (*busy)++;
    }
    return 1;
}

static int runner_next(void *ctx, struct queue_job *j)
{
    struct runner *r = ctx;
    size_t busy = 0, pos = 0;
    int rc = claim_from(r, &r->list, &r->next, j, &busy);
    if (rc <= 0)
        return rc;
    /* The snapshot is used up: what was put back meanwhile, and what others hold. */
    static const enum queue_state again[] = {QUEUE_PENDING, QUEUE_RUNNING};
    busy = 0;
    for (size_t s = 0; s < 2; s++) {
        struct queue_ids ids;
        if ((rc = queue_list(r->q, again[s], &ids)) < 0)
            return rc;
        pos = 0;
        rc = claim_from(r, &ids, &pos, j, &busy);
        queue_ids_release(&ids);
        if (rc <= 0)
            return rc;
    }
    if (busy && r->wait_elsewhere) {
        if (busy != r->told_waiting)
            fprintf(stderr, "railquake: waiting for %zu job%s running elsewhere\n", busy,
                    busy == 1 ? "" : "s");
        r->told_waiting = busy;
        return 2;
    }
    return 1;
}

/* ---- the order of the jobs ---------------------------------------------------------------- */

/* Longest first, from the journal's runtimes (a job that ran before and was put back):
 * the long ones do not end the run alone on one worker. The others after, a curve
 * (record, parameters, state, speed, seed) at a time by rising PGA, so that an
 * interrupted run has covered whole curves. A key a job lacks sorts before any value
 * (CURVE_KEY_END is below every printable character): the 3D State B jobs, which have no
 * record and which every State A job of their speed and seed is paired with in
 * superposition.csv, run first; they sorted after every record's curves, so an
 * interrupted 3D campaign had no superposition at all. */
#define CURVE_KEY_END '\x01'
struct order_key {
    char id[17];
    double runtime_s;           /* NaN: not known */
    char curve[200];
    double pga;
};

static int cmp_order(const void *a, const void *b)
{
    const struct order_key *x = a, *y = b;
    int kx = !isnan(x->runtime_s), ky = !isnan(y->runtime_s);
    if (kx != ky)
        return ky - kx;
    if (kx && x->runtime_s != y->runtime_s)
        return x->runtime_s < y->runtime_s ? 1 : -1;
    int c = strcmp(x->curve, y->curve);
    if (c)
        return c;
    if (x->pga != y->pga)
        return x->pga < y->pga ? -1 : 1;
    return strcmp(x->id, y->id);
}

static void order_key_of(const struct queue *q, const struct journal_summary *js, const char *id,
                         struct order_key *k)
{
    char path[QUEUE_PATH_MAX];
    struct kvfile kv = {0};
    const struct journal_job *h = journal_find(js, id);
    memset(k, 0, sizeof *k);
    memcpy(k->id, id, sizeof k->id);
    k->runtime_s = h ? h->runtime_s : NAN;
    k->pga = NAN;
    /* a job another runner took meanwhile simply sorts last */
    if (access(queue_job_path(q, QUEUE_PENDING, id, path), R_OK) != 0 || kvfile_read(&kv, path) < 0)
        return;
    static const char *const curve_keys[] = {"record", "params", "state", "speed_kmh", "seed"};
    size_t n = 0;
    for (size_t i = 0; i < sizeof curve_keys / sizeof curve_keys[0] && n < sizeof k->curve; i++) {
        const struct kv_entry *e = kvfile_find(&kv, curve_keys[i]);
        n += (size_t)snprintf(k->curve + n, sizeof k->curve - n, "%s%c", e ? e->value : "",
                              CURVE_KEY_END);
    }
    const struct kv_entry *g = kvfile_find(&kv, "pga_g"), *gal = kvfile_find(&kv, "pga_gal");
    k->pga = g ? strtod(g->value, NULL) : gal ? strtod(gal->value, NULL) / (100 * 9.80665) : NAN;
    kvfile_release(&kv);
}

static int order_pending(const struct queue *q, struct queue_ids *ids)
{
    char path[QUEUE_PATH_MAX];
    struct journal_summary js = {0};
    if (ids->count < 2)
        return RQ_OK;
    int rc = journal_read(queue_file(q, "journal", path), &js);
    struct order_key *k = rc < 0 ? NULL : malloc(ids->count * sizeof *k);
    if (rc == RQ_OK && !k)
        rc = error_run("out of memory");
    for (size_t i = 0; rc == RQ_OK && i < ids->count; i++)
        order_key_of(q, &js, ids->id[i], &k[i]);
    if (rc == RQ_OK) {
        qsort(k, ids->count, sizeof *k, cmp_order);
        for (size_t i = 0; i < ids->count; i++)
            memcpy(ids->id[i], k[i].id, sizeof ids->id[i]);
    }
    free(k);
    journal_summary_release(&js);
    return rc;
}

/* ---- the verb -------------------------------------------------------------------------- */

static int report(const struct queue *q, const struct spool_options *o, const struct spool_result *res)
{
    size_t n[QUEUE_NSTATES];
    int rc = queue_count(q, n);
    if (rc < 0)
        return rc;
    size_t total = n[QUEUE_PENDING] + n[QUEUE_RUNNING] + n[QUEUE_DONE] + n[QUEUE_FAILED];
    size_t ran = res->done + res->failed;
    char med[32] = "-";
    if (isfinite(res->median_s))
        snprintf(med, sizeof med, "%.3g s", res->median_s);
    char per_job[48] = "";
    if (ran)
        snprintf(per_job, sizeof per_job, " = %.3f ms/job", 1e3 * res->cpu_self_s / (double)ran);
    fprintf(stderr, "run %s: %zu done, %zu failed, %zu interrupted in this run (%.2f s, %d worker%s,"
            " median job %s, spooler CPU %.3f s%s); queue: %zu/%zu done, %zu failed,"
            " %zu pending, %zu running\n", q->name, res->done, res->failed, res->interrupted,
            res->elapsed_s, o->jobs, o->jobs == 1 ? "" : "s", med, res->cpu_self_s, per_job,
            n[QUEUE_DONE], total, n[QUEUE_FAILED],
            n[QUEUE_PENDING], n[QUEUE_RUNNING]);
    if (res->stopped)
        return error_run("interrupted: %zu running jobs put back to pending; 'railquake run %s'"
                         " resumes", res->interrupted, q->name);
    if (n[QUEUE_FAILED])
        return error_run("%zu job%s failed; 'railquake status %s' lists them with their logs",
                         n[QUEUE_FAILED], n[QUEUE_FAILED] == 1 ? "" : "s", q->name);
    if (res->halted || n[QUEUE_PENDING] || n[QUEUE_RUNNING])
        return error_run("%zu jobs are not done", total - n[QUEUE_DONE]);
    return RQ_OK;
}

/* Sums of the waves of one run (the median is the last wave's). */
static void add_wave(struct spool_result *sum, const struct spool_result *w)
{
    sum->done += w->done;
    sum->failed += w->failed;
    sum->interrupted += w->interrupted;
    sum->retried += w->retried;
    sum->stopped |= w->stopped;
    sum->halted |= w->halted;
    sum->elapsed_s += w->elapsed_s;
    sum->cpu_self_s += w->cpu_self_s;
    sum->median_s = w->median_s;
}

static int run_queue(struct queue *q, const struct spool_options *o, int wait_runner,
                     int wait_elsewhere)
{
    char path[QUEUE_PATH_MAX];
    struct journal jr;
    struct runner r;
    struct spool_result res;
    int rc = queue_lock(q, wait_runner);
    if (rc != 0)
        return rc < 0 ? rc : error_run("campaign %s is already being run (see %s/runner); use"
                                       " --wait to wait for it", q->name, q->dir);
    if ((rc = queue_make_results(q)) < 0 || (rc = journal_open(&jr, queue_file(q, "journal", path))) < 0)
        return rc;
    memset(&r, 0, sizeof r);
    r.q = q;
    r.wait_elsewhere = wait_elsewhere;
    size_t n[QUEUE_NSTATES];
    if ((rc = queue_recover(q, &jr)) < 0 || (rc = queue_list(q, QUEUE_PENDING, &r.list)) < 0 ||
        (rc = order_pending(q, &r.list)) < 0 || (rc = queue_count(q, n)) < 0)
        goto done;
    if (n[QUEUE_DONE] && o->progress != PROGRESS_QUIET)
        fprintf(stderr, "railquake: %s: %zu of %zu jobs already done, skipping them; %zu to run\n",
                q->name, n[QUEUE_DONE], n[QUEUE_DONE] + n[QUEUE_PENDING] + n[QUEUE_RUNNING] +
                n[QUEUE_FAILED], r.list.count);
    memset(&res, 0, sizeof res);
    for (;;) {
        struct spool_source src = {runner_next, &r, r.list.count, n[QUEUE_DONE], res.elapsed_s};
        struct spool_result wave;
        size_t added = 0;
        snprintf(path, sizeof path, "jobs=%d pending=%zu", o->jobs, r.list.count);
        if ((rc = journal_write(&jr, "run", NULL, path)) < 0)
            goto done;
        rc = spool_run(q, &jr, o, &src, &wave);
        snprintf(path, sizeof path, "done=%zu failed=%zu interrupted=%zu", wave.done,
                 wave.failed, wave.interrupted);
        journal_write(&jr, "stop", NULL, path);
        add_wave(&res, &wave);
        /* the adaptive ladder (ladder.h): the next levels the results call for */
        if (rc < 0 || res.stopped || res.halted || (rc = ladder_advance(q, &added)) < 0 ||
            added == 0)
            break;
        fprintf(stderr, "run %s: ladder: %zu more level%s\n", q->name, added,
                added == 1 ? "" : "s");
        queue_ids_release(&r.list);
        queue_ids_release(&r.handed);
        r.next = 0;
        if ((rc = queue_list(q, QUEUE_PENDING, &r.list)) < 0 ||
            (rc = order_pending(q, &r.list)) < 0 || (rc = queue_count(q, n)) < 0)
            goto done;
    }
    if (rc == RQ_OK)
        rc = report(q, o, &res);
done:
    queue_ids_release(&r.list);
    queue_ids_release(&r.handed);
    journal_close(&jr);
    return rc;
}

enum { OPT_WAIT = CLI_LONG, OPT_NO_WAIT_ELSEWHERE };

static const struct cli_option run_options[] = {
    SPOOL_CLI_RUN, SPOOL_CLI_ATTEMPT,
    {"wait", OPT_WAIT, NULL}, {"no-wait-elsewhere", OPT_NO_WAIT_ELSEWHERE, NULL}, {0}};

int cmd_run(int argc, char **argv)
{
    struct spool_options o;
    struct cli c;
    const char *arg;
    int wait_runner = 0, wait_elsewhere = 1, opt, rc;
    spool_options_init(&o);
    o.write_status = 1;
    cli_init(&c, "run", run_usage, run_options, argc, argv);
    while ((opt = cli_next(&c, &arg)) > CLI_HELP) {
        if ((rc = spool_set_option(&o, &c, opt, arg)) < 0)
            return rc;
        if (opt == OPT_WAIT)
            wait_runner = 1;
        else if (opt == OPT_NO_WAIT_ELSEWHERE)
            wait_elsewhere = 0;
    }
    if ((rc = cli_finish(&c, opt, 1, 1, "campaign NAME or DIR")) != RQ_OK)
        return rc;
    struct queue q;
    char target[PROJECT_PATH_MAX];
    if ((rc = project_enter_queue(c.args[0], target, sizeof target)) < 0 ||
        (rc = queue_open(&q, target, 0)) < 0)
        return rc;
    rc = run_queue(&q, &o, wait_runner, wait_elsewhere);
    queue_release(&q);
    return rc;
}
