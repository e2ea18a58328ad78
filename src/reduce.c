/* reduce.c — collect a campaign's job results into one sorted table (reduce.h). */
#include "reduce.h"
#include "csv.h"
#include "error.h"
#include "job.h"
#include "kvfile.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>

/* Columns a result file must have: the reducer's keys and the indices it reduces. */
static const char *const required_columns[] = {
    "job_id", "model", "state", "record", "max_qp", "max_unloading",
};

int reduce_add(struct reduce_set *s, const struct reduce_row *row)
{
    if (s->count == s->alloc) {
        size_t n = s->alloc ? 2 * s->alloc : 64;
        struct reduce_row *p = realloc(s->rows, n * sizeof *p);
        if (!p)
            return error_run("out of memory collecting results");
        s->rows = p;
        s->alloc = n;
    }
    s->rows[s->count++] = *row;
    return RQ_OK;
}

void reduce_release(struct reduce_set *s)
{
    free(s->rows);
    free(s->missing);
    memset(s, 0, sizeof *s);
}

static int name_cmp(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void free_names(char **names, size_t n)
{
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
}

/* Entries of dir whose name ends with suffix (NULL: subdirectories), sorted. */
static int list_dir(const char *dir, const char *suffix, char ***out, size_t *count)
{
    *out = NULL;
    *count = 0;
    DIR *d = opendir(dir);
    if (!d)
        return error_input(dir, 0, "cannot open directory: %s", strerror(errno));
    char **names = NULL;
    size_t n = 0, cap = 0;
    int rc = RQ_OK;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (e->d_name[0] == '.')
            continue;
        if (suffix) {
            size_t sl = strlen(suffix);
            if (len <= sl || strcmp(e->d_name + len - sl, suffix) != 0)
                continue;
        } else {
            char path[4096];
            struct stat st;
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
                continue;
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            char **p = realloc(names, cap * sizeof *p);
            if (!p) {
                rc = error_run("out of memory listing %s", dir);
                goto fail;
            }
            names = p;
        }
        names[n] = strdup(e->d_name);
        if (!names[n]) {
            rc = error_run("out of memory listing %s", dir);
            goto fail;
        }
        n++;
    }
    closedir(d);
    if (n)
        qsort(names, n, sizeof *names, name_cmp);
    *out = names;
    *count = n;
    return RQ_OK;
fail:
    closedir(d);
    free_names(names, n);
    return rc;
}

/* One result file: header + exactly one peaks row whose job_id is the file's stem. */
static int read_result(const char *path, const char *stem, struct reduce_row *row)
{
    struct csv_table t;
    int rc = csv_read(&t, path);
    if (rc < 0)
        return rc;
    for (size_t k = 0; k < sizeof required_columns / sizeof required_columns[0]; k++)
        if (csv_column(&t, required_columns[k]) < 0) {
            rc = error_input(path, 1, "missing column '%s' (not a peaks file)",
                             required_columns[k]);
            goto done;
        }
    if (csv_column(&t, "pga_gal") < 0 && csv_column(&t, "pga_g") < 0) {
        rc = error_input(path, 1, "missing column 'pga_gal' (or 'pga_g')");
        goto done;
    }
    if (t.rows == 0) {
        rc = error_input(path, 1, "no peaks row after the header");
        goto done;
    }
    if (t.rows > 1) {
        rc = error_input(path, t.row_line[1], "more than one peaks row (a result file holds one job)");
        goto done;
    }
    memset(row, 0, sizeof *row);
    rc = peaks_from_csv_row(&row->p, &t, 0);
    if (rc < 0)
        goto done;
    /* the job file, when the queue has it, names them again (read_job_keys) */
    row->identity_known = peaks_identity_from_csv_row(&t, 0, row->params, sizeof row->params,
                                                      row->seed, sizeof row->seed, row->options,
                                                      sizeof row->options);
    long line = t.row_line[0];
    struct peaks *p = &row->p;
    if (strcmp(p->job_id, stem) != 0) {
        rc = error_input(path, line, "job_id '%s' is not the file's name '%s'", p->job_id, stem);
        goto done;
    }
    if (strcmp(p->state, "A") && strcmp(p->state, "B") && strcmp(p->state, "C")) {
        rc = error_input(path, line, "state '%s' is not A, B or C", p->state);
        goto done;
    }
    if (!p->record[0] && strcmp(p->state, "B") != 0) {
        rc = error_input(path, line, "empty record in a state %s row", p->state);
        goto done;
    }
    if (isnan(p->pga_gal) && !isnan(p->pga_g))
        p->pga_gal = p->pga_g * REDUCE_GAL_PER_G;
    else if (isnan(p->pga_g) && !isnan(p->pga_gal))
        p->pga_g = p->pga_gal / REDUCE_GAL_PER_G;
    if (strcmp(p->state, "B") != 0 && (isnan(p->pga_gal) || p->pga_gal < 0)) {
        rc = error_input(path, line, "state %s row without a PGA >= 0", p->state);
        goto done;
    }
    if (isnan(p->speed_kmh))
        p->speed_kmh = 0.0; /* a stationary job may leave speed empty */
    rc = RQ_OK;
done:
    csv_release(&t);
    return rc;
}

