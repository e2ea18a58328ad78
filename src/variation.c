/* variation.c — the derived parameter files of a campaign's variations (variation.h). */
#include "variation.h"
#include "csv.h"
#include "error.h"
#include "rng.h"
#include "strlist.h"
#include "suggest.h"
#include "textfile.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *const mode_names[] = {"oat", "factorial", "lhs", "steps"};

const char *variation_mode_name(enum variation_mode m) { return mode_names[m]; }

/* ---- the campaign's keys ---------------------------------------------------------------- */

static char *trimmed(const char *s, size_t n)
{
    while (n > 0 && isspace((unsigned char)*s))
        s++, n--;
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        n--;
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, s, n);
        d[n] = '\0';
    }
    return d;
}

/* A value may go into a params line and a file name: no '#', ',', blank or control. */
static int check_value(const char *v, const char *name, const char *file, long line)
{
    if (!*v)
        return error_input(file, line, "vary.%s: empty value (expected LOW, HIGH)", name);
    for (const char *p = v; *p; p++)
        if (*p == '#' || isspace((unsigned char)*p) || iscntrl((unsigned char)*p))
            return error_input(file, line, "vary.%s: '%s' is not a value", name, v);
    if (v[0] == 'x') {
        char *end;
        errno = 0;
        double f = strtod(v + 1, &end);
        if (end != v + 1 && (*end || errno == ERANGE || !isfinite(f) || !(f > 0)))
            return error_input(file, line, "vary.%s: factor '%s' is not x and a number > 0", name, v);
    }
    return RQ_OK;
}

static int parse_pair(struct variation_set *vs, const struct kv_entry *e, const char *file)
{
    const char *name = e->key + strlen(VARIATION_PREFIX);
    if (!*name)
        return error_input(file, e->line, "'%s' names no parameter", e->key);
    for (size_t i = 0; i < vs->count; i++)
        if (!strcmp(vs->v[i].name, name))
            return error_input(file, e->line, "vary.%s given twice", name);
    if (vs->count == VARIATION_MAX)
        return error_input(file, e->line, "more than %d variations", VARIATION_MAX);
    const char *comma = strchr(e->value, ',');
    if (!comma || strchr(comma + 1, ','))
        return error_input(file, e->line, "vary.%s: expected LOW, HIGH", name);
    struct variation *v = realloc(vs->v, (vs->count + 1) * sizeof *v);
    if (!v)
        return error_run("out of memory");
    vs->v = v;
    v = &vs->v[vs->count];
    v->name = strdup(name);
    v->low = trimmed(e->value, (size_t)(comma - e->value));
    v->high = trimmed(comma + 1, strlen(comma + 1));
    v->line = e->line;
    vs->count++;
    if (!v->name || !v->low || !v->high)
        return error_run("out of memory");
    int rc = check_value(v->low, name, file, e->line);
    if (rc == RQ_OK)
        rc = check_value(v->high, name, file, e->line);
    if (rc == RQ_OK && !strcmp(v->low, v->high))
        rc = error_input(file, e->line, "vary.%s: LOW and HIGH are the same", name);
    return rc;
}

static int parse_whole(const struct kv_entry *e, const char *file, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(e->value, &end, 10);
    if (end == e->value || *end || errno == ERANGE || v < lo || v > hi)
        return error_input(file, e->line, "%s: '%s' is not a whole number in %ld ... %ld", e->key,
                           e->value, lo, hi);
    *out = v;
    return RQ_OK;
}

int variation_parse(struct variation_set *vs, const struct kv_entry *e, const char *file)
{
    long v = 0;
    int rc;
    if (!strncmp(e->key, VARIATION_PREFIX, strlen(VARIATION_PREFIX)))
        return parse_pair(vs, e, file);
    if (!strcmp(e->key, "vary_mode")) {
        for (int m = 0; m < 4; m++)
            if (!strcmp(e->value, mode_names[m])) {
                vs->mode = (enum variation_mode)m;
                vs->mode_line = e->line;
                return RQ_OK;
            }
        return error_input(file, e->line, "vary_mode '%s': expected oat, factorial, lhs or steps",
                           e->value);
    }
    if (!strcmp(e->key, "vary_samples")) {
        rc = parse_whole(e, file, 2, VARIATION_MAX_SAMPLES, &v);
        vs->samples = v;
        vs->samples_line = e->line;
        return rc;
    }
    if (!strcmp(e->key, "vary_seed")) {
        rc = parse_whole(e, file, 0, 2147483647L, &v);
        vs->seed = (unsigned long)v;
        vs->seed_line = e->line;
        return rc;
    }
    return 1;
}

