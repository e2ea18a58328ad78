/* test_core.c — kvfile, csv, textfile and job ID: parsing, escaping, round trips. */
#include "csv.h"
#include "error.h"
#include "job.h"
#include "kvfile.h"
#include "peaks.h"
#include "tap.h"
#include "textfile.h"

#include <stddef.h>
#include <string.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

static char tmpdir[512];

static const char *tmp_path(const char *name)
{
    static char buf[1024];
    snprintf(buf, sizeof buf, "%s/%s", tmpdir, name);
    return buf;
}

static void test_kvfile(void)
{
    struct kvfile kv = {0};
    const char *text = "# comment\r\nmass_kg = 15030  # Table 2\r\nname = a # b\n\nx=1e3";
    ok(kvfile_parse(&kv, "t.params", text, strlen(text)) == RQ_OK, "kvfile parses CRLF, comments, no final newline");
    double m = 0, x = 0;
    const char *name = NULL;
    ok(kvfile_get_double(&kv, "mass_kg", &m, 1) == 0 && m == 15030, "kvfile number with trailing comment");
    ok(kvfile_get_string(&kv, "name", &name, 1) == 0 && !strcmp(name, "a"), "kvfile value stops at ' #'");
    ok(kvfile_get_double(&kv, "x", &x, 1) == 0 && x == 1000, "kvfile last line without newline");
    ok(kvfile_check_unused(&kv) == RQ_OK, "all keys used");
    ok(kvfile_get_double(&kv, "missing", &x, 0) == 1, "missing optional key is informative");
    kvfile_release(&kv);

    struct kvfile bad = {0};
    const char *dup = "a = 1\na = 2\n";
    ok(kvfile_parse(&bad, "dup.job", dup, strlen(dup)) == RQ_ERR_INPUT, "duplicate key rejected");
    kvfile_release(&bad);
    const char *noeq = "a = 1\nthis line has no equals\n";
    ok(kvfile_parse(&bad, "noeq.job", noeq, strlen(noeq)) == RQ_ERR_INPUT, "line without '=' rejected");
    kvfile_release(&bad);
    const char *nan = "a = nan\n";
    kvfile_parse(&bad, "nan.job", nan, strlen(nan));
    ok(kvfile_get_double(&bad, "a", &x, 1) == RQ_ERR_INPUT, "NaN value rejected");
    kvfile_release(&bad);
    const char *unknown = "a = 1\nb = 2\n";
    kvfile_parse(&bad, "u.job", unknown, strlen(unknown));
    kvfile_get_double(&bad, "a", &x, 1);
    ok(kvfile_check_unused(&bad) == RQ_ERR_INPUT, "unknown key reported");
    kvfile_release(&bad);
}

struct two { double mass_kg, damping_ns_per_m; };

static void test_kvfile_numbers(void)
{
    static const struct kvfile_number keys[] = {
        {"mass_kg", offsetof(struct two, mass_kg), 1},
        {"damping_ns_per_m", offsetof(struct two, damping_ns_per_m), 0},
    };
    struct kvfile kv = {0};
    struct two t = {0, 0};
    const char *good = "mass_kg = 15030\ndamping_ns_per_m = 0\n";
    kvfile_parse(&kv, "good.params", good, strlen(good));
    ok(kvfile_get_numbers(&kv, keys, 2, &t) == RQ_OK && t.mass_kg == 15030 && t.damping_ns_per_m == 0,
       "parameter table read into the struct (>= 0 accepts 0)");
    kvfile_release(&kv);
    const char *bad = "damping_ns_per_m = 1\nmass_kg = 0\n";
    kvfile_parse(&kv, "bad.params", bad, strlen(bad));
    ok(kvfile_get_numbers(&kv, keys, 2, &t) == RQ_ERR_INPUT, "a zero mass (must be > 0) is bad input");
    kvfile_release(&kv);
    const char *missing = "mass_kg = 1\n";
    kvfile_parse(&kv, "missing.params", missing, strlen(missing));
    ok(kvfile_get_numbers(&kv, keys, 2, &t) == RQ_ERR_INPUT, "a missing parameter is bad input");
    kvfile_release(&kv);
}

static void test_kvfile_choice(void)
{
    static const char *const names[] = {"bolted", "mortar"};
    struct kvfile kv = {0};
    const char *text = "slab = mortar\ntread = conical\n";
    kvfile_parse(&kv, "c.params", text, strlen(text));
    int i = -1;
    ok(kvfile_get_choice(&kv, "slab", NULL, names, 2, &i) == RQ_OK && i == 1, "choice read as its index");
    ok(kvfile_get_choice(&kv, "slab", "bolted", names, 2, &i) == RQ_OK && i == 0, "override wins over the file");
    ok(kvfile_get_choice(&kv, "slab", "steel", names, 2, &i) == RQ_ERR_INPUT, "bad override is bad input");
    static const char *const treads[] = {"coned", "worn"};
    ok(kvfile_get_choice(&kv, "tread", NULL, treads, 2, &i) == RQ_ERR_INPUT, "word outside the set is bad input");
    kvfile_release(&kv);
}

