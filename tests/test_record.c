/* test_record.c — record readers against SOURCES.md, units, the sine, scaling, baseline,
 * trimming, the search path, K-NET and fixed-width layouts, write/read round trips, the
 * canonical spelling of a spec. */
#include "error.h"
#include "job.h"
#include "record.h"
#include "record_spec.h"
#include "stochastic.h"
#include "tap.h"
#include "textfile.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char tmpdir[512];

static const char *tmp_path(const char *name)
{
    static char buf[4][1024];
    static int i;
    i = (i + 1) % 4;
    snprintf(buf[i], sizeof buf[i], "%s/%s", tmpdir, name);
    return buf[i];
}

static void put(const char *name, const char *text)
{
    ok(textfile_write_atomic(tmp_path(name), text, strlen(text)) == RQ_OK, "wrote %s", name);
}

/* SOURCES.md, per file: rows, dt, signed PGA (gal) at t, duration, the other extreme (gal),
 * padding rows, and the layout detected. PGA tolerance: SOURCES.md prints 2 decimals of gal
 * (0.005) and the files round to 6 significant digits or 4 decimals of g (<= 0.005 gal). */
static const struct expect {
    const char *file;
    size_t npts;
    double dt, pga_gal, t_pga, duration, other_gal;
    size_t pad;
    const char *format, *units;
    double dt_given;
} expected[] = {
    {"chichi-1999-chy101-e.txt", 18001, 0.005, -346.06, 36.985, 90.0, 304.04, 1, "two-column", "g", 0},
    {"elcentro-1940-ns.txt", 1501, 0.02, 341.70, 2.12, 30.0, -263.10, 0, "dollar-header", "gal", 0.02},
    {"kobe-1995-kakogawa-kak090.dat", 4091, 0.01, 338.04, 6.93, 40.90, -256.54, 0, "two-column", NULL, 0},
    {"tianjin-1976-ns.txt", 1920, 0.01, 145.80, 7.64, 19.19, -132.84, 0, "dollar-header", NULL, 0.01},
    {"lomaprieta-1989-gilroy3-000.txt", 7990, 0.005, -544.29, 5.125, 39.945, 526.17, 1, "two-column", "g", 0},
    {"northridge-1994-castaic-orr090.dat", 3989, 0.01, 557.31, 8.14, 39.88, -347.16, 0, "two-column", NULL, 0},
    {"alt/elcentro-1940-ns-peknold-0.02s.at2", 1559, 0.02, -312.66, 2.02, 31.16, NAN, 0, "at2-peknold", NULL, 0},
    {"alt/kobe-1995-kjma-kjm000.at2", 7500, 0.02, -818.10, 8.52, 149.98, 579.00, 0, "at2", NULL, 0},
    {"alt/kobe-1995-nis090.at2", 4096, 0.01, -493.03, 7.09, 40.95, 319.94, 0, "at2-old", NULL, 0},
    /* section 10, NGA-West2 RSN6: SOURCES.md gives the PGA to 0.1 gal (-275.4, -206.7,
     * -174.7); the files' values to 0.01 gal round to those */
    {"alt/elcentro-1940-rsn6-180.at2", 5372, 0.01, -275.37, 2.18, 53.71, NAN, 0, "at2", NULL, 0},
    {"alt/elcentro-1940-rsn6-270.at2", 5346, 0.01, -206.67, 11.51, 53.45, NAN, 0, "at2", NULL, 0},
    {"alt/elcentro-1940-rsn6-up.at2", 5378, 0.01, -174.69, 3.37, 53.77, NAN, 0, "at2", NULL, 0},
};

static const struct expect *find_expected(const char *rel)
{
    for (size_t i = 0; i < sizeof expected / sizeof expected[0]; i++)
        if (!strcmp(expected[i].file, rel))
            return &expected[i];
    return NULL;
}

/* The extreme of the other sign, in gal. */
static double other_extreme(const struct record *r, double sign)
{
    double m = 0;
    for (size_t k = 0; k < r->npts; k++)
        if (sign * r->accel_m_s2[k] > sign * m)
            m = r->accel_m_s2[k];
    return m * 100;
}

