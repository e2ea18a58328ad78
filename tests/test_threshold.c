/* test_threshold.c — first crossings on synthetic curves whose answer is known exactly:
 * max Q/P linear in PGA crosses a limit L at (L - a) / b; PGV and SI scale with PGA, so
 * their thresholds are the same line at the crossing. Also "not reached", "at lowest
 * level", the governing row, unsorted input, duplicate and missing levels, limit
 * parsing, and the CSV written for spreadsheets. */
#include "csv.h"
#include "error.h"
#include "reduce.h"
#include "tap.h"
#include "threshold.h"

#include <string.h>

/* Ten levels 10 ... 100 gal with value a + b * pga. */
static void linear_points(struct threshold_point *pts, double a, double b)
{
    for (int i = 0; i < 10; i++) {
        double pga = 10.0 * (i + 1);
        pts[i].pga_gal = pga;
        pts[i].value = a + b * pga;
        pts[i].pgv_cm_s = 0.12 * pga;
        pts[i].si_cm = 0.25 * pga;
    }
}

static void test_cross_linear(void)
{
    struct threshold_point pts[10];
    struct threshold_crossing c;
    linear_points(pts, 0.05, 0.003);
    const double limits[] = {0.10, 0.15, 0.20, 0.25, 0.30};
    for (size_t k = 0; k < 5; k++) {
        double want = (limits[k] - 0.05) / 0.003;
        threshold_cross(pts, 10, limits[k], &c);
        char what[96];
        snprintf(what, sizeof what, "Q/P %.2f reached at (L - a) / b = %.4f gal", limits[k], want);
        ok(c.status == THRESHOLD_REACHED, "status reached for %.2f", limits[k]);
        is_close(c.pga_gal, want, 1e-9, what);
        is_close(c.pga_g, want / 980.665, 1e-12, "the same in g");
        is_close(c.pgv_cm_s, 0.12 * want, 1e-9, "PGV at the crossing");
        is_close(c.si_cm, 0.25 * want, 1e-9, "SI at the crossing");
        ok(c.lower_gal < want + 1e-9 && want <= c.upper_gal + 1e-9 && c.upper_gal - c.lower_gal == 10.0,
           "bracketed by the two levels around it");
    }
    threshold_cross(pts, 10, 0.40, &c);
    ok(c.status == THRESHOLD_NOT_REACHED && isnan(c.pga_gal) && c.max_level_gal == 100.0,
       "0.40 not reached up to 100 gal, no PGA given");
    threshold_cross(pts, 10, 0.06, &c);
    ok(c.status == THRESHOLD_AT_LOWEST && c.pga_gal == 10.0 && isnan(c.lower_gal),
       "a limit met at the lowest level is bounded by it");
    threshold_cross(pts, 0, 0.2, &c);
    ok(c.status == THRESHOLD_NO_DATA && c.levels == 0, "no levels: no data");
}

static void test_cross_shapes(void)
{
    struct threshold_point pts[10];
    struct threshold_crossing c;
    /* up through 0.2 between 20 and 30 gal, down again, up again later: the first counts */
    const double v[] = {0.10, 0.18, 0.26, 0.15, 0.12, 0.30, 0.35, 0.40, 0.45, 0.50};
    linear_points(pts, 0, 0);
    for (int i = 0; i < 10; i++)
        pts[i].value = v[i];
    threshold_cross(pts, 10, 0.20, &c);
    is_close(c.pga_gal, 20.0 + 10.0 * (0.02 / 0.08), 1e-12, "first crossing of a non-monotone curve");
    ok(c.levels == 10, "all levels counted after the crossing");
    pts[1].value = NAN; /* a level without a value: interpolate across it */
    threshold_cross(pts, 10, 0.20, &c);
    is_close(c.pga_gal, 10.0 + 20.0 * (0.10 / 0.16), 1e-12, "a missing level is skipped");
    ok(c.levels == 9 && c.lower_gal == 10.0 && c.upper_gal == 30.0, "bracket spans the gap");
}

