/* strlist.h — a growing list of owned strings (char **, count, slots): the one routine
 * that appends a copy, doubling the slots so that n appends cost O(n). */
#ifndef RQ_STRLIST_H
#define RQ_STRLIST_H

#include <stddef.h>

/* Appends a copy of s to *items (*count used of *alloc slots); RQ_ERR_RUN when out of
 * memory, the list unchanged but possibly regrown. */
int strlist_push(char ***items, size_t *count, size_t *alloc, const char *s);

#endif
