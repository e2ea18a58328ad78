/* model3d.h — the 3D vehicle-track model (States A and B, smooth-track checks), after
 * the paper's Table 5 full car.
 *
 * TRACK MODELS IMPLEMENTED (params key 'track', job key 'track'):
 *   rigid   both rails fixed to the ground, moving with the base excitation; the
 *           irregularities (irregularity.h) are prescribed rail displacements under
 *           each wheel at x = x0 + V t + x_wheelset.
 *   lumped  the same prescribed geometry on a flexible rail: under each wheel the rail
 *           is condensed, as in the 2D model (model2d.h, models/README.md), to one rigid
 *           rail section with lateral, vertical and roll DOF at the rail's centroid:
 *           Hetenyi's beam on elastic foundation (beta = (k / (4 EI a))^{1/4}) gives the
 *           lateral and vertical effective masses 3 m' / (2 beta) on 2 / (beta a)
 *           fasteners; St Venant torsion on the pads' roll stiffness k w^2 / 12 gives
 *           alpha = (k_r / (a G J))^{1/2}, 2 / (alpha a) fasteners in roll and the Ritz
 *           inertia rho I_p / alpha; the pad is two vertical springs at +-d under the
 *           foot chosen to give that roll stiffness, the lateral fastener acts at the
 *           foot, the wheel loads the head top. The section travels with the wheel. This
 *           is the point receptance of the beam at low frequency, not a finite-element
 *           rail: no wave propagation along the rail, no coupling between the wheels
 *           through the rail, and the fastener spacing does not pass under the wheel (no
 *           parametric excitation). The slab is fixed to the ground (bolted).
 *   fe      the finite-element rails on discrete fasteners over slabs on mortar of
 *           DESIGN.md (track_fe.h), coupled through the rail sections at the wheels,
 *           which then hold only the contact's force (model3d_fe.h: the coupled state,
 *           the moving window, the Jacobian).
 *
 * Bodies: car body, two bogie frames, four wheelsets; each with lateral y (to the
 * LEFT), vertical z (UP), roll phi (about the forward x axis), pitch beta (about y)
 * and yaw psi (about z): the vehicle's 35 DOF, DOF 5 b + k in the order below,
 * followed by the 24 rail DOF (rail under wheel w, body MODEL3D_RAIL_BODY(w): y, z,
 * roll at MODEL3D_RAIL_DOF(w, 0..2); held at zero on the rigid track). Every DOF is
 * the displacement from the reference configuration relative to the moving ground.
 * The reference is the loaded vehicle at the heights of the params file (the static
 * equilibrium of its design drawing): every suspension connector's two ends coincide
 * there and its static preload (the weight it carries) is a force, not a deflection;
 * the wheels just touch the undeflected rails, so the static solve only adds the Hertz
 * and rail deflections (~0.4 mm, the same for every body). The wheelset's pitch is the
 * perturbation of its spin about the axle (no stiffness: only its rate enters, through
 * the longitudinal creepage).
 *   body 0 car body      x = 0                  secondary: 2 air springs per bogie,
 *   body 1 front bogie   x = +l_c               yaw dampers, lateral bump stop
 *   body 2 rear bogie    x = -l_c
 *   body 3..6 wheelsets  x = +-l_c +- l_w       primary: 2 axle-box springs each
 *   body 7..14 rails     under wheel w          fasteners (lumped track)
 * State y = [q (59), v = dq/dt (59), bristles (32)].
 * Kinematics: exact rigid-body rotation of every attachment point, R = Rz(psi) Ry(beta)
 * Rx(phi) (the wheelset's spin beta excluded: its contact points are not material
 * points), u = t + (R - I) r, du/dt = dt/dt + omega x R r with omega = (phi', beta',
 * psi'), and forces at the rotated points (moments R r x F): with the preloads carried
 * as forces this gives the gravitational roll stiffness of the raised masses (-m g h of
 * the car body over its air springs: 236 against 940 kN m/rad), as in the 2D model.
 * Suspension elements are zero-length Cartesian spring-dampers, as the 2D model's
 * (model2d_connector.c): the deformation d = R_b^T (p_a - p_b) is measured in the frame
 * of body b, the spring's seat (bogie under an air spring, wheelset under an axle box,
 * the ground under a fastener), K and C are diagonal there and the force on end a is
 * F0 - K d - C dd/dt in that frame; the law is frame-indifferent, so a sheared,
 * preloaded spring exerts no net torque: its couple F0 x (p_a - p_b) goes into the seat
 * and the rails carry the whole overturning moment, the lean included. The secondary
 * lateral bump stop of each bogie is the 2D model's damped rubber stop.
 * Wheel-rail contact, per wheel (8): contact.h's two-point table (tread and flange
 * zones) gives the gap and contact angle at the relative lateral displacement; Hertz
 * N = (delta/G)^{3/2} with Zhai's G and Hunt & Crossley's damping (N times 1 + alpha
 * d(delta)/dt: the losses of a steel impact, restitution e = 1 - 2 alpha v / 3, so that
 * the wheelset's 197 Hz bounce on the rigid track, otherwise damped only by the primary
 * (zeta 0.003), does not ring for seconds); the wheel over its rail in the rolled rail's
 * frame with the relative roll, the normal force -N grad(delta) (at the contact point to
 * first order, conservative) and the tangential forces at the contact point, as
 * model2d_contact.c; creep forces from Kalker's linear theory (f11, f22,
 * f23 from the Hertz ellipse at a reference load, scaled by (N/N_ref)^{2/3} and N/N_ref)
 * with Shen-Hedrick-Elkins saturation at mu N; the rolling-radius difference enters
 * through the longitudinal creepage and the contact-angle (gravitational) stiffness
 * through the normal forces; the wheelsets' gyroscopic moments from their spin V / r.
 * Low speed: creepages are slip velocities over V, meaningless at rest. Below
 * creep_blend_low_m_s the tangential forces come from contact.h's elasto-plastic
 * bristle law instead (the 2D model's: two bristles per zone, longitudinal and lateral,
 * stiffness from Mindlin's k_t / k_n at the static load, the resultant capped at mu N),
 * which truly sticks under a load below mu N and slides at mu N; above
 * creep_blend_high_m_s creep alone; between, F = (1 - s) F_bristle + s F_creep with s a
 * smoothstep in V (model3d_creep_weight), continuous in V. The speed is constant in a
 * run; above the band the bristles stay at zero. The irregularity is faded in
 * (smoothstep) over the first irr_ramp_m of track so that the run starts from the
 * smooth-track equilibrium.
 * Left out: the spin moment (f33) and the longitudinal DOF.
 * Equations: M dv/dt = f(t, q, v) with M diagonal, f including gravity and the base
 * excitation -m a_g(t) on every lateral DOF and, with a vertical component (solver.h
 * solver_keys_vertical, as the 2D model's ground_z), -m a_z(t) on every vertical DOF:
 * the vehicle's bodies and wheelsets, the lumped rail sections, and on the FE track its
 * rails and slabs (track_fe.h); the rigid track moves with the base. Root functions (model3d_events) at every
 * zone's contact and bump-stop impact, where solver_3d.c restarts CVODE. The struct is
 * immutable after init except 'ground', 'ground_z', 'ground_z_factor', 'irr',
 * 'speed_m_s', 'x0_m' and 'irr_ramp_m';
 * the physics functions do no I/O and touch no globals.
 * Files: model3d.c (parameters, layout, kinematics, Jacobian pattern), model3d_forces.c
 * (suspension, stops, gravity, gyroscopic moments, model3d_forces / model3d_eval),
 * model3d_contact.c (wheel-rail contact of one wheel), model3d_fe.c and model3d_fe_jac.c
 * (the vehicle on the finite-element track). */