static struct reduce_row make_row(const char *record, const char *state, double pga, double qp,
                                  double unloading, double pgv_per_gal)
{
    struct reduce_row r;
    memset(&r, 0, sizeof r);
    peaks_init(&r.p);
    static int id;
    snprintf(r.p.job_id, sizeof r.p.job_id, "j%015x", ++id);
    snprintf(r.p.model, sizeof r.p.model, "2d");
    snprintf(r.p.state, sizeof r.p.state, "%s", state);
    snprintf(r.p.record, sizeof r.p.record, "%s", record);
    r.p.pga_gal = pga;
    r.p.pga_g = pga / 980.665;
    r.p.speed_kmh = 0;
    r.p.max_qp = qp;
    r.p.max_unloading = unloading;
    r.p.pgv_cm_s = pgv_per_gal * pga;
    r.p.si_cm = 2 * pgv_per_gal * pga;
    return r;
}

static const struct threshold_row *find(const struct threshold_table *t, int governing,
                                        const char *record, enum threshold_index ix, double limit)
{
    for (size_t i = 0; i < t->count; i++) {
        const struct threshold_row *r = &t->rows[i];
        if (r->governing == governing && r->index == ix && fabs(r->limit - limit) < 1e-12 &&
            (!record || !strcmp(r->record, record)))
            return r;
    }
    return NULL;
}

static void build_set(struct reduce_set *s)
{
    memset(s, 0, sizeof *s);
    /* added in a scrambled order: levels descending, records interleaved, other states */
    for (int i = 10; i >= 1; i--) {
        double pga = 10.0 * i;
        struct reduce_row x = make_row("x.rec", "C", pga, 0.05 + 0.003 * pga, 0.004 * pga, 0.12);
        struct reduce_row y = make_row("y.rec", "C", pga, 0.02 + 0.002 * pga, 0.003 * pga, 0.05);
        struct reduce_row a = make_row("x.rec", "A", pga, 5.0, 5.0, 0.12);
        reduce_add(s, (i % 2) ? &x : &y);
        reduce_add(s, &a);
        reduce_add(s, (i % 2) ? &y : &x);
    }
    /* a repeated level keeps the larger value; a smaller duplicate changes nothing */
    struct reduce_row dup = make_row("x.rec", "C", 50.0, 0.01, 0.0, 0.12);
    reduce_add(s, &dup);
}

