/* model2d_contact.c — the wheel-rail contact of the 2D model (model2d_contact.h).
 *
 * Per lumped wheel (n_w real contacts in parallel), two zones (tread and flange) from
 * the contact table of the profile pair (contact.h): Hertz N = n_w (delta/G)^{3/2}
 * with the normal force taken as -N grad(delta), delta = -(gap0(ds) - gap_ref + dz)
 * cos(a), so it derives from the potential n_w (2/5) delta^{5/2} / G^{3/2}; tangential
 * T = n_w T_1 from the bristle law of contact.h along the contact tangent, with the
 * bristle's elastic energy n_w k_t z^2 / 2. */
#include "model2d_contact.h"
#include "model2d_body.h"
#include "contact_roll.h"
#include "error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A relative profile path is tried as given (the project root), then beside the
 * params file's directory (models/../). */
/* Relative position of wheel w over its rail, in the pair frame of contact.h carried
 * by the rail (s toward the field side: +y on the left, -y on the right; z up; both
 * turned by the rail's roll phi_r). With D = P_w - P_r the tape-circle point of the
 * wheel from the rail profile origin (track axes; D = (sigma offset, 0) at q = 0) and
 * D' = R(-phi_r) D its components in the rail's axes:
 *   ds = sigma D'_y - offset,  dz = D'_z,  dphi = sigma (phi_w - phi_r),
 * exactly, so the table's gap (computed in the rail's frame) is the gap of the rolled
 * rail, and the forces below are the exact derivatives of the contact potential. */
struct pair_kin {
    double ds, dz, dphi;
    double rw[2], rr[2];        /* rotated levers of the tape-circle point, rail origin */
    double vw[2], vr[2];        /* their velocities; body roll rates in ww, wr */
    double ww, wr;
    double c, s;                /* cos, sin of the rail's roll */
    double dp[2];               /* D' */
    double sigma;
};

static void pair_kinematics(const struct model2d *m, int w, const struct model2d_pose *p,
                            struct pair_kin *k)
{
    const double *q = p->q, *v = p->v;
    int rail = MODEL2D_RAIL_L + w;
    double uw[2], ur[2];
    k->sigma = w == MODEL2D_LEFT ? 1.0 : -1.0;
    model2d_body_point_motion(p, MODEL2D_WHEELSET, m->wheel_r[w], uw, k->vw, k->rw);
    model2d_body_point_motion(p, rail, m->rail_r, ur, k->vr, k->rr);
    double phr = q[3 * rail + 2];
    k->c = p->rot[rail][0];
    k->s = p->rot[rail][1];
    double dy = k->sigma * m->table.offset_m + uw[0] - ur[0], dz = uw[1] - ur[1];
    k->dp[0] = k->c * dy + k->s * dz;
    k->dp[1] = -k->s * dy + k->c * dz;
    k->ds = k->sigma * k->dp[0] - m->table.offset_m;
    k->dz = k->dp[1];
    k->dphi = k->sigma * (q[3 * MODEL2D_WHEELSET + 2] - phr);
    k->ww = v[3 * MODEL2D_WHEELSET + 2];
    k->wr = v[3 * rail + 2];
}

/* A pair-frame vector (s, z) in track axes (y, z): mirrored by sigma, turned by the
 * rail's roll. */
static void to_track(const struct pair_kin *k, double s, double z, double out[2])
{
    double y = k->sigma * s;
    out[0] = k->c * y - k->s * z;
    out[1] = k->s * y + k->c * z;
}

static const struct contact_point *zone_point(const struct contact_geometry *g, int zone)
{
    return zone == MODEL2D_TREAD ? &g->tread : &g->flange;
}


/* Table range: +-30 mm of relative lateral motion about the centred position (the
 * flangeway clearance is 6.6 mm; a touching wheel meets the derailment criterion of
 * derailment.h at 22.6 mm, so a wheel beyond the table that has not is a failed run),
 * 0.1 mm steps. Relative roll: one row, the gap taken to first order in dphi (the
 * moment arms, contact.h), not the table over CONTACT_TABLE_DPHI_MAX_RAD: on S1002 /
 * 60E1 the closest point sweeps 10 mm from the crown to the gauge shoulder within
 * ~0.5 mrad, and the bicubic interpolation of gap0 over 2 mrad (even 0.25 mrad) cells
 * overshoots there (a 2 mrad roll sweep of the rail at rest gave Q/P spikes of
 * 0.15-0.76 and P 55 -> 106 kN): resolving that valley needs a finer grid or a
 * conformal-patch contact model. */