static void test_csv(void)
{
    const char *path = tmp_path("t.csv");
    FILE *fp = fopen(path, "wb");
    csv_put_text(fp, "name", 1);
    csv_put_text(fp, "value_m", 0);
    csv_end_row(fp);
    csv_put_text(fp, "=cmd|' /C calc'!A0", 1);
    csv_put_number(fp, -0.25, 10, 0);
    csv_end_row(fp);
    csv_put_text(fp, "a,\"b\"\nc", 1);
    csv_put_number(fp, NAN, 10, 0);
    csv_end_row(fp);
    fclose(fp);
    struct csv_table t;
    ok(csv_read(&t, path) == RQ_OK, "csv reads back");
    ok(t.rows == 2 && t.cols == 2, "csv 2 rows x 2 cols");
    ok(!strcmp(csv_cell(&t, 0, 0), "'=cmd|' /C calc'!A0"), "formula cell escaped with apostrophe");
    ok(!strcmp(csv_cell(&t, 0, 1), "-0.25"), "negative number not escaped");
    ok(!strcmp(csv_cell(&t, 1, 0), "a,\"b\" c"), "quotes doubled, newline replaced, comma quoted");
    ok(!strcmp(csv_cell(&t, 1, 1), ""), "NaN is an empty cell");
    csv_release(&t);
    /* found by fuzzing: a last row ending in ',' at the end of the file (no newline) was
     * dropped, its cells leaked */
    ok(csv_parse(&t, "end.csv", "a,b\r\n1,", 8) == RQ_OK && t.rows == 1 &&
       !strcmp(csv_cell(&t, 0, 0), "1") && !strcmp(csv_cell(&t, 0, 1), ""),
       "a last row '1,' without a newline is the row (1, empty)");
    csv_release(&t);
    ok(csv_parse(&t, "short.csv", "a,b\r\n1", 6) == RQ_ERR_INPUT, "a last row of 1 cell under 2 is refused");
}

static void test_peaks_roundtrip(void)
{
    struct peaks p, q;
    peaks_init(&p);
    strcpy(p.job_id, "j123456789abcdef");
    strcpy(p.model, "2d");
    strcpy(p.record, "-weird,record");
    p.max_qp = 0.123456789012;
    p.pga_g = 0.05;
    p.cpu_s = 1.5;
    const char *path = tmp_path("p.csv");
    struct peaks_identity id = {"models/x.params", "3", "track=fe"};
    ok(peaks_write_file(path, &p, &id, 0) == RQ_OK, "peaks file written");
    struct csv_table t;
    ok(csv_read(&t, path) == RQ_OK && t.rows == 1, "peaks file has one row");
    ok(csv_column(&t, "params") == csv_column(&t, "record") + 1 &&
       !strcmp(csv_cell(&t, 0, csv_column(&t, "params")), "models/x.params") &&
       !strcmp(csv_cell(&t, 0, csv_column(&t, "seed")), "3") &&
       !strcmp(csv_cell(&t, 0, csv_column(&t, "options")), "track=fe"),
       "the row names its params, seed and options after the record, as peaks.csv");
    ok(peaks_from_csv_row(&q, &t, 0) == RQ_OK, "peaks row parsed");
    ok(!strcmp(q.record, p.record), "text round trip through formula escape");
    ok(q.max_qp == 0.123456789 || fabs(q.max_qp - p.max_qp) < 1e-10, "number round trip to 10 digits");
    ok(isnan(q.cpu_s), "timing omitted in reproducible file");
    ok(isnan(q.max_lift_mm), "unset column stays NaN");
    csv_release(&t);
}

static void test_textfile_full_disk(void)
{
    /* RLIMIT_FSIZE stands in for a full disk: the write fails, nothing is renamed. */
    const char *path = tmp_path("big.txt");
    ok(textfile_write_atomic(path, "old\n", 4) == RQ_OK, "atomic write");
    struct rlimit old, lim;
    getrlimit(RLIMIT_FSIZE, &old);
    lim = old;
    lim.rlim_cur = 4096;
    setrlimit(RLIMIT_FSIZE, &lim);
    static char big[1 << 16];
    memset(big, 'x', sizeof big);
    int rc = textfile_write_atomic(path, big, sizeof big);
    setrlimit(RLIMIT_FSIZE, &old);
    ok(rc < 0, "write over RLIMIT_FSIZE fails");
    char *text = NULL;
    size_t len = 0;
    ok(textfile_read(path, &text, &len, 1024) == RQ_OK && len == 4 && !memcmp(text, "old\n", 4),
       "old file intact after failed write");
    free(text);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "ls %s | grep -c tmp >/dev/null", tmpdir);
    ok(system(cmd) != 0, "no temporary left behind");
    ok(textfile_read(path, &text, &len, 2) == RQ_ERR_INPUT, "size limit enforced");
}