static void test_table(void)
{
    struct reduce_set s;
    struct threshold_limits lim;
    struct threshold_table t;
    build_set(&s);
    threshold_limits_default(&lim);
    ok(threshold_compute(&t, &s, &lim) == RQ_OK, "threshold table from unsorted rows");
    ok(t.curves == 2, "two State C curves (State A rows ignored)");
    ok(t.count == 3 * (5 + 4), "per record and governing: 5 Q/P and 4 dP/P limits each");
    const struct threshold_row *g = find(&t, 1, NULL, THRESHOLD_QP, 0.20);
    ok(g && !strcmp(g->record, "x.rec"), "governing Q/P 0.20 is record x");
    if (g) {
        is_close(g->c.pga_gal, 50.0, 1e-9, "governing threshold 50 gal");
        ok(g->warning, "Q/P 0.20 governing row is the warning threshold");
        /* PGV: x reaches at 50 gal (6.0 cm/s), y at 90 gal (4.5 cm/s): y governs PGV */
        is_close(g->c.pgv_cm_s, 4.5, 1e-9, "governing PGV is the minimum over records");
        ok(g->pgv_record && !strcmp(g->pgv_record, "y.rec"), "PGV governed by y");
        is_close(g->c.si_cm, 9.0, 1e-9, "governing SI is the minimum over records");
    }
    const struct threshold_row *y = find(&t, 0, "y.rec", THRESHOLD_QP, 0.30);
    ok(y && y->c.status == THRESHOLD_NOT_REACHED, "y does not reach 0.30 up to 100 gal");
    g = find(&t, 1, NULL, THRESHOLD_QP, 0.30);
    ok(g && !strcmp(g->record, "x.rec") && fabs(g->c.pga_gal - 250.0 / 3.0) < 1e-9 && !g->note[0],
       "governing 0.30 from the record that reaches it");
    g = find(&t, 1, NULL, THRESHOLD_QP, 0.10);
    ok(g && !g->warning, "other limits are not the warning threshold");
    g = find(&t, 1, NULL, THRESHOLD_UNLOADING, 0.3);
    ok(g && !strcmp(g->record, "x.rec") && fabs(g->c.pga_gal - 75.0) < 1e-9,
       "dP/P 0.3 governed by x at 75 gal");
    g = find(&t, 1, NULL, THRESHOLD_UNLOADING, 0.6);
    ok(g && g->c.status == THRESHOLD_NOT_REACHED && g->note[0],
       "dP/P 0.6: nobody reaches it, said so");
    const struct threshold_row *x50 = find(&t, 0, "x.rec", THRESHOLD_QP, 0.20);
    ok(x50 && x50->c.levels == 10, "duplicate level merged (10 levels, not 11)");

    /* the CSV, read back as a spreadsheet would */
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    threshold_write_csv(&t, fp);
    fclose(fp);
    struct csv_table c;
    ok(csv_parse(&c, "thresholds.csv", buf, len) == RQ_OK && c.rows == t.count,
       "thresholds.csv parses, one row per table row");
    int found = 0;
    for (size_t r = 0; r < c.rows; r++)
        if (!strcmp(csv_cell(&c, r, csv_column(&c, "warning_threshold")), "yes")) {
            found++;
            ok(!strcmp(csv_cell(&c, r, csv_column(&c, "row_type")), "governing") &&
               !strcmp(csv_cell(&c, r, csv_column(&c, "pga_gal")), "50"),
               "CSV warning row: governing, pga_gal 50");
        }
    ok(found == 1, "exactly one warning row");
    ok(strstr(buf, "not reached") != NULL, "\"not reached\" written out");
    csv_release(&c);
    free(buf);
    threshold_release(&t);

    /* --qp-limits without 0.20: the warning limit is added */
    lim.nqp = 1;
    lim.qp[0] = 0.3;
    ok(threshold_compute(&t, &s, &lim) == RQ_OK && find(&t, 1, NULL, THRESHOLD_QP, 0.20) &&
       find(&t, 1, NULL, THRESHOLD_QP, 0.20)->warning, "0.20 always computed");
    threshold_release(&t);
    reduce_release(&s);
}

static void test_untested_record(void)
{
    struct reduce_set s = {0};
    /* z only run up to 20 gal: it could cross 0.2 below x's 50 gal */
    for (int i = 1; i <= 10; i++) {
        struct reduce_row x = make_row("x.rec", "C", 10.0 * i, 0.05 + 0.003 * 10 * i, 0, 0.1);
        reduce_add(&s, &x);
    }
    for (int i = 1; i <= 2; i++) {
        struct reduce_row z = make_row("z.rec", "C", 10.0 * i, 0.1, 0, 0.1);
        reduce_add(&s, &z);
    }
    struct threshold_limits lim;
    struct threshold_table t;
    threshold_limits_default(&lim);
    threshold_compute(&t, &s, &lim);
    const struct threshold_row *g = find(&t, 1, NULL, THRESHOLD_QP, 0.20);
    ok(g && strstr(g->note, "z.rec") != NULL, "a record stopped below the threshold is named");
    threshold_release(&t);
    reduce_release(&s);
}

/* Levels without a result: y runs 10-40 gal (max Q/P 0.04-0.10) and its 50 and 60 gal
 * jobs failed, x's 70 gal job is not done below x's crossing. y's 0.20 is "incomplete",
 * not "not reached"; x's 0.20 still crosses between its levels; the governing dP/P 0.3,
 * which no record reaches, is incomplete too; a failed job of another params set, or
 * below y's highest level, leaves y "not reached". */
