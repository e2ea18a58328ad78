/* cmd_plan.c — the 'plan' verb: expand a campaign's grid into job files in
 * jobs/NAME/queue/pending/. Idempotent: a job already in the queue (any state) is left
 * alone, so re-planning an edited campaign adds only the new jobs; jobs in the queue
 * on none of the grid's curves (a key, parameter file or record changed: report_stale)
 * are stale and move to stale/; the levels the ladder and reduce --refine added stay. --dry-run writes nothing and says, per job, whether it is
 * done or why it will run.
 * Order: every job of the grid is expanded and its ID computed (its parameter file
 * read) before anything is created, so a bad campaign leaves no directory behind; the
 * new job files are written to jobs/NAME/plan.tmp.XXXXXX/ and renamed into pending/
 * only once all are written, so a plan killed mid-way never leaves part of a grid
 * queued (a later plan removes the leftover directory). */
#include "campaign.h"
#include "cli.h"
#include "commands.h"
#include "error.h"
#include "project.h"
#include "job.h"
#include "journal.h"
#include "ladder.h"
#include "queue.h"
#include "refine.h"
#include "solver.h"
#include "strlist.h"
#include "textfile.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char plan_usage[] =
    "usage: railquake plan CAMPAIGN.campaign [-n|--dry-run]\n"
    "\n"
    "Expands the campaign's grid into jobs/NAME/queue/pending/ID.job (ID: a hash of the\n"
    "job's keys, its parameter file's content and the solver version).\n"
    "  -n, --dry-run  write nothing; say per job: done, or will run and why\n"
    "                 (new, failed k times, interrupted, output missing)\n"
    "Jobs in the queue that are no longer the campaign's (a key, a parameter file or a\n"
    "record changed; not the levels its ladder or reduce --refine added) move to stale/:\n"
    "their results stay, reduce leaves them out, and a plan that takes them back revives\n"
    "them.\n"
    "Exit: 0 ok, 1 I/O error or a runner holds the campaign, 2 bad campaign file.\n";

struct plan {
    struct campaign c;
    struct queue q;
    int have_queue;
    struct journal_summary js;
    char (*ids)[17];            /* the grid's and the ladder's IDs, sorted after expansion */
    size_t n_ids;
    char (*curves)[17];         /* the grid's curve IDs (job_curve_id_of_keys), sorted, unique */
    size_t n_curves;
    size_t n_new, n_queued, n_done, n_revived;
    struct ladder_plan ladder;
    size_t n_ladder_new;
    char **models;              /* model_signature of the models checked (check_model) */
    size_t n_models, models_alloc;
    char **motions;             /* the motions read (check_motion): record, duration, vertical */
    double *motion_s;           /* ... and their seconds of motion, [n_motions] */
    size_t n_motions, motions_alloc;
    char stage[QUEUE_PATH_MAX]; /* jobs/NAME/plan.tmp.XXXXXX: the new job files, until all are written */
    int have_stage;
};

/* The keys of a grid point that leave its model as it is: the grid's axes but the state
 * (in 3D States A and B read the irregularity spectrum) and the params file. */
static const char *const run_only_keys[] = {"record", "pga_g", "pga_gal", "speed_kmh", "duration_s",
                                            "seed", "out", "history", "campaign"};

/* "key=value\n" of every key of the job that can change its model, in the job's order. */
static char *model_signature(const struct kvfile *kv)
{
    size_t n = 1;
    for (size_t i = 0; i < kv->count; i++)
        n += strlen(kv->entries[i].key) + strlen(kv->entries[i].value) + 2;
    char *sig = malloc(n), *at = sig;
    if (!sig)
        return NULL;
    *at = '\0';
    for (size_t i = 0; i < kv->count; i++) {
        size_t k = 0, nk = sizeof run_only_keys / sizeof run_only_keys[0];
        while (k < nk && strcmp(kv->entries[i].key, run_only_keys[k]))
            k++;
        if (k == nk)
            at += sprintf(at, "%s=%s\n", kv->entries[i].key, kv->entries[i].value);
    }
    return sig;
}