#define TABLE_HALF_RANGE_M 0.030
#define TABLE_POINTS 601

static int load_profiles(struct model2d *m, const struct model2d_params *p, const struct kvfile *kv,
                         const struct model2d_options *opt, struct contact_pair_choice *pair)
{
    static const struct contact_pair_choice none = {0};
    int rc = contact_profile_keys(kv, opt ? &opt->pair : &none, pair);
    if (rc < 0)
        return rc;
    const char *wheel = pair->wheel, *rail = pair->rail;
    if (!strcmp(wheel, "cone")) {
        struct cone_flange cf = {
            .tread_slope_inv = p->cone_inv,
            .flange_offset_m = p->cone_off,
            .flange_angle_rad = p->cone_deg * M_PI / 180.0,
            .flange_height_m = p->cone_h,
            .root_radius_m = p->cone_rr,
        };
        rc = profile_cone_flange(&m->wheel_profile, &cf);
    } else {
        rc = contact_profile_load(&m->wheel_profile, kv, "wheel_profile", wheel);
    }
    if (rc < 0)
        return rc;
    return contact_profile_load(&m->rail_profile, kv, "rail_profile", rail);
}

int model2d_contact_init(struct model2d *m, const struct model2d_params *p, const struct kvfile *kv,
                         const struct model2d_options *opt)
{
    struct contact_pair_choice pair;
    int rc = load_profiles(m, p, kv, opt, &pair);
    if (rc < 0 || (rc = contact_rail_cant_check(kv, &m->rail_profile, p->cant_inv)) < 0)
        return rc;
    struct contact_track *trk = &m->track_geometry;
    trk->gauge_m = p->gauge;
    trk->gauge_depth_m = p->gauge_depth;
    trk->back_to_back_m = p->back_to_back;
    trk->tape_to_back_m = p->tape_to_back;
    trk->cant_rad = atan(1.0 / p->cant_inv);
    trk->flange_zone_rad = p->flange_zone_deg * M_PI / 180.0;
    if ((rc = derailment_limit_init(&m->derail, &m->wheel_profile, trk)) < 0)
        return rc;
    rc = contact_table_build_track(&m->table, &m->wheel_profile, &m->rail_profile, trk, p->r0,
                                   -TABLE_HALF_RANGE_M, TABLE_HALF_RANGE_M, TABLE_POINTS, 0.0, 1);
    if (rc == RQ_OK && pair.exact_roll)
        rc = contact_table_add_roll(&m->table, &m->wheel_profile, &m->rail_profile);
    if (rc < 0)
        return rc;
    if (m->table.roll)
        m->table.roll->valley_law = pair.valley_law_kind;
    if (!(m->memo = calloc(MODEL2D_WHEELS, sizeof *m->memo)))
        return error_run("out of memory for the contact lookups' memo");
    /* tape circles at back-to-back / 2 + tape-to-back; rail origins 'offset' inward */
    m->contact_semi_spacing_m = 0.5 * p->back_to_back + p->tape_to_back;
    m->rail_semi_spacing_m = m->contact_semi_spacing_m - m->table.offset_m;
    struct contact_geometry g;
    contact_table_lookup(&m->table, 0.0, 0.0, &g);
    m->gap_ref_m = g.tread.gap0_m;
    m->hertz_G = contact_hertz_G(p->r0, pair.tread_kind);
    /* penalty stiffness: Mindlin's ratio of the Hertz stiffness at the nominal load */
    double n_bar = m->vehicle_weight_n / (2.0 * p->n_w) / cos(g.tread.angle_rad);
    double delta_bar = m->hertz_G * pow(n_bar, 2.0 / 3.0), k_n;
    contact_hertz_force(delta_bar, m->hertz_G, &k_n);
    memset(&m->friction_law, 0, sizeof m->friction_law);
    m->friction_law.mu = p->mu;
    m->friction_law.k_t_n_per_m = p->kt_ratio * k_n;
    m->friction_law.c_t_ns_per_m =
        m->dampers ? p->ct_ratio * 2.0 * sqrt(m->friction_law.k_t_n_per_m * 0.5 * p->m_w) : 0.0;
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        m->wheel_r[w][0] = w == MODEL2D_LEFT ? m->contact_semi_spacing_m : -m->contact_semi_spacing_m;
        m->wheel_r[w][1] = -p->r0;
    }
    m->rail_r[0] = 0;
    m->rail_r[1] = p->h_rail - p->h_na;
    return RQ_OK;
}


