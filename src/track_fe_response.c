/* track_fe_response.c — static deflection and point receptance of the finite-element
 * track by KLU (track_fe_response.h). */
#include "track_fe_response.h"
#include "error.h"

#include <klu.h>
#include <math.h>
#include <stdlib.h>

#define PI 3.14159265358979323846

int track_fe_response_static(const struct track_fe *t, const double *F, double *q)
{
    klu_common common;
    klu_symbolic *sym = NULL;
    klu_numeric *num = NULL;
    int rc = RQ_OK;
    klu_defaults(&common);
    for (int i = 0; i < t->n_dof; i++)
        q[i] = F[i];
    sym = klu_analyze(t->n_dof, t->col_ptr, t->row_idx, &common);
    if (sym)
        num = klu_factor(t->col_ptr, t->row_idx, t->k, sym, &common);
    if (!sym || !num || !klu_solve(sym, num, t->n_dof, 1, q, &common))
        rc = error_run("track: KLU failed on the stiffness matrix (status %d)", common.status);
    if (num)
        klu_free_numeric(&num, &common);
    if (sym)
        klu_free_symbolic(&sym, &common);
    return rc;
}

/* One frequency: A = K - w^2 M + i w C (interleaved complex, the pattern of K), solve,
 * and read the response at x through the same shape functions. */
static int receptance_at(const struct track_fe *t, klu_symbolic *sym, klu_common *common,
                         double *ax, double *b, int rail, double x, int c, double w,
                         double *magnitude, double *phase)
{
    int n = t->n_dof;
    for (int j = 0; j < n; j++)
        for (int p = t->col_ptr[j]; p < t->col_ptr[j + 1]; p++) {
            ax[2 * p] = t->k[p] - (t->row_idx[p] == j ? w * w * t->mass[j] : 0.0);
            ax[2 * p + 1] = w * t->c[p];
        }
    double *re = b + 2 * (size_t)n, *unit = re + n;
    double F[3] = {0, 0, 0};
    F[c] = 1.0;
    for (int i = 0; i < n; i++)
        unit[i] = 0;
    track_fe_add_load(t, rail, x, F, unit);
    for (int i = 0; i < n; i++) {
        b[2 * i] = unit[i];
        b[2 * i + 1] = 0;
    }
    klu_numeric *num = klu_z_factor(t->col_ptr, t->row_idx, ax, sym, common);
    if (!num || !klu_z_solve(sym, num, n, 1, b, common)) {
        if (num)
            klu_z_free_numeric(&num, common);
        return error_run("track: KLU failed on the dynamic stiffness (status %d)", common->status);
    }
    klu_z_free_numeric(&num, common);
    double u[2];
    for (int part = 0; part < 2; part++) {
        double out[3];
        for (int i = 0; i < n; i++)
            re[i] = b[2 * i + part];
        track_fe_rail_at(t, re, NULL, rail, x, out, NULL);
        u[part] = out[c];
    }
    *magnitude = hypot(u[0], u[1]);
    *phase = atan2(u[1], u[0]);
    return RQ_OK;
}

int track_fe_response_receptance(const struct track_fe *t, int rail, double x, int c,
                                 const double *f_hz, int n_f, double *magnitude, double *phase)
{
    klu_common common;
    klu_defaults(&common);
    int n = t->n_dof, rc = RQ_OK;
    double *ax = malloc(2 * (size_t)t->nnz * sizeof *ax), *b = malloc(4 * (size_t)n * sizeof *b);
    klu_symbolic *sym = ax && b ? klu_analyze(n, t->col_ptr, t->row_idx, &common) : NULL;
    if (!sym)
        rc = ax && b ? error_run("track: KLU analysis failed (status %d)", common.status)
                     : error_run("out of memory");
    for (int i = 0; i < n_f && rc >= 0; i++)
        rc = receptance_at(t, sym, &common, ax, b, rail, x, c, 2 * PI * f_hz[i], &magnitude[i],
                           &phase[i]);
    if (sym)
        klu_free_symbolic(&sym, &common);
    free(ax);
    free(b);
    return rc;
}
