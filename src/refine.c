/* refine.c — bisection of the State C crossings with extra jobs (refine.h). */
#include "refine.h"
#include "error.h"
#include "job.h"
#include "journal.h"
#include "queue.h"
#include "reduce.h"

#include <stdlib.h>
#include <string.h>

/* The jobs of one round, and the spooler's source over them. */
struct round {
    struct queue *q;
    int keep_going;         /* a failed job leaves its level out instead of stopping */
    size_t failed;          /* levels left out (keep_going) */
    char (*id)[17];
    size_t count, alloc, next;
};

static int round_has(const struct round *r, const char *id)
{
    for (size_t i = 0; i < r->count; i++)
        if (!strcmp(r->id[i], id))
            return 1;
    return 0;
}

static int round_push(struct round *r, const char *id)
{
    if (r->count == r->alloc) {
        size_t n = r->alloc ? 2 * r->alloc : 32;
        char (*p)[17] = realloc(r->id, n * sizeof *p);
        if (!p)
            return error_run("out of memory planning the refinement");
        r->id = p;
        r->alloc = n;
    }
    memcpy(r->id[r->count++], id, 17);
    return RQ_OK;
}

static int round_next(void *ctx, struct queue_job *j)
{
    struct round *r = ctx;
    while (r->next < r->count) {
        int rc = queue_claim(r->q, r->id[r->next++], j);
        if (rc <= 0)
            return rc;
        /* 1: running elsewhere, 2: already done, 3: stale: nothing to run here */
    }
    return 1;
}

/* The job file of a curve's row, wherever it is in the queue. */
static int template_path(const struct queue *q, const char *id, char *buf)
{
    int where = queue_where(q, id);
    if (where < 0)
        return 1;
    queue_job_path(q, (enum queue_state)where, id, buf);
    return 0;
}

/* The template's keys with pga_g = the level mid_gal (pga_gal dropped), as a job;
 * queued if new. */
static int add_mid(struct round *r, const char *template, double mid_gal, const char *campaign)
{
    struct kvfile kv = {0};
    struct job job;
    char **words = NULL;
    size_t nw = 0;
    memset(&job, 0, sizeof job);
    int rc = kvfile_read(&kv, template);
    if (rc < 0)
        return rc;
    words = calloc(kv.count + 1, sizeof *words);
    if (!words) {
        rc = error_run("out of memory planning the refinement");
        goto done;
    }
    for (size_t i = 0; i < kv.count; i++) {
        const struct kv_entry *e = &kv.entries[i];
        if (!strcmp(e->key, "pga_g") || !strcmp(e->key, "pga_gal"))
            continue;
        size_t n = strlen(e->key) + strlen(e->value) + 2;
        words[nw] = malloc(n);
        if (!words[nw]) {
            rc = error_run("out of memory planning the refinement");
            goto done;
        }
        snprintf(words[nw++], n, "%s=%s", e->key, e->value);
    }
    words[nw] = malloc(48);
    if (!words[nw]) {
        rc = error_run("out of memory planning the refinement");
        goto done;
    }
    /* "%.10g": the planner's normalisation, so the same level is the same job */
    snprintf(words[nw++], 48, "pga_g=%.10g", mid_gal / REDUCE_GAL_PER_G);
    rc = job_load(&job, NULL, (int)nw, words);
    if (rc < 0 || round_has(r, job.id))
        goto done;
    int where = queue_where(r->q, job.id);
    if (where == QUEUE_FAILED && r->keep_going) {
        r->failed++;
        goto done;
    }
    if (where == QUEUE_FAILED || where == QUEUE_STALE) {
        rc = error_run("refinement job %s of %s is in %s/; see 'railquake status %s'", job.id,
                       template, queue_state_names[where], campaign);
        goto done;
    }
    if (where < 0) {
        size_t len = 0;
        char *text = kvfile_format(&job.keys, &len);
        char header[256];
        int hn = snprintf(header, sizeof header,
                          REFINE_JOB_HEADER "%s (reduce --refine, from %s)\n",
                          campaign, template);
        char *file = text ? malloc((size_t)hn + len + 1) : NULL;
        if (!file) {
            free(text);
            rc = error_run("out of memory planning the refinement");
            goto done;
        }
        memcpy(file, header, (size_t)hn);
        memcpy(file + hn, text, len + 1);
        rc = queue_add(r->q, job.id, file, (size_t)hn + len);
        free(file);
        free(text);
        if (rc < 0)
            goto done;
    }
    if (where != QUEUE_DONE)
        rc = round_push(r, job.id);
done:
    for (size_t i = 0; i < nw; i++)
        free(words[i]);
    free(words);
    job_release(&job);
    kvfile_release(&kv);
    return rc;
}