/* An open zone (N = 0) carries no tangential force; its bristle relaxes linearly to
 * zero with this time constant instead of following the slip through the law's
 * N -> 0 branch, whose sgn(z) switch would chatter about z = 0 (the slip of an open
 * zone is meaningless). The zone closes again with an unstrained bristle. */
#define BRISTLE_OPEN_RELAX_S 1e-3

/* The zone (and bristle) of a contact point: its own kind, flange from the
 * flange-zone angle up, tread below; so two points of one kind (the crown and the
 * gauge shoulder, contact.h) share one bristle, and a bristle stays with its
 * contact when the table's main and second points exchange. */
static int point_zone(const struct model2d *m, const struct contact_point *c)
{
    return c->angle_rad >= m->table.flange_zone_rad ? MODEL2D_FLANGE : MODEL2D_TREAD;
}

/* A point's shares of its normal load carried by the tread's and the flange's
 * bristles (contact_zone_share). */
static void zone_shares(const struct model2d *m, const struct contact_point *c, double share[MODEL2D_ZONES])
{
    share[MODEL2D_FLANGE] = contact_zone_share(c->angle_rad, m->table.flange_zone_rad);
    share[MODEL2D_TREAD] = 1.0 - share[MODEL2D_FLANGE];
}

static int point_exists(const struct contact_point *c)
{
    return c->gap0_m < 0.5 * CONTACT_NO_POINT_GAP_M;
}

/* The largest penetration of each zone's points (the events; an empty zone: far open). */
static void zone_deltas(const struct model2d *m, const struct contact_geometry *g, double dz,
                        double out[MODEL2D_ZONES])
{
    out[0] = out[1] = -(CONTACT_NO_POINT_GAP_M - m->gap_ref_m + dz);
    for (int l = 0; l < 2; l++) {
        const struct contact_point *c = l == 0 ? &g->tread : &g->flange;
        double gap, dd[3];
        if (point_exists(c)) {
            int z = point_zone(m, c);
            out[z] = fmax(out[z], contact_point_delta(c, m->gap_ref_m, dz, &gap, dd));
        }
    }
}

/* Potential energy of one wheel's contact at geometry g and vertical approach dz: the
 * Hertz potential of its loaded zones and the bristles' elastic energy (J). */
static double wheel_energy(const struct model2d *m, const struct contact_geometry *g, double dz,
                           const double *bristle)
{
    double e = 0;
    for (int zone = 0; zone < MODEL2D_ZONES; zone++) {
        double gap, dd[3];
        double delta = contact_point_delta(zone_point(g, zone), m->gap_ref_m, dz, &gap, dd);
        if (delta > 0)   /* integral of (delta/G)^{3/2} */
            e += m->n_w * 0.4 * pow(delta, 2.5) / pow(m->hertz_G, 1.5);
        if (m->friction)
            e += m->n_w * 0.5 * m->friction_law.k_t_n_per_m * bristle[zone] * bristle[zone];
    }
    return e;
}

/* One contact point's levers and tangent (track axes) and its normal load. */
struct point_load {
    double n, lw[2], lr[2], t[2], slip, delta, gap, angle, share[MODEL2D_ZONES];
    int zone;
};

