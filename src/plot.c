/* plot.c — run gnuplot on a script, fork + execve done once (plot.h). */
#include "plot.h"
#include "error.h"
#include "textfile.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

int plot_find_gnuplot(char *path, size_t size)
{
    const char *env = getenv("RQ_GNUPLOT");
    if (env && *env) {
        snprintf(path, size, "%s", env);
        return access(path, X_OK) == 0 ? 0 : 1;
    }
    const char *p = getenv("PATH");
    if (!p || !*p)
        p = "/usr/bin:/bin";
    while (*p) {
        size_t len = strcspn(p, ":");
        if (len > 0 && len + sizeof "/gnuplot" < size) {
            snprintf(path, size, "%.*s/gnuplot", (int)len, p);
            if (access(path, X_OK) == 0)
                return 0;
        }
        p += len;
        if (*p == ':')
            p++;
    }
    return 1;
}

void plot_put_string(FILE *fp, const char *s)
{
    fputc('\'', fp);
    for (; *s; s++) {
        if (*s == '\'')
            fputs("''", fp);
        else if (*s == '\n' || *s == '\r')
            fputc(' ', fp);
        else
            fputc(*s, fp);
    }
    fputc('\'', fp);
}

/* In the child: default signal dispositions, unblocked, stdio on /dev/null. */
static void child_setup(const sigset_t *old)
{
    for (int sig = 1; sig < NSIG; sig++)
        if (sig != SIGKILL && sig != SIGSTOP)
            signal(sig, SIG_DFL);
    sigprocmask(SIG_SETMASK, old, NULL);
    int fd = open("/dev/null", O_RDWR);
    if (fd >= 0) {
        dup2(fd, STDIN_FILENO);
        dup2(fd, STDOUT_FILENO);
        if (fd > STDERR_FILENO)
            close(fd);
    }
}

static int wait_child(pid_t pid, int *status)
{
    for (;;) {
        if (waitpid(pid, status, 0) == pid)
            return 0;
        if (errno != EINTR)
            return -1;
    }
}

int plot_run(const char *gnuplot, const char *script, const char *home)
{
    char home_env[4200];
    snprintf(home_env, sizeof home_env, "HOME=%s", home);
    char *const argv[] = {"gnuplot", (char *)script, NULL};
    char *const envp[] = {home_env, "LC_ALL=C.UTF-8", "PATH=/usr/bin:/bin", NULL};
    int pipefd[2];
    if (pipe(pipefd) != 0)
        return error_run("cannot create a pipe for gnuplot: %s", strerror(errno));
    /* close-on-exec: a successful execve closes it, so the parent reads EOF */
    if (fcntl(pipefd[0], F_SETFD, FD_CLOEXEC) != 0 || fcntl(pipefd[1], F_SETFD, FD_CLOEXEC) != 0) {
        int err = errno;
        close(pipefd[0]);
        close(pipefd[1]);
        return error_run("cannot set close-on-exec on a pipe: %s", strerror(err));
    }
    sigset_t all, old;
    sigfillset(&all);
    sigprocmask(SIG_SETMASK, &all, &old);
    pid_t pid = fork();
    if (pid == 0) {
        close(pipefd[0]);
        child_setup(&old);
        execve(gnuplot, argv, envp);
        int err = errno;
        ssize_t w = write(pipefd[1], &err, sizeof err);
        (void)w;
        _exit(127);
    }
    int fork_errno = errno;
    sigprocmask(SIG_SETMASK, &old, NULL);
    close(pipefd[1]);
    if (pid < 0) {
        close(pipefd[0]);
        return error_run("cannot fork for gnuplot: %s", strerror(fork_errno));
    }
    int exec_errno = 0;
    ssize_t got;
    do
        got = read(pipefd[0], &exec_errno, sizeof exec_errno);
    while (got < 0 && errno == EINTR);
    close(pipefd[0]);
    int status = 0;
    if (wait_child(pid, &status) != 0)
        return error_run("cannot wait for gnuplot: %s", strerror(errno));
    if (got == (ssize_t)sizeof exec_errno)
        return error_run("cannot run %s: %s", gnuplot, strerror(exec_errno));
    if (WIFSIGNALED(status))
        return error_run("%s was killed by signal %d (status %d) on %s", gnuplot,
                         WTERMSIG(status), 128 + WTERMSIG(status), script);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return error_run("%s failed (exit %d) on %s", gnuplot, WEXITSTATUS(status), script);
    return RQ_OK;
}

int plot_svg_commit(int *drawn, const char *tmp, const char *path)
{
    if (!*drawn) {
        unlink(path); /* no stale figure from an earlier reduce */
        return RQ_OK;
    }
    if (rename(tmp, path) != 0)
        return error_run("cannot rename %s to %s: %s", tmp, path, strerror(errno));
    *drawn = 2;
    return textfile_sync_dir(path);
}

void plot_svg_abort(int drawn, const char *tmp)
{
    if (tmp[0] && drawn != 2)
        unlink(tmp);
}

int plot_draw(const char *gnuplot, const char *stem, const struct plot_io *io, int *curves)
{
    char dir[4096], dat_path[4200], gp_path[4200];
    const char *tmp = getenv("TMPDIR");
    *curves = 0;
    snprintf(dir, sizeof dir, "%s/rq-%s.XXXXXX", tmp && *tmp ? tmp : "/tmp", stem);
    if (!mkdtemp(dir))
        return error_run("cannot create a scratch directory %s: %s", dir, strerror(errno));
    snprintf(dat_path, sizeof dat_path, "%s/%s.dat", dir, stem);
    snprintf(gp_path, sizeof gp_path, "%s/%s.gp", dir, stem);
    int rc = RQ_OK;
    FILE *gp = NULL, *dat = fopen(dat_path, "w");
    if (!dat) {
        rc = error_run("cannot create %s: %s", dat_path, strerror(errno));
        goto done;
    }
    *curves = io->data(dat, io->ctx);
    if (ferror(dat) | (fclose(dat) != 0)) {
        rc = error_run("cannot write %s", dat_path);
        goto done;
    }
    if (*curves == 0)
        goto done;
    if (!(gp = fopen(gp_path, "w"))) {
        rc = error_run("cannot create %s: %s", gp_path, strerror(errno));
        goto done;
    }
    io->script(gp, dat_path, io->ctx);
    if (ferror(gp) | (fclose(gp) != 0)) {
        rc = error_run("cannot write %s", gp_path);
        goto done;
    }
    rc = plot_run(gnuplot, gp_path, dir);
done:
    unlink(dat_path);
    unlink(gp_path);
    rmdir(dir);
    return rc;
}

int plot_svg_begin(const char *out_dir, const char *file, char *path, char *tmp, size_t size,
                   char *gnuplot, size_t gsize, char *note, size_t nsize)
{
    snprintf(path, size, "%s/%s", out_dir, file);
    snprintf(tmp, size, "%s/.%s.tmp.%ld", out_dir, file, (long)getpid());
    if (plot_find_gnuplot(gnuplot, gsize) == 0)
        return 0;
    snprintf(note, nsize, "gnuplot was not found when the report was made");
    return 1;
}

int plot_svg_end(int rc, int curves, int *drawn, char *note, size_t nsize,
                 const char *empty_note, const char *tmp)
{
    if (rc == RQ_OK && curves == 0)
        snprintf(note, nsize, "%s", empty_note);
    else if (rc == RQ_OK)
        *drawn = 1;
    if (rc < 0)
        plot_svg_abort(*drawn, tmp);
    return rc;
}
