/* spool.c — the process spooler: slots of running jobs, one event loop, outcomes,
 * retries, timeouts, signals (see spool.h for the contract). */
#include "spool.h"
#include "child.h"
#include "error.h"
#include "job.h"
#include "joblog.h"
#include "status.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <sys/select.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

#define SPOOL_STATUS_EVERY_S 1.0
#define SPOOL_RETRY_LATER_S 0.1

/* ---- signals: the handlers only count ------------------------------------------ */

static volatile sig_atomic_t spool_stop_signals;
static volatile sig_atomic_t spool_child_signals;

static void on_stop(int sig)
{
    (void)sig;
    spool_stop_signals++;
}

static void on_child(int sig)
{
    (void)sig;
    spool_child_signals++;
}

static const int handled[] = {SIGINT, SIGTERM, SIGHUP, SIGCHLD};
#define N_HANDLED (sizeof handled / sizeof handled[0])

struct signal_state {
    struct sigaction old[N_HANDLED];
    sigset_t old_mask, wait_mask;
};

/* Block the signals we handle; pselect() with wait_mask is the only place they land.
 * A stop signal that was ignored when we started (nohup, a background job of a
 * script) stays ignored, as the shell's convention asks. */
static void signals_install(struct signal_state *ss)
{
    sigset_t block;
    sigemptyset(&block);
    for (size_t i = 0; i < N_HANDLED; i++)
        sigaddset(&block, handled[i]);
    sigprocmask(SIG_BLOCK, &block, &ss->old_mask);
    ss->wait_mask = ss->old_mask;
    for (size_t i = 0; i < N_HANDLED; i++) {
        struct sigaction sa;
        sigaction(handled[i], NULL, &ss->old[i]);
        sigdelset(&ss->wait_mask, handled[i]);
        if (handled[i] != SIGCHLD && ss->old[i].sa_handler == SIG_IGN)
            continue;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = handled[i] == SIGCHLD ? on_child : on_stop;
        sa.sa_mask = block;
        sigaction(handled[i], &sa, NULL);
    }
    spool_stop_signals = 0;
    spool_child_signals = 0;
}

static void signals_restore(struct signal_state *ss)
{
    for (size_t i = 0; i < N_HANDLED; i++)
        sigaction(handled[i], &ss->old[i], NULL);
    sigprocmask(SIG_SETMASK, &ss->old_mask, NULL);
}

static const char *signal_name(int sig)
{
    static const struct { int sig; const char *name; } names[] = {
        {SIGSEGV, "SIGSEGV"}, {SIGABRT, "SIGABRT"}, {SIGKILL, "SIGKILL"}, {SIGTERM, "SIGTERM"},
        {SIGINT, "SIGINT"},   {SIGBUS, "SIGBUS"},   {SIGFPE, "SIGFPE"},   {SIGILL, "SIGILL"},
        {SIGHUP, "SIGHUP"},   {SIGPIPE, "SIGPIPE"}, {SIGXFSZ, "SIGXFSZ"}, {SIGQUIT, "SIGQUIT"},
        {SIGXCPU, "SIGXCPU"}, {SIGTRAP, "SIGTRAP"}, {SIGSYS, "SIGSYS"},
    };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (names[i].sig == sig)
            return names[i].name;
    return "signal";
}

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double unix_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- the spooler's state ------------------------------------------------------ */

struct slot {
    int busy;
    struct child child;
    struct queue_job job;
    int prior;              /* attempts begun before this run (journal) */
    int tries;              /* attempts begun in this run */
    double started_s, deadline_s, kill_at_s;
    int timed_out, stopped;
    long job_pid;           /* the attempt's process, for the journal */
    double started_unix_s;  /* wall clock at the start, for the job log */
    char label[128];        /* what the job is (job_label), for people */
    char env_attempt[48], env_id[48];
};

enum outcome { OUT_OK, OUT_FAILED, OUT_TIMEOUT, OUT_BADINPUT, OUT_INTERRUPTED };

/* A job that has ended, waiting for commit_all (its lock still held). */
struct spool_commit {
    struct queue_job job;
    enum queue_state to;
};
static const char *const outcome_names[] = {"ok", "failed", "timeout", "badinput", "interrupted"};

