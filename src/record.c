/* record.c — ground motions: specs, manifests, the records search path, units, trimming,
 * baseline correction, scaling, sampling (see record.h). The layout readers are in
 * record_format.c, the stochastic generator in stochastic.c.
 *
 * Invariant of a loaded record: npts >= 1, dt_s > 0 and finite, every sample finite with
 * |a| <= RECORD_MAX_G g (a larger value is a unit or format error, not an earthquake). */
#include "record.h"
#include "datadir.h"
#include "error.h"
#include "job.h"
#include "kvfile.h"
#include "record_format.h"
#include "stochastic.h"
#include "suggest.h"
#include "textfile.h"

#include <ctype.h>
#include <errno.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

/* Largest physical |a|: recorded peaks stay below ~4 g; 100 g flags a unit error. */
#define RECORD_MAX_G 100.0
/* Samples per cycle of the default sine: dt = 1 / (200 f), so the quarter period falls
 * on a sample and the peak is exactly 1. */
#define SINE_MAX_SAMPLES 100000000.0

double record_units_factor(const char *u)
{
    if (!u)
        return 0;
    if (!strcasecmp(u, "g"))
        return RQ_G_M_S2;
    if (!strcasecmp(u, "gal") || !strcasecmp(u, "cm/s2") || !strcasecmp(u, "cm/s^2"))
        return 0.01;
    if (!strcasecmp(u, "m/s2") || !strcasecmp(u, "m/s^2"))
        return 1.0;
    return 0;
}

