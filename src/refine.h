/* refine.h — reduce --refine: narrow the PGA bracket of every State C crossing with
 * extra solver runs through the campaign's queue and the spooler, down to
 * REFINE_TOL_GAL (or the target's tol_gal: 'reduce --refine-tol'). The crossings
 * refined are those of the bases lim tabulates (lim->ix: 'reduce --refine-bases').
 *
 * The threshold is the LOWEST PGA at which the index reaches the limit, and near it the
 * curve need not be monotonic (El Centro on crh-2d: max Q/P 0.1818 at 0.135 g, 0.1542 at
 * 0.145 g, 0.2112 at 0.15 g). Plain bisection keeps the upper half of a bracket whenever
 * its midpoint is below the limit, and so can step past a lower crossing inside the
 * lower half. Each round therefore splits every bracket wider than the tolerance into
 * REFINE_SECTIONS equal parts (REFINE_SECTIONS - 1 new levels), and the next round's
 * bracket is the FIRST crossing among all the levels run: an excursion above the limit
 * at least a quarter of the bracket wide is never skipped, at any round.
 * Each round reduces the results as they are, and for every record curve and limit
 * whose first crossing is bracketed by two levels more than REFINE_TOL_GAL apart (or
 * reached at the lowest level: bracket from 0) it adds the jobs at the section points:
 * copies of one of the curve's job files with only pga_g changed, so their IDs are new
 * jobs of the same model, parameters and record. The round's jobs go to pending/
 * (queue_add) and run under the campaign lock with spool_run, N at a time; the next
 * round sees their results. Rounds end when every bracket is narrow enough (10 gal
 * levels take 4 rounds of 3 jobs) or after REFINE_MAX_ROUNDS. A job that fails stops
 * the refinement (RQ_ERR_RUN; 'railquake status NAME' shows why), unless keep_going
 * ('reduce --keep-going': strong motions where the model fails): its level is then left
 * out, never run again by a later round, and the bracket narrows on the levels that ran. The extra jobs stay
 * in the queue, done: running again reuses them; 'plan --prune' moves them to stale/,
 * and reduce then leaves them out. */
#ifndef RQ_REFINE_H
#define RQ_REFINE_H

#include "spool.h"
#include "threshold.h"

/* The first line of a refinement job's file (then the campaign's name): plan keeps such
 * a job while its curve is the campaign's (cmd_plan.c). */
#define REFINE_JOB_HEADER "# refinement job of campaign "
#define REFINE_TOL_GAL 0.1
#define REFINE_MAX_ROUNDS 16
#define REFINE_SECTIONS 4

struct refine_target {
    const char *campaign;       /* jobs/NAME, as queue_open takes it */
    const char *results_jobs;   /* results/NAME/jobs: must be the queue's results */
    const char *queue_dir;      /* jobs/NAME/queue */
    double tol_gal;             /* bracket width to reach; 0: REFINE_TOL_GAL ... */
    double tol_rel;             /* ... or, when > 0, this fraction of its upper level */
    int keep_going;             /* 1: a failed job's level is left out, the rounds go on */
};

/* Runs the rounds; *extra_jobs counts the jobs added. */
int refine_run(const struct refine_target *t, const struct threshold_limits *lim,
               const struct spool_options *o, size_t *extra_jobs);

#endif
