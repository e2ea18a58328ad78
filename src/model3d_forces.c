/* model3d_forces.c — the 3D model's generalised forces: gravity, base excitation
 * (lateral and vertical), suspension connectors with their preloads, the lateral bump
 * stops, the lumped rails' supports, the wheel-rail contacts (model3d_contact.c) and the
 * wheelsets' gyroscopic moments; model3d_eval divides by the diagonal mass. No I/O, no
 * state. */
#include "model3d.h"
#include "job.h"

#include <math.h>

/* Zero-length Cartesian connectors in the frame of their seat b (model3d.h, as
 * model2d_connector.c): du = p_a - p_b (the ends coincide in the reference), d = R_b^T
 * du, dd/dt = R_b^T (du' - w_b x du); the force on end a in the seat's frame is f0 - K d
 * - C dd/dt, f0 the static preload. In track axes F = R_b (that), on a at its point and
 * -F on b at its point, and on b the moment F x du that the deformation's dependence on
 * the seat's rotation gives (dd/dtheta_b): the connector's net torque is zero. */
static void springs_force(const struct model3d *m, const struct model3d_frame *fr, const double *q,
                          const double *v, double *f)
{
    for (int i = 0; i < m->n_springs; i++) {
        const struct model3d_spring *s = &m->springs[i];
        struct model3d_point a, b;
        double du[3], dv[3], w[3], d[3], dd[3], fl[3], F[3], G[3], M[3];
        model3d_point_motion_in(fr, q, v, s->a, s->ra, &a);
        model3d_point_motion_in(fr, q, v, s->b, s->rb, &b);
        model3d_angular_velocity(v, s->b, w);
        for (int c = 0; c < 3; c++)
            du[c] = a.u[c] - b.u[c];
        double wxd[3] = {w[1] * du[2] - w[2] * du[1], w[2] * du[0] - w[0] * du[2],
                         w[0] * du[1] - w[1] * du[0]};
        for (int c = 0; c < 3; c++)
            dv[c] = a.ud[c] - b.ud[c] - wxd[c];
        model3d_rotate_in(fr, s->b, du, d, 1);
        model3d_rotate_in(fr, s->b, dv, dd, 1);
        for (int c = 0; c < 3; c++)
            fl[c] = s->f0[c] - (s->k[c] * d[c] + s->c[c] * dd[c]);
        model3d_rotate_in(fr, s->b, fl, F, 0);
        for (int c = 0; c < 3; c++)
            G[c] = -F[c];
        M[0] = F[1] * du[2] - F[2] * du[1];
        M[1] = F[2] * du[0] - F[0] * du[2];
        M[2] = F[0] * du[1] - F[1] * du[0];
        model3d_add_force(f, s->a, a.rr, F);
        model3d_add_force(f, s->b, b.rr, G);
        model3d_add_moment(f, s->b, M);
    }
}

/* Secondary lateral bump stop of bogie i: car body against the bogie frame at the
 * bogie centre, the stop's height; returns the travel beyond the clearance. */
static double stop_travel(const struct model3d *m, const struct model3d_frame *fr, int i, const double *q,
                          const double *v, struct model3d_point *pa, struct model3d_point *pb, double *d)
{
    int b = MODEL3D_BOGIE_FRONT + i;
    double ra[3] = {m->x_body_m[b], 0, m->stop_height_m - m->z_cg_m[MODEL3D_CAR]};
    double rb[3] = {0, 0, m->stop_height_m - m->z_cg_m[b]};
    if (fr) {
        model3d_point_motion_in(fr, q, v, MODEL3D_CAR, ra, pa);
        model3d_point_motion_in(fr, q, v, b, rb, pb);
    } else {
        model3d_point_motion(q, v, MODEL3D_CAR, ra, pa);
        model3d_point_motion(q, v, b, rb, pb);
    }
    *d = pa->u[1] - pb->u[1];
    return fabs(*d) - m->stop_clearance_m;
}

/* The stop's push at travel e > 0 and travel rate de/dt (Kelvin-Voigt rubber: elastic
 * k e + k3 e^3 and viscous c de/dt, never pulling: while the stop springs back faster
 * than the rubber recovers, it leaves the car body). */
static double stop_push(const struct model3d *m, const struct model3d_frame *fr, int i, const double *q,
                        const double *v, struct model3d_point *pa, struct model3d_point *pb, double *sign)
{
    double d, e = stop_travel(m, fr, i, q, v, pa, pb, &d);
    if (!m->stop_present || !(e > 0))
        return 0.0;
    *sign = d > 0 ? 1.0 : -1.0;
    double rate = *sign * (pa->ud[1] - pb->ud[1]);
    return fmax(0.0, m->stop_k_n_per_m * e + m->stop_k3_n_per_m3 * e * e * e + m->stop_c_ns_per_m * rate);
}

double model3d_stop_force(const struct model3d *m, int i, const double *y)
{
    struct model3d_point pa, pb;
    double sign;
    return stop_push(m, NULL, i, y, y + MODEL3D_NQ, &pa, &pb, &sign);
}

