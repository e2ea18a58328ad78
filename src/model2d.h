/* model2d.h — the 2D cross-section vehicle-track model (State C: stationary train,
 * horizontal base motion), after the paper's Fig. 4 and Table 2.
 *
 * Bodies in the lateral-vertical plane, each a rigid body with lateral y (positive to
 * the LEFT), vertical z (positive UP) and roll phi (right-handed about the forward x
 * axis: positive roll lifts the left side). Every DOF is the displacement of the
 * body's centre of mass from the reference configuration relative to the moving
 * ground. The reference is the loaded vehicle at rest, at the heights of the params
 * file (the design drawing's): every connector's two ends coincide there and carry
 * its static preload as a force (the load path: air springs half the car body, axle
 * boxes half of car body and bogie, pads the wheel load and the rail), and the wheels
 * just touch the rails. The static solve (model2d_static.c) then only adds the Hertz
 * approach and the track's deflection under the lateral contact force (~0.1 mm).
 *
 *   body          DOF 3b+0 .. 3b+2     connected to
 *   0 car body    y z phi              bogie: secondary springs/dampers, bump stop
 *   1 bogie       y z phi              wheelset: primary springs/dampers
 *   2 wheelset    y z phi              rails: wheel-rail contact (Hertz + friction)
 *   3 left rail   y z phi              ground or slab: fasteners
 *   4 right rail  y z phi              ground or slab: fasteners
 *   5 slab        y z phi (slab = mortar only)   ground: mortar layer
 *
 * State vector y = [q (nq), v = dq/dt (nq), bristles (4)] with nq = 15 (bolted slab)
 * or 18 (mortar); ny = 2 nq + 4. Each wheel has two contact zones (contact.h's
 * two-point model: tread and flange), each with its Hertz force and its own bristle:
 * bristle 2 w + zone, zone 0 = tread, 1 = flange.
 * Equations (relative to the ground, paper's 2D model): M dv/dt = f(q, v, z, t) with
 * M diagonal (masses and roll inertias about the centres of mass), f the spring,
 * damper, contact and gravity forces and the base excitation -M iota a_g(t) on every
 * lateral DOF. Kinematics of the attachment points are exact rigid-body rotations,
 * so every conservative force derives from a potential (model2d_energy) and the
 * preloaded springs give the gravitational roll stiffness of raised centres of mass.
 * The struct is immutable after model2d_init except 'ground'; the physics functions
 * do no I/O and touch no globals. */
#ifndef RQ_MODEL2D_H
#define RQ_MODEL2D_H

#include "contact.h"
#include "derailment.h"
#include "kvfile.h"
#include "record.h"

#include <stddef.h>

enum model2d_body {
    MODEL2D_CAR, MODEL2D_BOGIE, MODEL2D_WHEELSET, MODEL2D_RAIL_L, MODEL2D_RAIL_R,
    MODEL2D_SLAB, MODEL2D_BODY_MAX
};
enum { MODEL2D_Y = 0, MODEL2D_Z = 1, MODEL2D_PHI = 2 };
enum { MODEL2D_LEFT = 0, MODEL2D_RIGHT = 1, MODEL2D_WHEELS = 2 };
enum { MODEL2D_TREAD = 0, MODEL2D_FLANGE = 1, MODEL2D_ZONES = 2 };
#define MODEL2D_CONTACTS (MODEL2D_WHEELS * MODEL2D_ZONES)
enum model2d_slab { MODEL2D_SLAB_BOLTED, MODEL2D_SLAB_MORTAR };

#define MODEL2D_MAX_DOF (3 * MODEL2D_BODY_MAX)
#define MODEL2D_MAX_STATE (2 * MODEL2D_MAX_DOF + MODEL2D_CONTACTS)
#define MODEL2D_MAX_SPRINGS 24

/* The displacements q and velocities v of one evaluation with the cosine and sine of
 * every body's roll, computed once (model2d_pose_init) for all the connectors and
 * contacts that use them: one cos/sin pair per body instead of one per spring end. */
struct model2d_pose {
    const double *q, *v;
    double rot[MODEL2D_BODY_MAX][2];    /* cos, sin of q[3 b + MODEL2D_PHI] */
};

/* Choices a job may override; NULL / -1 keep the params file's value. */
/* The words of model2d_options' slab and bump_stop, in the order of their enums. */
extern const char *const model2d_slab_names[2];
extern const char *const model2d_stop_names[3];

