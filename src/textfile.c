/* textfile.c — bounded whole-file reads and temp + fsync + rename writes. */
#include "textfile.h"
#include "error.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- writes held in memory (textfile_hold_writes) ---------------------------------- */

struct held_file {
    char *path, *text;
    size_t len;
};
static struct held_file *held;
static size_t n_held;
static int holding;

void textfile_hold_writes(void)
{
    holding = 1;
}

int textfile_holding(void)
{
    return holding;
}

void textfile_release_held(void)
{
    for (size_t i = 0; i < n_held; i++) {
        free(held[i].path);
        free(held[i].text);
    }
    free(held);
    held = NULL;
    n_held = 0;
    holding = 0;
}

/* mkdir -p of the directory that holds path (relative or absolute). */
static int make_parents(const char *path)
{
    char dir[4096];
    size_t n = strlen(path);
    if (n >= sizeof dir)
        return error_run("path too long: %s", path);
    memcpy(dir, path, n + 1);
    for (char *slash = strchr(dir + 1, '/'); slash; slash = strchr(slash + 1, '/')) {
        *slash = '\0';
        if (mkdir(dir, 0755) != 0 && errno != EEXIST)
            return error_run("cannot create %s: %s", dir, strerror(errno));
        *slash = '/';
    }
    return RQ_OK;
}

int textfile_flush_held(void)
{
    int rc = RQ_OK;
    holding = 0;
    for (size_t i = 0; i < n_held && rc == RQ_OK; i++)
        if ((rc = make_parents(held[i].path)) == RQ_OK)
            rc = textfile_write_atomic(held[i].path, held[i].text, held[i].len);
    textfile_release_held();
    return rc;
}

static struct held_file *held_find(const char *path)
{
    for (size_t i = 0; i < n_held; i++)
        if (!strcmp(held[i].path, path))
            return &held[i];
    return NULL;
}

static int hold_write(const char *path, const void *data, size_t len)
{
    struct held_file *h = held_find(path);
    char *text = malloc(len + 1);
    if (!text)
        return error_run("out of memory holding %s", path);
    memcpy(text, data, len);
    text[len] = '\0';
    if (!h) {
        struct held_file *p = realloc(held, (n_held + 1) * sizeof *p);
        char *name = strdup(path);
        if (!p || !name) {
            free(text);
            free(name);
            if (p)
                held = p;
            return error_run("out of memory holding %s", path);
        }
        held = p;
        h = &held[n_held++];
        *h = (struct held_file){.path = name};
    }
    free(h->text);
    h->text = text;
    h->len = len;
    return RQ_OK;
}

int textfile_read(const char *path, char **text, size_t *len, size_t max_bytes)
{
    int rc = RQ_ERR_INPUT;
    const struct held_file *h = holding ? held_find(path) : NULL;
    if (h) {
        if (!(*text = malloc(h->len + 1)))
            return error_run("out of memory reading %s", path);
        memcpy(*text, h->text, h->len + 1);
        *len = h->len;
        return RQ_OK;
    }
    char *buf = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return error_input(path, 0, "cannot open: %s", strerror(errno));
    struct stat st;
    if (fstat(fileno(fp), &st) != 0) {
        rc = error_input(path, 0, "cannot stat: %s", strerror(errno));
        goto fail;
    }
    if (S_ISDIR(st.st_mode)) {
        rc = error_input(path, 0, "is a directory");
        goto fail;
    }
    if (S_ISREG(st.st_mode) && (size_t)st.st_size > max_bytes) {
        rc = error_input(path, 0, "file is %lld bytes, over the limit of %zu",
                         (long long)st.st_size, max_bytes);
        goto fail;
    }
    size_t cap = S_ISREG(st.st_mode) ? (size_t)st.st_size + 1 : 4096, n = 0;
    buf = malloc(cap);
    if (!buf) {
        rc = error_run("out of memory reading %s", path);
        goto fail;
    }
    for (;;) {
        if (n + 1 >= cap) {
            if (cap > max_bytes) {
                rc = error_input(path, 0, "file is over the limit of %zu bytes", max_bytes);
                goto fail;
            }
            char *p = realloc(buf, 2 * cap);
            if (!p) {
                rc = error_run("out of memory reading %s", path);
                goto fail;
            }
            buf = p;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - 1 - n, fp);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(fp)) {
        rc = error_input(path, 0, "read error: %s", strerror(errno));
        goto fail;
    }
    buf[n] = '\0';
    fclose(fp);
    *text = buf;
    *len = n;
    return RQ_OK;
fail:
    free(buf);
    fclose(fp);
    return rc;
}

long textfile_line_of(const char *text, size_t off)
{
    long line = 1;
    for (size_t i = 0; i < off; i++)
        if (text[i] == '\n')
            line++;
    return line;
}

int textfile_sync_dir(const char *path)
{
    char *copy = strdup(path);
    if (!copy)
        return error_run("out of memory");
    int fd = open(dirname(copy), O_RDONLY | O_DIRECTORY);
    int rc = RQ_OK;
    if (fd < 0 || fsync(fd) != 0)
        rc = error_run("cannot fsync directory of %s: %s", path, strerror(errno));
    if (fd >= 0)
        close(fd);
    free(copy);
    return rc;
}

