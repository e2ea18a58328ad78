/* model3d.c — the 3D vehicle-track model: parameters, layout, kinematics, Jacobian
 * pattern (forces: model3d_forces.c, model3d_contact.c).
 *
 * Owns: struct model3d (profiles and contact table inside; model3d_release frees
 * them). Layout, conventions and what is modelled: model3d.h. Invariant after
 * model3d_init: every spring's two ends coincide in the reference (the loaded heights
 * of the params file), so a zero-length Cartesian spring needs no free length, and its
 * preload f0 balances the weight it carries there; q = 0 has all eight wheels just
 * touching (penetration 0) on the smooth, undeflected track. */
#include "model3d.h"
#include "contact_roll.h"
#include "error.h"
#include "model3d_fe.h"
#include "job.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- parameters ---------------------------------------------------------------- */

struct params {
    double m_c, ixc, iyc, izc, m_b, ixb, iyb, izb, m_w, ixw, iyw, izw;
    double kpx, kpy, kpz, cpy, cpz, ksx, ksy, ksz, csy, csz, cyaw;
    double stop_c, stop_k, stop_k3, stop_cv, h_stop;
    double r0, l_c, l_w, bp, hp, bs, hs, by, hy, h_b, h_c;
    double gauge, gauge_depth, back_to_back, tape_to_back, cant_inv, flange_zone_deg;
    double mu, n_ref, f11, f22, f23, v_lo, v_hi, kt_ratio, ct_ratio, hc_alpha;
};   /* the rail and fastener keys: track_fe_read (struct track_fe_params) */

#define P(k, f) {k, offsetof(struct params, f), 1}
#define P0(k, f) {k, offsetof(struct params, f), 0}
static const struct kvfile_number pkeys[] = {
    P("car_body_mass_kg", m_c), P("car_body_roll_inertia_kg_m2", ixc),
    P("car_body_pitch_inertia_kg_m2", iyc), P("car_body_yaw_inertia_kg_m2", izc),
    P("bogie_mass_kg", m_b), P("bogie_roll_inertia_kg_m2", ixb),
    P("bogie_pitch_inertia_kg_m2", iyb), P("bogie_yaw_inertia_kg_m2", izb),
    P("wheelset_mass_kg", m_w), P("wheelset_roll_inertia_kg_m2", ixw),
    P("wheelset_spin_inertia_kg_m2", iyw), P("wheelset_yaw_inertia_kg_m2", izw),
    P("primary_longitudinal_stiffness_n_per_m", kpx), P("primary_lateral_stiffness_n_per_m", kpy),
    P("primary_vertical_stiffness_n_per_m", kpz), P0("primary_lateral_damping_ns_per_m", cpy),
    P0("primary_vertical_damping_ns_per_m", cpz),
    P("secondary_longitudinal_stiffness_n_per_m", ksx),
    P("secondary_lateral_stiffness_n_per_m", ksy), P("secondary_vertical_stiffness_n_per_m", ksz),
    P0("secondary_lateral_damping_ns_per_m", csy), P0("secondary_vertical_damping_ns_per_m", csz),
    P0("yaw_damper_damping_ns_per_m", cyaw),
    P0("bump_stop_clearance_m", stop_c), P0("bump_stop_stiffness_n_per_m", stop_k),
    P0("bump_stop_cubic_n_per_m3", stop_k3), P0("bump_stop_damping_ns_per_m", stop_cv),
    P("bump_stop_height_m", h_stop),
    P("wheel_radius_m", r0), P("bogie_pivot_half_distance_m", l_c), P("half_wheelbase_m", l_w),
    P("primary_semi_spacing_m", bp), P("primary_height_m", hp),
    P("secondary_semi_spacing_m", bs), P("secondary_height_m", hs),
    P("yaw_damper_semi_spacing_m", by), P("yaw_damper_height_m", hy),
    P("bogie_cg_height_m", h_b), P("car_body_cg_height_m", h_c),
    P("track_gauge_m", gauge), P("gauge_depth_m", gauge_depth),
    P("wheel_back_to_back_m", back_to_back), P("tape_to_back_m", tape_to_back),
    P("rail_cant_inv", cant_inv), P("flange_zone_deg", flange_zone_deg),
    P0("contact_damping_s_per_m", hc_alpha), P("friction_coefficient", mu), P("creep_reference_load_n", n_ref),
    P("creep_f11_n", f11), P("creep_f22_n", f22), P0("creep_f23_n_m", f23),
    P("creep_blend_low_m_s", v_lo), P("creep_blend_high_m_s", v_hi),
    P("tangential_stiffness_ratio", kt_ratio), P0("bristle_damping_ratio", ct_ratio),
};
#undef P
#undef P0

