/* sample_knots.c — the cubic through the last four exact observations (sample_knots.h). */
#include "sample_knots.h"
#include "error.h"

#include <math.h>
#include <string.h>

int sample_knots_init(struct sample_knots *k, int n_values, const double *tol)
{
    memset(k, 0, sizeof *k);
    if (n_values < 1 || n_values > SAMPLE_KNOTS_MAX_VALUES)
        return error_run("sample knots: %d values a knot (1 ... %d)", n_values, SAMPLE_KNOTS_MAX_VALUES);
    k->n_values = n_values;
    memcpy(k->tol, tol, sizeof(double) * (size_t)n_values);
    return RQ_OK;
}

/* Lagrange weights at t of the m knots from the first-th on. */
static void weights(const struct sample_knots *k, int first, int m, double t, double *l)
{
    for (int i = 0; i < m; i++) {
        l[i] = 1.0;
        for (int j = 0; j < m; j++)
            if (j != i)
                l[i] *= (t - k->t[first + j]) / (k->t[first + i] - k->t[first + j]);
    }
}

/* The check of sample_knots_init on a full set: the cubic against the quadratic of the
 * last three, at the middle of the last interval. */
static int smooth_enough(const struct sample_knots *k)
{
    double tm = 0.5 * (k->t[SAMPLE_KNOTS - 2] + k->t[SAMPLE_KNOTS - 1]), lc[SAMPLE_KNOTS], lq[SAMPLE_KNOTS - 1];
    weights(k, 0, SAMPLE_KNOTS, tm, lc);
    weights(k, 1, SAMPLE_KNOTS - 1, tm, lq);
    for (int c = 0; c < k->n_values; c++) {
        if (!(k->tol[c] < INFINITY))
            continue;
        double cubic = 0.0, quad = 0.0;
        for (int i = 0; i < SAMPLE_KNOTS; i++)
            cubic += lc[i] * k->v[i][c];
        for (int i = 1; i < SAMPLE_KNOTS; i++)
            quad += lq[i - 1] * k->v[i][c];
        if (!(fabs(cubic - quad) <= k->tol[c]))
            return 0;
    }
    return 1;
}

double sample_knots_last_t(const struct sample_knots *k)
{
    return k->count > 0 ? k->t[k->count - 1] : -INFINITY;
}

void sample_knots_push(struct sample_knots *k, double t, const double *v, uint64_t regime)
{
    k->observations++;
    if (!(t > sample_knots_last_t(k)))
        return;
    if (k->count == SAMPLE_KNOTS) {
        memmove(k->t, k->t + 1, sizeof k->t[0] * (SAMPLE_KNOTS - 1));
        memmove(k->regime, k->regime + 1, sizeof k->regime[0] * (SAMPLE_KNOTS - 1));
        for (int i = 0; i + 1 < SAMPLE_KNOTS; i++)   /* the values held, not the whole rows */
            memcpy(k->v[i], k->v[i + 1], sizeof(double) * (size_t)k->n_values);
        k->count--;
    }
    k->t[k->count] = t;
    k->regime[k->count] = regime;
    memcpy(k->v[k->count], v, sizeof(double) * (size_t)k->n_values);
    k->count++;
    k->smooth = k->count == SAMPLE_KNOTS && smooth_enough(k);
}

int sample_knots_wanted(struct sample_knots *k)
{
    if (k->backoff > 0) {
        k->backoff--;
        return 0;
    }
    return 1;
}

void sample_knots_knot_taken(struct sample_knots *k)
{
    if (k->count == SAMPLE_KNOTS && !k->smooth)
        k->backoff = SAMPLE_KNOTS_BACKOFF;
}

int sample_knots_interpolate(const struct sample_knots *k, double t, double *out, uint64_t *regime)
{
    if (k->count < SAMPLE_KNOTS || !k->smooth || !(t > k->t[SAMPLE_KNOTS - 2] && t <= k->t[SAMPLE_KNOTS - 1]))
        return 0;
    for (int i = 1; i < SAMPLE_KNOTS; i++)
        if (k->regime[i] != k->regime[0])
            return 0;
    double l[SAMPLE_KNOTS];
    weights(k, 0, SAMPLE_KNOTS, t, l);
    for (int c = 0; c < k->n_values; c++) {
        double s = 0.0;
        for (int i = 0; i < SAMPLE_KNOTS; i++)
            s += l[i] * k->v[i][c];
        out[c] = s;
    }
    *regime = k->regime[0];
    return 1;
}
