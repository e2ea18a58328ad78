/* test_contact_overlap.c — the valley laws of contact.h at the flange's root-to-flank
 * passage of S1002 / 60E1, the wheel overlapping the rail by 300 um vertically (a wheel
 * running in flange contact), ds 6.40-6.90 mm at -6 ... 6 mrad: under the gap law the
 * mixed point's (gap0 + dz) grad C makes the penetration's gradient many times the unit
 * normal (the defect the overlap law cures); under the overlap law the gradient stays
 * near the normal (the wheel's slope secant over the rail's at the point), the
 * penetrations are continuous where the valleys of the gap are born and die beside each
 * other, and the forces are the gradient of the Hertz potential (central differences). */
#include "contact.h"
#include "contact_roll.h"
#include "error.h"
#include "profile.h"
#include "tap.h"

#include <math.h>
#include <string.h>

struct scan {
    double grad_max, grad_at, step_max, step_at, pot_err, pot_at;
    long loaded;
};

/* The Hertz potential's shape sum delta^{5/2} over the loaded points at (ds, dphi, dz),
 * its ds and dz slopes from the points' gradients (N ~ delta^{3/2}), the largest |grad
 * delta| and |d delta/d ds| of a loaded point and the sum of their penetrations. */
static double potential(const struct contact_table *t, double gap_ref, double ds, double dphi, double dz,
                        double *dv_ds, double *dv_dz, double *grad_max, double *slope, double *sum)
{
    struct contact_geometry g;
    contact_table_lookup_at(t, ds, dphi, gap_ref, dz, &g);
    const struct contact_point *pts[2] = {&g.tread, &g.flange};
    double v = 0;
    *dv_ds = *dv_dz = *grad_max = *slope = *sum = 0;
    for (int l = 0; l < 2; l++) {
        double gap, dd[3];
        if (!(pts[l]->gap0_m < 0.5 * CONTACT_NO_POINT_GAP_M))
            continue;
        double delta = contact_point_delta(pts[l], gap_ref, dz, &gap, dd);
        if (!(delta > 0))
            continue;
        v += pow(delta, 2.5);
        *sum += delta;
        *dv_ds += 2.5 * pow(delta, 1.5) * dd[0];
        *dv_dz += 2.5 * pow(delta, 1.5) * dd[1];
        *grad_max = fmax(*grad_max, hypot(dd[0], dd[1]));
        *slope = fmax(*slope, fabs(dd[0]));
    }
    return v;
}

/* ds 6.40-6.90 mm every 0.1 um at relative roll dphi, dz fixed where the closest gap at
 * 6.5 mm overlaps by 300 um: the largest |grad delta| of a loaded point; the largest
 * step of the penetrations' sum beyond its slope over the step; every 0.01 mm, the
 * potential's central differences (1e-9 m) against its slopes from the gradients. */
static void scan_passage(const struct contact_table *t, double gap_ref, double dphi, struct scan *s)
{
    struct contact_geometry g;
    contact_table_lookup_at(t, 6.5e-3, dphi, gap_ref, 0.0, &g);
    double dz = -(g.gap0_m - gap_ref) - 300e-6, prev = 0, prev_slope = 0;
    for (int k = 0; k <= 5000; k++) {
        double ds = 6.4e-3 + 1e-7 * k, vs, vz, grad, slope, sum;
        potential(t, gap_ref, ds, dphi, dz, &vs, &vz, &grad, &slope, &sum);
        s->loaded += grad > 0;
        if (grad > s->grad_max) {
            s->grad_max = grad;
            s->grad_at = ds;
        }
        double step = fabs(sum - prev) - 1e-7 * 2 * fmax(slope, prev_slope);
        if (k > 0 && step > s->step_max) {
            s->step_max = step;
            s->step_at = ds;
        }
        prev = sum;
        prev_slope = slope;
        if (k % 100 == 50 && grad > 0) {
            double a, b, c, d, e2, h = 1e-9;
            double vp = potential(t, gap_ref, ds + h, dphi, dz, &a, &b, &c, &d, &e2);
            double vm = potential(t, gap_ref, ds - h, dphi, dz, &a, &b, &c, &d, &e2);
            double wp = potential(t, gap_ref, ds, dphi, dz + h, &a, &b, &c, &d, &e2);
            double wm = potential(t, gap_ref, ds, dphi, dz - h, &a, &b, &c, &d, &e2);
            double scale = hypot(vs, vz);
            double e = hypot((vp - vm) / (2 * h) - vs, (wp - wm) / (2 * h) - vz) / scale;
            if (e > s->pot_err) {
                s->pot_err = e;
                s->pot_at = ds;
            }
        }
    }
}

