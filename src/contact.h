/* contact.h — wheel-rail contact: geometry tables and force laws.
 *
 * Geometry (precomputed once per profile pair, as industry codes do): for relative
 * lateral displacement ds = s_wheel - s_rail (profile frame of profile.h: positive
 * toward the field side, so ds > 0 closes the flange gap) and relative roll dphi, the
 * table gives the vertical gap at zero relative vertical displacement, the contact
 * angle and the contact point. In the model, with dz = z_wheel_ref - z_rail_ref (up
 * positive), the normal penetration is  delta = -(gap0 + dz) * cos(angle)  and the
 * wheel is lifted when delta <= 0.
 * Force laws: Hertz normal force N = (delta / G)^{3/2} (Zhai, Vehicle-track coupled
 * dynamics, eq. for the wheel-rail normal force; G from Zhai's fit to the wheel radius);
 * tangential force by an elasto-plastic bristle (penalty) law capped by Coulomb friction
 * mu N, which truly sticks below mu N (no drift) and slides at mu N.
 * Forces on the RAIL in track axes: Q (lateral, positive toward the field side =
 * flange-climbing direction) and P (vertical, positive downward):
 *   P = N cos(angle) - T sin(angle),   Q = N sin(angle) + T cos(angle),
 * with angle > 0 when the normal force on the rail has a field-side component (tread
 * of a coned wheel: small positive; flange contact: large positive).
 *
 * Exact meaning of the table coordinates (one wheel-rail pair; the other pair is its
 * mirror image, and both use the SAME table):
 *   ds    lateral displacement of the wheel's tape-circle point relative to the rail's
 *         profile origin, minus its value in the nominal centred position (wheelset
 *         centred in the track, struct contact_track). ds = 0: centred; ds > 0: this
 *         wheel's flange approaches its rail. For the pair whose field side is the
 *         +y direction of the track frame, ds = y_wheel - y_rail; for the other pair
 *         ds = -(y_wheel - y_rail), where y_wheel is the lateral position of that
 *         wheel's tape-circle point (wheelset lateral plus roll lever) and y_rail that
 *         of the rail head, both measured from their centred positions.
 *   dphi  roll of the wheel profile relative to the rail, about the tape-circle point,
 *         counter-clockwise in the pair frame (s toward the field side, z up): dphi > 0
 *         raises the wheel's field side. For the pair whose field side is +y (z up,
 *         roll positive from +y toward +z) dphi = phi_wheelset - phi_rail; for
 *         the other pair dphi = -(phi_wheelset - phi_rail).
 *   gap0  vertical distance, at dz = 0, from the rail surface up to the wheel surface
 *         at the closest point: the wheel's tape-circle point and the rail's profile
 *         origin (top of the crown, before cant) at the same height is dz = 0. Same sign
 *         rule for both wheels (each pair has z up).
 *   angle in the pair frame; a positive angle pushes that rail toward its own field
 *         side. In track y, the lateral force on the rail whose field side is +y is
 *         +Q, on the other rail -Q; P is downward on both.
 * Two-point contact. Besides the main fields (the closest point) a lookup returns:
 *   second  the lowest local minimum of the gap other than the global one: a separate
 *           contact (the flange while the tread carries the load, or the tread while
 *           the flange does), or none (gap0 = CONTACT_NO_POINT_GAP_M). A TWO-POINT
 *           MODEL APPLIES ONE HERTZ FORCE AT THE MAIN FIELDS AND ONE AT second, each
 *           with its own gap0 and angle (multi-Hertzian contact: J. P. Pascal, G.
 *           Sauvage, "The available methods to calculate the wheel/rail forces in non
 *           Hertzian contact patches and rail damaging", Vehicle System Dynamics 22
 *           (1993) 263-275): the sum stays continuous where the two exchange roles
 *           (equal gaps). A one-point model uses the main fields only.
 *   tread, flange  the same two points as labels: the main point is flange from
 *           contact_track.flange_zone_rad (45 degrees) up and tread below it, the
 *           second point takes the other label (so summing Hertz forces over tread
 *           and flange is summing over main and second). The labels swap where main
 *           and second exchange; a model that keeps a state per contact (the 2D
 *           bristles) keys it on each point's own angle instead (model2d_contact.c).
 *   Fade-in of second: a minimum is born (or dies) with a gap ridge of zero height
 *           between it and the main point, where a Hertz force would switch on at a
 *           finite penetration. While the ridge (above the second point) is lower than
 *           CONTACT_RIDGE_M the second gap is raised by CONTACT_RIDGE_M (1 - r)^2 / r,
 *           r = ridge / CONTACT_RIDGE_M: C1 at r = 1 and unbounded at birth (capped at
 *           1 mm), so a new contact enters with no force at any load (the earlier
 *           linear fade, CONTACT_RIDGE_M - ridge, reached only 0.5 mm at birth and had a
 *           kink at r = 1). The same fade, CONTACT_ZONE_FADE_M high, with r = |angle -
 *           flange_zone_rad| / CONTACT_ZONE_FADE_RAD keeps a second point unloaded
 *           while it crosses the flange-zone angle, where a friction state keyed on it
 *           changes hands. In the lookup a cell corner without a second point stands
 *           in as one CONTACT_FILL_GAP_M above the main point, so a point born or dying
 *           between two nodes enters or leaves within the cell, its force continuous.
 *   Why CONTACT_RIDGE_M stays 0.5 mm. S1002 on 60E1 has two minima on the tread, the
 *           crown and the gauge shoulder 10 mm apart, the shoulder 20-60 um above the
 *           crown behind a ridge of ~13 um: under the 61 um static approach one
 *           conformal patch, which two Hertz contacts sharing the load would describe
 *           better than the crown alone. With a 10 um scale they do share it, but the
 *           2D model's free vibration (check V3) then loses 5e-3 of its energy to BDF
 *           error at rtol 1e-9 (the C1 table's curvature through the sharing), against
 *           1e-6 with 0.5 mm, which holds the shoulder 0.45 mm off: the contact stays
 *           the closest point, and the crown-to-shoulder transition a jump smoothed
 *           over one table cell. A conformal-patch (distributed) normal law would be
 *           the sound cure. */
