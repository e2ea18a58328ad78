/* profile.c — wheel and rail profiles: the .prof reader, the cone-and-flange
 * generator and the interpolant every contact computation uses.
 *
 * Owns: struct profile memory (name, s_m, z_m; profile_release frees them).
 * Invariants: n >= 2, s strictly increasing, all values finite, metres.
 *
 * .prof format (models/profiles/): '#' starts a comment (header lines cite the
 * standard and how the points were made); every other non-blank line is two numbers,
 * "s_mm z_mm", in the frame of profile.h (s toward the field side, z up). Errors name
 * FILE:LINE.
 *
 * Interpolation: piecewise cubic Hermite, node slopes from the three-point
 * (parabolic) estimate, limited by Hyman's monotonicity filter where the data are
 * monotone (|d_i| <= 3 min of the two secants, same sign): J. M. Hyman, "Accurate
 * monotonicity preserving cubic interpolation", SIAM J. Sci. Stat. Comput. 4 (1983)
 * 645-654. C1, local, second-order accurate slopes (the contact angle comes from
 * them), and no overshoot on monotone stretches to create a spurious contact point.
 * Outside [s_0, s_{n-1}] the end tangent is extended. */
#include "profile.h"
#include "datadir.h"
#include "error.h"
#include "textfile.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PROFILE_MAX_POINTS 100000

void profile_release(struct profile *p)
{
    if (!p)
        return;
    free(p->name);
    free(p->s_m);
    free(p->z_m);
    memset(p, 0, sizeof *p);
}

static int profile_alloc(struct profile *p, const char *name, size_t cap)
{
    memset(p, 0, sizeof *p);
    p->name = strdup(name);
    p->s_m = malloc(cap * sizeof *p->s_m);
    p->z_m = malloc(cap * sizeof *p->z_m);
    if (!p->name || !p->s_m || !p->z_m) {
        profile_release(p);
        return error_run("out of memory for profile %s", name);
    }
    return RQ_OK;
}

/* ---- reader ------------------------------------------------------------------ */

static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* Parses one "s_mm z_mm" row; returns 0 on success. */
static int parse_row(const char *line, double *s, double *z)
{
    char *end;
    errno = 0;
    *s = strtod(line, &end);
    if (end == line || errno)
        return -1;
    const char *q = end;
    *z = strtod(q, &end);
    if (end == q || errno)
        return -1;
    while (*end == ' ' || *end == '\t' || *end == '\r')
        end++;
    if (*end && *end != '#')
        return -1;
    return isfinite(*s) && isfinite(*z) ? 0 : -1;
}

/* The SIMPACK extensions .prw and .prr. */
static int is_simpack(const char *path)
{
    size_t n = strlen(path);
    return n > 4 && (!strcmp(path + n - 4, ".prw") || !strcmp(path + n - 4, ".prr"));
}

const char *profile_path(const char *path, const char *params_path, char *buf, size_t size)
{
    if (path[0] == '/' || access(path, R_OK) == 0)
        return path;
    const char *slash = params_path ? strrchr(params_path, '/') : NULL;
    int dir_len = slash ? (int)(slash - params_path) : 0;
    int n = snprintf(buf, size, "%.*s%s../%s", dir_len, params_path ? params_path : "", slash ? "/" : "", path);
    if (n > 0 && (size_t)n < size && access(buf, R_OK) == 0)
        return buf;
    return datadir_find(path, buf, size);
}

