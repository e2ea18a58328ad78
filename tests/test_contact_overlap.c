/* test_contact_overlap.c — the valley laws of contact.h at the flange's root-to-flank
 * passage of S1002 / 60E1, the wheel overlapping the rail by 300 um vertically (a wheel
 * running in flange contact): under the gap law the mixed point's (gap0 + dz) grad C
 * makes the penetration's gradient many times the unit normal there (the defect the
 * overlap law cures); under the overlap law every loaded point's gradient in (ds, dz) is
 * its valley's normal or a convex mix of the two: within the rolled gap's departure from
 * the rail's slope (dphi times the arm's slope, a few % at 6 mrad on the flank) of 1.
 * Not asserted, since it does not hold: continuity. Where the root's valley is born or
 * dies beside the flank's (their gaps within 1 um) the overlap law's main point steps
 * between their penetrations (270 and 130 um here); models/README.md, "Known limit". */
#include "contact.h"
#include "contact_roll.h"
#include "error.h"
#include "profile.h"
#include "tap.h"

#include <math.h>

struct scan {
    double grad_max, grad_at;
    long loaded;
};

/* ds 6.40-6.90 mm every 0.1 um at relative roll dphi, dz fixed where the closest gap at
 * 6.5 mm overlaps by 300 um. */
static void scan_passage(const struct contact_table *t, double gap_ref, double dphi, struct scan *s)
{
    struct contact_geometry g;
    contact_table_lookup_at(t, 6.5e-3, dphi, gap_ref, 0.0, &g);
    double dz = -(g.gap0_m - gap_ref) - 300e-6;
    for (int k = 0; k <= 5000; k++) {
        double ds = 6.4e-3 + 1e-7 * k;
        contact_table_lookup_at(t, ds, dphi, gap_ref, dz, &g);
        const struct contact_point *pts[2] = {&g.tread, &g.flange};
        for (int l = 0; l < 2; l++) {
            double gap, dd[3];
            if (!(pts[l]->gap0_m < 0.5 * CONTACT_NO_POINT_GAP_M))
                continue;
            double delta = contact_point_delta(pts[l], gap_ref, dz, &gap, dd);
            if (!(delta > 0))
                continue;
            s->loaded++;
            double grad = hypot(dd[0], dd[1]);
            if (grad > s->grad_max) {
                s->grad_max = grad;
                s->grad_at = ds;
            }
        }
    }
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
    static const double rolls[] = {-6e-3, -3e-3, 0.0, 3e-3, 6e-3};
    struct scan worst_gap = {0}, worst = {0};
    double roll_gap = 0, roll_grad = 0;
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
        worst.loaded += b.loaded;
    }
    ok(worst_gap.grad_max > 10, "gap law, 300 um of overlap at the root-to-flank passage: |grad delta| "
       "reaches %.0f times the unit normal (at ds %.4f mm, %+.0f mrad): the MN samples of "
       "models/README.md", worst_gap.grad_max, worst_gap.grad_at * 1e3, roll_gap * 1e3);
    ok(worst.loaded > 20000 && worst.grad_max <= 1.05,
       "overlap law: |grad delta| within 5 %% of the unit normal (%.4f at ds %.4f mm, %+.0f "
       "mrad; %ld loaded points)", worst.grad_max, worst.grad_at * 1e3, roll_grad * 1e3, worst.loaded);
done:
    contact_table_release(&gap_law);
    contact_table_release(&overlap);
    profile_release(&wheel);
    profile_release(&rail);
    return tap_done();
}
