/* model3d_contact.c — the wheel-rail contact of one wheel of the 3D model: geometry
 * from the contact table (contact.h) at the relative lateral displacement, Hertz normal
 * force; tangential forces from the elasto-plastic bristle law of contact.h at low speed
 * and Kalker's linear creep with Shen-Hedrick-Elkins saturation at speed, blended across
 * a speed band (model3d.h); forces on the wheelset and the rail section under it. No
 * I/O; the bristles are states of the model, their rates returned. */
#include "model3d.h"

#include <math.h>

/* Shen, Hedrick & Elkins (1983): the linear creep force of magnitude F is reduced to
 * mu N (beta - beta^2 / 3 + beta^3 / 27), beta = F / (mu N), saturating at mu N for
 * beta >= 3; returns the factor on the linear forces. */
static double she_factor(double f_lin, double mu_n)
{
    if (!(f_lin > 0) || !(mu_n > 0))
        return 1.0;
    double beta = f_lin / mu_n;
    if (beta >= 3.0)
        return mu_n / f_lin;
    return (beta - beta * beta / 3.0 + beta * beta * beta / 27.0) / beta;
}

/* Smoothstep fade-in of the irregularity over x in [0, len]: 0 before, 1 after, C1. */
static double ramp(double x, double len)
{
    if (!(len > 0))
        return 1.0;
    if (x <= 0)
        return 0.0;
    if (x >= len)
        return 1.0;
    double u = x / len;
    return u * u * (3 - 2 * u);
}

/* Weight of the creep law in the tangential force at the running speed: 0 below
 * creep_blend_low_m_s (the bristle law alone), 1 above creep_blend_high_m_s (creep
 * alone), a smoothstep between (C1 in V, so the force is continuous across the band). */
double model3d_creep_weight(const struct model3d *m)
{
    double lo = m->creep_blend_low_m_s, hi = m->creep_blend_high_m_s, V = m->speed_m_s;
    if (V <= lo)
        return 0.0;
    if (V >= hi)
        return 1.0;
    double u = (V - lo) / (hi - lo);
    return u * u * (3 - 2 * u);
}

/* Kalker's linear creep forces on the wheel (f11, f22, f23 scaled from the reference
 * load: ab ~ N^{2/3}) at creepages xi (longitudinal, lateral, spin), saturated by
 * Shen-Hedrick-Elkins at mu N. */
static void creep_force(const struct model3d *m, double n, const double xi[3], double out[2])
{
    double s = pow(n / m->n_ref_n, 1.0 / 3.0);
    double fx = -m->f11_ref_n * s * s * xi[0];
    double ft = -m->f22_ref_n * s * s * xi[1] - m->f23_ref_n_m * s * s * s * xi[2];
    double k = she_factor(hypot(fx, ft), m->mu * n);
    out[0] = fx * k;
    out[1] = ft * k;
}

/* The bristle law (contact.h, Dupont et al.) in the longitudinal and lateral directions
 * of the contact plane, each bristle its own 1D law at mu N; their resultant is then
 * capped at mu N (the two laws alone would allow sqrt(2) mu N under combined slip).
 * slip: wheel relative to rail (m/s); forces on the wheel; *sliding when a bristle no
 * longer follows its slip. */
static void bristle_force(const struct model3d *m, double n, const double slip[2],
                          const double *z, double out[2], double *zdot, int *sliding)
{
    for (int d = 0; d < 2; d++) {
        out[d] = -contact_friction_force(&m->friction_law, n, slip[d], z[d], &zdot[d]);
        *sliding |= fabs(zdot[d] - slip[d]) > 1e-12 + 1e-6 * fabs(slip[d]);
    }
    double mag = hypot(out[0], out[1]), limit = m->mu * n;
    if (mag > limit) {
        out[0] *= limit / mag;
        out[1] *= limit / mag;
    }
}

/* An open zone carries no tangential force; its bristles relax to zero with this time
 * constant (as model2d_contact.c), so the zone closes again unstrained. */