#ifndef RQ_CONTACT_H
#define RQ_CONTACT_H

#include "profile.h"

/* One contact point; the same fields, in the same order, as the head of struct
 * contact_geometry (main_point() in contact_table.c copies one to the other).
 *   x_m, z_m        the contact point on the rail in the pair frame: from the rail
 *                   profile origin, s toward the field side, z up, cant included
 *                   (the point where the forces act; on the wheel it lies at
 *                   (x_m - offset_m - ds, z_m + gap0) from the tape-circle point);
 *   cos_angle       C(ds, dphi), the cosine of the contact angle interpolated C1 in
 *                   both directions (the normal-force law needs a C1 penetration
 *                   delta = -(gap0 + dz) C, see model2d), with its derivatives;
 *   dgap0_ddphi     d gap0 / d dphi: at a node the envelope theorem gives the moment
 *                   arm of a vertical force about the tape-circle point,
 *                   X + Z z_r'(x) with (X, Z) the contact point from the tape circle. */
struct contact_point {
    double gap0_m, angle_rad, s_rail_m, z_rail_m, radius_m, dgap0_dds, dangle_dds;
    double dgap0_ddphi, x_m, z_m, cos_angle, dcos_dds, dcos_ddphi;
};

/* gap0 of a point that does not exist (m): far beyond any wheel-rail approach. */
#define CONTACT_NO_POINT_GAP_M 1.0
/* Ridge height (m) below which a newborn second gap minimum is faded in, and the
 * angle (rad) from the flange-zone angle over which one crossing it is (above). */
#define CONTACT_RIDGE_M 0.5e-3
#define CONTACT_ZONE_FADE_RAD 0.05
#define CONTACT_ZONE_FADE_M 1e-3
/* Gap (m) above the main point at which a cell corner without a second point stands
 * in for one in the lookup (far beyond any approach: no force there). */
#define CONTACT_FILL_GAP_M 1e-3

/* Node data of one point in a table cell for the bicubic gap0: its cross derivative.
 * (In the cells the derivative fields of struct contact_point are node slopes.) */