static int read_params(const struct kvfile *kv, struct params *p)
{
    int rc = kvfile_get_numbers(kv, pkeys, sizeof pkeys / sizeof pkeys[0], p);
    if (rc < 0)
        return rc;
    if (!(p->v_hi > p->v_lo))
        return error_input(kv->path, kvfile_find(kv, "creep_blend_high_m_s")->line,
                           "creep_blend_high_m_s must be above creep_blend_low_m_s");
    if (p->l_w >= p->l_c)
        return error_input(kv->path, kvfile_find(kv, "half_wheelbase_m")->line,
                           "half_wheelbase_m must be below bogie_pivot_half_distance_m");
    return RQ_OK;
}


/* ---- layout ----------------------------------------------------------------------- */

static void set_body(struct model3d *m, int b, double mass, double ix, double iy, double iz,
                     double x, double z)
{
    double *d = &m->mass[MODEL3D_DOF_PER_BODY * b];
    d[MODEL3D_Y] = d[MODEL3D_Z] = mass;
    d[MODEL3D_ROLL] = ix;
    d[MODEL3D_PITCH] = iy;
    d[MODEL3D_YAW] = iz;
    m->weight[MODEL3D_DOF_PER_BODY * b + MODEL3D_Z] = mass * RQ_G_M_S2;
    m->x_body_m[b] = x;
    m->z_cg_m[b] = z;
}

/* A spring-damper between the global point (x, y, z) of bodies a and b (k, c along
 * x, y, z; b = -1: the ground), carrying the preload f0 (on a) at q = 0. */
static void add_spring(struct model3d *m, int a, int b, double x, double y, double z,
                       const double k[3], const double c[3], const double f0[3])
{
    struct model3d_spring *s = &m->springs[m->n_springs++];
    s->a = a;
    s->b = b;
    double pa[3] = {x - m->x_body_m[a], y - m->y_cg_m[a], z - m->z_cg_m[a]};
    double pb[3] = {x, y, z};
    if (b >= 0) {
        pb[0] -= m->x_body_m[b];
        pb[1] -= m->y_cg_m[b];
        pb[2] -= m->z_cg_m[b];
    }
    for (int i = 0; i < 3; i++) {
        s->ra[i] = pa[i];
        s->rb[i] = pb[i];
        s->k[i] = k[i];
        s->c[i] = m->dampers ? c[i] : 0.0;
        s->f0[i] = f0 ? f0[i] : 0.0;
    }
}

/* The preloads are the static load path of the symmetric car at its loaded heights
 * (statically determinate by the fore-aft and left-right symmetry of the layout): each
 * of the four air springs carries a quarter of the car body, each of the eight axle
 * boxes an eighth of the car body and a quarter of its bogie frame. */
static void build_vehicle(struct model3d *m, const struct params *p)
{
    set_body(m, MODEL3D_CAR, p->m_c, p->ixc, p->iyc, p->izc, 0, p->h_c);
    for (int i = 0; i < 2; i++) {
        int b = MODEL3D_BOGIE_FRONT + i;
        double xb = i == 0 ? p->l_c : -p->l_c;
        set_body(m, b, p->m_b, p->ixb, p->iyb, p->izb, xb, p->h_b);
        for (int j = 0; j < 2; j++)
            set_body(m, MODEL3D_WHEELSET_0 + 2 * i + j, p->m_w, p->ixw, p->iyw, p->izw,
                     xb + (j == 0 ? p->l_w : -p->l_w), p->r0);
    }
    const double ks[3] = {p->ksx, p->ksy, p->ksz}, cs[3] = {0, p->csy, p->csz};
    const double kyaw[3] = {0, 0, 0}, cyaw[3] = {p->cyaw, 0, 0};
    const double kp[3] = {p->kpx, p->kpy, p->kpz}, cp[3] = {0, p->cpy, p->cpz};
    const double f0s[3] = {0, 0, p->m_c * RQ_G_M_S2 / 4.0};
    const double f0p[3] = {0, 0, (0.5 * p->m_c + p->m_b) * RQ_G_M_S2 / 4.0};
    for (int i = 0; i < 2; i++) {
        int b = MODEL3D_BOGIE_FRONT + i;
        double xb = m->x_body_m[b];
        for (int side = -1; side <= 1; side += 2) {
            add_spring(m, MODEL3D_CAR, b, xb, side * p->bs, p->hs, ks, cs, f0s);
            add_spring(m, MODEL3D_CAR, b, xb, side * p->by, p->hy, kyaw, cyaw, NULL);
            for (int j = 0; j < 2; j++) {
                int w = MODEL3D_WHEELSET_0 + 2 * i + j;
                add_spring(m, b, w, m->x_body_m[w], side * p->bp, p->hp, kp, cp, f0p);
            }
        }
    }
    m->stop_height_m = p->h_stop;
    m->stop_c_ns_per_m = m->dampers ? p->stop_cv : 0.0;
    m->stop_clearance_m = p->stop_c;
    m->stop_k_n_per_m = p->stop_k;
    m->stop_k3_n_per_m3 = p->stop_k3;
    m->wheel_radius_m = p->r0;
    m->vehicle_weight_n = RQ_G_M_S2 * (p->m_c + 2 * p->m_b + 4 * p->m_w);
}