static void check_file(const char *shared, const struct expect *e)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", shared, e->file);
    struct record_options o = {NULL, 0, RECORD_BASELINE_NONE, NULL, e->units, e->dt_given, 0, NULL, 0};
    struct record r;
    if (!ok(record_load(&r, path, &o) == RQ_OK, "%s: read", e->file))
        return;
    double sp, tp;
    record_pga(&r, &sp, &tp);
    ok(!strcmp(r.format, e->format), "%s: layout %s detected (got %s)", e->file, e->format, r.format);
    ok(r.npts == e->npts, "%s: npts %zu (got %zu)", e->file, e->npts, r.npts);
    is_rel(r.dt_s, e->dt, 1e-12, "dt as SOURCES.md");
    is_close(sp * 100, e->pga_gal, 0.006, "signed PGA (gal) as SOURCES.md");
    is_close(tp, e->t_pga, 1e-9, "time of PGA as SOURCES.md");
    is_close(record_duration_s(&r), e->duration, 1e-9, "duration as SOURCES.md");
    if (!isnan(e->other_gal))
        is_close(other_extreme(&r, e->other_gal > 0 ? 1 : -1), e->other_gal, 0.006,
                 "extreme of the other sign as SOURCES.md");
    ok(r.pad_rows == e->pad, "%s: %zu padding row(s)", e->file, e->pad);
    record_release(&r);
}

static void test_shared(void)
{
    const char *shared = getenv("RQ_SHARED");
    if (!shared || !*shared) {
        ok(1, "# SKIP ../shared/records absent: real records not checked");
        return;
    }
    for (size_t i = 0; i < sizeof expected / sizeof expected[0]; i++)
        check_file(shared, &expected[i]);
    /* every data file there is in the table above (a new file needs its numbers) */
    const char *dirs[] = {"", "alt/"};
    for (int d = 0; d < 2; d++) {
        char dir[2048];
        snprintf(dir, sizeof dir, "%s/%s", shared, dirs[d]);
        DIR *dp = opendir(dir);
        if (!ok(dp != NULL, "open %s", dir))
            continue;
        struct dirent *de;
        while ((de = readdir(dp))) {
            char rel[600];
            if (de->d_name[0] == '.' || strstr(de->d_name, ".md") || !strcmp(de->d_name, "alt"))
                continue;
            snprintf(rel, sizeof rel, "%s%s", dirs[d], de->d_name);
            ok(find_expected(rel) != NULL, "%s has its SOURCES.md numbers in this test", rel);
        }
        closedir(dp);
    }
    /* the manifests read the same records (search path from the manifest's directory) */
    static const char *const man[][2] = {
        {"records/chichi-1999-chy101-e.rec", "chichi-1999-chy101-e.txt"},
        {"records/elcentro-1940-ns.rec", "elcentro-1940-ns.txt"},
        {"records/kobe-1995-kakogawa-kak090.rec", "kobe-1995-kakogawa-kak090.dat"},
        {"records/tianjin-1976-ns.rec", "tianjin-1976-ns.txt"},
        {"records/lomaprieta-1989-gilroy3-000.rec", "lomaprieta-1989-gilroy3-000.txt"},
        {"records/northridge-1994-castaic-orr090.rec", "northridge-1994-castaic-orr090.dat"},
        {"records/elcentro-1940-ns-peknold.rec", "alt/elcentro-1940-ns-peknold-0.02s.at2"},
        {"records/kobe-1995-kjma-kjm000.rec", "alt/kobe-1995-kjma-kjm000.at2"},
        {"records/kobe-1995-nishiakashi-nis090.rec", "alt/kobe-1995-nis090.at2"},
    };
    int paper = 0;
    for (size_t i = 0; i < sizeof man / sizeof man[0]; i++) {
        struct record r;
        const struct expect *e = find_expected(man[i][1]);
        if (!ok(record_load(&r, man[i][0], NULL) == RQ_OK, "%s loads", man[i][0]))
            continue;
        double sp;
        record_pga(&r, &sp, NULL);
        is_close(sp * 100, e->pga_gal, 0.006, "manifest: PGA as its file");
        ok(r.npts == e->npts && r.source && r.licence && r.match && r.paper_slot && isfinite(r.cut_s) &&
           isfinite(r.paper_pga_gal), "%s: npts, source, licence, match, slot, cut, paper PGA", man[i][0]);
        paper += r.role && !strcmp(r.role, "paper");
        record_release(&r);
    }
    ok(paper == 6, "six manifests have role = paper (got %d)", paper);
    /* the paper's cut: Kobe 25 s keeps its peak at 6.93 s */
    struct record_options cut = {NULL, 25, RECORD_BASELINE_NONE, NULL, NULL, 0, 0, NULL, 0};
    struct record r;
    if (ok(record_load(&r, "records/kobe-1995-kakogawa-kak090.rec", &cut) == RQ_OK, "Kobe cut to 25 s")) {
        ok(r.npts == 2501 && r.npts_file == 4091, "25 s at 0.01 s: 2501 samples of 4091");
        double sp;
        record_pga(&r, &sp, NULL);
        is_close(sp * 100, 338.04, 0.006, "PGA kept by the 25 s cut");
        record_release(&r);
    }
}

