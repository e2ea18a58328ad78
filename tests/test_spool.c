/* test_spool.c — units of the spooler: campaign grids and their order, the journal's
 * summary, the queue's claim protocol, child processes (exit codes, 128 + signal, the
 * environment, the signal mask, the process-group kill), the median and --halt. */
#include "campaign.h"
#include "child.h"
#include "error.h"
#include "journal.h"
#include "progress.h"
#include "queue.h"
#include "spool.h"
#include "tap.h"
#include "textfile.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    if (fp) {
        fputs(text, fp);
        fclose(fp);
    }
}

static const char *value(const struct kvfile *kv, const char *key)
{
    const struct kv_entry *e = kvfile_find(kv, key);
    return e ? e->value : "(none)";
}

static void test_campaign(void)
{
    struct campaign c;
    write_file("g.campaign", "model = test\nrecords = sine:5:2, sine:5:1\n"
                             "pga_g = 0.01:0.01:0.10\nseeds = 1:2:7\nsolver.k = a, b\n");
    ok(campaign_load(&c, "g.campaign") == RQ_OK, "campaign loads");
    ok(!strcmp(c.name, "g"), "name defaults to the basename without .campaign");
    ok(c.n_jobs == 2 * 10 * 4 * 2, "grid size is the product of the axes (%zu)", c.n_jobs);
    ok(c.n_axes == 4 && c.axes[1].count == 10, "0.01:0.01:0.10 gives 10 levels");
    ok(!strcmp(c.axes[1].values[2], "0.03") && !strcmp(c.axes[1].values[9], "0.1"),
       "levels are normalised (0.03, not 0.030000000000000002; the stop 0.1 included)");
    ok(!strcmp(c.axes[2].values[0], "1") && !strcmp(c.axes[2].values[3], "7"),
       "seeds 1:2:7 are 1, 3, 5, 7");
    struct kvfile kv;
    ok(campaign_job(&c, 0, &kv) == RQ_OK && !strcmp(value(&kv, "record"), "sine:5:2") &&
       !strcmp(value(&kv, "pga_g"), "0.01") && !strcmp(value(&kv, "seed"), "1") &&
       !strcmp(value(&kv, "k"), "a") && !strcmp(value(&kv, "model"), "test"),
       "job 0 is the first value of every axis");
    kvfile_release(&kv);
    ok(campaign_job(&c, 1, &kv) == RQ_OK && !strcmp(value(&kv, "k"), "b") &&
       !strcmp(value(&kv, "seed"), "1"), "the last axis varies fastest");
    kvfile_release(&kv);
    ok(campaign_job(&c, c.n_jobs - 1, &kv) == RQ_OK && !strcmp(value(&kv, "record"), "sine:5:1") &&
       !strcmp(value(&kv, "pga_g"), "0.1") && !strcmp(value(&kv, "seed"), "7") &&
       !strcmp(value(&kv, "k"), "b"), "the last job is the last value of every axis");
    kvfile_release(&kv);
    campaign_release(&c);

    write_file("gal.campaign", "name = other\nrecords = sine:5:2\npga_gal = 9.80665:9.80665:49.03325\n");
    ok(campaign_load(&c, "gal.campaign") == RQ_OK && !strcmp(c.name, "other") && c.n_jobs == 5 &&
       !strcmp(c.axes[1].key, "pga_gal") && !strcmp(c.axes[1].values[4], "49.03325"),
       "pga_gal ranges of non-round steps keep their stop (5 levels) and the gal key");
    ok(!strcmp(c.model, "2d"), "model defaults to 2d");
    campaign_release(&c);
    write_file("bad.campaign", "records = sine:5:2\npga_g = 0.05\nbogus = 1\n");
    ok(campaign_load(&c, "bad.campaign") == RQ_ERR_INPUT, "an unknown key is an input error");
}

/* Count the jobs of state st in the grid, and whether each has (1) or lacks (0) the keys. */
static size_t count_state(const struct campaign *c, const char *st, const char *key, int has)
{
    size_t n = 0;
    for (size_t k = 0; k < c->n_jobs; k++) {
        struct kvfile kv;
        if (campaign_job(c, k, &kv) != RQ_OK)
            return 0;
        if (!strcmp(value(&kv, "state"), st) && (kvfile_find(&kv, key) != NULL) == has)
            n++;
        kvfile_release(&kv);
    }
    return n;
}

/* The 3D model's grid per state: B has no motion, C (the smooth track) no seed, and a
 * state's own axis replaces the common one. */