/* After bad input in params file 'params': if the campaign derived it (jobs/NAME/params/,
 * held, never written), the vary lines that made it, so the error points at what the
 * user wrote: a oat file's variation by its name, else every variation. */
static void name_variations(const struct plan *p, const char *params)
{
    char dir[600];
    snprintf(dir, sizeof dir, "jobs/%s/params/", p->c.name);
    if (!params || strncmp(params, dir, strlen(dir)))
        return;
    const struct variation_set *vs = &p->c.vary;
    size_t named = 0;
    for (int pass = 0; pass < 2 && !named; pass++)
        for (size_t i = 0; i < vs->count; i++) {
            char tag[300];
            snprintf(tag, sizeof tag, ".%s=", vs->v[i].name);
            if (pass || strstr(params + strlen(dir), tag)) {
                error_input(p->c.path, vs->v[i].line, "vary.%s = %s, %s derives that file (not written)",
                            vs->v[i].name, vs->v[i].low, vs->v[i].high);
                named++;
            }
        }
}

/* The job's model built from its params files (solver_check_params) unless a grid point
 * before it builds the same one. */
static int check_model(struct plan *p, struct job *j)
{
    char *sig = model_signature(&j->keys);
    if (!sig)
        return error_run("out of memory");
    size_t i = 0;
    while (i < p->n_models && strcmp(p->models[i], sig))
        i++;
    int rc = i < p->n_models ? RQ_OK : solver_check_params(j);
    if (rc == RQ_ERR_INPUT)
        name_variations(p, j->params);
    if (rc == RQ_OK && i == p->n_models)
        rc = strlist_push(&p->models, &p->n_models, &p->models_alloc, sig);
    free(sig);
    return rc;
}

/* The job's ground motion read as the run reads it (solver_check_motion) unless a grid
 * point before it reads the same: its record, window and vertical component; *motion_s
 * its seconds of motion. */
static int check_motion(struct plan *p, struct job *j, double *motion_s)
{
    const struct kv_entry *vertical = kvfile_find(&j->keys, "vertical");
    char sig[9000];
    int n = snprintf(sig, sizeof sig, "%s\n%.17g\n%s", j->record ? j->record : "", j->duration_s,
                     vertical ? vertical->value : "");
    if (n < 0 || (size_t)n >= sizeof sig)
        return solver_check_motion(j, motion_s);
    size_t i = 0;
    while (i < p->n_motions && strcmp(p->motions[i], sig))
        i++;
    if (i < p->n_motions) {
        *motion_s = p->motion_s[i];
        return RQ_OK;
    }
    int rc = solver_check_motion(j, motion_s);
    if (rc < 0 || (rc = strlist_push(&p->motions, &p->n_motions, &p->motions_alloc, sig)) < 0)
        return rc;
    double *grown = realloc(p->motion_s, p->motions_alloc * sizeof *grown);
    if (!grown)
        return error_run("out of memory");
    p->motion_s = grown;
    p->motion_s[p->n_motions - 1] = *motion_s;
    return RQ_OK;
}

/* A grid point checked as 'solve' would check it — its common keys, every key of its
 * model known (a misspelt solver.KEY names the campaign's line), its params files'
 * values (check_model), its motion (check_motion) and the run's limits — and its ID. The job takes kv over. */
static int check_job(struct plan *p, struct kvfile *kv, char *id)
{
    struct job j;
    int rc = job_from_keys(&j, kv);
    if (rc == RQ_OK)
        rc = solver_check_keys(&j);
    if (rc == RQ_OK)
        rc = check_model(p, &j);
    double motion_s = NAN;
    if (rc == RQ_OK)
        rc = check_motion(p, &j, &motion_s);
    if (rc == RQ_OK)
        rc = solver_check_limits(&j, motion_s);
    if (rc == RQ_OK)
        memcpy(id, j.id, 17);
    job_release(&j);
    return rc;
}