static void test_sine(void)
{
    struct record r;
    if (!ok(record_load(&r, "sine:5:2", NULL) == RQ_OK, "sine:5:2 loads"))
        return;
    ok(r.npts == 1001 && r.dt_s == 1.0 / 400, "5 cycles at 2 Hz: 1001 samples, dt = 1/(200 f)");
    double sp, tp;
    ok(record_pga(&r, &sp, &tp) == 1.0 && sp == 1.0 && tp == 0.125, "peak exactly +1 m/s^2 at T/4");
    ok(r.accel_m_s2[0] == 0 && r.accel_m_s2[1000] == 0 && r.accel_m_s2[200] == 0, "exact zeros at cycle ends");
    is_close(record_duration_s(&r), 2.5, 1e-15, "duration 5 cycles / 2 Hz");
    ok(record_accel_at(&r, 2.6) == 0 && record_accel_at(&r, -0.1) == 0, "zero before 0 and after the last cycle");
    is_close(record_accel_at(&r, 0.125), 1.0, 0, "accel_at a sample");
    is_close(record_accel_at(&r, 0.5 * (r.dt_s * 10 + r.dt_s * 11)),
             0.5 * (r.accel_m_s2[10] + r.accel_m_s2[11]), 1e-15, "linear interpolation midway");
    is_close(record_accel_at(&r, 0.1), sin(2 * M_PI * 2 * 0.1), 1e-12, "accel_at = sin(2 pi f t)");
    ok(record_scale_to_pga(&r, 0.3 * RQ_G_M_S2) == RQ_OK, "scale to 0.3 g");
    ok(record_pga(&r, NULL, NULL) == 0.3 * RQ_G_M_S2, "|peak| equals 0.3 g exactly");
    record_release(&r);
    ok(record_load(&r, "sine:2.5:1:0.01", NULL) == RQ_OK && r.npts == 251 && r.dt_s == 0.01,
       "sine with an explicit dt");
    record_release(&r);
    ok(record_load(&r, "sine:5", NULL) == RQ_ERR_INPUT, "sine without a frequency rejected");
    ok(record_load(&r, "sine:5:-2", NULL) == RQ_ERR_INPUT, "negative frequency rejected");
    ok(record_load(&r, "sine:1e12:100", NULL) == RQ_ERR_INPUT, "absurd sample count refused");
}

static void test_units(void)
{
    ok(record_units_factor("g") == RQ_G_M_S2 && RQ_G_M_S2 == 9.80665, "1 g = 9.80665 m/s^2");
    ok(record_units_factor("gal") == 0.01 && record_units_factor("cm/s^2") == 0.01, "1 gal = 0.01 m/s^2");
    ok(record_units_factor("m/s2") == 1 && record_units_factor("M/S^2") == 1, "m/s^2 unchanged");
    ok(record_units_factor("ft/s2") == 0, "unknown units rejected");
    /* the same motion in three units reads the same in m/s^2 */
    put("u_g.txt", "Accel[g]\n0.1\n-0.2\n0.05\n");
    put("u_gal.txt", "98.0665\n-196.133\n49.03325\n");
    put("u_ms2.txt", "0.980665\n-1.96133\n0.4903325\n");
    struct record a, b, c;
    struct record_options og = {NULL, 0, RECORD_BASELINE_NONE, NULL, NULL, 0.01, 0, NULL, 0};
    struct record_options ogal = {NULL, 0, RECORD_BASELINE_NONE, NULL, "gal", 0.01, 0, NULL, 0};
    struct record_options oms = {NULL, 0, RECORD_BASELINE_NONE, NULL, "m/s2", 0.01, 0, NULL, 0};
    ok(record_load(&a, tmp_path("u_g.txt"), &og) == 0 && record_load(&b, tmp_path("u_gal.txt"), &ogal) == 0 &&
       record_load(&c, tmp_path("u_ms2.txt"), &oms) == 0, "three unit files load");
    int same = a.npts == 3 && b.npts == 3 && c.npts == 3;
    for (size_t k = 0; same && k < 3; k++)
        same = fabs(a.accel_m_s2[k] - b.accel_m_s2[k]) < 1e-14 && fabs(a.accel_m_s2[k] - c.accel_m_s2[k]) < 1e-14;
    ok(same, "g, gal and m/s^2 files agree in m/s^2");
    ok(a.units && !strcmp(a.units, "g"), "units 'g' read from the '[g]' header");
    is_close(a.accel_m_s2[1], -0.2 * 9.80665, 1e-15, "-0.2 g = -1.96133 m/s^2");
    record_release(&a);
    record_release(&b);
    record_release(&c);
    struct record_options clash = {NULL, 0, RECORD_BASELINE_NONE, NULL, "gal", 0.01, 0, NULL, 0};
    ok(record_load(&a, tmp_path("u_g.txt"), &clash) == RQ_ERR_INPUT, "units given that contradict the header are rejected");
}