/* Contact forces of wheel w: adds to f, sets the bristle rates and the wheel's
 * outputs. Returns the lookup's clamp bits (contact.h).
 * Normal force: the generalised forces -dV/dq of the Hertz potential V(ds, dz, dphi)
 * of both points, through the exact kinematics of pair_kinematics: (F_s, F_z) =
 * -N (d delta/d ds, d delta/d dz) act at the tape-circle point and the rail origin
 * (opposite), M = -N d delta/d dphi turns the wheelset by +sigma M and the rail by
 * -sigma M, and turning the rail's frame adds sigma F_s D'_z - F_z D'_y to the rail's
 * roll: to first order the normal force N (sin a, cos a) acting at the contact point
 * (d gap0/d dphi is its moment arm about the tape circle), and conservative.
 * Tangential force: per zone, the bristle law at the zone's total normal load and
 * load-weighted slip; each point takes its share N_i / N of it along its own tangent,
 * at its contact point on each body (whose material velocities give the slip). */
int model2d_contact_force(const struct model2d *m, int w, const struct model2d_pose *pose,
                          const double *bristle, double *f, double *zdot,
                          struct model2d_wheel *o)
{
    struct pair_kin k;
    struct contact_geometry g;
    struct point_load pl[2];
    pair_kinematics(m, w, pose, &k);
    int clamped = contact_table_lookup_memo(&m->table, &m->memo[w], k.ds, k.dphi, m->gap_ref_m, k.dz, &g);
    double fs = 0, fz = 0, mr = 0, tw[2] = {0, 0}, min_gap = INFINITY;
    double nz[MODEL2D_ZONES] = {0, 0}, sz[MODEL2D_ZONES] = {0, 0}, az[MODEL2D_ZONES] = {0, 0};
    int np = 0, body_r = MODEL2D_RAIL_L + w;
    for (int l = 0; l < 2; l++) {
        const struct contact_point *c = l == 0 ? &g.tread : &g.flange;
        if (!point_exists(c))
            continue;
        struct point_load *p = &pl[np++];
        double dd[3];
        p->delta = contact_point_delta(c, m->gap_ref_m, k.dz, &p->gap, dd);
        p->n = m->n_w * contact_hertz_force(p->delta, m->hertz_G, NULL);
        p->zone = point_zone(m, c);
        p->angle = c->angle_rad;
        fs -= p->n * dd[0];
        fz -= p->n * dd[1];
        mr -= p->n * dd[2];
        /* the wheel's contact point from its tape circle, and the same point from the
         * rail origin (D + lw, D the tape circle from the rail origin): the bristle
         * joins the two bodies' material at that point, so its slip is the rate of
         * their relative displacement in the rail's frame */
        to_track(&k, c->x_m - m->table.offset_m - k.ds, c->z_m + c->gap0_m, p->lw);
        p->lr[0] = k.c * k.dp[0] - k.s * k.dp[1] + p->lw[0];
        p->lr[1] = k.s * k.dp[0] + k.c * k.dp[1] + p->lw[1];
        to_track(&k, cos(c->angle_rad), sin(c->angle_rad), p->t);
        double vw[2] = {k.vw[0] - k.ww * p->lw[1], k.vw[1] + k.ww * p->lw[0]};
        double vr[2] = {k.vr[0] - k.wr * p->lr[1], k.vr[1] + k.wr * p->lr[0]};
        p->slip = p->t[0] * (vw[0] - vr[0]) + p->t[1] * (vw[1] - vr[1]);
        zone_shares(m, c, p->share);
        for (int z = 0; z < MODEL2D_ZONES; z++) {
            double nw = p->n * p->share[z];
            nz[z] += nw;
            sz[z] += nw > 0 ? nw * p->slip : 0.0;
            az[z] += nw * c->angle_rad;
        }
        if (p->gap < min_gap)
            min_gap = p->gap;
    }
    int open = 0, sliding = 0;
    double tz[MODEL2D_ZONES] = {0, 0}, dzn[MODEL2D_ZONES];
    zone_deltas(m, &g, k.dz, dzn);
    for (int zone = 0; zone < MODEL2D_ZONES; zone++) {
        double n1 = nz[zone] / m->n_w, slip = nz[zone] > 0 ? sz[zone] / nz[zone] : 0.0, rate = 0;
        if (nz[zone] <= 0)   /* an open zone: the slip of its (unloaded) point, if any */
            for (int i = 0; i < np; i++)
                if (pl[i].zone == zone)
                    slip = pl[i].slip;
        if (m->friction && n1 > 0)
            tz[zone] = m->n_w * contact_friction_force(&m->friction_law, n1, slip, bristle[zone], &rate);
        else if (m->friction)
            rate = -bristle[zone] / BRISTLE_OPEN_RELAX_S;
        zdot[zone] = rate;
        sliding |= m->friction && n1 > 0 && fabs(rate - slip) > 1e-12 + 1e-6 * fabs(slip);
        open += !(dzn[zone] > 0);
        if (o) {
            o->delta_m[zone] = dzn[zone];
            double a = zone_point(&g, zone)->angle_rad;   /* unloaded: a point of the zone */
            for (int i = 0; i < np; i++)
                if (pl[i].zone == zone)
                    a = pl[i].angle;
            o->angle_rad[zone] = nz[zone] > 0 ? az[zone] / nz[zone] : a;
            o->normal_n[zone] = n1;
            o->tangential_n[zone] = tz[zone] / m->n_w;
            o->slip_m_s[zone] = slip;
            o->bristle_rate_m_s[zone] = rate;
        }
    }
    for (int i = 0; i < np; i++) {
        const struct point_load *p = &pl[i];
        double t = 0;
        for (int z = 0; z < MODEL2D_ZONES; z++)
            if (nz[z] > 0 && p->share[z] > 0)
                t += tz[z] * (p->n * p->share[z]) / nz[z];
        if (t == 0)
            continue;
        double aw[2] = {k.rw[0] + p->lw[0], k.rw[1] + p->lw[1]};
        double ar[2] = {k.rr[0] + p->lr[0], k.rr[1] + p->lr[1]};
        model2d_body_add_force(f, MODEL2D_WHEELSET, aw, -t * p->t[0], -t * p->t[1]);
        model2d_body_add_force(f, body_r, ar, t * p->t[0], t * p->t[1]);
        tw[0] -= t * p->t[0];
        tw[1] -= t * p->t[1];
    }
    double fd[2];
    to_track(&k, fs, fz, fd);
    model2d_body_add_force(f, MODEL2D_WHEELSET, k.rw, fd[0], fd[1]);
    model2d_body_add_force(f, body_r, k.rr, -fd[0], -fd[1]);
    f[3 * MODEL2D_WHEELSET + 2] += k.sigma * mr;
    f[3 * body_r + 2] += -k.sigma * mr + k.sigma * fs * k.dp[1] - fz * k.dp[0];
    if (o) {
        o->ds_m = k.ds;
        o->dz_m = k.dz;
        o->dphi_rad = k.dphi;
        o->q_n = -k.sigma * (fd[0] + tw[0]) / m->n_w;
        o->p_n = (fd[1] + tw[1]) / m->n_w;
        o->lifted = open == MODEL2D_ZONES;
        o->lift_m = o->lifted ? min_gap : 0.0;
        o->sliding = sliding;
        o->flange = nz[MODEL2D_FLANGE] > 0;
        o->clamped = clamped;
        o->roll_beyond = contact_table_roll_beyond(&m->table, k.dphi);
        o->derailed = derailment_reached(&m->derail, k.ds, k.dz);
        o->energy_j = wheel_energy(m, &g, k.dz, bristle);
    }
    return clamped;
}

void model2d_contact_release(struct model2d *m)
{
    contact_table_release(&m->table);
    free(m->memo);
    m->memo = NULL;
    profile_release(&m->wheel_profile);
    profile_release(&m->rail_profile);
}

void model2d_contact_events(const struct model2d *m, const struct model2d_pose *p,
                            double g[MODEL2D_CONTACTS])
{
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        struct pair_kin k;
        struct contact_geometry geo;
        pair_kinematics(m, w, p, &k);
        contact_table_lookup_memo(&m->table, &m->memo[w], k.ds, k.dphi, m->gap_ref_m, k.dz, &geo);
        zone_deltas(m, &geo, k.dz, g + MODEL2D_ZONES * w);
    }
}

double model2d_contact_energy(const struct model2d *m, const struct model2d_pose *p,
                              const double *z)
{
    double e = 0;
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        struct pair_kin k;
        struct contact_geometry g;
        pair_kinematics(m, w, p, &k);
        contact_table_lookup_memo(&m->table, &m->memo[w], k.ds, k.dphi, m->gap_ref_m, k.dz, &g);
        e += wheel_energy(m, &g, k.dz, z + MODEL2D_ZONES * w);
    }
    return e;
}
