/* textfile.h — whole-file reads with a size limit, and safe writes.
 *
 * Reading: the whole file into a NUL-terminated buffer (caller frees); a file larger
 * than max_bytes is refused with a message naming it (nothing is allocated for it).
 * Writing: every result file is written to "PATH.tmp.XXXXXX" (mkstemp: created with
 * O_EXCL, never through a symlink), flushed, fsync'ed, renamed onto PATH and the
 * directory fsync'ed, so a reader sees the old file or the whole new one, never a
 * truncated one. A failed write (full disk, RLIMIT_FSIZE) removes the temporary and
 * leaves PATH untouched. An existing PATH that is not a regular file (a device node, a
 * FIFO, a symlink, a directory) is refused as bad input: it is never replaced. */
#ifndef RQ_TEXTFILE_H
#define RQ_TEXTFILE_H

#include <stddef.h>
#include <stdio.h>

#define TEXTFILE_MAX_SMALL ((size_t)1 << 20)    /* 1 MiB: manifests, jobs, params */
#define TEXTFILE_MAX_RECORD ((size_t)256 << 20) /* 256 MiB: accelerograms */

int textfile_read(const char *path, char **text, size_t *len, size_t max_bytes);
/* 1-based line number of byte offset off in text. */
long textfile_line_of(const char *text, size_t off);

struct textfile_out {
    FILE *fp;
    char *path;     /* final name */
    char *tmp;      /* temporary name while open */
};

int textfile_open(struct textfile_out *out, const char *path);
/* Open a file that is appended to or locked in place (journal, logs, locks): open(2)
 * with flags | O_CREAT | O_NOFOLLOW | O_CLOEXEC, mode 0644. A symlink or a non-regular
 * file is refused (RQ_ERR_INPUT, named). Returns the descriptor (>= 0) or a status. */
int textfile_open_append(const char *path, int flags);
/* Flush, fsync, close, rename into place, fsync the directory. */
int textfile_commit(struct textfile_out *out);
/* Close and remove the temporary; PATH is untouched. Safe on a zeroed struct. */
void textfile_abort(struct textfile_out *out);
/* Write len bytes to path atomically (open + write + commit). */
int textfile_write_atomic(const char *path, const void *data, size_t len);
/* path can be written by textfile_open: its directory exists and takes new files, and
 * path is not a directory; else RQ_ERR_RUN, named. (A check before long work: the write
 * itself still goes to a temporary name.) */
int textfile_check_writable(const char *path);
/* fsync the directory that holds path. */
int textfile_sync_dir(const char *path);
/* Writes held in memory (plan, until its grid is checked; --dry-run writes nothing):
 * after textfile_hold_writes, textfile_write_atomic keeps each file's bytes in this
 * process instead of the disk and textfile_read gives them back by the same path, so
 * what a plan derives (a sensitivity campaign's params files, read back for the jobs'
 * IDs and models) is checked without a file created; textfile_holding says whether they
 * are held, textfile_release_held drops them and writes go to the disk again. */
void textfile_hold_writes(void);
int textfile_holding(void);
void textfile_release_held(void);
/* The held files written to the disk in the order first held (their directories
 * created), then released: plan holds what a campaign derives until every grid point is
 * checked, so bad input leaves nothing behind. */
int textfile_flush_held(void);

#endif
