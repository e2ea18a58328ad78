/* model2d.c — the 2D cross-section model: layout of bodies, springs and bump stop from
 * the parameters, and the assembly of the equations of motion.
 *
 * Owns: struct model2d (the contact's profiles and tables inside, released through
 * model2d_contact_release). See model2d.h for the DOF layout and conventions. Invariant
 * after model2d_init: every spring end coincides with its partner in the reference, the
 * loaded configuration at the file's heights, where each spring carries its static
 * preload as a force, and both wheels touch (penetration 0): q = 0 balances gravity
 * but for the Hertz approach and the track's lateral and roll deflection.
 *
 * Forces (paper's 2D model, Fig. 4; Table 2 for the suspension, Table 3 for the
 * fasteners): connectors (springs, bump stop: model2d_connector.c), wheel-rail contact
 * (model2d_contact.c), gravity -m g on every vertical DOF, base motion -m a_g(t) on every
 * lateral DOF (equations relative to the ground). The energy is model2d_energy.c's. */
#include "model2d.h"
#include "model2d_connector.h"
#include "model2d_contact.h"
#include "model2d_params.h"
#include "error.h"
#include "job.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- layout ----------------------------------------------------------------------- */

static void set_body(struct model2d *m, int b, double my, double mz, double inertia, double y,
                     double z)
{
    m->mass[3 * b + MODEL2D_Y] = my;
    m->mass[3 * b + MODEL2D_Z] = mz;
    m->mass[3 * b + MODEL2D_PHI] = inertia;
    m->weight[3 * b + MODEL2D_Z] = mz * RQ_G_M_S2;
    m->cg_ref[b][0] = y;
    m->cg_ref[b][1] = z;
}

/* A spring between global point (py, pz) of body a and of body b (b = -1: ground),
 * carrying the vertical preload f0z (N, on end a; -f0z on end b) in the reference. */
static void add_spring(struct model2d *m, int a, int b, double py, double pz, double ky,
                       double kz, double cy, double cz, double f0z)
{
    struct model2d_spring *s = &m->springs[m->n_springs++];
    s->a = a;
    s->b = b;
    s->ra[0] = py - m->cg_ref[a][0];
    s->ra[1] = pz - m->cg_ref[a][1];
    s->rb[0] = b >= 0 ? py - m->cg_ref[b][0] : py;
    s->rb[1] = b >= 0 ? pz - m->cg_ref[b][1] : pz;
    s->k[0] = ky;
    s->k[1] = kz;
    s->c[0] = m->dampers ? cy : 0.0;
    s->c[1] = m->dampers ? cz : 0.0;
    s->f0[0] = 0.0;     /* no lateral preload: the section is symmetric at rest */
    s->f0[1] = f0z;
}

/* Beam on elastic foundation: effective fasteners and Ritz masses (model2d.h). */
static void track_derive(const struct model2d_params *p, struct model2d_track *t)
{
    double mass_per_m = p->rho * p->area;
    t->beta_vertical_per_m = pow(p->kfv / p->a_f / (4.0 * p->e_rail * p->i_v), 0.25);
    t->beta_lateral_per_m = pow(p->kfl / p->a_f / (4.0 * p->e_rail * p->i_l), 0.25);
    double shear = p->e_rail / (2.0 * (1.0 + p->nu_rail));
    /* a uniform pad under a rigid foot of width w: roll stiffness k w^2 / 12 */
    double k_roll = p->kfv * p->w_foot * p->w_foot / 12.0;
    t->alpha_torsion_per_m = sqrt(k_roll / p->a_f / (shear * p->j_t));
    t->fasteners_vertical = 2.0 / (t->beta_vertical_per_m * p->a_f);
    t->fasteners_lateral = 2.0 / (t->beta_lateral_per_m * p->a_f);
    t->fasteners_torsion = 2.0 / (t->alpha_torsion_per_m * p->a_f);
    t->rail_mass_vertical_kg = 1.5 * mass_per_m / t->beta_vertical_per_m;
    t->rail_mass_lateral_kg = 1.5 * mass_per_m / t->beta_lateral_per_m;
    t->rail_roll_inertia_kg_m2 = p->rho * (p->i_v + p->i_l) / t->alpha_torsion_per_m;
    /* two vertical springs of n_v k / 2 at +-d give the torsional n_t k w^2 / 12 */
    t->pad_spring_half_spacing_m =
        p->w_foot / sqrt(12.0) * sqrt(t->fasteners_torsion / t->fasteners_vertical);
}

