/* model2d_connector.c — spring-dampers and the bump stop of the 2D model
 * (model2d_connector.h).
 *   springs     the deformation d = R(phi_b)^T (p_a - p_b) is the motion of end a
 *               relative to end b from the reference (the loaded, static configuration,
 *               where the two ends coincide), measured in the frame of body b, the
 *               spring's seat (the ground's for b = -1); the force on end a in that
 *               frame is F0 - (K d + C dd/dt), F0 the static preload carried as a force
 *               (a spring of free length -F0/K). Potential K d^2 / 2 - F0 d per
 *               direction. Exact rotation of the lever arms (model2d_body.c), so the
 *               preload gives the gravitational roll stiffness of raised centres of
 *               mass (m g h); and since d is unchanged by a rigid rotation of both
 *               bodies the law is frame-indifferent: the connector exerts no net torque
 *               (the preload's couple F0 x (p_a - p_b) of a sheared spring goes into
 *               the seat), so the rails carry the whole vehicle's overturning moment,
 *               the lean of the car body's weight included.
 *               Generalised forces Q = (dd/dq)^T f: f rotated to track axes at p_a and
 *               p_b, and on the seat's roll (dd/dphi_b) . f = g_y du_z - g_z du_y;
 *   bump stop   lateral, car body to bogie, a rubber stop: F = max(0, k e + k3 e^3 +
 *               c de/dt) for e = |du_y| - clearance > 0 (Kelvin-Voigt, pushing only);
 *               potential of its elastic part k e^2 / 2 + k3 e^4 / 4; absent with
 *               bump_stop = none. */
#include "model2d_connector.h"
#include "model2d_body.h"

#include <math.h>

/* Deformation of spring s in its seat's frame: d and its rate dd; du = p_a - p_b in
 * track axes, ra and rb the rotated lever arms, c and s the seat's cos and sin. */
struct spring_state {
    double d[2], dd[2], du[2], ra[2], rb[2], cs, sn;
};

static void spring_state(const struct model2d_spring *s, const struct model2d_pose *p,
                         struct spring_state *st)
{
    double ua[2], uda[2], ub[2], udb[2];
    model2d_body_point_motion(p, s->a, s->ra, ua, uda, st->ra);
    model2d_body_point_motion(p, s->b, s->rb, ub, udb, st->rb);
    double w = s->b >= 0 ? p->v[3 * s->b + 2] : 0.0;
    double c = s->b >= 0 ? p->rot[s->b][0] : 1.0, sn = s->b >= 0 ? p->rot[s->b][1] : 0.0;
    double du[2] = {ua[0] - ub[0], ua[1] - ub[1]}, dv[2] = {uda[0] - udb[0], uda[1] - udb[1]};
    st->cs = c;
    st->sn = sn;
    st->du[0] = du[0];
    st->du[1] = du[1];
    /* d = R^T du; dd = R^T dv + w dR^T/dphi du, dR^T/dphi = R^T J, J du = (du_z, -du_y) */
    st->d[0] = c * du[0] + sn * du[1];
    st->d[1] = -sn * du[0] + c * du[1];
    st->dd[0] = c * dv[0] + sn * dv[1] + w * (-sn * du[0] + c * du[1]);
    st->dd[1] = -sn * dv[0] + c * dv[1] + w * (-c * du[0] - sn * du[1]);
}

static void springs_force(const struct model2d *m, const struct model2d_pose *p, double *f)
{
    for (int i = 0; i < m->n_springs; i++) {
        const struct model2d_spring *s = &m->springs[i];
        struct spring_state st;
        spring_state(s, p, &st);
        double fl[2];
        for (int k = 0; k < 2; k++)
            fl[k] = s->f0[k] - (s->k[k] * st.d[k] + s->c[k] * st.dd[k]);
        double gy = st.cs * fl[0] - st.sn * fl[1], gz = st.sn * fl[0] + st.cs * fl[1];
        model2d_body_add_force(f, s->a, st.ra, gy, gz);
        model2d_body_add_force(f, s->b, st.rb, -gy, -gz);
        if (s->b >= 0)
            f[3 * s->b + 2] += gy * st.du[1] - gz * st.du[0];
    }
}

double model2d_connector_stop_travel(const struct model2d *m, const struct model2d_pose *p,
                                     double *sign, double *rate, double ra[2], double rb[2])
{
    double ua[2], uda[2], ub[2], udb[2];
    model2d_body_point_motion(p, MODEL2D_CAR, m->stop_ra, ua, uda, ra);
    model2d_body_point_motion(p, MODEL2D_BOGIE, m->stop_rb, ub, udb, rb);
    double d = ua[0] - ub[0];
    *sign = d >= 0 ? 1.0 : -1.0;
    if (rate)
        *rate = *sign * (uda[0] - udb[0]);
    return fabs(d) - m->stop_clearance_m;
}

/* The stop's push F >= 0 at travel e > 0 and travel rate de/dt (Kelvin-Voigt rubber:
 * elastic k e + k3 e^3 and viscous c de/dt, never pulling: while the stop springs back
 * faster than the rubber recovers, it leaves the car body). */
static double stop_push(const struct model2d *m, double e, double rate)
{
    if (!m->stop_present || !(e > 0))
        return 0.0;
    return fmax(0.0, m->stop_k_n_per_m * e + m->stop_k3_n_per_m3 * e * e * e +
                         m->stop_c_ns_per_m * rate);
}

double model2d_connector_stop_force(const struct model2d *m, const struct model2d_pose *p,
                                    double *travel)
{
    double sign, rate, ra[2], rb[2];
    double e = model2d_connector_stop_travel(m, p, &sign, &rate, ra, rb);
    if (travel)
        *travel = e;
    return stop_push(m, e, rate);
}

static void stop_force(const struct model2d *m, const struct model2d_pose *p, double *f)
{
    double sign, rate, ra[2], rb[2];
    double e = model2d_connector_stop_travel(m, p, &sign, &rate, ra, rb);
    double push = stop_push(m, e, rate);
    if (push == 0.0)
        return;
    double fy = -sign * push;
    model2d_body_add_force(f, MODEL2D_CAR, ra, fy, 0);
    model2d_body_add_force(f, MODEL2D_BOGIE, rb, -fy, 0);
}

void model2d_connector_forces(const struct model2d *m, const struct model2d_pose *p, double *f)
{
    springs_force(m, p, f);
    stop_force(m, p, f);
}

double model2d_connector_energy(const struct model2d *m, const struct model2d_pose *p)
{
    double e = 0;
    for (int i = 0; i < m->n_springs; i++) {
        const struct model2d_spring *s = &m->springs[i];
        struct spring_state st;
        spring_state(s, p, &st);
        for (int c = 0; c < 2; c++)
            e += (0.5 * s->k[c] * st.d[c] - s->f0[c]) * st.d[c];
    }
    double sign, ra[2], rb[2], x = model2d_connector_stop_travel(m, p, &sign, NULL, ra, rb);
    if (m->stop_present && x > 0)
        e += 0.5 * m->stop_k_n_per_m * x * x + 0.25 * m->stop_k3_n_per_m3 * x * x * x * x;
    return e;
}
