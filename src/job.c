/* job.c — job keys, common-key validation, and the job ID hash. */
#include "job.h"
#include "datadir.h"
#include "error.h"
#include "record.h"
#include "record_spec.h"
#include "textfile.h"
#include "version.h"

#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static uint64_t fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211ULL;
    }
    return h;
}

/* Keys that name outputs, not the computation: left out of the ID. */
static int is_output_key(const char *key)
{
    return strcmp(key, "out") == 0 || strcmp(key, "history") == 0;
}

static int cmp_entry(const void *a, const void *b)
{
    const struct kv_entry *x = *(struct kv_entry *const *)a, *y = *(struct kv_entry *const *)b;
    return strcmp(x->key, y->key);
}

/* The SITE of "stochastic:SITE[:SEED]" into out; 0 when spec is not one. */
static int stochastic_site(const char *spec, char *out, size_t size)
{
    if (strncmp(spec, "stochastic:", 11))
        return 0;
    const char *site = spec + 11, *colon = strrchr(site, ':');
    size_t n = colon ? (size_t)(colon - site) : strlen(site);
    if (n == 0 || n >= size)
        return 0;
    memcpy(out, site, n);
    out[n] = 0;
    return 1;
}

/* Hash the content of path into *h; a file that cannot be opened is an error when
 * required, else left out (the motion's reader names it when the job runs). */
static int hash_file(uint64_t *h, const char *path, int required)
{
    char *text = NULL;
    size_t len = 0;
    if (!required && access(path, R_OK) != 0)
        return RQ_OK;
    int rc = textfile_read(path, &text, &len, TEXTFILE_MAX_SMALL);
    if (rc < 0)
        return rc;
    *h = fnv1a(*h, text, len);
    free(text);
    return RQ_OK;
}

int job_compute_id(struct job *job)
{
    uint64_t h = 1469598103934665603ULL;
    h = fnv1a(h, RQ_SOLVER_VERSION, sizeof RQ_SOLVER_VERSION);
    /* the keys whose meaning changed since the solver version (version.h) */
    static const struct { const char *key, *version; } key_versions[] = {RQ_KEY_VERSIONS};
    for (size_t i = 0; i < sizeof key_versions / sizeof key_versions[0]; i++)
        if (kvfile_find(&job->keys, key_versions[i].key))
            h = fnv1a(h, key_versions[i].version, strlen(key_versions[i].version) + 1);
    size_t n = job->keys.count;
    struct kv_entry **sorted = malloc((n ? n : 1) * sizeof *sorted);
    if (!sorted)
        return error_run("out of memory");
    for (size_t i = 0; i < n; i++)
        sorted[i] = &job->keys.entries[i];
    qsort(sorted, n, sizeof *sorted, cmp_entry);
    for (size_t i = 0; i < n; i++) {
        if (is_output_key(sorted[i]->key))
            continue;
        h = fnv1a(h, sorted[i]->key, strlen(sorted[i]->key) + 1);
        h = fnv1a(h, sorted[i]->value, strlen(sorted[i]->value) + 1);
    }
    free(sorted);
    int rc;
    if (job->params && (rc = hash_file(&h, job->params, 1)) < 0)
        return rc;
    /* the motion's own file: a manifest (its cut, units, dt) or a stochastic site; read
     * as given, else beside the program as the run finds it (record.c, stochastic.c), so
     * the same bytes give the same ID wherever they were found (a manifest found only on
     * the search path is not hashed) */
    char site[4096], beside[4200];
    if (job->record && record_spec_is_manifest(job->record) &&
        (rc = hash_file(&h, datadir_find(job->record, beside, sizeof beside), 0)) < 0)
        return rc;
    if (job->record && stochastic_site(job->record, site, sizeof site) &&
        (rc = hash_file(&h, datadir_find(site, beside, sizeof beside), 0)) < 0)
        return rc;
    /* and the vertical component's manifest (solver.h solver_keys_vertical) */
    const struct kv_entry *vertical = kvfile_find(&job->keys, "vertical");
    if (vertical && record_spec_is_manifest(vertical->value) &&
        (rc = hash_file(&h, datadir_find(vertical->value, beside, sizeof beside), 0)) < 0)
        return rc;
    snprintf(job->id, sizeof job->id, "j%015llx", (unsigned long long)(h >> 4));
    return RQ_OK;
}

