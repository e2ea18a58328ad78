/* model2d_contact.h — the wheel-rail contact of the 2D model: profiles, contact table,
 * the C1 cosine of the contact angle, the relative kinematics of each wheel over its
 * rail, the Hertz normal and bristle tangential forces of the two zones (tread,
 * flange) of each wheel, their events and their potential energy.
 * Owns (inside struct model2d): the wheel and rail profiles, the contact table and the
 * cosine tables, freed by model2d_contact_release. */
#ifndef RQ_MODEL2D_CONTACT_H
#define RQ_MODEL2D_CONTACT_H

#include "model2d.h"
#include "model2d_params.h"

/* Loads the profiles (job option first, then the params file), builds the contact
 * table over +-30 mm, the reference gap, Zhai's G and the bristle law. Needs
 * m->vehicle_weight_n and m->dampers. Errors name the params file and line. */
int model2d_contact_init(struct model2d *m, const struct model2d_params *p,
                         const struct kvfile *kv, const struct model2d_options *opt);
void model2d_contact_release(struct model2d *m);
/* Contact forces of wheel w (both zones, the forces at the contact points): adds to f,
 * sets the bristle rates zdot[2] from the bristles bristle[2] and the wheel's outputs o
 * (may be NULL). Returns the table lookup's clamp bits (contact.h; 0 inside it). */
int model2d_contact_force(const struct model2d *m, int w, const struct model2d_pose *pose,
                          const double *bristle, double *f, double *zdot,
                          struct model2d_wheel *o);
/* Penetration of every zone, g[2 w + zone] (m; > 0 in contact). */
void model2d_contact_events(const struct model2d *m, const struct model2d_pose *p,
                            double g[MODEL2D_CONTACTS]);
/* Hertz potential of the loaded zones and elastic energy of the bristles (J). */
double model2d_contact_energy(const struct model2d *m, const struct model2d_pose *p,
                              const double *z);

#endif
