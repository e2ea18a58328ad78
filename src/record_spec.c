/* record_spec.c — the canonical spelling of a ground motion's spec (see record_spec.h).
 *
 * Invariant: record_spec_canonical is idempotent (the canonical form of a canonical
 * spec is itself), and a spec and its canonical form name the same motion: the same
 * file by the kernel's path resolution, the same numbers by strtod. */
#include "record_spec.h"
#include "error.h"
#include "record.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- paths -------------------------------------------------------------------------- */

/* 1 when out's last component can be folded with a following "..": a directory that is
 * not a symbolic link (for a link, the kernel's ".." is its target's parent) and not
 * ".." itself; a name that does not exist is kept, as the kernel would fail on it. */
static int foldable(const char *out, size_t n, int absolute)
{
    struct stat st;
    if (n <= (size_t)absolute)
        return 0;
    const char *slash = strrchr(out, '/'), *last = slash ? slash + 1 : out;
    if (!strcmp(last, ".."))
        return 0;
    return lstat(out, &st) == 0 && S_ISDIR(st.st_mode) && !S_ISLNK(st.st_mode);
}

/* path without "." components, repeated or trailing '/' and foldable DIR/.. into out;
 * 0 when it does not fit in size bytes. */
static int normalise(const char *path, char *out, size_t size)
{
    int absolute = path[0] == '/';
    size_t n = 0;
    if (size < 2)
        return 0;
    if (absolute)
        out[n++] = '/';
    out[n] = '\0';
    for (const char *p = path, *q; *p; p = q) {
        while (*p == '/')
            p++;
        for (q = p; *q && *q != '/'; q++)
            ;
        size_t len = (size_t)(q - p);
        int dotdot = len == 2 && p[0] == '.' && p[1] == '.';
        if (len == 0 || (len == 1 && p[0] == '.'))
            continue;
        if (dotdot && foldable(out, n, absolute)) {
            char *slash = strrchr(out, '/');
            n = !slash ? 0 : slash == out ? 1 : (size_t)(slash - out);
            out[n] = '\0';
            continue;
        }
        if (dotdot && absolute && n == 1)
            continue;   /* "/.." is "/" */
        if (n + 1 + len + 1 > size)
            return 0;
        if (n > (size_t)absolute)
            out[n++] = '/';
        memcpy(out + n, p, len);
        n += len;
        out[n] = '\0';
    }
    if (n == 0) {
        out[n++] = '.';
        out[n] = '\0';
    }
    return 1;
}

/* The part of absolute path a below root ("." for root itself), or NULL when a is not
 * inside root. */
static const char *below(const char *a, const char *root)
{
    size_t m = strlen(root);
    if (!strcmp(root, "/"))
        return a[0] == '/' ? (a[1] ? a + 1 : ".") : NULL;
    if (strncmp(a, root, m) || (a[m] != '/' && a[m] != '\0'))
        return NULL;
    return a[m] ? a + m + 1 : ".";
}

/* An absolute path outside root written through a symbolic link to a directory inside
 * it (/home/u/proj -> /data/proj): its directory's real path, when that is inside
 * root, and the file's own name, into out. The kernel resolves every lookup from the
 * file's directory (a manifest's data file, its '..') physically, so the two name
 * the same file with the same neighbours. 0 when there is no such form. */
static int below_real(const char *norm, const char *root, char *out, size_t size)
{
    char dir[PATH_MAX], real[PATH_MAX];
    const char *slash = strrchr(norm, '/'), *rel;
    if (!slash || !slash[1] || (size_t)(slash - norm) >= sizeof dir)
        return 0;
    if (slash == norm) {
        dir[0] = '/';
        dir[1] = '\0';
    } else {
        memcpy(dir, norm, (size_t)(slash - norm));
        dir[slash - norm] = '\0';
    }
    if (!realpath(dir, real))
        return 0;
    rel = below(real, root);
    if (!rel)
        return 0;
    int w = strcmp(rel, ".") ? snprintf(out, size, "%s/%s", rel, slash + 1)
                             : snprintf(out, size, "%s", slash + 1);
    return w >= 0 && (size_t)w < size;
}