static void test_missing_levels(void)
{
    struct reduce_set s = {0};
    for (int i = 1; i <= 10; i++) {
        struct reduce_row x = make_row("x.rec", "C", 10.0 * i, 0.01 + 0.0035 * 10 * i, 0, 0.1);
        if (i != 7)
            reduce_add(&s, &x);
        struct reduce_row y = make_row("y.rec", "C", 10.0 * i, 0.002 * 10 * i + 0.02, 0, 0.1);
        if (i <= 4)
            reduce_add(&s, &y);
    }
    struct reduce_row m[4] = {make_row("y.rec", "C", 50.0, NAN, NAN, 0.1), make_row("y.rec", "C", 60.0, NAN, NAN, 0.1),
                              make_row("x.rec", "C", 70.0, NAN, NAN, 0.1), make_row("y.rec", "C", 90.0, NAN, NAN, 0.1)};
    snprintf(m[3].params, sizeof m[3].params, "other.params");
    s.missing = m;
    s.n_missing = 4;
    struct threshold_limits lim;
    struct threshold_table t;
    threshold_limits_default(&lim);
    ok(threshold_compute(&t, &s, &lim) == RQ_OK, "threshold table with missing levels");
    const struct threshold_row *y = find(&t, 0, "y.rec", THRESHOLD_QP, 0.20);
    ok(y && y->c.status == THRESHOLD_INCOMPLETE && y->c.missing_above == 2 && y->c.max_level_gal == 40.0,
       "y, run to 40 gal, its 50 and 60 gal jobs failed: 0.20 incomplete, 2 levels missing");
    ok(y && strstr(y->note, "2 levels above 40 gal failed or not done") != NULL, "... said in its note");
    ok(!strcmp(threshold_status_name(THRESHOLD_INCOMPLETE), "incomplete"), "... written 'incomplete'");
    const struct threshold_row *x = find(&t, 0, "x.rec", THRESHOLD_QP, 0.20);
    ok(x && x->c.status == THRESHOLD_REACHED && fabs(x->c.pga_gal - 54.2857142857) < 1e-6,
       "x crosses 0.20 at 54.3 gal between its levels (its 70 gal job missing above)");
    const struct threshold_row *g = find(&t, 1, NULL, THRESHOLD_QP, 0.20);
    ok(g && g->c.status == THRESHOLD_REACHED && strstr(g->note, "y.rec") != NULL,
       "governing 0.20: x's crossing, y named as run only up to 40 gal");
    const struct threshold_row *g5 = find(&t, 1, NULL, THRESHOLD_UNLOADING, 0.3);
    ok(g5 && g5->c.status == THRESHOLD_INCOMPLETE && strstr(g5->note, "not done") != NULL,
       "governing dP/P 0.3, reached by no record (y's curve incomplete): incomplete");
    threshold_release(&t);
    s.n_missing = 1;
    m[0].p.pga_gal = 30.0;   /* below y's highest level */
    m[0].params[0] = '\0';
    threshold_compute(&t, &s, &lim);
    y = find(&t, 0, "y.rec", THRESHOLD_QP, 0.20);
    ok(y && y->c.status == THRESHOLD_NOT_REACHED && y->c.missing_above == 0,
       "a missing level below the highest run leaves 'not reached'");
    threshold_release(&t);
    s.missing = NULL;
    s.n_missing = 0;
    reduce_release(&s);
}

/* A crossing bracketed across a level that failed: the bracket (50-70 gal) holds and
 * stays "reached", and its note says the interpolation spans the missing 60 gal level. */
