/* journal.h — the append-only, fsync'ed journal of a campaign: jobs/NAME/journal.
 *
 * One line per event, written with a single write() on an O_APPEND descriptor under
 * an flock, so lines from several processes (a runner, Slurm workers on other hosts)
 * never interleave, and
 * fsync'ed before journal_write returns (a journal_write_lazy line is synced by the
 * next journal_write), so a line that a decision rests on survives a crash. A line is
 *     TIME EVENT id=ID key=value ... host=HOST pid=PID
 * TIME is UTC ISO 8601 with milliseconds; a value holding a blank is double-quoted
 * (quotes inside become '). Events:
 *   start   id attempt                      an attempt of a job begins
 *   end     id attempt outcome exit runtime_s it ended; outcome = ok | failed | timeout |
 *           cpu_s job_pid [signal] [reason]  badinput | interrupted; exit is 128 + sig
 *                                            after a signal; runtime_s is wall time,
 *                                            cpu_s the job process's user + system CPU
 *   done    id result                        the result is in place: the job is done
 *   failed  id attempts reason               final failure (no attempt left)
 *   requeue id reason                        put back to pending (orphan, output missing)
 *   run / stop                               a runner started / ended (informative)
 * A job counts as done only once its "done" line is in the journal; the queue rename
 * to done/ follows it. Readers ignore lines they do not understand. */
#ifndef RQ_JOURNAL_H
#define RQ_JOURNAL_H

#include <stddef.h>

struct journal {
    int fd;             /* -1 when closed */
    char *path;
    char host[128];
};

/* Open for appending (created if missing). */
int journal_open(struct journal *j, const char *path);
/* Append "TIME EVENT id=ID FIELDS host=H pid=P\n" (id may be NULL; fields is a
 * preformatted "k=v k=v" string, may be NULL or empty) and fsync. */
int journal_write(struct journal *j, const char *event, const char *id, const char *fields);
/* The same without the fsync: the line becomes durable with the next journal_write.
 * For lines no decision waits on (an attempt's start and end, which the "done" or
 * "failed" line of the job then syncs). */
int journal_write_lazy(struct journal *j, const char *event, const char *id, const char *fields);
/* fsync: every line written so far is on disk. */
int journal_sync(struct journal *j);
void journal_close(struct journal *j);
/* Quote a value for a field if it holds blanks: into buf, returns buf. */
const char *journal_quote(char *buf, size_t size, const char *value);

/* What the journal says about one job. */
struct journal_job {
    char id[17];
    int starts;             /* attempts begun */
    int failures;           /* attempts that ended failed / timeout / badinput */
    int done;               /* a "done" line exists */
    int open_attempt;       /* the last start has no end: interrupted without a trace */
    int interrupted;        /* the last attempt ended "interrupted" or never ended */
    int badinput;           /* the last failure was bad input */
    double runtime_s;       /* runtime of the last successful attempt (NaN if none) */
    double cpu_s;           /* its CPU time, user + system (NaN if none or not recorded) */
    char reason[200];       /* reason of the last failure */
    char last_outcome[16];
};

struct journal_summary {
    struct journal_job *jobs;   /* sorted by id */
    size_t count, alloc;
    double *runtimes;           /* runtimes of successful attempts, in file order */
    size_t n_runtimes, alloc_runtimes;
    double *cpus;               /* CPU times of successful attempts that record one */
    size_t n_cpus, alloc_cpus;
};

/* Read and summarise path; a missing journal is an empty summary. */
int journal_read(const char *path, struct journal_summary *s);
const struct journal_job *journal_find(const struct journal_summary *s, const char *id);
void journal_summary_release(struct journal_summary *s);

#endif
