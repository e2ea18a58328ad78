/* record_format.c — the layout readers of accelerogram files (see record_format.h).
 *
 * Invariants: every number goes through num_parse (strtod, whole token consumed, finite,
 * only the characters of a decimal number: "nan", "inf" and hex are refused); every value
 * keeps its line; a header count (NPTS) is compared with the values actually read, and
 * buffers grow with the data, never from a claim. */
#include "record_format.h"
#include "error.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* ---- lines and numbers ------------------------------------------------------------ */

struct lines {
    const char *text;
    size_t len, pos;
    long no;          /* line number of the line last returned */
};

/* Next line without its LF / CRLF end; 0 at the end of the text. */
static int lines_next(struct lines *it, const char **s, size_t *n)
{
    if (it->pos >= it->len)
        return 0;
    const char *p = it->text + it->pos;
    const char *nl = memchr(p, '\n', it->len - it->pos);
    size_t m = nl ? (size_t)(nl - p) : it->len - it->pos;
    it->pos += m + (nl ? 1 : 0);
    if (m > 0 && p[m - 1] == '\r')
        m--;
    it->no++;
    *s = p;
    *n = m;
    return 1;
}

static int is_blank(const char *s, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isspace((unsigned char)s[i]))
            return 0;
    return 1;
}

static int is_sep(char c) { return isspace((unsigned char)c) || c == ',' || c == ';'; }

/* Parse s[0..n) (surrounding blanks allowed) as a finite decimal number. Fortran 'D'
 * exponents are read as 'E'. Returns 0 on success, -1 when it is not a number. */
static int num_parse(const char *s, size_t n, double *v)
{
    char buf[80];
    while (n > 0 && isspace((unsigned char)*s)) {
        s++;
        n--;
    }
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        n--;
    if (n == 0 || n >= sizeof buf)
        return -1;
    for (size_t i = 0; i < n; i++) {
        char c = s[i];
        if (c == 'd' || c == 'D')
            c = 'e';
        if (!isdigit((unsigned char)c) && c != '+' && c != '-' && c != '.' && c != 'e' && c != 'E')
            return -1;
        buf[i] = c;
    }
    buf[n] = '\0';
    char *end;
    errno = 0;
    double x = strtod(buf, &end);
    if (end != buf + n || errno == ERANGE || !isfinite(x))
        return -1;
    *v = x;
    return 0;
}

/* Next token of s[*i..n) separated by blanks, ',' or ';'. 0 when none is left. */
static int token_next(const char *s, size_t n, size_t *i, const char **t, size_t *tn)
{
    while (*i < n && is_sep(s[*i]))
        (*i)++;
    if (*i >= n)
        return 0;
    size_t a = *i;
    while (*i < n && !is_sep(s[*i]))
        (*i)++;
    *t = s + a;
    *tn = *i - a;
    return 1;
}

/* A token meant as a number: it starts like one, or is a spelling of NaN or infinity
 * (so that "0.01 nan" is a bad data row, not a header line). */
static int looks_numeric(const char *t, size_t n)
{
    if (n && (*t == '+' || *t == '-')) {
        t++;
        n--;
    }
    if (n && (isdigit((unsigned char)*t) || *t == '.'))
        return 1;
    return (n == 3 && (!strncasecmp(t, "nan", 3) || !strncasecmp(t, "inf", 3))) ||
           (n == 8 && !strncasecmp(t, "infinity", 8));
}

/* A header line: its first token does not look like a number. */
static int is_text_line(const char *s, size_t n)
{
    size_t i = 0, tn;
    const char *t;
    return token_next(s, n, &i, &t, &tn) && !looks_numeric(t, tn);
}

/* The first token of the line that is not a finite number (for messages). */
static void first_bad(const char *s, size_t n, const char **t, size_t *tn)
{
    size_t i = 0;
    double v;
    while (token_next(s, n, &i, t, tn))
        if (num_parse(*t, *tn, &v) != 0)
            return;
    *t = s;
    *tn = 0;
}