static void test_campaign_states(void)
{
    struct campaign c;
    write_file("s.campaign", "model = 3d\nrecords = sine:5:2, sine:5:1\npga_g = 0.05, 0.1\n"
                             "states = A, B, C\nspeeds_kmh = 100, 300\nspeeds_kmh.C = 0\n"
                             "seeds = 1:1:2\nduration_s = 4\n");
    ok(campaign_load(&c, "s.campaign") == RQ_OK && c.n_blocks == 3, "a 3D campaign has one product per state");
    ok(c.n_jobs == 16 + 4 + 4, "A: 2 records x 2 PGA x 2 speeds x 2 seeds, B: 2 speeds x 2 seeds,"
       " C: 2 records x 2 PGA at rest (%zu jobs)", c.n_jobs);
    ok(count_state(&c, "B", "record", 0) == 4 && count_state(&c, "B", "pga_g", 0) == 4 &&
       count_state(&c, "B", "seed", 1) == 4, "State B jobs carry no record and no PGA, a seed each");
    ok(count_state(&c, "C", "seed", 0) == 4, "State C jobs (the smooth track) carry no seed");
    struct kvfile kv;
    ok(campaign_job(&c, c.n_jobs - 1, &kv) == RQ_OK && !strcmp(value(&kv, "state"), "C") &&
       !strcmp(value(&kv, "speed_kmh"), "0") && !strcmp(value(&kv, "duration_s"), "4"),
       "C's own speeds_kmh replaces the common one");
    kvfile_release(&kv);
    campaign_release(&c);
    write_file("s2.campaign", "model = 3d\nrecords = sine:5:2\npga_g = 0.05\nstates = C\n"
                             "seeds = 1:1:3\nsolver.irregularity = on\n");
    ok(campaign_load(&c, "s2.campaign") == RQ_OK && c.n_jobs == 3,
       "with solver.irregularity a State C job keeps its seed (3 jobs)");
    campaign_release(&c);
    write_file("s3.campaign", "model = test\nrecords = sine:5:2\npga_g = 0.05\nstates = A, C\n"
                             "seeds = 1:1:3\npga_g.A = 0.1, 0.2\n");
    ok(campaign_load(&c, "s3.campaign") == RQ_OK && c.n_jobs == 6 + 3,
       "model=test: a state's own PGA list (A: 2 x 3 seeds, C: 3 seeds)");
    campaign_release(&c);
    write_file("s4.campaign", "model = test\nrecords = sine:5:2\npga_g = 0.05\nstates = A, C\n");
    ok(campaign_load(&c, "s4.campaign") == RQ_OK && c.n_blocks == 0 && c.n_jobs == 2,
       "without a state's own axis, off the 3D model, the grid is one product");
    campaign_release(&c);
}

static void test_journal(void)
{
    struct journal j;
    struct journal_summary s;
    char q[200];
    ok(journal_open(&j, "journal") == RQ_OK, "journal opens");
    const char *a = "jaaaaaaaaaaaaaaa", *b = "jbbbbbbbbbbbbbbb", *c = "jccccccccccccccc";
    journal_write(&j, "start", a, "attempt=1");
    snprintf(q, sizeof q, "attempt=1 outcome=failed exit=1 runtime_s=0.5 reason=%s",
             journal_quote(q + 100, 100, "exit 1: \"quoted\" words"));
    journal_write(&j, "end", a, q);
    journal_write(&j, "start", a, "attempt=2");
    journal_write(&j, "end", a, "attempt=2 outcome=ok exit=0 runtime_s=2 cpu_s=1.25 job_pid=7");
    journal_write(&j, "done", a, "result=x");
    journal_write(&j, "start", b, "attempt=1");
    journal_write(&j, "start", c, "attempt=1");
    journal_write(&j, "end", c, "attempt=1 outcome=interrupted exit=143 runtime_s=1");
    journal_write(&j, "run", NULL, "jobs=2");
    journal_close(&j);
    ok(journal_read("journal", &s) == RQ_OK && s.count == 3, "journal reads back 3 jobs");
    const struct journal_job *ja = journal_find(&s, a), *jb = journal_find(&s, b),
                             *jc = journal_find(&s, c);
    ok(ja && ja->starts == 2 && ja->failures == 1 && ja->done && !ja->interrupted,
       "a: 2 attempts, 1 failure, done");
    ok(ja && !strcmp(ja->reason, "exit 1: 'quoted' words"), "a: the quoted reason survives");
    ok(ja && ja->runtime_s == 2.0, "a: runtime of the successful attempt");
    ok(ja && ja->cpu_s == 1.25, "a: its CPU time");
    ok(jc && isnan(jc->cpu_s), "c: no CPU time without a successful attempt");
    ok(s.n_cpus == 1 && s.cpus[0] == 1.25, "only successful CPU times are kept");
    ok(jb && jb->starts == 1 && jb->open_attempt && jb->interrupted && !jb->done,
       "b: a start without an end is an interrupted attempt");
    ok(jc && jc->interrupted && jc->failures == 0, "c: interrupted is not a failure");
    ok(s.n_runtimes == 1 && s.runtimes[0] == 2.0, "only successful runtimes are kept");
    ok(!journal_find(&s, "jddddddddddddddd"), "an absent job is not found");
    journal_summary_release(&s);
    ok(journal_read("no-such-journal", &s) == RQ_OK && s.count == 0, "a missing journal is empty");
}