/* params and seed from queue_dir/SUB/ID.job, the first SUB that has it: *found = 1,
 * or 2 when that is stale/ (a job no longer in the campaign), 0 when none has it. */
static int read_job_keys(struct reduce_row *row, const char *queue_dir, char **subs, size_t nsubs,
                         int *found)
{
    *found = 0;
    for (size_t i = 0; i < nsubs; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s/%s.job", queue_dir, subs[i], row->p.job_id);
        struct stat st;
        if (stat(path, &st) != 0)
            continue;
        struct kvfile kv = {0};
        int rc = kvfile_read(&kv, path);
        if (rc < 0)
            return rc;
        const char *v = "";
        kvfile_get_string(&kv, "params", &v, 0);
        snprintf(row->params, sizeof row->params, "%s", v);
        v = "";
        kvfile_get_string(&kv, "seed", &v, 0);
        snprintf(row->seed, sizeof row->seed, "%s", v);
        rc = job_options(&kv, path, row->options, sizeof row->options);
        /* its inputs as they are now (a params file, a manifest) give the ID it was
         * planned under, or the result is of inputs since edited (s->inputs_changed) */
        char id[17];
        const struct kv_entry *pf = kvfile_find(&kv, "params");
        if (rc == RQ_OK && pf && access(pf->value, R_OK) != 0)
            row->inputs_changed = 1;    /* its params file is gone */
        else if (rc == RQ_OK)
            row->inputs_changed = job_id_of_keys(&kv, id) == RQ_OK && strcmp(id, row->p.job_id);
        kvfile_release(&kv);
        if (rc < 0)
            return rc;
        *found = strcmp(subs[i], "stale") ? 1 : 2;
        row->identity_known = 1;
        return RQ_OK;
    }
    return RQ_OK;
}

/* The grid points of the jobs without a result (failed, or not run yet). */
struct queued {
    struct reduce_row *rows;
    size_t count, alloc;
};

static int push_row(struct reduce_row **rows, size_t *count, size_t *alloc, const struct reduce_row *r)
{
    if (*count == *alloc) {
        size_t na = *alloc ? 2 * *alloc : 16;
        struct reduce_row *m = realloc(*rows, na * sizeof *m);
        if (!m)
            return error_run("out of memory");
        *rows = m;
        *alloc = na;
    }
    (*rows)[(*count)++] = *r;
    return RQ_OK;
}

/* The grid point of a job file that has no result (failed, or not run yet) into q, and
 * into s->missing when it is a State C level (States A, B, no PGA are not levels of a
 * curve). */
