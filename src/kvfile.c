/* kvfile.c — reader of "key = value" files (see kvfile.h for the syntax). */
#include "kvfile.h"
#include "error.h"
#include "suggest.h"
#include "textfile.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *dup_range(const char *s, size_t n)
{
    char *p = malloc(n + 1);
    if (!p)
        return NULL;
    memcpy(p, s, n);
    p[n] = '\0';
    return p;
}

static int valid_key(const char *s, size_t n)
{
    if (n == 0)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (!isalnum((unsigned char)s[i]) && s[i] != '_' && s[i] != '.' && s[i] != '-')
            return 0;
    return 1;
}

struct kv_entry *kvfile_find(const struct kvfile *kv, const char *key)
{
    for (size_t i = 0; i < kv->count; i++)
        if (strcmp(kv->entries[i].key, key) == 0)
            return &kv->entries[i];
    return NULL;
}

/* Note that a reader asked for key (its name is copied: keys may be built). Without
 * memory the note is dropped: it only feeds a suggestion. */
static void note_asked(const struct kvfile *kv, const char *key)
{
    struct kvfile_asked *a = kv->asked;
    if (!a)
        return;
    for (size_t i = 0; i < a->count; i++)
        if (!strcmp(a->key[i], key))
            return;
    if (a->count == a->alloc) {
        size_t n = a->alloc ? 2 * a->alloc : 32;
        char **p = realloc(a->key, n * sizeof *p);
        if (!p)
            return;
        a->key = p;
        a->alloc = n;
    }
    if ((a->key[a->count] = strdup(key)) != NULL)
        a->count++;
}

int kvfile_set(struct kvfile *kv, const char *key, const char *value, long line)
{
    struct kv_entry *e = kvfile_find(kv, key);
    if (!kv->asked && !(kv->asked = calloc(1, sizeof *kv->asked)))
        return error_run("out of memory");
    char *v = strdup(value);
    if (!v)
        return error_run("out of memory");
    if (e) {
        free(e->value);
        e->value = v;
        e->line = line;
        return RQ_OK;
    }
    if (kv->count == kv->alloc) {
        size_t n = kv->alloc ? 2 * kv->alloc : 16;
        struct kv_entry *p = realloc(kv->entries, n * sizeof *p);
        if (!p) {
            free(v);
            return error_run("out of memory");
        }
        kv->entries = p;
        kv->alloc = n;
    }
    e = &kv->entries[kv->count];
    e->key = strdup(key);
    if (!e->key) {
        free(v);
        return error_run("out of memory");
    }
    e->value = v;
    e->line = line;
    e->used = 0;
    kv->count++;
    return RQ_OK;
}

int kvfile_set_arg(struct kvfile *kv, const char *word)
{
    const char *eq = strchr(word, '=');
    if (!eq || !valid_key(word, (size_t)(eq - word)))
        return error_input("command line", 0, "expected key=value, got '%s'", word);
    char *key = dup_range(word, (size_t)(eq - word));
    if (!key)
        return error_run("out of memory");
    int rc = kvfile_set(kv, key, eq + 1, RQ_LINE_COMMAND_LINE);
    free(key);
    return rc;
}

/* One line (without its end) into kv. */
static int parse_line(struct kvfile *kv, const char *s, size_t n, long lineno)
{
    size_t a = 0, b = n;
    /* strip a comment: '#' at the start or after whitespace */
    for (size_t i = 0; i < n; i++)
        if (s[i] == '#' && (i == 0 || isspace((unsigned char)s[i - 1]))) {
            b = i;
            break;
        }
    while (a < b && isspace((unsigned char)s[a]))
        a++;
    while (b > a && isspace((unsigned char)s[b - 1]))
        b--;
    if (a == b)
        return RQ_OK;
    const char *eq = memchr(s + a, '=', b - a);
    if (!eq)
        return error_input(kv->path, lineno, "expected 'key = value'");
    size_t ke = (size_t)(eq - s);
    while (ke > a && isspace((unsigned char)s[ke - 1]))
        ke--;
    size_t vs = (size_t)(eq - s) + 1;
    while (vs < b && isspace((unsigned char)s[vs]))
        vs++;
    if (!valid_key(s + a, ke - a))
        return error_input(kv->path, lineno, "invalid key '%.*s'", (int)(ke - a), s + a);
    char *key = dup_range(s + a, ke - a);
    char *value = dup_range(s + vs, b - vs);
    int rc = RQ_OK;
    if (!key || !value) {
        rc = error_run("out of memory");
        goto done;
    }
    if (kvfile_find(kv, key)) {
        rc = error_input(kv->path, lineno, "key '%s' given twice", key);
        goto done;
    }
    rc = kvfile_set(kv, key, value, lineno);
done:
    free(key);
    free(value);
    return rc;
}