int variation_check(const struct variation_set *vs, const char *file)
{
    long line = vs->mode_line ? vs->mode_line : vs->samples_line ? vs->samples_line : vs->seed_line;
    if (vs->count == 0 && line)
        return error_input(file, line, "vary_mode, vary_samples or vary_seed without a vary.NAME");
    if (vs->mode != VARIATION_LHS && (vs->samples_line || vs->seed_line))
        return error_input(file, vs->samples_line ? vs->samples_line : vs->seed_line,
                           "vary_samples and vary_seed are for vary_mode = lhs");
    if (vs->mode == VARIATION_FACTORIAL && vs->count > VARIATION_MAX_FACTORIAL)
        return error_input(file, vs->mode_line, "factorial over %zu parameters: at most %d",
                           vs->count, VARIATION_MAX_FACTORIAL);
    return RQ_OK;
}

void variation_release(struct variation_set *vs)
{
    for (size_t i = 0; i < vs->count; i++) {
        free(vs->v[i].name);
        free(vs->v[i].low);
        free(vs->v[i].high);
    }
    free(vs->v);
    memset(vs, 0, sizeof *vs);
}

/* ---- values ----------------------------------------------------------------------------- */

static int number_of(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && !*end && errno != ERANGE && isfinite(*v);
}

/* LOW or HIGH against the base file's value: xF multiplies it, a number is normalised. */
static int resolve(const struct variation *v, const char *spec, const char *base_value,
                   const char *base, const char *file, char *out, size_t size)
{
    double b, x;
    if (spec[0] == 'x' && number_of(spec + 1, &x)) {
        if (!number_of(base_value, &b))
            return error_input(file, v->line, "vary.%s = %s: %s has '%s', not a number", v->name,
                               spec, base, base_value);
        snprintf(out, size, "%.10g", b * x);
    } else if (number_of(spec, &x)) {
        snprintf(out, size, "%.10g", x);
    } else if (number_of(base_value, &b)) {
        /* a word for a number (xfoo, 12O0): the model would refuse it in a derived file
         * that is never written, so it is refused here, at the campaign's line */
        return error_input(file, v->line, "vary.%s = %s: neither a number nor a factor xF (%s "
                           "has %s)", v->name, spec, base, base_value);
    } else {
        snprintf(out, size, "%s", spec);
    }
    return RQ_OK;
}

/* The key of kv closest to name (suggest.h) into out, or "" when none is close. */
static void closest_key(const struct kvfile *kv, const char *name, char *out, size_t size)
{
    const char **keys = malloc((kv->count ? kv->count : 1) * sizeof *keys);
    out[0] = '\0';
    if (!keys)
        return;
    for (size_t k = 0; k < kv->count; k++)
        keys[k] = kv->entries[k].key;
    const char *best = suggest_closest(name, keys, kv->count);
    if (best)
        snprintf(out, size, "%s", best);
    free(keys);
}

/* ---- derived files ---------------------------------------------------------------------- */

struct base {
    const char *path;
    char *text;
    size_t len;
    struct kvfile kv;
    char stem[256];         /* file name without directory and .params */
};

static void base_release(struct base *b)
{
    free(b->text);
    kvfile_release(&b->kv);
}

static int base_load(struct base *b, const char *path)
{
    memset(b, 0, sizeof *b);
    b->path = path;
    int rc = textfile_read(path, &b->text, &b->len, TEXTFILE_MAX_SMALL);
    if (rc == RQ_OK)
        rc = kvfile_parse(&b->kv, path, b->text, b->len);
    const char *s = strrchr(path, '/');
    s = s ? s + 1 : path;
    size_t n = strlen(s);
    if (n > 7 && !strcmp(s + n - 7, ".params"))
        n -= 7;
    snprintf(b->stem, sizeof b->stem, "%.*s", (int)(n < 200 ? n : 200), s);
    return rc;
}

