/* testjob.c — model=test: deterministic fake jobs with a chosen outcome, for the
 * spooler's tests and benchmarks. Never a physical model.
 *
 * Keys (all optional; every one is read, so 'solve' rejects misspellings):
 *   test_mode        ok | segv | abort | hang | exit1 | badinput | sleep | flaky  (ok)
 *   test_sleep_s     wall seconds to sleep before the outcome (required for sleep)
 *   test_spin_s      CPU seconds to burn (a busy loop) before the outcome: a job whose
 *                    CPU time is known, for the journal's cpu_s
 *   test_attempts    flaky: fail (exit 1) while the attempt number, read from the
 *                    environment variable SPOOL_ENV_ATTEMPT set by the spooler, is < N
 *   test_ignore_term hang: 1 ignores SIGTERM, so only the spooler's KILL ends it
 *   test_child       hang: 1 forks a grandchild that hangs too (process-group kill)
 *   test_fsize_bytes caps RLIMIT_FSIZE before the result is written: a full disk
 *   test_scatter     beta >= 0: the indices are multiplied by exp(beta z), z a standard
 *                    normal drawn from a hash of the record and the seed, so that over
 *                    many motions P(max_qp >= L | pga_g) is the lognormal of median
 *                    L / 4 g and dispersion beta (a fragility with a known answer)
 *   test_bump_lo_g, test_bump_hi_g, test_bump_qp
 *                    max_qp = test_bump_qp for lo <= pga_g < hi: a curve that is not
 *                    monotonic in PGA (a crossing below the one bisection would find)
 * The peaks row is a function of the keys alone (max_qp = 4 pga_g, ...), so the same
 * job always writes the same bytes. */
#include "error.h"
#include "fragility.h"
#include "solver.h"
#include "spool.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

static void sleep_wall(double seconds)
{
    struct timespec ts;
    ts.tv_sec = (time_t)seconds;
    ts.tv_nsec = (long)((seconds - (double)ts.tv_sec) * 1e9);
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR)
        ;
}

/* Burn 'seconds' of this process's CPU time; returns the busy work's sum (read, so that
 * no compiler drops the loop or warns about it). */
static double spin_cpu(double seconds)
{
    struct timespec t0, t;
    volatile double sink = 0.0;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t0);
    do {
        for (int i = 0; i < 100000; i++)
            sink += 1e-9 * (double)i;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    } while ((double)(t.tv_sec - t0.tv_sec) + 1e-9 * (double)(t.tv_nsec - t0.tv_nsec) < seconds);
    return sink;
}

static long attempt_number(void)
{
    const char *s = getenv(SPOOL_ENV_ATTEMPT);
    char *end;
    long a = s ? strtol(s, &end, 10) : 1;
    return (s && (*end || end == s)) || a < 1 ? 1 : a;
}

/* Never returns: the job "hangs" until a signal ends it. */
static void hang(long ignore_term, long child)
{
    if (ignore_term) {
        signal(SIGTERM, SIG_IGN);
        /* said once it holds, so a test signals the job only after (its log has it) */
        fputs("test_mode hang: SIGTERM ignored\n", stderr);
        fflush(stderr);
    }
    if (child && fork() == 0)
        for (;;)
            pause();
    for (;;)
        pause();
}

/* A standard normal fixed by the record and the seed: the inverse CDF of a uniform
 * made from their 64-bit FNV-1a hash. */
static double motion_normal(const struct job *job)
{
    uint64_t h = 1469598103934665603ULL;
    for (const char *c = job->record ? job->record : ""; *c; c++)
        h = (h ^ (unsigned char)*c) * 1099511628211ULL;
    for (int k = 0; k < 8; k++)
        h = (h ^ (((uint64_t)job->seed >> (8 * k)) & 0xff)) * 1099511628211ULL;
    h ^= h >> 29;
    h *= 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 32;
    double u = ((double)(h >> 11) + 0.5) / 9007199254740992.0; /* in (0, 1) */
    return fragility_norm_quantile(u);
}

struct test_curve {
    double scatter, bump_lo_g, bump_hi_g, bump_qp;
};

/* The row the test model writes: simple functions of the keys. */
static void fill_peaks(const struct job *job, const struct test_curve *tc, struct peaks *out)
{
    double g = job->pga_g;
    double d = isnan(job->duration_s) ? 10.0 : job->duration_s;
    double f = tc->scatter > 0 ? exp(tc->scatter * motion_normal(job)) : 1.0;
    out->max_qp = 4.0 * g * f;
    if (g >= tc->bump_lo_g && g < tc->bump_hi_g)
        out->max_qp = tc->bump_qp;
    out->t_max_qp_s = 0.25 * d;
    out->max_qp_005 = 3.5 * g * f;
    out->t_max_qp_005_s = 0.25 * d;
    out->max_unloading = 3.0 * g * f;
    out->t_max_unloading_s = 0.5 * d;
    out->max_lift_mm = 0.0;
    out->max_rel_lat_mm = 100.0 * g;
    out->max_q_kn = 200.0 * g;
    out->max_p_kn = 70.0 + 50.0 * g;
    out->min_p_kn = 70.0 - 50.0 * g;
    out->static_p_kn = 70.0;
    out->qp_wheel = 0.0;
    out->duration_s = d;
}