struct spool {
    struct queue *q;
    struct journal *jr;
    const struct spool_options *o;
    struct spool_source *src;
    struct spool_result *res;
    struct journal_summary history;
    struct slot *slots;
    struct spool_commit *commits;   /* 2 per slot: a settle and a failed start */
    int n_commits, max_commits;
    struct progress progress;
    struct progress_counts counts;
    struct joblog joblog;
    const char *exe;
    char **env;             /* environ without our variables, + 2 slots + NULL */
    size_t env_base;
    int stopping, killing, halted, fatal;
    double t0_s, last_status_s, elapsed_before_s;
};

static int make_env(struct spool *sp)
{
    size_t n = 0;
    while (environ && environ[n])
        n++;
    sp->env = calloc(n + 3, sizeof *sp->env);
    if (!sp->env)
        return error_run("out of memory");
    for (size_t i = 0; i < n; i++)
        if (strncmp(environ[i], SPOOL_ENV_ATTEMPT "=", sizeof SPOOL_ENV_ATTEMPT) &&
            strncmp(environ[i], SPOOL_ENV_JOB_ID "=", sizeof SPOOL_ENV_JOB_ID))
            sp->env[sp->env_base++] = environ[i];
    return RQ_OK;
}

static void write_status(struct spool *sp, const char *state, double now)
{
    if (!sp->o->write_status)
        return;
    struct status_info si;
    si.state = state;
    si.workers = sp->o->jobs;
    si.counts = sp->counts;
    si.elapsed_s = sp->elapsed_before_s + now - sp->t0_s;
    si.eta_s = progress_eta_now_s(&sp->progress, &sp->counts, now);
    si.median_s = progress_median_s(sp->progress.runtimes, sp->progress.n);
    si.jobs_per_min = progress_jobs_per_min(&sp->progress, now);
    sp->last_status_s = now;
    if (status_write_json(sp->q, &si) < 0)
        error_warn("status.json of %s not updated", sp->q->name);
}

/* ---- one attempt ---------------------------------------------------------------- */

static int slot_start(struct spool *sp, struct slot *s)
{
    char result[QUEUE_PATH_MAX], jobfile[QUEUE_PATH_MAX], fields[128], stamp[40];
    int attempt = s->prior + s->tries + 1;
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
    dprintf(s->job.lock_fd, "== railquake: job %s attempt %d on %s, %s\n", s->job.id, attempt,
            sp->jr->host, stamp);
    snprintf(fields, sizeof fields, "attempt=%d", attempt);
    int rc = journal_write_lazy(sp->jr, "start", s->job.id, fields);
    if (rc < 0)
        return rc;
    snprintf(s->env_attempt, sizeof s->env_attempt, "%s=%d", SPOOL_ENV_ATTEMPT, attempt);
    snprintf(s->env_id, sizeof s->env_id, "%s=%s", SPOOL_ENV_JOB_ID, s->job.id);
    sp->env[sp->env_base] = s->env_attempt;
    sp->env[sp->env_base + 1] = s->env_id;
    sp->env[sp->env_base + 2] = NULL;
    char *argv[] = {"railquake", "solve", "--reproducible", "--out",
                    (char *)queue_result_path(sp->q, s->job.id, result),
                    (char *)queue_job_path(sp->q, QUEUE_RUNNING, s->job.id, jobfile), NULL};
    fflush(NULL);
    rc = child_spawn(&s->child, sp->exe, argv, sp->env, s->job.lock_fd);
    if (rc < 0)
        return rc;
    s->job_pid = (long)s->child.pid;
    s->started_unix_s = unix_s();
    s->tries++;
    s->busy = 1;
    s->timed_out = 0;
    s->started_s = mono_s();
    s->deadline_s = sp->o->timeout_s > 0 ? s->started_s + sp->o->timeout_s : INFINITY;
    s->kill_at_s = INFINITY;
    if (sp->stopping) {
        /* a retry started while a stop arrived: stop it too */
        s->stopped = 1;
        child_signal_group(&s->child, SIGTERM);
        s->kill_at_s = s->started_s + sp->o->grace_s;
    }
    return RQ_OK;
}

