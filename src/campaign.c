/* campaign.c — campaign files: parsing, validation with FILE:LINE, grid expansion. */
#include "campaign.h"
#include "error.h"
#include "job.h"
#include "record_spec.h"
#include "strlist.h"
#include "suggest.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define OPTION_PREFIX "solver."

/* Job keys a solver option may not override: the campaign sets them itself. */
static const char *const reserved_keys[] = {"model", "state", "record", "pga_g", "pga_gal",
    "speed_kmh", "duration_s", "seed", "params", "out", "history", "campaign"};

enum axis_kind { AXIS_TEXT, AXIS_NUMBER, AXIS_INTEGER };

struct axis_spec {
    const char *campaign_key;
    const char *job_key;
    enum axis_kind kind;
    double min, max;        /* allowed range of numbers */
};

static const struct axis_spec axis_specs[] = {
    {"params", "params", AXIS_TEXT, 0, 0},
    {"records", "record", AXIS_TEXT, 0, 0},
    {"pga_g", "pga_g", AXIS_NUMBER, 0.0, 5.0},
    {"pga_gal", "pga_gal", AXIS_NUMBER, 0.0, 5.0 * 100.0 * RQ_G_M_S2},
    {"speeds_kmh", "speed_kmh", AXIS_NUMBER, 0.0, 600.0},
    {"states", "state", AXIS_TEXT, 0, 0},
    {"seeds", "seed", AXIS_INTEGER, -2147483648.0, 2147483647.0},
};