#ifndef RQ_MODEL3D_H
#define RQ_MODEL3D_H

#include "contact.h"
#include "derailment.h"
#include "irregularity.h"
#include "kvfile.h"
#include "record.h"
#include "track_fe.h"

enum { MODEL3D_CAR, MODEL3D_BOGIE_FRONT, MODEL3D_BOGIE_REAR, MODEL3D_WHEELSET_0,
       MODEL3D_BODIES = 7 };
#define MODEL3D_RAIL_BODY(wheel) (MODEL3D_BODIES + (wheel))
#define MODEL3D_ALL_BODIES (MODEL3D_BODIES + MODEL3D_WHEELS)   /* vehicle + rails */
enum { MODEL3D_Y, MODEL3D_Z, MODEL3D_ROLL, MODEL3D_PITCH, MODEL3D_YAW, MODEL3D_DOF_PER_BODY };
#define MODEL3D_VEHICLE_DOF (MODEL3D_DOF_PER_BODY * MODEL3D_BODIES)
#define MODEL3D_RAIL_DOF_PER_WHEEL 3
/* c: 0 y, 1 z, 2 roll of the rail section under wheel 'wheel' */
#define MODEL3D_RAIL_DOF(wheel, c) (MODEL3D_VEHICLE_DOF + MODEL3D_RAIL_DOF_PER_WHEEL * (wheel) + (c))
#define MODEL3D_NQ (MODEL3D_VEHICLE_DOF + MODEL3D_RAIL_DOF_PER_WHEEL * MODEL3D_WHEELS)
/* bristle states (contact.h's elasto-plastic law): wheel, zone (0 tread, 1 flange),
 * direction (0 longitudinal, 1 lateral in the contact plane) */
