/* model2d_energy.c — total mechanical energy of the 2D model (model2d.h): kinetic
 * energy, the potential of gravity, of the connectors (model2d_connector.c) and of the
 * contact (model2d_contact.c). Every conservative force of model2d_forces is minus the
 * gradient of this potential, so with dampers and friction off and no base motion the
 * energy is conserved (test_model2d V3). */
#include "model2d.h"
#include "model2d_connector.h"
#include "model2d_contact.h"

double model2d_energy(const struct model2d *m, const double *y)
{
    struct model2d_pose p;
    model2d_pose_init(&p, m, y, y + m->nq);
    return model2d_energy_kinetic_gravity(m, y) + model2d_connector_energy(m, &p) +
           model2d_contact_energy(m, &p, y + 2 * m->nq);
}

double model2d_energy_kinetic_gravity(const struct model2d *m, const double *y)
{
    const double *q = y, *v = y + m->nq;
    double e = 0;
    for (int i = 0; i < m->nq; i++)
        e += 0.5 * m->mass[i] * v[i] * v[i] + m->weight[i] * q[i];
    return e;
}
