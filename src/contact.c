/* contact.c — wheel-rail force laws: Hertz normal force with Zhai's coefficient G,
 * and the elasto-plastic bristle friction law. No state, no I/O, no allocation:
 * these run inside the integrator's right-hand side.
 * The geometry tables are in contact_table.c. */
#include "contact.h"
#include "error.h"
#include "kvfile.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <unistd.h>

/* ---- Hertz normal contact ------------------------------------------------------ */

/* W. Zhai, Vehicle-Track Coupled Dynamics: Theory and Applications (Springer 2020;
 * Science Press 2007), the nonlinear Hertz wheel-rail normal contact: the elastic
 * compression is delta = G N^{2/3}, with G fitted to the wheel radius R (m):
 *   coned tread  G = 4.57e-8 R^-0.149  m/N^{2/3},
 *   worn tread   G = 3.86e-8 R^-0.115  m/N^{2/3}. */
const char *const contact_tread_names[2] = {"coned", "worn"};
const char *const contact_relative_roll_names[2] = {"first_order", "exact"};
const char *const contact_valley_law_names[2] = {"gap", "overlap"};

int contact_profile_keys(const struct kvfile *kv, const struct contact_pair_choice *override,
                         struct contact_pair_choice *out)
{
    int rc, tread, roll, law;
    if ((rc = kvfile_get_overridable(kv, "wheel_profile", override->wheel, &out->wheel)) < 0 ||
        (rc = kvfile_get_overridable(kv, "rail_profile", override->rail, &out->rail)) < 0 ||
        (rc = kvfile_get_choice(kv, "tread", override->tread, contact_tread_names, 2, &tread)) < 0 ||
        (rc = kvfile_get_choice(kv, "relative_roll", override->relative_roll,
                                contact_relative_roll_names, 2, &roll)) < 0 ||
        (rc = kvfile_get_choice(kv, "valley_law", override->valley_law, contact_valley_law_names, 2,
                                &law)) < 0)
        return rc;
    out->valley_law = contact_valley_law_names[law];
    out->valley_law_kind = (enum contact_valley_law)law;
    out->tread = contact_tread_names[tread];
    out->relative_roll = contact_relative_roll_names[roll];
    out->tread_kind = (enum contact_tread)tread;
    out->exact_roll = roll == 1;
    return RQ_OK;
}

int contact_profile_load(struct profile *out, const struct kvfile *kv, const char *key, const char *name)
{
    char buf[1024];
    const char *path = profile_path(name, kv->path, buf, sizeof buf);
    const struct kv_entry *e = kvfile_find(kv, key);
    if (access(path, R_OK) != 0 && e && !strcmp(e->value, name))
        return error_input(kv->path, e->line, "%s = %s: cannot read %s: %s", key, name, path, strerror(errno));
    return profile_load(out, path);   /* (a job's own name: the profile file's message) */
}

int contact_rail_cant_check(const struct kvfile *kv, const struct profile *rail, double cant_inv)
{
    /* a segment at theta from the horizontal, rotated by a, folds once theta + a reaches
     * 90 degrees (profile_rotated: ds' = |segment| cos(theta + a)) */
    double steepest = -M_PI / 2;
    for (size_t i = 1; i < rail->n; i++)
        steepest = fmax(steepest, atan2(rail->z_m[i] - rail->z_m[i - 1], rail->s_m[i] - rail->s_m[i - 1]));
    double room = M_PI / 2 - steepest, cant = atan(1.0 / cant_inv);
    if (cant < room)
        return RQ_OK;
    const struct kv_entry *e = kvfile_find(kv, "rail_cant_inv");
    return error_input(kv->path, e ? e->line : 0, "rail_cant_inv = %g: the rail profile %s inclined "
                       "by 1:%g (%.4f rad) folds over at its gauge face, whose steepest segment "
                       "stands %.2f degrees from the horizontal; the contact tables take the "
                       "profile as a function z(s), so rail_cant_inv must be above %.2f",
                       cant_inv, rail->name ? rail->name : "", cant_inv, cant, steepest * 180 / M_PI,
                       room > 0 ? 1.0 / tan(room) : INFINITY);
}

double contact_hertz_G(double wheel_radius_m, enum contact_tread tread)
{
    if (tread == CONTACT_TREAD_WORN)
        return 3.86e-8 * pow(wheel_radius_m, -0.115);
    return 4.57e-8 * pow(wheel_radius_m, -0.149);
}

/* N = (delta/G)^{3/2}; dN/ddelta = 1.5 delta^{1/2} / G^{3/2}. Both are 0 in
 * separation (delta <= 0): the force is C1 at first touch, since dN/ddelta -> 0. */
double contact_hertz_force(double delta_m, double G, double *stiffness)
{
    if (!(delta_m > 0)) {
        if (stiffness)
            *stiffness = 0.0;
        return 0.0;
    }
    double r = sqrt(delta_m / G);
    if (stiffness)
        *stiffness = 1.5 * r / G;
    return r * r * r;
}

