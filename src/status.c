/* status.c — status.json, and the 'status' report from the queue and the journal. */
#include "status.h"
#include "error.h"
#include "job.h"
#include "journal.h"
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

static void json_number(char *buf, size_t size, double v, int digits)
{
    if (isfinite(v))
        snprintf(buf, size, "%.*g", digits, v);
    else
        snprintf(buf, size, "null");
}

/* Campaign names are [A-Za-z0-9_.-] (queue.c), so they need no JSON escaping. */
int status_write_json(const struct queue *q, const struct status_info *s)
{
    char text[2048], path[QUEUE_PATH_MAX], host[256] = "unknown", stamp[40];
    char el[32], eta[32], med[32], rate[32], pct[32];
    const struct progress_counts *c = &s->counts;
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
    gethostname(host, sizeof host);
    host[sizeof host - 1] = '\0';
    for (char *p = host; *p; p++)
        if (*p == '"' || *p == '\\' || (unsigned char)*p < 0x20)
            *p = '_';
    json_number(el, sizeof el, s->elapsed_s, 6);
    json_number(eta, sizeof eta, s->eta_s, 6);
    json_number(med, sizeof med, s->median_s, 6);
    json_number(rate, sizeof rate, s->jobs_per_min, 6);
    json_number(pct, sizeof pct, c->total ? 100.0 * (double)(c->done + c->failed) / (double)c->total
                                          : 100.0, 4);
    int n = snprintf(text, sizeof text,
        "{\n  \"campaign\": \"%s\",\n  \"state\": \"%s\",\n  \"pid\": %ld,\n  \"host\": \"%s\",\n"
        "  \"workers\": %d,\n  \"total\": %zu,\n  \"pending\": %zu,\n  \"running\": %zu,\n"
        "  \"done\": %zu,\n  \"failed\": %zu,\n  \"percent\": %s,\n  \"elapsed_s\": %s,\n"
        "  \"eta_s\": %s,\n  \"median_runtime_s\": %s,\n  \"jobs_per_min\": %s,\n"
        "  \"updated\": \"%s\"\n}\n",
        q->name, s->state, (long)getpid(), host, s->workers, c->total, c->pending, c->running,
        c->done, c->failed, pct, el, eta, med, rate, stamp);
    if (n < 0 || n >= (int)sizeof text)
        return error_run("status.json too long");
    return textfile_write_atomic(queue_file(q, "status.json", path), text, (size_t)n);
}

/* A runner holds the campaign lock: 1 and its "pid host" in who; 0 when none. */
static int runner_active(const struct queue *q, char *who, size_t size)
{
    char path[QUEUE_PATH_MAX];
    int fd = open(q->dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        return 0;
    int held = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    close(fd);
    snprintf(who, size, "unknown");
    if (!held)
        return 0;
    char *text = NULL;
    size_t len = 0;
    if (textfile_read(queue_file(q, "runner", path), &text, &len, 4096) == 0) {
        text[strcspn(text, "\n")] = '\0';
        snprintf(who, size, "%s", text);
        free(text);
    }
    return 1;
}

/* The integer after "key": in status.json, or fallback. */
static long json_long(const char *text, const char *key, long fallback)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = text ? strstr(text, pat) : NULL;
    return p ? strtol(p + strlen(pat), NULL, 10) : fallback;
}

static void report_failures(const struct queue *q, const struct journal_summary *js, FILE *fp)
{
    struct queue_ids ids;
    char log[QUEUE_PATH_MAX], label[160];
    if (queue_list(q, QUEUE_FAILED, &ids) < 0 || ids.count == 0) {
        queue_ids_release(&ids);
        return;
    }
    fprintf(fp, "failed jobs:\n");
    for (size_t i = 0; i < ids.count; i++) {
        const struct journal_job *jj = journal_find(js, ids.id[i]);
        job_label_file(queue_job_path(q, QUEUE_FAILED, ids.id[i], log), label, sizeof label);
        fprintf(fp, "  %s  %s: %s (%d attempt%s)  log: %s\n", ids.id[i], label,
                jj && *jj->reason ? jj->reason : "no reason in the journal",
                jj ? jj->starts : 0, jj && jj->starts == 1 ? "" : "s",
                queue_log_path(q, ids.id[i], log));
    }
    queue_ids_release(&ids);
}

/* CPU per job from the journal's cpu_s (user + system of the job's process): what a
 * campaign costs in core-seconds, whatever the load was while it ran. */
static void report_cpu(const struct journal_summary *js, size_t left, FILE *fp)
{
    if (!js->n_cpus)
        return;
    double sum = 0, med = progress_median_s(js->cpus, js->n_cpus);
    for (size_t i = 0; i < js->n_cpus; i++)
        sum += js->cpus[i];
    fprintf(fp, "CPU per job: median %.3g s, %.4g s in all over %zu job%s", med, sum, js->n_cpus,
            js->n_cpus == 1 ? "" : "s");
    if (left)
        fprintf(fp, "; about %.4g CPU s for the %zu left", med * (double)left, left);
    fprintf(fp, "\n");
}

int status_report(struct queue *q, FILE *fp)
{
    size_t n[QUEUE_NSTATES];
    struct journal_summary js;
    char path[QUEUE_PATH_MAX], who[300], eta[32];
    int rc = queue_count(q, n);
    if (rc < 0)
        return rc;
    if ((rc = journal_read(queue_file(q, "journal", path), &js)) < 0)
        return rc;
    size_t total = n[QUEUE_PENDING] + n[QUEUE_RUNNING] + n[QUEUE_DONE] + n[QUEUE_FAILED];
    fprintf(fp, "campaign %s (%s): %zu jobs, results in %s\n", q->name, q->dir, total, q->results);
    for (int s = 0; s < QUEUE_NSTATES; s++)
        if (s != QUEUE_STALE || n[s])
            fprintf(fp, "  %-8s %6zu\n", queue_state_names[s], n[s]);
    char *json = NULL;
    size_t len;
    /* A campaign only Slurm workers ran has no status.json: that is not an error. */
    const char *sj = queue_file(q, "status.json", path);
    if (access(sj, F_OK) != 0 || textfile_read(sj, &json, &len, 65536) < 0)
        json = NULL;
    int active = runner_active(q, who, sizeof who);
    long workers = json_long(json, "workers", sysconf(_SC_NPROCESSORS_ONLN));
    free(json);
    long pid = 0;
    char host[256] = "";
    if (active && sscanf(who, "%ld %255s", &pid, host) == 2)
        fprintf(fp, "runner: active (pid %ld on %s), %ld worker%s\n", pid, host, workers, workers == 1 ? "" : "s");
    else if (active)
        fprintf(fp, "runner: active (%s), %ld worker%s\n", who, workers, workers == 1 ? "" : "s");
    else
        fprintf(fp, "runner: none\n");
    double med = progress_median_s(js.runtimes, js.n_runtimes);
    size_t left = n[QUEUE_PENDING] + n[QUEUE_RUNNING];
    if (left && isfinite(med)) {
        double e = med * ((double)n[QUEUE_PENDING] + 0.5 * (double)n[QUEUE_RUNNING]) /
                   (double)(workers > 0 ? workers : 1);
        fprintf(fp, "ETA %s at %ld workers (median job %.3g s)%s\n", progress_hms(e, eta, sizeof eta),
                workers, med, active ? "" : ", once a runner is started");
    }
    report_cpu(&js, left, fp);
    if (total && n[QUEUE_DONE] == total)
        fprintf(fp, "all %zu jobs done\n", total);
    report_failures(q, &js, fp);
    journal_summary_release(&js);
    return RQ_OK;
}
