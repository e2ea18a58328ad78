/* model2d_connector.h — the connectors of the 2D model between bodies (and the ground):
 * the zero-length Cartesian spring-dampers of the suspensions, fasteners and mortar
 * (struct model2d_spring in model2d.h, the paper's Cartesian connector elements), and
 * the secondary lateral bump stop between car body and bogie. Forces and their
 * potential energy; the springs and the stop themselves are laid out by model2d_init. */
#ifndef RQ_MODEL2D_CONNECTOR_H
#define RQ_MODEL2D_CONNECTOR_H

#include "model2d.h"

/* Adds the forces of every spring-damper and of the bump stop to f (generalised forces
 * of the nq DOF). */
void model2d_connector_forces(const struct model2d *m, const struct model2d_pose *p, double *f);
/* Lateral travel of the car body over the bogie at the stop beyond the clearance (m;
 * > 0 in contact); *sign the side, *rate (may be NULL) its rate (m/s), ra, rb the
 * rotated lever arms of the stop's ends. */
double model2d_connector_stop_travel(const struct model2d *m, const struct model2d_pose *p,
                                     double *sign, double *rate, double ra[2], double rb[2]);
/* The bump stop's force (N, >= 0; 0 when open or absent); its travel beyond the
 * clearance (as model2d_connector_stop_travel) into *travel (may be NULL). */
double model2d_connector_stop_force(const struct model2d *m, const struct model2d_pose *p,
                                    double *travel);
/* Potential energy of the springs and the bump stop (J). */
double model2d_connector_energy(const struct model2d *m, const struct model2d_pose *p);

#endif