struct model2d_options {
    const char *slab;           /* "bolted" | "mortar" */
    /* wheel_profile ("cone" or a profile file), rail_profile (a profile file), tread
     * ("coned" | "worn": Zhai's G), relative_roll ("first_order" | "exact") */
    struct contact_pair_choice pair;
    const char *bump_stop;      /* "rubber" | "steel" (the file's stop) | "none" (no stop) */
    int friction;               /* 0: no tangential force (frictionless), 1: on */
    int dampers;                /* 0: every viscous damper off (energy tests), 1: on */
};

/* A zero-length Cartesian spring-damper (the paper's Cartesian connector elements):
 * force on end a = F0 - (K du + C du/dt) with du the displacement of point a relative
 * to point b in track axes from the reference, where they coincide, K = diag(k_y, k_z)
 * and F0 the static preload (the force the spring carries at rest). Body b = -1 is the
 * ground. */
struct model2d_spring {
    int a, b;
    double ra[2], rb[2];        /* attachment points from the centres of mass, m */
    double k[2], c[2];          /* N/m and N s/m along y, z */
    double f0[2];               /* preload on end a, N along y, z (-f0 on end b) */
};

/* Derived track data (beam on elastic foundation, Hetenyi): for a rail with bending
 * stiffness EI on fasteners k every a, beta = (k / (4 EI a))^{1/4}; a point load sees
 * the support stiffness 2 k / (beta a), i.e. 2 / (beta a) fasteners; the Rayleigh-Ritz
 * mass of the static deflection shape e^{-beta|x|}(cos + sin) is 3 m' / (2 beta).
 * Torsion (St Venant GJ on the pads' roll stiffness k_r every a): alpha =
 * sqrt(k_r / (a GJ)), 2 / (alpha a) fasteners, Ritz inertia rho I_p / alpha. */
struct model2d_track {
    double beta_vertical_per_m, beta_lateral_per_m, alpha_torsion_per_m;
    double fasteners_vertical, fasteners_lateral, fasteners_torsion;  /* per wheel */
    double rail_mass_vertical_kg, rail_mass_lateral_kg, rail_roll_inertia_kg_m2;
    double pad_spring_half_spacing_m;   /* vertical pad springs at +-this from the web */
};

struct model2d {
    int nq, ny, n_bodies;
    enum model2d_slab slab;
    int friction, dampers;
    double n_w;                         /* wheelsets lumped in the section */
    double mass[MODEL2D_MAX_DOF];       /* diagonal of M */
    double weight[MODEL2D_MAX_DOF];     /* gravity force on each DOF (N, along z) */
    double cg_ref[MODEL2D_BODY_MAX][2]; /* reference centres of mass (y, z), m */
    struct model2d_spring springs[MODEL2D_MAX_SPRINGS];
    int n_springs;
    /* secondary lateral bump stop, car body to bogie: a rubber stop beyond its clearance,
     * F = max(0, k e + k3 e^3 + c de/dt) (model2d_connector.h); bump_stop = none: absent */
    int stop_present;
    double stop_ra[2], stop_rb[2], stop_clearance_m, stop_k_n_per_m, stop_k3_n_per_m3;
    double stop_c_ns_per_m;
    /* wheel-rail contact: per lumped wheel, n_w real contacts in parallel */
    struct profile wheel_profile, rail_profile;
    struct contact_table table;
    struct contact_memo *memo;              /* per wheel, its last lookup (contact.h) */
    struct contact_track track_geometry;    /* gauge, back-to-back, cant (contact.h) */
    struct derailment_limit derail;         /* the flange over the rail top (derailment.h) */
    struct contact_friction friction_law;   /* per real contact */
    double hertz_G;                         /* m / N^{2/3} */
    double gap_ref_m;                       /* tread gap0 at ds = 0: penetration 0 at q = 0 */
    double wheel_r[MODEL2D_WHEELS][2];      /* tape-circle points from the wheelset cg */
    double rail_r[2];                       /* rail head top centre from the rail cg */
    double wheel_radius_m, contact_semi_spacing_m, rail_semi_spacing_m;
    struct model2d_track track;
    double vehicle_weight_n;                /* car + bogie + wheelsets, N */
    double static_wheel_load_n;             /* per real wheel, set by the static solve */
    char name[64];
    /* excitation: lateral ground acceleration, m/s^2 (NULL: none) */
    const struct record *ground;
    /* vertical ground acceleration (up positive) = ground_z_factor * ground_z(t), m/s^2,
     * on every vertical DOF as -m a_z(t) (NULL: none) */
    const struct record *ground_z;
    double ground_z_factor;
};

