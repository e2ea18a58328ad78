/* project.c — the project directory of a campaign (see project.h). */
#include "project.h"
#include "error.h"
#include "textfile.h"

#include <errno.h>
#include <libgen.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int copy_out(char *out, size_t size, const char *s)
{
    if (snprintf(out, size, "%s", s) >= (int)size)
        return error_input(s, 0, "path too long");
    return RQ_OK;
}

int project_absolute(const char *path, char *out, size_t size)
{
    char cwd[PATH_MAX];
    if (path[0] == '/')
        return copy_out(out, size, path);
    if (!getcwd(cwd, sizeof cwd))
        return error_run("cannot read the current directory: %s", strerror(errno));
    if (snprintf(out, size, "%s/%s", cwd, path) >= (int)size)
        return error_input(path, 0, "path too long");
    return RQ_OK;
}

/* The parent of dir when dir's own name is "jobs" (P/jobs -> P), into out: 1; else 0. */
static int above_jobs(const char *dir, char *out, size_t size)
{
    char a[PATH_MAX], b[PATH_MAX];
    snprintf(a, sizeof a, "%s", dir);
    snprintf(b, sizeof b, "%s", dir);
    if (strcmp(basename(a), "jobs") != 0)
        return 0;
    snprintf(out, size, "%s", dirname(b));
    return 1;
}

/* chdir to project (absolute) unless it is the current directory already; then out =
 * abs made relative to it when inside it, else abs. */
static int enter(const char *project, const char *abs, char *out, size_t size)
{
    char cwd[PATH_MAX], real[PATH_MAX];
    if (!realpath(project, real))
        return error_input(project, 0, "the campaign's project directory: %s", strerror(errno));
    if (!getcwd(cwd, sizeof cwd))
        return error_run("cannot read the current directory: %s", strerror(errno));
    if (strcmp(cwd, real) != 0 && chdir(real) != 0)
        return error_run("cannot change to the project directory %s: %s", real, strerror(errno));
    size_t n = strlen(real);
    if (!strncmp(abs, real, n) && abs[n] == '/')
        return copy_out(out, size, abs + n + 1);
    return copy_out(out, size, abs);
}

int project_enter_campaign(const char *path, char *out, size_t size)
{
    char abs[PATH_MAX], dir[PATH_MAX], project[PATH_MAX];
    if (!realpath(path, abs))
        return error_input(path, 0, "cannot open: %s", strerror(errno));
    snprintf(dir, sizeof dir, "%s", abs);
    if (!above_jobs(dirname(dir), project, sizeof project) && !getcwd(project, sizeof project))
        return error_run("cannot read the current directory: %s", strerror(errno));
    return enter(project, abs, out, size);
}

/* The project recorded in queue dir (absolute, real) into out: 1; 0 when none. */
static int recorded(const char *dir, char *out, size_t size)
{
    char path[PATH_MAX + 16], *text = NULL;
    size_t len = 0;
    struct stat st;
    snprintf(path, sizeof path, "%s/project", dir);
    if (lstat(path, &st) != 0 || !S_ISREG(st.st_mode))
        return 0;
    if (textfile_read(path, &text, &len, PROJECT_PATH_MAX) < 0)
        return 0;
    len = strcspn(text, "\n");
    text[len] = '\0';
    int found = text[0] == '/' && len < size;
    if (found)
        memcpy(out, text, len + 1);
    free(text);
    return found;
}

int project_enter_queue(const char *target, char *out, size_t size)
{
    char dir[PATH_MAX], abs[PATH_MAX], project[PATH_MAX], up[PATH_MAX + 16];
    struct stat st;
    if (strchr(target, '/'))
        snprintf(dir, sizeof dir, "%s", target);
    else
        snprintf(dir, sizeof dir, "jobs/%s", target);
    snprintf(up, sizeof up, "%s/queue", dir);
    if (stat(up, &st) != 0 || !S_ISDIR(st.st_mode) || !realpath(dir, abs))
        return copy_out(out, size, target);     /* not a queue: opened as given */
    /* the queue plan made is P/jobs/NAME: P moves with it (a copied project); the
     * recorded project serves a queue kept anywhere else */
    snprintf(up, sizeof up, "%s", abs);
    if (!above_jobs(dirname(up), project, sizeof project) && !recorded(abs, project, sizeof project))
        return copy_out(out, size, target);
    return enter(project, abs, out, size);
}

/* s cut at its last '/' (s keeps the head); the tail's start, or NULL without a '/'. */
static const char *cut_last(char *s)
{
    char *slash = strrchr(s, '/');
    if (!slash)
        return NULL;
    *slash = '\0';
    return slash + 1;
}

int project_enter_job(const char *path, char *out, size_t size)
{
    char abs[PATH_MAX], campaign[PATH_MAX], jobs[PATH_MAX], project[PATH_MAX];
    if (!realpath(path, abs))
        return copy_out(out, size, path);       /* opened as given: job_load says why not */
    /* abs = .../jobs/NAME/queue/STATE/ID.job: the campaign's directory jobs/NAME */
    snprintf(campaign, sizeof campaign, "%s", abs);
    const char *queue = NULL;
    if (cut_last(campaign) && cut_last(campaign))   /* ID.job, then STATE */
        queue = cut_last(campaign);                 /* campaign is then .../jobs/NAME */
    if (!queue || strcmp(queue, "queue") != 0)
        return copy_out(out, size, path);
    snprintf(jobs, sizeof jobs, "%s", campaign);
    if (!cut_last(jobs) || (!above_jobs(jobs, project, sizeof project) &&
                            !recorded(campaign, project, sizeof project)))
        return copy_out(out, size, path);
    return enter(project, abs, out, size);
}

int project_record(const char *queue_dir)
{
    char cwd[PATH_MAX], have[PATH_MAX], path[PATH_MAX + 16], line[PATH_MAX + 2];
    if (!getcwd(cwd, sizeof cwd))
        return error_run("cannot read the current directory: %s", strerror(errno));
    if (recorded(queue_dir, have, sizeof have) && !strcmp(have, cwd))
        return RQ_OK;
    snprintf(path, sizeof path, "%s/project", queue_dir);
    int n = snprintf(line, sizeof line, "%s\n", cwd);
    return textfile_write_atomic(path, line, (size_t)n);
}