/* The base text with the lines of names[k] set to values[k], after a header line. */
static char *derive(const struct base *b, const char *header, const char *const *names,
                    char (*values)[512], size_t k, size_t *len)
{
    size_t cap = b->len + strlen(header) + 2 + k * 700, n = 0;
    char *out = malloc(cap);
    if (!out)
        return NULL;
    n += (size_t)snprintf(out, cap, "%s\n", header);
    long line = 1;
    for (const char *p = b->text; *p; line++) {
        const char *e = strchr(p, '\n');
        size_t ln = e ? (size_t)(e - p) + 1 : strlen(p);
        size_t hit = k;
        for (size_t i = 0; i < k; i++) {
            const struct kv_entry *en = kvfile_find(&b->kv, names[i]);
            if (en && en->line == line)
                hit = i;
        }
        if (hit < k)
            n += (size_t)snprintf(out + n, cap - n, "%s = %s    # varied (base %s)\n", names[hit],
                                  values[hit], kvfile_find(&b->kv, names[hit])->value);
        else {
            memcpy(out + n, p, ln);
            n += ln;
        }
        p += ln;
    }
    out[n] = '\0';
    *len = n;
    return out;
}

/* Write path when it is missing or holds other bytes. */
static int write_if_different(const char *path, const char *text, size_t len)
{
    char *old = NULL;
    size_t olen = 0;
    if (access(path, F_OK) == 0 && textfile_read(path, &old, &olen, TEXTFILE_MAX_SMALL) == RQ_OK &&
        olen == len && !memcmp(old, text, len)) {
        free(old);
        return RQ_OK;
    }
    free(old);
    return textfile_write_atomic(path, text, len);
}

static int mkdirs(const char *campaign)
{
    char buf[600];
    if (textfile_holding())
        return RQ_OK;   /* plan --dry-run: the files stay in memory */
    snprintf(buf, sizeof buf, "jobs");
    if (mkdir(buf, 0755) != 0 && errno != EEXIST)
        return error_run("cannot create %s: %s", buf, strerror(errno));
    snprintf(buf, sizeof buf, "jobs/%s", campaign);
    if (mkdir(buf, 0755) != 0 && errno != EEXIST)
        return error_run("cannot create %s: %s", buf, strerror(errno));
    snprintf(buf, sizeof buf, "jobs/%s/params", campaign);
    if (mkdir(buf, 0755) != 0 && errno != EEXIST)
        return error_run("cannot create %s: %s", buf, strerror(errno));
    return RQ_OK;
}

/* A value as part of a file name. */
static void name_part(const char *v, char *out, size_t size)
{
    size_t n = 0;
    for (const char *p = strrchr(v, '/') ? strrchr(v, '/') + 1 : v; *p && n + 1 < size; p++)
        out[n++] = isalnum((unsigned char)*p) || *p == '.' || *p == '-' || *p == '_' ? *p : '_';
    out[n] = '\0';
}

struct expansion {
    const struct variation_set *vs;
    const char *campaign, *file;
    char **params;
    size_t count, alloc;
    FILE *table;            /* variations.csv, in memory */
};

static int push_params(struct expansion *x, const char *path)
{
    return strlist_push(&x->params, &x->count, &x->alloc, path);
}

/* One derived file of base b with k values; its rows in the table. */
static int emit(struct expansion *x, const struct base *b, const char *tag, long sample,
                const char *const *names, char (*values)[512], const char *const *roles, size_t k)
{
    char path[1024], header[1024];
    snprintf(path, sizeof path, "jobs/%s/params/%s.%s.params", x->campaign, b->stem, tag);
    int hn = snprintf(header, sizeof header, "# derived from %s by campaign %s (%s, %s):", b->path,
                      x->campaign, x->file, mode_names[x->vs->mode]);
    for (size_t i = 0; i < k && hn > 0 && (size_t)hn < sizeof header; i++)
        hn += snprintf(header + hn, sizeof header - (size_t)hn, " %s = %s", names[i], values[i]);
    size_t len = 0;
    char *text = derive(b, header, names, values, k, &len);
    if (!text)
        return error_run("out of memory");
    int rc = mkdirs(x->campaign);
    if (rc == RQ_OK)
        rc = write_if_different(path, text, len);
    free(text);
    if (rc == RQ_OK)
        rc = push_params(x, path);
    for (size_t i = 0; i < k && rc == RQ_OK; i++) {
        csv_put_text(x->table, path, 1);
        csv_put_text(x->table, b->path, 0);
        csv_put_text(x->table, mode_names[x->vs->mode], 0);
        csv_put_number(x->table, (double)sample, 10, 0);
        csv_put_text(x->table, names[i], 0);
        csv_put_text(x->table, values[i], 0);
        csv_put_text(x->table, kvfile_find(&b->kv, names[i])->value, 0);
        csv_put_text(x->table, roles[i], 0);
        csv_end_row(x->table);
    }
    return rc;
}