/* The canonical path (record_spec.h) into out; 0 when it does not fit. */
static int canonical_path(const char *path, char *out, size_t size)
{
    char root[PATH_MAX], full[2 * PATH_MAX + 2], norm[2 * PATH_MAX + 2];
    if (!getcwd(root, sizeof root))
        return normalise(path, out, size);  /* no directory to be relative to */
    int w = path[0] == '/' ? snprintf(full, sizeof full, "%s", path)
                           : snprintf(full, sizeof full, "%s/%s", root, path);
    if (w < 0 || (size_t)w >= sizeof full || !normalise(full, norm, sizeof norm))
        return 0;
    int ok;
    const char *rel = below(norm, root);
    if (rel)
        ok = snprintf(out, size, "%s", rel) < (int)size;
    else if (path[0] == '/')
        ok = below_real(norm, root, out, size) || snprintf(out, size, "%s", norm) < (int)size;
    else
        ok = normalise(path, out, size);    /* ../shared/...: stays relative */
    /* a name without '/' is looked for on the records search path too (record_load):
     * "./x.dat" that is not here keeps its "./", so it is not found somewhere else */
    if (ok && strchr(path, '/') && !strchr(out, '/') && access(out, F_OK) != 0) {
        if (strlen(out) + 3 > size)
            return 0;
        memmove(out + 2, out, strlen(out) + 1);
        memcpy(out, "./", 2);
    }
    return ok;
}

/* ---- synthetic motions -------------------------------------------------------------- */

/* s[0..n) as a finite number > 0 in canonical text ("%.15g"), appended to out at *len
 * after a ':'; 0 when it is not one or does not fit. */
static int put_number(const char *s, size_t n, char *out, size_t size, size_t *len)
{
    char buf[64], *end;
    if (n == 0 || n >= sizeof buf)
        return 0;
    memcpy(buf, s, n);
    buf[n] = '\0';
    errno = 0;
    double v = strtod(buf, &end);
    if (*end || errno == ERANGE || !isfinite(v) || !(v > 0))
        return 0;
    int w = snprintf(out + *len, size - *len, ":%.15g", v);
    if (w < 0 || (size_t)w >= size - *len)
        return 0;
    *len += (size_t)w;
    return 1;
}

/* sine:CYCLES:FREQ_HZ[:DT_S] with canonical numbers, a DT_S equal to the default
 * (record.h) left out; 0 when spec is not well formed. */
static int canonical_sine(const char *spec, char *out, size_t size)
{
    size_t len = (size_t)snprintf(out, size, "sine"), fields = 0, freq_end = 0;
    for (const char *p = spec + 5, *q;; p = q + 1) {
        q = strchr(p, ':');
        if (!q)
            q = p + strlen(p);
        if (++fields > 3 || !put_number(p, (size_t)(q - p), out, size, &len))
            return 0;
        if (fields == 2)
            freq_end = len;
        if (!*q)
            break;
    }
    if (fields == 3) {
        const char *f = strchr(out + 5, ':') + 1, *dt = strrchr(out, ':') + 1;
        if (fabs(strtod(dt, NULL) * RECORD_SINE_SAMPLES_PER_CYCLE * strtod(f, NULL) - 1.0) <= 1e-12)
            out[freq_end] = '\0';
    }
    return fields >= 2;
}

/* stochastic:SITE:SEED, SITE canonical, SEED a decimal integer (1 when not given, as
 * stochastic_load reads it); 0 when spec is not well formed. */
static int canonical_stochastic(const char *spec, char *out, size_t size)
{
    char site[PATH_MAX], path[PATH_MAX];
    const char *s = spec + 11, *colon = strrchr(s, ':');
    size_t n = colon ? (size_t)(colon - s) : strlen(s);
    unsigned long long seed = 1;
    if (n == 0 || n >= sizeof site)
        return 0;
    if (colon) {
        char *end;
        errno = 0;
        seed = strtoull(colon + 1, &end, 10);
        if (end == colon + 1 || *end || errno == ERANGE || colon[1] == '-')
            return 0;
    }
    memcpy(site, s, n);
    site[n] = '\0';
    if (!canonical_path(site, path, sizeof path))
        return 0;
    int w = snprintf(out, size, "stochastic:%s:%llu", path, seed);
    return w >= 0 && (size_t)w < size;
}

int record_spec_canonical(const char *spec, char **out)
{
    char buf[PATH_MAX + 64];
    int ok = 0;
    if (!strncmp(spec, "sine:", 5))
        ok = canonical_sine(spec, buf, sizeof buf);
    else if (!strncmp(spec, "stochastic:", 11))
        ok = canonical_stochastic(spec, buf, sizeof buf);
    else if (*spec)
        ok = canonical_path(spec, buf, sizeof buf);
    *out = strdup(ok ? buf : spec);
    return *out ? RQ_OK : error_run("out of memory");
}

int record_spec_canonical_path(const char *path, char **out)
{
    char buf[PATH_MAX + 64];
    int ok = *path && canonical_path(path, buf, sizeof buf);
    *out = strdup(ok ? buf : path);
    return *out ? RQ_OK : error_run("out of memory");
}