#define BRISTLE_OPEN_RELAX_S 1e-3

/* Wheel 2 j + side of wheelset j, as model2d_contact.c: the wheel over its rail in the
 * pair frame of contact.h carried by the rolled rail (s toward the field side: +y for
 * the left wheel, sigma = +1, -y for the right; z up; both turned by the rail's roll
 * phi_r). With D = P_w - P_r the wheel's tape-circle point (0, sigma b0, -r0 from the
 * wheelset's centre, rotated with it) from the rail profile origin (the head top of the
 * rail section, moved by the irregularity), track axes y, z, and D' = R(-phi_r) D:
 * ds = sigma D'_y - offset, dz = D'_z, dphi = sigma (phi_w - phi_r). */
struct wheel_kin {
    int body, rail;
    double sigma, ds, dz, dphi, c, s, dp[2], d[2], dsdt, dzdt, dphidt;
    struct model3d_point pw, pr;
};

/* fr: every body's frame (model3d_frames), or NULL: the two bodies' own */
static void wheel_kinematics(const struct model3d *m, const struct model3d_frame *fr, double t,
                             int wheel, const double *q, const double *v, struct wheel_kin *k)
{
    k->body = MODEL3D_WHEELSET_0 + wheel / 2;
    k->rail = MODEL3D_RAIL_BODY(wheel);
    k->sigma = wheel % 2 == 0 ? 1.0 : -1.0;
    double sigma = k->sigma, off = m->table.offset_m;
    double r[3] = {0, sigma * m->contact_semi_spacing_m, -m->wheel_radius_m};
    double rh[3] = {0, 0, m->rail_head_m};
    if (fr) {
        model3d_point_motion_in(fr, q, v, k->body, r, &k->pw);
        model3d_point_motion_in(fr, q, v, k->rail, rh, &k->pr);
    } else {
        model3d_point_motion(q, v, k->body, r, &k->pw);
        model3d_point_motion(q, v, k->rail, rh, &k->pr);
    }
    double x = m->x0_m + m->speed_m_s * t + m->x_body_m[k->body], y_irr = 0, z_irr = 0;
    double fade = ramp(x, m->irr_ramp_m);
    if (m->irr && fade > 0) {
        y_irr = fade * (irregularity_at(m->irr, IRREGULARITY_ALIGNMENT, x) +
                        0.5 * sigma * irregularity_at(m->irr, IRREGULARITY_GAUGE, x));
        z_irr = fade * (irregularity_at(m->irr, IRREGULARITY_VERTICAL, x) +
                        0.5 * sigma * irregularity_at(m->irr, IRREGULARITY_CROSS_LEVEL, x));
    }
    double phr = q[MODEL3D_RAIL_DOF(wheel, 2)], wr = v[MODEL3D_RAIL_DOF(wheel, 2)];
    k->c = cos(phr);
    k->s = sin(phr);
    k->d[0] = sigma * off + k->pw.u[1] - (k->pr.u[1] + y_irr);
    k->d[1] = k->pw.u[2] - (k->pr.u[2] + z_irr);
    k->dp[0] = k->c * k->d[0] + k->s * k->d[1];
    k->dp[1] = -k->s * k->d[0] + k->c * k->d[1];
    k->ds = sigma * k->dp[0] - off;
    k->dz = k->dp[1];
    k->dphi = sigma * (q[MODEL3D_DOF_PER_BODY * k->body + MODEL3D_ROLL] - phr);
    /* rates: dD'/dt = R(-phi_r) dD/dt + phi_r' (D'_z, -D'_y) (the irregularity's rate
     * at speed is left out of the damping term only) */
    double vd[2] = {k->pw.ud[1] - k->pr.ud[1], k->pw.ud[2] - k->pr.ud[2]};
    k->dsdt = sigma * (k->c * vd[0] + k->s * vd[1] + wr * k->dp[1]);
    k->dzdt = -k->s * vd[0] + k->c * vd[1] - wr * k->dp[0];
    k->dphidt = sigma * (v[MODEL3D_DOF_PER_BODY * k->body + MODEL3D_ROLL] - wr);
}