/* The same value as the base's (numerically, or the same word). */
static int same_value(const char *a, const char *b)
{
    double x, y;
    if (number_of(a, &x) && number_of(b, &y))
        return x == y;
    return !strcmp(a, b);
}

/* A side of a variation that is the base file itself: only its row in the table. */
static int base_row(struct expansion *x, const struct base *b, const char *name, const char *role)
{
    const char *value = kvfile_find(&b->kv, name)->value;
    csv_put_text(x->table, b->path, 1);
    csv_put_text(x->table, b->path, 0);
    csv_put_text(x->table, mode_names[x->vs->mode], 0);
    csv_put_number(x->table, 0, 10, 0);
    csv_put_text(x->table, name, 0);
    csv_put_text(x->table, value, 0);
    csv_put_text(x->table, value, 0);
    csv_put_text(x->table, role, 0);
    csv_end_row(x->table);
    return RQ_OK;
}

static int expand_oat(struct expansion *x, const struct base *b)
{
    int rc = RQ_OK;
    for (size_t i = 0; i < x->vs->count && rc == RQ_OK; i++) {
        const struct variation *v = &x->vs->v[i];
        const struct kv_entry *e = kvfile_find(&b->kv, v->name);
        if (!e)
            continue;
        for (int side = 0; side < 2 && rc == RQ_OK; side++) {
            char values[1][512], tag[700], part[256];
            const char *names[1] = {v->name}, *roles[1] = {side ? "high" : "low"};
            rc = resolve(v, side ? v->high : v->low, e->value, b->path, x->file, values[0],
                         sizeof values[0]);
            name_part(values[0], part, sizeof part);
            snprintf(tag, sizeof tag, "%s=%s", v->name, part);
            if (rc == RQ_OK && same_value(values[0], e->value))
                rc = base_row(x, b, v->name, roles[0]);   /* the base itself: no new jobs */
            else if (rc == RQ_OK)
                rc = emit(x, b, tag, 0, names, values, roles, 1);
        }
    }
    return rc;
}

/* The variations base b has (factorial, lhs: every one must be in every base). */
static int all_present(const struct expansion *x, const struct base *b)
{
    for (size_t i = 0; i < x->vs->count; i++)
        if (!kvfile_find(&b->kv, x->vs->v[i].name))
            return error_input(x->file, x->vs->v[i].line, "vary.%s: %s has no such key (%s needs"
                               " every varied key in every params file)", x->vs->v[i].name,
                               b->path, mode_names[x->vs->mode]);
    return RQ_OK;
}

static int expand_factorial(struct expansion *x, const struct base *b)
{
    size_t k = x->vs->count;
    const char *names[VARIATION_MAX_FACTORIAL], *roles[VARIATION_MAX_FACTORIAL];
    char values[VARIATION_MAX_FACTORIAL][512], tag[32];
    int rc = all_present(x, b);
    for (unsigned long mask = 0; rc == RQ_OK && mask < (1ul << k); mask++) {
        for (size_t i = 0; i < k && rc == RQ_OK; i++) {
            const struct variation *v = &x->vs->v[i];
            int high = (mask >> i) & 1;
            names[i] = v->name;
            roles[i] = high ? "high" : "low";
            rc = resolve(v, high ? v->high : v->low, kvfile_find(&b->kv, v->name)->value,
                         b->path, x->file, values[i], sizeof values[i]);
        }
        snprintf(tag, sizeof tag, "f%lu", mask);
        if (rc == RQ_OK)
            rc = emit(x, b, tag, (long)mask, names, values, roles, k);
    }
    return rc;
}

