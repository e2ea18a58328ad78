/* history.c — the time history's shared columns (history.h). */
#include "history.h"
#include "csv.h"

#include <math.h>
#include <string.h>

void history_rate_name(const char *dof, char *buf, size_t size)
{
    size_t n = strlen(dof);
    int is_rad = n > 4 && !strcmp(dof + n - 4, "_rad");
    int is_m = !is_rad && n > 2 && !strcmp(dof + n - 2, "_m");
    size_t stem = is_rad ? n - 4 : is_m ? n - 2 : n;
    snprintf(buf, size, "%.*s_rate_%s", (int)stem, dof, is_rad ? "rad_s" : is_m ? "m_s" : "per_s");
}

void history_wheel_header(FILE *fp, const char *w)
{
    static const char *const cols[] = {"q_%s_kn", "p_%s_kn", "qp_%s", "lift_%s_mm", "ds_%s_mm"};
    char name[64];
    for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++) {
        snprintf(name, sizeof name, cols[c], w);
        csv_put_text(fp, name, 0);
    }
}

void history_wheel_values(FILE *fp, double q_n, double p_n, int lifted, double lift_m, double ds_m)
{
    double qp = lifted || !(p_n > 0) ? NAN : q_n / p_n;
    double cols[] = {q_n * 1e-3, p_n * 1e-3, qp, lift_m * 1e3, ds_m * 1e3};
    for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++)
        csv_put_number(fp, cols[c], 10, 0);
}