static int exists_file(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* ---- search path ------------------------------------------------------------------ */

static int try_dir(const char *dir, const char *file, char **found, char *tried, size_t cap)
{
    char buf[4096];
    int w = snprintf(buf, sizeof buf, "%s/%s", dir, file);
    if (w < 0 || (size_t)w >= sizeof buf)
        return 0;
    size_t used = strlen(tried);
    snprintf(tried + used, cap - used, "%s%s", used ? ", " : "", buf);
    if (!exists_file(buf))
        return 0;
    *found = strdup(buf);
    return 1;
}

static int try_list(const char *list, const char *file, char **found, char *tried, size_t cap)
{
    const char *p = list;
    while (*p) {
        const char *c = strchr(p, ':');
        size_t n = c ? (size_t)(c - p) : strlen(p);
        char dir[2048];
        if (n > 0 && n < sizeof dir) {
            memcpy(dir, p, n);
            dir[n] = '\0';
            if (try_dir(dir, file, found, tried, cap))
                return 1;
        }
        p += n + (c ? 1 : 0);
    }
    return 0;
}

/* Resolve file for a manifest in mdir (NULL: none). *found is malloc'ed; 0 when not found
 * (tried lists the places). */
static int path_find(const char *file, const char *mdir, const char *search, char **found,
                     char *tried, size_t cap)
{
    tried[0] = '\0';
    *found = NULL;
    if (file[0] == '/' || !mdir) {
        snprintf(tried, cap, "%s", file);
        if (exists_file(file)) {
            *found = strdup(file);
            return 1;
        }
        if (file[0] == '/')
            return 0;
    }
    if (mdir && try_dir(mdir, file, found, tried, cap))
        return 1;
    if (!search)
        search = getenv("RAILQUAKE_RECORDS");
    if (search && *search)
        return try_list(search, file, found, tried, cap);
    if (try_list("records:../shared/records", file, found, tried, cap))
        return 1;
    if (mdir) {
        char dirs[4200];
        snprintf(dirs, sizeof dirs, "%s/../shared/records:%s/../../shared/records", mdir, mdir);
        return try_list(dirs, file, found, tried, cap);
    }
    return 0;
}

/* A shipped manifest beside the program (datadir.h: the tree's records/ for
 * build/railquake, PREFIX/share/railquake/records once installed), as the models' files
 * and the stochastic sites are found: 'solve record=records/NAME.rec' from any directory.
 * Its data file is then looked for from the manifest's directory as ever. */
static int find_beside(const char *spec, char **found)
{
    char beside[4096];
    const char *b = datadir_find(spec, beside, sizeof beside);   /* spec itself: not there */
    if (b == spec || !exists_file(b))
        return 0;
    return (*found = strdup(b)) != NULL;
}

/* ---- processing --------------------------------------------------------------------- */

/* Drop the samples before start_s (the window's first sample becomes t = 0). */
static void drop_before(struct record *r, double start_s)
{
    if (!(start_s > 0))
        return;
    size_t k0 = (size_t)ceil(start_s / r->dt_s - 1e-6);
    if (k0 >= r->npts)
        k0 = r->npts ? r->npts - 1 : 0;
    memmove(r->accel_m_s2, r->accel_m_s2 + k0, (r->npts - k0) * sizeof *r->accel_m_s2);
    r->npts -= k0;
}

static void trim(struct record *r, double trim_s)
{
    if (!(trim_s > 0))
        return;
    /* keep t_k <= trim_s; the small slack keeps a sample printed at exactly trim_s */
    double kmax = floor(trim_s / r->dt_s + 1e-6);
    if (kmax + 1 < (double)r->npts)
        r->npts = (size_t)kmax + 1;
}

/* none; mean: a -= mean(a); linear: a -= c0 + c1 t, the least-squares line (centred sums
 * for accuracy). */
static void baseline(struct record *r, enum record_baseline how)
{
    size_t n = r->npts;
    if (how == RECORD_BASELINE_NONE || n == 0)
        return;
    double am = 0, tm = 0;
    for (size_t k = 0; k < n; k++)
        am += r->accel_m_s2[k];
    am /= (double)n;
    tm = 0.5 * (double)(n - 1) * r->dt_s;
    double c1 = 0;
    if (how == RECORD_BASELINE_LINEAR && n > 1) {
        double sta = 0, stt = 0;
        for (size_t k = 0; k < n; k++) {
            double dt = (double)k * r->dt_s - tm;
            sta += dt * (r->accel_m_s2[k] - am);
            stt += dt * dt;
        }
        c1 = sta / stt;
    }
    for (size_t k = 0; k < n; k++)
        r->accel_m_s2[k] -= am + c1 * ((double)k * r->dt_s - tm);
}

/* ---- manifests and data files --------------------------------------------------------- */

struct source_info {          /* where dt / units / format come from, for messages */
    const char *file;
    long line;
};

static const char *const manifest_keys[] = {"name", "earthquake", "station", "component", "file",
    "format", "units", "dt", "duration_s", "start_s", "source", "licence", "paper_slot", "paper_pga_gal",
    "match", "role", "note"};

static int load_data(struct record *r, const char *path, const char *format, const char *units,
                     struct source_info units_from, double dt, struct source_info dt_from)
{
    char *text = NULL;
    size_t len = 0;
    struct record_raw raw = {0};
    int rc = textfile_read(path, &text, &len, TEXTFILE_MAX_RECORD);
    if (rc < 0)
        return rc;
    rc = record_format_read(&raw, path, text, len, format);
    if (rc < 0)
        goto fail;
    /* dt: the file's, unless given; given and file's must agree */
    if (dt > 0 && raw.dt_s != 0 && fabs(dt - raw.dt_s) > 1e-6 * dt) {
        rc = error_input(dt_from.file, dt_from.line, "dt = %g s but %s:%ld gives %g s", dt, path,
                         raw.dt_line, raw.dt_s);
        goto fail;
    }
    if (!(dt > 0) && raw.dt_s != 0) {
        dt = raw.dt_s;
        dt_from.file = path;
        dt_from.line = raw.dt_line;
    }
    if (raw.dt_line && raw.dt_s == 0 && !(dt > 0)) {
        rc = error_input(path, raw.dt_line, "time step dt = 0 s");
        goto fail;
    }
    if (isnan(dt) || dt == 0) {
        rc = error_input(path, raw.line[0],
                         "no time step: a %s file gives none; set dt = in the manifest (or --dt)",
                         raw.format);
        goto fail;
    }
    if (!(dt >= RECORD_MIN_DT_S && dt <= RECORD_MAX_DT_S)) {
        rc = error_input(dt_from.file, dt_from.line, "time step dt = %g s is not in [%g, %g] s", dt,
                         RECORD_MIN_DT_S, RECORD_MAX_DT_S);
        goto fail;
    }
    if ((double)(raw.n - 1) * dt > RECORD_MAX_DURATION_S) {
        size_t k = (size_t)(RECORD_MAX_DURATION_S / dt) + 1;
        rc = error_input(path, raw.line[k < raw.n ? k : raw.n - 1],
                         "%zu samples at dt = %g s last %g s, over the limit of %g s", raw.n, dt,
                         (double)(raw.n - 1) * dt, RECORD_MAX_DURATION_S);
        goto fail;
    }
    if (units && raw.units && record_units_factor(units) != record_units_factor(raw.units)) {
        rc = error_input(units_from.file, units_from.line, "units = %s but %s:%ld declares %s", units,
                         path, raw.units_line, raw.units);
        goto fail;
    }
    if (!units)
        units = raw.units;
    if (!units) {
        rc = error_input(path, raw.line[0],
                         "units unknown: the file does not say; set units = g|gal|m/s2 in the manifest (or --units)");
        goto fail;
    }
    double f = record_units_factor(units);
    r->accel_m_s2 = malloc(raw.n * sizeof *r->accel_m_s2);
    r->path = strdup(path);
    r->format = strdup(raw.format);
    r->units = strdup(units);
    if (!r->accel_m_s2 || !r->path || !r->format || !r->units) {
        rc = error_run("out of memory");
        goto fail;
    }
    for (size_t k = 0; k < raw.n; k++) {
        double a = raw.v[k] * f;
        if (fabs(a) > RECORD_MAX_G * RQ_G_M_S2) {
            rc = error_input(path, raw.line[k], "|a| = %g %s is over %g g: not a physical acceleration (wrong units?)",
                             fabs(raw.v[k]), units, RECORD_MAX_G);
            goto fail;
        }
        r->accel_m_s2[k] = a;
    }
    r->npts = r->npts_file = raw.n;
    r->dt_s = dt;
    r->pad_rows = raw.pad_rows;
    r->t0_file_s = raw.t0_s;
fail:
    record_raw_release(&raw);
    free(text);
    return rc;
}

static int manifest_string(struct kvfile *kv, const char *key, char **out)
{
    const char *s = NULL;
    if (kvfile_get_string(kv, key, &s, 0) != RQ_OK)
        return RQ_OK;
    *out = strdup(s);
    return *out ? RQ_OK : error_run("out of memory");
}

static int one_of(const char *s, const char *const *set, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(s, set[i]))
            return 1;
    return 0;
}