static void build_track(struct model2d *m, const struct model2d_params *p)
{
    const struct model2d_track *t = &m->track;
    double nw = p->n_w, d = t->pad_spring_half_spacing_m;
    double foot = -p->h_rail;                       /* rail foot bottom, z */
    int slab = m->slab == MODEL2D_SLAB_MORTAR ? MODEL2D_SLAB : -1;
    double carried = m->vehicle_weight_n;       /* by the slab: vehicle and rails */
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        int r = MODEL2D_RAIL_L + w;
        double y = w == MODEL2D_LEFT ? m->rail_semi_spacing_m : -m->rail_semi_spacing_m;
        set_body(m, r, nw * t->rail_mass_lateral_kg, nw * t->rail_mass_vertical_kg,
                 nw * t->rail_roll_inertia_kg_m2, y, -(p->h_rail - p->h_na));
        add_spring(m, r, slab, y, foot, nw * t->fasteners_lateral * p->kfl, 0,
                   nw * t->fasteners_lateral * p->cfl, 0, 0);
        /* each pad spring carries half of the rail's weight and of its wheel's load */
        double f0 = 0.5 * (0.5 * m->vehicle_weight_n + m->weight[3 * r + MODEL2D_Z]);
        for (int side = -1; side <= 1; side += 2)
            add_spring(m, r, slab, y + side * d, foot, 0, 0.5 * nw * t->fasteners_vertical * p->kfv,
                       0, 0.5 * nw * t->fasteners_vertical * p->cfv, f0);
        carried += m->weight[3 * r + MODEL2D_Z];
    }
    if (slab < 0)
        return;
    /* the slab on a mortar layer over its whole area; uniform support in roll ->
     * two springs at +-w / sqrt(12) */
    double area = p->w_s * p->l_s, zb = foot - p->t_s;
    double e = p->w_s / sqrt(12.0);
    double f0 = 0.5 * (carried + m->weight[3 * MODEL2D_SLAB + MODEL2D_Z]);
    add_spring(m, MODEL2D_SLAB, -1, 0, zb, p->kml * area, 0, p->cm * area, 0, 0);
    add_spring(m, MODEL2D_SLAB, -1, -e, zb, 0, 0.5 * p->kmv * area, 0, 0.5 * p->cm * area, f0);
    add_spring(m, MODEL2D_SLAB, -1, e, zb, 0, 0.5 * p->kmv * area, 0, 0.5 * p->cm * area, f0);
}

static void build_vehicle(struct model2d *m, const struct model2d_params *p)
{
    double nw = p->n_w;
    set_body(m, MODEL2D_CAR, p->m_c, p->m_c, p->i_c, 0, p->h_c);
    set_body(m, MODEL2D_BOGIE, p->m_b, p->m_b, p->i_b, 0, p->h_b);
    set_body(m, MODEL2D_WHEELSET, nw * p->m_w, nw * p->m_w, nw * p->i_w, 0, p->r0);
    /* preloads of the load path: each air spring carries half the car body, each
     * (lumped) axle-box spring half of car body and bogie */
    double w_car = m->weight[3 * MODEL2D_CAR + MODEL2D_Z];
    double w_bogie = m->weight[3 * MODEL2D_BOGIE + MODEL2D_Z];
    for (int side = -1; side <= 1; side += 2) {
        add_spring(m, MODEL2D_CAR, MODEL2D_BOGIE, side * p->bs, p->hs, p->ksy, p->ksz, p->csy,
                   p->csz, 0.5 * w_car);
        add_spring(m, MODEL2D_BOGIE, MODEL2D_WHEELSET, side * p->bp, p->hp, nw * p->kpy,
                   nw * p->kpz, nw * p->cpy, nw * p->cpz, 0.5 * (w_car + w_bogie));
    }
    m->stop_ra[0] = 0;
    m->stop_ra[1] = p->hstop - p->h_c;
    m->stop_rb[0] = 0;
    m->stop_rb[1] = p->hstop - p->h_b;
    m->stop_clearance_m = p->stop_c;
    m->stop_k_n_per_m = p->stop_k;
    m->stop_k3_n_per_m3 = p->stop_k3;
    m->stop_c_ns_per_m = m->dampers ? p->stop_c_v : 0.0;
}