struct contact_node {
    double d2gap0_dds_ddphi;
};

/* The valley law (valley_law in a model's params file) of a lookup with gap profiles
 * (contact_roll.h) where two valleys of the gap lie either side of a ridge:
 *   gap      the main point is the smooth minimum of their vertical gaps, its angle
 *            and cosine mixed with the same weights (contact_roll.c, choose), and the
 *            second the farther valley, faded. Where the two valleys' angles differ
 *            (the flange root and flank, 0.86 and 1.16 rad) and the wheel overlaps the
 *            rail by (gap0 + dz) of hundreds of um, the term (gap0 + dz) grad C of
 *            grad delta becomes hundreds of times the normal force over the
 *            micrometres of the passage: MN of lateral force (models/README.md).
 *   overlap  with the wheel's dz known (contact_table_lookup_at), each valley's point
 *            moves to the largest normal overlap n(x) = -(G(x) + dz) C(x) in its basin
 *            (C the cosine of the rail's slope; the basin the samples where the wheel
 *            overlaps the rail, up to the ridge between the valleys: contact_roll.c,
 *            overlap_point_of), and its C slope is dropped: there the envelope theorem
 *            makes -G_s C, -C, -G_p C the gradient of the penetration n (the rail's
 *            normal where the wheel's slope meets the rail's, as at a small overlap;
 *            tilted by their difference at a large one). The main point's penetration is the smooth maximum of the
 *            two valleys', the second's their smooth minimum less its fade, the other
 *            fields mixed by the smooth maximum's weights: symmetric in the two valleys,
 *            continuous where they are born or exchange, and a potential's gradient.
 * In valleys, for the overlap law, the two valleys' own points (v[0] the closer in gap)
 * and the fade (m) added to the second's gap with its derivatives in (ds, dphi). */
enum contact_valley_law { CONTACT_VALLEY_GAP, CONTACT_VALLEY_OVERLAP };
struct contact_valleys {
    int two;
    struct contact_point v[2];
    double fade_m, dfade_dds, dfade_ddphi;
};
/* Width (m of penetration) of the smooth maximum of the overlap law: at most a quarter
 * of it above the deeper valley's penetration (chosen: 4 um, as CONTACT_MERGE_MAX_M). */
#define CONTACT_OVERLAP_MERGE_M 4e-6

struct contact_geometry {
    double gap0_m;         /* vertical gap at dz = 0 (min over s); < 0 means overlap */
    double angle_rad;      /* contact angle (see above) */
    double s_rail_m;       /* contact point on the rail, s in the rail's frame */
    double z_rail_m;       /* its height on the rail profile */
    double radius_m;       /* rolling radius of the wheel at the contact point */
    double dgap0_dds;      /* derivatives in ds, for the Jacobian */
    double dangle_dds;
    double dgap0_ddphi;    /* see struct contact_point */
    double x_m, z_m;
    double cos_angle, dcos_dds, dcos_ddphi;
    struct contact_point tread;  /* main or second, the shallower (see above) */
    struct contact_point flange; /* main or second, the steeper */
    struct contact_point second; /* second local minimum of the gap, or none */
    struct contact_node node_main, node_second;  /* table cells only */
    struct contact_valleys valleys;  /* roll lookups under the overlap law only */
};

/* Track and wheelset geometry that places the wheel on the rail at ds = 0.
 * contact_table_track_default() fills the set S1002 and 60E1 are defined for:
 *   gauge 1.435 m measured 0.014 m below the top of rail (EN 13848-1, EN 13674-1
 *   60E1; the Chinese 60 kg/m convention of 0.016 m, TB 10621, belongs to CHN60),
 *   back-to-back 1.360 m (EN 13260 / UIC 510-2, the distance S1002 of EN 13715 is
 *   drawn for; CRH wheelsets' 1.353 m goes with the LMA profile),
 *   tape circle 0.070 m from the wheel's back face (EN 13715),
 *   rail cant 1:40 (inward: the rail top faces the track centre),
 *   flange zone where the wheel slope first reaches 45 degrees. */