/* The rail under each wheel (track = lumped), as model2d.c derives it (models/README.md):
 * Hetenyi's beam on elastic foundation, beta = (k / (4 E I a))^{1/4}, 2 / (beta a)
 * fasteners carry a point load, Ritz mass 3 m' / (2 beta); St Venant torsion on the
 * pads' roll stiffness k_v w^2 / 12 (a uniform pad under a rigid foot of width w),
 * alpha = (k_r / (a G J))^{1/2}, 2 / (alpha a) fasteners in roll, Ritz inertia
 * rho (I_v + I_l) / alpha; the pad as two vertical springs of half the vertical
 * support at +-d under the foot, d giving the torsional support. The section's centre
 * of mass is the rail's centroid, h_rail - h_na below the head top where the wheel
 * loads it; the lateral fastener acts at the foot. On the rigid track the rail DOF
 * get a unit mass and no force (they stay at zero); on the FE track a unit mass and
 * only the contact's force: they are the FE rails at the wheels (model3d_fe.h). */
static void build_track(struct model3d *m, const struct track_fe_params *p, double rail_semi_spacing_m)
{
    double mass_per_m = p->rho * p->area, shear = p->e / (2.0 * (1.0 + p->nu));
    double beta_l = pow(p->kfl / p->a_f / (4.0 * p->e * p->i_l), 0.25);
    double beta_v = pow(p->kfv / p->a_f / (4.0 * p->e * p->i_v), 0.25);
    double alpha = sqrt(p->kfv * p->w_foot * p->w_foot / 12.0 / p->a_f / (shear * p->j_t));
    double n_l = 2.0 / (beta_l * p->a_f), n_v = 2.0 / (beta_v * p->a_f), n_t = 2.0 / (alpha * p->a_f);
    double d = p->w_foot / sqrt(12.0) * sqrt(n_t / n_v);
    m->rail_fasteners[0] = n_l;
    m->rail_fasteners[1] = n_v;
    m->rail_fasteners[2] = n_t;
    m->rail_pad_half_spacing_m = d;
    m->rail_head_m = p->h_rail - p->h_na;
    int lumped = m->track == MODEL3D_TRACK_LUMPED;
    for (int w = 0; w < MODEL3D_WHEELS; w++) {
        int b = MODEL3D_RAIL_BODY(w);
        double y = (w % 2 == 0 ? 1.0 : -1.0) * rail_semi_spacing_m;
        double *mass = &m->mass[MODEL3D_RAIL_DOF(w, 0)];
        mass[0] = lumped ? 1.5 * mass_per_m / beta_l : 1.0;
        mass[1] = lumped ? 1.5 * mass_per_m / beta_v : 1.0;
        mass[2] = lumped ? p->rho * (p->i_v + p->i_l) / alpha : 1.0;
        m->weight[MODEL3D_RAIL_DOF(w, 1)] = lumped ? mass[1] * RQ_G_M_S2 : 0.0;
        m->x_body_m[b] = m->x_body_m[MODEL3D_WHEELSET_0 + w / 2];
        m->y_cg_m[b] = y;
        m->z_cg_m[b] = -m->rail_head_m;
        if (!lumped)
            continue;
        double x = m->x_body_m[b], foot = -p->h_rail;
        const double kl[3] = {0, n_l * p->kfl, 0}, cl[3] = {0, n_l * p->cfl, 0};
        const double kv[3] = {0, 0, 0.5 * n_v * p->kfv}, cv[3] = {0, 0, 0.5 * n_v * p->cfv};
        add_spring(m, b, -1, x, y, foot, kl, cl, NULL);
        for (int side = -1; side <= 1; side += 2)
            add_spring(m, b, -1, x, y + side * d, foot, kv, cv, NULL);
    }
}