/* "record=sine:5:2 pga_g=0.05 ..." for the dry-run lines. */
static void describe(const struct kvfile *kv, char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (size_t i = 1; i < kv->count && n < size; i++)
        n += (size_t)snprintf(buf + n, size - n, "%s%s=%s", n ? " " : "", kv->entries[i].key,
                              kv->entries[i].value);
}

static const char *dry_reason(struct plan *p, const char *id, char *buf, size_t size)
{
    int where = p->have_queue ? queue_where(&p->q, id) : -1;
    const struct journal_job *jj = p->have_queue ? journal_find(&p->js, id) : NULL;
    if (where == QUEUE_STALE && jj && jj->done && queue_has_result(&p->q, id))
        return "done (back from stale/)";
    if (where < 0 || where == QUEUE_STALE)
        return "will run (new)";
    if (where == QUEUE_DONE)
        return queue_has_result(&p->q, id) ? "done" : "will run (output missing)";
    if (where == QUEUE_RUNNING)
        return queue_job_busy(&p->q, id) ? "running now" : "will run (interrupted)";
    if (jj && jj->failures && where == QUEUE_FAILED) {
        snprintf(buf, size, "will run (failed %d time%s: %s)", jj->failures,
                 jj->failures == 1 ? "" : "s", jj->reason);
        return buf;
    }
    if (jj && jj->interrupted)
        return "will run (interrupted)";
    if (jj && jj->failures) {
        snprintf(buf, size, "will run (failed %d time%s)", jj->failures, jj->failures == 1 ? "" : "s");
        return buf;
    }
    return where == QUEUE_PENDING ? "will run (pending)" : "will run (new)";
}

/* Put a job that is back in the grid from stale/ into pending/ (or done/). */
static int revive(struct plan *p, const char *id)
{
    struct queue_job j;
    int rc = queue_job_lock(&p->q, id, &j);
    if (rc != 0)
        return rc < 0 ? rc : RQ_OK;
    const struct journal_job *jj = journal_find(&p->js, id);
    int done = jj && jj->done && queue_has_result(&p->q, id);
    if (j.state == QUEUE_STALE)
        rc = queue_job_move(&p->q, &j, done ? QUEUE_DONE : QUEUE_PENDING);
    queue_job_unlock(&j);
    p->n_revived++;
    p->n_done += (size_t)done;
    return rc;
}

static int add_job(struct plan *p, size_t k, int dry_run)
{
    struct kvfile kv;
    char header[512], why[300], desc[1024];
    int rc = campaign_job(&p->c, k, &kv);
    if (rc < 0)
        return rc;
    const char *id = p->ids[k];
    int where = p->have_queue ? queue_where(&p->q, id) : -1;
    if (dry_run) {
        describe(&kv, desc, sizeof desc);
        printf("%s  %-24s  %s\n", id, dry_reason(p, id, why, sizeof why), desc);
    } else if (where < 0) {
        size_t len = 0;
        char *text = kvfile_format(&kv, &len);
        int hn = snprintf(header, sizeof header, "# job of campaign %s (%s)\n", p->c.name, p->c.path);
        char *file = text ? malloc((size_t)hn + len + 1) : NULL;
        if (!file) {
            free(text);
            rc = error_run("out of memory");
            goto done;
        }
        memcpy(file, header, (size_t)hn);
        memcpy(file + hn, text, len + 1);
        char path[QUEUE_PATH_MAX + 32];
        snprintf(path, sizeof path, "%s/%s.job", p->stage, id);
        rc = textfile_write_atomic(path, file, (size_t)hn + len);
        free(file);
        free(text);
        p->n_new++;
    } else if (where == QUEUE_STALE) {
        rc = revive(p, id);
    } else {
        p->n_queued++;
        p->n_done += where == QUEUE_DONE;
    }
done:
    kvfile_release(&kv);
    return rc;
}

static int cmp_id(const void *a, const void *b) { return strcmp(a, b); }

/* The grid's curves (its jobs' IDs without the PGA) into p->curves, sorted and unique:
 * the curves whose refinements (reduce --refine) are still the campaign's. */