static void test_missing_inside(void)
{
    struct reduce_set s = {0};
    for (int i = 1; i <= 10; i++) {
        struct reduce_row z = make_row("z.rec", "C", 10.0 * i, 0.01 + 0.035 * i, 0, 0.1);
        if (i != 6)
            reduce_add(&s, &z);
    }
    struct reduce_row m = make_row("z.rec", "C", 60.0, NAN, NAN, 0.1);
    s.missing = &m;
    s.n_missing = 1;
    struct threshold_limits lim;
    struct threshold_table t;
    threshold_limits_default(&lim);
    threshold_compute(&t, &s, &lim);
    const struct threshold_row *z = find(&t, 0, "z.rec", THRESHOLD_QP, 0.20);
    ok(z && z->c.status == THRESHOLD_REACHED && z->c.lower_gal == 50.0 && z->c.upper_gal == 70.0 &&
       strstr(z->note, "1 level between 50 and 70 gal failed or not done") != NULL,
       "a crossing bracketed across a failed level: reached, its note naming the level inside ('%s')",
       z ? z->note : "");
    threshold_release(&t);
    s.missing = NULL;
    s.n_missing = 0;
    reduce_release(&s);
}

/* A record over the limit already at its lowest level (y: run from 100 gal) crossed
 * somewhere below it, maybe below the governing crossing (x: 75 gal): the governing row
 * says y may govern. */
static void test_lowest_may_govern(void)
{
    struct reduce_set s = {0};
    for (int i = 5; i <= 10; i++) {
        struct reduce_row x = make_row("x.rec", "C", 10.0 * i, 0.04 * (i - 5) + 0.1, 0, 0.1);
        reduce_add(&s, &x);
        struct reduce_row y = make_row("y.rec", "C", 10.0 * i + 50.0, 0.3, 0, 0.1);
        reduce_add(&s, &y);
    }
    struct threshold_limits lim;
    struct threshold_table t;
    threshold_limits_default(&lim);
    threshold_compute(&t, &s, &lim);
    const struct threshold_row *y = find(&t, 0, "y.rec", THRESHOLD_QP, 0.20);
    const struct threshold_row *g = find(&t, 1, NULL, THRESHOLD_QP, 0.20);
    ok(y && y->c.status == THRESHOLD_AT_LOWEST && g && g->c.status == THRESHOLD_REACHED &&
       !strcmp(g->record, "x.rec") && fabs(g->c.pga_gal - 75.0) < 1e-9 &&
       strstr(g->note, "y.rec was over the limit at its lowest level, 100 gal") != NULL,
       "governing 75 gal from x, its note naming y, over the limit from its lowest level ('%s')",
       g ? g->note : "");
    threshold_release(&t);
    reduce_release(&s);
}

/* Stop-governed: the run at the first level reaching the limit struck the bump stop.
 * x crosses 0.2 at 50 gal (its 50 gal run has 3 impacts, those below none); y crosses
 * later at 75 gal, without impacts. Not monotonic above (0.25 at 50, 0.15 at 60): the
 * threshold is still the lowest level, 50 gal. */
static void test_stop_governed(void)
{
    struct reduce_set s = {0};
    for (int i = 1; i <= 10; i++) {
        double pga = 10.0 * i;
        double qp = pga == 50.0 ? 0.25 : pga == 60.0 ? 0.15 : 0.003 * pga;
        struct reduce_row x = make_row("x.rec", "C", pga, qp, 0, 0.1);
        x.p.stop_impacts = pga >= 50.0 ? 3 : 0;
        reduce_add(&s, &x);
        struct reduce_row y = make_row("y.rec", "C", pga, 0.002 * pga + 0.05, 0, 0.1);
        y.p.stop_impacts = 0;
        reduce_add(&s, &y);
    }
    struct threshold_limits lim;
    struct threshold_table t;
    threshold_limits_default(&lim);
    threshold_compute(&t, &s, &lim);
    const struct threshold_row *x = find(&t, 0, "x.rec", THRESHOLD_QP, 0.20);
    const struct threshold_row *y = find(&t, 0, "y.rec", THRESHOLD_QP, 0.20);
    const struct threshold_row *g = find(&t, 1, NULL, THRESHOLD_QP, 0.20);
    ok(x && x->c.upper_gal == 50.0 && x->c.stop_impacts == 3, "x: first reached at 50 gal, 3 stop impacts");
    ok(x && x->c.pga_gal < 50.0 && x->c.pga_gal > 40.0, "x: the lowest crossing (40-50 gal), though 60 gal is below again");
    ok(y && y->c.stop_impacts == 0, "y: crossing without impacts");
    ok(g && !strcmp(g->record, "x.rec") && g->c.stop_impacts == 3, "governing row: x, stop-governed");
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    threshold_write_csv(&t, fp);
    fclose(fp);
    ok(buf && strstr(buf, ",stop_governed,stop_impacts,options,speed_kmh\r\n") != NULL,
       "thresholds.csv: stop_governed column (and options, speed_kmh after it)");
    ok(buf && strstr(buf, ",yes,3,,0\r\n") != NULL && strstr(buf, ",no,0,,0\r\n") != NULL,
       "thresholds.csv: yes for x, no for y");
    free(buf);
    threshold_release(&t);
    reduce_release(&s);
}