static int add_missing(struct reduce_set *s, struct queued *q, const char *path)
{
    struct kvfile kv = {0};
    struct reduce_row row;
    memset(&row, 0, sizeof row);
    int rc = kvfile_read(&kv, path);
    if (rc < 0)
        return rc;
    const char *model = "", *state = NULL, *record = "", *params = NULL;
    double pga_g = NAN, pga_gal = NAN;
    kvfile_get_string(&kv, "model", &model, 0);
    kvfile_get_string(&kv, "state", &state, 0);
    kvfile_get_string(&kv, "record", &record, 0);
    kvfile_get_string(&kv, "params", &params, 0);
    const char *seed = NULL;
    kvfile_get_string(&kv, "seed", &seed, 0);
    row.p.speed_kmh = 0.0;
    if ((rc = kvfile_get_double(&kv, "pga_g", &pga_g, 0)) < 0 ||
        (rc = kvfile_get_double(&kv, "pga_gal", &pga_gal, 0)) < 0 ||
        (rc = kvfile_get_double(&kv, "speed_kmh", &row.p.speed_kmh, 0)) < 0 ||
        (rc = job_options(&kv, path, row.options, sizeof row.options)) < 0)
        goto done;
    snprintf(row.p.model, sizeof row.p.model, "%s", model);
    snprintf(row.p.state, sizeof row.p.state, "%s", state ? state : "C");   /* 2D: State C */
    snprintf(row.p.record, sizeof row.p.record, "%s", record);
    snprintf(row.params, sizeof row.params, "%s", params ? params : "");
    snprintf(row.seed, sizeof row.seed, "%s", seed ? seed : "");
    row.identity_known = 1;
    const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    snprintf(row.p.job_id, sizeof row.p.job_id, "%.*s", (int)strcspn(base, "."), base);
    row.p.pga_gal = !isnan(pga_gal) ? pga_gal : pga_g * REDUCE_GAL_PER_G;
    s->queued_a += !strcmp(row.p.state, "A");
    s->queued_b += !strcmp(row.p.state, "B");
    rc = push_row(&q->rows, &q->count, &q->alloc, &row);
    if (rc == RQ_OK && !strcmp(row.p.state, "C") && !isnan(row.p.pga_gal))
        rc = push_row(&s->missing, &s->n_missing, &s->missing_alloc, &row);
done:
    kvfile_release(&kv);
    return rc;
}

/* The same grid point: set, record, state, speed, PGA and seed (the job's ID aside). */
static int same_point(const struct reduce_row *a, const struct reduce_row *b)
{
    /* the numbers first: most pairs differ there (a campaign half run compares every
     * result with every job still queued) */
    return (a->p.pga_gal == b->p.pga_gal || (isnan(a->p.pga_gal) && isnan(b->p.pga_gal))) &&
           a->p.speed_kmh == b->p.speed_kmh && !strcmp(a->p.state, b->p.state) &&
           !strcmp(a->seed, b->seed) && reduce_same_curve(a, b);
}

/* Results whose grid point a queued job of another ID holds: the campaign was planned
 * again after their inputs changed (a manifest's cut, a params file; plan keeps the old
 * job in done/ without --prune), so they are not this campaign's and are left out: the
 * level shows as missing until the new job runs, never an old number in its place. */
static void drop_replaced(struct reduce_set *s, const struct queued *q)
{
    size_t kept = 0;
    for (size_t i = 0; i < s->count; i++) {
        int old = 0;
        for (size_t k = 0; k < q->count && !old; k++)
            old = same_point(&s->rows[i], &q->rows[k]) && strcmp(s->rows[i].p.job_id, q->rows[k].p.job_id);
        if (old)
            s->replaced++;
        else
            s->rows[kept++] = s->rows[i];
    }
    s->count = kept;
}

/* An ID of the versions before 'j' IDs: 16 lowercase hex digits. */
static int is_old_id(const char *s)
{
    size_t n = strspn(s, "0123456789abcdef");
    return n == 16 && s[n] == '\0';
}

int reduce_collect(struct reduce_set *s, const char *jobs_dir, const char *queue_dir)
{
    char **files = NULL, **subs = NULL;
    size_t nfiles = 0, nsubs = 0;
    struct reduce_set got = {0};
    struct queued q = {0};
    int rc = list_dir(jobs_dir, ".csv", &files, &nfiles);
    if (rc < 0)
        goto fail;
    struct stat st;
    if (queue_dir && stat(queue_dir, &st) == 0 && S_ISDIR(st.st_mode)) {
        rc = list_dir(queue_dir, NULL, &subs, &nsubs);
        if (rc < 0)
            goto fail;
    }
    for (size_t i = 0; i < nfiles; i++) {
        char path[4096], stem[256];
        struct reduce_row row;
        snprintf(path, sizeof path, "%s/%s", jobs_dir, files[i]);
        snprintf(stem, sizeof stem, "%.*s", (int)(strlen(files[i]) - 4), files[i]);
        if (is_old_id(stem)) {
            /* an all-hex ID of an older version: the job was planned anew under its
             * 'j' ID, so this result would count twice */
            got.old_ids++;
            continue;
        }
        rc = read_result(path, stem, &row);
        if (rc < 0)
            goto fail;
        int found = 0;
        if (nsubs) {
            rc = read_job_keys(&row, queue_dir, subs, nsubs, &found);
            if (rc < 0)
                goto fail;
        }
        if (found == 2) {
            got.stale++;
            continue;
        }
        got.with_job_file += (size_t)found;
        got.inputs_changed += (size_t)row.inputs_changed;
        rc = reduce_add(&got, &row);
        if (rc < 0)
            goto fail;
    }
    /* jobs without a result yet: failed, or not run (yet) */
    for (size_t i = 0; i < nsubs; i++) {
        int failed = !strcmp(subs[i], "failed");
        if (!failed && strcmp(subs[i], "pending") && strcmp(subs[i], "running"))
            continue;
        char dir[4096], **jobs = NULL;
        size_t njobs = 0;
        snprintf(dir, sizeof dir, "%s/%s", queue_dir, subs[i]);
        rc = list_dir(dir, ".job", &jobs, &njobs);
        if (rc < 0)
            goto fail;
        for (size_t k = 0; k < njobs && rc == RQ_OK; k++) {
            char path[4200];
            snprintf(path, sizeof path, "%s/%s", dir, jobs[k]);
            rc = add_missing(&got, &q, path);
        }
        free_names(jobs, njobs);
        if (rc < 0)
            goto fail;
        if (failed)
            got.queue_failed += njobs;
        else
            got.queue_unfinished += njobs;
    }
    drop_replaced(&got, &q);
    free(q.rows);
    free_names(files, nfiles);
    free_names(subs, nsubs);
    *s = got;
    return RQ_OK;
fail:
    free(q.rows);
    free_names(files, nfiles);
    free_names(subs, nsubs);
    reduce_release(&got);
    return rc;
}

