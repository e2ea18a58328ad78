/* params_variant.h — tests: a copy of a parameter file with some keys replaced, written
 * where the test may write (RQ_TMP), for runs on a variant of a model. */
#ifndef RQ_TEST_PARAMS_VARIANT_H
#define RQ_TEST_PARAMS_VARIANT_H

#include "kvfile.h"

#include <stdio.h>
#include <stdlib.h>

/* Reads the file from, sets the n pairs keys[2 i] = keys[2 i + 1], writes it to path;
 * returns 0, or -1 when any step failed. */
static inline int params_variant_write(const char *from, const char *path, const char *const *keys, size_t n)
{
    struct kvfile kv = {0};
    int rc = kvfile_read(&kv, from);
    for (size_t i = 0; i < n && rc == 0; i++)
        rc = kvfile_set(&kv, keys[2 * i], keys[2 * i + 1], 0);
    size_t len = 0;
    char *text = rc == 0 ? kvfile_format(&kv, &len) : NULL;
    FILE *fp = text ? fopen(path, "w") : NULL;
    int written = fp && fwrite(text, 1, len, fp) == len;
    if (fp)
        written &= fclose(fp) == 0;
    free(text);
    kvfile_release(&kv);
    return written ? 0 : -1;
}

#endif