/* A derailed run reaches every limit, whatever its peaks say; the crossing is put at the
 * level below it (the conservative end of the bracket). */
static void test_derailed(void)
{
    struct reduce_set s = {0};
    for (int i = 1; i <= 6; i++) {
        struct reduce_row x = make_row("x.rec", "C", 10.0 * i, 0.01 * i, 0.01 * i, 0.1);
        if (i == 5)
            snprintf(x.p.status, sizeof x.p.status, "derailed");
        reduce_add(&s, &x);
    }
    struct threshold_limits lim;
    struct threshold_table t;
    threshold_limits_default(&lim);
    threshold_compute(&t, &s, &lim);
    const struct threshold_row *x = find(&t, 0, "x.rec", THRESHOLD_QP, 0.20);
    ok(x && x->c.status == THRESHOLD_REACHED && x->c.upper_gal == 50.0,
       "derailed at 50 gal (max Q/P 0.05 there): Q/P 0.20 reached at that level");
    ok(x && x->c.pga_gal == 40.0, "... the crossing put at the level below, 40 gal");
    threshold_release(&t);
    struct threshold_limits other;   /* the other bases, as reduce writes them */
    threshold_other_bases(&lim, &other);
    threshold_compute(&t, &s, &other);
    const struct threshold_row *m2 = find(&t, 0, "x.rec", THRESHOLD_QP_2M, 0.20);
    ok(m2 && m2->c.status == THRESHOLD_NO_DATA,
       "... but the 2 m average of a train at rest stays 'no data' (no threshold from the derailment)");
    threshold_release(&t);
    reduce_release(&s);
}

static void test_limits(void)
{
    double v[THRESHOLD_MAX_LIMITS];
    size_t n = 0;
    ok(threshold_parse_limits("0.3,0.1,0.2,0.1", "--qp-limits", v, &n) == RQ_OK && n == 3 &&
       v[0] == 0.1 && v[1] == 0.2 && v[2] == 0.3, "limits sorted and deduplicated");
    ok(threshold_parse_limits("0.1,x", "--qp-limits", v, &n) == RQ_ERR_INPUT, "non-number refused");
    ok(threshold_parse_limits("0", "--qp-limits", v, &n) == RQ_ERR_INPUT, "zero refused");
    ok(threshold_parse_limits("", "--qp-limits", v, &n) == RQ_ERR_INPUT, "empty list refused");
    ok(threshold_parse_limits("0.1,,0.2", "--qp-limits", v, &n) == RQ_ERR_INPUT, "empty item refused");
    ok(threshold_parse_limits("nan", "--qp-limits", v, &n) == RQ_ERR_INPUT, "NaN refused");
}

int main(void)
{
    test_cross_linear();
    test_cross_shapes();
    test_table();
    test_untested_record();
    test_missing_levels();
    test_stop_governed();
    test_derailed();
    test_missing_inside();
    test_lowest_may_govern();
    test_limits();
    return tap_done();
}
