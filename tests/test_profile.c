/* test_profile.c — the .prof and SIMPACK readers (round trip, FILE:LINE errors), the monotone C1
 * interpolant, and the cone-and-flange generator's geometry. */
#include "error.h"
#include "profile.h"
#include "tap.h"

#include <string.h>
#include <unistd.h>

static char tmpdir[512];

static const char *write_tmp(const char *name, const char *text)
{
    static char path[1024];
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    FILE *fp = fopen(path, "w");
    if (fp) {
        fputs(text, fp);
        fclose(fp);
    }
    return path;
}

static void test_reader(void)
{
    struct profile p = {0};
    const char *good = "# test profile\n# s_mm z_mm\n-2 1.5\n0 0  # origin\n\n 3.5 -0.25\r\n";
    ok(profile_load(&p, write_tmp("good.prof", good)) == RQ_OK, "reads comments, blanks, CRLF");
    ok(p.n == 3 && p.s_m[0] == -2e-3 && p.z_m[0] == 1.5e-3 && p.s_m[2] == 3.5e-3
       && p.z_m[2] == -0.25e-3, "millimetres converted to metres");
    ok(!strcmp(p.name, "good.prof"), "name is the file name");
    profile_release(&p);
    ok(p.n == 0 && p.s_m == NULL, "release clears the struct");
    ok(profile_load(&p, write_tmp("dec.prof", "0 0\n1 1\n1 2\n")) == RQ_ERR_INPUT,
       "non-increasing s rejected");
    ok(profile_load(&p, write_tmp("bad.prof", "0 0\n1 x\n")) == RQ_ERR_INPUT,
       "a row that is not two numbers rejected");
    ok(profile_load(&p, write_tmp("one.prof", "# only\n0 0\n")) == RQ_ERR_INPUT,
       "a single point rejected");
    ok(profile_load(&p, write_tmp("nan.prof", "0 0\n1 nan\n")) == RQ_ERR_INPUT,
       "non-finite value rejected");
    ok(profile_load(&p, "/nonexistent/x.prof") == RQ_ERR_INPUT, "missing file is an input error");
}

static void test_interpolant(void)
{
    struct profile p = {0};
    const char *lin = "0 1\n1 1.5\n3 2.5\n4 3\n";       /* z = 1 + s/2 (mm) */
    ok(profile_load(&p, write_tmp("lin.prof", lin)) == RQ_OK, "linear profile read");
    double worst = 0, slope;
    for (double s = -1e-3; s <= 5e-3; s += 1e-5) {
        double z = profile_height(&p, s, &slope);
        worst = fmax(worst, fabs(z - (1e-3 + 0.5 * s)) + fabs(slope - 0.5) * 1e-3);
    }
    ok(worst < 1e-15, "linear data reproduced exactly, with its slope, and extended");
    profile_release(&p);

    /* A circle sampled every 0.5 mm: heights to 1e-6 m, slopes to 1e-3, monotone. */
    char buf[65536], *w = buf;
    const double R = 13.0;
    for (int i = 0; i <= 40; i++) {
        double s = -10.0 + 0.5 * i;
        w += sprintf(w, "%.12f %.12f\n", s, sqrt(R * R - s * s) - R);
    }
    ok(profile_load(&p, write_tmp("arc.prof", buf)) == RQ_OK, "arc read");
    double wz = 0, ws = 0, prev = -1e9;
    int monotone = 1;
    for (double s = -9.5e-3; s <= 0; s += 1e-5) {   /* inside: the ends use secants */
        double z = profile_height(&p, s, &slope), r = R * 1e-3;
        wz = fmax(wz, fabs(z - (sqrt(r * r - s * s) - r)));
        ws = fmax(ws, fabs(slope - (-s / sqrt(r * r - s * s))));
        monotone &= z >= prev;
        prev = z;
    }
    ok(wz < 1e-6 && ws < 5e-3, "R13 arc: height error %.2g m, slope error %.2g", wz, ws);
    ok(monotone, "monotone data give a monotone interpolant");
    double h = 1e-9, z0 = profile_height(&p, -5e-3 - h, NULL), z1 = profile_height(&p, -5e-3 + h, NULL);
    profile_height(&p, -5e-3, &slope);
    ok(fabs((z1 - z0) / (2 * h) - slope) < 1e-5, "slope continuous at a node (C1)");
    profile_release(&p);
}

