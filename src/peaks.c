/* peaks.c — the peaks row: column table, CSV writer and reader. */
#include "peaks.h"
#include "csv.h"
#include "error.h"
#include "suggest.h"
#include "textfile.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#define TEXT(f) {#f, PEAKS_TEXT, offsetof(struct peaks, f), sizeof(((struct peaks *)0)->f), 0}
#define NUM(f) {#f, PEAKS_NUMBER, offsetof(struct peaks, f), sizeof(double), 0}
#define TIMING(f) {#f, PEAKS_NUMBER, offsetof(struct peaks, f), sizeof(double), 1}

const struct peaks_column peaks_columns[] = {
    TEXT(job_id), TEXT(model), TEXT(state), TEXT(record),
    NUM(pga_g), NUM(pga_gal), NUM(speed_kmh), NUM(duration_s),
    NUM(max_qp), NUM(t_max_qp_s), NUM(max_qp_005), NUM(t_max_qp_005_s), NUM(max_qp_2m),
    NUM(max_unloading), NUM(t_max_unloading_s), NUM(max_lift_mm), NUM(t_max_lift_s),
    NUM(max_rel_lat_mm), NUM(t_max_rel_lat_s),
    NUM(max_q_kn), NUM(max_p_kn), NUM(min_p_kn), NUM(static_p_kn), NUM(qp_wheel),
    NUM(pgv_cm_s), NUM(pgd_cm), NUM(arias_m_s), NUM(cav_m_s), NUM(si_cm),
    TEXT(status),
    TIMING(cpu_s), TIMING(steps), TIMING(rhs_evals), TIMING(jac_evals),
    NUM(t_max_q_s), NUM(t_max_p_s), NUM(t_min_p_s),
    NUM(stop_impacts), NUM(max_stop_force_kn),
    NUM(motion_s), TEXT(window),
    NUM(max_hp), NUM(t_max_hp_s),
    TIMING(klu_fill_amd), TIMING(klu_fill_colamd),
    NUM(states), NUM(jac_nnz), TIMING(klu_cpu_s), TIMING(observations),
};
const int peaks_column_count = (int)(sizeof peaks_columns / sizeof peaks_columns[0]);

void peaks_init(struct peaks *p)
{
    memset(p, 0, sizeof *p);
    for (int c = 0; c < peaks_column_count; c++)
        if (peaks_columns[c].kind == PEAKS_NUMBER)
            *(double *)((char *)p + peaks_columns[c].offset) = NAN;
    strcpy(p->status, "ok");
}

/* the last of the text columns the solver writes first (those before status) */
static int last_identity_column(void)
{
    int n = 0;
    while (n < peaks_column_count && peaks_columns[n].kind == PEAKS_TEXT &&
           strcmp(peaks_columns[n].name, "status"))
        n++;
    return n - 1;
}

void peaks_write_identified_header(FILE *fp)
{
    int last = last_identity_column();
    for (int c = 0; c < peaks_column_count; c++) {
        csv_put_text(fp, peaks_columns[c].name, c == 0);
        if (c == last) {
            csv_put_text(fp, "params", 0);
            csv_put_text(fp, "seed", 0);
            csv_put_text(fp, "options", 0);
        }
    }
    csv_end_row(fp);
}

void peaks_write_identified_row(FILE *fp, const struct peaks *p, const struct peaks_identity *id,
                                int timing, int digits, int rounded)
{
    int last = last_identity_column();
    for (int c = 0; c < peaks_column_count; c++) {
        const struct peaks_column *col = &peaks_columns[c];
        const char *field = (const char *)p + col->offset;
        double v = col->kind == PEAKS_TEXT || (col->timing && !timing) ? NAN : *(const double *)field;
        if (col->kind == PEAKS_TEXT)
            csv_put_text(fp, field, c == 0);
        else if (rounded)
            csv_put_rounded(fp, v, digits, c == 0);
        else
            csv_put_number(fp, v, digits, c == 0);
        if (c == last) {
            csv_put_text(fp, id->params, 0);
            csv_put_text(fp, id->seed, 0);
            csv_put_text(fp, id->options, 0);
        }
    }
    csv_end_row(fp);
}

int peaks_write_file(const char *path, const struct peaks *p, const struct peaks_identity *id,
                     int timing)
{
    struct textfile_out out;
    int rc = textfile_open(&out, path);
    if (rc < 0)
        return rc;
    peaks_write_identified_header(out.fp);
    peaks_write_identified_row(out.fp, p, id, timing, 10, 0);
    return textfile_commit(&out);
}

/* a text cell with csv_put_text's formula-injection apostrophe undone */
static const char *text_cell(const char *s)
{
    return s[0] == '\'' && s[1] && strchr("=+-@\t\r", s[1]) ? s + 1 : s;
}

int peaks_identity_from_csv_row(const struct csv_table *t, size_t row, char *params,
                                size_t params_size, char *seed, size_t seed_size, char *options,
                                size_t options_size)
{
    const char *cp = csv_cell(t, row, csv_column(t, "params"));
    const char *cs = csv_cell(t, row, csv_column(t, "seed"));
    const char *co = csv_cell(t, row, csv_column(t, "options"));
    if (!cp || !cs || !co)
        return 0;
    snprintf(params, params_size, "%s", text_cell(cp));
    snprintf(seed, seed_size, "%s", text_cell(cs));
    snprintf(options, options_size, "%s", text_cell(co));
    return 1;
}

int peaks_from_csv_row(struct peaks *p, const struct csv_table *t, size_t row)
{
    peaks_init(p);
    for (int c = 0; c < peaks_column_count; c++) {
        const struct peaks_column *col = &peaks_columns[c];
        const char *s = csv_cell(t, row, csv_column(t, col->name));
        if (!s)
            continue;
        char *field = (char *)p + col->offset;
        if (col->kind == PEAKS_TEXT) {
            s = text_cell(s);
            snprintf(field, col->size, "%s", s);
            if (!strcmp(col->name, "status") && strcmp(s, "ok") && strcmp(s, "lifted") && strcmp(s, "derailed"))
                return error_input(t->path, t->row_line[row], "column status: '%s' is not ok, lifted or derailed", s);
        } else if (*s) {
            char *end;
            double v = strtod(s, &end);
            if (*end)
                return error_input(t->path, t->row_line[row], "column %s: '%s' is not a number",
                                   col->name, s);
            *(double *)field = v;
        }
    }
    return RQ_OK;
}

const char *peaks_closest_number_column(const char *name)
{
    const char *names[sizeof(struct peaks) / sizeof(double)];
    size_t n = 0;
    for (int c = 0; c < peaks_column_count && n < sizeof names / sizeof names[0]; c++)
        if (peaks_columns[c].kind == PEAKS_NUMBER)
            names[n++] = peaks_columns[c].name;
    return suggest_closest(name, names, n);
}