const char *const model2d_slab_names[2] = {"bolted", "mortar"};   /* enum model2d_slab */
/* the word names the stop's material (its numbers are the file's); none: no stop */
const char *const model2d_stop_names[3] = {"rubber", "steel", "none"};

int model2d_init(struct model2d *m, const struct kvfile *kv, const struct model2d_options *opt)
{
    struct model2d_params p;
    const char *name = "";
    int rc;
    memset(m, 0, sizeof *m);
    if ((rc = model2d_params_read(kv, &p)) < 0)
        return rc;
    int slab;
    if ((rc = kvfile_get_choice(kv, "slab", opt ? opt->slab : NULL, model2d_slab_names, 2, &slab)) < 0)
        return rc;
    m->slab = (enum model2d_slab)slab;
    int stop;
    if ((rc = kvfile_get_choice(kv, "bump_stop", opt ? opt->bump_stop : NULL, model2d_stop_names, 3,
                                &stop)) < 0)
        return rc;
    m->stop_present = stop != 2;
    kvfile_get_string(kv, "name", &name, 0);
    snprintf(m->name, sizeof m->name, "%s", name);
    m->friction = opt && opt->friction == 0 ? 0 : 1;
    m->dampers = opt && opt->dampers == 0 ? 0 : 1;
    m->n_w = p.n_w;
    m->n_bodies = m->slab == MODEL2D_SLAB_MORTAR ? 6 : 5;
    m->nq = 3 * m->n_bodies;
    m->ny = 2 * m->nq + MODEL2D_CONTACTS;
    m->wheel_radius_m = p.r0;
    m->vehicle_weight_n = RQ_G_M_S2 * (p.m_c + p.m_b + p.n_w * p.m_w);
    track_derive(&p, &m->track);
    build_vehicle(m, &p);
    if ((rc = model2d_contact_init(m, &p, kv, opt)) < 0) {
        model2d_release(m);
        return rc;
    }
    if (m->slab == MODEL2D_SLAB_MORTAR)
        set_body(m, MODEL2D_SLAB, p.m_s, p.m_s, p.m_s * (p.w_s * p.w_s + p.t_s * p.t_s) / 12.0,
                 0, -p.h_rail - 0.5 * p.t_s);
    build_track(m, &p);
    m->static_wheel_load_n = NAN;
    return RQ_OK;
}

void model2d_release(struct model2d *m)
{
    model2d_contact_release(m);
}

/* ---- equations of motion ------------------------------------------------------------ */

void model2d_pose_init(struct model2d_pose *p, const struct model2d *m, const double *q,
                       const double *v)
{
    p->q = q;
    p->v = v;
    for (int b = 0; b < m->n_bodies; b++) {
        p->rot[b][0] = cos(q[3 * b + MODEL2D_PHI]);
        p->rot[b][1] = sin(q[3 * b + MODEL2D_PHI]);
    }
}