/* NaN sorts first, so a row without a speed or PGA does not break the order. */
static int num_cmp(double a, double b)
{
    if (isnan(a) || isnan(b))
        return isnan(b) - isnan(a);
    return (a > b) - (a < b);
}

int reduce_row_cmp(const struct reduce_row *a, const struct reduce_row *b)
{
    int c = strcmp(a->p.record, b->p.record);
    if (c == 0)
        c = strcmp(a->p.state, b->p.state);
    if (c == 0)
        c = num_cmp(a->p.speed_kmh, b->p.speed_kmh);
    if (c == 0)
        c = num_cmp(a->p.pga_gal, b->p.pga_gal);
    if (c == 0)
        c = strcmp(a->p.model, b->p.model);
    if (c == 0)
        c = strcmp(a->params, b->params);
    if (c == 0)
        c = strcmp(a->options, b->options);
    if (c == 0)
        c = strcmp(a->seed, b->seed);
    if (c == 0)
        c = strcmp(a->p.job_id, b->p.job_id);
    return c;
}

static int row_qsort_cmp(const void *a, const void *b) { return reduce_row_cmp(a, b); }

void reduce_sort(struct reduce_set *s)
{
    if (s->count > 1)
        qsort(s->rows, s->count, sizeof *s->rows, row_qsort_cmp);
}

/* Everything that names a job but its ID: two results equal in all of it are one job
 * planned twice from inputs that changed (a params or record file edited between two
 * plans gives the same job new ID). */
static int same_job(const struct reduce_row *a, const struct reduce_row *b)
{
    return !strcmp(a->p.record, b->p.record) && !strcmp(a->p.state, b->p.state) &&
           !num_cmp(a->p.speed_kmh, b->p.speed_kmh) && !num_cmp(a->p.pga_g, b->p.pga_g) &&
           !num_cmp(a->p.duration_s, b->p.duration_s) && !strcmp(a->p.model, b->p.model) &&
           !strcmp(a->params, b->params) && !strcmp(a->options, b->options) &&
           !strcmp(a->seed, b->seed);
}

int reduce_check_unique(const struct reduce_set *s, const char *jobs_dir)
{
    for (size_t i = 1; i < s->count; i++) {
        const struct reduce_row *a = &s->rows[i - 1], *b = &s->rows[i];
        if (same_job(a, b) && !(a->identity_known && b->identity_known))
            return error_input(jobs_dir, 0, "results %s and %s cannot be told apart: their job "
                               "files are not in the campaign's queue and their result files, "
                               "written before version 0.5, do not name their params, seed and "
                               "solver options; reduce the campaign from its project ('railquake "
                               "reduce NAME' there)", a->p.job_id, b->p.job_id);
        if (same_job(a, b))
            return error_input(jobs_dir, 0, "results %s and %s are the same job (%s, %s, %g g%s%s) "
                               "planned from inputs that changed between two plans (the older one put back "
                               "in done/): 'railquake plan' moves it to stale/",
                               a->p.job_id, b->p.job_id, a->p.record, a->params[0] ? a->params : "default params",
                               a->p.pga_g, a->options[0] ? ", " : "", a->options);
    }
    return RQ_OK;
}