int profile_load(struct profile *p, const char *path)
{
    char beside[4200];
    path = datadir_find(path, beside, sizeof beside);   /* models/profiles/... from anywhere */
    if (is_simpack(path))
        return profile_simpack_load(p, path);
    char *text = NULL;
    size_t len = 0, cap = 0;
    int rc = textfile_read(path, &text, &len, TEXTFILE_MAX_SMALL);
    if (rc != RQ_OK)
        return rc;
    for (size_t i = 0; i < len; i++)
        cap += text[i] == '\n';
    cap += 1;
    if (cap > PROFILE_MAX_POINTS)
        cap = PROFILE_MAX_POINTS;
    rc = profile_alloc(p, base_name(path), cap);
    if (rc != RQ_OK)
        goto fail;
    long lineno = 0;
    for (char *line = text; line && *line;) {
        char *next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        lineno++;
        const char *c = line;
        while (*c == ' ' || *c == '\t' || *c == '\r')
            c++;
        if (*c && *c != '#') {
            double s, z;
            if (parse_row(c, &s, &z) != 0) {
                rc = error_input(path, lineno, "expected two numbers \"s_mm z_mm\", got \"%s\"", c);
                goto fail;
            }
            if (p->n >= cap) {
                rc = error_input(path, lineno, "more than %zu points", cap);
                goto fail;
            }
            if (p->n > 0 && !(s * 1e-3 > p->s_m[p->n - 1])) {
                rc = error_input(path, lineno, "s = %g mm does not increase (previous %g mm)",
                                 s, p->s_m[p->n - 1] * 1e3);
                goto fail;
            }
            p->s_m[p->n] = s * 1e-3;
            p->z_m[p->n] = z * 1e-3;
            p->n++;
        }
        line = next;
    }
    if (p->n < 2) {
        rc = error_input(path, lineno, "a profile needs at least 2 points, found %zu", p->n);
        goto fail;
    }
    free(text);
    return RQ_OK;
fail:
    profile_release(p);
    free(text);
    return rc;
}

int profile_copy(struct profile *dst, const struct profile *src)
{
    int rc = profile_alloc(dst, src->name ? src->name : "", src->n ? src->n : 1);
    if (rc != RQ_OK)
        return rc;
    memcpy(dst->s_m, src->s_m, src->n * sizeof *dst->s_m);
    memcpy(dst->z_m, src->z_m, src->n * sizeof *dst->z_m);
    dst->n = src->n;
    return RQ_OK;
}

int profile_rotated(struct profile *dst, const struct profile *src, double angle_rad)
{
    int rc = profile_alloc(dst, src->name ? src->name : "", src->n);
    if (rc != RQ_OK)
        return rc;
    double c = cos(angle_rad), s = sin(angle_rad);
    for (size_t i = 0; i < src->n; i++) {
        dst->s_m[i] = c * src->s_m[i] - s * src->z_m[i];
        dst->z_m[i] = s * src->s_m[i] + c * src->z_m[i];
        if (i > 0 && !(dst->s_m[i] > dst->s_m[i - 1])) {
            profile_release(dst);
            return error_run("profile %s rotated by %g rad folds over at s = %g m",
                             src->name ? src->name : "", angle_rad, src->s_m[i]);
        }
    }
    dst->n = src->n;
    return RQ_OK;
}

/* ---- cone and flange ------------------------------------------------------------ */

/* Field-side end of the generated tread (m from the tape circle): the S1002 and LMA
 * definitions also end 60 mm outside the tape circle (EN 13715, TB/T 449). */
#define CONE_FIELD_END_M 0.060
#define CONE_STEP_M 0.0002

/* The profile, in order of increasing s:
 *   flank   z = zc + tan(b) (s - sc)      from the tip (z = -h) up to the fillet,
 *   fillet  circle of radius r tangent to flank and tread (centre below: concave root),
 *   tread   z = s / lambda                from the fillet to CONE_FIELD_END_M,
 * where (sc, zc) = (-a, -a/lambda) is the virtual corner where the tread and flank
 * lines meet, a = flange_offset_m, b = flange_angle_rad, h = flange_height_m (the tip
 * lies h below the tape circle). The flange's back is not generated: it never touches
 * its own rail. */