#define MODEL3D_BRISTLES (MODEL3D_WHEELS * MODEL3D_ZONES * 2)
#define MODEL3D_BRISTLE(wheel, zone, dir) (2 * MODEL3D_NQ + 4 * (wheel) + 2 * (zone) + (dir))
#define MODEL3D_NY (2 * MODEL3D_NQ + MODEL3D_BRISTLES)
#define MODEL3D_WHEELSETS 4
#define MODEL3D_WHEELS (2 * MODEL3D_WHEELSETS)   /* wheel 2 j + side, side 0 = left */
#define MODEL3D_ZONES 2                          /* 0 tread, 1 flange (contact.h) */
#define MODEL3D_MAX_SPRINGS 64

enum model3d_track { MODEL3D_TRACK_RIGID, MODEL3D_TRACK_LUMPED, MODEL3D_TRACK_FE };

/* The words of model3d_options' track (rigid, lumped, fe) and bump_stop. */
extern const char *const model3d_track_names[3];
extern const char *const model3d_stop_names[3];

struct model3d_options {
    const char *track;                                  /* NULL: the params file's */
    struct contact_pair_choice pair;  /* profile pair, tread, relative_roll (contact.h) */
    const char *bump_stop;      /* "rubber" | "steel" (the file's stop) | "none"; NULL: file */
    int dampers;        /* 0: every viscous damper off, 1: on */
    int creep;          /* 0: no tangential forces, 1: Kalker creep */
};

struct model3d_spring {
    int a, b;                   /* body indices; b = -1: ground */
    double ra[3], rb[3];        /* attachment points from the centres of mass (x, y, z) */
    double k[3], c[3];          /* along x, y, z: N/m, N s/m */
    double f0[3];               /* static preload on end a at q = 0 (N, track axes) */
};

