/* profile.h — wheel and rail cross-section profiles as tabulated points.
 *
 * Frame of one wheel-rail pair (the left and right pairs are mirror images): s is the
 * lateral coordinate, positive toward the FIELD side (away from the track centre), so
 * the wheel flange lies at s < 0 of the tread; z is vertical, positive UP.
 *   wheel: s = 0 at the tape circle (nominal rolling circle); z(0) = 0; the flange tip
 *          lies below the tread (z < 0).
 *   rail:  s = 0 on the rail head's centre line; z(0) = 0 at the top of the head.
 * Points are strictly increasing in s, in metres (files are in mm, converted on read).
 * Sources: profile files under models/profiles/ cite their standard (EN 13715 S1002,
 * TB/T 449 LMA, GB/T 2585 / EN 13674 60 kg/m); profile_cone_flange() documents its own. */
#ifndef RQ_PROFILE_H
#define RQ_PROFILE_H

#include <stddef.h>

struct profile {
    char *name;
    size_t n;
    double *s_m, *z_m;
};

/* A conical tread (conicity 1:tread_slope_inv) with a straight flange of flange_angle_rad
 * starting flange_offset_m inward of the tape circle, flange_height_m deep, with a
 * circular root of root_radius_m. */
struct cone_flange {
    double tread_slope_inv;     /* e.g. 40 for 1:40 */
    double flange_offset_m;     /* tape circle to flange root, along s (positive number) */
    double flange_angle_rad;    /* e.g. 70 degrees */
    double flange_height_m;     /* e.g. 0.028 */
    double root_radius_m;       /* e.g. 0.015 */
};

/* Reads a profile file: SIMPACK tables (.prw wheel, .prr rail; profile_simpack.c)
 * by their extension, the .prof format of profile.c otherwise. */
int profile_load(struct profile *p, const char *path);
/* The file a profile key of params file params_path names (into buf when it is built):
 * path itself when absolute or readable from here, else path from the params file's
 * folder's parent when readable there, else the program's data file (datadir.h), which
 * may not exist. */
const char *profile_path(const char *path, const char *params_path, char *buf, size_t size);
/* A SIMPACK .prw / .prr table, its own options applied, in the frame above. */
int profile_simpack_load(struct profile *p, const char *path);
/* dst = a copy of src (its own arrays). */
int profile_copy(struct profile *dst, const struct profile *src);
/* dst = src rotated counter-clockwise by angle about its origin (s toward z); it must
 * stay a function of s (an error otherwise). */
int profile_rotated(struct profile *dst, const struct profile *src, double angle_rad);
int profile_cone_flange(struct profile *p, const struct cone_flange *cf);
/* Height at s by the C1 monotone cubic of profile.c (end tangents extended beyond
 * the ends); the slope in *slope (may be NULL). */
double profile_height(const struct profile *p, double s_m, double *slope);
/* The one cubic interpolation routine of the program, for any table z(s) with s
 * strictly increasing (profiles, the contact tables): the node slope at i (three-point
 * estimate with Hyman's monotonicity filter; one-sided secant at the ends) ... */
double profile_node_slope(const double *s, const double *z, size_t n, size_t i);
/* ... and the cubic Hermite basis at fraction u of an interval: b = value weights of
 * (z0, h m0, z1, h m1), db their derivatives in u (db may be NULL). */
void profile_hermite_basis(double u, double b[4], double db[4]);
void profile_release(struct profile *p);

/* A walk along a profile: profile_height's results bit for bit, cheaper for many
 * abscissae near one another (the gap profiles of contact_roll.c: ~930,000 heights),
 * the node slopes computed once and each segment found from the last one's instead of
 * by bisection. The profile must outlive the walk and not change during it. */
struct profile_walk {
    const struct profile *p;
    double *slope;      /* profile_node_slope at each node */
    size_t lo;          /* the segment of the last height */
};
int profile_walk_start(struct profile_walk *w, const struct profile *p);
double profile_walk_height(struct profile_walk *w, double s_m, double *slope);
/* Its slope alone (profile_height's *slope), cheaper. */
double profile_walk_slope(struct profile_walk *w, double s_m);
void profile_walk_release(struct profile_walk *w);

#endif