/* Descriptive keys of a manifest into r, checked: every key known, match and role from
 * their sets, duration_s > 0. */
static int manifest_meta(struct record *r, struct kvfile *kv)
{
    static const char *const matches[] = {"exact", "close", "substitute", "other-component"};
    static const char *const roles[] = {"paper", "alternate"};
    const char *path = kv->path;
    int rc;
    size_t n_keys = sizeof manifest_keys / sizeof manifest_keys[0];
    for (size_t i = 0; i < kv->count; i++) {
        const char *key = kv->entries[i].key, *near = suggest_closest(key, manifest_keys, n_keys);
        if (one_of(key, manifest_keys, n_keys))
            continue;
        if (near)
            return error_input(path, kv->entries[i].line,
                               "unknown key '%s' in a record manifest (did you mean '%s'?)", key, near);
        return error_input(path, kv->entries[i].line, "unknown key '%s' in a record manifest", key);
    }
    if (kvfile_find(kv, "duration_s")) {
        rc = kvfile_get_double(kv, "duration_s", &r->cut_s, 1);
        if (rc == RQ_OK && !(r->cut_s > 0))
            rc = error_input(path, kvfile_find(kv, "duration_s")->line, "duration_s must be > 0");
        if (rc < 0)
            return rc;
    }
    if (kvfile_find(kv, "start_s")) {
        rc = kvfile_get_double(kv, "start_s", &r->cut_start_s, 1);
        if (rc == RQ_OK && !(r->cut_start_s >= 0 && r->cut_start_s <= RECORD_MAX_DURATION_S))
            rc = error_input(path, kvfile_find(kv, "start_s")->line,
                             "start_s = %g must be in [0, %g] s", r->cut_start_s, RECORD_MAX_DURATION_S);
        if (rc < 0)
            return rc;
    }
    if (kvfile_find(kv, "paper_pga_gal") &&
        (rc = kvfile_get_double(kv, "paper_pga_gal", &r->paper_pga_gal, 1)) < 0)
        return rc;
    if (manifest_string(kv, "name", &r->name) || manifest_string(kv, "earthquake", &r->earthquake) ||
        manifest_string(kv, "station", &r->station) || manifest_string(kv, "component", &r->component) ||
        manifest_string(kv, "source", &r->source) || manifest_string(kv, "licence", &r->licence) ||
        manifest_string(kv, "paper_slot", &r->paper_slot) || manifest_string(kv, "match", &r->match) ||
        manifest_string(kv, "role", &r->role) || !(r->manifest = strdup(path)))
        return error_run("out of memory");
    if (r->match && !one_of(r->match, matches, 4))
        return error_input(path, kvfile_find(kv, "match")->line,
                           "match = %s: expected exact, close, substitute or other-component", r->match);
    if (r->role && !one_of(r->role, roles, 2))
        return error_input(path, kvfile_find(kv, "role")->line, "role = %s: expected paper or alternate", r->role);
    return RQ_OK;
}