/* Cumulative steps: step k has the first k variations at HIGH. */
static int expand_steps(struct expansion *x, const struct base *b)
{
    size_t k = x->vs->count;
    const char *names[VARIATION_MAX], *roles[VARIATION_MAX];
    char values[VARIATION_MAX][512], tag[32];
    int rc = all_present(x, b);
    for (size_t i = 0; i < k && rc == RQ_OK; i++) {
        const struct variation *v = &x->vs->v[i];
        names[i] = v->name;
        roles[i] = "high";
        rc = resolve(v, v->high, kvfile_find(&b->kv, v->name)->value, b->path, x->file,
                     values[i], sizeof values[i]);
    }
    for (size_t step = 1; step <= k && rc == RQ_OK; step++) {
        snprintf(tag, sizeof tag, "step%zu", step);
        rc = emit(x, b, tag, (long)step, names, values, roles, step);
    }
    return rc;
}

/* McKay's Latin hypercube: per parameter a seeded permutation of the N strata and a
 * uniform point in each, LOW + (HIGH - LOW) (perm + u) / N. */
static int expand_lhs(struct expansion *x, const struct base *b)
{
    size_t k = x->vs->count, n = (size_t)(x->vs->samples ? x->vs->samples : 10);
    int rc = all_present(x, b);
    double lo[VARIATION_MAX], hi[VARIATION_MAX];
    for (size_t i = 0; i < k && rc == RQ_OK; i++) {
        const struct variation *v = &x->vs->v[i];
        char a[512], c[512];
        const char *bv = kvfile_find(&b->kv, v->name)->value;
        rc = resolve(v, v->low, bv, b->path, x->file, a, sizeof a);
        if (rc == RQ_OK)
            rc = resolve(v, v->high, bv, b->path, x->file, c, sizeof c);
        if (rc == RQ_OK && (!number_of(a, &lo[i]) || !number_of(c, &hi[i])))
            rc = error_input(x->file, v->line, "vary.%s: lhs needs numbers", v->name);
    }
    size_t *perm = rc == RQ_OK ? malloc(k * n * sizeof *perm) : NULL;
    double *u = perm ? malloc(k * n * sizeof *u) : NULL;
    if (rc == RQ_OK && !u)
        rc = error_run("out of memory");
    struct rng g;
    rng_seed(&g, x->vs->seed ? x->vs->seed : 1);
    for (size_t i = 0; i < k && rc == RQ_OK; i++) {
        size_t *p = perm + i * n;
        for (size_t j = 0; j < n; j++)
            p[j] = j;
        for (size_t j = n - 1; j > 0; j--) {      /* Fisher-Yates */
            size_t r = (size_t)(rng_uniform(&g) * (double)(j + 1)), t = p[j];
            p[j] = p[r];
            p[r] = t;
        }
        for (size_t j = 0; j < n; j++)
            u[i * n + j] = rng_uniform(&g);
    }
    for (size_t s = 0; s < n && rc == RQ_OK; s++) {
        const char *names[VARIATION_MAX], *roles[VARIATION_MAX];
        char values[VARIATION_MAX][512], tag[32];
        for (size_t i = 0; i < k; i++) {
            names[i] = x->vs->v[i].name;
            roles[i] = "sample";
            double f = ((double)perm[i * n + s] + u[i * n + s]) / (double)n;
            snprintf(values[i], sizeof values[i], "%.6g", lo[i] + (hi[i] - lo[i]) * f);
        }
        snprintf(tag, sizeof tag, "s%zu", s + 1);
        rc = emit(x, b, tag, (long)(s + 1), names, values, roles, k);
    }
    free(perm);
    free(u);
    return rc;
}

