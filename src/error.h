/* error.h — the one error path of railquake.
 *
 * Modules never exit: they print one message and return a status.
 *   RQ_OK        0   success
 *   RQ_ERR_RUN  -1   the run failed (diverged, timed out, I/O failed)   -> exit 1
 *   RQ_ERR_INPUT -2  bad input; the message names FILE:LINE             -> exit 2
 * Positive values are informative and pass through (SUNDIALS, KLU style).
 * Only main() turns a status into an exit code, with error_exit_code(). */
#ifndef RQ_ERROR_H
#define RQ_ERROR_H

enum rq_status { RQ_OK = 0, RQ_ERR_RUN = -1, RQ_ERR_INPUT = -2 };

/* "railquake: error: MSG"; returns RQ_ERR_RUN. */
int error_run(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* The line of a value given on the command line (a key=value word merged into a job
 * file's keys, kvfile_set_arg): error_input names it "command line: error: MSG", not the
 * file, whose name and line would send the reader to a line that does not hold it. */
#define RQ_LINE_COMMAND_LINE (-1L)

/* "FILE:LINE: error: MSG" (line <= 0: "FILE: error: MSG"; RQ_LINE_COMMAND_LINE: "command
 * line: error: MSG"); returns RQ_ERR_INPUT. */
int error_input(const char *file, long line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* "railquake: warning: MSG" */
void error_warn(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* 0 -> 0, RQ_ERR_INPUT -> 2, any other negative -> 1, positive -> 0. */
int error_exit_code(int status);
/* Set by main: the program name used as message prefix. */
void error_set_program(const char *name);

#endif