/* format, units and dt of a manifest, unless the options give them. */
static int manifest_reading(struct kvfile *kv, const char **format, const char **units,
                            struct source_info *units_from, double *dt, struct source_info *dt_from)
{
    const char *s, *path = kv->path;
    if (!*format && kvfile_get_string(kv, "format", &s, 0) == RQ_OK) {
        *format = s;
        if (!record_format_known(s))
            return error_input(path, kvfile_find(kv, "format")->line, "unknown format '%s'", s);
    }
    if (!*units && kvfile_get_string(kv, "units", &s, 0) == RQ_OK) {
        *units = s;
        units_from->file = path;
        units_from->line = kvfile_find(kv, "units")->line;
    }
    if (*units && record_units_factor(*units) == 0)
        return error_input(units_from->file, units_from->line, "unknown units '%s' (g, gal, m/s2)", *units);
    if (!(*dt > 0) && kvfile_find(kv, "dt")) {
        int rc = kvfile_get_double(kv, "dt", dt, 1);
        if (rc < 0)
            return rc;
        dt_from->file = path;
        dt_from->line = kvfile_find(kv, "dt")->line;
        if (!(*dt > 0))
            return error_input(path, dt_from->line, "dt = %g s must be > 0", *dt);
    }
    return RQ_OK;
}

/* The paper's cut [start_s, start_s + duration_s] lies within the data file and starts on
 * one of its samples: a cut past its end, or from between two samples, would run another
 * window than the manifest says, with no word of it (a job's
 * own duration_s past the end runs on with the ground at rest, and the row says so). Half a
 * step of slack for a cut given to the file's last printed time. */
static int manifest_cut_within(const struct record *r, const struct kvfile *kv, const char *mpath)
{
    double end = record_duration_s(r);
    const struct kv_entry *start = kvfile_find(kv, "start_s"), *cut = kvfile_find(kv, "duration_s");
    if (start && !(r->cut_start_s < end))
        return error_input(mpath, start->line, "start_s = %g s is past the record's end (%g s)",
                           r->cut_start_s, end);
    double k = r->cut_start_s / r->dt_s;
    if (start && fabs(k - round(k)) > 1e-6)
        return error_input(mpath, start->line, "start_s = %g s is not on the file's samples (dt "
                           "%g s): the cut would start at %g s", r->cut_start_s, r->dt_s,
                           ceil(k - 1e-6) * r->dt_s);
    if (cut && r->cut_start_s + r->cut_s > end + 0.5 * r->dt_s)
        return error_input(mpath, cut->line,
                           "duration_s = %g s from %g s runs past the record's end (%g s): the "
                           "cut can hold at most %g s", r->cut_s, r->cut_start_s, end, end - r->cut_start_s);
    return RQ_OK;
}

