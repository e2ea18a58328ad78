/* error.c — message formatting for the single error path (see error.h). */
#include "error.h"

#include <stdarg.h>
#include <stdio.h>

static const char *program = "railquake";

void error_set_program(const char *name) { program = name; }

int error_run(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "%s: error: ", program);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return RQ_ERR_RUN;
}

int error_input(const char *file, long line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (line == RQ_LINE_COMMAND_LINE)
        fputs("command line: error: ", stderr);
    else if (line > 0)
        fprintf(stderr, "%s:%ld: error: ", file ? file : "(input)", line);
    else
        fprintf(stderr, "%s: error: ", file ? file : "(input)");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return RQ_ERR_INPUT;
}

void error_warn(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "%s: warning: ", program);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int error_exit_code(int status)
{
    if (status >= 0)
        return 0;
    return status == RQ_ERR_INPUT ? 2 : 1;
}