static void test_cone_flange(void)
{
    struct cone_flange cf = {.tread_slope_inv = 40, .flange_offset_m = 0.034,
                             .flange_angle_rad = 70 * M_PI / 180, .flange_height_m = 0.028,
                             .root_radius_m = 0.015};
    struct profile p = {0};
    ok(profile_cone_flange(&p, &cf) == RQ_OK, "cone-and-flange generated");
    double slope, z = profile_height(&p, 0.0, &slope);
    ok(fabs(z) < 1e-15 && fabs(slope - 1.0 / 40) < 1e-12, "z(0) = 0 and tread slope 1:40");
    z = profile_height(&p, 0.050, &slope);
    ok(fabs(z - 0.050 / 40) < 1e-12, "tread z = s/40 on the field side");
    ok(fabs(p.z_m[0] + cf.flange_height_m) < 1e-9, "flange tip %.4g m below the tape circle",
       -p.z_m[0]);
    profile_height(&p, p.s_m[0] + 1e-3, &slope);
    ok(fabs(atan(slope) - cf.flange_angle_rad) < 1e-9, "flank at the flange angle");
    /* C1 through the fillet: no slope jump anywhere. */
    double worst = 0;
    for (size_t i = 1; i + 1 < p.n; i++) {
        double d0 = (p.z_m[i] - p.z_m[i - 1]) / (p.s_m[i] - p.s_m[i - 1]);
        double d1 = (p.z_m[i + 1] - p.z_m[i]) / (p.s_m[i + 1] - p.s_m[i]);
        worst = fmax(worst, fabs(atan(d1) - atan(d0)));
    }
    /* The arc itself turns by up to 0.2 mm / (r cos 70 deg) = 0.039 rad per point; a
     * corner without the fillet would turn by 1.2 rad at once. */
    double arc_step = 0.2e-3 / (cf.root_radius_m * cos(cf.flange_angle_rad));
    ok(worst < 1.1 * arc_step, "root fillet: largest slope-angle step between points %.3g rad "
       "(arc %.3g)", worst, arc_step);
    profile_release(&p);
    struct cone_flange bad = cf;
    bad.root_radius_m = 0.2;
    ok(profile_cone_flange(&p, &bad) == RQ_ERR_RUN, "a root radius larger than the tread rejected");
}

/* The committed standard profiles against their standards' headline dimensions. */
static void test_standard_profiles(void)
{
    struct profile w = {0}, r = {0};
    if (profile_load(&w, "models/profiles/s1002.prof") != RQ_OK
        || profile_load(&r, "models/profiles/60e1.prof") != RQ_OK) {
        ok(0, "standard profiles load");
        goto done;
    }
    ok(fabs(profile_height(&w, 0.0, NULL)) < 1e-9, "S1002: z = 0 at the tape circle");
    /* Flange thickness Sd is measured 10 mm below the tape circle from the back face
     * (70 mm inward of the tape circle): 32.5 mm for the new S1002 (EN 13715). */
    double lo = -0.040, hi = -0.035;
    for (int k = 0; k < 60; k++) {
        double mid = 0.5 * (lo + hi);
        if (profile_height(&w, mid, NULL) > -0.010)
            hi = mid;
        else
            lo = mid;
    }
    is_close(0.070 + lo, 0.0325, 2e-5, "S1002: flange thickness 32.5 mm at 10 mm");
    double zmin = 0;
    for (size_t i = 0; i < w.n; i++)
        zmin = fmin(zmin, w.z_m[i]);
    is_close(-zmin, 0.028, 1e-6, "S1002: flange height 28 mm");
    double slope;
    profile_height(&w, -0.039, &slope);
    is_close(atan(slope) * 180 / M_PI, 70.0, 0.01, "S1002: flank at 70 degrees (section E)");

    ok(fabs(profile_height(&r, 0.0, NULL)) < 1e-9, "60E1: z = 0 at the top");
    is_close(profile_height(&r, 0.005, NULL), -0.3 + sqrt(0.09 - 25e-6), 1e-8,
             "60E1: R300 crown");
    lo = -0.040;
    hi = -0.030;
    for (int k = 0; k < 60; k++) {       /* gauge side, 14.3 mm below the top */
        double mid = 0.5 * (lo + hi);
        if (profile_height(&r, mid, NULL) > -0.0143)
            hi = mid;
        else
            lo = mid;
    }
    is_close(lo, -0.036, 1e-5, "60E1: 72 mm wide 14.3 mm below the top (R13 meets the 1:20 side)");
    is_close(profile_height(&r, 0.02, NULL), profile_height(&r, -0.02, NULL), 1e-12,
             "60E1: symmetric head");
done:
    profile_release(&w);
    profile_release(&r);
}