double contact_zone_share(double angle_rad, double zone_rad)
{
    double u = (angle_rad - zone_rad) / CONTACT_ZONE_BLEND_RAD;
    return u <= -1 ? 0.0 : u >= 1 ? 1.0 : 0.5 + u * (0.75 - 0.25 * u * u);
}

double contact_point_delta(const struct contact_point *c, double gap_ref_m, double dz_m,
                           double *gap, double dd[3])
{
    *gap = c->gap0_m - gap_ref_m + dz_m;
    dd[0] = -c->dgap0_dds * c->cos_angle - *gap * c->dcos_dds;
    dd[1] = -c->cos_angle;
    dd[2] = -c->dgap0_ddphi * c->cos_angle - *gap * c->dcos_ddphi;
    return -*gap * c->cos_angle;
}

/* ---- elasto-plastic friction ------------------------------------------------------
 *
 * P. Dupont, V. Hayward, B. Armstrong, F. Altpeter, "Single state elastoplastic
 * friction models", IEEE Trans. Automatic Control 47(5) (2002) 787-792, eqs. (9)-(13),
 * with the Coulomb limit Fss = mu N (no Stribeck term: constant mu, as the paper's
 * penalty contact) and no viscous sigma2 term:
 *   T      = k_t z + c_t dz/dt                         force on the rail
 *   dz/dt  = v - alpha(z) w(z) v+ sgn(z) - (|z| - zss)+ sgn(z) / tau
 *   zss    = mu N / k_t                                bristle at the Coulomb limit
 *   v+     = max(v sgn z, 0)                           slip in the direction of z
 *   w(z)   = min(|z| / zss, 1)                         Dupont's sigma0 z / Fss, capped
 *   alpha  = 0                                  |z| <= zba = beta zss   (stick)
 *          = (1 + sin(pi (|z| - (zss + zba)/2) / (zss - zba))) / 2   in between
 *          = 1                                  |z| >= zss            (slide)
 * Stick: below zba, dz/dt = v exactly, so the slip (wheel displacement minus bristle)
 * is constant: no drift under any load history that stays below beta mu N (unlike
 * the LuGre model, which creeps). There is no sign() of v in this regime: T is
 * linear in (z, v) and the Jacobian is constant. The transition alpha is C1 in z.
 * Slide: at |z| = zss, dz/dt = v - v+ = 0 while slipping in the z direction, so
 * T = k_t zss = mu N exactly in steady sliding. In the transition and sliding zone the
 * rate is continuous in v with a kink at v = 0 (Dupont's direction switch).
 * Relaxation: the last term, with tau = c_t / k_t, brings the bristle back to zss
 * when N falls below k_t |z| / mu (unloading, wheel lift: zss -> 0); in that state
 * k_t z + c_t (-(|z| - zss) sgn z / tau) = k_t zss sgn z, so T stays at mu N rather
 * than storing an elastic force the normal load can no longer carry.
 * Bound: T is finally limited to [-mu N, mu N], which the c_t dz/dt term alone could
 * exceed for an instant (a damper at a vanishing normal load); it gives T = 0 at
 * N = 0. The limit is inactive in stick below beta mu N and in steady sliding. */

#define CONTACT_BREAKAWAY_DEFAULT 0.95

double contact_friction_force(const struct contact_friction *f, double normal_n,
                              double slip_m_s, double bristle_m, double *dbristle_dt)
{
    double limit = normal_n > 0 ? f->mu * normal_n : 0.0;   /* mu N, N */
    double k = f->k_t_n_per_m;
    double beta = f->breakaway_ratio > 0 && f->breakaway_ratio < 1
                      ? f->breakaway_ratio : CONTACT_BREAKAWAY_DEFAULT;
    double fz = k * fabs(bristle_m);          /* |elastic bristle force|, N */
    double sgn = bristle_m > 0 ? 1.0 : (bristle_m < 0 ? -1.0 : 0.0);
    double alpha, w;
    if (fz <= beta * limit) {
        alpha = 0.0;
        w = 0.0;
    } else if (fz >= limit) {
        alpha = 1.0;
        w = 1.0;
    } else {
        double mid = 0.5 * (1.0 + beta) * limit, half = (1.0 - beta) * limit;
        alpha = 0.5 * (1.0 + sin(M_PI * (fz - mid) / half));
        w = fz / limit;
    }
    double vplus = slip_m_s * sgn > 0 ? slip_m_s * sgn : 0.0;
    double excess = fz > limit ? (fz - limit) / k : 0.0;    /* |z| - zss, m */
    double tau = f->c_t_ns_per_m > 0 ? f->c_t_ns_per_m / k : 0.0;
    double rate = slip_m_s - alpha * w * vplus * sgn;
    double t;
    if (tau > 0) {
        rate -= excess * sgn / tau;
        t = k * bristle_m + f->c_t_ns_per_m * rate;
    } else {
        /* No bristle damping: no relaxation time either; the final limit keeps
         * T within mu N while the excess is shed as the wheel slips back. */
        t = k * bristle_m;
    }
    if (t > limit)
        t = limit;
    else if (t < -limit)
        t = -limit;
    if (dbristle_dt)
        *dbristle_dt = rate;
    return t;
}