/* Number of tokens when every token of the line is a number, else -1. */
static int numeric_tokens(const char *s, size_t n)
{
    size_t i = 0, tn;
    const char *t;
    int count = 0;
    double v;
    while (token_next(s, n, &i, &t, &tn)) {
        if (num_parse(t, tn, &v) != 0)
            return -1;
        count++;
    }
    return count;
}

static int raw_push(struct record_raw *raw, double v, long line, const char *path)
{
    if (raw->n == raw->cap) {
        size_t cap = raw->cap ? 2 * raw->cap : 4096;
        double *nv = realloc(raw->v, cap * sizeof *nv);
        if (!nv)
            return error_run("out of memory reading %s", path);
        raw->v = nv;
        long *nl = realloc(raw->line, cap * sizeof *nl);
        if (!nl)
            return error_run("out of memory reading %s", path);
        raw->line = nl;
        raw->cap = cap;
    }
    raw->v[raw->n] = v;
    raw->line[raw->n] = line;
    raw->n++;
    return RQ_OK;
}

static int bad_token(const char *path, long line, const char *t, size_t tn)
{
    return error_input(path, line, "'%.*s' is not a finite number", (int)(tn > 40 ? 40 : tn), t);
}

/* Every token of the line is a value (whitespace-separated). */
static int push_tokens(struct record_raw *raw, const char *path, long no, const char *s, size_t n)
{
    size_t i = 0, tn;
    const char *t;
    double v;
    while (token_next(s, n, &i, &t, &tn)) {
        if (num_parse(t, tn, &v) != 0)
            return bad_token(path, no, t, tn);
        int rc = raw_push(raw, v, no, path);
        if (rc < 0)
            return rc;
    }
    return RQ_OK;
}

/* Fixed-width fields of w characters (Fortran nFw.d): values may touch. A blank field
 * ends the line; a field after it is an error. */
static int push_fields(struct record_raw *raw, const char *path, long no, const char *s, size_t n,
                       size_t w)
{
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        n--;
    for (size_t a = 0; a < n; a += w) {
        size_t m = n - a < w ? n - a : w;
        double v;
        if (num_parse(s + a, m, &v) != 0)
            return error_input(path, no, "field %zu ('%.*s') is not a number in the %zu-character layout",
                               a / w + 1, (int)m, s + a, w);
        int rc = raw_push(raw, v, no, path);
        if (rc < 0)
            return rc;
    }
    return RQ_OK;
}

/* ---- header hints ------------------------------------------------------------------- */

static const char *find_ci(const char *s, size_t n, const char *needle)
{
    size_t m = strlen(needle);
    for (size_t i = 0; i + m <= n; i++)
        if (strncasecmp(s + i, needle, m) == 0)
            return s + i;
    return NULL;
}

/* Units a header line declares, or NULL. */
static const char *units_hint(const char *s, size_t n)
{
    static const struct { const char *text, *units; } hints[] = {
        {"units of g", "g"}, {"(g)", "g"}, {"[g]", "g"}, {"in g ", "g"},
        {"cm/sec/sec", "gal"}, {"cm/s/s", "gal"}, {"cm/s2", "gal"}, {"cm/s^2", "gal"},
        {"(gal)", "gal"}, {"[gal]", "gal"}, {"m/s/s", "m/s2"}, {"m/s2", "m/s2"}, {"m/s^2", "m/s2"},
    };
    for (size_t i = 0; i < sizeof hints / sizeof hints[0]; i++) {
        const char *p = find_ci(s, n, hints[i].text);
        /* "m/s2" inside "cm/s2" is gal, checked first above */
        if (p && !(hints[i].units[0] == 'm' && p > s && (p[-1] == 'c' || p[-1] == 'C')))
            return hints[i].units;
    }
    return NULL;
}

static void note_units(struct record_raw *raw, const char *s, size_t n, long no)
{
    const char *u = units_hint(s, n);
    if (u && !raw->units) {
        raw->units = u;
        raw->units_line = no;
    }
}

/* ---- two-column and plain ------------------------------------------------------------ */

