/* model3d_fe_jac.h — the Jacobian of the 3D vehicle on the FE track (model3d_fe.h) in
 * its fixed pattern, by the chain rule through the rail sections.
 *
 * The track is linear and the vehicle sees it only through the rail sections at its
 * wheels, u = N q and du/dt = N v (track_fe_rail_at), and loads it only through the
 * sections' forces F, N^T F. So the vehicle's own Jacobian Jb (the vehicle model with
 * its rail sections as free states: coloured finite differences over its 150 states,
 * model3d_pattern) gives every block: the vehicle rows Jb; their FE columns Jb(:,
 * section) N; the FE rows M^-1 N^T Jb(F, :); the FE block -M^-1 K, -M^-1 C plus M^-1
 * N^T Jb(F, section) N, the contact's stiffness and damping on the rail. One vehicle
 * Jacobian (~30 evaluations of the vehicle alone) instead of hundreds of evaluations
 * of the whole system for the FE columns' colours. */
#ifndef RQ_MODEL3D_FE_JAC_H
#define RQ_MODEL3D_FE_JAC_H

#include "model3d.h"

struct model3d_fe_jac {
    const int *col_ptr, *row_idx;          /* the coupled pattern (model3d_fe_pattern) */
    int n, nnz;
    int vcp[MODEL3D_NY + 1], *vri, vnnz;   /* the vehicle's pattern */
    unsigned char *vzero;                  /* its exact zeros (model3d_pattern) */
    int vcolour[MODEL3D_NY], n_vcolours;
    double vtypical[MODEL3D_NY];
    double *jb;                            /* the vehicle's Jacobian, dense [row][col] */
    /* the coupling's shape-function weights are taken this far ahead of each wheel (m,
     * less than an element: the pattern holds the element after the range): a Jacobian
     * used over the next stretch of travel is then accurate about its middle */
    double lead_m;
    long vehicle_evals;
};

/* lead_m: see struct model3d_fe_jac (0 at rest); >= an element is refused (RQ_ERR_RUN). */
int model3d_fe_jac_init(struct model3d_fe_jac *J, const struct model3d *m, const int *col_ptr,
                        const int *row_idx, int nnz, const double *typical, double lead_m);
void model3d_fe_jac_release(struct model3d_fe_jac *J);
/* values[nnz] at (t, y). Returns RQ_ERR_RUN if an entry falls outside the pattern. */
int model3d_fe_jac_eval(struct model3d_fe_jac *J, const struct model3d *m, double t,
                        const double *y, double *values);

#endif