int model2d_forces(const struct model2d *m, const double *y, double ag, double *f, double *zdot,
                   struct model2d_wheel wheels[MODEL2D_WHEELS])
{
    const double *z = y + 2 * m->nq;
    struct model2d_pose p;
    int clamped = 0;
    model2d_pose_init(&p, m, y, y + m->nq);
    for (int i = 0; i < m->nq; i++)
        f[i] = -m->weight[i];
    for (int b = 0; b < m->n_bodies; b++)
        f[3 * b] -= m->mass[3 * b] * ag;
    model2d_connector_forces(m, &p, f);
    for (int w = 0; w < MODEL2D_WHEELS; w++)
        clamped |= model2d_contact_force(m, w, &p, z + MODEL2D_ZONES * w, f,
                                         zdot + MODEL2D_ZONES * w, wheels ? &wheels[w] : NULL);
    return clamped;
}

int model2d_eval(const struct model2d *m, double t, const double *y, double *ydot,
                 struct model2d_wheel wheels[MODEL2D_WHEELS])
{
    double f[MODEL2D_MAX_DOF], zdot[MODEL2D_CONTACTS];
    double ag = m->ground ? record_accel_at(m->ground, t) : 0.0;
    int rc = model2d_forces(m, y, ag, f, zdot, wheels);
    /* the vertical base motion: -m a_z on every vertical DOF (0 without one) */
    double az = record_accel_scaled_at(m->ground_z, m->ground_z_factor, t);
    for (int b = 0; b < m->n_bodies; b++)
        f[3 * b + MODEL2D_Z] -= m->mass[3 * b + MODEL2D_Z] * az;
    if (ydot) {
        int nq = m->nq;
        for (int i = 0; i < nq; i++) {
            ydot[i] = y[nq + i];
            ydot[nq + i] = f[i] / m->mass[i];
        }
        for (int c = 0; c < MODEL2D_CONTACTS; c++)
            ydot[2 * nq + c] = zdot[c];
    }
    return rc;
}

int model2d_observe(const struct model2d *m, const double *y, struct model2d_observation *o)
{
    double f[MODEL2D_MAX_DOF] = {0}, zdot[MODEL2D_ZONES];   /* scratch: not wanted here */
    struct model2d_pose p;
    int clamped = 0;
    model2d_pose_init(&p, m, y, y + m->nq);
    double contact = 0;
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        clamped |= model2d_contact_force(m, w, &p, y + 2 * m->nq + MODEL2D_ZONES * w, f, zdot,
                                         &o->wheels[w]);
        contact += o->wheels[w].energy_j;
    }
    /* summed as model2d_energy does, so the two agree to the last bit */
    o->energy_j = model2d_energy_kinetic_gravity(m, y) + model2d_connector_energy(m, &p) + contact;
    double travel;
    o->stop_force_n = model2d_connector_stop_force(m, &p, &travel);
    o->stop_travel_m = m->stop_present ? travel : -1.0;
    return clamped;
}

void model2d_events(const struct model2d *m, const double *y, double g[MODEL2D_EVENTS])
{
    struct model2d_pose p;
    model2d_pose_init(&p, m, y, y + m->nq);
    model2d_contact_events(m, &p, g);
    double sign, ra[2], rb[2];
    g[MODEL2D_CONTACTS] = m->stop_present ? model2d_connector_stop_travel(m, &p, &sign, NULL, ra, rb)
                                          : -1.0;
}

/* ---- Jacobian structure, scales, names ---------------------------------------------- */

