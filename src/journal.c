/* journal.c — append-only fsync'ed event log of a campaign, and its reader. */
#include "journal.h"
#include "error.h"
#include "textfile.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <time.h>
#include <unistd.h>

#define JOURNAL_LINE_MAX 2048

int journal_open(struct journal *j, const char *path)
{
    memset(j, 0, sizeof *j);
    j->fd = textfile_open_append(path, O_RDWR | O_APPEND);   /* read: the last byte */
    if (j->fd < 0)
        return j->fd;
    j->path = strdup(path);
    if (!j->path) {
        journal_close(j);
        return error_run("out of memory");
    }
    if (gethostname(j->host, sizeof j->host) != 0)
        snprintf(j->host, sizeof j->host, "unknown");
    j->host[sizeof j->host - 1] = '\0';
    for (char *p = j->host; *p; p++)
        if (*p == ' ' || *p == '"')
            *p = '_';
    return RQ_OK;
}

void journal_close(struct journal *j)
{
    if (j->fd >= 0)
        close(j->fd);
    free(j->path);
    j->fd = -1;
    j->path = NULL;
}

const char *journal_quote(char *buf, size_t size, const char *value)
{
    int blank = strpbrk(value, " \t") != NULL || !*value;
    size_t k = 0;
    if (blank && k + 1 < size)
        buf[k++] = '"';
    for (const char *p = value; *p && k + 2 < size; p++)
        buf[k++] = *p == '"' ? '\'' : (*p == '\n' || *p == '\r') ? ' ' : *p;
    if (blank && k + 1 < size)
        buf[k++] = '"';
    buf[k] = '\0';
    return buf;
}

/* Under the lock: where the file ends, and whether a line must first be ended there (a
 * writer cut short by a full disk or a crash left half a line, which the reader would
 * otherwise glue onto this one). */
static off_t journal_end(int fd, int *needs_newline)
{
    char last = '\n';
    off_t end = lseek(fd, 0, SEEK_END);
    *needs_newline = end > 0 && pread(fd, &last, 1, end - 1) == 1 && last != '\n';
    return end;
}

static int journal_append(struct journal *j, const char *event, const char *id,
                          const char *fields, int sync)
{
    char line[JOURNAL_LINE_MAX], stamp[40];
    struct timespec ts;
    struct tm tm;
    clock_gettime(CLOCK_REALTIME, &ts);
    gmtime_r(&ts.tv_sec, &tm);
    strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &tm);
    int n = snprintf(line + 1, sizeof line - 1, "%s.%03ldZ %s%s%s%s%s host=%s pid=%ld\n", stamp,
                     ts.tv_nsec / 1000000L, event, id ? " id=" : "", id ? id : "",
                     fields && *fields ? " " : "", fields ? fields : "", j->host,
                     (long)getpid());
    if (n < 0 || n >= (int)sizeof line - 1)
        return error_run("journal line too long for %s", j->path);
    /* The lock orders appends from other hosts too: over NFS, O_APPEND alone is not
     * atomic between clients, and taking a lock makes the client see the file's end. */
    while (flock(j->fd, LOCK_EX) != 0)
        if (errno != EINTR)
            return error_run("cannot lock %s: %s", j->path, strerror(errno));
    int newline;
    off_t end = journal_end(j->fd, &newline);
    char *start = line + 1;
    if (newline) {
        *--start = '\n';
        n++;
    }
    ssize_t w;
    do
        w = write(j->fd, start, (size_t)n);
    while (w < 0 && errno == EINTR);
    int e = errno, rc = RQ_OK;
    if (w != n) {
        rc = error_run("cannot append to %s: %s", j->path, w < 0 ? strerror(e) : "short write");
        /* no half line stays behind: back to where the file ended */
        if (w > 0 && end >= 0 && ftruncate(j->fd, end) != 0)
            error_warn("cannot truncate %s back to %lld bytes: %s", j->path, (long long)end,
                       strerror(errno));
    } else if (sync && fsync(j->fd) != 0) {
        rc = error_run("cannot fsync %s: %s", j->path, strerror(errno));
    }
    flock(j->fd, LOCK_UN);
    return rc;
}