int kvfile_parse(struct kvfile *kv, const char *name, const char *text, size_t len)
{
    if (!kv->path) {
        kv->path = strdup(name);
        if (!kv->path)
            return error_run("out of memory");
    }
    if (memchr(text, '\0', len))
        return error_input(name, textfile_line_of(text, (size_t)((const char *)memchr(text, '\0', len) - text)),
                           "binary data (NUL byte) in a text file");
    long lineno = 1;
    /* a UTF-8 byte order mark before the first key is not part of it */
    size_t start = len >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3) ? 3 : 0;
    for (size_t i = start; i <= len; i++) {
        if (i == len || text[i] == '\n') {
            size_t n = i - start;
            if (n > 0 && text[start + n - 1] == '\r')
                n--;
            int rc = parse_line(kv, text + start, n, lineno);
            if (rc < 0)
                return rc;
            lineno++;
            start = i + 1;
        }
    }
    return RQ_OK;
}

int kvfile_read(struct kvfile *kv, const char *path)
{
    size_t len = 0;
    char *text = NULL;
    int rc = textfile_read(path, &text, &len, TEXTFILE_MAX_SMALL);
    if (rc < 0)
        return rc;
    rc = kvfile_parse(kv, path, text, len);
    free(text);
    return rc;
}

/* A required key absent: at the line of the file's key closest to it when one is a
 * misspelling of it (at most MISSPELT_EDITS edits: 'bogie_mas_kg' for 'bogie_mass_kg';
 * 'rail_profile', four from 'wheel_profile', is a key of its own not read yet), else at
 * the file. */
#define MISSPELT_EDITS 2
static int missing_key(const struct kvfile *kv, const char *key)
{
    const struct kv_entry *near = NULL;
    size_t best = SIZE_MAX;
    for (size_t i = 0; i < kv->count; i++) {
        const char *name = kv->entries[i].key;
        size_t d = suggest_distance(key, name);
        if (!kv->entries[i].used && d < best && d <= MISSPELT_EDITS && suggest_closest(key, &name, 1)) {
            best = d;
            near = &kv->entries[i];
        }
    }
    if (near)
        return error_input(kv->path, near->line, "missing key '%s' (is '%s' here meant?)", key, near->key);
    return error_input(kv->path, 0, "missing key '%s'", key);
}

int kvfile_get_string(const struct kvfile *kv, const char *key, const char **out, int required)
{
    struct kv_entry *e = kvfile_find(kv, key);
    note_asked(kv, key);
    if (!e) {
        if (required)
            return missing_key(kv, key);
        return 1;
    }
    e->used = 1;
    *out = e->value;
    return RQ_OK;
}

int kvfile_get_double(const struct kvfile *kv, const char *key, double *out, int required)
{
    const char *s = NULL;
    int rc = kvfile_get_string(kv, key, &s, required);
    if (rc != RQ_OK)
        return rc;
    struct kv_entry *e = kvfile_find(kv, key);
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    while (*end && isspace((unsigned char)*end))
        end++;
    if (end == s || *end || errno == ERANGE || !isfinite(v))
        return error_input(kv->path, e->line, "key '%s': '%s' is not a finite number", key, s);
    *out = v;
    return RQ_OK;
}

int kvfile_get_long(const struct kvfile *kv, const char *key, long *out, int required)
{
    const char *s = NULL;
    int rc = kvfile_get_string(kv, key, &s, required);
    if (rc != RQ_OK)
        return rc;
    struct kv_entry *e = kvfile_find(kv, key);
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno == ERANGE)
        return error_input(kv->path, e->line, "key '%s': '%s' is not an integer", key, s);
    *out = v;
    return RQ_OK;
}

int kvfile_get_overridable(const struct kvfile *kv, const char *key, const char *override,
                           const char **out)
{
    if (override) {
        const char *ignored;
        *out = override;
        return kvfile_get_string(kv, key, &ignored, 0) < 0 ? RQ_ERR_INPUT : RQ_OK;
    }
    return kvfile_get_string(kv, key, out, 1);
}

int kvfile_get_choice(const struct kvfile *kv, const char *key, const char *override,
                      const char *const *names, int n, int *index)
{
    const char *v = NULL;
    int rc = kvfile_get_overridable(kv, key, override, &v);
    if (rc < 0)
        return rc;
    for (int i = 0; i < n; i++)
        if (!strcmp(v, names[i])) {
            *index = i;
            return RQ_OK;
        }
    char expected[256];
    size_t len = 0;
    expected[0] = '\0';
    for (int i = 0; i < n && len < sizeof expected; i++)
        len += (size_t)snprintf(expected + len, sizeof expected - len, "%s%s",
                                i == 0 ? "" : i == n - 1 ? " or " : ", ", names[i]);
    if (override)
        return error_input("command line", 0, "%s '%s': expected %s", key, v, expected);
    return error_input(kv->path, kvfile_find(kv, key)->line, "%s '%s': expected %s", key, v,
                       expected);
}