static void test_baseline_trim(void)
{
    /* a = 1 + 2 t (m/s^2) exactly linear: mean leaves the slope, linear leaves zero */
    put("lin.txt", "# t (s), a (m/s^2)\n0 1\n0.5 2\n1 3\n1.5 4\n2 5\n");
    struct record r;
    struct record_options om = {NULL, 0, RECORD_BASELINE_MEAN, NULL, NULL, 0, 0, NULL, 0};
    struct record_options ol = {NULL, 0, RECORD_BASELINE_LINEAR, NULL, NULL, 0, 0, NULL, 0};
    struct record_options ot = {NULL, 1.0, RECORD_BASELINE_NONE, NULL, NULL, 0, 0, NULL, 0};
    if (ok(record_load(&r, tmp_path("lin.txt"), &om) == RQ_OK, "two-column m/s^2 with '#' header")) {
        double s = 0;
        for (size_t k = 0; k < r.npts; k++)
            s += r.accel_m_s2[k];
        ok(fabs(s) < 1e-14 && r.accel_m_s2[0] == -2 && r.accel_m_s2[4] == 2, "mean baseline: a - 3");
        record_release(&r);
    }
    if (ok(record_load(&r, tmp_path("lin.txt"), &ol) == RQ_OK, "linear baseline")) {
        double m = 0;
        for (size_t k = 0; k < r.npts; k++)
            m = fmax(m, fabs(r.accel_m_s2[k]));
        ok(m < 1e-14, "linear baseline removes a + b t exactly (max %g)", m);
        record_release(&r);
    }
    if (ok(record_load(&r, tmp_path("lin.txt"), &ot) == RQ_OK, "trim to 1 s")) {
        ok(r.npts == 3 && r.npts_file == 5 && r.accel_m_s2[2] == 3, "trim keeps t <= 1 s (3 samples)");
        record_release(&r);
    }
}