/* A pair-frame vector (s, z) in track axes (y, z): mirrored by sigma, turned by the
 * rail's roll. */
static void to_track(const struct wheel_kin *k, double s, double z, double out[2])
{
    double y = k->sigma * s;
    out[0] = k->c * y - k->s * z;
    out[1] = k->s * y + k->c * z;
}

static int point_exists(const struct contact_point *c)
{
    return c->gap0_m < 0.5 * CONTACT_NO_POINT_GAP_M;
}


void model3d_contact_events(const struct model3d *m, double t, int wheel, const double *q,
                            const double *v, double g[MODEL3D_ZONES])
{
    struct wheel_kin k;
    struct contact_geometry geo;
    double gap, dd[3];
    wheel_kinematics(m, NULL, t, wheel, q, v, &k);
    contact_table_lookup_memo(&m->table, &m->memo[wheel], k.ds, k.dphi, m->gap_ref_m, k.dz, &geo);
    g[0] = point_exists(&geo.tread) ? contact_point_delta(&geo.tread, m->gap_ref_m, k.dz, &gap, dd)
                                    : -1.0;
    g[1] = point_exists(&geo.flange) ? contact_point_delta(&geo.flange, m->gap_ref_m, k.dz, &gap, dd)
                                     : -1.0;
}

/* A point's shares of its normal load carried by the tread's bristles (0) and the
 * flange's (1): contact_zone_share. */
static void zone_shares(const struct model3d *m, const struct contact_point *c, double share[MODEL3D_ZONES])
{
    share[1] = contact_zone_share(c->angle_rad, m->table.flange_zone_rad);
    share[0] = 1.0 - share[1];
}

/* One point's load and tangential kinematics (model3d_contact_force). */
struct point_tangent {
    double n, slip[2], tg[2], fc[2], share[MODEL3D_ZONES];
    struct model3d_point cw, cr;
};

/* The tangential kinematics of point c, normal load n, of the wheel (k): the contact
 * point from the wheel's tape circle lw and from the rail origin D + lw, the tangent
 * along the point's angle in the rolled rail's frame, the slip of wheel over rail there,
 * and Kalker's creep force at speed. */
static void point_tangent(const struct model3d *m, const struct wheel_kin *k, const double *q, const double *v,
                          const struct contact_point *c, double n, double s_creep, struct point_tangent *pt)
{
    double sigma = k->sigma, b0 = m->contact_semi_spacing_m, V = m->speed_m_s, lw[2];
    const double *w = v + MODEL3D_DOF_PER_BODY * k->body;
    pt->n = n;
    to_track(k, c->x_m - m->table.offset_m - k->ds, c->z_m + c->gap0_m, lw);
    double ca = cos(c->angle_rad), sa = sin(c->angle_rad);
    to_track(k, ca, sa, pt->tg);
    double rwc[3] = {k->pw.rr[0], k->pw.rr[1] + lw[0], k->pw.rr[2] + lw[1]};
    double rrc[3] = {k->pr.rr[0], k->pr.rr[1] + k->d[0] + lw[0], k->pr.rr[2] + k->d[1] + lw[1]};
    model3d_point_velocity(q, v, k->body, rwc, &pt->cw);
    model3d_point_velocity(q, v, k->rail, rrc, &pt->cr);
    double rr = c->radius_m > 0 ? c->radius_m : m->radius_ref_m;
    double omega = V / m->radius_ref_m + w[MODEL3D_PITCH];
    double vy = pt->cw.ud[1] - pt->cr.ud[1] - V * q[MODEL3D_DOF_PER_BODY * k->body + MODEL3D_YAW];
    double vz = pt->cw.ud[2] - pt->cr.ud[2];
    pt->slip[0] = V - omega * rr - sigma * b0 * w[MODEL3D_YAW];
    pt->slip[1] = pt->tg[0] * vy + pt->tg[1] * vz;
    pt->fc[0] = pt->fc[1] = 0.0;
    if (s_creep > 0) {
        double xi[3] = {pt->slip[0] / V, pt->slip[1] / V, (sigma * w[MODEL3D_YAW] * ca - omega * sa) / V};
        creep_force(m, n, xi, pt->fc);
    }
    zone_shares(m, c, pt->share);
}