static int load_manifest(struct record *r, const char *mpath, const struct record_options *opt)
{
    struct kvfile kv = {0};
    char *mdir = NULL, *found = NULL, tried[8192];
    const char *file = NULL, *format = opt->format, *units = opt->units;
    double dt = opt->dt_s > 0 ? opt->dt_s : 0;
    struct source_info dt_from = {"command line", 0}, units_from = {"command line", 0};
    int rc = kvfile_read(&kv, mpath);
    if (rc < 0)
        goto fail;
    rc = manifest_meta(r, &kv);
    if (rc == RQ_OK)
        rc = manifest_reading(&kv, &format, &units, &units_from, &dt, &dt_from);
    if (rc == RQ_OK)
        rc = kvfile_get_string(&kv, "file", &file, 1);
    if (rc < 0)
        goto fail;
    mdir = strdup(mpath);
    if (!mdir) {
        rc = error_run("out of memory");
        goto fail;
    }
    if (!path_find(file, dirname(mdir), opt->search_path, &found, tried, sizeof tried)) {
        rc = error_input(mpath, kvfile_find(&kv, "file")->line, "data file '%s' not found; tried: %s",
                         file, tried);
        goto fail;
    }
    rc = load_data(r, found, format, units, units_from, dt, dt_from);
    if (rc == RQ_OK)
        rc = manifest_cut_within(r, &kv, mpath);
fail:
    free(found);
    free(mdir);
    kvfile_release(&kv);
    return rc;
}

/* ---- the sine ----------------------------------------------------------------------- */

static int spec_number(struct source_info from, const char *spec, const char *s, size_t n, double *v)
{
    char buf[64], *end;
    if (n == 0 || n >= sizeof buf)
        return error_input(from.file, from.line, "record '%s': expected a number", spec);
    memcpy(buf, s, n);
    buf[n] = '\0';
    errno = 0;
    *v = strtod(buf, &end);
    if (*end || errno == ERANGE || !isfinite(*v) || !(*v > 0))
        return error_input(from.file, from.line, "record '%s': '%s' is not a positive number", spec, buf);
    return RQ_OK;
}

/* sine:CYCLES:FREQ_HZ[:DT_S]: a(t) = sin(2 pi f t) m/s^2 for 0 <= t <= CYCLES / f, zero
 * after. The phase is reduced to one cycle before sin() so cycle ends are exact zeros. */