static void test_queue(void)
{
    struct queue q;
    struct queue_job j, j2;
    char path[QUEUE_PATH_MAX];
    const char *id = "j123456789abcdef";
    setenv("RAILQUAKE_RESULTS", "res", 1);
    ok(queue_open(&q, "qt", 1) == RQ_OK && !strcmp(q.dir, "jobs/qt") &&
       !strcmp(q.results, "res/qt/jobs"), "queue_open makes jobs/NAME and $RAILQUAKE_RESULTS/NAME/jobs");
    ok(queue_add(&q, id, "model = test\n", 13) == RQ_OK && queue_where(&q, id) == QUEUE_PENDING,
       "a job is added to pending/");
    write_file("jobs/qt/queue/pending/j123456789abcdef.job.tmp.1", "x");
    write_file("jobs/qt/queue/pending/README", "x");
    struct queue_ids ids;
    ok(queue_list(&q, QUEUE_PENDING, &ids) == RQ_OK && ids.count == 1, "only ID.job files are jobs");
    queue_ids_release(&ids);
    ok(queue_claim(&q, id, &j) == 0 && j.state == QUEUE_RUNNING &&
       queue_where(&q, id) == QUEUE_RUNNING, "claim: locked and moved to running/");
    ok(queue_claim(&q, id, &j2) == 1, "a second claim while the lock is held: running elsewhere");
    ok(queue_job_busy(&q, id) == 1, "the lock is seen as held");
    ok(queue_job_move(&q, &j, QUEUE_DONE) == RQ_OK, "move to done/");
    queue_job_unlock(&j);
    ok(queue_job_busy(&q, id) == 0, "unlocked: the lock is free");
    ok(queue_claim(&q, id, &j2) == 0 && j2.state == QUEUE_RUNNING,
       "done without its result file: claimed again");
    write_file(queue_result_path(&q, id, path), "job_id\n");
    write_file("res/qt/jobs/j123456789abcdef.csv.tmp.99", "partial");
    ok(queue_clean_result_tmp(&q, id) == RQ_OK && access("res/qt/jobs/j123456789abcdef.csv.tmp.99", F_OK) != 0 &&
       queue_has_result(&q, id), "temporaries of the result are removed, the result kept");
    queue_job_move(&q, &j2, QUEUE_DONE);
    queue_job_unlock(&j2);
    ok(queue_claim(&q, id, &j) == 2, "done with its result: claim says done");
    ok(queue_claim(&q, "jedcba9876543210", &j) == 3, "an unknown job: claim says not found");
    ok(queue_lock(&q, 0) == 0, "the campaign lock is taken");
    struct queue q2;
    queue_open(&q2, "./jobs/qt", 0);
    ok(!strcmp(q2.name, "qt") && queue_lock(&q2, 0) == 1, "a second campaign lock is refused");
    queue_release(&q2);
    queue_release(&q);
    ok(queue_open(&q, "nope", 0) == RQ_ERR_INPUT, "opening an unplanned queue is an input error");
}

static int run_child(const char *script, char **envp, int out_fd)
{
    char *argv[] = {"sh", "-c", (char *)script, NULL};
    struct child c;
    if (child_start(&c, "/bin/sh", argv, envp, out_fd) != 0)
        return -1;
    child_wait(&c);
    return child_exit_code(&c);
}