int journal_write(struct journal *j, const char *event, const char *id, const char *fields)
{
    return journal_append(j, event, id, fields, 1);
}

int journal_sync(struct journal *j)
{
    if (fsync(j->fd) != 0)
        return error_run("cannot fsync %s: %s", j->path, strerror(errno));
    return RQ_OK;
}

int journal_write_lazy(struct journal *j, const char *event, const char *id, const char *fields)
{
    return journal_append(j, event, id, fields, 0);
}

/* ---- reading ------------------------------------------------------------------ */

struct event {
    char id[17];
    size_t order;           /* line index: keeps events of one job in file order */
    char kind[12];
    char outcome[16];
    char reason[200];
    double runtime_s, cpu_s;
};

/* Value of key in a line of "k=v" tokens (quoted values allowed), into buf. */
static int field(const char *line, const char *key, char *buf, size_t size)
{
    size_t kl = strlen(key);
    for (const char *p = line; (p = strstr(p, key)) != NULL; p += kl) {
        if ((p != line && p[-1] != ' ') || p[kl] != '=')
            continue;
        const char *v = p + kl + 1, *e;
        if (*v == '"') {
            v++;
            e = strchr(v, '"');
            if (!e)
                e = v + strlen(v);
        } else {
            e = v + strcspn(v, " \n");
        }
        size_t n = (size_t)(e - v) < size - 1 ? (size_t)(e - v) : size - 1;
        memcpy(buf, v, n);
        buf[n] = '\0';
        return 1;
    }
    return 0;
}

static int cmp_event(const void *a, const void *b)
{
    const struct event *x = a, *y = b;
    int c = strcmp(x->id, y->id);
    return c ? c : (x->order > y->order) - (x->order < y->order);
}

static int parse_events(const char *text, struct event **out, size_t *count)
{
    size_t n = 0, alloc = 0, order = 0;
    struct event *ev = NULL;
    for (const char *line = text; *line; order++) {
        const char *end = strchr(line, '\n');
        size_t len = end ? (size_t)(end - line) : strlen(line);
        char buf[JOURNAL_LINE_MAX], tmp[64];
        if (len < sizeof buf) {
            memcpy(buf, line, len);
            buf[len] = '\0';
            const char *sp = strchr(buf, ' ');
            if (sp && field(buf, "id", tmp, sizeof tmp) && strlen(tmp) == 16) {
                if (n == alloc) {
                    alloc = alloc ? 2 * alloc : 256;
                    struct event *p = realloc(ev, alloc * sizeof *p);
                    if (!p) {
                        free(ev);
                        return error_run("out of memory reading the journal");
                    }
                    ev = p;
                }
                struct event *e = &ev[n++];
                memset(e, 0, sizeof *e);
                memcpy(e->id, tmp, 17);
                e->order = order;
                sscanf(sp + 1, "%11s", e->kind);
                field(buf, "outcome", e->outcome, sizeof e->outcome);
                field(buf, "reason", e->reason, sizeof e->reason);
                e->runtime_s = field(buf, "runtime_s", tmp, sizeof tmp) ? atof(tmp) : NAN;
                e->cpu_s = field(buf, "cpu_s", tmp, sizeof tmp) ? atof(tmp) : NAN;
            }
        }
        line += len + (end ? 1 : 0);
    }
    *out = ev;
    *count = n;
    return RQ_OK;
}

static int push_value(double **v, size_t *n, size_t *alloc, double x)
{
    if (*n == *alloc) {
        size_t a = *alloc ? 2 * *alloc : 256;
        double *p = realloc(*v, a * sizeof *p);
        if (!p)
            return error_run("out of memory");
        *v = p;
        *alloc = a;
    }
    (*v)[(*n)++] = x;
    return RQ_OK;
}