static int load_sine(struct record *r, const char *spec, struct source_info from)
{
    const char *p = spec + 5, *c1 = strchr(p, ':');
    double cycles, f, dt;
    if (!c1)
        return error_input(from.file, from.line, "record '%s': expected sine:CYCLES:FREQ_HZ[:DT_S]", spec);
    const char *c2 = strchr(c1 + 1, ':');
    int rc = spec_number(from, spec, p, (size_t)(c1 - p), &cycles);
    if (rc == RQ_OK)
        rc = spec_number(from, spec, c1 + 1, c2 ? (size_t)(c2 - c1 - 1) : strlen(c1 + 1), &f);
    if (rc < 0)
        return rc;
    dt = 1.0 / (RECORD_SINE_SAMPLES_PER_CYCLE * f);
    if (c2 && (rc = spec_number(from, spec, c2 + 1, strlen(c2 + 1), &dt)) < 0)
        return rc;
    double steps = cycles / (f * dt);
    if (!(dt >= RECORD_MIN_DT_S && dt <= RECORD_MAX_DT_S))
        return error_input(from.file, from.line, "record '%s': dt = %g s is not in [%g, %g] s%s", spec, dt,
                           RECORD_MIN_DT_S, RECORD_MAX_DT_S, c2 ? "" : " (dt = 1 / (200 FREQ_HZ))");
    if (!(cycles / f <= RECORD_MAX_DURATION_S))
        return error_input(from.file, from.line, "record '%s': %g s of motion, over the limit of %g s", spec,
                           cycles / f, RECORD_MAX_DURATION_S);
    if (steps > SINE_MAX_SAMPLES)
        return error_input(from.file, from.line, "record '%s': %.0f samples is too many", spec, steps);
    size_t n = (size_t)floor(steps + 1e-9) + 1;
    r->accel_m_s2 = malloc(n * sizeof *r->accel_m_s2);
    r->format = strdup("sine");
    if (!r->accel_m_s2 || !r->format)
        return error_run("out of memory");
    /* the default dt's samples by their index (the peak exactly 1), a given dt by fmod:
     * a given dt equal to the default is the default */
    int exact = !c2 || fabs(dt * RECORD_SINE_SAMPLES_PER_CYCLE * f - 1.0) <= 1e-12;
    for (size_t k = 0; k < n; k++) {
        double phase = exact ? (double)(k % RECORD_SINE_SAMPLES_PER_CYCLE) / RECORD_SINE_SAMPLES_PER_CYCLE
                             : fmod(f * (double)k * dt, 1.0);
        r->accel_m_s2[k] = sin(2.0 * M_PI * phase);
    }
    r->npts = r->npts_file = n;
    r->dt_s = dt;
    return RQ_OK;
}

/* ---- entry points ------------------------------------------------------------------- */

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && !strcmp(s + n - m, suffix);
}

int record_spec_is_manifest(const char *spec)
{
    return ends_with(spec, ".rec");
}

int record_load(struct record *r, const char *spec, const struct record_options *opt)
{
    static const struct record_options none = {NULL, 0, RECORD_BASELINE_NONE, NULL, NULL, 0, 0, NULL, 0};
    char tried[8192], *found = NULL;
    int rc;
    memset(r, 0, sizeof *r);
    r->cut_s = NAN;
    r->paper_pga_gal = NAN;
    if (!opt)
        opt = &none;
    struct source_info from = {opt->spec_file ? opt->spec_file : "command line", opt->spec_line};
    if (!spec || !*spec)
        return error_input(from.file, from.line, "empty record name");
    if (!strncmp(spec, "sine:", 5)) {
        rc = load_sine(r, spec, from);
    } else if (!strncmp(spec, "stochastic:", 11)) {
        rc = stochastic_load(r, spec + 11, opt->search_path, from.file, from.line);
    } else {
        /* a file: as given, else on the search path */
        int here = path_find(spec, NULL, opt->search_path, &found, tried, sizeof tried) ||
                   (!strchr(spec, '/') && path_find(spec, ".", opt->search_path, &found, tried, sizeof tried));
        if (!here && !find_beside(spec, &found)) {
            rc = error_input(spec, 0, "not found; tried: %s, and beside the program", tried);
            goto fail;
        }
        if (ends_with(spec, ".rec")) {
            rc = load_manifest(r, found, opt);
        } else {
            struct source_info from = {"command line", 0};
            rc = load_data(r, found, opt->format, opt->units, from, opt->dt_s > 0 ? opt->dt_s : 0, from);
        }
    }
    if (rc == RQ_OK && !r->name && !(r->name = strdup(spec)))
        rc = error_run("out of memory");
    /* every kind of motion (stochastic too) within the bounds of record.h */
    if (rc == RQ_OK && (!(r->dt_s >= RECORD_MIN_DT_S && r->dt_s <= RECORD_MAX_DT_S) ||
                        record_duration_s(r) > RECORD_MAX_DURATION_S))
        rc = error_input(r->manifest ? r->manifest : spec, 0,
                         "dt = %g s and %g s of motion: outside dt in [%g, %g] s, at most %g s",
                         r->dt_s, record_duration_s(r), RECORD_MIN_DT_S, RECORD_MAX_DT_S,
                         RECORD_MAX_DURATION_S);
    if (rc < 0)
        goto fail;
    if (opt->use_cut && r->cut_start_s > 0)   /* within the record (manifest_cut_within) */
        drop_before(r, r->cut_start_s);
    trim(r, opt->trim_s > 0 ? opt->trim_s : opt->use_cut ? r->cut_s : 0);
    baseline(r, opt->baseline);
    free(found);
    return RQ_OK;
fail:
    free(found);
    record_release(r);
    return rc;
}