struct contact_track {
    double gauge_m;
    double gauge_depth_m;      /* gauge point below the top of the canted rail */
    double back_to_back_m;
    double tape_to_back_m;
    double cant_rad;           /* atan(1/40) */
    double flange_zone_rad;    /* wheel slope angle that starts the flange zone */
};

struct contact_roll;   /* contact_roll.h */

struct contact_table {
    double ds_min_m, ds_step_m;
    size_t n_ds;
    double dphi_min_rad, dphi_step_rad;
    size_t n_dphi;                 /* 1: no roll dependence tabulated */
    struct contact_geometry *cells;/* n_ds * n_dphi, ds fastest */
    double nominal_radius_m;
    /* Filled by the build, for reports and checks: */
    double offset_m;       /* tape circle minus rail origin, lateral, at ds = 0 */
    double cant_rad;
    double flange_ds_m;    /* flangeway clearance: smallest ds >= 0 where the main
                              contact angle reaches flange_zone_rad (dphi = 0); NAN if
                              none in [0, ds_max] */
    double flange_zone_rad;
    /* A one-row table with contact_table_add_roll (contact_roll.h): the gap profiles
     * of its nodes, which the lookup then searches at the relative roll asked for;
     * NULL otherwise (the first order in dphi about the closest points). */
    struct contact_roll *roll;
};

/* Relative-roll range and resolution of a table over (ds, dphi) (the benchmark test and
 * the table tests; the models use one row and the first-order roll, model2d_contact.c
 * says why). The rails roll 5-7 mrad relative to the wheelset at the El Centro
 * threshold and about 25 mrad at 0.3 g (2D model), the Manchester benchmark's wheelset
 * up to 11 mrad: +-40 mrad holds them with a margin. 2 mrad steps: along dphi at a
 * fixed ds, gap0 is cubic between nodes with exact slopes, so a jump of the contact
 * point (crown to gauge shoulder within 0.5 mrad on S1002 / 60E1) costs at most (arm
 * jump x step) / 8 = 10.7 mm x 2 mrad / 8 = 2.7 um against a 61 um static approach
 * (the table test checks off-node values against a direct computation); but across
 * the diagonal valley that the jump traces in (ds, dphi) the bicubic patch overshoots
 * (P 55 -> 106 kN in a 2 mrad roll sweep of the 2D model's rail). Build: 41 rows of 601
 * cells, 0.22 s (one row, 0.007 s). */
#define CONTACT_TABLE_DPHI_MAX_RAD 0.040
#define CONTACT_TABLE_DPHI_POINTS 41

void contact_table_track_default(struct contact_track *trk);
/* Lateral offset (m) of the tape circle from the rail origin in the centred position,
 * from the gauge point of the canted rail (the gauge-side point gauge_depth_m below
 * its top). */
int contact_table_offset(const struct contact_track *trk, const struct profile *rail,
                         double *offset_m);
/* contact_table_build_track with contact_table_track_default(). */
int contact_table_build(struct contact_table *t, const struct profile *wheel,
                        const struct profile *rail, double nominal_radius_m,
                        double ds_min_m, double ds_max_m, size_t n_ds,
                        double dphi_max_rad, size_t n_dphi);
/* dphi spans [-dphi_max, dphi_max] in n_dphi points (n_dphi = 1: dphi = 0 only). */
int contact_table_build_track(struct contact_table *t, const struct profile *wheel,
                              const struct profile *rail, const struct contact_track *trk,
                              double nominal_radius_m, double ds_min_m, double ds_max_m,
                              size_t n_ds, double dphi_max_rad, size_t n_dphi);
/* The same with the lateral offset and cant given directly. */
int contact_table_build_at(struct contact_table *t, const struct profile *wheel,
                           const struct profile *rail, double offset_m, double cant_rad,
                           double flange_zone_rad, double nominal_radius_m,
                           double ds_min_m, double ds_max_m, size_t n_ds,
                           double dphi_max_rad, size_t n_dphi);
