/* model3d_fe_jac.c — the coupled Jacobian by the chain rule through the rail sections
 * (model3d_fe_jac.h). */
#include "model3d_fe_jac.h"
#include "error.h"
#include "integrator.h"
#include "model3d_fe.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RAIL_Q(w, c) MODEL3D_RAIL_DOF(w, c)                 /* a section's displacement */
#define RAIL_V(w, c) (MODEL3D_NQ + MODEL3D_RAIL_DOF(w, c))  /* its rate; and its force row */

static int is_section(int i)
{
    return i < 2 * MODEL3D_NQ && i % MODEL3D_NQ >= MODEL3D_VEHICLE_DOF;
}

int model3d_fe_jac_init(struct model3d_fe_jac *J, const struct model3d *m, const int *col_ptr,
                        const int *row_idx, int nnz, const double *typical, double lead_m)
{
    memset(J, 0, sizeof *J);
    if (!(lead_m >= 0 && lead_m < m->fe.le_m))
        return error_run("3D model on the FE track: the Jacobian's lead %g m is not within an "
                         "element (%g m)", lead_m, m->fe.le_m);
    J->lead_m = lead_m;
    J->col_ptr = col_ptr;
    J->row_idx = row_idx;
    J->nnz = nnz;
    J->vri = malloc(sizeof(int) * MODEL3D_NY * MODEL3D_NY);
    J->vzero = malloc(MODEL3D_NY * MODEL3D_NY);
    J->jb = calloc((size_t)MODEL3D_NY * MODEL3D_NY, sizeof *J->jb);
    if (!J->vri || !J->vzero || !J->jb) {
        model3d_fe_jac_release(J);
        return error_run("out of memory");
    }
    model3d_pattern(J->vcp, J->vri, &J->vnnz, J->vzero);
    memcpy(J->vtypical, typical, sizeof J->vtypical);
    if ((J->n_vcolours = integrator_cvode_colour(MODEL3D_NY, J->vcp, J->vri, J->vzero, J->vcolour)) < 0) {
        model3d_fe_jac_release(J);
        return RQ_ERR_RUN;
    }
    return RQ_OK;
}

void model3d_fe_jac_release(struct model3d_fe_jac *J)
{
    free(J->vri);
    free(J->vzero);
    free(J->jb);
    J->vri = NULL;
    J->vzero = NULL;
    J->jb = NULL;
}

/* Jb = d(vehicle rates)/d(vehicle states) at yb by coloured forward differences (the
 * sections' rate rows hold their forces: unit masses on the FE track, model3d.c). */
static void vehicle_jacobian(struct model3d_fe_jac *J, const struct model3d *m, double t,
                             const double *yb)
{
    double f0[MODEL3D_NY], f1[MODEL3D_NY], yp[MODEL3D_NY], sq = sqrt(DBL_EPSILON);
    model3d_eval(m, t, yb, f0, NULL);
    J->vehicle_evals++;
    for (int c = 0; c < J->n_vcolours; c++) {
        memcpy(yp, yb, sizeof yp);
        for (int j = 0; j < MODEL3D_NY; j++)
            if (J->vcolour[j] == c) {
                volatile double bumped = yb[j] + sq * fmax(fabs(yb[j]), J->vtypical[j]);
                yp[j] = bumped;
            }
        model3d_eval(m, t, yp, f1, NULL);
        J->vehicle_evals++;
        for (int j = 0; j < MODEL3D_NY; j++) {
            if (J->vcolour[j] != c)
                continue;
            double h = yp[j] - yb[j];
            for (int k = J->vcp[j]; k < J->vcp[j + 1]; k++)
                J->jb[(size_t)J->vri[k] * MODEL3D_NY + j] = J->vzero[k] ? 0.0 : (f1[J->vri[k]] - f0[J->vri[k]]) / h;
        }
    }
}