struct test_keys {
    const char *mode;
    double sleep_s, spin_s;
    long attempts, ignore_term, child, fsize, mode_line;
    struct test_curve tc;
};

/* Every key of the test model, read and checked (before any outcome happens). */
static int read_test_keys(const struct job *job, struct test_keys *k)
{
    static const char *const modes[] = {"ok", "segv", "abort", "hang", "exit1", "badinput",
                                        "sleep", "flaky"};
    const struct kvfile *kv = &job->keys;
    const char *mode = "ok";
    double sleep_s = 0.0, spin_s = 0.0;
    long attempts = 1, ignore_term = 0, child = 0, fsize = -1;
    struct test_curve tc = {0.0, NAN, NAN, NAN};
    int rc;
    if ((rc = kvfile_get_string(kv, "test_mode", &mode, 0)) < 0 ||
        (rc = kvfile_get_double(kv, "test_sleep_s", &sleep_s, !strcmp(mode, "sleep"))) < 0 ||
        (rc = kvfile_get_double(kv, "test_spin_s", &spin_s, 0)) < 0 ||
        (rc = kvfile_get_long(kv, "test_attempts", &attempts, 0)) < 0 ||
        (rc = kvfile_get_long(kv, "test_ignore_term", &ignore_term, 0)) < 0 ||
        (rc = kvfile_get_long(kv, "test_child", &child, 0)) < 0 ||
        (rc = kvfile_get_long(kv, "test_fsize_bytes", &fsize, 0)) < 0 ||
        (rc = kvfile_get_double(kv, "test_scatter", &tc.scatter, 0)) < 0 ||
        (rc = kvfile_get_double(kv, "test_bump_lo_g", &tc.bump_lo_g, 0)) < 0 ||
        (rc = kvfile_get_double(kv, "test_bump_hi_g", &tc.bump_hi_g, 0)) < 0 ||
        (rc = kvfile_get_double(kv, "test_bump_qp", &tc.bump_qp, 0)) < 0)
        return rc;
    if (!(tc.scatter >= 0 && tc.scatter <= 5))
        return error_input(kv->path, kvfile_find(kv, "test_scatter")->line,
                           "test_scatter = %g is outside 0 ... 5", tc.scatter);
    long mode_line = kvfile_find(kv, "test_mode") ? kvfile_find(kv, "test_mode")->line : 0;
    if (isnan(job->pga_g))
        return error_input(kv->path, 0, "model test needs pga_g or pga_gal");
    if (sleep_s < 0 || sleep_s > 86400)
        return error_input(kv->path, kvfile_find(kv, "test_sleep_s")->line,
                           "test_sleep_s = %g is outside 0 ... 86400", sleep_s);
    if (!(spin_s >= 0 && spin_s <= 3600))
        return error_input(kv->path, kvfile_find(kv, "test_spin_s")->line,
                           "test_spin_s = %g is outside 0 ... 3600", spin_s);
    int known = 0;
    for (size_t i = 0; i < sizeof modes / sizeof modes[0]; i++)
        known |= !strcmp(mode, modes[i]);
    if (!known)
        return error_input(kv->path, mode_line,
                           "test_mode '%s': expected ok, segv, abort, hang, exit1, badinput,"
                           " sleep or flaky", mode);
    *k = (struct test_keys){mode, sleep_s, spin_s, attempts, ignore_term, child, fsize, mode_line, tc};
    return RQ_OK;
}

int testjob_read_keys(struct job *job)
{
    struct test_keys k;
    return read_test_keys(job, &k);
}

int testjob_run(struct job *job, struct peaks *out)
{
    const struct kvfile *kv = &job->keys;
    struct test_keys k;
    int rc = read_test_keys(job, &k);
    if (rc < 0)
        return rc;
    const char *mode = k.mode;
    long attempts = k.attempts, ignore_term = k.ignore_term, child = k.child, fsize = k.fsize;
    long mode_line = k.mode_line;
    double sleep_s = k.sleep_s;
    if (sleep_s > 0)
        sleep_wall(sleep_s);
    if (k.spin_s > 0)
        (void)spin_cpu(k.spin_s);
    if (!strcmp(mode, "ok") || !strcmp(mode, "sleep")) {
        /* fall through to the row */
    } else if (!strcmp(mode, "segv")) {
        /* A real SIGSEGV death, even under a sanitizer that would catch it. */
        signal(SIGSEGV, SIG_DFL);
        raise(SIGSEGV);
        return error_run("test_mode segv: SIGSEGV did not end the process");
    } else if (!strcmp(mode, "abort")) {
        abort();
    } else if (!strcmp(mode, "hang")) {
        hang(ignore_term, child);
    } else if (!strcmp(mode, "exit1")) {
        return error_run("test_mode exit1: the run fails as asked");
    } else if (!strcmp(mode, "badinput")) {
        return error_input(kv->path, mode_line, "test_mode badinput: bad input as asked");
    } else if (!strcmp(mode, "flaky")) {
        long a = attempt_number();
        if (a < attempts)
            return error_run("test_mode flaky: attempt %ld fails (succeeds from attempt %ld)",
                             a, attempts);
    }
    if (fsize >= 0) {
        struct rlimit rl = {(rlim_t)fsize, (rlim_t)fsize};
        if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
            return error_run("test_fsize_bytes: setrlimit: %s", strerror(errno));
    }
    fill_peaks(job, &k.tc, out);
    return RQ_OK;
}
