/* model3d_static.h — static equilibrium of the 3D model under gravity. */
#ifndef RQ_MODEL3D_STATIC_H
#define RQ_MODEL3D_STATIC_H

#include "model3d.h"

struct model3d_static_info {
    long iterations;
    double residual_rel;                    /* max |f| / vehicle weight, all 35 DOF */
    struct model3d_wheel wheels[MODEL3D_WHEELS];
};

/* Settles the vehicle, centred on the smooth track, rolling at m->speed_m_s (t = 0, no
 * ground motion, no irregularity; the steady creep forces included): y (MODEL3D_NY) receives the equilibrium with zero
 * velocities; sets m->static_wheel_load_n (mean P). */
int model3d_static_solve(struct model3d *m, double *y, struct model3d_static_info *info);
/* The same with every wheelset held at lateral_m (m) from the track centre: the vehicle
 * and the rails settle around it (roll, yaw, the bogies and car body), so a run started
 * there (solver_3d_keys.h's initial_lateral_m) has no wheel pressed into its rail at
 * t = 0. Its static_wheel_load_n is still the mean P (the weight / 8). */
int model3d_static_solve_offset(struct model3d *m, double lateral_m, double *y,
                                struct model3d_static_info *info);

#endif