/* Snap a fitted dt to 9 significant digits when that is within 1e-9 (printed files). */
static double dt_snap(double dt)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%.9g", dt);
    double s = strtod(buf, NULL);
    return fabs(s - dt) <= 1e-9 * dt ? s : dt;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A time column off its uniform grid at row k (dt fitted end to end): where one step of
 * the file differs from its usual step (the median of its steps) by over 1 %, that row is
 * named (a gap or a repeated stretch; the fit spreads it over the whole file), else row k. */
static int time_gap(const struct record_raw *raw, const char *path, const double *tcol, size_t tn, size_t k,
                    double dt)
{
    double *step = malloc((tn - 1) * sizeof *step);
    if (!step)
        return error_run("out of memory reading %s", path);
    for (size_t i = 1; i < tn; i++)
        step[i - 1] = tcol[i] - tcol[i - 1];
    qsort(step, tn - 1, sizeof *step, cmp_double);
    double usual = dt_snap(step[(tn - 1) / 2]);
    free(step);
    for (size_t i = 1; i < tn; i++)
        if (fabs(tcol[i] - tcol[i - 1] - usual) > 0.01 * usual)
            return error_input(path, raw->line[i], "time %g follows %g: a step of %g s where the file's "
                               "step is %g s (the time column must be uniform)", tcol[i], tcol[i - 1],
                               tcol[i] - tcol[i - 1], usual);
    return error_input(path, raw->line[k], "time %g breaks the uniform step %g s (expected %g)", tcol[k], dt,
                       tcol[0] + (double)k * dt);
}

static int read_two_column(struct record_raw *raw, const char *path, struct lines *it)
{
    const char *s;
    size_t n;
    double *tcol = NULL;
    size_t tn = 0, tcap = 0;
    int rc = RQ_OK, data = 0;
    long first_no = 0;
    while (lines_next(it, &s, &n)) {
        if (is_blank(s, n))
            continue;
        int k = numeric_tokens(s, n);
        if (!data && is_text_line(s, n)) {
            raw->header_lines++;
            note_units(raw, s, n, it->no);
            continue;
        }
        if (k < 0) {
            const char *t;
            size_t bn;
            first_bad(s, n, &t, &bn);
            rc = bad_token(path, it->no, t, bn);
            goto fail;
        }
        if (k != 2) {
            rc = error_input(path, it->no, "expected 2 columns (time, acceleration), found %d", k);
            goto fail;
        }
        data = 1;
        size_t i = 0, ln;
        const char *t;
        double tv, av;
        token_next(s, n, &i, &t, &ln);
        num_parse(t, ln, &tv);
        token_next(s, n, &i, &t, &ln);
        num_parse(t, ln, &av);
        if (tn == 0)
            first_no = it->no;
        if (tn > 0 && !(tv > tcol[tn - 1])) {
            rc = error_input(path, it->no, "time %g does not increase (previous %g)", tv, tcol[tn - 1]);
            goto fail;
        }
        if (tn == tcap) {
            tcap = tcap ? 2 * tcap : 4096;
            double *p = realloc(tcol, tcap * sizeof *p);
            if (!p) {
                rc = error_run("out of memory reading %s", path);
                goto fail;
            }
            tcol = p;
        }
        tcol[tn++] = tv;
        rc = raw_push(raw, av, it->no, path);
        if (rc < 0)
            goto fail;
    }
    if (tn < 2) {
        rc = error_input(path, tn ? first_no : it->no, "%s: a two-column record needs at least 2 rows",
                         tn ? "one data row" : "no data rows");
        goto fail;
    }
    /* The time column must be uniform: dt fitted end to end, every row within 1 % of dt
     * of its place (files print t to 3-6 decimals). */
    double dt = dt_snap((tcol[tn - 1] - tcol[0]) / (double)(tn - 1));
    for (size_t k = 0; k < tn; k++)
        if (fabs(tcol[k] - tcol[0] - (double)k * dt) > 0.01 * dt) {
            rc = time_gap(raw, path, tcol, tn, k, dt);
            goto fail;
        }
    raw->dt_s = dt;
    raw->dt_line = first_no;
    raw->t0_s = tcol[0];
    /* FEMA P695 converted files (no header) begin with a (0, 0) row before the PEER
     * samples; it lies on the time grid and is kept as the t = 0 sample, so times equal
     * the file's time column (SOURCES.md's PGA times). Counted for reporting only. */
    if (raw->header_lines == 0 && tcol[0] == 0.0 && raw->v[0] == 0.0)
        raw->pad_rows = 1;
fail:
    free(tcol);
    return rc;
}