/* Interpolated geometry. O(1), no allocation, no I/O. gap0 and C = cos(angle) are
 * bicubic Hermite in (ds, dphi), hence C1: gap0 with the exact node slopes of the
 * envelope theorem (d/dds = -tan(angle), d/ddphi the moment arm) and a central-
 * difference cross derivative, C with monotone node slopes (profile_node_slope); all
 * other fields are bilinear. The returned derivatives are those of the interpolants
 * (consistent with the returned values); the cells hold the node values.
 * Outside the table the geometry is clamped at its edge, the derivatives across it
 * are zero and the return value says which range was left (a bit set): */
#define CONTACT_CLAMPED_DS 1
#define CONTACT_CLAMPED_DPHI 2
int contact_table_lookup(const struct contact_table *t, double ds_m, double dphi_rad,
                         struct contact_geometry *g);
/* The lookup of a model, with the wheel's approach dz (contact_point_delta's gap_ref and
 * dz): under the overlap valley law the two valleys' main and second points are chosen
 * by their penetrations there (struct contact_valleys), else contact_table_lookup's. */
int contact_table_lookup_at(const struct contact_table *t, double ds_m, double dphi_rad,
                            double gap_ref_m, double dz_m, struct contact_geometry *g);
/* One wheel's last lookup_at, for contact_table_lookup_memo. A model asks again for the
 * same (ds, dphi, dz) where a wheel's pose has not changed: its event functions at the
 * state its forces were just evaluated at (a sample), and the finite-difference
 * Jacobian's columns of velocities, bristles and other bodies (29 % of the lookups of a
 * lumped 3D run at 300 km/h, 56 % on the FE track, 7 % of a 2D run). The geometry is
 * a function of the lookup's arguments alone, so the copy is its bits. */
struct contact_memo {
    int valid, rc;
    const struct contact_table *table;
    double ds_m, dphi_rad, gap_ref_m, dz_m;
    struct contact_geometry g;
};
/* contact_table_lookup_at through memo (zeroed: empty): the stored geometry when the
 * table and the arguments are bit for bit the last call's, else the lookup, stored. */
int contact_table_lookup_memo(const struct contact_table *t, struct contact_memo *memo, double ds_m,
                              double dphi_rad, double gap_ref_m, double dz_m, struct contact_geometry *g);
/* Where the first order in dphi of a one-row table without gap profiles holds:
 * |dphi| <= CONTACT_FIRST_ORDER_MAX_RAD. On S1002 / 60E1 its closest gap is off the
 * exact geometry by up to 13 um at 1 mrad and 81 um at 3 mrad, both at the flange root
 * (tests/test_contact_roll_geometry.c), against a 61 um static approach; far beyond it
 * makes false potential wells: the 3D lumped rail at 300 km/h rolled 14-30 mrad with the
 * wheel held at the flange-root cell (ds 5.19 mm) and Q/P -0.75. Returns 1 when t is
 * such a table and |dphi| is beyond the bound (the solvers then stop the run: exit 1),
 * else 0. */
#define CONTACT_FIRST_ORDER_MAX_RAD 1e-3
int contact_table_roll_beyond(const struct contact_table *t, double dphi_rad);
/* The node derivatives of the interpolants (slopes along ds and dphi, the cross
 * derivative of gap0), from the cells' node values: called by the build. */
int contact_table_lookup_prepare(struct contact_table *t);
void contact_table_release(struct contact_table *t);

/* Zhai's Hertz coefficient G (m/N^{2/3}) for a wheel of radius R (m):
 * coned tread G = 4.57e-8 R^-0.149, worn tread G = 3.86e-8 R^-0.115. */
enum contact_tread { CONTACT_TREAD_CONED, CONTACT_TREAD_WORN };
/* "coned", "worn": the words of the 'tread' key, in enum order. */
extern const char *const contact_tread_names[2];
double contact_hertz_G(double wheel_radius_m, enum contact_tread tread);
/* "first_order", "exact": the words of the 'relative_roll' key. first_order turns the
 * closest points of zero roll by dphi (the moment arms of the one-row table); exact
 * searches the rolled gap profiles for their closest point (contact_roll.h). */
extern const char *const contact_relative_roll_names[2];
/* The profile pair's keys: the profile files, Zhai's tread kind and how the relative
 * roll enters the geometry. */
/* "gap", "overlap": the words of the 'valley_law' key (enum contact_valley_law, above);
 * it applies where relative_roll = exact (the one-row table's first order has no
 * valleys of its own). */