static void test_child(void)
{
    char *env[] = {"RQ_X=1", NULL};
    int out = open("child.out", O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    ok(run_child("exit 0", env, out) == 0, "child: exit 0");
    ok(run_child("exit 3", env, out) == 3, "child: exit 3");
    ok(run_child("kill -SEGV $$", env, out) == 128 + SIGSEGV, "child: death by SIGSEGV is 128 + 11");
    ok(run_child("test \"$RQ_X\" = 1 && test -z \"$HOME\"", env, out) == 0,
       "child: exactly the environment given");
    ok(run_child("test \"$(ps -o pgid= -p $$ | tr -d ' ')\" = $$", env, out) == 0,
       "child: leads its own process group");
    sigset_t term, old;
    sigemptyset(&term);
    sigaddset(&term, SIGTERM);
    sigprocmask(SIG_BLOCK, &term, &old);
    ok(run_child("kill -TERM $$; exit 3", env, out) == 128 + SIGTERM,
       "child: SIGTERM is not blocked in the child though the parent blocks it");
    sigprocmask(SIG_SETMASK, &old, NULL);
    char *argv[] = {"nope", NULL};
    struct child c;
    ok(child_start(&c, "/nonexistent/program", argv, env, out) == RQ_ERR_RUN && c.pid == -1,
       "child: an exec failure is reported to the parent");
    /* a grandchild in the group dies with the job */
    char *gargv[] = {"sh", "-c", "sleep 100 & echo $! >grandchild.pid; wait", NULL};
    ok(child_start(&c, "/bin/sh", gargv, env, out) == 0, "child: started with a grandchild");
    for (int i = 0; i < 200 && access("grandchild.pid", F_OK) != 0; i++)
        usleep(10000);
    usleep(50000);
    FILE *fp = fopen("grandchild.pid", "r");
    long gpid = 0;
    if (fp) {
        if (fscanf(fp, "%ld", &gpid) != 1)
            gpid = 0;
        fclose(fp);
    }
    kill(c.pid, SIGKILL);
    child_wait(&c);
    int gone = 0;
    for (int i = 0; i < 200 && !gone; i++) {
        gone = gpid > 0 && kill((pid_t)gpid, 0) != 0 && errno == ESRCH;
        if (!gone)
            usleep(10000);
    }
    ok(gpid > 0 && gone, "child: reaping kills the rest of its process group");
    close(out);
}

static void test_misc(void)
{
    double v[] = {5, 1, 3, 100};
    ok(progress_median_s(v, 3) == 3.0, "median of 5, 1, 3 is 3");
    ok(progress_median_s(v, 4) == 4.0, "median of 5, 1, 3, 100 is 4 (an outlier does not pull it)");
    ok(isnan(progress_median_s(v, 0)), "median of nothing is NaN");
    ok(v[0] == 5 && v[1] == 1, "the median leaves its input in order");
    struct progress p;
    progress_init(&p, PROGRESS_QUIET, stderr, 2, 0);
    progress_add_runtime(&p, 2.0);
    struct progress_counts c = {10, 4, 2, 4, 0, NULL, 0};
    ok(progress_eta_s(&p, &c) == 2.0 * (4 + 1) / 2, "ETA = median x (pending + running/2) / workers");
    ok(progress_eta_now_s(&p, &c, 10.0) == progress_eta_s(&p, &c),
       "fewer jobs done than workers: the ETA from the median");
    progress_add_runtime(&p, 2.0);
    progress_add_runtime(&p, 2.0);
    /* 3 jobs in 6 s: 0.5 jobs/s; 4 pending + 2 running / 2 = 5 jobs left: 10 s */
    ok(progress_eta_now_s(&p, &c, 6.0) == 10.0, "ETA from the throughput: 5 jobs left at 0.5/s = 10 s");
    progress_release(&p);
    struct spool_options o;
    spool_options_init(&o);
    ok(spool_parse_halt(&o, "soon,fail=3") == RQ_OK && o.halt_fail == 3 && !o.halt_now, "--halt soon,fail=3");
    spool_options_init(&o);
    ok(spool_parse_halt(&o, "now,fail=10%") == RQ_OK && o.halt_fail_pct == 10 && o.halt_now,
       "--halt now,fail=10%%");
    ok(spool_parse_halt(&o, "later,fail=1") == RQ_ERR_INPUT && spool_parse_halt(&o, "soon,fail=0") == RQ_ERR_INPUT &&
       spool_parse_halt(&o, "soon,fail=1.5") == RQ_ERR_INPUT && spool_parse_halt(&o, "soon,fail=200%") == RQ_ERR_INPUT,
       "bad --halt specs are input errors");
    ok(o.jobs >= 1 && o.grace_s == SPOOL_DEFAULT_GRACE_S, "default: one worker per core, 5 s grace");
}

int main(void)
{
    char dir[] = "/tmp/rq-test-spool.XXXXXX";
    const char *base = getenv("RQ_TMP");
    char buf[1024];
    if (base) {
        snprintf(buf, sizeof buf, "%s/spool", base);
        mkdir(buf, 0755);
    }
    if (base ? chdir(buf) != 0 : (!mkdtemp(dir) || chdir(dir) != 0)) {
        printf("not ok 1 - cannot enter a scratch directory\n");
        return 1;
    }
    test_campaign();
    test_campaign_states();
    test_journal();
    test_queue();
    test_child();
    test_misc();
    return tap_done();
}