/* The fields of a lookup a model reads, bit for bit. */
static int same_geometry(const struct contact_geometry *a, const struct contact_geometry *b)
{
    const struct contact_point *pa[] = {&a->tread, &a->flange, &a->second, &a->valleys.v[0], &a->valleys.v[1]};
    const struct contact_point *pb[] = {&b->tread, &b->flange, &b->second, &b->valleys.v[0], &b->valleys.v[1]};
    int same = !memcmp(&a->gap0_m, &b->gap0_m, sizeof a->gap0_m) &&
               !memcmp(&a->dgap0_dds, &b->dgap0_dds, sizeof a->dgap0_dds) &&
               !memcmp(&a->valleys.fade_m, &b->valleys.fade_m, sizeof a->valleys.fade_m) &&
               a->valleys.two == b->valleys.two;
    for (size_t i = 0; i < sizeof pa / sizeof pa[0]; i++)
        same = same && !memcmp(&pa[i]->gap0_m, &pb[i]->gap0_m, sizeof(double)) &&
               !memcmp(&pa[i]->angle_rad, &pb[i]->angle_rad, sizeof(double)) &&
               !memcmp(&pa[i]->dgap0_ddphi, &pb[i]->dgap0_ddphi, sizeof(double));
    return same;
}

/* contact_table_lookup_memo against contact_table_lookup_at over calls in which each
 * argument and the table change in turn, each call made twice: the same bits every time,
 * and every change seen (a memo whose key left an argument out returns the last call's). */
static void check_memo(const struct contact_table *gap_law, const struct contact_table *overlap, double ref)
{
    struct contact_memo memo = {0};
    struct contact_geometry g0;
    contact_table_lookup_at(overlap, 6.5e-3, 0.0, ref, 0.0, &g0);
    double dz = -(g0.gap0_m - ref) - 300e-6;
    struct {
        const struct contact_table *t;
        double ds, dphi, gap_ref, dz;
    } call[] = {
        {overlap, 6.5e-3, 0.0, ref, dz},         {overlap, 6.6e-3, 0.0, ref, dz},
        {overlap, 6.6e-3, 3e-3, ref, dz},        {overlap, 6.6e-3, 3e-3, ref + 20e-6, dz},
        {overlap, 6.6e-3, 3e-3, ref + 20e-6, dz - 20e-6}, {gap_law, 6.6e-3, 3e-3, ref + 20e-6, dz - 20e-6},
        {overlap, 6.6e-3, 3e-3, ref + 20e-6, dz - 20e-6}, {overlap, 6.5e-3, 0.0, ref, dz},
    };
    int agree = 1, changed = 1;
    struct contact_geometry prev = {0};
    for (size_t i = 0; i < sizeof call / sizeof call[0]; i++)
        for (int twice = 0; twice < 2; twice++) {
            struct contact_geometry direct, kept;
            int rc_d = contact_table_lookup_at(call[i].t, call[i].ds, call[i].dphi, call[i].gap_ref, call[i].dz, &direct);
            int rc_m = contact_table_lookup_memo(call[i].t, &memo, call[i].ds, call[i].dphi, call[i].gap_ref,
                                                 call[i].dz, &kept);
            agree = agree && rc_d == rc_m && same_geometry(&direct, &kept);
            if (i > 0 && !twice)
                changed = changed && !same_geometry(&direct, &prev);
            prev = direct;
        }
    ok(changed, "memo check: every change of the table, ds, dphi, gap_ref and dz changes the geometry");
    ok(agree, "contact_table_lookup_memo gives lookup_at's bits through changes of each argument and "
       "the table, and repeats");
}