int reduce_set_cmp(const struct reduce_row *a, const struct reduce_row *b)
{
    int c = strcmp(a->p.model, b->p.model);
    if (c == 0)
        c = strcmp(a->params, b->params);
    return c ? c : strcmp(a->options, b->options);
}

int reduce_same_curve(const struct reduce_row *a, const struct reduce_row *b)
{
    return !strcmp(a->p.record, b->p.record) && reduce_set_cmp(a, b) == 0;
}

/* peaks.csv, for people: the identity of the job first (the text columns the solver
 * writes first, then the job file's params, seed and solver options: two rows that
 * differ by an option alone are two vehicles or solvers), then the solver's numbers at
 * REDUCE_PEAKS_DIGITS significant digits (counts exact). The result files keep 10. */
void reduce_write_peaks(const struct reduce_set *s, FILE *fp)
{
    peaks_write_identified_header(fp);
    for (size_t i = 0; i < s->count; i++) {
        const struct reduce_row *r = &s->rows[i];
        struct peaks_identity id = {r->params, r->seed, r->options};
        peaks_write_identified_row(fp, &r->p, &id, 1, REDUCE_PEAKS_DIGITS, 1);
    }
}

/* ---- record manifests --------------------------------------------------------------- */

static void copy_key(const struct kvfile *kv, const char *key, char *out, size_t size)
{
    const char *v = NULL;
    if (kvfile_get_string(kv, key, &v, 0) == 0)
        snprintf(out, size, "%s", v);
}

static int try_manifest(const char *path, struct reduce_record_info *info)
{
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISREG(st.st_mode))
        return 0;
    struct kvfile kv = {0};
    if (kvfile_read(&kv, path) < 0) {
        error_warn("manifest %s unreadable: the report lists its record without it", path);
        kvfile_release(&kv);
        return 0;
    }
    copy_key(&kv, "name", info->label, sizeof info->label);
    copy_key(&kv, "earthquake", info->earthquake, sizeof info->earthquake);
    copy_key(&kv, "station", info->station, sizeof info->station);
    copy_key(&kv, "component", info->component, sizeof info->component);
    copy_key(&kv, "paper_slot", info->paper_slot, sizeof info->paper_slot);
    copy_key(&kv, "match", info->match, sizeof info->match);
    double pga = NAN, cut = NAN;
    if (kvfile_get_double(&kv, "paper_pga_gal", &pga, 0) == 0)
        info->paper_pga_gal = pga;
    if (kvfile_get_double(&kv, "duration_s", &cut, 0) == 0)
        info->cut_s = cut;
    kvfile_release(&kv);
    info->manifest = 1;
    return 1;
}

int reduce_record_synthetic(const char *key)
{
    return !strncmp(key, "sine:", 5) || !strncmp(key, "stochastic:", 11);
}

int reduce_all_synthetic(const struct reduce_set *s)
{
    int any = 0;
    for (size_t i = 0; i < s->count; i++) {
        if (strcmp(s->rows[i].p.state, "C"))
            continue;
        if (!reduce_record_synthetic(s->rows[i].p.record))
            return 0;
        any = 1;
    }
    return any;
}

void reduce_record_info(const char *key, struct reduce_record_info *info)
{
    memset(info, 0, sizeof *info);
    info->paper_pga_gal = info->cut_s = NAN;
    const char *base = strrchr(key, '/');
    base = base ? base + 1 : key;
    size_t len = strlen(base);
    int rec = len > 4 && !strcmp(base + len - 4, ".rec");
    snprintf(info->label, sizeof info->label, "%.*s", (int)(rec ? len - 4 : len), base);
    if (!*key || !rec)
        return;
    if (try_manifest(key, info))
        return;
    const char *env = getenv("RAILQUAKE_RECORDS");
    const char *dirs = env && *env ? env : "records:../shared/records";
    while (*dirs) {
        size_t n = strcspn(dirs, ":");
        char path[4096];
        if (n > 0) {
            snprintf(path, sizeof path, "%.*s/%s", (int)n, dirs, key);
            if (try_manifest(path, info))
                return;
            snprintf(path, sizeof path, "%.*s/%s", (int)n, dirs, base);
            if (try_manifest(path, info))
                return;
        }
        dirs += n;
        if (*dirs == ':')
            dirs++;
    }
}
