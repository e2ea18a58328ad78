/* csv.c — RFC 4180 writer with formula-injection escaping, and reader. */
#include "csv.h"
#include "error.h"
#include "textfile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void csv_put_text(FILE *fp, const char *s, int first)
{
    if (!first)
        fputc(',', fp);
    if (!s)
        s = "";
    int quote = strpbrk(s, ",\"\r\n") != NULL;
    int formula = s[0] == '=' || s[0] == '+' || s[0] == '-' || s[0] == '@' ||
                  s[0] == '\t' || s[0] == '\r';
    if (quote)
        fputc('"', fp);
    if (formula)
        fputc('\'', fp);
    for (const char *p = s; *p; p++) {
        if (*p == '"')
            fputs("\"\"", fp);
        else if (*p == '\r' || *p == '\n')
            fputc(' ', fp);
        else
            fputc(*p, fp);
    }
    if (quote)
        fputc('"', fp);
}

void csv_put_number(FILE *fp, double v, int digits, int first)
{
    if (!first)
        fputc(',', fp);
    if (isnan(v))
        return;
    if (v == 0.0)
        v = 0.0; /* no "-0" */
    fprintf(fp, "%.*g", digits, v);
}

void csv_put_rounded(FILE *fp, double v, int digits, int first)
{
    if (!isnan(v) && v == floor(v) && fabs(v) < 1e15) {
        if (!first)
            fputc(',', fp);
        fprintf(fp, "%.0f", v == 0.0 ? 0.0 : v);
        return;
    }
    csv_put_number(fp, v, digits, first);
}

void csv_end_row(FILE *fp) { fputs("\r\n", fp); }

struct builder {
    char **cells;
    size_t n, cap;
    long *lines;
    size_t nl, capl;
};

static int push(char ***arr, size_t *n, size_t *cap, char *s)
{
    if (*n == *cap) {
        size_t c = *cap ? 2 * *cap : 64;
        char **p = realloc(*arr, c * sizeof *p);
        if (!p)
            return -1;
        *arr = p;
        *cap = c;
    }
    (*arr)[(*n)++] = s;
    return 0;
}

int csv_parse(struct csv_table *t, const char *name, const char *text, size_t len)
{
    memset(t, 0, sizeof *t);
    char **cells = NULL;
    size_t n = 0, cap = 0, row_cells = 0, rows_total = 0;
    long *lines = NULL;
    size_t cap_lines = 0;
    long line = 1, row_start_line = 1;
    char *field = malloc(len + 1);
    int rc = RQ_ERR_INPUT;
    t->path = strdup(name);
    if (!field || !t->path) {
        rc = error_run("out of memory");
        goto fail;
    }
    size_t i = 0;
    int more = 0;           /* a ',' was read: another field follows, even at the end */
    while (i < len || more) {
        size_t f = 0;
        more = 0;
        if (text[i] == '"') {
            long quote_line = line;
            i++;
            for (;;) {
                if (i >= len) {
                    rc = error_input(name, quote_line, "unterminated quoted field");
                    goto fail;
                }
                if (text[i] == '"') {
                    if (i + 1 < len && text[i + 1] == '"') {
                        field[f++] = '"';
                        i += 2;
                        continue;
                    }
                    i++;
                    break;
                }
                if (text[i] == '\n')
                    line++;
                field[f++] = text[i++];
            }
        } else {
            while (i < len && text[i] != ',' && text[i] != '\n' && text[i] != '\r') {
                if (text[i] == '"') {   /* RFC 4180: a quote only within a quoted field */
                    rc = error_input(name, line, "a quote inside an unquoted field");
                    goto fail;
                }
                field[f++] = text[i++];
            }
        }
        char *cell = malloc(f + 1);
        if (!cell || push(&cells, &n, &cap, cell) != 0) {
            free(cell);
            rc = error_run("out of memory");
            goto fail;
        }
        memcpy(cell, field, f);
        cell[f] = '\0';
        row_cells++;
        if (i < len && text[i] == ',') {
            i++;
            more = 1;
            continue;
        }
        if (i < len && text[i] == '\r')
            i++;
        if (i < len && text[i] == '\n')
            i++;
        else if (i < len) {
            rc = error_input(name, line, "unexpected character after quoted field");
            goto fail;
        }
        /* end of a row */
        if (rows_total == 0)
            t->cols = row_cells;
        else if (row_cells != t->cols) {
            rc = error_input(name, row_start_line, "row has %zu cells, header has %zu",
                             row_cells, t->cols);
            goto fail;
        }
        if (rows_total > 0) {
            if (t->rows == cap_lines) {
                cap_lines = cap_lines ? 2 * cap_lines : 64;
                long *p = realloc(lines, cap_lines * sizeof *p);
                if (!p) {
                    rc = error_run("out of memory");
                    goto fail;
                }
                lines = p;
            }
            lines[t->rows++] = row_start_line;
        }
        rows_total++;
        row_cells = 0;
        line++;
        row_start_line = line;
    }
    if (rows_total == 0) {
        rc = error_input(name, 1, "empty CSV file (no header)");
        goto fail;
    }
    free(field);
    t->header = cells;
    t->cells = cells + t->cols;
    t->row_line = lines;
    return RQ_OK;
fail:
    for (size_t k = 0; k < n; k++)
        free(cells[k]);
    free(cells);
    free(lines);
    free(field);
    free(t->path);
    memset(t, 0, sizeof *t);
    return rc;
}

int csv_read(struct csv_table *t, const char *path)
{
    char *text = NULL;
    size_t len = 0;
    int rc = textfile_read(path, &text, &len, TEXTFILE_MAX_RECORD);
    if (rc < 0)
        return rc;
    rc = csv_parse(t, path, text, len);
    free(text);
    return rc;
}

int csv_column(const struct csv_table *t, const char *name)
{
    for (size_t c = 0; c < t->cols; c++)
        if (strcmp(t->header[c], name) == 0)
            return (int)c;
    return -1;
}

const char *csv_cell(const struct csv_table *t, size_t row, int col)
{
    if (col < 0 || (size_t)col >= t->cols || row >= t->rows)
        return NULL;
    return t->cells[row * t->cols + (size_t)col];
}

void csv_release(struct csv_table *t)
{
    if (t->header) {
        for (size_t k = 0; k < (t->rows + 1) * t->cols; k++)
            free(t->header[k]);
        free(t->header);
    }
    free(t->row_line);
    free(t->path);
    memset(t, 0, sizeof *t);
}