struct model3d {
    double mass[MODEL3D_NQ], weight[MODEL3D_NQ];
    double x_body_m[MODEL3D_ALL_BODIES];    /* longitudinal positions from the car centre */
    double y_cg_m[MODEL3D_ALL_BODIES];      /* lateral positions from the track centre */
    double z_cg_m[MODEL3D_ALL_BODIES];      /* reference heights above the rail top */
    struct model3d_spring springs[MODEL3D_MAX_SPRINGS];
    int n_springs, dampers, creep;
    enum model3d_track track;
    /* lumped rail under each wheel (model2d.h's derivation): effective fasteners
     * lateral, vertical, in roll; the head top (contact point) from the centroid */
    double rail_fasteners[3], rail_head_m, rail_pad_half_spacing_m;
    struct track_fe_params fe_params;       /* the keys of track = fe (track_fe.h) */
    /* track = fe (model3d_fe.h): the window, each wheelset's mesh coordinate at t = 0,
     * the track's static stiffness condensed at the 24 rail-section DOF, and the shifts
     * of the window so far (run state) */
    struct track_fe fe;
    double fe_xi0_m[MODEL3D_WHEELSETS];
    double fe_condensed[MODEL3D_WHEELS * MODEL3D_RAIL_DOF_PER_WHEEL * MODEL3D_WHEELS * MODEL3D_RAIL_DOF_PER_WHEEL];
    long fe_shifts;
    /* secondary lateral bump stop, per bogie, a rubber stop beyond its clearance (as the
     * 2D model's): F = max(0, k e + k3 e^3 + c de/dt), pushing only; absent when
     * bump_stop = none */
    double stop_height_m, stop_clearance_m, stop_k_n_per_m, stop_k3_n_per_m3, stop_c_ns_per_m;
    int stop_present;
    /* contact */
    struct profile wheel_profile, rail_profile;
    struct contact_table table;
    struct contact_memo *memo;              /* per wheel, its last lookup (contact.h) */
    struct derailment_limit derail;         /* derailment.h, from the profiles and track */
    double hertz_G, gap_ref_m, radius_ref_m, wheel_radius_m, contact_semi_spacing_m;
    double contact_damping_s_per_m;         /* Hunt-Crossley alpha (0 with dampers off) */
    double mu, n_ref_n, f11_ref_n, f22_ref_n, f23_ref_n_m;
    struct contact_friction friction_law;   /* the bristles, per zone */
    double creep_blend_low_m_s, creep_blend_high_m_s;   /* bristles below, creep above */
    double vehicle_weight_n, static_wheel_load_n;
    /* run */
    double speed_m_s, x0_m;
    double irr_ramp_m;                      /* irregularity faded in over x in [0, this] */
    const struct record *ground;            /* lateral ground acceleration; NULL: none */
    /* vertical ground acceleration (up positive) = ground_z_factor * ground_z(t), m/s^2,
     * on every vertical DOF as -m a_z(t) (NULL: none; model2d.h's) */
    const struct record *ground_z;
    double ground_z_factor;
    const struct irregularity *irr;         /* NULL: smooth track */
};

struct model3d_wheel {
    double ds_m, dz_m, dphi_rad;            /* pair frame of contact.h */
    double vs_m_s;                          /* d(ds)/dt: lateral speed over the rail */
    double q_n, p_n;                        /* on the rail: Q toward the field side, P down */
    double lift_m;                          /* smallest gap while lifted, else 0 */
    double normal_n[MODEL3D_ZONES], angle_rad[MODEL3D_ZONES], delta_m[MODEL3D_ZONES];
    double creep_x_n, creep_t_n;            /* on the wheel, summed over the zones */
    int lifted, flange, sliding, clamped;
    int roll_beyond;                        /* dphi beyond the first order (contact.h) */
    int derailed;                           /* derailment.h's criterion at (ds, dz) */
};

int model3d_init(struct model3d *m, const struct kvfile *params, const struct model3d_options *opt);
void model3d_release(struct model3d *m);
/* Generalised forces at the lateral and vertical ground accelerations ag, az (m/s^2; no
 * mass division, f[MODEL3D_NQ]) and the bristle rates (zdot[MODEL3D_BRISTLES], may be
 * NULL); wheels may be NULL. Returns 1 when a wheel left the contact table, else 0. */
int model3d_forces(const struct model3d *m, double t, const double *y, double ag, double az,
                   double *f, double *zdot, struct model3d_wheel wheels[MODEL3D_WHEELS]);
int model3d_eval(const struct model3d *m, double t, const double *y, double *ydot,
                 struct model3d_wheel wheels[MODEL3D_WHEELS]);

/* Kinematics shared by the model3d files. Point r (from the centre of mass, reference
 * axes) of body b (0 .. MODEL3D_ALL_BODIES - 1; b < 0 the ground): its displacement u,
 * velocity ud and rotated lever arm rr = R r. */
