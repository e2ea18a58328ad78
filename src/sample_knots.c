/* sample_knots.c — the cubic through the last four exact observations (sample_knots.h). */
#include "sample_knots.h"
#include "error.h"

#include <math.h>
#include <string.h>

int sample_knots_init(struct sample_knots *k, int n_values)
{
    memset(k, 0, sizeof *k);
    if (n_values < 1 || n_values > SAMPLE_KNOTS_MAX_VALUES)
        return error_run("sample knots: %d values a knot (1 ... %d)", n_values, SAMPLE_KNOTS_MAX_VALUES);
    k->n_values = n_values;
    return RQ_OK;
}

double sample_knots_last_t(const struct sample_knots *k)
{
    return k->count > 0 ? k->t[k->count - 1] : -INFINITY;
}

void sample_knots_push(struct sample_knots *k, double t, const double *v, uint64_t regime)
{
    if (!(t > sample_knots_last_t(k)))
        return;
    if (k->count == SAMPLE_KNOTS) {
        memmove(k->t, k->t + 1, sizeof k->t[0] * (SAMPLE_KNOTS - 1));
        memmove(k->regime, k->regime + 1, sizeof k->regime[0] * (SAMPLE_KNOTS - 1));
        memmove(k->v, k->v + 1, sizeof k->v[0] * (SAMPLE_KNOTS - 1));
        k->count--;
    }
    k->t[k->count] = t;
    k->regime[k->count] = regime;
    memcpy(k->v[k->count], v, sizeof(double) * (size_t)k->n_values);
    k->count++;
}

int sample_knots_interpolate(const struct sample_knots *k, double t, double *out, uint64_t *regime)
{
    if (k->count < SAMPLE_KNOTS || !(t > k->t[SAMPLE_KNOTS - 2] && t <= k->t[SAMPLE_KNOTS - 1]))
        return 0;
    for (int i = 1; i < SAMPLE_KNOTS; i++)
        if (k->regime[i] != k->regime[0])
            return 0;
    /* Lagrange weights l_i(t) = prod_{j != i} (t - t_j) / (t_i - t_j) */
    double l[SAMPLE_KNOTS];
    for (int i = 0; i < SAMPLE_KNOTS; i++) {
        l[i] = 1.0;
        for (int j = 0; j < SAMPLE_KNOTS; j++)
            if (j != i)
                l[i] *= (t - k->t[j]) / (k->t[i] - k->t[j]);
    }
    for (int c = 0; c < k->n_values; c++) {
        double s = 0.0;
        for (int i = 0; i < SAMPLE_KNOTS; i++)
            s += l[i] * k->v[i][c];
        out[c] = s;
    }
    *regime = k->regime[0];
    return 1;
}
