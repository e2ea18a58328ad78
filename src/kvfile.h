/* kvfile.h — "key = value" text files: manifests (.rec), parameters (.params),
 * jobs (.job), campaigns (.campaign), site files.
 *
 * Syntax: one "key = value" per line; '#' starts a comment (at line start, or after
 * whitespace inside a line); blank lines ignored; keys are [A-Za-z0-9_.-]+; a key
 * appears once. CRLF line ends are accepted. Errors name FILE:LINE.
 * The kvfile owns every string in it; kvfile_release frees them. */
#ifndef RQ_KVFILE_H
#define RQ_KVFILE_H

#include <stddef.h>

struct kv_entry {
    char *key;
    char *value;
    long line;      /* 1-based line in the file; 0 when set by the program;
                     * RQ_LINE_COMMAND_LINE (error.h) when given on the command line */
    int used;       /* set by the getters, for kvfile_check_unused() */
};

/* The keys the readers asked for, present or not: the known keys, from which
 * kvfile_check_unused suggests one for a misspelt key. */
struct kvfile_asked {
    char **key;
    size_t count, alloc;
};

struct kvfile {
    char *path;     /* name used in messages */
    struct kv_entry *entries;
    size_t count, alloc;
    struct kvfile_asked *asked;     /* allocated with the first entry */
    /* how the file spells an unknown key: "solver." for a campaign's solver.KEY (the
     * keys a job takes from its campaign); NULL: as it is */
    const char *unknown_prefix;
};

int kvfile_read(struct kvfile *kv, const char *path);
int kvfile_parse(struct kvfile *kv, const char *name, const char *text, size_t len);
/* Add or replace key (line 0: set by the program). */
int kvfile_set(struct kvfile *kv, const char *key, const char *value, long line);
/* Parse a "key=value" argv word into kv, its line RQ_LINE_COMMAND_LINE (so that an error
 * about its value names the command line, not kv's file); returns RQ_ERR_INPUT on a word
 * without '='. */
int kvfile_set_arg(struct kvfile *kv, const char *word);
struct kv_entry *kvfile_find(const struct kvfile *kv, const char *key);

/* Getters: missing key -> *out unchanged and returns 1 (informative) unless
 * required, then RQ_ERR_INPUT naming the file. Malformed value -> RQ_ERR_INPUT
 * naming FILE:LINE. Doubles must be finite. */
int kvfile_get_string(const struct kvfile *kv, const char *key, const char **out, int required);
int kvfile_get_double(const struct kvfile *kv, const char *key, double *out, int required);
int kvfile_get_long(const struct kvfile *kv, const char *key, long *out, int required);
/* A required string key that a job may override: with override != NULL, *out is the
 * override and the key (if present) is only marked read. */
int kvfile_get_overridable(const struct kvfile *kv, const char *key, const char *override,
                           const char **out);
/* The same for a closed set of words: *index is the position of the value in names[n];
 * any other value is an input error naming FILE:LINE (or the command line). */
int kvfile_get_choice(const struct kvfile *kv, const char *key, const char *override,
                      const char *const *names, int n, int *index);
/* A table of required numeric keys read into the fields of a struct (parameter files):
 * each must be finite and > 0 (positive = 1) or >= 0 (positive = 0), and within the
 * plausible range of the unit its name ends with (_kg, _m, _n_per_m, ...: kvfile.c);
 * the first bad one is an input error naming FILE:LINE. */
struct kvfile_number {
    const char *key;
    size_t offset;      /* offsetof the double in the struct */
    int positive;
};
int kvfile_get_numbers(const struct kvfile *kv, const struct kvfile_number *keys, size_t n,
                       void *base);
/* Every entry not read by a getter is an error ("unknown key"), with the closest key
 * a getter asked for ("did you mean 'pga_g'?"). */
int kvfile_check_unused(const struct kvfile *kv);
/* Serialise as "key = value\n" lines in the stored order. Caller frees. */
char *kvfile_format(const struct kvfile *kv, size_t *len);
void kvfile_release(struct kvfile *kv);

#endif