static void stops_force(const struct model3d *m, const struct model3d_frame *fr, const double *q,
                        const double *v, double *f)
{
    for (int i = 0; i < 2; i++) {
        struct model3d_point pa, pb;
        double sign = 0, push = stop_push(m, fr, i, q, v, &pa, &pb, &sign);
        if (push == 0.0)
            continue;
        double F[3] = {0, -sign * push, 0}, G[3] = {0, sign * push, 0};
        model3d_add_force(f, MODEL3D_CAR, pa.rr, F);
        model3d_add_force(f, MODEL3D_BOGIE_FRONT + i, pb.rr, G);
    }
}

/* The base excitation relative to the moving ground, -M iota a: ag on every lateral and
 * az on every vertical DOF of the vehicle's bodies and of the lumped rail sections (on
 * the rigid track they move with the base, on the FE track the FE rails take it,
 * track_fe_forces). */
static void base_force(const struct model3d *m, double ag, double az, double *f)
{
    for (int b = 0; b < MODEL3D_BODIES; b++) {
        int i = MODEL3D_DOF_PER_BODY * b;
        f[i + MODEL3D_Y] -= m->mass[i + MODEL3D_Y] * ag;
        f[i + MODEL3D_Z] -= m->mass[i + MODEL3D_Z] * az;
    }
    for (int w = 0; w < MODEL3D_WHEELS && m->track == MODEL3D_TRACK_LUMPED; w++) {
        f[MODEL3D_RAIL_DOF(w, 0)] -= m->mass[MODEL3D_RAIL_DOF(w, 0)] * ag;
        f[MODEL3D_RAIL_DOF(w, 1)] -= m->mass[MODEL3D_RAIL_DOF(w, 1)] * az;
    }
}

int model3d_forces(const struct model3d *m, double t, const double *y, double ag, double az,
                   double *f, double *zdot, struct model3d_wheel wheels[MODEL3D_WHEELS])
{
    const double *q = y, *v = y + MODEL3D_NQ, *z = y + 2 * MODEL3D_NQ;
    int clamped = 0;
    for (int i = 0; i < MODEL3D_NQ; i++)
        f[i] = -m->weight[i];
    base_force(m, ag, az, f);
    struct model3d_frame fr[MODEL3D_ALL_BODIES];
    model3d_frames(q, fr);
    springs_force(m, fr, q, v, f);  /* the fasteners too, on the lumped track */
    stops_force(m, fr, q, v, f);
    for (int w = 0; w < MODEL3D_WHEELS; w++)
        clamped |= model3d_contact_force(m, fr, t, w, q, v, z + 4 * w, f, zdot ? zdot + 4 * w : NULL,
                                         wheels ? &wheels[w] : NULL);
    /* rigid track: the rail DOF stay at zero; FE track: they carry the contact's force
     * alone, which model3d_fe.c passes to the FE rails */
    if (m->track == MODEL3D_TRACK_RIGID)
        for (int i = MODEL3D_VEHICLE_DOF; i < MODEL3D_NQ; i++)
            f[i] = 0.0;
    /* gyroscopic moments of the spinning wheelsets (angular momentum I_y Omega along the
     * axle, Omega = V / r): dH/dt = M gives I_x phi'' = M_x + I_y Omega psi' and
     * I_z psi'' = M_z - I_y Omega phi' */
    double omega = m->speed_m_s / m->radius_ref_m;
    for (int j = 0; j < MODEL3D_WHEELSETS; j++) {
        int b = MODEL3D_DOF_PER_BODY * (MODEL3D_WHEELSET_0 + j);
        double h = m->mass[b + MODEL3D_PITCH] * omega;
        f[b + MODEL3D_ROLL] += h * v[b + MODEL3D_YAW];
        f[b + MODEL3D_YAW] -= h * v[b + MODEL3D_ROLL];
    }
    return clamped;
}

void model3d_events(const struct model3d *m, double t, const double *y, double g[MODEL3D_EVENTS])
{
    const double *q = y, *v = y + MODEL3D_NQ;
    for (int w = 0; w < MODEL3D_WHEELS; w++)
        model3d_contact_events(m, t, w, q, v, g + MODEL3D_ZONES * w);
    for (int i = 0; i < 2; i++) {
        struct model3d_point pa, pb;
        double d;
        g[MODEL3D_WHEELS * MODEL3D_ZONES + i] = m->stop_present ? stop_travel(m, NULL, i, q, v, &pa, &pb, &d) : -1.0;
    }
}

int model3d_eval(const struct model3d *m, double t, const double *y, double *ydot,
                 struct model3d_wheel wheels[MODEL3D_WHEELS])
{
    double f[MODEL3D_NQ];
    double ag = m->ground ? record_accel_at(m->ground, t) : 0.0;
    double az = record_accel_scaled_at(m->ground_z, m->ground_z_factor, t);
    int rc = model3d_forces(m, t, y, ag, az, f, ydot ? ydot + 2 * MODEL3D_NQ : NULL, wheels);
    if (ydot)
        for (int i = 0; i < MODEL3D_NQ; i++) {
            ydot[i] = y[MODEL3D_NQ + i];
            ydot[MODEL3D_NQ + i] = f[i] / m->mass[i];
        }
    return rc;
}
