/* model2d_body.c — attachment-point kinematics of the 2D model (model2d_body.h).
 * Exact rotation: a point r from the centre of mass of a body rolled by phi is at
 * R(phi) r, so a preloaded spring's force has the lever arm of the rolled body (the
 * gravitational roll stiffness of raised centres of mass, m g h, comes from it). */
#include "model2d_body.h"

#include <math.h>

void model2d_body_point_motion(const struct model2d_pose *p, int b, const double r[2],
                               double u[2], double ud[2], double rr[2])
{
    const double *q = p->q, *v = p->v;
    if (b < 0) {
        u[0] = u[1] = ud[0] = ud[1] = 0;
        rr[0] = r[0];
        rr[1] = r[1];
        return;
    }
    double c = p->rot[b][0], s = p->rot[b][1];
    rr[0] = c * r[0] - s * r[1];
    rr[1] = s * r[0] + c * r[1];
    u[0] = q[3 * b] + rr[0] - r[0];
    u[1] = q[3 * b + 1] + rr[1] - r[1];
    double w = v[3 * b + 2];
    ud[0] = v[3 * b] - w * rr[1];
    ud[1] = v[3 * b + 1] + w * rr[0];
}

void model2d_body_add_force(double *f, int b, const double rr[2], double fy, double fz)
{
    if (b < 0)
        return;
    f[3 * b] += fy;
    f[3 * b + 1] += fz;
    f[3 * b + 2] += rr[0] * fz - rr[1] * fy;
}