/* Table range +-30 mm about the centred position in 0.1 mm steps, no roll dependence
 * (as model2d.c: the wheel-rail relative roll stays below 1e-3 rad). */
#define TABLE_HALF_RANGE_M 0.030
#define TABLE_POINTS 601

static int build_contact(struct model3d *m, const struct params *p, const struct kvfile *kv,
                         const struct model3d_options *opt)
{
    static const struct contact_pair_choice none = {0};
    struct contact_pair_choice pair, ask = opt ? opt->pair : none;
    /* On the rigid track only the wheelset rolls relative to the rails (below 1 mrad, the
     * first order's bound, which stops the run beyond it: contact.h), and the one-row
     * table's cells spread the flange contact's passage from the root to the flank over
     * 0.1 mm of lateral shift, where the exact search passes within ~10 um: there the
     * rigid track's flange impacts at speed converge under the first order and not under
     * the search (tests/test_model3d_numerics.c, test_convergence). So the rigid track takes the
     * first order unless the job names the geometry. */
    if (!ask.relative_roll && m->track == MODEL3D_TRACK_RIGID)
        ask.relative_roll = "first_order";
    int rc = contact_profile_keys(kv, &ask, &pair);
    if (rc < 0)
        return rc;
    if (!strcmp(pair.wheel, "cone")) {   /* the job's own word was refused with its keys */
        const struct kv_entry *e = kvfile_find(kv, "wheel_profile");
        return error_input(kv->path, e ? e->line : 0, "wheel_profile = cone: the cone-and-flange "
                           "wheel is the 2D model's (its cone_* keys are in the 2D params files); "
                           "model 3d takes a profile file");
    }
    if ((rc = contact_profile_load(&m->wheel_profile, kv, "wheel_profile", pair.wheel)) < 0 ||
        (rc = contact_profile_load(&m->rail_profile, kv, "rail_profile", pair.rail)) < 0 ||
        (rc = contact_rail_cant_check(kv, &m->rail_profile, p->cant_inv)) < 0)
        return rc;
    struct contact_track trk = {
        .gauge_m = p->gauge, .gauge_depth_m = p->gauge_depth, .back_to_back_m = p->back_to_back,
        .tape_to_back_m = p->tape_to_back, .cant_rad = atan(1.0 / p->cant_inv),
        .flange_zone_rad = p->flange_zone_deg * M_PI / 180.0,
    };
    rc = contact_table_build_track(&m->table, &m->wheel_profile, &m->rail_profile, &trk, p->r0,
                                   -TABLE_HALF_RANGE_M, TABLE_HALF_RANGE_M, TABLE_POINTS, 0.0, 1);
    if (rc == RQ_OK && pair.exact_roll)
        rc = contact_table_add_roll(&m->table, &m->wheel_profile, &m->rail_profile);
    if (rc < 0)
        return rc;
    if (m->table.roll)
        m->table.roll->valley_law = pair.valley_law_kind;
    if ((rc = derailment_limit_init(&m->derail, &m->wheel_profile, &trk)) < 0)
        return rc;
    m->contact_semi_spacing_m = 0.5 * p->back_to_back + p->tape_to_back;
    struct contact_geometry g;
    contact_table_lookup(&m->table, 0.0, 0.0, &g);
    m->gap_ref_m = g.tread.gap0_m;
    m->radius_ref_m = g.tread.radius_m > 0 ? g.tread.radius_m : p->r0;
    m->hertz_G = contact_hertz_G(p->r0, pair.tread_kind);
    m->contact_damping_s_per_m = m->dampers ? p->hc_alpha : 0.0;
    m->mu = p->mu;
    m->n_ref_n = p->n_ref;
    m->f11_ref_n = p->f11;
    m->f22_ref_n = p->f22;
    m->f23_ref_n_m = p->f23;
    m->creep_blend_low_m_s = p->v_lo;
    m->creep_blend_high_m_s = p->v_hi;
    /* bristle stiffness: Mindlin's k_t / k_n of the Hertz stiffness at the static wheel
     * load on the tread (as model2d.c), damping a fraction of critical for half the
     * wheelset on the bristle */
    double n_bar = m->vehicle_weight_n / MODEL3D_WHEELS / cos(g.tread.angle_rad), k_n;
    contact_hertz_force(m->hertz_G * pow(n_bar, 2.0 / 3.0), m->hertz_G, &k_n);
    m->friction_law.mu = p->mu;
    m->friction_law.k_t_n_per_m = p->kt_ratio * k_n;
    m->friction_law.c_t_ns_per_m =
        m->dampers ? p->ct_ratio * 2.0 * sqrt(m->friction_law.k_t_n_per_m * 0.5 * p->m_w) : 0.0;
    return RQ_OK;
}