/* position of (row, col) in the pattern, -1 if absent */
static int at(const struct model3d_fe_jac *J, int row, int col)
{
    int lo = J->col_ptr[col], hi = J->col_ptr[col + 1] - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2, r = J->row_idx[mid];
        if (r == row)
            return mid;
        if (r < row)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

static int add(const struct model3d_fe_jac *J, double *values, int row, int col, double v)
{
    if (v == 0.0)
        return 0;
    int k = at(J, row, col);
    if (k < 0)
        return 1;
    values[k] += v;
    return 0;
}

/* The vehicle block and the linear track: -M^-1 K, -M^-1 C, dq/dt = v. */
static int fixed_blocks(const struct model3d_fe_jac *J, const struct model3d *m, double *values)
{
    const struct track_fe *t = &m->fe;
    int n = t->n_dof, o = MODEL3D_NY, miss = 0;
    for (int col = 0; col < MODEL3D_NY; col++)
        for (int k = J->col_ptr[col]; k < J->col_ptr[col + 1]; k++) {
            int row = J->row_idx[k];
            if (row < MODEL3D_NY && !is_section(row) && !is_section(col))
                values[k] = J->jb[(size_t)row * MODEL3D_NY + col];
        }
    for (int j = 0; j < n; j++) {
        miss += add(J, values, o + j, o + n + j, 1.0);
        for (int k = t->col_ptr[j]; k < t->col_ptr[j + 1]; k++) {
            int i = t->row_idx[k];
            miss += add(J, values, o + n + i, o + j, -t->k[k] / t->mass[i]);
            miss += add(J, values, o + n + i, o + n + j, -t->c[k] / t->mass[i]);
        }
    }
    return miss;
}

/* Wheel w: the sections' columns and force rows of Jb through the shape functions. */
static int wheel_blocks(const struct model3d_fe_jac *J, const struct model3d *m, double t, int w,
                        double *values)
{
    const struct track_fe *tr = &m->fe;
    int n = tr->n_dof, o = MODEL3D_NY, miss = 0, dof[3][4], cnt[3];
    double wt[3][4], x = model3d_fe_xi(m, w / 2, t) + J->lead_m;
    const double *jb = J->jb;
    for (int c = 0; c < 3; c++)
        cnt[c] = track_fe_weights(tr, w % 2, x, c, dof[c], wt[c]);
    for (int c = 0; c < 3; c++)
        for (int a = 0; a < cnt[c]; a++) {
            int d = dof[c][a];
            double N = wt[c][a], mi = tr->mass[d];
            for (int i = 0; i < MODEL3D_NY; i++) {
                if (is_section(i))
                    continue;
                /* vehicle row i against the FE column: Jb(i, section) N */
                miss += add(J, values, i, o + d, jb[(size_t)i * MODEL3D_NY + RAIL_Q(w, c)] * N);
                miss += add(J, values, i, o + n + d, jb[(size_t)i * MODEL3D_NY + RAIL_V(w, c)] * N);
                /* the FE row of d against vehicle column i: N Jb(F, i) / M */
                miss += add(J, values, o + n + d, i, N * jb[(size_t)RAIL_V(w, c) * MODEL3D_NY + i] / mi);
            }
            for (int c2 = 0; c2 < 3; c2++)      /* the contact on the rail: N Jb(F, s) N / M */
                for (int b = 0; b < cnt[c2]; b++) {
                    double s = N * wt[c2][b] / mi;
                    const double *row = jb + (size_t)RAIL_V(w, c) * MODEL3D_NY;
                    miss += add(J, values, o + n + d, o + dof[c2][b], s * row[RAIL_Q(w, c2)]);
                    miss += add(J, values, o + n + d, o + n + dof[c2][b], s * row[RAIL_V(w, c2)]);
                }
        }
    return miss;
}

int model3d_fe_jac_eval(struct model3d_fe_jac *J, const struct model3d *m, double t,
                        const double *y, double *values)
{
    double yb[MODEL3D_NY];
    model3d_fe_vehicle_state(m, t, y, yb);
    vehicle_jacobian(J, m, t, yb);
    memset(values, 0, sizeof(double) * (size_t)J->nnz);
    int miss = fixed_blocks(J, m, values);
    for (int w = 0; w < MODEL3D_WHEELS; w++)
        miss += wheel_blocks(J, m, t, w, values);
    if (miss)
        return error_run("3D model on the FE track: %d Jacobian entries outside the fixed pattern "
                         "at t = %.6g s", miss, t);
    return RQ_OK;
}