void model2d_pattern(const struct model2d *m, int *col_ptr, int *row_idx, int *nnz)
{
    int nq = m->nq, ny = m->ny;
    unsigned char link[MODEL2D_BODY_MAX][MODEL2D_BODY_MAX] = {{0}};
    unsigned char dep[MODEL2D_MAX_STATE][MODEL2D_MAX_STATE] = {{0}};   /* [row][col] */
    for (int b = 0; b < m->n_bodies; b++)
        link[b][b] = 1;
    for (int i = 0; i < m->n_springs; i++)
        if (m->springs[i].b >= 0)
            link[m->springs[i].a][m->springs[i].b] = link[m->springs[i].b][m->springs[i].a] = 1;
    link[MODEL2D_CAR][MODEL2D_BOGIE] = link[MODEL2D_BOGIE][MODEL2D_CAR] = 1;
    for (int w = 0; w < MODEL2D_WHEELS; w++) {
        int r = MODEL2D_RAIL_L + w;
        link[MODEL2D_WHEELSET][r] = link[r][MODEL2D_WHEELSET] = 1;
    }
    for (int i = 0; i < ny; i++)
        dep[i][i] = 1;
    for (int i = 0; i < nq; i++)
        dep[i][nq + i] = 1;                         /* dq/dt = v */
    for (int a = 0; a < m->n_bodies; a++)
        for (int b = 0; b < m->n_bodies; b++)
            if (link[a][b])
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++) {
                        dep[nq + 3 * a + i][3 * b + j] = 1;
                        dep[nq + 3 * a + i][nq + 3 * b + j] = 1;
                    }
    for (int c = 0; c < MODEL2D_CONTACTS; c++) {
        int zr = 2 * nq + c, bodies[2] = {MODEL2D_WHEELSET, MODEL2D_RAIL_L + c / MODEL2D_ZONES};
        for (int k = 0; k < 2; k++)
            for (int i = 0; i < 3; i++) {
                int dof = 3 * bodies[k] + i;
                dep[nq + dof][zr] = 1;              /* tangential force on both bodies */
                dep[zr][dof] = dep[zr][nq + dof] = 1;   /* bristle rate from the slip */
            }
    }
    int count = 0;
    for (int j = 0; j < ny; j++) {
        col_ptr[j] = count;
        for (int i = 0; i < ny; i++)
            if (dep[i][j])
                row_idx[count++] = i;
    }
    col_ptr[ny] = count;
    *nnz = count;
}

/* Absolute tolerances: atol (m) on displacements; a roll angle gets atol / lever, the
 * lever being the body's half width where the angle becomes a displacement (car body and
 * bogie at the springs ~1 m, wheelset at the contact 0.75 m, rail head 0.1 m above the
 * rail's centre of mass, slab 1.25 m); velocities atol_v = TOL_RATE_PER_S * atol_q,
 * i.e. motion up to ~160 Hz (the wheelset's roll and bounce on the rails, 70-170 Hz)
 * is controlled alike in velocity and displacement; stiffer modes (contact, rails) in
 * displacement, which sets the forces. Bristles (~1e-5 m for ~1e4 N) get 1e-2 atol. */
#define TOL_RATE_PER_S 1000.0
void model2d_scales(const struct model2d *m, double atol, double *atol_vec, double *typical)
{
    static const double lever_m[MODEL2D_BODY_MAX] = {1.0, 1.0, 0.75, 0.1, 0.1, 1.25};
    int nq = m->nq;
    for (int i = 0; i < nq; i++) {
        double a = i % 3 == MODEL2D_PHI ? atol / lever_m[i / 3] : atol;
        atol_vec[i] = a;
        atol_vec[nq + i] = TOL_RATE_PER_S * a;
        typical[i] = 1e-3;
        typical[nq + i] = 1e-2;
    }
    for (int c = 0; c < MODEL2D_CONTACTS; c++) {
        atol_vec[2 * nq + c] = 1e-2 * atol;
        typical[2 * nq + c] = 1e-6;
    }
}

const char *model2d_dof_name(const struct model2d *m, int i)
{
    static const char *const names[MODEL2D_MAX_DOF] = {
        "car_y_m", "car_z_m", "car_roll_rad", "bogie_y_m", "bogie_z_m", "bogie_roll_rad",
        "wheelset_y_m", "wheelset_z_m", "wheelset_roll_rad", "rail_l_y_m", "rail_l_z_m",
        "rail_l_roll_rad", "rail_r_y_m", "rail_r_z_m", "rail_r_roll_rad", "slab_y_m",
        "slab_z_m", "slab_roll_rad",
    };
    return i >= 0 && i < m->nq ? names[i] : "?";
}