static int compute_curves(struct plan *p)
{
    int rc = RQ_OK;
    p->curves = malloc((p->c.n_jobs ? p->c.n_jobs : 1) * sizeof *p->curves);
    if (!p->curves)
        return error_run("out of memory");
    for (size_t k = 0; k < p->c.n_jobs && rc == RQ_OK; k++) {
        struct kvfile kv;
        if ((rc = campaign_job(&p->c, k, &kv)) < 0)
            return rc;
        rc = job_curve_id_of_keys(&kv, p->curves[k]);
        kvfile_release(&kv);
    }
    qsort(p->curves, p->c.n_jobs, sizeof p->curves[0], cmp_id);
    p->n_curves = 0;
    for (size_t k = 0; k < p->c.n_jobs; k++)
        if (!p->n_curves || strcmp(p->curves[k], p->curves[p->n_curves - 1]))
            memmove(p->curves[p->n_curves++], p->curves[k], 17);
    return rc;
}

/* Every grid point's ID (its parameter file read) into p->ids, in grid order: all the
 * input is checked before anything is written. */
static int compute_ids(struct plan *p)
{
    int rc = RQ_OK;
    for (size_t k = 0; k < p->c.n_jobs && rc == RQ_OK; k++) {
        struct kvfile kv;
        if ((rc = campaign_job(&p->c, k, &kv)) < 0)
            return rc;
        kv.unknown_prefix = "solver.";  /* the only keys a campaign does not check itself */
        rc = check_job(p, &kv, p->ids[k]);
        kvfile_release(&kv);
    }
    if (rc < 0 || (rc = compute_curves(p)) < 0)
        return rc;
    char (*sorted)[17] = malloc((p->c.n_jobs ? p->c.n_jobs : 1) * sizeof *sorted);
    if (!sorted)
        return error_run("out of memory");
    memcpy(sorted, p->ids, p->c.n_jobs * sizeof *sorted);
    qsort(sorted, p->c.n_jobs, sizeof sorted[0], cmp_id);
    for (size_t k = 1; k < p->c.n_jobs && rc == RQ_OK; k++)
        if (!strcmp(sorted[k], sorted[k - 1]))
            rc = error_input(p->c.path, 0, "two grid points make the same job %s", sorted[k]);
    free(sorted);
    return rc;
}

/* Remove the leftovers of plans that were killed: jobs/NAME/plan.tmp.* and their files
 * (under the campaign lock, so no other plan is writing one). */
static void stage_clean(const struct plan *p)
{
    DIR *d = opendir(p->q.dir);
    struct dirent *e;
    if (!d)
        return;
    while ((e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, "plan.tmp.", 9) != 0)
            continue;
        int fd = openat(dirfd(d), e->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        DIR *s = fd >= 0 ? fdopendir(fd) : NULL;
        struct dirent *f;
        while (s && (f = readdir(s)) != NULL)
            if (strcmp(f->d_name, ".") && strcmp(f->d_name, ".."))
                unlinkat(fd, f->d_name, 0);
        if (s)
            closedir(s);
        else if (fd >= 0)
            close(fd);
        unlinkat(dirfd(d), e->d_name, AT_REMOVEDIR);
    }
    closedir(d);
}

static int stage_open(struct plan *p)
{
    stage_clean(p);
    snprintf(p->stage, sizeof p->stage, "%s/plan.tmp.XXXXXX", p->q.dir);
    if (!mkdtemp(p->stage))
        return error_run("cannot create %s: %s", p->stage, strerror(errno));
    p->have_stage = 1;
    return RQ_OK;
}

