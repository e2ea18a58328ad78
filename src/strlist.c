/* strlist.c — a growing list of owned strings (strlist.h). */
#include "strlist.h"
#include "error.h"

#include <stdlib.h>
#include <string.h>

int strlist_push(char ***items, size_t *count, size_t *alloc, const char *s)
{
    if (*count == *alloc) {
        size_t n = *alloc ? 2 * *alloc : 8;
        char **p = realloc(*items, n * sizeof *p);
        if (!p)
            return error_run("out of memory");
        *items = p;
        *alloc = n;
    }
    char *copy = strdup(s);
    if (!copy)
        return error_run("out of memory");
    (*items)[(*count)++] = copy;
    return RQ_OK;
}