int main(void)
{
    struct profile wheel = {0}, rail = {0};
    struct contact_table gap_law = {0}, overlap = {0};
    if (profile_load(&wheel, "models/profiles/s1002.prof") != RQ_OK ||
        profile_load(&rail, "models/profiles/60e1.prof") != RQ_OK ||
        contact_table_build(&gap_law, &wheel, &rail, 0.46, -0.030, 0.030, 601, 0.0, 1) != RQ_OK ||
        contact_table_build(&overlap, &wheel, &rail, 0.46, -0.030, 0.030, 601, 0.0, 1) != RQ_OK ||
        contact_table_add_roll(&gap_law, &wheel, &rail) != RQ_OK ||
        contact_table_add_roll(&overlap, &wheel, &rail) != RQ_OK) {
        ok(0, "S1002 / 60E1 one-row tables with their gap profiles");
        goto done;
    }
    gap_law.roll->valley_law = CONTACT_VALLEY_GAP;
    overlap.roll->valley_law = CONTACT_VALLEY_OVERLAP;
    struct contact_geometry g0;
    contact_table_lookup(&gap_law, 0.0, 0.0, &g0);
    double ref = g0.tread.gap0_m;
    check_memo(&gap_law, &overlap, ref);
    static const double rolls[] = {-6e-3, -3e-3, 0.0, 3e-3, 6e-3};
    struct scan worst_gap = {0}, worst = {0};
    double roll_gap = 0, roll_grad = 0, roll_step = 0, roll_pot = 0;
    for (size_t r = 0; r < sizeof rolls / sizeof rolls[0]; r++) {
        struct scan a = {0}, b = {0};
        scan_passage(&gap_law, ref, rolls[r], &a);
        scan_passage(&overlap, ref, rolls[r], &b);
        if (a.grad_max > worst_gap.grad_max) {
            worst_gap = a;
            roll_gap = rolls[r];
        }
        if (b.grad_max > worst.grad_max) {
            worst.grad_max = b.grad_max;
            worst.grad_at = b.grad_at;
            roll_grad = rolls[r];
        }
        if (b.step_max > worst.step_max) {
            worst.step_max = b.step_max;
            worst.step_at = b.step_at;
            roll_step = rolls[r];
        }
        if (b.pot_err > worst.pot_err) {
            worst.pot_err = b.pot_err;
            worst.pot_at = b.pot_at;
            roll_pot = rolls[r];
        }
        worst.loaded += b.loaded;
    }
    ok(worst_gap.grad_max > 10, "gap law, 300 um of overlap at the root-to-flank passage: |grad delta| "
       "reaches %.0f times the unit normal (at ds %.4f mm, %+.0f mrad): the MN samples of "
       "models/README.md", worst_gap.grad_max, worst_gap.grad_at * 1e3, roll_gap * 1e3);
    ok(worst.loaded > 20000 && worst.grad_max <= 1.5,
       "overlap law: |grad delta| at most 1.5 (the wheel's slope secant over the rail's at the "
       "point: %.4f at ds %.4f mm, %+.0f mrad; %ld loaded points)", worst.grad_max,
       worst.grad_at * 1e3, roll_grad * 1e3, worst.loaded);
    ok(worst.step_max < 2e-6, "overlap law: the penetrations continuous through the passage "
       "(largest step beyond their slope %.3f um, at ds %.4f mm, %+.0f mrad; the smooth "
       "maximum's quarter width is 1 um)", worst.step_max * 1e6, worst.step_at * 1e3, roll_step * 1e3);
    ok(worst.pot_err < 1e-3, "overlap law: the forces are the potential's gradient (central "
       "differences of sum delta^5/2, worst %.1e at ds %.4f mm, %+.0f mrad)", worst.pot_err,
       worst.pot_at * 1e3, roll_pot * 1e3);
done:
    contact_table_release(&gap_law);
    contact_table_release(&overlap);
    profile_release(&wheel);
    profile_release(&rail);
    return tap_done();
}