struct model3d_point {
    double u[3], ud[3], rr[3];
};
void model3d_point_motion(const double *q, const double *v, int b, const double r[3],
                          struct model3d_point *p);
/* The velocity of the material point of body b at the rotated lever arm rr (u left 0). */
void model3d_point_velocity(const double *q, const double *v, int b, const double rr[3],
                            struct model3d_point *p);
/* Force F (track axes) at the rotated lever arm rr of body b: generalised forces y, z
 * and the moments rr x F on the body's rotational DOF; a moment M alone. */
void model3d_add_force(double *f, int b, const double rr[3], const double F[3]);
void model3d_add_moment(double *f, int b, const double M[3]);
/* rr = R r (transpose = 0) or R^T r (1) with R body b's rotation (the identity for the
 * ground; the wheelset's spin excluded), and its angular velocity w (spin excluded):
 * the frame of a connector's seat. */
void model3d_rotate(const double *q, int b, const double r[3], double rr[3], int transpose);
/* The same from every body's cos and sin of roll, pitch and yaw, computed once per
 * evaluation (model3d_frames): a connector's ends and seat rotate by them five times. */
struct model3d_frame {
    double c[3], s[3];          /* roll, pitch (0: a wheelset's spin), yaw */
};
void model3d_frames(const double *q, struct model3d_frame fr[MODEL3D_ALL_BODIES]);
void model3d_point_motion_in(const struct model3d_frame fr[MODEL3D_ALL_BODIES], const double *q,
                             const double *v, int b, const double r[3], struct model3d_point *p);
void model3d_rotate_in(const struct model3d_frame fr[MODEL3D_ALL_BODIES], int b, const double r[3],
                       double rr[3], int transpose);
void model3d_angular_velocity(const double *v, int b, double w[3]);
/* Contact of wheel 'wheel' (model3d_contact.c): adds its forces to f (wheelset and, on
 * the lumped track, rail); fr the bodies' frames at q (model3d_frames); z its four
 * bristles, zdot (may be NULL) their rates; o may be NULL. Returns 1 when clamped by
 * the table. */
int model3d_contact_force(const struct model3d *m, const struct model3d_frame *fr, double t,
                          int wheel, const double *q, const double *v, const double *z, double *f,
                          double *zdot, struct model3d_wheel *o);
/* Event functions of wheel 'wheel': the penetration of its tread and flange zones (m;
 * 0 at lift-off, touch-down, flange contact). */
void model3d_contact_events(const struct model3d *m, double t, int wheel, const double *q,
                            const double *v, double g[MODEL3D_ZONES]);
/* Root functions for CVODE: the 16 zone penetrations, then the two bump stops' travel
 * beyond their clearance (m; -1 without a stop). */
#define MODEL3D_EVENTS (MODEL3D_WHEELS * MODEL3D_ZONES + 2)
void model3d_events(const struct model3d *m, double t, const double *y, double g[MODEL3D_EVENTS]);
/* The push of bogie i's bump stop (N, >= 0). */
double model3d_stop_force(const struct model3d *m, int i, const double *y);
/* Weight of the creep law at m->speed_m_s (0: bristles alone, 1: creep alone). */
double model3d_creep_weight(const struct model3d *m);
/* df/dy sparsity in CSC (diagonal included); row_idx holds MODEL3D_NY^2 entries. zero
 * (NULL: not asked), per entry: 1 where the right-hand side does not depend on the column
 * at all, a bogie's accelerations on its wheelsets' rails and bristles, a rail's on its
 * wheelset's bogie (the pattern couples whole groups); the finite-difference Jacobian
 * leaves them out of its colouring (integrator.h, fd_zero). */
void model3d_pattern(int *col_ptr, int *row_idx, int *nnz, unsigned char *zero);
void model3d_scales(double atol, double *atol_vec, double *typical);
const char *model3d_dof_name(int i);     /* e.g. "bogie_front_yaw_rad" */

#endif
