/* slurm.c — the task index, array batches, sbatch scripts, and running sbatch and
 * scontrol (see slurm.h for the index and why the queue, not Slurm, is the truth). */
#include "slurm.h"
#include "error.h"
#include "textfile.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

/* ---------------------------------------------------------------- the index */

static int index_push(struct slurm_index *ix, const char *id)
{
    if (ix->count == ix->alloc) {
        size_t alloc = ix->alloc ? 2 * ix->alloc : 64;
        void *p = realloc(ix->id, alloc * sizeof *ix->id);
        if (!p)
            return error_run("out of memory for the Slurm task index");
        ix->id = p;
        ix->alloc = alloc;
    }
    memcpy(ix->id[ix->count], id, SLURM_ID_LEN);
    ix->id[ix->count][SLURM_ID_LEN] = '\0';
    ix->count++;
    return RQ_OK;
}

int slurm_index_read(struct slurm_index *ix, const char *path)
{
    char *text = NULL;
    size_t len = 0;
    int rc = RQ_OK;
    if (access(path, F_OK) != 0 && errno == ENOENT)
        return RQ_OK;
    rc = textfile_read(path, &text, &len, TEXTFILE_MAX_RECORD);
    if (rc < 0)
        return rc;
    long line = 1;
    for (size_t at = 0; at < len; line++) {
        size_t end = at;
        while (end < len && text[end] != '\n')
            end++;
        if (!job_id_valid(text + at, end - at)) {
            rc = error_input(path, line, "expected a job ID ('j' and 15 hex digits), got '%.*s'",
                             (int)(end - at > 40 ? 40 : end - at), text + at);
            goto fail;
        }
        rc = index_push(ix, text + at);
        if (rc < 0)
            goto fail;
        at = end + 1;
    }
    ix->saved = ix->count;
fail:
    free(text);
    return rc;
}

int slurm_index_write(struct slurm_index *ix, const char *path)
{
    if (ix->saved == ix->count)
        return RQ_OK;
    size_t len = ix->count * (SLURM_ID_LEN + 1);
    char *buf = malloc(len ? len : 1);
    if (!buf)
        return error_run("out of memory writing %s", path);
    for (size_t i = 0; i < ix->count; i++) {
        memcpy(buf + i * (SLURM_ID_LEN + 1), ix->id[i], SLURM_ID_LEN);
        buf[i * (SLURM_ID_LEN + 1) + SLURM_ID_LEN] = '\n';
    }
    int rc = textfile_write_atomic(path, buf, len);
    free(buf);
    if (rc == RQ_OK)
        ix->saved = ix->count;
    return rc;
}

void slurm_index_release(struct slurm_index *ix)
{
    free(ix->id);
    memset(ix, 0, sizeof *ix);
}

/* ---------------------------------------------------------------- batches */

struct slot {
    const char *id;
    long g;                              /* global index */
};

static int slot_by_id(const void *a, const void *b)
{
    return strcmp(((const struct slot *)a)->id, ((const struct slot *)b)->id);
}

static int slot_by_index(const void *a, const void *b)
{
    long x = ((const struct slot *)a)->g, y = ((const struct slot *)b)->g;
    return (x > y) - (x < y);
}

/* Look each ID up in the index (sorted copy + bsearch: campaigns reach 10^5 jobs),
 * appending the unknown ones. */
static int assign_indices(struct slurm_index *ix, char (*ids)[SLURM_ID_LEN + 1], size_t n,
                          struct slot *out)
{
    size_t known = ix->count;
    struct slot *sorted = malloc((known ? known : 1) * sizeof *sorted);
    if (!sorted)
        return error_run("out of memory for the Slurm task index");
    for (size_t i = 0; i < known; i++)
        sorted[i] = (struct slot){ix->id[i], (long)i};
    qsort(sorted, known, sizeof *sorted, slot_by_id);
    int rc = RQ_OK;
    for (size_t i = 0; i < n && rc == RQ_OK; i++) {
        if (!job_id_valid(ids[i], strlen(ids[i]))) {
            rc = error_run("'%s' is not a job ID", ids[i]);
            break;
        }
        struct slot key = {ids[i], 0};
        const struct slot *hit = bsearch(&key, sorted, known, sizeof *sorted, slot_by_id);
        out[i].id = ids[i];
        out[i].g = hit ? hit->g : (long)ix->count;
        if (!hit)
            rc = index_push(ix, ids[i]);
    }
    free(sorted);
    return rc;
}