int variation_expand(const struct variation_set *vs, const char *campaign, const char *file,
                     char ***params, size_t *n)
{
    if (vs->count == 0)
        return RQ_OK;
    struct expansion x = {vs, campaign, file, NULL, 0, 0, NULL};
    char *buf = NULL, path[600];
    size_t blen = 0;
    int rc = RQ_OK;
    if (!(x.table = open_memstream(&buf, &blen)))
        rc = error_run("out of memory");
    static const char *const header[] = {"params", "base", "mode", "sample", "name", "value",
                                         "base_value", "role"};
    for (size_t k = 0; rc == RQ_OK && k < sizeof header / sizeof header[0]; k++)
        csv_put_text(x.table, header[k], k == 0);
    if (rc == RQ_OK)
        csv_end_row(x.table);
    size_t used[VARIATION_MAX] = {0};
    char near[VARIATION_MAX][128] = {{0}};   /* a base's key closest to an unknown name */
    for (size_t i = 0; i < *n && rc == RQ_OK; i++) {
        struct base b;
        rc = base_load(&b, (*params)[i]);
        if (rc == RQ_OK)
            rc = push_params(&x, (*params)[i]);
        for (size_t v = 0; v < vs->count && rc == RQ_OK; v++) {
            used[v] += kvfile_find(&b.kv, vs->v[v].name) != NULL;
            if (!used[v] && !near[v][0])
                closest_key(&b.kv, vs->v[v].name, near[v], sizeof near[v]);
        }
        if (rc == RQ_OK)
            rc = vs->mode == VARIATION_OAT ? expand_oat(&x, &b)
                 : vs->mode == VARIATION_FACTORIAL ? expand_factorial(&x, &b)
                 : vs->mode == VARIATION_STEPS ? expand_steps(&x, &b) : expand_lhs(&x, &b);
        base_release(&b);
    }
    for (size_t v = 0; v < vs->count && rc == RQ_OK; v++)
        if (!used[v] && near[v][0])
            rc = error_input(file, vs->v[v].line, "vary.%s: no params file of the campaign has "
                             "this key (did you mean 'vary.%s'?)", vs->v[v].name, near[v]);
        else if (!used[v])
            rc = error_input(file, vs->v[v].line, "vary.%s: no params file of the campaign has "
                             "this key", vs->v[v].name);
    if (x.table && fclose(x.table) != 0 && rc == RQ_OK)
        rc = error_run("out of memory");
    if (rc == RQ_OK)
        rc = mkdirs(campaign);
    if (rc == RQ_OK) {
        snprintf(path, sizeof path, "jobs/%s/%s", campaign, VARIATION_FILE);
        rc = write_if_different(path, buf, blen);
    }
    free(buf);
    if (rc < 0) {
        for (size_t i = 0; i < x.count; i++)
            free(x.params[i]);
        free(x.params);
        return rc;
    }
    for (size_t i = 0; i < *n; i++)
        free((*params)[i]);
    free(*params);
    *params = x.params;
    *n = x.count;
    return RQ_OK;
}

/* ---- reading the table ------------------------------------------------------------------ */

int variation_read(const char *path, struct variation_row **rows, size_t *n)
{
    *rows = NULL;
    *n = 0;
    if (access(path, F_OK) != 0)
        return 1;
    struct csv_table t;
    memset(&t, 0, sizeof t);
    int rc = csv_read(&t, path);
    if (rc < 0)
        return rc;
    static const char *const cols[] = {"params", "base", "mode", "sample", "name", "value",
                                       "base_value", "role"};
    int c[8];
    for (int k = 0; k < 8 && rc == RQ_OK; k++)
        if ((c[k] = csv_column(&t, cols[k])) < 0)
            rc = error_input(path, 1, "no column '%s'", cols[k]);
    if (rc == RQ_OK && t.rows && !(*rows = calloc(t.rows, sizeof **rows)))
        rc = error_run("out of memory");
    for (size_t r = 0; r < t.rows && rc == RQ_OK; r++) {
        struct variation_row *w = &(*rows)[r];
        snprintf(w->params, sizeof w->params, "%s", csv_cell(&t, r, c[0]));
        snprintf(w->base, sizeof w->base, "%s", csv_cell(&t, r, c[1]));
        snprintf(w->name, sizeof w->name, "%s", csv_cell(&t, r, c[4]));
        snprintf(w->value, sizeof w->value, "%s", csv_cell(&t, r, c[5]));
        snprintf(w->base_value, sizeof w->base_value, "%s", csv_cell(&t, r, c[6]));
        snprintf(w->role, sizeof w->role, "%s", csv_cell(&t, r, c[7]));
        w->sample = strtol(csv_cell(&t, r, c[3]), NULL, 10);
        const char *m = csv_cell(&t, r, c[2]);
        w->mode = VARIATION_OAT;
        for (int k = 0; k < 4; k++)
            if (!strcmp(m, mode_names[k]))
                w->mode = (enum variation_mode)k;
    }
    if (rc == RQ_OK)
        *n = t.rows;
    else {
        free(*rows);
        *rows = NULL;
    }
    csv_release(&t);
    return rc;
}