/* 1 if the walk gives profile_height's height and slope (and profile_walk_slope its
 * slope) at s bit for bit. */
static int walk_agrees(struct profile_walk *wk, const struct profile *p, double s)
{
    double z_ref, d_ref, z, d;
    z_ref = profile_height(p, s, &d_ref);
    double d_only = profile_walk_slope(wk, s);
    z = profile_walk_height(wk, s, &d);
    return !memcmp(&z, &z_ref, sizeof z) && !memcmp(&d, &d_ref, sizeof d) &&
           !memcmp(&d_only, &d_ref, sizeof d);
}

/* The walk (profile.h) against profile_height bit for bit: at every node and halfway,
 * beyond both ends, along the rising sweeps of contact_roll.c's gap profiles (u - e, u,
 * u + e, e = 1e-5 m, at 0.1 mm steps, the sweep restarted 0.1 mm further each time), and
 * at pseudo-random jumps both ways. */
static void walk_against_height(const char *name, const struct profile *p)
{
    struct profile_walk wk;
    if (profile_walk_start(&wk, p) != RQ_OK) {
        ok(0, "%s: walk starts", name);
        return;
    }
    long n = 0, bad = 0;
    double s0 = p->s_m[0], s1 = p->s_m[p->n - 1], span = s1 - s0;
    for (size_t i = 0; i < p->n; i++) {
        double at[3] = {p->s_m[i], i + 1 < p->n ? 0.5 * (p->s_m[i] + p->s_m[i + 1]) : s1 + 1e-3,
                        i == 0 ? s0 - 1e-3 : p->s_m[i]};
        for (int k = 0; k < 3; k++, n++)
            bad += !walk_agrees(&wk, p, at[k]);
    }
    for (int shift = 0; shift < 40; shift++)
        for (double u = s0 - 2e-3 + 1e-4 * shift; u < s1 + 2e-3; u += 1e-4)
            for (int k = -1; k <= 1; k++, n++)
                bad += !walk_agrees(&wk, p, u + 1e-5 * k);
    unsigned long x = 12345;
    for (int k = 0; k < 20000; k++, n++) {
        x = x * 6364136223846793005ul + 1442695040888963407ul;
        bad += !walk_agrees(&wk, p, s0 - 0.1 * span + 1.2 * span * (double)(x >> 11) / 9007199254740992.0);
    }
    ok(bad == 0, "%s: the walk is profile_height bit for bit (%ld of %ld abscissae differ)", name, bad, n);
    profile_walk_release(&wk);
}

