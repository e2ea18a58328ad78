/* track_fe.h — the flexible slab track of the 3D model (track = fe): both rails as
 * finite-element beams on discrete fasteners over rigid 5 m slabs on a mortar layer
 * (or bolted to the base), the ground motion entering at the base.
 *
 * RAILS. Euler-Bernoulli beams (vertical and lateral bending, Hermite cubic elements)
 * with St Venant torsion (linear elements). Euler-Bernoulli, not Timoshenko: the 60 kg/m
 * rail's shear deformation and rotary inertia matter near and above its pinned-pinned
 * frequency (~1 kHz on 0.6 m fastener spacing) and the shear resonance; the excitation
 * here is below ~200 Hz (earthquake below 20 Hz, the 2-50 m irregularity band at 300
 * km/h below 42 Hz, the track resonance ~230 Hz), where the bending wavelength (>= 2 m)
 * spans over six rail heights and Timoshenko's correction is below 2 %. Elements are
 * 1 / track_fe_elements_per_fastener of the fastener spacing (even; 2: half of it). DOF per
 * node and rail: v (lateral, y to the left), dv/dx, w (vertical, z up), dw/dx, phi
 * (roll about x), at the rail's centroid. Mass lumped diagonally (HRZ: m' Le / 2 on
 * the translations, m' Le^3 / 78 on the slopes, rho I_p Le / 2 on the roll, I_p =
 * I_v + I_l), so the equations stay M dv/dt = f with M diagonal, as the vehicle's.
 * FASTENERS. One per fastener position, at a node (every second node), as the lumped
 * track's pad (model3d.h): the lateral spring at the rail foot (h_na below the
 * centroid), the vertical pad as two springs of half the vertical stiffness at +-d
 * under the foot, d = w_foot / sqrt(12), so that the pad's roll stiffness is
 * k_v w_foot^2 / 12 (a uniform pad under a rigid foot). The slab's end of each spring is
 * its top surface below the rail foot.
 * SLABS. Rigid bodies (lateral, vertical, roll, pitch, yaw at the centre of mass), tied
 * neither to each other nor to anything but the mortar: a layer under the whole slab
 * base of stiffness and damping per m^2 (2 x 2 Gauss points: exact for the slab's
 * linear kinematics). slab = bolted: the slabs are the base (the test's anchors, and the
 * paper's "earthquake at the bottom of the track slab"). A slab holds
 * round(slab_length / fastener_spacing) fasteners, equally spaced, half a spacing from
 * its ends.
 * THE WINDOW. track_fe_slabs slabs (the mesh coordinate x from 0 at the window's rear
 * end to n_slabs L at its front), free rail ends. Equations relative to the moving
 * ground: M dv/dt = F - K q - C v - M iota a_g - M iota_z a_z, iota 1 on every lateral
 * DOF, iota_z 1 on every vertical one (the rails' w, the slabs' z; a rigid translation
 * of the base leaves the slopes and rolls at zero); the track's
 * own weight is carried by the fasteners' and mortar's preload at q = 0 (the track is
 * linear: both cancel, neither appears). K, C: CSC, one symmetric pattern.
 * Owns: every array in struct track_fe (track_fe_release frees them). No I/O. */
#ifndef RQ_TRACK_FE_H
#define RQ_TRACK_FE_H

#include "kvfile.h"

#define TRACK_FE_NODE_DOF 5     /* v, dv/dx, w, dw/dx, phi */
enum { TRACK_FE_V, TRACK_FE_VX, TRACK_FE_W, TRACK_FE_WX, TRACK_FE_PHI };
#define TRACK_FE_SLAB_DOF 5     /* y, z, roll, pitch, yaw */
/* the fastener spacing run (a slab's length over its whole number of fasteners) against
 * fastener_spacing_m: at most 10 % apart, else bad input (the default 0.63 m on 5 m slabs
 * is 0.625 m, 0.8 %) */
#define TRACK_FE_SPACING_TOLERANCE 0.10

struct track_fe_params {
    double e, nu, rho, area, i_v, i_l, j_t, h_rail, w_foot, h_na;     /* rail (crh-3d.params) */
    double rail_beta;                       /* stiffness-proportional rail damping, s */
    double kfv, cfv, kfl, cfl, a_f;                                   /* fasteners */
    double slab_length, slab_width, slab_thickness, slab_density;
    double mortar_kv, mortar_kl, mortar_c;                            /* per m^2 of slab */
    double n_slabs, elements_per_fastener;
    int mortar;                                                       /* 0 bolted, 1 mortar */
};

struct track_fe {
    int n_slabs, fasteners_per_slab, elements_per_fastener, n_nodes, n_rail_dof, n_dof;
    int slabs_free;                 /* 1 on the mortar (slab DOF), 0 bolted */
    double le_m, spacing_m, slab_length_m, length_m;
    double rail_y_m[2];             /* lateral centroid positions, rail 0 left, 1 right */
    double mass_per_m;
    double *mass;                   /* diagonal [n_dof] */
    double *lateral;                /* iota: 1 on the lateral DOF [n_dof] */
    double *vertical;               /* iota_z: 1 on the vertical DOF [n_dof] */
    int *col_ptr, *row_idx, nnz;    /* K and C share this pattern (diagonal included) */
    double *k, *c;
};

/* The keys of track = fe (crh-3d.params: the rail and fastener keys the lumped track
 * reads, and the slab, mortar and window keys); read whatever the track, so that the
 * file is checked alike. Bad value: FILE:LINE. */
int track_fe_read(const struct kvfile *kv, struct track_fe_params *p);
/* rail_semi_spacing_m: lateral position of the rail centroids from the track centre. */
int track_fe_init(struct track_fe *t, const struct track_fe_params *p, double rail_semi_spacing_m);
void track_fe_release(struct track_fe *t);

int track_fe_dof(const struct track_fe *t, int node, int rail, int c);
int track_fe_slab_dof(const struct track_fe *t, int slab, int c);
/* f = -K q - C v - M iota ag - M iota_z az (f[n_dof], overwritten; ag, az the lateral
 * and vertical ground accelerations, m/s^2). */
void track_fe_forces(const struct track_fe *t, const double *q, const double *v, double ag,
                     double az, double *f);
/* The rail 'rail' at mesh coordinate x (0 <= x <= length_m): lateral, vertical
 * displacement and roll of its centroid, u[3], and their rates ud[3] (may be NULL). */
void track_fe_rail_at(const struct track_fe *t, const double *q, const double *v, int rail,
                      double x, double u[3], double ud[3]);
/* The interpolation of component c (0 lateral, 1 vertical, 2 roll) of rail 'rail' at x:
 * u_c = sum_k w[k] q[dof[k]]; returns the count (4, or 2 for the roll). */
int track_fe_weights(const struct track_fe *t, int rail, double x, int c, int dof[4], double w[4]);
/* Adds to f the generalised nodal forces of a load on rail 'rail' at x: lateral and
 * vertical force at the centroid and roll moment, F[3] = (F_y, F_z, M_x), through the
 * elements' shape functions (the transpose of track_fe_rail_at's interpolation, so the
 * work is the same). */
void track_fe_add_load(const struct track_fe *t, int rail, double x, const double F[3], double *f);

#endif
