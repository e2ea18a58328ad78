/* spool_options.c — the spooler's options (spool.h): defaults, the command-line
 * options of run and worker (-j, --retries, --timeout, --grace, --halt, --joblog), each
 * checked with the command line's error rules (cli.h). The spooler itself is spool.c. */
#include "spool.h"
#include "error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void spool_options_init(struct spool_options *o)
{
    memset(o, 0, sizeof *o);
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    o->jobs = n > 0 ? (int)(n < SPOOL_MAX_JOBS ? n : SPOOL_MAX_JOBS) : 1;
    o->grace_s = SPOOL_DEFAULT_GRACE_S;
    o->progress = -1;
}

int spool_parse_halt(struct spool_options *o, const char *spec)
{
    const char *p;
    if (!strncmp(spec, "soon,", 5)) {
        o->halt_now = 0;
        p = spec + 5;
    } else if (!strncmp(spec, "now,", 4)) {
        o->halt_now = 1;
        p = spec + 4;
    } else {
        return error_input("command line", 0, "--halt '%s': expected soon,fail=N or now,fail=N[%%]", spec);
    }
    if (strncmp(p, "fail=", 5))
        return error_input("command line", 0, "--halt '%s': expected fail=N or fail=N%%", spec);
    char *end;
    double v = strtod(p + 5, &end);
    if (end == p + 5 || !(v > 0) || (*end && strcmp(end, "%")) || (*end && v > 100))
        return error_input("command line", 0, "--halt '%s': N must be > 0 (and <= 100 with %%)", spec);
    if (*end) {
        o->halt_fail_pct = v;
    } else {
        if (v != floor(v))
            return error_input("command line", 0, "--halt '%s': a count must be an integer", spec);
        o->halt_fail = (long)v;
    }
    return RQ_OK;
}

/* FILE as given when absolute, else under the working directory: run and worker enter
 * the campaign's project before they open it, and the user meant the directory typed in. */
static int absolute_path(const struct cli *c, const char *arg, char *out, size_t size)
{
    char cwd[4096];
    int n = arg[0] == '/' ? snprintf(out, size, "%s", arg)
            : getcwd(cwd, sizeof cwd) ? snprintf(out, size, "%s/%s", cwd, arg)
                                      : -1;
    if (n < 0 || (size_t)n >= size)
        return cli_error(c, "--joblog %s: the path is too long or the working directory unknown", arg);
    return RQ_OK;
}

int spool_set_option(struct spool_options *o, const struct cli *c, int key, const char *arg)
{
    long n = 0;
    int rc = RQ_OK;
    switch (key) {
    case 'q':
        o->progress = PROGRESS_QUIET;
        return 1;
    case 'j':
        rc = cli_integer(c, key, arg, 1, SPOOL_MAX_JOBS, &n);
        o->jobs = (int)n;
        break;
    case SPOOL_OPT_RETRIES:
        rc = cli_integer(c, key, arg, 0, 1000, &n);
        o->retries = (int)n;
        break;
    case SPOOL_OPT_TIMEOUT:
        rc = cli_number(c, key, arg, 0, 1e7, &o->timeout_s);
        break;
    case SPOOL_OPT_GRACE:
        rc = cli_number(c, key, arg, 0, 3600, &o->grace_s);
        break;
    case SPOOL_OPT_HALT:
        rc = cli_check(c, spool_parse_halt(o, arg));
        break;
    case SPOOL_OPT_JOBLOG:
        rc = absolute_path(c, arg, o->joblog_path, sizeof o->joblog_path);
        o->joblog = o->joblog_path;
        break;
    default:
        return 0;
    }
    return rc < 0 ? rc : 1;
}