static const char *key_value(const struct kvfile *kv, const char *key)
{
    const struct kv_entry *e = kvfile_find(kv, key);
    return e ? e->value : NULL;
}

/* "records/elcentro-1940-ns.rec" -> "elcentro-1940-ns": the name without its
 * directory and extension; a motion spec (sine:5:2, stochastic:DIR/site.site:1)
 * keeps its kind and arguments, its file named the same way. */
static size_t short_name(const char *s, char *out, size_t size)
{
    const char *colon = strchr(s, ':'), *arg = colon ? colon + 1 : s;
    const char *slash = strrchr(arg, '/'), *base = slash ? slash + 1 : arg;
    const char *rest = strchr(base, ':'), *stop = rest ? rest : base + strlen(base);
    const char *end = NULL;
    /* an extension is a '.', a letter and letters or digits up to the next ':' (.at2,
     * not the '.5' of 0.5 Hz) */
    for (const char *p = base; p < stop; p++)
        if (*p == '.')
            end = p;
    if (end && !isalpha((unsigned char)end[1]))
        end = NULL;
    for (const char *p = end ? end + 1 : stop; p < stop; p++)
        if (!isalnum((unsigned char)*p))
            end = NULL;
    if (end == stop - 1)
        end = NULL;
    size_t blen = end ? (size_t)(end - base) : strlen(base);
    if (!end)
        rest = NULL;
    if (colon)
        return (size_t)snprintf(out, size, "%.*s%.*s%s", (int)(arg - s), s, (int)blen, base,
                                rest ? rest : "");
    return (size_t)snprintf(out, size, "%.*s", (int)blen, base);
}