const char *const model3d_track_names[3] = {"rigid", "lumped", "fe"};
/* the word names the stop's material (its numbers are the file's); none: no stop */
const char *const model3d_stop_names[3] = {"rubber", "steel", "none"};

int model3d_init(struct model3d *m, const struct kvfile *kv, const struct model3d_options *opt)
{
    struct params p;
    int rc;
    memset(m, 0, sizeof *m);
    if ((rc = read_params(kv, &p)) < 0 || (rc = track_fe_read(kv, &m->fe_params)) < 0)
        return rc;
    const char *name;
    kvfile_get_string(kv, "name", &name, 0);
    m->dampers = opt && opt->dampers == 0 ? 0 : 1;
    m->creep = opt && opt->creep == 0 ? 0 : 1;
    static const enum model3d_track tracks[] = {MODEL3D_TRACK_RIGID, MODEL3D_TRACK_LUMPED, MODEL3D_TRACK_FE};
    int track;
    if ((rc = kvfile_get_choice(kv, "track", opt ? opt->track : NULL, model3d_track_names, 3, &track)) < 0)
        return rc;
    m->track = tracks[track];
    int stop;
    if ((rc = kvfile_get_choice(kv, "bump_stop", opt ? opt->bump_stop : NULL, model3d_stop_names, 3, &stop)) < 0)
        return rc;
    m->stop_present = stop != 2;
    build_vehicle(m, &p);
    if (!(m->memo = calloc(MODEL3D_WHEELS, sizeof *m->memo)))
        return error_run("out of memory for the contact lookups' memo");
    if ((rc = build_contact(m, &p, kv, opt)) < 0) {
        model3d_release(m);
        return rc;
    }
    build_track(m, &m->fe_params, m->contact_semi_spacing_m - m->table.offset_m);
    if (m->track == MODEL3D_TRACK_FE &&
        (rc = model3d_fe_build(m, kv, m->contact_semi_spacing_m - m->table.offset_m)) < 0) {
        model3d_release(m);
        return rc;
    }
    m->static_wheel_load_n = NAN;
    return RQ_OK;
}

void model3d_release(struct model3d *m)
{
    contact_table_release(&m->table);
    free(m->memo);
    m->memo = NULL;
    track_fe_release(&m->fe);
    profile_release(&m->wheel_profile);
    profile_release(&m->rail_profile);
}

/* ---- kinematics ----------------------------------------------------------------------- */

/* The state indices of body b's DOF y, z, roll, pitch, yaw (-1: not a DOF: the rails
 * have no pitch and yaw). *spin: the wheelset's pitch is its spin, no rotation of
 * its contact points. */
static void body_dofs(int b, int idx[MODEL3D_DOF_PER_BODY], int *spin)
{
    *spin = b >= MODEL3D_WHEELSET_0 && b < MODEL3D_BODIES;
    if (b < MODEL3D_BODIES) {
        for (int k = 0; k < MODEL3D_DOF_PER_BODY; k++)
            idx[k] = MODEL3D_DOF_PER_BODY * b + k;
        return;
    }
    int w = b - MODEL3D_BODIES;
    idx[MODEL3D_Y] = MODEL3D_RAIL_DOF(w, 0);
    idx[MODEL3D_Z] = MODEL3D_RAIL_DOF(w, 1);
    idx[MODEL3D_ROLL] = MODEL3D_RAIL_DOF(w, 2);
    idx[MODEL3D_PITCH] = idx[MODEL3D_YAW] = -1;
}

static double dof(const double *x, int i)
{
    return i >= 0 ? x[i] : 0.0;
}

/* cos and sin of body b's roll, pitch (0 for a wheelset: its spin) and yaw */
static void frame_of(const double *q, int b, struct model3d_frame *fr)
{
    int idx[MODEL3D_DOF_PER_BODY], spin;
    body_dofs(b, idx, &spin);
    double a[3] = {dof(q, idx[MODEL3D_ROLL]), spin ? 0.0 : dof(q, idx[MODEL3D_PITCH]),
                   dof(q, idx[MODEL3D_YAW])};
    for (int k = 0; k < 3; k++) {
        /* an angle that is no DOF of the body is 0, whose cos and sin are 1 and 0
         * exactly: no call (20 of the 45 angles of the vehicle and the rails) */
        int dof_k = idx[MODEL3D_ROLL + k] >= 0 && !(k == 1 && spin);
        fr->c[k] = dof_k ? cos(a[k]) : 1.0;
        fr->s[k] = dof_k ? sin(a[k]) : 0.0;
    }
}