/* An existing PATH must be a regular file: rename() would replace a device node, a FIFO
 * or a symlink itself (as root, /dev/full), never write "into" it. */
static int target_ok(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0)
        return errno == ENOENT ? RQ_OK : error_run("cannot stat %s: %s", path, strerror(errno));
    if (!S_ISREG(st.st_mode))
        return error_input(path, 0, "exists and is not a regular file (%s): refusing to replace it",
                           S_ISLNK(st.st_mode) ? "a symbolic link" : S_ISDIR(st.st_mode) ? "a directory"
                                                                                      : "a special file");
    return RQ_OK;
}

int textfile_open(struct textfile_out *out, const char *path)
{
    memset(out, 0, sizeof *out);
    size_t n = strlen(path) + 16;
    int rc = target_ok(path);
    if (rc < 0)
        return rc;
    out->path = strdup(path);
    out->tmp = malloc(n);
    if (!out->path || !out->tmp) {
        textfile_abort(out);
        return error_run("out of memory");
    }
    /* mkstemp: an unpredictable name created with O_EXCL, so a symlink planted at the
     * temporary name is never followed; then the usual 0666 & ~umask. */
    snprintf(out->tmp, n, "%s.tmp.XXXXXX", path);
    int fd = mkstemp(out->tmp);
    if (fd < 0) {
        rc = error_run("cannot create %s: %s", out->tmp, strerror(errno));
        free(out->tmp);
        out->tmp = NULL;
        textfile_abort(out);
        return rc;
    }
    mode_t mask = umask(0);
    umask(mask);
    if (fcntl(fd, F_SETFD, FD_CLOEXEC) == 0 && fchmod(fd, 0666 & ~mask) == 0)
        out->fp = fdopen(fd, "wb");
    if (!out->fp) {
        rc = error_run("cannot create %s: %s", out->tmp, strerror(errno));
        close(fd);
        textfile_abort(out);
        return rc;
    }
    return RQ_OK;
}

int textfile_open_append(const char *path, int flags)
{
    /* O_NONBLOCK: a FIFO planted there must not block the open; cleared below */
    int fd = open(path, flags | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK, 0644);
    if (fd < 0 && errno == ELOOP)
        return error_input(path, 0, "is a symbolic link: refusing to write through it");
    if (fd < 0 && errno != ENXIO)
        return error_run("cannot open %s: %s", path, strerror(errno));
    struct stat st;
    if (fd < 0 || fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        if (fd >= 0)
            close(fd);
        return error_input(path, 0, "is not a regular file: refusing to write to it");
    }
    if (fcntl(fd, F_SETFL, flags & (O_APPEND)) != 0) {
        close(fd);
        return error_run("cannot open %s: %s", path, strerror(errno));
    }
    return fd;
}

int textfile_commit(struct textfile_out *out)
{
    int rc = RQ_OK;
    if (fflush(out->fp) != 0 || ferror(out->fp) || fsync(fileno(out->fp)) != 0) {
        rc = error_run("cannot write %s: %s", out->tmp, strerror(errno));
        goto fail;
    }
    if (fclose(out->fp) != 0) {
        out->fp = NULL;
        rc = error_run("cannot close %s: %s", out->tmp, strerror(errno));
        goto fail;
    }
    out->fp = NULL;
    if (rename(out->tmp, out->path) != 0) {
        rc = error_run("cannot rename %s to %s: %s", out->tmp, out->path, strerror(errno));
        goto fail;
    }
    rc = textfile_sync_dir(out->path);
    free(out->tmp);
    free(out->path);
    out->tmp = out->path = NULL;
    return rc;
fail:
    textfile_abort(out);
    return rc;
}

void textfile_abort(struct textfile_out *out)
{
    if (out->fp)
        fclose(out->fp);
    if (out->tmp)
        unlink(out->tmp);
    free(out->tmp);
    free(out->path);
    memset(out, 0, sizeof *out);
}

int textfile_check_writable(const char *path)
{
    char *copy = strdup(path);
    if (!copy)
        return error_run("out of memory");
    const char *dir = dirname(copy);
    struct stat st;
    int rc = RQ_OK;
    if (stat(dir, &st) != 0)
        rc = error_run("cannot write %s: %s: %s", path, dir, strerror(errno));
    else if (!S_ISDIR(st.st_mode))
        rc = error_run("cannot write %s: %s is not a directory", path, dir);
    else if (access(dir, W_OK | X_OK) != 0)
        rc = error_run("cannot write %s: %s: %s", path, dir, strerror(errno));
    else if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        rc = error_run("cannot write %s: it is a directory", path);
    free(copy);
    return rc;
}

int textfile_write_atomic(const char *path, const void *data, size_t len)
{
    if (holding)
        return hold_write(path, data, len);
    struct textfile_out out;
    int rc = textfile_open(&out, path);
    if (rc < 0)
        return rc;
    if (len && fwrite(data, 1, len, out.fp) != len) {
        rc = error_run("cannot write %s: %s", out.tmp, strerror(errno));
        textfile_abort(&out);
        return rc;
    }
    return textfile_commit(&out);
}