static int read_plain(struct record_raw *raw, const char *path, struct lines *it, int dollar)
{
    const char *s;
    size_t n;
    int data = 0;
    while (lines_next(it, &s, &n)) {
        if (is_blank(s, n))
            continue;
        if (!data && dollar && s[0] == '$') {
            /* GB18030 header text: only its ASCII units are looked at */
            raw->header_lines++;
            note_units(raw, s, n, it->no);
            continue;
        }
        if (!data && !dollar && is_text_line(s, n)) {
            raw->header_lines++;
            note_units(raw, s, n, it->no);
            continue;
        }
        data = 1;
        int rc = push_tokens(raw, path, it->no, s, n);
        if (rc < 0)
            return rc;
    }
    return RQ_OK;
}

/* ---- PEER AT2 ----------------------------------------------------------------------- */

/* Integer count from a token: a whole number in [1, limit]. */
static int count_parse(const char *path, long no, const char *t, size_t tn, size_t limit, size_t *out)
{
    double v;
    if (num_parse(t, tn, &v) != 0 || v != floor(v) || v < 1)
        return error_input(path, no, "NPTS '%.*s' is not a positive whole number", (int)tn, t);
    /* every value takes at least two bytes ("0 "), so a claim above len/2 is false */
    if (v > (double)limit)
        return error_input(path, no, "NPTS %.0f is more values than the file can hold (%zu bytes)",
                           v, 2 * limit);
    *out = (size_t)v;
    return RQ_OK;
}

/* After 'key' in the line: blanks, '=', blanks, a token. */
static int keyword_value(const char *s, size_t n, const char *key, const char **t, size_t *tn)
{
    const char *p = find_ci(s, n, key);
    if (!p)
        return -1;
    size_t i = (size_t)(p - s) + strlen(key);
    while (i < n && isspace((unsigned char)s[i]))
        i++;
    if (i < n && s[i] == '=')
        i++;
    while (i < n && isspace((unsigned char)s[i]))
        i++;
    size_t a = i;
    while (i < n && !is_sep(s[i]))
        i++;
    if (i == a)
        return -1;
    /* "DT= .02000 SEC": the token may carry no unit; "7500," loses its comma above */
    *t = s + a;
    *tn = i - a;
    return 0;
}

/* Fortran field width declared in header text ("8F10.5" -> 10), 0 when none. */
static size_t fortran_width(const char *s, size_t n)
{
    for (size_t i = 1; i + 3 < n; i++) {
        if ((s[i] != 'F' && s[i] != 'f') || !isdigit((unsigned char)s[i - 1]))
            continue;
        size_t j = i + 1, w = 0;
        while (j < n && isdigit((unsigned char)s[j]))
            w = 10 * w + (size_t)(s[j++] - '0');
        if (w >= 4 && w <= 30 && j < n && s[j] == '.')
            return w;
    }
    return 0;
}