void model3d_frames(const double *q, struct model3d_frame fr[MODEL3D_ALL_BODIES])
{
    for (int b = 0; b < MODEL3D_ALL_BODIES; b++)
        frame_of(q, b, &fr[b]);
}

/* rr = R r with R = Rz(psi) Ry(beta) Rx(phi): roll about x first, then pitch, then
 * yaw (to first order u = theta x r, the linear kinematics); f NULL: the ground. */
static void rotate(const struct model3d_frame *f, const double r[3], double rr[3], int transpose)
{
    if (!f) {
        for (int i = 0; i < 3; i++)
            rr[i] = r[i];
        return;
    }
    const double *c = f->c, *s = f->s;
    if (!transpose) {
        double y1 = c[0] * r[1] - s[0] * r[2], z1 = s[0] * r[1] + c[0] * r[2];
        double x2 = c[1] * r[0] + s[1] * z1, z2 = -s[1] * r[0] + c[1] * z1;
        rr[0] = c[2] * x2 - s[2] * y1;
        rr[1] = s[2] * x2 + c[2] * y1;
        rr[2] = z2;
        return;
    }
    /* R^T = Rx(-phi) Ry(-beta) Rz(-psi): undo the yaw, then the pitch, then the roll */
    double x1 = c[2] * r[0] + s[2] * r[1], y1 = -s[2] * r[0] + c[2] * r[1];
    double x2 = c[1] * x1 - s[1] * r[2], z2 = s[1] * x1 + c[1] * r[2];
    rr[0] = x2;
    rr[1] = c[0] * y1 + s[0] * z2;
    rr[2] = -s[0] * y1 + c[0] * z2;
}

void model3d_rotate(const double *q, int b, const double r[3], double rr[3], int transpose)
{
    struct model3d_frame f;
    if (b >= 0)
        frame_of(q, b, &f);
    rotate(b >= 0 ? &f : NULL, r, rr, transpose);
}

void model3d_rotate_in(const struct model3d_frame fr[MODEL3D_ALL_BODIES], int b, const double r[3],
                       double rr[3], int transpose)
{
    rotate(b >= 0 ? &fr[b] : NULL, r, rr, transpose);
}

void model3d_angular_velocity(const double *v, int b, double w[3])
{
    w[0] = w[1] = w[2] = 0;
    if (b < 0)
        return;
    int idx[MODEL3D_DOF_PER_BODY], spin;
    body_dofs(b, idx, &spin);
    w[0] = dof(v, idx[MODEL3D_ROLL]);
    w[1] = spin ? 0.0 : dof(v, idx[MODEL3D_PITCH]);
    w[2] = dof(v, idx[MODEL3D_YAW]);
}

void model3d_add_moment(double *f, int b, const double M[3])
{
    if (b < 0)
        return;
    int idx[MODEL3D_DOF_PER_BODY], spin;
    body_dofs(b, idx, &spin);
    for (int k = 0; k < 3; k++)
        if (idx[MODEL3D_ROLL + k] >= 0)
            f[idx[MODEL3D_ROLL + k]] += M[k];
}

static void point_motion(const struct model3d_frame *f, const double *q, const double *v, int b,
                         const double r[3], struct model3d_point *p)
{
    if (b < 0) {
        for (int i = 0; i < 3; i++) {
            p->u[i] = p->ud[i] = 0;
            p->rr[i] = r[i];
        }
        return;
    }
    int idx[MODEL3D_DOF_PER_BODY], spin;
    body_dofs(b, idx, &spin);
    rotate(f, r, p->rr, 0);
    double w[3] = {dof(v, idx[MODEL3D_ROLL]), dof(v, idx[MODEL3D_PITCH]), dof(v, idx[MODEL3D_YAW])};
    double t[3] = {0, dof(q, idx[MODEL3D_Y]), dof(q, idx[MODEL3D_Z])};
    double td[3] = {0, dof(v, idx[MODEL3D_Y]), dof(v, idx[MODEL3D_Z])};
    const double *rr = p->rr;
    double wxr[3] = {w[1] * rr[2] - w[2] * rr[1], w[2] * rr[0] - w[0] * rr[2],
                     w[0] * rr[1] - w[1] * rr[0]};
    for (int i = 0; i < 3; i++) {
        p->u[i] = t[i] + rr[i] - r[i];
        p->ud[i] = td[i] + wxr[i];
    }
}