static int word_cmp(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

int job_options(const struct kvfile *kv, const char *path, char *out, size_t size)
{
    static const char *const own[] = {"model", "state", "record", "pga_g", "pga_gal", "speed_kmh",
                                      "duration_s", "seed", "params", "out", "history", "campaign"};
    char words[64][128];
    char *w[64];
    size_t n = 0, len = 0;
    out[0] = '\0';
    for (size_t i = 0; i < kv->count; i++) {
        int skip = 0;
        for (size_t k = 0; k < sizeof own / sizeof own[0]; k++)
            skip |= !strcmp(kv->entries[i].key, own[k]);
        if (skip)
            continue;
        if (n == 64 || (size_t)snprintf(words[n], sizeof words[n], "%s=%s", kv->entries[i].key,
                                        kv->entries[i].value) >= sizeof words[n])
            return path ? error_input(path, kv->entries[i].line, "too many or too long option keys")
                        : RQ_ERR_INPUT;
        w[n] = words[n];
        n++;
    }
    qsort(w, n, sizeof w[0], word_cmp);
    for (size_t i = 0; i < n; i++) {
        int m = snprintf(out + len, size - len, "%s%s", i ? " " : "", w[i]);
        if (m < 0 || (size_t)m >= size - len)
            return path ? error_input(path, 0, "the option keys do not fit in %zu characters", size)
                        : RQ_ERR_INPUT;
        len += (size_t)m;
    }
    return RQ_OK;
}

void job_label(const struct kvfile *kv, char *buf, size_t size)
{
    const char *record = key_value(kv, "record"), *params = key_value(kv, "params");
    const char *model = key_value(kv, "model"), *state = key_value(kv, "state");
    const char *g = key_value(kv, "pga_g"), *gal = key_value(kv, "pga_gal");
    const char *speed = key_value(kv, "speed_kmh"), *seed = key_value(kv, "seed");
    char rec[128], par[96];
    short_name(record ? record : "no-quake", rec, sizeof rec);   /* State B runs without one */
    short_name(params ? params : model ? model : "?", par, sizeof par);
    size_t n = (size_t)snprintf(buf, size, "%s %s %s", rec, par, state ? state : "C");
    if (n < size && (g || gal))
        n += (size_t)snprintf(buf + n, size - n, " %s %s", g ? g : gal, g ? "g" : "gal");
    if (n < size && speed && strtod(speed, NULL) != 0)
        n += (size_t)snprintf(buf + n, size - n, " %s km/h", speed);
    if (n < size && seed)
        n += (size_t)snprintf(buf + n, size - n, " seed %s", seed);
    /* the solver options: two jobs that differ by one alone are told apart */
    char options[256];
    if (n < size && job_options(kv, NULL, options, sizeof options) == RQ_OK && options[0])
        snprintf(buf + n, size - n, " %s", options);
}

void job_label_file(const char *path, char *buf, size_t size)
{
    struct kvfile kv = {0};
    buf[0] = '\0';
    if (access(path, R_OK) == 0 && kvfile_read(&kv, path) == RQ_OK)
        job_label(&kv, buf, size);
    kvfile_release(&kv);
}

int job_id_valid(const char *s, size_t len)
{
    if (len != JOB_ID_LEN || s[0] != 'j')
        return 0;
    for (size_t i = 1; i < len; i++)
        if (!((s[i] >= '0' && s[i] <= '9') || (s[i] >= 'a' && s[i] <= 'f')))
            return 0;
    return 1;
}

/* A campaign spells the solver's keys solver.KEY; a job, KEY. A job accepts both, so
 * that a campaign's line can be tried with 'solve' as it is written. */
static int strip_solver_prefix(struct kvfile *kv)
{
    static const char prefix[] = "solver.";
    for (size_t i = 0; i < kv->count; i++) {
        struct kv_entry *e = &kv->entries[i];
        if (strncmp(e->key, prefix, sizeof prefix - 1))
            continue;
        const char *key = e->key + sizeof prefix - 1;
        if (!*key)
            return error_input(kv->path, e->line, "'%s' names no solver key", e->key);
        if (kvfile_find(kv, key))
            return error_input(kv->path, e->line, "key '%s' given twice (as %s and %s)", key,
                               e->key, key);
        memmove(e->key, key, strlen(key) + 1);
    }
    return RQ_OK;
}

/* The words' key (after any "solver.") of length *n. */
static const char *word_key(const char *w, size_t *n)
{
    const char *k = strncmp(w, "solver.", 7) ? w : w + 7, *eq = strchr(k, '=');
    *n = eq ? (size_t)(eq - k) : strlen(k);
    return k;
}

/* The motion of key (record, vertical), or the params file, in its canonical spelling
 * (record_spec.h), at the line it was given on: however it is written, one motion or
 * file is one job ID. */
static int canonical_motion(struct kvfile *kv, const char *key)
{
    struct kv_entry *e = kvfile_find(kv, key);
    char *canonical = NULL;
    if (!e)
        return RQ_OK;
    int rc = !strcmp(key, "params") ? record_spec_canonical_path(e->value, &canonical)
                                    : record_spec_canonical(e->value, &canonical);
    if (rc == RQ_OK && strcmp(canonical, e->value))
        rc = kvfile_set(kv, key, canonical, e->line);
    free(canonical);
    return rc;
}

/* The common keys of job->keys, typed and checked, then the ID. */
static int job_common(struct job *job)
{
    int rc;
    if ((rc = canonical_motion(&job->keys, "record")) < 0 ||
        (rc = canonical_motion(&job->keys, "vertical")) < 0 ||
        (rc = canonical_motion(&job->keys, "params")) < 0)
        return rc;
    job->pga_g = NAN;
    job->duration_s = NAN;
    job->speed_kmh = 0.0;
    struct kvfile *kv = &job->keys;
    if ((rc = kvfile_get_string(kv, "model", &job->model, 1)) < 0)
        return rc;
    if (strcmp(job->model, "2d") && strcmp(job->model, "3d") && strcmp(job->model, "test"))
        return error_input(kv->path, kvfile_find(kv, "model")->line,
                           "model '%s': expected 2d, 3d or test", job->model);
    job->state = "C";
    if ((rc = kvfile_get_string(kv, "state", &job->state, 0)) < 0)
        return rc;
    if (strcmp(job->state, "A") && strcmp(job->state, "B") && strcmp(job->state, "C"))
        return error_input(kv->path, kvfile_find(kv, "state")->line,
                           "state '%s': expected A, B or C", job->state);
    if ((rc = kvfile_get_string(kv, "record", &job->record, 0)) < 0)
        return rc;
    if ((rc = kvfile_get_string(kv, "params", &job->params, 0)) < 0)
        return rc;
    if ((rc = kvfile_get_double(kv, "pga_g", &job->pga_g, 0)) < 0)
        return rc;
    if (!isnan(job->pga_g) && (job->pga_g < 0 || job->pga_g > 5))
        return error_input(kv->path, kvfile_find(kv, "pga_g")->line,
                           "pga_g = %g is outside 0 ... 5 g", job->pga_g);
    double pga_gal = NAN;
    if ((rc = kvfile_get_double(kv, "pga_gal", &pga_gal, 0)) < 0)
        return rc;
    if (!isnan(pga_gal)) {
        if (!isnan(job->pga_g))
            return error_input(kv->path, kvfile_find(kv, "pga_gal")->line,
                               "give pga_g or pga_gal, not both");
        job->pga_g = pga_gal / (100.0 * RQ_G_M_S2);
    }
    if ((rc = kvfile_get_double(kv, "speed_kmh", &job->speed_kmh, 0)) < 0)
        return rc;
    if (job->speed_kmh < 0 || job->speed_kmh > 600)
        return error_input(kv->path, kvfile_find(kv, "speed_kmh")->line,
                           "speed_kmh = %g is outside 0 ... 600", job->speed_kmh);
    if ((rc = kvfile_get_double(kv, "duration_s", &job->duration_s, 0)) < 0)
        return rc;
    if (!isnan(job->duration_s) && !(job->duration_s > 0 && job->duration_s <= JOB_MAX_DURATION_S))
        return error_input(kv->path, kvfile_find(kv, "duration_s")->line,
                           "duration_s = %g must be in (0, %g] s", job->duration_s, JOB_MAX_DURATION_S);
    if ((rc = kvfile_get_long(kv, "seed", &job->seed, 0)) < 0)
        return rc;
    if (job->seed < 0)      /* it seeds a 64-bit generator: -1 would be 2^64 - 1 */
        return error_input(kv->path, kvfile_find(kv, "seed")->line,
                           "seed = %ld must be a whole number >= 0", job->seed);
    const char *ignored;
    kvfile_get_string(kv, "out", &ignored, 0);     /* output keys: marked as known */
    kvfile_get_string(kv, "history", &ignored, 0);
    kvfile_get_string(kv, "campaign", &ignored, 0);
    return job_compute_id(job);
}

int job_load(struct job *job, const char *path, int nwords, char **words)
{
    int rc;
    memset(job, 0, sizeof *job);
    if (path) {
        rc = kvfile_read(&job->keys, path);
        if (rc < 0)
            return rc;
    } else {
        job->keys.path = strdup("command line");
        if (!job->keys.path)
            return error_run("out of memory");
    }
    if ((rc = strip_solver_prefix(&job->keys)) < 0)
        return rc;
    for (int i = 0; i < nwords; i++) {
        /* a word overrides a key of the job file, never an earlier word */
        size_t n, m;
        const char *k = word_key(words[i], &n);
        for (int j = 0; j < i; j++) {
            const char *e = word_key(words[j], &m);
            if (m == n && !strncmp(e, k, n))
                return error_input("command line", 0, "key '%.*s' given twice ('%s', then '%s')",
                                   (int)n, k, words[j], words[i]);
        }
        rc = kvfile_set_arg(&job->keys, k);
        if (rc < 0)
            return rc;
    }
    return job_common(job);
}

int job_from_keys(struct job *job, struct kvfile *keys)
{
    memset(job, 0, sizeof *job);
    job->keys = *keys;
    memset(keys, 0, sizeof *keys);
    int rc = strip_solver_prefix(&job->keys);
    return rc < 0 ? rc : job_common(job);
}

int job_id_of_keys(const struct kvfile *kv, char *id)
{
    struct job j;
    memset(&j, 0, sizeof j);
    j.keys = *kv;
    /* the files whose content enters the ID, as job_compute_id reads them from a job */
    struct kv_entry *params = kvfile_find(kv, "params"), *record = kvfile_find(kv, "record");
    j.params = params ? params->value : NULL;
    j.record = record ? record->value : NULL;
    int rc = job_compute_id(&j);
    memcpy(id, j.id, 17);
    return rc;
}

int job_curve_id_of_keys(const struct kvfile *kv, char *id)
{
    struct kvfile levels = {0};   /* kv's entries but the PGA (borrowed, not copied) */
    levels.path = kv->path;
    levels.entries = malloc((kv->count ? kv->count : 1) * sizeof *levels.entries);
    if (!levels.entries)
        return error_run("out of memory");
    for (size_t i = 0; i < kv->count; i++)
        if (strcmp(kv->entries[i].key, "pga_g") && strcmp(kv->entries[i].key, "pga_gal"))
            levels.entries[levels.count++] = kv->entries[i];
    int rc = job_id_of_keys(&levels, id);
    free(levels.entries);
    return rc;
}

void job_release(struct job *job)
{
    kvfile_release(&job->keys);
    memset(job, 0, sizeof *job);
}