/* The bristles' forces (below the creep band's top): bristle set b at its points'
 * load N_b = sum n_i share_ib and their load-weighted slip; fb[i] point i's part, in
 * proportion to its load on each set (bit for bit a label's own point's where the
 * shares are 0 or 1). An unloaded set relaxes. */
static void bristle_forces(const struct model3d *m, const struct point_tangent *pt, const int *on, const double *z,
                           double fb[MODEL3D_ZONES][2], double *zdot, int *sliding)
{
    double out[MODEL3D_ZONES][2] = {{0, 0}, {0, 0}}, load[MODEL3D_ZONES] = {0, 0};
    for (int b = 0; b < MODEL3D_ZONES; b++) {
        double slip[2] = {0, 0}, rate[2];
        for (int i = 0; i < MODEL3D_ZONES; i++)
            if (on[i])
                load[b] += pt[i].n * pt[i].share[b];
        for (int i = 0; i < MODEL3D_ZONES; i++)
            if (on[i] && load[b] > 0)
                for (int d = 0; d < 2; d++)
                    slip[d] += pt[i].n * pt[i].share[b] / load[b] * pt[i].slip[d];
        if (load[b] > 0) {
            bristle_force(m, load[b], slip, z + 2 * b, out[b], rate, sliding);
        } else {
            rate[0] = -z[2 * b] / BRISTLE_OPEN_RELAX_S;
            rate[1] = -z[2 * b + 1] / BRISTLE_OPEN_RELAX_S;
        }
        if (zdot) {
            zdot[2 * b] = rate[0];
            zdot[2 * b + 1] = rate[1];
        }
    }
    for (int i = 0; i < MODEL3D_ZONES; i++)
        for (int d = 0; d < 2; d++) {
            fb[i][d] = 0.0;
            for (int b = 0; b < MODEL3D_ZONES; b++)
                if (on[i] && load[b] > 0 && pt[i].share[b] > 0)
                    fb[i][d] += out[b][d] * (pt[i].n * pt[i].share[b] / load[b]);
        }
}

/* Contact forces of the wheel, per point (tread and flange labels of the table): the
 * normal force as the generalised forces -N grad(delta) of the Hertz potential through
 * the exact kinematics above (as model2d_contact.c: (F_s, F_z) at the tape-circle point
 * and the rail origin, M = -N d delta/d dphi turning the wheelset by +sigma M and the
 * rail by -sigma M, and the rail frame's turn adding sigma F_s D'_z - F_z D'_y to the
 * rail's roll: to first order N (sin a, cos a) at the contact point), times Hunt &
 * Crossley's 1 + alpha d(delta)/dt; the tangential forces (the bristles of the two sets,
 * shared by the points' loads, and creep at speed; longitudinal and along the point's
 * tangent) at the contact point on each body. */