/* Per lumped wheel outputs, forces per REAL wheel (divided by n_w), in the frame of
 * contact.h: Q toward the field side (= toward the flange, the climbing direction),
 * P downward on the rail; Q and P are the sums over the two zones. */
struct model2d_wheel {
    double ds_m, dz_m, dphi_rad;    /* relative displacements (contact.h) */
    double q_n, p_n;                /* Q and P */
    double lift_m;                  /* smallest vertical gap when lifted, else 0 */
    /* per zone (MODEL2D_TREAD, MODEL2D_FLANGE) */
    double delta_m[MODEL2D_ZONES];  /* normal penetration; <= 0: open */
    double angle_rad[MODEL2D_ZONES];
    double normal_n[MODEL2D_ZONES], tangential_n[MODEL2D_ZONES];  /* T on the rail */
    double slip_m_s[MODEL2D_ZONES], bristle_rate_m_s[MODEL2D_ZONES];
    int lifted;                     /* both zones open */
    int sliding;                    /* a loaded zone's bristle no longer follows the slip */
    int flange;                     /* the flange zone is loaded */
    int clamped;                    /* outside the contact table */
    int roll_beyond;                /* dphi beyond the table's first order (contact.h) */
    int derailed;                   /* the flange over the rail top, lifted (derailment.h) */
    double energy_j;                /* the contact's Hertz and bristle energy (J) */
};

/* Reads the params file (kv) and opt; builds profiles, contact table and DOF layout.
 * Errors name the params file and line. */
int model2d_init(struct model2d *m, const struct kvfile *params, const struct model2d_options *opt);
void model2d_release(struct model2d *m);

/* ydot = f(t, y) (ydot may be NULL); wheels (may be NULL) receives the contact state.
 * Returns 0; 1 when a wheel left the contact table (clamped geometry). */
int model2d_eval(const struct model2d *m, double t, const double *y, double *ydot,
                 struct model2d_wheel wheels[MODEL2D_WHEELS]);
/* Generalised forces f(q, v, z) at ground acceleration ag (N, N m); no mass division. */
int model2d_forces(const struct model2d *m, const double *y, double ag, double *f,
                   double *zdot, struct model2d_wheel wheels[MODEL2D_WHEELS]);
/* What the run samples at the index grid, without the spring forces and accelerations
 * an evaluation computes: model2d_eval's wheels and return value, model2d_energy, the
 * bump stop's travel g[MODEL2D_CONTACTS] of model2d_events and its force, each equal to
 * the last bit to what those functions give, from one contact evaluation per wheel. */
struct model2d_observation {
    struct model2d_wheel wheels[MODEL2D_WHEELS];
    double energy_j, stop_travel_m, stop_force_n;
};
int model2d_observe(const struct model2d *m, const double *y, struct model2d_observation *o);
/* The pose of displacements q and velocities v: the rolls' cos and sin. */
void model2d_pose_init(struct model2d_pose *p, const struct model2d *m, const double *q,
                       const double *v);
/* The contact and stop event functions (the 2D run finds no roots of them: it never
 * restarts at an event; the observation is checked against them): g[2 w + zone] = penetration of wheel w's tread /
 * flange zone (m; 0 at lift-off, touch-down and flange contact), g[4] = bump-stop
 * travel beyond the clearance (m; 0 at impact and release; -1 without a stop). */
#define MODEL2D_EVENTS 5
void model2d_events(const struct model2d *m, const double *y, double g[MODEL2D_EVENTS]);
/* Total mechanical energy relative to the reference: kinetic + springs + bump stop +
 * Hertz + bristles + gravity (J). Conserved when dampers and friction are off and
 * there is no base motion. */
double model2d_energy(const struct model2d *m, const double *y);
/* Its kinetic and gravitational part (J). */
double model2d_energy_kinetic_gravity(const struct model2d *m, const double *y);
/* Sparsity of df/dy in CSC (diagonal included): col_ptr[ny + 1], row_idx[*nnz];
 * row_idx must hold ny * ny entries. */
void model2d_pattern(const struct model2d *m, int *col_ptr, int *row_idx, int *nnz);
/* Typical magnitudes and absolute tolerances per state (displacement tolerance atol). */
void model2d_scales(const struct model2d *m, double atol, double *atol_vec, double *typical);
/* Name of DOF i (0 <= i < nq), e.g. "car_y_m". */
const char *model2d_dof_name(const struct model2d *m, int i);

#endif
