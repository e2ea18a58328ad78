/* project.h — the project directory of a campaign: where all of its paths resolve.
 *
 * A campaign's relative paths — its records and params, jobs/NAME/, results/NAME/
 * ($RAILQUAKE_RESULTS too when relative), and the job files the runner hands to its
 * jobs — are relative to the campaign's project directory, never to the directory a
 * command was started in. The project of a campaign file P/jobs/NAME.campaign is P; of
 * a campaign file anywhere else, the directory 'plan' was started in. 'plan' records it
 * (an absolute path) in jobs/NAME/project; run, worker, status, submit and reduce find
 * it from the queue named on their command line — the directory above the queue's
 * jobs/ (so a project copied elsewhere keeps working), else the recorded one — and
 * change to it, so `railquake run /abs/proj/jobs/demo` from any directory runs, and
 * finds done, exactly the jobs and results it would from /abs/proj; `solve` of a queue's
 * job file changes to it the same way. */
#ifndef RQ_PROJECT_H
#define RQ_PROJECT_H

#include <stddef.h>

#define PROJECT_PATH_MAX 4096

/* Change to the project of campaign file path; *out (size bytes) is the path to open
 * from there (relative to the project when the file is inside it). */
int project_enter_campaign(const char *path, char *out, size_t size);
/* Change to the project of the queue named by target (NAME: jobs/NAME here; or a
 * directory); *out is the target to open from there. A target that is no queue (a
 * results directory for reduce) leaves the directory as it is. */
int project_enter_queue(const char *target, char *out, size_t size);
/* Change to the project of a queue's job file (P/jobs/NAME/queue/STATE/ID.job, as
 * project_enter_queue finds it), so that `solve` reads its records and params as the
 * runner does from any directory; *out is the file's path from there. Any other file
 * leaves the directory as it is (*out = path). */
int project_enter_job(const char *path, char *out, size_t size);
/* Record the current directory as the project of queue_dir (queue_dir/project),
 * unless it already says so. */
int project_record(const char *queue_dir);
/* An option's file argument as an absolute path (before a project_enter_*), into out;
 * a name that does not exist yet is made absolute from the current directory. */
int project_absolute(const char *path, char *out, size_t size);

#endif