int slurm_plan_make(struct slurm_plan *plan, struct slurm_index *ix, char (*ids)[SLURM_ID_LEN + 1],
                    size_t n, long max_array)
{
    memset(plan, 0, sizeof *plan);
    plan->max_array = max_array;
    if (max_array < 1)
        return error_run("MaxArraySize %ld is not positive", max_array);
    struct slot *slot = malloc((n ? n : 1) * sizeof *slot);
    if (!slot)
        return error_run("out of memory planning the Slurm arrays");
    int rc = assign_indices(ix, ids, n, slot);
    if (rc < 0)
        goto fail;
    qsort(slot, n, sizeof *slot, slot_by_index);
    for (size_t i = 0; i < n;) {
        long b = slot[i].g / max_array;
        size_t j = i;
        while (j < n && slot[j].g / max_array == b)
            j++;
        void *p = realloc(plan->batch, (plan->nbatch + 1) * sizeof *plan->batch);
        if (!p) {
            rc = error_run("out of memory planning the Slurm arrays");
            goto fail;
        }
        plan->batch = p;
        struct slurm_batch *sb = &plan->batch[plan->nbatch++];
        memset(sb, 0, sizeof *sb);
        sb->batch = b;
        sb->ntasks = j - i;
        sb->task = malloc(sb->ntasks * sizeof *sb->task);
        sb->id = malloc(sb->ntasks * sizeof *sb->id);
        if (!sb->task || !sb->id) {
            rc = error_run("out of memory planning the Slurm arrays");
            goto fail;
        }
        for (size_t k = i; k < j; k++) {
            sb->task[k - i] = slot[k].g % max_array;
            memcpy(sb->id[k - i], slot[k].id, SLURM_ID_LEN + 1);
        }
        i = j;
    }
    free(slot);
    return RQ_OK;
fail:
    free(slot);
    slurm_plan_release(plan);
    return rc;
}

void slurm_plan_release(struct slurm_plan *plan)
{
    for (size_t i = 0; i < plan->nbatch; i++) {
        free(plan->batch[i].task);
        free(plan->batch[i].id);
    }
    free(plan->batch);
    memset(plan, 0, sizeof *plan);
}

int slurm_array_spec(const struct slurm_batch *b, long throttle, char **spec)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    if (!fp)
        return error_run("out of memory for the --array list");
    for (size_t i = 0; i < b->ntasks;) {
        size_t j = i;
        while (j + 1 < b->ntasks && b->task[j + 1] == b->task[j] + 1)
            j++;
        fprintf(fp, "%s%ld", i ? "," : "", b->task[i]);
        if (j > i)
            fprintf(fp, "-%ld", b->task[j]);
        i = j + 1;
    }
    if (throttle > 0)
        fprintf(fp, "%%%ld", throttle);
    if (fclose(fp) != 0) {
        free(buf);
        return error_run("out of memory for the --array list");
    }
    *spec = buf;
    return RQ_OK;
}

/* ---------------------------------------------------------------- the script */