static int push_value(struct campaign_axis *a, const char *v, const char *file, long line)
{
    if (a->count >= CAMPAIGN_MAX_JOBS)
        return error_input(file, line, "%s: more than %d values", a->key, CAMPAIGN_MAX_JOBS);
    /* doubling (strlist.h): a range of 10^6 values is linear */
    return strlist_push(&a->values, &a->count, &a->alloc, v);
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* A value given twice would make the same job twice: refuse it. A motion is compared in
 * its canonical spelling (record_spec.h), so two spellings of one record are refused. */
static int check_duplicates(const struct campaign_axis *a, const char *what, const char *file,
                            long line)
{
    int motion = !strcmp(a->key, "record") || !strcmp(a->key, "vertical");
    if (a->count < 2)
        return RQ_OK;
    char **sorted = malloc(a->count * sizeof *sorted);
    if (!sorted)
        return error_run("out of memory");
    memcpy(sorted, a->values, a->count * sizeof *sorted);
    qsort(sorted, a->count, sizeof *sorted, cmp_str);
    int rc = RQ_OK;
    for (size_t i = 1; i < a->count && rc == RQ_OK; i++)
        if (!strcmp(sorted[i], sorted[i - 1]))
            rc = error_input(file, line, "%s: value '%s' is listed twice%s", what, sorted[i],
                             motion ? " (one record, however its path or numbers are written)" : "");
    free(sorted);
    return rc;
}

static int parse_number(const char *s, double *v, enum axis_kind kind)
{
    char *end;
    errno = 0;
    if (kind == AXIS_INTEGER) {
        long l = strtol(s, &end, 10);
        *v = (double)l;
    } else {
        *v = strtod(s, &end);
    }
    return end != s && *end == '\0' && errno != ERANGE && isfinite(*v);
}

/* One item: a number, or START:STEP:STOP. */
static int numeric_item(struct campaign_axis *a, const struct axis_spec *sp, char *item,
                        const char *file, long line)
{
    char *parts[3] = {item, NULL, NULL}, text[64];
    double v[3];
    int n = 1;
    for (char *p = item; *p; p++)
        if (*p == ':') {
            if (n == 3)
                return error_input(file, line, "%s: '%s' is not START:STEP:STOP", sp->campaign_key, item);
            *p = '\0';
            parts[n++] = p + 1;
        }
    if (n == 2)
        return error_input(file, line, "%s: a range is START:STEP:STOP", sp->campaign_key);
    for (int i = 0; i < n; i++)
        if (!parse_number(parts[i], &v[i], sp->kind))
            return error_input(file, line, "%s: '%s' is not %s", sp->campaign_key, parts[i],
                               sp->kind == AXIS_INTEGER ? "an integer" : "a finite number");
    size_t count = 1;
    if (n == 3) {
        if (!(v[1] > 0) || v[2] < v[0])
            return error_input(file, line, "%s: range %g:%g:%g needs STEP > 0 and STOP >= START",
                               sp->campaign_key, v[0], v[1], v[2]);
        double k = floor((v[2] - v[0]) / v[1] + 1e-9);
        if (k >= CAMPAIGN_MAX_JOBS)
            return error_input(file, line, "%s: range has more than %d values", sp->campaign_key,
                               CAMPAIGN_MAX_JOBS);
        count = (size_t)k + 1;
    }
    for (size_t i = 0; i < count; i++) {
        double x = v[0] + (double)i * (n == 3 ? v[1] : 0.0);
        if (x < sp->min || x > sp->max)
            return error_input(file, line, "%s: %g is outside %g ... %g", sp->campaign_key, x,
                               sp->min, sp->max);
        if (sp->kind == AXIS_INTEGER)
            snprintf(text, sizeof text, "%ld", (long)x);
        else
            snprintf(text, sizeof text, "%.10g", x == 0 ? 0.0 : x);
        int rc = push_value(a, text, file, line);
        if (rc < 0)
            return rc;
    }
    return RQ_OK;
}

/* An analytic motion "word:..." (sine:, stochastic:) is not a file to check. */
static int is_analytic_spec(const char *s)
{
    const char *p = s;
    while (isalpha((unsigned char)*p))
        p++;
    return p != s && *p == ':';
}

/* A motion named by a path or a manifest (NAME.rec), not an analytic one, must be
 * readable at plan time: the records and the vertical component (solver.vertical,
 * solver.h). A bare data file name is looked up on the search path by the job. */
static int check_motion_file(const char *what, const char *item, const char *file, long line)
{
    if (is_analytic_spec(item) || access(item, R_OK) == 0)
        return RQ_OK;
    size_t n = strlen(item);
    if (strchr(item, '/') || (n > 4 && !strcmp(item + n - 4, ".rec")))
        return error_input(file, line, "%s: cannot read '%s': %s", what, item, strerror(errno));
    return RQ_OK;
}

/* A motion (a record, the vertical component) checked as written, then listed in its
 * canonical spelling: the one that enters the job's ID and job file. */
static int push_motion(struct campaign_axis *a, const char *what, const char *item,
                       const char *file, long line)
{
    char *canonical = NULL;
    int rc = check_motion_file(what, item, file, line);
    if (rc == RQ_OK)
        rc = record_spec_canonical(item, &canonical);
    if (rc == RQ_OK)
        rc = push_value(a, canonical, file, line);
    free(canonical);
    return rc;
}

static int text_item(struct campaign_axis *a, const struct axis_spec *sp, const char *item,
                     const char *file, long line)
{
    if (!strcmp(sp->job_key, "state") && strcmp(item, "A") && strcmp(item, "B") && strcmp(item, "C"))
        return error_input(file, line, "states: '%s' is not A, B or C", item);
    if (!strcmp(sp->job_key, "params") && access(item, R_OK) != 0)
        return error_input(file, line, "params: cannot read '%s': %s", item, strerror(errno));
    if (!strcmp(sp->job_key, "params")) {       /* one spelling: a file listed twice is refused */
        char *canonical = NULL;
        int rc = record_spec_canonical_path(item, &canonical);
        if (rc == RQ_OK)
            rc = push_value(a, canonical, file, line);
        free(canonical);
        return rc;
    }
    if (!strcmp(sp->job_key, "record"))
        return push_motion(a, "records", item, file, line);
    return push_value(a, item, file, line);
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

static int parse_axis(struct campaign *c, const char *key, const struct axis_spec *sp,
                      const struct kv_entry *e)
{
    struct campaign_axis *axes = realloc(c->axes, (c->n_axes + 1) * sizeof *axes);
    if (!axes)
        return error_run("out of memory");
    c->axes = axes;
    struct campaign_axis *a = &c->axes[c->n_axes++];
    memset(a, 0, sizeof *a);
    a->line = e->line;
    a->key = strdup(key);
    char *list = strdup(e->value);
    int rc = a->key && list ? RQ_OK : error_run("out of memory");
    for (char *item = list, *next; rc == RQ_OK && item; item = next) {
        size_t before = a->count;
        next = strchr(item, ',');
        if (next)
            *next++ = '\0';
        char *t = trim(item);
        if (!*t)
            rc = error_input(c->path, e->line, "%s: empty value in the list", e->key);
        else if (!sp)           /* a solver option; solver.vertical names a motion */
            rc = strcmp(key, "vertical") ? push_value(a, t, c->path, e->line)
                                         : push_motion(a, e->key, t, c->path, e->line);
        else if (sp->kind == AXIS_TEXT)
            rc = text_item(a, sp, t, c->path, e->line);
        else
            rc = numeric_item(a, sp, t, c->path, e->line);
        c->n_values += a->count - before;
        if (rc == RQ_OK && c->n_values > CAMPAIGN_MAX_VALUES)
            rc = error_input(c->path, e->line, "the campaign lists more than %d values in all "
                             "(its grid would have more than %d jobs)", CAMPAIGN_MAX_VALUES,
                             CAMPAIGN_MAX_JOBS);
    }
    free(list);
    return rc == RQ_OK ? check_duplicates(a, e->key, c->path, e->line) : rc;
}

static int set_scalar(struct campaign *c, char **dst, const struct kv_entry *e)
{
    if (!*e->value)
        return error_input(c->path, e->line, "%s: empty value", e->key);
    if (!strcmp(e->key, "model") && strcmp(e->value, "2d") && strcmp(e->value, "3d") &&
        strcmp(e->value, "test"))
        return error_input(c->path, e->line, "model '%s': expected 2d, 3d or test", e->value);
    char text[64];
    const char *v = e->value;
    if (!strcmp(e->key, "duration_s")) {
        double d;
        if (!parse_number(e->value, &d, AXIS_NUMBER) || d <= 0 || d > 1e6)
            return error_input(c->path, e->line, "duration_s: '%s' is not a duration in s (> 0)", e->value);
        snprintf(text, sizeof text, "%.10g", d);
        v = text;
    }
    if (!strcmp(e->key, "name")) {
        for (const char *p = v; *p; p++)
            if (!isalnum((unsigned char)*p) && *p != '_' && *p != '-' && *p != '.')
                return error_input(c->path, e->line, "name '%s': use letters, digits, '_', '-', '.'", v);
        if (*v == '.')
            return error_input(c->path, e->line, "name '%s' may not begin with '.'", v);
    }
    free(*dst);
    *dst = strdup(v);
    return *dst ? RQ_OK : error_run("out of memory");
}

static int check_option_key(const struct campaign *c, const struct kv_entry *e, const char *key)
{
    if (!*key)
        return error_input(c->path, e->line, "'%s' names no solver option", e->key);
    for (size_t i = 0; i < sizeof reserved_keys / sizeof reserved_keys[0]; i++)
        if (!strcmp(key, reserved_keys[i]))
            return error_input(c->path, e->line, "'%s': %s is set by the campaign itself, not as a"
                               " solver option", e->key, key);
    return RQ_OK;
}

static const struct axis_spec *find_axis(const char *key)
{
    for (size_t i = 0; i < sizeof axis_specs / sizeof axis_specs[0]; i++)
        if (!strcmp(key, axis_specs[i].campaign_key))
            return &axis_specs[i];
    return NULL;
}

/* A state-scoped axis key "AXIS.S" (AXIS one of records, pga_g, pga_gal, speeds_kmh,
 * seeds; S one of A, B, C): its spec, and the state into state[2]; NULL if not one. */
static const struct axis_spec *scoped_axis(const char *key, char state[2])
{
    const char *dot = strrchr(key, '.');
    if (!dot || strlen(dot) != 2 || !strchr("ABC", dot[1]))
        return NULL;
    for (size_t i = 0; i < sizeof axis_specs / sizeof axis_specs[0]; i++) {
        const struct axis_spec *sp = &axis_specs[i];
        if (strcmp(sp->job_key, "params") && strcmp(sp->job_key, "state") &&
            strlen(sp->campaign_key) == (size_t)(dot - key) &&
            !strncmp(key, sp->campaign_key, (size_t)(dot - key))) {
            state[0] = dot[1];
            state[1] = '\0';
            return sp;
        }
    }
    return NULL;
}

static int parse_scoped(struct campaign *c, const struct axis_spec *sp, const char *state,
                        const struct kv_entry *e)
{
    for (size_t i = 0; i < c->n_axes; i++)
        if (c->axes[i].state && !strcmp(c->axes[i].state, state) &&
            (!strcmp(c->axes[i].key, sp->job_key) ||
             (!strncmp(c->axes[i].key, "pga_", 4) && !strncmp(sp->job_key, "pga_", 4))))
            return error_input(c->path, e->line, "%s: State %s has this axis already", e->key, state);
    int rc = parse_axis(c, sp->job_key, sp, e);
    if (rc < 0)
        return rc;
    c->axes[c->n_axes - 1].state = strdup(state);
    return c->axes[c->n_axes - 1].state ? RQ_OK : error_run("out of memory");
}

static int unknown_key(const struct campaign *c, const struct kv_entry *e)
{
    const char *names[sizeof axis_specs / sizeof axis_specs[0] + 8] = {
        "name", "model", "duration_s", "extend", "extend_ratio", "vary_mode", "vary_samples",
        "vary_seed"};
    size_t n = 8;
    for (size_t i = 0; i < sizeof axis_specs / sizeof axis_specs[0]; i++)
        names[n++] = axis_specs[i].campaign_key;
    const char *near = suggest_closest(e->key, names, n);
    if (near)
        return error_input(c->path, e->line, "unknown key '%s' (did you mean '%s'?)", e->key, near);
    return error_input(c->path, e->line, "unknown key '%s' (expected name, records, pga_g or"
                       " pga_gal, speeds_kmh, states, seeds, model, params, duration_s,"
                       " extend, extend_ratio, solver.KEY, vary.NAME, vary_mode, vary_samples,"
                       " vary_seed, or an axis for one state such as speeds_kmh.A)", e->key);
}

/* Axes in the fixed grid order: the named ones, then options in file order. */
static int parse_entries(struct campaign *c, const struct kvfile *kv)
{
    int rc = RQ_OK;
    for (size_t s = 0; s < sizeof axis_specs / sizeof axis_specs[0] && rc == RQ_OK; s++) {
        const struct kv_entry *e = kvfile_find(kv, axis_specs[s].campaign_key);
        if (e)
            rc = parse_axis(c, axis_specs[s].job_key, &axis_specs[s], e);
    }
    for (size_t i = 0; i < kv->count && rc == RQ_OK; i++) {
        const struct kv_entry *e = &kv->entries[i];
        const struct axis_spec *scoped;
        char state[2];
        if (find_axis(e->key))
            continue;
        if ((scoped = scoped_axis(e->key, state)) != NULL)
            rc = parse_scoped(c, scoped, state, e);
        else if (!strcmp(e->key, "name"))
            rc = set_scalar(c, &c->name, e);
        else if (!strcmp(e->key, "model")) {
            rc = set_scalar(c, &c->model, e);
            c->model_line = e->line;
        } else if (!strcmp(e->key, "duration_s")) {
            rc = set_scalar(c, &c->duration_s, e);
            c->duration_s_line = e->line;
        }
        else if (!strcmp(e->key, "extend"))
            rc = ladder_parse(&c->extend, e->value, c->path, e->line);
        else if (!strcmp(e->key, "extend_ratio"))
            rc = ladder_parse_ratio(&c->extend, e->value, c->path, e->line);
        else if (!strncmp(e->key, OPTION_PREFIX, strlen(OPTION_PREFIX))) {
            const char *key = e->key + strlen(OPTION_PREFIX);
            rc = check_option_key(c, e, key);
            if (rc == RQ_OK)
                rc = parse_axis(c, key, NULL, e);
        } else if ((rc = variation_parse(&c->vary, e, c->path)) > 0)
            rc = unknown_key(c, e);
    }
    return rc;
}

static int check_grid(struct campaign *c, const struct kvfile *kv);

/* The variations' derived files onto the params axis (after the name is known). */
static int expand_variations(struct campaign *c, const struct kvfile *kv)
{
    int rc = variation_check(&c->vary, c->path);
    if (rc < 0 || c->vary.count == 0)
        return rc;
    struct campaign_axis *a = NULL;
    for (size_t i = 0; i < c->n_axes; i++)
        if (!strcmp(c->axes[i].key, "params"))
            a = &c->axes[i];
    if (!a)
        return error_input(c->path, c->vary.v[0].line, "vary.%s needs 'params' (the files "
                           "the variations derive from)", c->vary.v[0].name);
    rc = variation_expand(&c->vary, c->name, c->path, &a->values, &a->count);
    a->alloc = a->count;    /* its array is the variations' own, exactly filled */
    return rc < 0 ? rc : check_grid(c, kv);
}

/* The campaign file's name of a job key's axis (records for record, ...). */
static const char *campaign_key_of(const char *job_key)
{
    for (size_t i = 0; i < sizeof axis_specs / sizeof axis_specs[0]; i++)
        if (!strcmp(job_key, axis_specs[i].job_key))
            return axis_specs[i].campaign_key;
    return job_key;
}

static const struct campaign_axis *axis_named(const struct campaign *c, const char *key,
                                              const char *state)
{
    for (size_t i = 0; i < c->n_axes; i++) {
        const struct campaign_axis *a = &c->axes[i];
        int same_key = !strcmp(a->key, key) || (!strncmp(a->key, "pga_", 4) && !strncmp(key, "pga_", 4));
        if (same_key && (state ? a->state && !strcmp(a->state, state) : !a->state))
            return a;
    }
    return NULL;
}

/* Whether the 3D model's State 'state' leaves out the job key 'key' (campaign.h): B has
 * no earthquake (no record, PGA, vertical motion or vertical_ratio), C (the smooth track)
 * no irregularity, so no seed or irregularity_* key, unless solver.irregularity is set. */
static int state_drops(const struct campaign *c, const char *state, const char *key)
{
    if (strcmp(c->model, "3d"))
        return 0;
    if (!strcmp(state, "B"))
        return !strcmp(key, "record") || !strncmp(key, "pga_", 4) || !strncmp(key, "vertical", 8);
    return !strcmp(state, "C") && (!strcmp(key, "seed") || !strncmp(key, "irregularity_", 13)) &&
           !axis_named(c, "irregularity", NULL);
}

/* Block b's axes for state value s of the states axis *st: the common axes in grid
 * order, each replaced by the state's own axis of that key, and the state's own axes
 * without a common one after them; the states axis narrowed to s. */
static int block_build(struct campaign *c, const struct campaign_axis *st, size_t s, struct campaign_block *b)
{
    const char *state = st->values[s];
    b->axes = calloc(c->n_axes, sizeof *b->axes);
    if (!b->axes)
        return error_run("out of memory");
    for (int pass = 0; pass < 2; pass++)
        for (size_t i = 0; i < c->n_axes; i++) {
            const struct campaign_axis *a = &c->axes[i], *own;
            if (pass == 0 ? a->state != NULL : !a->state || strcmp(a->state, state))
                continue;
            if (state_drops(c, state, a->key)) {
                if (a->state)
                    return error_input(c->path, a->line, "%s.%s: on the 3D model a State %s job has"
                                       " no %s (campaign.h)", campaign_key_of(a->key), state, state, a->key);
                continue;
            }
            if (pass == 1 && axis_named(c, a->key, NULL))
                continue;   /* it replaced the common axis in pass 0 */
            own = pass == 0 ? axis_named(c, a->key, state) : a;
            struct campaign_axis *x = &b->axes[b->n_axes++];
            *x = own ? *own : *a;
            if (a == st) {
                x->values = &st->values[s];
                x->count = 1;
            }
        }
    return RQ_OK;
}

static void blocks_release(struct campaign *c)
{
    for (size_t b = 0; b < c->n_blocks; b++)
        free(c->blocks[b].axes);
    free(c->blocks);
    c->blocks = NULL;
    c->n_blocks = 0;
}

/* One product per state (campaign.h) when the grid needs them; else none. */
static int build_blocks(struct campaign *c)
{
    const struct campaign_axis *st = axis_named(c, "state", NULL);
    int scoped = 0;
    blocks_release(c);
    for (size_t i = 0; i < c->n_axes; i++) {
        const struct campaign_axis *a = &c->axes[i];
        if (!a->state)
            continue;
        scoped = 1;
        int listed = 0;
        for (size_t v = 0; st && v < st->count; v++)
            listed |= !strcmp(st->values[v], a->state);
        if (!listed)
            return error_input(c->path, a->line, "%s.%s: State %s is not in 'states'",
                               campaign_key_of(a->key), a->state, a->state);
    }
    if (!st || (!scoped && strcmp(c->model, "3d")))
        return RQ_OK;
    if (!(c->blocks = calloc(st->count, sizeof *c->blocks)))
        return error_run("out of memory");
    c->n_blocks = st->count;
    for (size_t s = 0; s < st->count; s++) {
        int rc = block_build(c, st, s, &c->blocks[s]);
        if (rc < 0)
            return rc;
    }
    return RQ_OK;
}

/* The product of the axes' lengths into *n, bounded. */
static int grid_size(const struct campaign *c, const struct campaign_axis *axes, size_t n_axes, size_t *n)
{
    *n = 1;
    for (size_t i = 0; i < n_axes; i++) {
        if (axes[i].count == 0)
            return error_input(c->path, axes[i].line, "%s: empty list, the grid is empty", axes[i].key);
        if (*n > CAMPAIGN_MAX_JOBS / axes[i].count)
            return error_input(c->path, axes[i].line, "the grid has more than %d jobs", CAMPAIGN_MAX_JOBS);
        *n *= axes[i].count;
    }
    return RQ_OK;
}

/* 1 when every state of the campaign is the 3D model's State B: no motion (campaign.h). */
static int only_state_b(const struct campaign *c)
{
    const struct campaign_axis *st = axis_named(c, "state", NULL);
    int only = st && st->count > 0 && !strcmp(c->model, "3d");
    for (size_t v = 0; only && v < st->count; v++)
        only = !strcmp(st->values[v], "B");
    return only;
}

static int check_grid(struct campaign *c, const struct kvfile *kv)
{
    const struct kv_entry *g = kvfile_find(kv, "pga_g"), *gal = kvfile_find(kv, "pga_gal");
    int motion = !only_state_b(c);     /* a State B campaign has no record or PGA */
    if (motion && !kvfile_find(kv, "records"))
        return error_input(c->path, 0, "missing key 'records'");
    if (g && gal)
        return error_input(c->path, gal->line, "give pga_g or pga_gal, not both");
    if (motion && !g && !gal)
        return error_input(c->path, 0, "missing key 'pga_g' (or 'pga_gal')");
    int rc = build_blocks(c);
    if (rc < 0 || c->n_blocks == 0)
        return rc < 0 ? rc : grid_size(c, c->axes, c->n_axes, &c->n_jobs);
    c->n_jobs = 0;
    for (size_t b = 0; b < c->n_blocks; b++) {
        struct campaign_block *bl = &c->blocks[b];
        if ((rc = grid_size(c, bl->axes, bl->n_axes, &bl->n_jobs)) < 0)
            return rc;
        bl->first = c->n_jobs;
        if (bl->n_jobs > CAMPAIGN_MAX_JOBS - c->n_jobs)
            return error_input(c->path, 0, "the grid has more than %d jobs", CAMPAIGN_MAX_JOBS);
        c->n_jobs += bl->n_jobs;
    }
    return RQ_OK;
}

static char *default_name(const char *path)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    size_t n = strlen(b);
    if (n > 9 && !strcmp(b + n - 9, ".campaign"))
        n -= 9;
    char *s = malloc(n + 1);
    if (s) {
        memcpy(s, b, n);
        s[n] = '\0';
    }
    return s;
}

int campaign_load(struct campaign *c, const char *path)
{
    struct kvfile kv;
    memset(c, 0, sizeof *c);
    memset(&kv, 0, sizeof kv);
    int rc = kvfile_read(&kv, path);
    if (rc < 0)
        goto fail;
    c->path = strdup(path);
    c->model = strdup("2d");
    if (!c->path || !c->model) {
        rc = error_run("out of memory");
        goto fail;
    }
    if ((rc = parse_entries(c, &kv)) < 0 || (rc = check_grid(c, &kv)) < 0)
        goto fail;
    if (!c->extend.on && kvfile_find(&kv, "extend_ratio")) {
        rc = error_input(path, kvfile_find(&kv, "extend_ratio")->line,
                         "extend_ratio without extend");
        goto fail;
    }
    if (!c->name && !(c->name = default_name(path))) {
        rc = error_run("out of memory");
        goto fail;
    }
    if (!*c->name || *c->name == '.') {
        rc = error_input(path, 0, "cannot derive a campaign name from the file name; set 'name'");
        goto fail;
    }
    if ((rc = expand_variations(c, &kv)) < 0)
        goto fail;
    kvfile_release(&kv);
    return RQ_OK;
fail:
    kvfile_release(&kv);
    campaign_release(c);
    return rc;
}

void campaign_block_view(const struct campaign *c, size_t b, struct campaign *view)
{
    *view = *c;
    view->axes = c->blocks[b].axes;
    view->n_axes = c->blocks[b].n_axes;
    view->n_jobs = c->blocks[b].n_jobs;
    view->blocks = NULL;
    view->n_blocks = 0;
}

int campaign_job(const struct campaign *c, size_t k, struct kvfile *job)
{
    const struct campaign_axis *axes = c->axes;
    size_t n_axes = c->n_axes;
    for (size_t b = 0; b < c->n_blocks; b++)
        if (k >= c->blocks[b].first && k - c->blocks[b].first < c->blocks[b].n_jobs) {
            axes = c->blocks[b].axes;
            n_axes = c->blocks[b].n_axes;
            k -= c->blocks[b].first;
            break;
        }
    memset(job, 0, sizeof *job);
    if (n_axes > 64)
        return error_run("too many grid axes in %s", c->path);
    job->path = strdup(c->path);
    int rc = job->path ? kvfile_set(job, "model", c->model, c->model_line) : error_run("out of memory");
    size_t idx[64], rest = k;
    for (size_t i = n_axes; i-- > 0;) {
        idx[i] = rest % axes[i].count;
        rest /= axes[i].count;
    }
    for (size_t i = 0; i < n_axes && rc == RQ_OK; i++)
        rc = kvfile_set(job, axes[i].key, axes[i].values[idx[i]], axes[i].line);
    if (rc == RQ_OK && c->duration_s)
        rc = kvfile_set(job, "duration_s", c->duration_s, c->duration_s_line);
    if (rc < 0)
        kvfile_release(job);
    return rc;
}

void campaign_release(struct campaign *c)
{
    for (size_t i = 0; i < c->n_axes; i++) {
        for (size_t v = 0; v < c->axes[i].count; v++)
            free(c->axes[i].values[v]);
        free(c->axes[i].values);
        free(c->axes[i].key);
        free(c->axes[i].state);
    }
    blocks_release(c);
    free(c->axes);
    free(c->path);
    free(c->name);
    free(c->model);
    free(c->duration_s);
    variation_release(&c->vary);
    memset(c, 0, sizeof *c);
}