void model3d_point_motion(const double *q, const double *v, int b, const double r[3],
                          struct model3d_point *p)
{
    struct model3d_frame f;
    if (b >= 0)
        frame_of(q, b, &f);
    point_motion(b >= 0 ? &f : NULL, q, v, b, r, p);
}

void model3d_point_motion_in(const struct model3d_frame fr[MODEL3D_ALL_BODIES], const double *q,
                             const double *v, int b, const double r[3], struct model3d_point *p)
{
    point_motion(b >= 0 ? &fr[b] : NULL, q, v, b, r, p);
}

void model3d_point_velocity(const double *q, const double *v, int b, const double rr[3],
                            struct model3d_point *p)
{
    int idx[MODEL3D_DOF_PER_BODY], spin;
    (void)q;
    for (int i = 0; i < 3; i++) {
        p->rr[i] = rr[i];
        p->u[i] = p->ud[i] = 0;
    }
    if (b < 0)
        return;
    body_dofs(b, idx, &spin);
    double w[3] = {dof(v, idx[MODEL3D_ROLL]), dof(v, idx[MODEL3D_PITCH]), dof(v, idx[MODEL3D_YAW])};
    p->ud[0] = w[1] * rr[2] - w[2] * rr[1];
    p->ud[1] = dof(v, idx[MODEL3D_Y]) + w[2] * rr[0] - w[0] * rr[2];
    p->ud[2] = dof(v, idx[MODEL3D_Z]) + w[0] * rr[1] - w[1] * rr[0];
}

void model3d_add_force(double *f, int b, const double rr[3], const double F[3])
{
    if (b < 0)
        return;
    int idx[MODEL3D_DOF_PER_BODY], spin;
    body_dofs(b, idx, &spin);
    double mom[3] = {rr[1] * F[2] - rr[2] * F[1], rr[2] * F[0] - rr[0] * F[2],
                     rr[0] * F[1] - rr[1] * F[0]};
    f[idx[MODEL3D_Y]] += F[1];
    f[idx[MODEL3D_Z]] += F[2];
    model3d_add_moment(f, b, mom);
}

/* ---- Jacobian structure, scales, names -------------------------------------------------- */

/* The group of state i: the body of a position or velocity; a rail DOF and a bristle
 * belong to the wheelset running on that rail. */
static int group(int i)
{
    if (i >= 2 * MODEL3D_NQ)
        return MODEL3D_WHEELSET_0 + (i - 2 * MODEL3D_NQ) / (2 * 4);
    int dof = i % MODEL3D_NQ;
    if (dof < MODEL3D_VEHICLE_DOF)
        return dof / MODEL3D_DOF_PER_BODY;
    return MODEL3D_WHEELSET_0 + (dof - MODEL3D_VEHICLE_DOF) / (2 * MODEL3D_RAIL_DOF_PER_WHEEL);
}

/* A state's body: a vehicle body's position or velocity, or -1 for a rail DOF or a
 * bristle (which group with their wheelset, group()). */
static int body_of(int i)
{
    int dof = i % MODEL3D_NQ;
    return i < 2 * MODEL3D_NQ && dof < MODEL3D_VEHICLE_DOF ? dof / MODEL3D_DOF_PER_BODY : -1;
}

/* Whether acceleration row 'row' really reads column 'col' (both in the group pattern):
 * a car's or bogie's suspension forces read the bodies' own states (not the rails' or the
 * bristles' grouped with a wheelset), a rail's forces its wheelset's group alone (the
 * pads and the contact: not the bogie); a wheelset reads its group and its bogie. */
static int reads(int row, int col)
{
    int vr = body_of(row);
    if (vr >= 0)
        return vr >= MODEL3D_WHEELSET_0 || body_of(col) >= 0;
    return group(row) == group(col);
}

/* Rows of body a's accelerations depend on the states of every body it is connected
 * to: car with both bogies, each bogie with its two wheelsets; each wheelset's contact
 * involves itself, the rails under it and their bristles (grouped with it); a
 * bristle's rate depends on its own group. dq/dt = v: the diagonal block. With zero,
 * the entries the right-hand side never reads (reads()) are marked 1. */
void model3d_pattern(int *col_ptr, int *row_idx, int *nnz, unsigned char *zero)
{
    static const int parent[MODEL3D_BODIES] = {-1, 0, 0, 1, 1, 2, 2};
    int n = MODEL3D_NY, nq = MODEL3D_NQ, count = 0;
    for (int col = 0; col < n; col++) {
        col_ptr[col] = count;
        int bc = group(col);
        for (int row = 0; row < n; row++) {
            int exact = row == col || (row < nq && col == row + nq), dep = exact;
            int br = group(row), accel = row >= nq && row < 2 * nq;
            if (accel)
                dep |= br == bc || parent[br] == bc || parent[bc] == br;
            else if (row >= 2 * nq)
                dep |= br == bc;
            if (!dep)
                continue;
            if (zero)
                zero[count] = (unsigned char)(accel && !exact && !reads(row, col));
            row_idx[count++] = row;
        }
    }
    col_ptr[n] = count;
    *nnz = count;
}