static void test_job_id(void)
{
    struct job a, b, c;
    char *w1[] = {"model=test", "pga_g=0.05", "record=sine:5:2"};
    char *w2[] = {"record=sine:5:2", "pga_g=0.05", "model=test", "out=x.csv"};
    char *w3[] = {"model=test", "pga_g=0.06", "record=sine:5:2"};
    ok(job_load(&a, NULL, 3, w1) == 0 && job_load(&b, NULL, 4, w2) == 0 &&
       job_load(&c, NULL, 3, w3) == 0, "jobs load");
    ok(!strcmp(a.id, b.id), "job ID independent of key order and output keys");
    ok(strcmp(a.id, c.id) != 0, "job ID changes with a key");
    ok(strlen(a.id) == JOB_ID_LEN && a.id[0] == 'j' && job_id_valid(a.id, strlen(a.id)),
       "job ID is 'j' and 15 hex digits (%s)", a.id);
    ok(!job_id_valid("0123456789abcdef", 16) && !job_id_valid("j0123456789abcdE", 16) &&
           !job_id_valid("j0123456789abcd", 15) && job_id_valid("j0123456789abcde", 16),
       "job_id_valid: no all-hex ID, no capitals, 16 characters");
    /* No ID reads as a number (a spreadsheet's rule is at least strtod's): over 2000
     * jobs, strtod takes not one character of any ID. */
    int numeric = 0;
    for (int k = 0; k < 2000; k++) {
        char pga[32], *w[] = {"model=test", pga, "record=sine:5:2"}, *end;
        struct job j;
        snprintf(pga, sizeof pga, "pga_g=%.6f", 1e-4 * (k + 1));
        if (job_load(&j, NULL, 3, w) != 0 || (strtod(j.id, &end), end != j.id))
            numeric++;
        job_release(&j);
    }
    ok(numeric == 0, "2000 job IDs: none starts like a number");
    job_release(&a);
    job_release(&b);
    job_release(&c);
    /* a manifest's content enters the ID, and the ID of a job's keys alone (the ladder's
     * and the reducer's) is that of the job */
    char rec[1100], recw[1200];
    snprintf(rec, sizeof rec, "%s/m.rec", tmpdir);
    snprintf(recw, sizeof recw, "record=%s", rec);
    FILE *f = fopen(rec, "w");
    ok(f && fputs("file = m.dat\nduration_s = 5\n", f) >= 0 && fclose(f) == 0, "manifest written");
    char *w5[] = {"model=test", "pga_g=0.05", recw};
    struct job m1, m2;
    char keys_id[17] = "";
    ok(job_load(&m1, NULL, 3, w5) == 0 && job_id_of_keys(&m1.keys, keys_id) == 0 &&
           !strcmp(keys_id, m1.id),
       "job_id_of_keys gives the job's own ID with a manifest record (%s, %s)", keys_id, m1.id);
    f = fopen(rec, "w");
    ok(f && fputs("file = m.dat\nduration_s = 6\n", f) >= 0 && fclose(f) == 0, "manifest changed");
    ok(job_load(&m2, NULL, 3, w5) == 0 && strcmp(m1.id, m2.id) != 0,
       "a changed manifest is a new job ID (%s -> %s)", m1.id, m2.id);
    job_release(&m1);
    job_release(&m2);
    char *w4[] = {"model=2d", "pga_g=-1"};
    ok(job_load(&a, NULL, 2, w4) == RQ_ERR_INPUT, "negative PGA rejected");
    job_release(&a);
}

int main(void)
{
    signal(SIGXFSZ, SIG_IGN); /* as main() does */
    const char *base = getenv("RQ_TMP") ? getenv("RQ_TMP") : "/tmp";
    snprintf(tmpdir, sizeof tmpdir, "%s/core.XXXXXX", base);
    if (!mkdtemp(tmpdir))
        return 1;
    test_kvfile();
    test_kvfile_numbers();
    test_kvfile_choice();
    test_csv();
    test_peaks_roundtrip();
    test_textfile_full_disk();
    test_job_id();
    return tap_done();
}