int profile_cone_flange(struct profile *p, const struct cone_flange *cf)
{
    double lam = cf->tread_slope_inv, a = cf->flange_offset_m, b = cf->flange_angle_rad;
    double h = cf->flange_height_m, r = cf->root_radius_m;
    double a1 = atan(1.0 / lam);
    if (!(lam > 1) || !(b > a1 && b < 1.5) || !(a > 0) || !(r >= 0) || !(h > a / lam))
        return error_run("cone_flange: need slope 1:%g > 1, %g < angle %g < 1.5 rad, "
                         "offset %g > 0, radius %g >= 0, height %g > offset/slope",
                         lam, a1, b, a, r, h);
    double sc = -a, zc = -a / lam;
    double t = r * tan(0.5 * (b - a1));           /* corner to tangent points */
    double s_tr = sc + t * cos(a1);               /* fillet meets tread */
    double s_fl = sc - t * cos(b), z_fl = zc - t * sin(b); /* fillet meets flank */
    double cs = s_tr + r * sin(a1), cz = s_tr / lam - r * cos(a1); /* fillet centre */
    double s_tip = sc - (h + zc) / tan(b);
    if (!(s_tr < 0) || !(z_fl > -h))
        return error_run("cone_flange: root radius %g m too large for offset %g m", r, a);
    size_t cap = (size_t)((CONE_FIELD_END_M - s_tip) / CONE_STEP_M) + 64;
    int rc = profile_alloc(p, "cone-flange", cap);
    if (rc != RQ_OK)
        return rc;
    for (size_t i = 0;; i++) {
        double s = s_tip + (double)i * CONE_STEP_M;
        if (s > CONE_FIELD_END_M + 1e-12)
            break;
        double z;
        if (s <= s_fl)
            z = zc + tan(b) * (s - sc);
        else if (s < s_tr)
            z = cz + sqrt(fmax(0.0, r * r - (s - cs) * (s - cs)));
        else
            z = s / lam;
        p->s_m[p->n] = s;
        p->z_m[p->n] = z;
        p->n++;
    }
    return RQ_OK;
}

/* ---- interpolation ----------------------------------------------------------- */

double profile_node_slope(const double *s, const double *z, size_t n, size_t i)
{
    if (i == 0)
        return (z[1] - z[0]) / (s[1] - s[0]);
    if (i == n - 1)
        return (z[i] - z[i - 1]) / (s[i] - s[i - 1]);
    double h0 = s[i] - s[i - 1], h1 = s[i + 1] - s[i];
    double d0 = (z[i] - z[i - 1]) / h0, d1 = (z[i + 1] - z[i]) / h1;
    double d = (h1 * d0 + h0 * d1) / (h0 + h1);
    if (d0 * d1 > 0) {
        double cap = 3.0 * fmin(fabs(d0), fabs(d1));
        if (fabs(d) > cap)
            d = d > 0 ? cap : -cap;
    }
    return d;
}

/* profile_hermite_basis, inline in the evaluations below (the gap profiles take
 * ~930,000 of them). */
static inline void hermite_basis(double u, double b[4], double db[4])
{
    double u2 = u * u, u3 = u2 * u;
    b[0] = 2 * u3 - 3 * u2 + 1;     /* value at 0 */
    b[1] = u3 - 2 * u2 + u;         /* slope at 0 (times the step) */
    b[2] = -2 * u3 + 3 * u2;        /* value at 1 */
    b[3] = u3 - u2;                 /* slope at 1 (times the step) */
    if (db) {
        db[0] = 6 * u2 - 6 * u;
        db[1] = 3 * u2 - 4 * u + 1;
        db[2] = -6 * u2 + 6 * u;
        db[3] = 3 * u2 - 2 * u;
    }
}

void profile_hermite_basis(double u, double b[4], double db[4])
{
    hermite_basis(u, b, db);
}

/* The height (and slope) at s_m beyond an end e (0 or n - 1), the end's slope d
 * extended. */
static double end_height(const struct profile *p, size_t e, double d, double s_m, double *slope)
{
    if (slope)
        *slope = d;
    return p->z_m[e] + d * (s_m - p->s_m[e]);
}