static void test_layouts(void)
{
    /* K-NET: counts * 2000 / 8388608 gal, minus the mean; dt = 1 / Sampling Freq */
    put("k.knet", "Origin Time       2011/03/11 14:46:00\nLat.              38.103\n"
                  "Sampling Freq(Hz) 100Hz\nDuration Time(s)  300\nDir.              N-S\n"
                  "Scale Factor      2000(gal)/8388608\nMax. Acc. (gal)   0.1\n"
                  "Last Correction   2011/03/11 14:46:44\nMemo.\n  100  200  300  400\n  500\n");
    struct record r;
    if (ok(record_load(&r, tmp_path("k.knet"), NULL) == RQ_OK, "K-NET file")) {
        ok(!strcmp(r.format, "knet") && r.npts == 5 && r.dt_s == 0.01, "K-NET: 5 samples at 100 Hz");
        is_close(r.accel_m_s2[0], (100.0 - 300.0) * 2000.0 / 8388608.0 * 0.01, 1e-18, "K-NET: (count - mean) * A/B gal");
        is_close(r.accel_m_s2[4], 200.0 * 2000.0 / 8388608.0 * 0.01, 1e-18, "K-NET: last sample");
        record_release(&r);
    }
    /* Peknold 8F10.5: values that touch are read by columns */
    put("touch.at2", "Data\n8F10.5 layout\nThe units are (g)\nNPTS=     3, DT= .01000 SEC\n"
                     "  -0.12345-10.23456   0.00100\n");
    if (ok(record_load(&r, tmp_path("touch.at2"), NULL) == RQ_OK, "fixed-width AT2 with touching values")) {
        ok(!strcmp(r.format, "at2-peknold") && r.npts == 3, "3 fixed-width values");
        is_close(r.accel_m_s2[1], -10.23456 * 9.80665, 1e-12, "second field -10.23456 g");
        record_release(&r);
    }
    /* Fortran D exponent and an old-layout AT2 */
    put("old.at2", "PEER\nX\nUNITS OF G\n3    0.0050    NPTS, DT\n 0.1D-01 -0.2E-01 0.3\n");
    if (ok(record_load(&r, tmp_path("old.at2"), NULL) == RQ_OK, "old AT2 layout")) {
        ok(!strcmp(r.format, "at2-old") && r.npts == 3 && r.dt_s == 0.005, "old AT2: NPTS, DT before labels");
        is_close(r.accel_m_s2[0], 0.01 * 9.80665, 1e-15, "Fortran D exponent read");
        record_release(&r);
    }
    /* the search path: a manifest in one directory, its data in another */
    char dir[1100];
    snprintf(dir, sizeof dir, "%s/data", tmpdir);
    char cmd[1300];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
    ok(system(cmd) == 0, "data directory");
    put("data/d.txt", "1\n-2\n3\n");
    put("m.rec", "name = m\nfile = d.txt\nunits = gal\ndt = 0.01\n");
    struct record_options os = {dir, 0, RECORD_BASELINE_NONE, NULL, NULL, 0, 0, NULL, 0};
    ok(record_load(&r, tmp_path("m.rec"), &os) == RQ_OK && r.npts == 3 && r.accel_m_s2[1] == -0.02,
       "manifest's file found on --records");
    record_release(&r);
    ok(record_load(&r, tmp_path("m.rec"), NULL) == RQ_ERR_INPUT, "without the path the file is not found");
    setenv("RAILQUAKE_RECORDS", dir, 1);
    ok(record_load(&r, tmp_path("m.rec"), NULL) == RQ_OK, "manifest's file found on $RAILQUAKE_RECORDS");
    record_release(&r);
    unsetenv("RAILQUAKE_RECORDS");
}

static int same_samples(const struct record *a, const struct record *b)
{
    return a->npts == b->npts && !memcmp(a->accel_m_s2, b->accel_m_s2, a->npts * sizeof(double));
}

static void test_round_trip(void)
{
    const char *specs[] = {"sine:5:2", "sine:3:0.7:0.013", "stochastic:records/medium-soil.site:3"};
    for (size_t i = 0; i < 3; i++) {
        struct record a, b;
        if (!ok(record_load(&a, specs[i], NULL) == RQ_OK, "%s loads", specs[i]))
            continue;
        record_scale_to_pga(&a, 0.05 * RQ_G_M_S2);
        const char *p = tmp_path("rt.txt");
        ok(record_write(&a, p) == RQ_OK, "record_write %s", specs[i]);
        if (ok(record_load(&b, p, NULL) == RQ_OK, "read back")) {
            ok(same_samples(&a, &b), "%s: identical samples after write/read", specs[i]);
            is_rel(b.dt_s, a.dt_s, 1e-13, "dt after write/read");
            ok(!strcmp(b.units, "m/s2"), "units m/s^2 from the written header");
            record_release(&b);
        }
        record_release(&a);
    }
}

static void test_scaling(void)
{
    const char *specs[] = {"sine:5:2", "stochastic:records/medium-soil.site:11", "records/elcentro-1940-ns.rec",
                           "records/chichi-1999-chy101-e.rec", "records/northridge-1994-castaic-orr090.rec"};
    const double targets[] = {0.01, 0.05, 0.1, 0.3};
    const char *shared = getenv("RQ_SHARED");
    for (size_t i = 0; i < 5; i++) {
        if (i >= 2 && (!shared || !*shared))
            break;
        for (size_t j = 0; j < 4; j++) {
            struct record r;
            if (record_load(&r, specs[i], NULL) != RQ_OK)
                continue;
            double sp0, sp1, t0, t1;
            record_pga(&r, &sp0, &t0);
            record_scale_to_pga(&r, targets[j] * RQ_G_M_S2);
            double p = record_pga(&r, &sp1, &t1);
            ok(fabs(p - targets[j] * RQ_G_M_S2) <= 1e-12 * targets[j] * RQ_G_M_S2 && t1 == t0 &&
               (sp1 > 0) == (sp0 > 0), "%s to %g g: |peak| exact to 1e-12, same time and sign", specs[i], targets[j]);
            record_release(&r);
        }
    }
}