/* The first sample of largest |a|. */
static size_t peak_index(const struct record *r)
{
    size_t kp = 0;
    double peak = 0;
    for (size_t k = 0; k < r->npts; k++)
        if (fabs(r->accel_m_s2[k]) > peak) {
            peak = fabs(r->accel_m_s2[k]);
            kp = k;
        }
    return kp;
}

double record_pga(const struct record *r, double *signed_peak, double *t_peak_s)
{
    size_t kp = peak_index(r);
    double peak = r->npts ? fabs(r->accel_m_s2[kp]) : 0;
    if (signed_peak)
        *signed_peak = r->npts ? r->accel_m_s2[kp] : 0;
    if (t_peak_s)
        *t_peak_s = (double)kp * r->dt_s;
    return peak;
}

int record_scale_to_pga(struct record *r, double pga_m_s2)
{
    double sp;
    double peak = record_pga(r, &sp, NULL);
    size_t kp = peak_index(r);
    if (!(pga_m_s2 > 0) || !isfinite(pga_m_s2))
        return error_input("command line", 0, "target PGA %g m/s^2 must be positive", pga_m_s2);
    if (peak == 0)
        return error_input(r->name, 0, "the motion is zero everywhere; it cannot be scaled");
    double f = pga_m_s2 / peak;
    for (size_t k = 0; k < r->npts; k++)
        r->accel_m_s2[k] *= f;
    /* the peak sample itself is set exactly: |peak| == target, not target (1 +- eps) */
    r->accel_m_s2[kp] = copysign(pga_m_s2, sp);
    return RQ_OK;
}

double record_accel_at(const struct record *r, double t_s)
{
    if (!(t_s >= 0) || r->npts == 0)
        return 0;
    double x = t_s / r->dt_s;
    double k = floor(x);
    if (k >= (double)(r->npts - 1))
        return k == (double)(r->npts - 1) && x == k ? r->accel_m_s2[r->npts - 1] : 0;
    size_t i = (size_t)k;
    double w = x - k;
    return (1 - w) * r->accel_m_s2[i] + w * r->accel_m_s2[i + 1];
}

double record_accel_scaled_at(const struct record *r, double factor, double t_s)
{
    return r ? factor * record_accel_at(r, t_s) : 0.0;
}

double record_duration_s(const struct record *r)
{
    return r->npts ? (double)(r->npts - 1) * r->dt_s : 0;
}

int record_write(const struct record *r, const char *path)
{
    struct textfile_out out;
    int rc = textfile_open(&out, path);
    if (rc < 0)
        return rc;
    fprintf(out.fp, "# railquake record %s: time (s), acceleration (m/s^2)\n", r->name ? r->name : "");
    for (size_t k = 0; k < r->npts; k++)
        fprintf(out.fp, "%.17g\t%.17g\n", (double)k * r->dt_s, r->accel_m_s2[k]);
    return textfile_commit(&out);
}

void record_release(struct record *r)
{
    free(r->name);
    free(r->path);
    free(r->format);
    free(r->earthquake);
    free(r->station);
    free(r->component);
    free(r->source);
    free(r->licence);
    free(r->accel_m_s2);
    free(r->manifest);
    free(r->units);
    free(r->paper_slot);
    free(r->match);
    free(r->role);
    memset(r, 0, sizeof *r);
    r->cut_s = NAN;
    r->paper_pga_gal = NAN;
}