static void test_walk(void)
{
    const char *file[] = {"models/profiles/s1002.prof", "models/profiles/60e1.prof"};
    for (size_t k = 0; k < sizeof file / sizeof *file; k++) {
        struct profile p = {0}, canted = {0};
        if (profile_load(&p, file[k]) != RQ_OK || profile_rotated(&canted, &p, atan(1.0 / 40)) != RQ_OK) {
            ok(0, "%s loads and cants", file[k]);
            profile_release(&p);
            continue;
        }
        walk_against_height(file[k], &p);
        walk_against_height("canted 1:40", &canted);
        profile_release(&p);
        profile_release(&canted);
    }
    struct cone_flange cf = {.tread_slope_inv = 40, .flange_offset_m = 0.034,
                             .flange_angle_rad = 70 * M_PI / 180, .flange_height_m = 0.028,
                             .root_radius_m = 0.015};
    struct profile p = {0};
    ok(profile_cone_flange(&p, &cf) == RQ_OK, "cone and flange for the walk");
    if (p.n)
        walk_against_height("cone-flange", &p);
    profile_release(&p);
}

/* The SIMPACK reader: the file's own options (mirror, inversion, shift, bounds,
 * units) applied, z down turned to z up, and each malformed line named FILE:LINE. */
static const char *simpack(const char *type, const char *opts, const char *points)
{
    static char buf[4096];
    snprintf(buf, sizeof buf,
             "! test\n  header.begin\n    version = 1\n    type = %s ! 0 rail, 1 wheel\n"
             "  header.end\n  spline.begin\n    file = 'x.txt' ! original\n%s"
             "    units.len.f = +1.0e+03\n    point.begin\n%s    point.end\n  spline.end\n",
             type, opts, points);
    return buf;
}

static void test_simpack(void)
{
    struct profile p = {0};
    const char *pts = "    ! y z weight\n 2.0 -1.0 1.0\n 0.0 0.0\n -3.0 0.5\n";
    ok(profile_load(&p, write_tmp("w.prw", simpack("1", "    mirror.y = 1\n    inversion = 1\n", pts)))
       == RQ_OK, "SIMPACK wheel table read");
    /* mirror.y: y -> -y; z down -> up; sorted by s */
    ok(p.n == 3 && p.s_m[0] == -2e-3 && p.z_m[0] == 1e-3 && p.s_m[2] == 3e-3 && p.z_m[2] == -0.5e-3,
       "mirror.y applied, z turned up, mm to m, sorted by s");
    profile_release(&p);
    ok(profile_load(&p, write_tmp("r.prr", simpack("0", "    shift.y = 1.0\n    shift.z = -1\n"
                                                   "    bound.y.min = -1\n    bound.y.max = 5\n", pts)))
       == RQ_OK && p.n == 2 && p.s_m[0] == 1e-3 && p.s_m[1] == 3e-3 && p.z_m[1] == 2e-3,
       "shift applied before the bounds clip (-3 + 1 = -2 mm clipped)");
    profile_release(&p);
    struct {
        const char *name, *type, *opts, *points, *what;
    } bad[] = {
        {"b1.prw", "1", "", " 1.0 x\n", "a point that is not numbers"},
        {"b2.prw", "1", "    rotate = 0.1\n", pts, "a rotated profile"},
        {"b3.prw", "1", "    mirror.y = 2\n", pts, "mirror.y = 2"},
        {"b4.prw", "2", "", pts, "type = 2"},
        {"b5.prw", "1", "    approx.smooth = 0.5\n", pts, "a smoothed spline"},
        {"b6.prw", "1", "", " 1 0\n 1 2\n", "a repeated y"},
        {"b8.prw", "1", "    junk\n", pts, "a line that is not key = value"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++)
        ok(profile_load(&p, write_tmp(bad[k].name, simpack(bad[k].type, bad[k].opts, bad[k].points)))
           == RQ_ERR_INPUT && p.n == 0, "SIMPACK: %s is an input error (FILE:LINE)", bad[k].what);
    ok(profile_load(&p, write_tmp("b7.prw", "header.begin\ntype = 1\nheader.end\n")) == RQ_ERR_INPUT,
       "SIMPACK: no spline block is an input error");
}

int main(void)
{
    const char *base = getenv("RQ_TMP");
    snprintf(tmpdir, sizeof tmpdir, "%s", base && *base ? base : "/tmp");
    test_reader();
    test_interpolant();
    test_cone_flange();
    test_standard_profiles();
    test_walk();
    test_simpack();
    return tap_done();
}