/* The last line the job printed in this attempt (after the last "== railquake: job"
 * header, not our own "== " lines), for the reason. */
static void log_tail(const struct queue *q, const char *id, char *out, size_t size)
{
    char path[QUEUE_PATH_MAX], buf[1024];
    out[0] = '\0';
    int fd = open(queue_log_path(q, id, path), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return;
    struct stat st;
    ssize_t n = 0;
    if (fstat(fd, &st) == 0) {
        off_t off = st.st_size > (off_t)sizeof buf - 1 ? st.st_size - (off_t)sizeof buf + 1 : 0;
        n = pread(fd, buf, sizeof buf - 1, off);
    }
    close(fd);
    if (n <= 0)
        return;
    buf[n] = '\0';
    char *line = NULL;
    for (char *p = strtok(buf, "\n"); p; p = strtok(NULL, "\n"))
        if (!strncmp(p, "== railquake: job ", 18))
            line = NULL;
        else if (strncmp(p, "== ", 3) && p[strspn(p, " \t\r")])
            line = p;
    if (line)
        snprintf(out, size, "%s", line);
}

/* The job's messages name its file where the attempt ran, queue/running/ID.job; a job
 * that fails ends in queue/failed/, so the reason names that one (the path the user
 * opens), not a file that is gone. */
static void reason_in_failed(char *s, size_t size, const char *id)
{
    char from[48], to[48], out[240];
    snprintf(from, sizeof from, "queue/%s/%s.job", queue_state_names[QUEUE_RUNNING], id);
    snprintf(to, sizeof to, "queue/%s/%s.job", queue_state_names[QUEUE_FAILED], id);
    char *at = strstr(s, from);
    if (!at)
        return;
    snprintf(out, sizeof out, "%.*s%s%s", (int)(at - s), s, to, at + strlen(from));
    snprintf(s, size, "%s", out);
}

static enum outcome classify(struct spool *sp, struct slot *s, char *reason, size_t size)
{
    int code = child_exit_code(&s->child), sig = child_term_signal(&s->child);
    char tail[240];
    int ok = code == 0 && queue_has_result(sp->q, s->job.id);
    if (ok)
        return OUT_OK;
    if (s->child.exec_failed) {
        /* a setup failure, not the job's: the run stops and the job waits in pending */
        snprintf(reason, size, "cannot execute %s", sp->exe);
        sp->fatal = RQ_ERR_RUN;
        return OUT_INTERRUPTED;
    }
    if (s->stopped) {
        snprintf(reason, size, "interrupted by the runner");
        return OUT_INTERRUPTED;
    }
    if (s->timed_out) {
        snprintf(reason, size, "timed out after %g s (%s)", sp->o->timeout_s,
                 sig == SIGKILL ? "SIGTERM, then SIGKILL" : "SIGTERM");
        return OUT_TIMEOUT;
    }
    log_tail(sp->q, s->job.id, tail, sizeof tail);
    reason_in_failed(tail, sizeof tail, s->job.id);
    if (sig)
        snprintf(reason, size, "killed by signal %d (%s)", sig, signal_name(sig));
    else if (code == 0)
        snprintf(reason, size, "exit 0 but no result file");
    else
        snprintf(reason, size, "exit %d%s%s", code, *tail ? ": " : "", tail);
    return code == 2 ? OUT_BADINPUT : OUT_FAILED;
}

static void check_halt(struct spool *sp)
{
    const struct spool_options *o = sp->o;
    size_t f = sp->res->failed;
    int halt = (o->halt_fail > 0 && f >= (size_t)o->halt_fail) ||
               (o->halt_fail_pct > 0 && (double)f * 100.0 >= o->halt_fail_pct * (double)sp->src->total);
    if (!halt || sp->halted)
        return;
    sp->halted = 1;
    sp->res->halted = 1;
    progress_note(&sp->progress, "railquake: halting: %zu jobs failed (--halt %s,fail=...)", f,
                  o->halt_now ? "now" : "soon");
    if (o->halt_now && !sp->stopping) {
        sp->stopping = 1;
        for (int i = 0; i < o->jobs; i++)
            if (sp->slots[i].busy) {
                sp->slots[i].stopped = 1;
                child_signal_group(&sp->slots[i].child, SIGTERM);
                sp->slots[i].kill_at_s = mono_s() + o->grace_s;
            }
    }
}

static int commit_all(struct spool *sp);

/* The final outcome of the job in slot s: counted now (so a halt is decided before
 * any new job starts), its journal line written, and its transition queued for
 * commit_all. The slot is free at once; the job's lock moves to the commit. */
static int slot_settle(struct spool *sp, struct slot *s, enum outcome out, const char *reason)
{
    char fields[600], q[300], result[QUEUE_PATH_MAX], log[QUEUE_PATH_MAX];
    int rc, attempts = s->prior + s->tries;
    struct spool_result *res = sp->res;
    if (sp->n_commits == sp->max_commits && (rc = commit_all(sp)) < 0)
        sp->fatal = rc;
    struct spool_commit *c = &sp->commits[sp->n_commits++];
    sp->counts.running--;
    if (out == OUT_OK) {
        snprintf(fields, sizeof fields, "result=%s", journal_quote(q, sizeof q,
                 queue_result_path(sp->q, s->job.id, result)));
        rc = journal_write_lazy(sp->jr, "done", s->job.id, fields);
        c->to = QUEUE_DONE;
        sp->counts.done++;
        res->done++;
    } else if (out == OUT_INTERRUPTED) {
        rc = journal_write_lazy(sp->jr, "requeue", s->job.id, "reason=interrupted");
        c->to = QUEUE_PENDING;
        sp->counts.pending++;
        res->interrupted++;
    } else {
        snprintf(fields, sizeof fields, "attempts=%d reason=%s", attempts,
                 journal_quote(q, sizeof q, reason));
        rc = journal_write_lazy(sp->jr, "failed", s->job.id, fields);
        c->to = QUEUE_FAILED;
        sp->counts.failed++;
        res->failed++;
        progress_note(&sp->progress, "railquake: failed %s [%s]: %s (log: %s)", s->label,
                      s->job.id, reason, queue_log_path(sp->q, s->job.id, log));
        check_halt(sp);
    }
    if (rc < 0)
        c->to = QUEUE_PENDING;  /* not journaled: it must run again */
    c->job = s->job;
    s->job.lock_fd = -1;
    s->busy = 0;
    return rc;
}

/* Make the outcomes durable, then move the job files: one fsync of the journal for
 * every job that ended since the last commit (group commit), done after the freed
 * slots have started their next jobs, so the wait for the disk overlaps with them.
 * A job is moved to done/ only once its "done" line is on disk. */
static int commit_all(struct spool *sp)
{
    if (!sp->n_commits)
        return RQ_OK;
    int rc = journal_sync(sp->jr);
    for (int i = 0; i < sp->n_commits; i++) {
        struct spool_commit *c = &sp->commits[i];
        enum queue_state to = rc < 0 && c->to != QUEUE_FAILED ? QUEUE_PENDING : c->to;
        int r = queue_job_move(sp->q, &c->job, to);
        if (r < 0 && rc == RQ_OK)
            rc = r;
        queue_job_unlock(&c->job);
    }
    sp->n_commits = 0;
    return rc;
}

static int slot_finish(struct spool *sp, struct slot *s)
{
    char reason[300], fields[600], q[320];
    double runtime = mono_s() - s->started_s;
    int attempt = s->prior + s->tries, code = child_exit_code(&s->child);
    int sig = child_term_signal(&s->child);
    enum outcome out = classify(sp, s, reason, sizeof reason);
    dprintf(s->job.lock_fd, "== %s%s%s after %.3f s\n", outcome_names[out],
            out == OUT_OK ? "" : ": ", out == OUT_OK ? "" : reason, runtime);
    /* cpu_s: user + system CPU of the job's process (wait4), which the load of the
     * machine does not inflate as it does the wall time runtime_s */
    int n = snprintf(fields, sizeof fields,
                     "attempt=%d outcome=%s exit=%d runtime_s=%.6f cpu_s=%.6f job_pid=%ld", attempt,
                     outcome_names[out], code, runtime, s->child.cpu_s, s->job_pid);
    if (sig)
        n += snprintf(fields + n, sizeof fields - (size_t)n, " signal=%s", signal_name(sig));
    if (out != OUT_OK)
        snprintf(fields + n, sizeof fields - (size_t)n, " reason=%s", journal_quote(q, sizeof q, reason));
    int rc = journal_write_lazy(sp->jr, "end", s->job.id, fields);
    if (rc == RQ_OK)
        rc = joblog_write(&sp->joblog, sp->jr->host, s->started_unix_s, runtime, s->child.cpu_s,
                          code, sig, s->label, s->job.id);
    if (rc < 0) {
        /* without the journal line the job is not done: put it back */
        slot_settle(sp, s, OUT_INTERRUPTED, reason);
        return rc;
    }
    if (out == OUT_OK) {
        progress_add_runtime(&sp->progress, runtime);
        if (sp->progress.mode == PROGRESS_LINES)
            progress_note(&sp->progress, "railquake: done %s [%s] (%.3g s) [%zu/%zu]", s->label,
                          s->job.id, runtime, sp->counts.done + sp->counts.failed + 1,
                          sp->counts.total);
    }
    int retry = (out == OUT_FAILED || out == OUT_TIMEOUT) && s->tries <= sp->o->retries &&
                !sp->stopping && !sp->halted && !sp->fatal;
    if (retry) {
        progress_note(&sp->progress, "railquake: retrying %s [%s] (attempt %d failed: %s)",
                      s->label, s->job.id, attempt, reason);
        sp->res->retried++;
        rc = slot_start(sp, s);
        if (rc == RQ_OK)
            return RQ_OK;
        out = OUT_INTERRUPTED;
    }
    int rc2 = slot_settle(sp, s, out, reason);
    return rc < 0 ? rc : rc2;
}

/* The job running longest, for the progress line. */
static void note_longest(struct spool *sp, double now)
{
    sp->counts.longest = NULL;
    sp->counts.longest_s = 0;
    for (int i = 0; i < sp->o->jobs; i++) {
        const struct slot *s = &sp->slots[i];
        if (s->busy && (!sp->counts.longest || now - s->started_s > sp->counts.longest_s)) {
            sp->counts.longest = s->label[0] ? s->label : s->job.id;
            sp->counts.longest_s = now - s->started_s;
        }
    }
}

/* ---- the loop --------------------------------------------------------------------- */

static void stop_all(struct spool *sp, int sig, double now)
{
    for (int i = 0; i < sp->o->jobs; i++) {
        struct slot *s = &sp->slots[i];
        if (!s->busy)
            continue;
        s->stopped = 1;
        child_signal_group(&s->child, sig);
        if (sig == SIGTERM && now + sp->o->grace_s < s->kill_at_s)
            s->kill_at_s = now + sp->o->grace_s;
    }
}

static void handle_signals(struct spool *sp, double now)
{
    if (spool_stop_signals >= 1 && !sp->res->stopped) {
        sp->stopping = 1;
        sp->res->stopped = 1;
        progress_note(&sp->progress, "railquake: stopping: no new jobs; running jobs get SIGTERM"
                      " (a second interrupt kills them at once)");
        stop_all(sp, SIGTERM, now);
    }
    if (spool_stop_signals >= 2 && !sp->killing) {
        sp->killing = 1;
        stop_all(sp, SIGKILL, now);
    }
}

/* Timeouts and grace periods; returns the next time something is due. */
static double check_deadlines(struct spool *sp, double now)
{
    double next = INFINITY;
    for (int i = 0; i < sp->o->jobs; i++) {
        struct slot *s = &sp->slots[i];
        if (!s->busy)
            continue;
        if (now >= s->deadline_s && !s->timed_out && !s->stopped) {
            s->timed_out = 1;
            child_signal_group(&s->child, SIGTERM);
            s->kill_at_s = now + sp->o->grace_s;
        }
        if (now >= s->kill_at_s) {
            child_signal_group(&s->child, SIGKILL);
            s->kill_at_s = INFINITY;
        }
        if (!s->timed_out && !s->stopped && s->deadline_s < next)
            next = s->deadline_s;
        if (s->kill_at_s < next)
            next = s->kill_at_s;
    }
    return next;
}

static int reap(struct spool *sp)
{
    int rc = RQ_OK;
    for (int i = 0; i < sp->o->jobs; i++) {
        struct slot *s = &sp->slots[i];
        if (!s->busy)
            continue;
        int r = child_poll(&s->child);
        if (r < 0)
            return r;
        if (r == 1) {
            int f = slot_finish(sp, s);
            if (f < 0 && rc == RQ_OK)
                rc = f;
        }
    }
    return rc;
}

static struct slot *free_slot(struct spool *sp)
{
    for (int i = 0; i < sp->o->jobs; i++)
        if (!sp->slots[i].busy)
            return &sp->slots[i];
    return NULL;
}

/* Start jobs while slots are free: returns 1 when the source is exhausted. */
static int fill_slots(struct spool *sp, double now, double *retry_at)
{
    struct slot *s;
    while (!sp->stopping && !sp->halted && !sp->fatal && now >= *retry_at &&
           (s = free_slot(sp)) != NULL) {
        struct queue_job j;
        int r = sp->src->next(sp->src->ctx, &j);
        if (r < 0) {
            sp->fatal = r;
            return 0;
        }
        if (r == 1)
            return 1;
        if (r == 2) {
            *retry_at = now + SPOOL_RETRY_LATER_S;
            return 0;
        }
        memset(s, 0, sizeof *s);
        s->job = j;
        char path[QUEUE_PATH_MAX];
        job_label_file(queue_job_path(sp->q, QUEUE_RUNNING, j.id, path), s->label, sizeof s->label);
        const struct journal_job *h = journal_find(&sp->history, j.id);
        s->prior = h ? h->starts : 0;
        if (sp->counts.pending)
            sp->counts.pending--;
        sp->counts.running++;
        int rc = slot_start(sp, s);
        if (rc < 0) {
            s->busy = 1;
            slot_settle(sp, s, OUT_INTERRUPTED, "");
            sp->fatal = rc;
            return 0;
        }
    }
    return 0;
}

static int busy_count(const struct spool *sp)
{
    int n = 0;
    for (int i = 0; i < sp->o->jobs; i++)
        n += sp->slots[i].busy;
    return n;
}

/* Sleep until a signal (SIGCHLD, a stop) or the due time, at most one tick. The
 * handled signals are blocked everywhere else, so one that arrived meanwhile is
 * pending and ends pselect() at once: no wake-up is lost. */
static void wait_events(struct spool *sp, struct signal_state *ss, double due)
{
    double dt = due - mono_s();
    double tick = sp->progress.mode == PROGRESS_TTY ? 0.2 : SPOOL_STATUS_EVERY_S;
    if (!(dt < tick))
        dt = tick;
    if (dt < 0)
        dt = 0;
    struct timespec ts = {(time_t)dt, (long)((dt - floor(dt)) * 1e9)};
    fd_set fds;
    int nfds = 0;
    FD_ZERO(&fds);
    for (int i = 0; i < sp->o->jobs; i++) {
        int fd = sp->slots[i].busy ? sp->slots[i].child.notify_fd : -1;
        if (fd >= 0 && fd < FD_SETSIZE) {
            FD_SET(fd, &fds);
            if (fd >= nfds)
                nfds = fd + 1;
        }
    }
    pselect(nfds, &fds, NULL, NULL, &ts, &ss->wait_mask);
    spool_child_signals = 0;
}

/* Read the exec answers that have come in; an exec failure stops the run. */
static void check_execs(struct spool *sp)
{
    for (int i = 0; i < sp->o->jobs; i++) {
        struct slot *s = &sp->slots[i];
        if (s->busy && s->child.notify_fd >= 0 && child_exec_check(&s->child) < 0 && !sp->fatal) {
            sp->fatal = RQ_ERR_RUN;
            sp->stopping = 1;
        }
    }
}

static int spool_loop(struct spool *sp, struct signal_state *ss)
{
    int exhausted = 0, rc = RQ_OK;
    double retry_at = 0;
    for (;;) {
        double now = mono_s();
        if (!exhausted)
            exhausted = fill_slots(sp, now, &retry_at);
        int c = commit_all(sp);
        if (c < 0 && rc == RQ_OK) {
            rc = sp->fatal = c;
            sp->stopping = 1;
            stop_all(sp, SIGTERM, now);
        }
        int busy = busy_count(sp);
        if (!busy && (exhausted || sp->stopping || sp->halted || sp->fatal))
            break;
        double due = check_deadlines(sp, now);
        if (!exhausted && !sp->stopping && !sp->halted && retry_at > now && retry_at < due)
            due = retry_at;
        wait_events(sp, ss, due);
        now = mono_s();
        check_execs(sp);
        handle_signals(sp, now);
        int r = reap(sp);
        if (r < 0 && rc == RQ_OK) {
            rc = r;
            sp->fatal = r;
            sp->stopping = 1;
            stop_all(sp, SIGTERM, now);
        }
        check_deadlines(sp, now);
        note_longest(sp, now);
        progress_draw(&sp->progress, &sp->counts, now, 0);
        if (now - sp->last_status_s >= SPOOL_STATUS_EVERY_S) {
            write_status(sp, "running", now);
            if (queue_sync(sp->q) < 0 && rc == RQ_OK)
                rc = sp->fatal = RQ_ERR_RUN;
        }
    }
    return rc < 0 ? rc : sp->fatal;
}

int spool_run(struct queue *q, struct journal *jr, const struct spool_options *o,
              struct spool_source *src, struct spool_result *res)
{
    struct spool sp;
    struct signal_state ss;
    memset(&sp, 0, sizeof sp);
    memset(res, 0, sizeof *res);
    sp.q = q;
    sp.jr = jr;
    sp.o = o;
    sp.src = src;
    sp.res = res;
    sp.exe = getenv(SPOOL_ENV_EXE) && *getenv(SPOOL_ENV_EXE) ? getenv(SPOOL_ENV_EXE) : "/proc/self/exe";
    sp.t0_s = mono_s();
    sp.elapsed_before_s = src->elapsed_before_s;
    sp.counts.total = src->total + src->done_before;
    sp.counts.pending = src->total;
    sp.counts.done = src->done_before;
    int rc = journal_read(jr->path, &sp.history);
    if (rc < 0)
        return rc;
    if ((rc = joblog_open(&sp.joblog, o->joblog)) < 0) {
        journal_summary_release(&sp.history);
        return rc;
    }
    sp.slots = calloc((size_t)o->jobs, sizeof *sp.slots);
    sp.max_commits = 2 * o->jobs;
    sp.commits = calloc((size_t)sp.max_commits, sizeof *sp.commits);
    if (!sp.slots || !sp.commits || make_env(&sp) < 0) {
        rc = error_run("out of memory");
        goto done;
    }
    progress_init(&sp.progress, o->progress, stderr, o->jobs, sp.t0_s);
    write_status(&sp, "running", sp.t0_s);
    int lazy = q->lazy_sync;
    q->lazy_sync = 1;       /* directory fsyncs batched once a second (queue.h) */
    signals_install(&ss);
    rc = spool_loop(&sp, &ss);
    signals_restore(&ss);
    int rs = commit_all(&sp);
    if (rc == RQ_OK)
        rc = rs;
    q->lazy_sync = lazy;
    rs = queue_sync(q);
    if (rc == RQ_OK)
        rc = rs;
    double now = mono_s();
    note_longest(&sp, now);
    progress_draw(&sp.progress, &sp.counts, now, 1);
    progress_end(&sp.progress);
    write_status(&sp, res->stopped ? "interrupted" : res->halted ? "halted" : "finished", now);
    res->elapsed_s = now - sp.t0_s;
    res->median_s = progress_median_s(sp.progress.runtimes, sp.progress.n);
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) == 0)
        res->cpu_self_s = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
                          (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
done:
    progress_release(&sp.progress);
    joblog_close(&sp.joblog);
    journal_summary_release(&sp.history);
    free(sp.slots);
    free(sp.commits);
    free(sp.env);
    return rc;
}