static void test_stochastic_basic(void)
{
    struct record a, b, c;
    ok(record_load(&a, "stochastic:records/medium-soil.site:42", NULL) == RQ_OK &&
       record_load(&b, "stochastic:records/medium-soil.site:42", NULL) == RQ_OK &&
       record_load(&c, "stochastic:records/medium-soil.site:43", NULL) == RQ_OK, "stochastic motions load");
    ok(same_samples(&a, &b), "same seed: the same bytes");
    ok(!same_samples(&a, &c), "another seed: another motion");
    ok(a.npts == 3001 && a.dt_s == 0.01 && record_pga(&a, NULL, NULL) == 1.0, "30 s at 0.01 s, |peak| = 1 m/s^2");
    record_release(&a);
    record_release(&b);
    record_release(&c);
    ok(record_load(&a, "stochastic:records/medium-soil.site:x", NULL) == RQ_ERR_INPUT, "bad seed rejected");
    ok(record_load(&a, "stochastic:nowhere.site", NULL) == RQ_ERR_INPUT, "missing site file rejected");
}

/* One spelling per motion (record_spec.h), run in the project (tests/run.sh's directory):
 * the spellings the shipped campaigns use are canonical, a malformed spec is left as
 * written, and the canonical form of a canonical spec is itself. */
static void test_spec(void)
{
    static const char *const cases[][2] = {
        {"records/elcentro-1940-ns.rec", "records/elcentro-1940-ns.rec"},
        {"sine:5:1", "sine:5:1"}, {"sine:5:0.354", "sine:5:0.354"}, {"sine:5:1.12", "sine:5:1.12"},
        {"stochastic:records/medium-soil.site:1", "stochastic:records/medium-soil.site:1"},
        {"none", "none"}, {"elcentro-1940-ns.txt", "elcentro-1940-ns.txt"},
        {"./records//elcentro-1940-ns.rec", "records/elcentro-1940-ns.rec"},
        {"models/../records/./elcentro-1940-ns.rec", "records/elcentro-1940-ns.rec"},
        {"sine:10:2", "sine:10:2"}, {"sine:1e3:2.50", "sine:1000:2.5"},
        {"sine:5:2:0.00250", "sine:5:2"}, {"sine:5:2:0.0020", "sine:5:2:0.002"}, {"sine:5:0.1234567890123", "sine:5:0.1234567890123"},
        {"stochastic:./records/soft-soil.site", "stochastic:records/soft-soil.site:1"},
        {"stochastic:records/soft-soil.site:007", "stochastic:records/soft-soil.site:7"},
        {"/nowhere//a/./b.rec", "/nowhere/a/b.rec"}, {"/nowhere/a/../b.rec", "/nowhere/a/../b.rec"},
        {"../nowhere/./b.rec", "../nowhere/b.rec"}, {"./nowhere.dat", "./nowhere.dat"},
        {"sine:0:2", "sine:0:2"}, {"sine:5", "sine:5"}, {"sine:5:1:0.01:2", "sine:5:1:0.01:2"},
        {"sine:5:x", "sine:5:x"}, {"stochastic:records/soft-soil.site:-1", "stochastic:records/soft-soil.site:-1"},
        {"stochastic:", "stochastic:"},
    };
    char cwd[4096], abs[8192];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *c = NULL, *again = NULL;
        int rc = record_spec_canonical(cases[i][0], &c);
        ok(rc == RQ_OK && !strcmp(c, cases[i][1]), "'%s' -> '%s' (got '%s')", cases[i][0], cases[i][1],
           c ? c : "");
        ok(rc == RQ_OK && record_spec_canonical(c, &again) == RQ_OK && !strcmp(again, c),
           "... which is its own canonical form");
        free(c);
        free(again);
    }
    char *c = NULL;
    ok(getcwd(cwd, sizeof cwd) != NULL, "the current directory");
    snprintf(abs, sizeof abs, "%s//records/elcentro-1940-ns.rec", cwd);
    ok(record_spec_canonical(abs, &c) == RQ_OK && !strcmp(c, "records/elcentro-1940-ns.rec"),
       "an absolute path inside the current directory is made relative to it (got '%s')", c ? c : "");
    free(c);
}

int main(void)
{
    const char *base = getenv("RQ_TMP") ? getenv("RQ_TMP") : "/tmp";
    snprintf(tmpdir, sizeof tmpdir, "%s/record.XXXXXX", base);
    if (!mkdtemp(tmpdir))
        return 1;
    test_sine();
    test_units();
    test_baseline_trim();
    test_layouts();
    test_round_trip();
    test_scaling();
    test_stochastic_basic();
    test_spec();
    test_shared();
    return tap_done();
}