/* REFINE_SECTIONS - 1 jobs inside every bracket wider than the tolerance. */
static int plan_round(struct round *r, const struct reduce_set *s, const struct threshold_table *t,
                      const char *campaign, double tol_gal, double tol_rel)
{
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *row = &t->rows[i];
        enum threshold_status st = row->c.status;
        if (row->governing || (st != THRESHOLD_REACHED && st != THRESHOLD_AT_LOWEST))
            continue;
        double lo = st == THRESHOLD_REACHED ? row->c.lower_gal : 0.0, hi = row->c.upper_gal;
        if (hi - lo <= (tol_rel > 0 ? tol_rel * hi : tol_gal))
            continue;
        char path[QUEUE_PATH_MAX];
        int found = 0;
        for (size_t k = 0; k < s->count && !found; k++) {
            const struct reduce_row *x = &s->rows[k];
            found = !strcmp(x->p.state, "C") && !strcmp(x->p.record, row->record) &&
                    !strcmp(x->p.model, row->model) && !strcmp(x->params, row->params) &&
                    !strcmp(x->options, row->options ? row->options : "") &&
                    template_path(r->q, x->p.job_id, path) == 0;
        }
        if (!found) {
            error_warn("refine: no job file of %s in the queue: its crossing stays as it is",
                       row->record);
            continue;
        }
        for (int k = 1; k < REFINE_SECTIONS; k++) {
            int rc = add_mid(r, path, lo + (hi - lo) * k / REFINE_SECTIONS, campaign);
            if (rc < 0)
                return rc;
        }
    }
    return RQ_OK;
}

static int run_round(struct round *r, struct journal *jr, const struct spool_options *o)
{
    struct spool_source src = {round_next, r, r->count, 0, 0};
    struct spool_result res;
    r->next = 0;
    int rc = spool_run(r->q, jr, o, &src, &res);
    if (rc < 0)
        return rc;
    if (res.stopped)
        return error_run("refine: interrupted; the extra jobs are back in pending/");
    for (size_t i = 0; i < r->count; i++) {
        if (queue_has_result(r->q, r->id[i]))
            continue;
        if (!r->keep_going || queue_where(r->q, r->id[i]) != QUEUE_FAILED)
            return error_run("refine: extra job %s did not finish; see 'railquake status %s'",
                             r->id[i], r->q->name);
        error_warn("refine: extra job %s failed: its level is left out ('railquake status %s')",
                   r->id[i], r->q->name);
    }
    return RQ_OK;
}

int refine_run(const struct refine_target *t, const struct threshold_limits *lim,
               const struct spool_options *o, size_t *extra_jobs)
{
    struct queue q;
    struct journal jr;
    struct round r;
    char path[QUEUE_PATH_MAX];
    int journal_opened = 0;
    *extra_jobs = 0;
    memset(&r, 0, sizeof r);
    r.keep_going = t->keep_going;
    int rc = queue_open(&q, t->campaign, 0);
    if (rc < 0)
        return rc;
    r.q = &q;
    if (strcmp(q.results, t->results_jobs) != 0) {
        rc = error_input(t->results_jobs, 0, "--refine needs the campaign's own results "
                         "directory (%s)", q.results);
        goto done;
    }
    rc = queue_lock(&q, 0);
    if (rc != 0) {
        rc = rc < 0 ? rc : error_run("campaign %s is being run; refine when the runner has ended",
                                     q.name);
        goto done;
    }
    rc = journal_open(&jr, queue_file(&q, "journal", path));
    if (rc < 0)
        goto done;
    journal_opened = 1;
    for (int round = 1; round <= REFINE_MAX_ROUNDS; round++) {
        struct reduce_set s = {0};
        struct threshold_table tt = {0};
        r.count = 0;
        rc = reduce_collect(&s, t->results_jobs, t->queue_dir);
        if (rc == RQ_OK)
            rc = threshold_compute(&tt, &s, lim);
        if (rc == RQ_OK)
            rc = plan_round(&r, &s, &tt, q.name, t->tol_gal > 0 ? t->tol_gal : REFINE_TOL_GAL,
                            t->tol_rel);
        threshold_release(&tt);
        reduce_release(&s);
        if (rc < 0 || r.count == 0)
            break;
        fprintf(stderr, "refine %s: round %d: %zu extra job%s\n", q.name, round, r.count,
                r.count == 1 ? "" : "s");
        *extra_jobs += r.count;
        rc = run_round(&r, &jr, o);
        if (rc < 0)
            break;
    }
done:
    if (journal_opened)
        journal_close(&jr);
    free(r.id);
    queue_release(&q);
    return rc;
}