static int read_at2(struct record_raw *raw, const char *path, struct lines *it, const char *want,
                    size_t len)
{
    const char *s, *t;
    size_t n, tn, npts = 0, width = 0;
    long npts_no = 0;
    int rc;
    /* header: up to 10 lines, ending with the NPTS line */
    while (!npts_no && lines_next(it, &s, &n)) {
        if (it->no > 10)
            break;
        note_units(raw, s, n, it->no);
        if (!width)
            width = fortran_width(s, n);
        raw->header_lines++;
        const char *p = find_ci(s, n, "NPTS");
        if (!p)
            continue;
        npts_no = it->no;
        size_t i = 0;
        if (keyword_value(s, n, "NPTS", &t, &tn) == 0 && num_parse(t, tn, &raw->dt_s) == 0) {
            /* "NPTS= 1559, DT= .02000 SEC" or "NPTS = 7500 , DT = .020 SEC ," */
            rc = count_parse(path, it->no, t, tn, len / 2, &npts);
            if (rc < 0)
                return rc;
            if (keyword_value(s, n, "DT", &t, &tn) != 0 || num_parse(t, tn, &raw->dt_s) != 0)
                return error_input(path, it->no, "no number after DT in the NPTS line");
            raw->format = width ? "at2-peknold" : "at2";
        } else if (token_next(s, n, &i, &t, &tn) && (size_t)(t - s) < (size_t)(p - s)) {
            /* old layout: "4096    0.0100    NPTS, DT" */
            rc = count_parse(path, it->no, t, tn, len / 2, &npts);
            if (rc < 0)
                return rc;
            if (!token_next(s, n, &i, &t, &tn) || num_parse(t, tn, &raw->dt_s) != 0)
                return error_input(path, it->no, "no DT number before the NPTS, DT labels");
            raw->format = "at2-old";
        } else {
            return error_input(path, it->no, "cannot read NPTS and DT from this line");
        }
    }
    if (!npts_no)
        return error_input(path, it->no, "no NPTS, DT line in the first 10 lines of an AT2 file");
    raw->dt_line = npts_no;
    /* format= may choose columns (at2-peknold) or blanks (at2) for a keyword header, but
     * not contradict the header's layout */
    int old = !strcmp(raw->format, "at2-old");
    if (want && old != !strcmp(want, "at2-old"))
        return error_input(path, npts_no, "format = %s given, but this NPTS line is of layout %s",
                           want, raw->format);
    if (want && !strcmp(want, "at2-peknold") && !width)
        width = 10;
    if (want && !strcmp(want, "at2"))
        width = 0;
    if (!old)
        raw->format = width ? "at2-peknold" : "at2";
    while (lines_next(it, &s, &n)) {
        if (is_blank(s, n))
            continue;
        rc = width ? push_fields(raw, path, it->no, s, n, width) : push_tokens(raw, path, it->no, s, n);
        if (rc < 0)
            return rc;
        if (raw->n > npts)
            return error_input(path, it->no, "more values than NPTS = %zu (line %ld)", npts, npts_no);
    }
    if (raw->n != npts)
        return error_input(path, npts_no, "NPTS = %zu but the file has %zu values", npts, raw->n);
    return RQ_OK;
}

/* ---- K-NET / KiK-net ASCII ---------------------------------------------------------- */

static int read_knet(struct record_raw *raw, const char *path, struct lines *it)
{
    const char *s;
    size_t n;
    double freq = 0, num = 0, den = 0;
    long freq_no = 0, scale_no = 0;
    int rc;
    while (lines_next(it, &s, &n)) {
        raw->header_lines++;
        if (!strncasecmp(s, "Sampling Freq(Hz)", 17)) {
            char *end;
            char buf[64];
            size_t m = n - 17 < sizeof buf - 1 ? n - 17 : sizeof buf - 1;
            memcpy(buf, s + 17, m);
            buf[m] = '\0';
            errno = 0;
            freq = strtod(buf, &end);
            freq_no = it->no;
            if (end == buf || errno == ERANGE || !isfinite(freq) || freq <= 0 ||
                (*end && strncasecmp(end, "Hz", 2) != 0))
                return error_input(path, it->no, "cannot read the sampling frequency");
        } else if (!strncasecmp(s, "Scale Factor", 12)) {
            /* "Scale Factor      2000(gal)/8388608": gal per count = 2000 / 8388608 */
            const char *p = memchr(s, '(', n), *q = memchr(s, '/', n);
            scale_no = it->no;
            if (!p || !q || q < p || num_parse(s + 12, (size_t)(p - s) - 12, &num) != 0 ||
                num_parse(q + 1, n - (size_t)(q + 1 - s), &den) != 0 || den == 0 ||
                strncasecmp(p, "(gal)", 5) != 0)
                return error_input(path, it->no, "cannot read the scale factor A(gal)/B");
            raw->units = "gal";
            raw->units_line = it->no;
        } else if (!strncasecmp(s, "Memo.", 5)) {
            break;
        }
    }
    if (!freq_no || !scale_no)
        return error_input(path, it->no, "K-NET header without %s", freq_no ? "Scale Factor" : "Sampling Freq(Hz)");
    raw->dt_s = 1.0 / freq;
    raw->dt_line = freq_no;
    while (lines_next(it, &s, &n)) {
        rc = push_tokens(raw, path, it->no, s, n);
        if (rc < 0)
            return rc;
    }
    if (raw->n == 0)
        return RQ_OK;
    /* K-NET: acceleration = counts * scale factor, minus the mean of the record */
    double mean = 0;
    for (size_t k = 0; k < raw->n; k++)
        mean += raw->v[k];
    mean /= (double)raw->n;
    for (size_t k = 0; k < raw->n; k++)
        raw->v[k] = (raw->v[k] - mean) * num / den;
    return RQ_OK;
}