/* atol (m) on displacements; angles atol / lever (car body ~1.5 m, bogie and wheelset
 * ~0.75 m); velocities 1000 atol per second (model2d.c's rate: motion up to ~160 Hz is
 * controlled alike in velocity and displacement). The wheelset pitch (spin
 * perturbation) has no stiffness and wanders; only its rate matters. */
void model3d_scales(double atol, double *atol_vec, double *typical)
{
    for (int i = 0; i < MODEL3D_NQ; i++) {
        int b = i / MODEL3D_DOF_PER_BODY, k = i % MODEL3D_DOF_PER_BODY;
        if (i >= MODEL3D_VEHICLE_DOF) {     /* rails: roll over the 0.1 m head lever */
            double a = (i - MODEL3D_VEHICLE_DOF) % MODEL3D_RAIL_DOF_PER_WHEEL == 2 ? atol / 0.1 : atol;
            atol_vec[i] = a;
            atol_vec[MODEL3D_NQ + i] = 1000.0 * a;
            typical[i] = 1e-4;
            typical[MODEL3D_NQ + i] = 1e-2;
            continue;
        }
        double lever = b == MODEL3D_CAR ? 1.5 : 0.75;
        double a = k >= MODEL3D_ROLL ? atol / lever : atol;
        if (b >= MODEL3D_WHEELSET_0 && k == MODEL3D_PITCH)
            a = 1e3 * atol;
        atol_vec[i] = a;
        atol_vec[MODEL3D_NQ + i] = 1000.0 * (b >= MODEL3D_WHEELSET_0 && k == MODEL3D_PITCH ? atol : a);
        typical[i] = 1e-3;
        typical[MODEL3D_NQ + i] = 1e-2;
    }
    for (int i = 2 * MODEL3D_NQ; i < MODEL3D_NY; i++) {    /* bristles, ~1e-5 m (model2d) */
        atol_vec[i] = 1e-2 * atol;
        typical[i] = 1e-6;
    }
}

const char *model3d_dof_name(int i)
{
    static const char *const names[MODEL3D_NQ] = {
        "car_y_m", "car_z_m", "car_roll_rad", "car_pitch_rad", "car_yaw_rad",
        "bogie_front_y_m", "bogie_front_z_m", "bogie_front_roll_rad", "bogie_front_pitch_rad", "bogie_front_yaw_rad",
        "bogie_rear_y_m", "bogie_rear_z_m", "bogie_rear_roll_rad", "bogie_rear_pitch_rad", "bogie_rear_yaw_rad",
        "wheelset_1_y_m", "wheelset_1_z_m", "wheelset_1_roll_rad", "wheelset_1_pitch_rad", "wheelset_1_yaw_rad",
        "wheelset_2_y_m", "wheelset_2_z_m", "wheelset_2_roll_rad", "wheelset_2_pitch_rad", "wheelset_2_yaw_rad",
        "wheelset_3_y_m", "wheelset_3_z_m", "wheelset_3_roll_rad", "wheelset_3_pitch_rad", "wheelset_3_yaw_rad",
        "wheelset_4_y_m", "wheelset_4_z_m", "wheelset_4_roll_rad", "wheelset_4_pitch_rad", "wheelset_4_yaw_rad",
        "rail_w1l_y_m", "rail_w1l_z_m", "rail_w1l_roll_rad", "rail_w1r_y_m", "rail_w1r_z_m", "rail_w1r_roll_rad",
        "rail_w2l_y_m", "rail_w2l_z_m", "rail_w2l_roll_rad", "rail_w2r_y_m", "rail_w2r_z_m", "rail_w2r_roll_rad",
        "rail_w3l_y_m", "rail_w3l_z_m", "rail_w3l_roll_rad", "rail_w3r_y_m", "rail_w3r_z_m", "rail_w3r_roll_rad",
        "rail_w4l_y_m", "rail_w4l_z_m", "rail_w4l_roll_rad", "rail_w4r_y_m", "rail_w4r_z_m", "rail_w4r_roll_rad",
    };
    return i >= 0 && i < MODEL3D_NQ ? names[i] : "?";
}