/* Plausible magnitudes of a parameter by the unit its name ends with (chosen: a few
 * orders of magnitude beyond any railway vehicle or track, so that a typing error such
 * as 1e300 kg or 1e-300 kg is bad input naming FILE:LINE, not a failed run). The first
 * suffix that matches counts; a name without a unit (ratios, coefficients, counts)
 * takes the last row. */
static const struct plausible {
    const char *suffix;
    double lo, hi;
    const char *unit;
} plausible[] = {
    {"_kg_m2", 1e-3, 1e8, " kg m^2"}, {"_kg_per_m3", 1, 1e5, " kg/m^3"}, {"_kg", 1, 1e6, " kg"},
    {"_ns_per_m3", 0, 1e12, " N s/m^3"}, {"_n_per_m3", 0, 1e14, " N/m^3"},
    {"_ns_per_m", 0, 1e10, " N s/m"}, {"_n_per_m", 0, 1e12, " N/m"}, {"_n_m", 0, 1e9, " N m"},
    {"_n", 0, 1e10, " N"}, {"_pa", 1e3, 1e13, " Pa"}, {"_m_s", 0, 1e3, " m/s"},
    {"_m2", 0, 1, " m^2"}, {"_m4", 0, 1e-2, " m^4"}, {"_m", 0, 1e3, " m"},
    {"_deg", 0, 90, " deg"}, {"_inv", 0, 1e4, ""}, {"", 0, 1e3, ""},
};

static const struct plausible *plausible_for(const char *key)
{
    size_t n = strlen(key), count = sizeof plausible / sizeof plausible[0];
    for (size_t i = 0; i + 1 < count; i++) {
        size_t m = strlen(plausible[i].suffix);
        if (n > m && !strcmp(key + n - m, plausible[i].suffix))
            return &plausible[i];
    }
    return &plausible[count - 1];
}

int kvfile_get_numbers(const struct kvfile *kv, const struct kvfile_number *keys, size_t n,
                       void *base)
{
    for (size_t i = 0; i < n; i++) {
        double *dst = (double *)((char *)base + keys[i].offset);
        int rc = kvfile_get_double(kv, keys[i].key, dst, 1);
        if (rc < 0)
            return rc;
        if (keys[i].positive ? !(*dst > 0) : !(*dst >= 0))
            return error_input(kv->path, kvfile_find(kv, keys[i].key)->line, "%s = %g must be %s",
                               keys[i].key, *dst, keys[i].positive ? "> 0" : ">= 0");
        const struct plausible *p = plausible_for(keys[i].key);
        if (!(*dst >= p->lo && *dst <= p->hi))
            return error_input(kv->path, kvfile_find(kv, keys[i].key)->line,
                               "%s = %g%s is outside [%g, %g]%s, the plausible range for a railway "
                               "vehicle or track", keys[i].key, *dst, p->unit, p->lo, p->hi, p->unit);
    }
    return RQ_OK;
}

int kvfile_check_unused(const struct kvfile *kv)
{
    for (size_t i = 0; i < kv->count; i++) {
        const struct kv_entry *e = &kv->entries[i];
        if (e->used)
            continue;
        const char *near = kv->asked ? suggest_closest(e->key, (const char *const *)kv->asked->key,
                                                       kv->asked->count) : NULL;
        const char *pre = kv->unknown_prefix ? kv->unknown_prefix : "";
        if (near)
            return error_input(kv->path, e->line, "unknown key '%s%s' (did you mean '%s%s'?)", pre,
                               e->key, pre, near);
        return error_input(kv->path, e->line, "unknown key '%s%s'", pre, e->key);
    }
    return RQ_OK;
}

char *kvfile_format(const struct kvfile *kv, size_t *len)
{
    size_t n = 1;
    for (size_t i = 0; i < kv->count; i++)
        n += strlen(kv->entries[i].key) + strlen(kv->entries[i].value) + 4;
    char *out = malloc(n), *p = out;
    if (!out)
        return NULL;
    for (size_t i = 0; i < kv->count; i++)
        p += sprintf(p, "%s = %s\n", kv->entries[i].key, kv->entries[i].value);
    *p = '\0';
    if (len)
        *len = (size_t)(p - out);
    return out;
}

void kvfile_release(struct kvfile *kv)
{
    for (size_t i = 0; i < kv->count; i++) {
        free(kv->entries[i].key);
        free(kv->entries[i].value);
    }
    free(kv->entries);
    free(kv->path);
    if (kv->asked) {
        for (size_t i = 0; i < kv->asked->count; i++)
            free(kv->asked->key[i]);
        free(kv->asked->key);
        free(kv->asked);
        kv->asked = NULL;
    }
    kv->entries = NULL;
    kv->path = NULL;
    kv->count = kv->alloc = 0;
}