/* ---- detection and entry -------------------------------------------------------------- */

static const char *const layouts[] = {"auto", "two-column", "plain", "dollar-header", "at2-old",
                                      "at2-peknold", "at2", "knet"};

int record_format_known(const char *name)
{
    for (size_t i = 0; i < sizeof layouts / sizeof layouts[0]; i++)
        if (!strcmp(name, layouts[i]))
            return 1;
    return 0;
}

/* The layout from the first lines of the text. */
static const char *detect(const char *text, size_t len)
{
    struct lines it = {text, len, 0, 0};
    const char *s;
    size_t n;
    int first = 1;
    /* AT2 first: its text lines may start with a number ("1559 points at ...") */
    while (lines_next(&it, &s, &n) && it.no <= 10)
        if (find_ci(s, n, "NPTS") && find_ci(s, n, "DT"))
            return "at2";
    it.pos = 0;
    it.no = 0;
    while (lines_next(&it, &s, &n) && it.no <= 40) {
        if (is_blank(s, n))
            continue;
        if (first && s[0] == '$')
            return "dollar-header";
        if (first && !strncasecmp(s, "Origin Time", 11))
            return "knet";
        if (!is_text_line(s, n)) {
            int k = numeric_tokens(s, n);
            return k == 2 ? "two-column" : "plain";
        }
        first = 0;
    }
    return "plain";
}

int record_format_read(struct record_raw *raw, const char *path, const char *text, size_t len,
                       const char *format)
{
    memset(raw, 0, sizeof *raw);
    const char *nul = memchr(text, '\0', len);
    if (nul) {
        long line = 1;
        for (const char *p = text; p < nul; p++)
            line += *p == '\n';
        return error_input(path, line, "binary data (NUL byte): not a text accelerogram");
    }
    /* a UTF-8 byte order mark (Windows editors write one) is not part of the first line:
     * left in, it made the first data row a text line and its sample was dropped */
    if (len >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3)) {
        text += 3;
        len -= 3;
    }
    const char *given = format && strcmp(format, "auto") ? format : NULL;
    if (!given)
        format = detect(text, len);
    struct lines it = {text, len, 0, 0};
    int rc;
    if (!strcmp(format, "two-column")) {
        raw->format = "two-column";
        rc = read_two_column(raw, path, &it);
    } else if (!strcmp(format, "plain") || !strcmp(format, "dollar-header")) {
        raw->format = format[0] == 'p' ? "plain" : "dollar-header";
        rc = read_plain(raw, path, &it, format[0] == 'd');
    } else if (!strncmp(format, "at2", 3)) {
        rc = read_at2(raw, path, &it, given, len);
    } else if (!strcmp(format, "knet")) {
        raw->format = "knet";
        rc = read_knet(raw, path, &it);
    } else {
        return error_input(path, 0, "unknown record format '%s'", format);
    }
    if (rc == RQ_OK && raw->n == 0)
        rc = error_input(path, it.no > 0 ? it.no : 1, "no acceleration values in the file");
    return rc;
}

void record_raw_release(struct record_raw *raw)
{
    free(raw->v);
    free(raw->line);
    raw->v = NULL;
    raw->line = NULL;
    raw->n = raw->cap = 0;
}