/* The cubic of segment [lo, lo + 1] at s_m, its node slopes d0, d1: the one evaluation
 * of profile_height and profile_walk_height, so the two agree bit for bit. */
static inline double segment_height(const struct profile *p, size_t lo, double d0, double d1,
                                    double s_m, double *slope)
{
    size_t hi = lo + 1;
    double hs = p->s_m[hi] - p->s_m[lo], u = (s_m - p->s_m[lo]) / hs;
    double m0 = d0 * hs, m1 = d1 * hs;
    double b[4], db[4];
    hermite_basis(u, b, db);
    if (slope)
        *slope = (db[0] * p->z_m[lo] + db[1] * m0 + db[2] * p->z_m[hi] + db[3] * m1) / hs;
    return b[0] * p->z_m[lo] + b[1] * m0 + b[2] * p->z_m[hi] + b[3] * m1;
}

double profile_height(const struct profile *p, double s_m, double *slope)
{
    size_t n = p->n;
    if (s_m <= p->s_m[0] || s_m >= p->s_m[n - 1]) {
        size_t e = s_m <= p->s_m[0] ? 0 : n - 1;
        return end_height(p, e, profile_node_slope(p->s_m, p->z_m, n, e), s_m, slope);
    }
    /* the segment with s[lo] <= s_m < s[lo + 1] */
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (p->s_m[mid] <= s_m)
            lo = mid;
        else
            hi = mid;
    }
    return segment_height(p, lo, profile_node_slope(p->s_m, p->z_m, n, lo),
                          profile_node_slope(p->s_m, p->z_m, n, hi), s_m, slope);
}

/* ---- the walk: profile_height at many nearby abscissae ------------------------- */

int profile_walk_start(struct profile_walk *w, const struct profile *p)
{
    memset(w, 0, sizeof *w);
    w->slope = malloc(p->n * sizeof *w->slope);
    if (!w->slope)
        return error_run("out of memory for the node slopes of profile %s", p->name ? p->name : "");
    for (size_t i = 0; i < p->n; i++)
        w->slope[i] = profile_node_slope(p->s_m, p->z_m, p->n, i);
    w->p = p;
    return RQ_OK;
}

/* profile_height's segment of s_m, s[lo] <= s_m < s[lo + 1], walked to from the last
 * one (lo stays within [0, n - 2]: s[0] < s_m < s[n - 1]); or an end, n - 1 beyond the
 * last node (*end set). */
static inline size_t walk_segment(struct profile_walk *w, double s_m, int *end)
{
    const struct profile *p = w->p;
    size_t n = p->n, lo = w->lo;
    *end = s_m <= p->s_m[0] || s_m >= p->s_m[n - 1];
    if (*end)
        return s_m <= p->s_m[0] ? 0 : n - 1;
    while (p->s_m[lo] > s_m)
        lo--;
    while (p->s_m[lo + 1] <= s_m)
        lo++;
    w->lo = lo;
    return lo;
}

/* The walk's height and slope: profile_height's segment and arithmetic. */
static inline double walk_height(struct profile_walk *w, double s_m, double *slope)
{
    int end;
    size_t k = walk_segment(w, s_m, &end);
    if (end)
        return end_height(w->p, k, w->slope[k], s_m, slope);
    return segment_height(w->p, k, w->slope[k], w->slope[k + 1], s_m, slope);
}

double profile_walk_height(struct profile_walk *w, double s_m, double *slope)
{
    return walk_height(w, s_m, slope);
}

/* The same slope, its height not combined (the inlined evaluation drops it). */
double profile_walk_slope(struct profile_walk *w, double s_m)
{
    double slope;
    walk_height(w, s_m, &slope);
    return slope;
}

void profile_walk_release(struct profile_walk *w)
{
    if (!w)
        return;
    free(w->slope);
    memset(w, 0, sizeof *w);
}