int slurm_check_word(const char *what, const char *word)
{
    if (!word || !*word)
        return error_input("command line", 0, "%s is empty", what);
    for (const char *c = word; *c; c++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./+,=:@-", *c))
            return error_input("command line", 0,
                               "%s '%s' has the character '%c', which a Slurm script cannot "
                               "carry unquoted (use letters, digits and _./+,=:@-)",
                               what, word, *c);
    return RQ_OK;
}

/* The task's resources, directory, output files, shell options, results directory and
 * the --setup lines: the part every script of a submission shares. out_name and
 * err_name are the output files under QUEUE/slurm/, in Slurm's patterns (%A the array
 * job, %a the task, %j the job). */
static void script_environment(FILE *out, const struct slurm_opts *o, const char *out_name,
                               const char *err_name, const char *shell_opts)
{
    /* One solver process per task; no --mem: a node's RealMemory may be left at its
     * 1 MB default, and the solver's footprint is small. */
    fprintf(out,
            "#SBATCH --ntasks=1\n"
            "#SBATCH --cpus-per-task=1\n"
            "#SBATCH --chdir=%s\n"
            "#SBATCH --output=%s/slurm/%s\n"
            "#SBATCH --error=%s/slurm/%s\n"
            "set %s\n",
            o->project, o->queue, out_name, o->queue, err_name, shell_opts);
    if (o->results)
        fprintf(out, "export RAILQUAKE_RESULTS='%s'\n", o->results);
    if (o->setup)
        fprintf(out, "# from --setup %s:\n%s%s", o->setup_path, o->setup,
                o->setup[0] && o->setup[strlen(o->setup) - 1] != '\n' ? "\n" : "");
}

int slurm_script(FILE *out, const struct slurm_opts *o, const struct slurm_plan *plan, size_t k)
{
    const struct slurm_batch *b = &plan->batch[k];
    char *spec = NULL;
    int rc = slurm_array_spec(b, o->throttle, &spec);
    if (rc < 0)
        return rc;
    fprintf(out,
            "#!/bin/bash\n"
            "# railquake campaign %s: %zu job%s as one Slurm job array (batch %zu of %zu).\n"
            "# Written by 'railquake submit --slurm'. Task t runs job ids[t] with\n"
            "# 'railquake worker', which claims it from the queue by rename + flock: a task\n"
            "# whose job is done or running elsewhere exits 0 at once, so a task run twice\n"
            "# is harmless. Task t is line %ld+t (from 0) of %s/slurm/index.\n",
            o->name, b->ntasks, b->ntasks == 1 ? "" : "s", k + 1, plan->nbatch, b->batch * plan->max_array,
            o->queue);
    fprintf(out, "#SBATCH --job-name=rq-%s\n", o->name);
    fprintf(out, "#SBATCH --array=%s\n", spec);
    if (o->partition)
        fprintf(out, "#SBATCH --partition=%s\n", o->partition);
    if (o->time_min > 0)
        fprintf(out, "#SBATCH --time=%ld\n", o->time_min);
    script_environment(out, o, "%A_%a.out", "%A_%a.err", "-u");
    fputs("ids=(\n", out);
    for (size_t i = 0; i < b->ntasks; i++)
        fprintf(out, "  [%ld]=%s\n", b->task[i], b->id[i]);
    fprintf(out,
            ")\n"
            "task=${SLURM_ARRAY_TASK_ID:?not run as a Slurm array task}\n"
            "id=${ids[$task]:-}\n"
            "if [ -z \"$id\" ]; then\n"
            "    echo \"railquake: task $task is not in this array\" >&2\n"
            "    exit 2\n"
            "fi\n"
            "exec '%s' worker '%s' \"$id\"\n",
            o->binary, o->queue);
    free(spec);
    if (ferror(out))
        return error_run("cannot write the Slurm script");
    return RQ_OK;
}

int slurm_ladder_script(FILE *out, const struct slurm_opts *o, const char *campaign)
{
    int rc = slurm_check_word("the campaign file", campaign);
    if (rc == RQ_OK && o->setup_path)
        rc = slurm_check_word("--setup", o->setup_path);
    if (rc < 0)
        return rc;
    fprintf(out,
            "#!/bin/bash\n"
            "# railquake campaign %s: the adaptive ladder's next step, after the arrays of\n"
            "# this submission. Written by 'railquake submit --slurm'. Plans %s again,\n"
            "# which adds the levels the results now call for, and submits them with this\n"
            "# step after them; when no level is left to add, submit says so and the chain\n"
            "# ends.\n",
            o->name, campaign);
    fprintf(out, "#SBATCH --job-name=rq-%s-ladder\n", o->name);
    if (o->partition)
        fprintf(out, "#SBATCH --partition=%s\n", o->partition);
    script_environment(out, o, "ladder-%j.out", "ladder-%j.out", "-eu");
    fprintf(out, "'%s' plan '%s'\nexec '%s' submit --slurm '%s'", o->binary, campaign,
            o->binary, o->queue);
    if (o->partition)
        fprintf(out, " --partition '%s'", o->partition);
    if (o->throttle > 0)
        fprintf(out, " --throttle %ld", o->throttle);
    if (o->time_min > 0)
        fprintf(out, " --time %ld", o->time_min);
    if (o->setup_path)
        fprintf(out, " --setup '%s'", o->setup_path);
    fputc('\n', out);
    if (ferror(out))
        return error_run("cannot write the Slurm script");
    return RQ_OK;
}

/* ---------------------------------------------------------------- sbatch, scontrol */

/* Full path of prog found on PATH, into buf; 1 when not found. */
static int find_program(const char *prog, char *buf, size_t cap)
{
    const char *path = getenv("PATH");
    if (!path || !*path)
        path = "/usr/bin:/bin";
    for (const char *p = path; *p;) {
        const char *colon = strchr(p, ':');
        size_t n = colon ? (size_t)(colon - p) : strlen(p);
        if (n > 0 && (size_t)snprintf(buf, cap, "%.*s/%s", (int)n, p, prog) < cap &&
            access(buf, X_OK) == 0)
            return RQ_OK;
        p += n + (colon ? 1 : 0);
    }
    return 1;
}

/* pipe() with both ends close-on-exec (pipe2 is not POSIX; we are single-threaded). */
static int pipe_cloexec(int fd[2])
{
    if (pipe(fd) != 0)
        return -1;
    if (fcntl(fd[0], F_SETFD, FD_CLOEXEC) != 0 || fcntl(fd[1], F_SETFD, FD_CLOEXEC) != 0)
        return -1;
    return 0;
}

/* Run argv (argv[0] on PATH) with stdin /dev/null, stdout into buf (NUL-terminated,
 * at most cap-1 bytes kept) and stderr passed through (quiet: to /dev/null); *status is the exit code, or
 * 128 + signal. 1 when the program is not installed. Signals are blocked around fork
 * and reset in the child; exec failure comes back over a close-on-exec pipe. */
static int run_capture(char *const argv[], int quiet, char *buf, size_t cap, int *status)
{
    char path[4096];
    int out[2] = {-1, -1}, err[2] = {-1, -1}, rc = RQ_ERR_RUN;
    if (find_program(argv[0], path, sizeof path) != RQ_OK)
        return 1;
    if (pipe_cloexec(out) != 0 || pipe_cloexec(err) != 0) {
        rc = error_run("cannot run %s: pipe: %s", argv[0], strerror(errno));
        goto fail;
    }
    sigset_t all, old;
    sigfillset(&all);
    sigprocmask(SIG_SETMASK, &all, &old);
    pid_t pid = fork();
    if (pid == 0) {
        for (int sig = 1; sig < NSIG; sig++)
            signal(sig, SIG_DFL);
        sigprocmask(SIG_SETMASK, &old, NULL);
        int null = open("/dev/null", O_RDWR);
        if (null >= 0 && dup2(null, 0) >= 0 && dup2(out[1], 1) >= 0 &&
            (!quiet || dup2(null, 2) >= 0))
            execve(path, argv, environ);
        int e = errno;
        ssize_t w = write(err[1], &e, sizeof e);
        (void)w;
        _exit(127);
    }
    int fork_errno = errno;
    sigprocmask(SIG_SETMASK, &old, NULL);
    if (pid < 0) {
        rc = error_run("cannot run %s: fork: %s", argv[0], strerror(fork_errno));
        goto fail;
    }
    close(out[1]);
    close(err[1]);
    out[1] = err[1] = -1;
    size_t n = 0;
    for (;;) {
        char sink[512];
        int full = n + 1 >= cap;
        ssize_t got = full ? read(out[0], sink, sizeof sink) : read(out[0], buf + n, cap - 1 - n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0)
            break;
        if (!full)
            n += (size_t)got;
    }
    buf[n] = '\0';
    int child_errno = 0;
    ssize_t got;
    do
        got = read(err[0], &child_errno, sizeof child_errno);
    while (got < 0 && errno == EINTR);
    int wstatus;
    while (waitpid(pid, &wstatus, 0) < 0)
        if (errno != EINTR) {
            rc = error_run("cannot wait for %s: %s", argv[0], strerror(errno));
            goto fail;
        }
    if (got == (ssize_t)sizeof child_errno) {
        rc = error_run("cannot run %s: %s", path, strerror(child_errno));
        goto fail;
    }
    *status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    rc = RQ_OK;
fail:
    for (int i = 0; i < 2; i++) {
        if (out[i] >= 0)
            close(out[i]);
        if (err[i] >= 0)
            close(err[i]);
    }
    return rc;
}

int slurm_have_sbatch(void)
{
    char path[4096];
    return find_program("sbatch", path, sizeof path) == RQ_OK;
}

int slurm_max_array_size(long *max_array)
{
    static char buf[1 << 16];
    char *argv[] = {"scontrol", "show", "config", NULL};
    int status = 0;
    *max_array = SLURM_MAX_ARRAY_DEFAULT;
    int rc = run_capture(argv, 1, buf, sizeof buf, &status);
    if (rc != RQ_OK || status != 0)
        return rc < 0 ? rc : 1;
    /* A line "MaxArraySize            = 1001". */
    for (char *line = buf; line && *line; line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL) {
        if (strncmp(line, "MaxArraySize", 12) != 0 || (line[12] != ' ' && line[12] != '='))
            continue;
        char *eq = strchr(line, '='), *end = NULL;
        long v = eq ? strtol(eq + 1, &end, 10) : 0;
        if (!eq || end == eq + 1 || v < 1)
            return error_run("scontrol show config: cannot read '%.40s'", line);
        *max_array = v;
        return RQ_OK;
    }
    return 1;
}

int slurm_sbatch(const char *script, const char *after, long *job)
{
    char dep[64], buf[4096];
    char *argv[6];
    int argc = 0, status = 0;
    argv[argc++] = "sbatch";
    if (after) {
        snprintf(dep, sizeof dep, "--dependency=afterany:%s", after);
        argv[argc++] = dep;
        /* afterany never waits for ever, but a dependency on a job Slurm already
         * forgot would: fail then instead. */
        argv[argc++] = "--kill-on-invalid-dep=yes";
    }
    argv[argc++] = (char *)script;
    argv[argc] = NULL;
    int rc = run_capture(argv, 0, buf, sizeof buf, &status);
    if (rc == 1)
        return error_run("sbatch is not installed here (install Slurm's client, or use "
                         "--dry-run to see the script)");
    if (rc < 0)
        return rc;
    if (status != 0)
        return error_run("sbatch %s failed (exit %d)", script, status);
    const char *hit = strstr(buf, "Submitted batch job ");
    char *end = NULL;
    long v = hit ? strtol(hit + 20, &end, 10) : 0;
    if (!hit || end == hit + 20 || v < 1)
        return error_run("sbatch %s: unexpected answer '%.80s'", script, buf);
    *job = v;
    return RQ_OK;
}
