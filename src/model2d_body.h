/* model2d_body.h — rigid-body kinematics of the 2D model's attachment points: where a
 * point of a body is (exact rotation of its lever arm by the body's roll), how fast it
 * moves, and the generalised forces of a force applied there. Shared by the
 * connectors (model2d_connector.c) and the wheel-rail contact (model2d_contact.c).
 * The pose (model2d.h) holds the displacements and velocities of model2d.h's layout (3
 * per body) and each body's cos and sin of its roll. */
#ifndef RQ_MODEL2D_BODY_H
#define RQ_MODEL2D_BODY_H

#include "model2d.h"

/* Displacement u and velocity ud of the point r (from the cg in the reference) of body
 * b, and its rotated lever arm rr. The ground (b < 0) does not move. */
void model2d_body_point_motion(const struct model2d_pose *p, int b, const double r[2],
                               double u[2], double ud[2], double rr[2]);
/* Force (fy, fz) at the point with lever arm rr: generalised forces on y, z, phi of
 * body b added to f (nothing for the ground, b < 0). */
void model2d_body_add_force(double *f, int b, const double rr[2], double fy, double fz);

#endif