static void fold_event(struct journal_job *jj, const struct event *e)
{
    if (!strcmp(e->kind, "start")) {
        jj->starts++;
        jj->open_attempt = 1;
        jj->interrupted = 1;
    } else if (!strcmp(e->kind, "end")) {
        jj->open_attempt = 0;
        jj->interrupted = !strcmp(e->outcome, "interrupted");
        snprintf(jj->last_outcome, sizeof jj->last_outcome, "%s", e->outcome);
        if (!strcmp(e->outcome, "ok")) {
            jj->runtime_s = e->runtime_s;
            jj->cpu_s = e->cpu_s;
        } else if (!jj->interrupted) {
            jj->failures++;
            jj->badinput = !strcmp(e->outcome, "badinput");
            snprintf(jj->reason, sizeof jj->reason, "%s", e->reason);
        }
    } else if (!strcmp(e->kind, "done")) {
        jj->done = 1;
    } else if (!strcmp(e->kind, "requeue")) {
        jj->done = 0;
        jj->open_attempt = 0;
    }
}

int journal_read(const char *path, struct journal_summary *s)
{
    char *text = NULL;
    size_t len = 0, n = 0;
    struct event *ev = NULL;
    memset(s, 0, sizeof *s);
    if (access(path, F_OK) != 0)
        return RQ_OK;
    int rc = textfile_read(path, &text, &len, (size_t)1 << 30);
    if (rc < 0)
        return rc;
    rc = parse_events(text, &ev, &n);
    free(text);
    if (rc < 0)
        return rc;
    /* runtimes in file order, for the median, before sorting by id */
    for (size_t i = 0; i < n && rc == RQ_OK; i++) {
        if (strcmp(ev[i].kind, "end") || strcmp(ev[i].outcome, "ok"))
            continue;
        if (isfinite(ev[i].runtime_s))
            rc = push_value(&s->runtimes, &s->n_runtimes, &s->alloc_runtimes, ev[i].runtime_s);
        if (rc == RQ_OK && isfinite(ev[i].cpu_s))
            rc = push_value(&s->cpus, &s->n_cpus, &s->alloc_cpus, ev[i].cpu_s);
    }
    if (n > 1)
        qsort(ev, n, sizeof *ev, cmp_event);
    for (size_t i = 0; i < n && rc == RQ_OK; i++) {
        if (i == 0 || strcmp(ev[i].id, ev[i - 1].id)) {
            if (s->count == s->alloc) {
                size_t a = s->alloc ? 2 * s->alloc : 256;
                struct journal_job *p = realloc(s->jobs, a * sizeof *p);
                if (!p) {
                    rc = error_run("out of memory");
                    break;
                }
                s->jobs = p;
                s->alloc = a;
            }
            memset(&s->jobs[s->count], 0, sizeof s->jobs[0]);
            memcpy(s->jobs[s->count].id, ev[i].id, 17);
            s->jobs[s->count].runtime_s = NAN;
            s->jobs[s->count].cpu_s = NAN;
            s->count++;
        }
        fold_event(&s->jobs[s->count - 1], &ev[i]);
    }
    free(ev);
    if (rc < 0)
        journal_summary_release(s);
    return rc;
}

static int cmp_job_id(const void *key, const void *elem)
{
    return strcmp(key, ((const struct journal_job *)elem)->id);
}

const struct journal_job *journal_find(const struct journal_summary *s, const char *id)
{
    if (!s->count)
        return NULL;
    return bsearch(id, s->jobs, s->count, sizeof s->jobs[0], cmp_job_id);
}

void journal_summary_release(struct journal_summary *s)
{
    free(s->jobs);
    free(s->runtimes);
    free(s->cpus);
    memset(s, 0, sizeof *s);
}