extern const char *const contact_valley_law_names[2];
struct contact_pair_choice {
    const char *wheel, *rail, *tread, *relative_roll;   /* words; NULL: the file's */
    const char *valley_law;
    enum contact_tread tread_kind;                       /* out: the tread's kind */
    int exact_roll;                                      /* out: relative_roll = exact */
    enum contact_valley_law valley_law_kind;             /* out */
};
/* The profile pair's keys of a model's params file (kv): wheel_profile, rail_profile,
 * tread, relative_roll and valley_law, each overridden by a job's word in *override when not NULL;
 * errors name FILE:LINE. */
struct kvfile;
int contact_profile_keys(const struct kvfile *kv, const struct contact_pair_choice *override,
                         struct contact_pair_choice *out);
/* The profile 'name' of key (wheel_profile, rail_profile) loaded (profile.h's
 * profile_path beside the params file kv): a file the params file names that cannot be
 * read is bad input at its line there. */
int contact_profile_load(struct profile *out, const struct kvfile *kv, const char *key, const char *name);
/* The rail's inclination rail_cant_inv (1:N) against its profile: rotated by atan(1/N)
 * the profile, a function z(s), must not fold over at its gauge face (profile_rotated),
 * else an input error at kv's rail_cant_inv line naming the smallest N it takes. */
int contact_rail_cant_check(const struct kvfile *kv, const struct profile *rail, double cant_inv);
/* N = (delta / G)^{3/2} for delta > 0, else 0; dN/ddelta in *stiffness (may be NULL). */
double contact_hertz_force(double delta_m, double G, double *stiffness);
/* The share of a contact point's normal load carried by the flange zone's bristles (the
 * rest by the tread's): 0 below zone_rad - CONTACT_ZONE_BLEND_RAD, 1 above zone_rad +
 * CONTACT_ZONE_BLEND_RAD, a C1 smoothstep in the point's angle between, so a contact
 * passing the flange-zone angle hands its tangential force from one bristle to the other
 * over the band instead of at once (on the flange root, where a flange contact rests at
 * about that angle, the jump between the two bristles' forces stopped CVODE's Newton
 * iteration: models/README.md). */
#define CONTACT_ZONE_BLEND_RAD 0.05   /* chosen: CONTACT_ZONE_FADE_RAD's band */
double contact_zone_share(double angle_rad, double zone_rad);
/* Penetration of a contact point c of the geometry with the wheel dz above its reference
 * (gap_ref the tread's gap0 at ds = 0: no penetration at q = 0): delta = -(gap0 - gap_ref
 * + dz) C(ds, dphi), C the table's C1 cosine; *gap the vertical gap; dd[3] the
 * derivatives of delta in (ds, dz, dphi). One routine for the 2D and 3D models. */
double contact_point_delta(const struct contact_point *c, double gap_ref_m, double dz_m,
                           double *gap, double dd[3]);

/* Elasto-plastic penalty friction (one bristle state per contact):
 * T = k_t * z + c_t * dz/dt, |T| <= mu N; dz/dt = v while sticking, and the bristle
 * stops growing when |k_t z| reaches mu N (sliding). */
struct contact_friction {
    double mu;             /* 0.3, the paper's penalty friction coefficient */
    double k_t_n_per_m;    /* penalty (tangential contact) stiffness */
    double c_t_ns_per_m;   /* bristle damping */
    double breakaway_ratio;/* stick below breakaway_ratio * mu N (Dupont's z_ba/z_ss);
                              0 (or outside (0,1)) means the default 0.95 */
};
/* Given normal force N, slip velocity v (wheel relative to rail, along s) and bristle
 * z, returns the tangential force on the RAIL T and the bristle rate dz/dt.
 * The equations, the transition function and the N -> 0 behaviour are documented
 * in contact.c (Dupont et al. 2002). Time scale: the bristle relaxes with
 * tau = c_t / k_t; an explicit integrator must resolve it. */
double contact_friction_force(const struct contact_friction *f, double normal_n,
                              double slip_m_s, double bristle_m, double *dbristle_dt);

#endif