int model3d_contact_force(const struct model3d *m, const struct model3d_frame *fr, double t,
                          int wheel, const double *q, const double *v, const double *z, double *f,
                          double *zdot, struct model3d_wheel *o)
{
    struct wheel_kin k;
    wheel_kinematics(m, fr, t, wheel, q, v, &k);
    int body = k.body, rail = k.rail;
    double sigma = k.sigma;
    struct contact_geometry g;
    int clamped = contact_table_lookup_memo(&m->table, &m->memo[wheel], k.ds, k.dphi, m->gap_ref_m, k.dz, &g) != 0;
    double min_gap = INFINITY, cx = 0, ct = 0, fs = 0, fzn = 0, mr = 0;
    double tw[3] = {0, 0, 0};
    double s_creep = model3d_creep_weight(m);
    int open = 0, sliding = 0, on[MODEL3D_ZONES] = {0, 0};
    struct point_tangent pt[MODEL3D_ZONES];
    for (int zone = 0; zone < MODEL3D_ZONES; zone++) {
        const struct contact_point *c = zone == 0 ? &g.tread : &g.flange;
        double gap = CONTACT_NO_POINT_GAP_M, dd[3] = {0, 0, 0}, delta = -1.0, n = 0;
        if (point_exists(c)) {
            delta = contact_point_delta(c, m->gap_ref_m, k.dz, &gap, dd);
            double rate_n = dd[0] * k.dsdt + dd[1] * k.dzdt + dd[2] * k.dphidt;
            n = contact_hertz_force(delta, m->hertz_G, NULL) *
                fmax(0.0, 1.0 + m->contact_damping_s_per_m * rate_n);
        }
        fs -= n * dd[0];
        fzn -= n * dd[1];
        mr -= n * dd[2];
        on[zone] = m->creep && n > 0;
        if (on[zone])
            point_tangent(m, &k, q, v, c, n, s_creep, &pt[zone]);
        open += !(delta > 0);
        if (gap < min_gap)
            min_gap = gap;
        if (o) {
            o->normal_n[zone] = n;
            o->angle_rad[zone] = c->angle_rad;
            o->delta_m[zone] = delta;
        }
    }
    double fb[MODEL3D_ZONES][2] = {{0, 0}, {0, 0}};
    if (m->creep && s_creep < 1)
        bristle_forces(m, pt, on, z, fb, zdot, &sliding);
    else if (zdot)   /* creep alone: a loaded label's bristles rest, an open one's relax */
        for (int i = 0; i < 2 * MODEL3D_ZONES; i++)
            zdot[i] = !m->creep || on[i / 2] ? 0.0 : -z[i] / BRISTLE_OPEN_RELAX_S;
    for (int zone = 0; zone < MODEL3D_ZONES; zone++) {
        if (!on[zone])
            continue;
        const struct point_tangent *p = &pt[zone];
        double ft2[2];
        for (int d = 0; d < 2; d++)
            ft2[d] = (1 - s_creep) * fb[zone][d] + s_creep * p->fc[d];
        double Fw[3] = {ft2[0], ft2[1] * p->tg[0], ft2[1] * p->tg[1]};
        double Fr[3] = {-Fw[0], -Fw[1], -Fw[2]};
        model3d_add_force(f, body, p->cw.rr, Fw);
        model3d_add_force(f, rail, p->cr.rr, Fr);
        for (int i = 0; i < 3; i++)
            tw[i] += Fw[i];
        cx += ft2[0];
        ct += ft2[1];
    }
    double fd[2];
    to_track(&k, fs, fzn, fd);
    double F[3] = {0, fd[0], fd[1]}, G[3] = {0, -fd[0], -fd[1]};
    model3d_add_force(f, body, k.pw.rr, F);
    model3d_add_force(f, rail, k.pr.rr, G);   /* zeroed on the rigid track */
    f[MODEL3D_DOF_PER_BODY * body + MODEL3D_ROLL] += sigma * mr;
    f[MODEL3D_RAIL_DOF(wheel, 2)] += -sigma * mr + sigma * fs * k.dp[1] - fzn * k.dp[0];
    if (o) {
        o->ds_m = k.ds;
        o->dz_m = k.dz;
        o->dphi_rad = k.dphi;
        o->vs_m_s = k.dsdt;
        o->q_n = -sigma * (fd[0] + tw[1]);
        o->p_n = fd[1] + tw[2];
        o->creep_x_n = cx;
        o->creep_t_n = ct;
        o->lifted = open == MODEL3D_ZONES;
        o->lift_m = o->lifted ? min_gap : 0.0;
        o->flange = o->delta_m[1] > 0;
        o->sliding = sliding;
        o->clamped = clamped;
        o->roll_beyond = contact_table_roll_beyond(&m->table, k.dphi);
        o->derailed = derailment_reached(&m->derail, k.ds, k.dz);
    }
    return clamped;
}