/* The staged job files into pending/, then the stage removed. */
static int stage_commit(struct plan *p)
{
    int rc = RQ_OK, fd = open(p->stage, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    DIR *d = fd >= 0 ? fdopendir(fd) : NULL;
    struct dirent *e;
    if (!d) {
        if (fd >= 0)
            close(fd);
        return error_run("cannot read %s: %s", p->stage, strerror(errno));
    }
    while (rc == RQ_OK && (e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        if (renameat(fd, e->d_name, p->q.state_fd[QUEUE_PENDING], e->d_name) != 0)
            rc = error_run("cannot move %s/%s to pending/: %s", p->stage, e->d_name, strerror(errno));
    }
    closedir(d);
    p->q.dirty |= 1u << QUEUE_PENDING;
    if (rc == RQ_OK)
        rc = queue_sync(&p->q);
    if (rc == RQ_OK && rmdir(p->stage) != 0)
        rc = error_run("cannot remove %s: %s", p->stage, strerror(errno));
    if (rc == RQ_OK)
        p->have_stage = 0;
    return rc;
}

/* Jobs in the queue that the grid no longer has. */
/* Is queued job id (in state st) a refinement of one of the grid's curves (reduce
 * --refine's job file, refine.h's REFINE_JOB_HEADER, on a curve the grid still has)? A
 * level the grid itself no longer lists is stale like any other. */
static int is_refinement(struct plan *p, enum queue_state st, const char *id, int *on)
{
    char path[QUEUE_PATH_MAX], curve[17], *text = NULL;
    size_t len = 0, hl = strlen(REFINE_JOB_HEADER);
    struct kvfile kv = {0};
    *on = 0;
    int rc = textfile_read(queue_job_path(&p->q, st, id, path), &text, &len, TEXTFILE_MAX_SMALL);
    if (rc == RQ_OK && len > hl && !memcmp(text, REFINE_JOB_HEADER, hl) &&
        kvfile_parse(&kv, path, text, len) == RQ_OK && job_curve_id_of_keys(&kv, curve) == RQ_OK)
        *on = bsearch(curve, p->curves, p->n_curves, sizeof p->curves[0], cmp_id) != NULL;
    kvfile_release(&kv);
    free(text);
    return rc == RQ_ERR_INPUT ? RQ_OK : rc;   /* a job file unread is not the campaign's */
}

/* Refinement jobs in stale/ on a curve the campaign has again (it went back to an
 * earlier grid) return with it, as its grid and ladder jobs do; else the next --refine
 * stopped at them. */
static int revive_refinements(struct plan *p, int dry_run)
{
    struct queue_ids ids;
    int rc = queue_list(&p->q, QUEUE_STALE, &ids), on = 0;
    if (rc < 0)
        return rc;
    size_t revived = p->n_revived, done = p->n_done, back = 0;
    for (size_t i = 0; i < ids.count && rc == RQ_OK; i++)
        if ((rc = is_refinement(p, QUEUE_STALE, ids.id[i], &on)) == RQ_OK && on) {
            back++;
            if (!dry_run)
                rc = revive(p, ids.id[i]);
        }
    queue_ids_release(&ids);
    p->n_revived = revived;     /* not the grid's: counted apart */
    p->n_done = done;
    if (back)
        printf("%zu refinement job%s (reduce --refine) of the campaign's curves %s from stale/\n",
               back, back == 1 ? "" : "s", dry_run ? "would come back" : "back");
    return rc;
}

/* Jobs in the queue that are no longer the campaign's (neither the grid's, the ladder's
 * nor a refinement of a curve it still has: a key, a level, a parameter file or a record
 * changed) move to stale/, so that reduce never reads their results beside the new ones
 * (keeping them there was plan's default before 0.4: an edited duration_s put the old
 * runs' numbers in the curves); their results stay, and a later plan that takes them back
 * revives them. Running jobs stay (the next plan moves them). */
static int report_stale(struct plan *p, int dry_run)
{
    static const enum queue_state states[] = {QUEUE_PENDING, QUEUE_RUNNING, QUEUE_DONE, QUEUE_FAILED};
    int rc = revive_refinements(p, dry_run);
    for (size_t s = 0; s < sizeof states / sizeof states[0] && rc == RQ_OK; s++) {
        struct queue_ids ids;
        int on = 0;
        if ((rc = queue_list(&p->q, states[s], &ids)) < 0)
            return rc;
        for (size_t i = 0; i < ids.count && rc == RQ_OK; i++) {
            if (bsearch(ids.id[i], p->ids, p->n_ids, sizeof p->ids[0], cmp_id))
                continue;
            if ((rc = is_refinement(p, states[s], ids.id[i], &on)) < 0 || on)
                continue;
            int moved = 0;
            if (!dry_run && states[s] != QUEUE_RUNNING) {
                struct queue_job j;
                if (queue_job_lock(&p->q, ids.id[i], &j) == 0) {
                    moved = j.state == (int)states[s] && queue_job_move(&p->q, &j, QUEUE_STALE) == 0;
                    queue_job_unlock(&j);
                }
            }
            char path[QUEUE_PATH_MAX], label[512];
            job_label_file(queue_job_path(&p->q, moved ? QUEUE_STALE : states[s], ids.id[i], path),
                           label, sizeof label);
            printf("stale %s %s (%s%s): no longer in %s\n", ids.id[i], label, queue_state_names[states[s]],
                   moved ? ", moved to stale/" : dry_run ? ", would move to stale/" : ", running: the "
                   "next plan moves it", p->c.path);
        }
        queue_ids_release(&ids);
    }
    return rc;
}

static size_t count_queued(const struct ladder_plan *l)
{
    size_t n = 0;
    for (size_t i = 0; i < l->count; i++)
        n += l->jobs[i].where >= 0 && l->jobs[i].where != QUEUE_STALE;
    return n;
}

/* The ladder's levels (ladder.h): campaign jobs beside the grid's. */
static int plan_ladder(struct plan *p, int dry_run)
{
    struct ladder_plan *l = &p->ladder;
    int rc = ladder_expand(&p->c, p->have_queue ? &p->q : NULL, l);
    if (rc < 0)
        return rc;
    if (!p->c.extend.on)
        return dry_run ? RQ_OK : ladder_record(&p->c, &p->q);
    char (*ids)[17] = realloc(p->ids, (p->c.n_jobs + l->count + 1) * sizeof *ids);
    if (!ids)
        return error_run("out of memory");
    p->ids = ids;
    for (size_t i = 0; i < l->count && rc == RQ_OK; i++) {
        const struct ladder_job *j = &l->jobs[i];
        char why[300], desc[1024];
        memcpy(p->ids[p->n_ids++], j->id, 17);
        if (dry_run) {
            describe(&j->keys, desc, sizeof desc);
            const char *reason = dry_reason(p, j->id, why, sizeof why);
            printf("%s  %-24s  %s  (%s)\n", j->id, reason, desc, j->why);
        } else if (j->where == QUEUE_STALE) {
            rc = revive(p, j->id);
        } else if (j->where >= 0) {
            p->n_queued++;
            p->n_done += j->where == QUEUE_DONE;
        }
    }
    if (rc == RQ_OK && !dry_run)
        rc = ladder_queue(&p->c, &p->q, l, &p->n_ladder_new);
    if (rc == RQ_OK && !dry_run)
        rc = ladder_record(&p->c, &p->q);
    return rc;
}

static int plan_run(struct plan *p, const char *path, int dry_run)
{
    char jpath[QUEUE_PATH_MAX];
    int rc = campaign_load(&p->c, path);
    if (rc < 0)
        return rc;
    p->ids = calloc(p->c.n_jobs ? p->c.n_jobs : 1, sizeof *p->ids);
    if (!p->ids)
        return error_run("out of memory");
    if ((rc = compute_ids(p)) < 0 || (!dry_run && (rc = textfile_flush_held()) < 0))
        return rc;   /* (a real plan writes the derived files once every grid point holds) */
    char probe[QUEUE_PATH_MAX];
    snprintf(probe, sizeof probe, "jobs/%s/queue", p->c.name);
    if (!dry_run || access(probe, F_OK) == 0) {
        if ((rc = queue_open(&p->q, p->c.name, !dry_run)) < 0)
            return rc;
        if (!dry_run && (rc = project_record(p->q.dir)) < 0)
            return rc;
        p->have_queue = 1;
        if ((rc = journal_read(queue_file(&p->q, "journal", jpath), &p->js)) < 0)
            return rc;
    }
    if (!dry_run && (rc = queue_lock(&p->q, 0)) != 0)
        return rc < 0 ? rc : error_run("campaign %s is being run (see %s/runner); plan it again"
                                       " when the runner has ended", p->c.name, p->q.dir);
    p->n_ids = p->c.n_jobs;
    if (!dry_run && (rc = stage_open(p)) < 0)
        return rc;
    for (size_t k = 0; k < p->c.n_jobs && rc == RQ_OK; k++)
        rc = add_job(p, k, dry_run);
    if (rc == RQ_OK && !dry_run)
        rc = stage_commit(p);
    if (rc < 0 || (rc = plan_ladder(p, dry_run)) < 0)
        return rc;
    qsort(p->ids, p->n_ids, sizeof p->ids[0], cmp_id);
    if (p->have_queue && (rc = report_stale(p, dry_run)) < 0)
        return rc;
    if (!dry_run)
        printf("plan %s: %zu jobs: %zu new, %zu already queued (%zu done)%s -> %s/queue/pending/\n",
               p->c.name, p->n_ids, p->n_new + p->n_ladder_new, p->n_queued + p->n_revived,
               p->n_done, p->n_revived ? ", some back from stale/" : "", p->q.dir);
    if (p->c.extend.on) {
        const struct ladder_plan *l = &p->ladder;
        printf("ladder %s (%s >= %g up to %g g): %zu levels beyond the grid, %zu %s; %zu curves:"
               " %zu reached, %zu derailed, %zu at the cap, %zu waiting for results, %zu"
               " failed\n", p->c.name, p->c.extend.index, p->c.extend.limit, p->c.extend.cap_g,
               l->count, dry_run ? l->count - count_queued(l) : p->n_ladder_new,
               dry_run ? "would be added" : "added", l->curves, l->reached, l->derailed,
               l->capped, l->waiting, l->failed);
    }
    return RQ_OK;
}

enum { OPT_PRUNE = CLI_LONG };

static const struct cli_option plan_options[] = {
    {"dry-run", 'n', NULL}, {"prune", OPT_PRUNE, NULL}, {0}};

int cmd_plan(int argc, char **argv)
{
    const char *arg;
    int dry_run = 0, opt;
    struct cli c;
    cli_init(&c, "plan", plan_usage, plan_options, argc, argv);
    while ((opt = cli_next(&c, &arg)) > CLI_HELP) {
        if (opt == 'n')
            dry_run = 1;
        /* --prune: what plan does since 0.4 (accepted for scripts) */
    }
    int rc = cli_finish(&c, opt, 1, 1, "campaign file");
    if (rc != RQ_OK)
        return rc;
    struct plan p;
    memset(&p, 0, sizeof p);
    char path[PROJECT_PATH_MAX], before[PROJECT_PATH_MAX], after[PROJECT_PATH_MAX];
    int moved = getcwd(before, sizeof before) != NULL;
    rc = project_enter_campaign(c.args[0], path, sizeof path);
    moved = moved && rc == RQ_OK && getcwd(after, sizeof after) && strcmp(before, after) != 0;
    if (rc == RQ_OK)
        textfile_hold_writes();   /* what the campaign derives stays in memory until checked */
    if (rc == RQ_OK)
        rc = plan_run(&p, path, dry_run);
    /* plan works in the campaign's project: the FILE:LINE of its messages is there */
    if (rc == RQ_ERR_INPUT && moved)
        fprintf(stderr, "railquake: note: the file names above are relative to the project directory %s\n",
                after);
    textfile_release_held();
    if (p.have_stage)       /* a failed plan queues nothing of its grid */
        stage_clean(&p);
    free(p.ids);
    free(p.curves);
    for (size_t i = 0; i < p.n_models; i++)
        free(p.models[i]);
    free(p.models);
    for (size_t i = 0; i < p.n_motions; i++)
        free(p.motions[i]);
    free(p.motions);
    free(p.motion_s);
    ladder_plan_release(&p.ladder);
    journal_summary_release(&p.js);
    if (p.have_queue)
        queue_release(&p.q);
    campaign_release(&p.c);
    return rc;
}
