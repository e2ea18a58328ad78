/* stochastic.c — Clough–Penzien filtered white noise with a Jennings envelope
 * (model, determinism and ownership in stochastic.h). */
#include "stochastic.h"
#include "datadir.h"
#include "error.h"
#include "kvfile.h"
#include "rng.h"

#include <complex.h>
#include <errno.h>
#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define STOCHASTIC_MAX_SAMPLES 50000000.0
#define STOCHASTIC_QUANTUM 0x1p-30   /* m/s^2: output grid, see stochastic.h */

/* ---- the noise: rng.h (splitmix64 seeds xoshiro256**) ---------------------------------- */

/* ---- site file ------------------------------------------------------------------------ */

static const struct {
    const char *key;
    size_t off;
} site_keys[] = {
    {"omega_g_rad_s", offsetof(struct stochastic_site, omega_g_rad_s)},
    {"zeta_g", offsetof(struct stochastic_site, zeta_g)},
    {"omega_f_rad_s", offsetof(struct stochastic_site, omega_f_rad_s)},
    {"zeta_f", offsetof(struct stochastic_site, zeta_f)},
    {"t1_s", offsetof(struct stochastic_site, t1_s)},
    {"t2_s", offsetof(struct stochastic_site, t2_s)},
    {"c_1_s", offsetof(struct stochastic_site, c_1_s)},
    {"duration_s", offsetof(struct stochastic_site, duration_s)},
    {"dt_s", offsetof(struct stochastic_site, dt_s)},
};

int stochastic_site_read(struct stochastic_site *site, const char *path)
{
    struct kvfile kv = {0};
    const char *s;
    int rc = kvfile_read(&kv, path);
    if (rc < 0)
        goto fail;
    for (size_t i = 0; i < sizeof site_keys / sizeof site_keys[0]; i++) {
        double *v = (double *)((char *)site + site_keys[i].off);
        rc = kvfile_get_double(&kv, site_keys[i].key, v, 1);
        if (rc < 0)
            goto fail;
        if (!(*v > 0)) {
            rc = error_input(path, kvfile_find(&kv, site_keys[i].key)->line, "%s must be > 0",
                             site_keys[i].key);
            goto fail;
        }
    }
    /* descriptive keys, read so that they are not 'unknown' */
    kvfile_get_string(&kv, "name", &s, 0);
    kvfile_get_string(&kv, "source", &s, 0);
    rc = kvfile_check_unused(&kv);
    if (rc < 0)
        goto fail;
    long line = kvfile_find(&kv, "t2_s")->line;
    if (site->zeta_g >= 1 || site->zeta_f >= 1)
        rc = error_input(path, kvfile_find(&kv, site->zeta_g >= 1 ? "zeta_g" : "zeta_f")->line,
                         "damping ratio must be < 1");
    else if (site->t2_s < site->t1_s || site->t2_s > site->duration_s)
        rc = error_input(path, line, "need t1_s <= t2_s <= duration_s");
    else if (site->duration_s / site->dt_s > STOCHASTIC_MAX_SAMPLES)
        rc = error_input(path, kvfile_find(&kv, "dt_s")->line, "duration_s / dt_s is too many samples");
    else if (M_PI / site->dt_s < 2 * site->omega_g_rad_s)
        rc = error_input(path, kvfile_find(&kv, "dt_s")->line,
                         "dt_s too coarse: the Nyquist frequency must exceed 2 omega_g");
fail:
    kvfile_release(&kv);
    return rc;
}

/* ---- filter and envelope -------------------------------------------------------------- */

static double complex filter(const struct stochastic_site *p, double w)
{
    double wg = p->omega_g_rad_s, wf = p->omega_f_rad_s;
    double complex hg = (wg * wg + 2 * I * p->zeta_g * wg * w) / (wg * wg - w * w + 2 * I * p->zeta_g * wg * w);
    double complex hf = w * w / (wf * wf - w * w + 2 * I * p->zeta_f * wf * w);
    return hg * hf;
}

double stochastic_filter_gain2(const struct stochastic_site *p, double w)
{
    double complex h = filter(p, w);
    return creal(h) * creal(h) + cimag(h) * cimag(h);
}

double stochastic_envelope(const struct stochastic_site *p, double t)
{
    if (t <= 0)
        return 0;
    if (t < p->t1_s)
        return (t / p->t1_s) * (t / p->t1_s);
    if (t <= p->t2_s)
        return 1;
    return exp(-p->c_1_s * (t - p->t2_s));
}

/* ---- generation ----------------------------------------------------------------------- */

/* Smallest 2^a 3^b 5^c >= n: a fast FFT length. */
static size_t fft_length(size_t n)
{
    for (size_t m = n;; m++) {
        size_t k = m;
        while (k % 2 == 0)
            k /= 2;
        while (k % 3 == 0)
            k /= 3;
        while (k % 5 == 0)
            k /= 5;
        if (k == 1)
            return m;
    }
}

int stochastic_generate(struct record *r, const struct stochastic_site *p, uint64_t seed)
{
    int rc = RQ_OK;
    size_t n = (size_t)floor(p->duration_s / p->dt_s + 1e-9) + 1, m = fft_length(n);
    double *x = fftw_malloc(m * sizeof *x);
    fftw_complex *X = fftw_malloc((m / 2 + 1) * sizeof *X);
    fftw_plan fwd = NULL, inv = NULL;
    if (!x || !X) {
        rc = error_run("out of memory generating a stochastic motion");
        goto fail;
    }
    fwd = fftw_plan_dft_r2c_1d((int)m, x, X, FFTW_ESTIMATE | FFTW_NO_SIMD);
    inv = fftw_plan_dft_c2r_1d((int)m, X, x, FFTW_ESTIMATE | FFTW_NO_SIMD);
    if (!fwd || !inv) {
        rc = error_run("FFTW could not plan a transform of length %zu", m);
        goto fail;
    }
    struct rng g;
    rng_seed(&g, seed);
    for (size_t k = 0; k < m; k++)
        x[k] = rng_normal(&g);
    fftw_execute(fwd);
    double dw = 2 * M_PI / ((double)m * p->dt_s);
    for (size_t j = 0; j <= m / 2; j++)
        X[j] *= filter(p, (double)j * dw);
    fftw_execute(inv);
    double peak = 0;
    for (size_t k = 0; k < n; k++) {
        x[k] *= stochastic_envelope(p, (double)k * p->dt_s);
        if (fabs(x[k]) > peak)
            peak = fabs(x[k]);
    }
    r->accel_m_s2 = malloc(n * sizeof *r->accel_m_s2);
    r->format = strdup("stochastic");
    if (!r->accel_m_s2 || !r->format || peak == 0) {
        rc = error_run(peak == 0 ? "stochastic motion is zero" : "out of memory");
        goto fail;
    }
    for (size_t k = 0; k < n; k++)
        r->accel_m_s2[k] = nearbyint(x[k] / peak / STOCHASTIC_QUANTUM) * STOCHASTIC_QUANTUM;
    r->npts = r->npts_file = n;
    r->dt_s = p->dt_s;
fail:
    if (fwd)
        fftw_destroy_plan(fwd);
    if (inv)
        fftw_destroy_plan(inv);
    fftw_free(x);
    fftw_free(X);
    return rc;
}

static int is_file(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

int stochastic_load(struct record *r, const char *spec, const char *search_path, const char *from_file,
                    long from_line)
{
    char site_name[2048], path[4096], tried[8192] = "";
    uint64_t seed = 1;
    const char *colon = strrchr(spec, ':');
    size_t n = colon ? (size_t)(colon - spec) : strlen(spec);
    if (n == 0 || n >= sizeof site_name)
        return error_input(from_file, from_line, "stochastic:%s: expected stochastic:SITE[:SEED]", spec);
    if (colon) {
        char *end;
        errno = 0;
        unsigned long long s = strtoull(colon + 1, &end, 10);
        if (end == colon + 1 || *end || errno == ERANGE || colon[1] == '-')
            return error_input(from_file, from_line, "stochastic:%s: seed '%s' is not a whole number",
                               spec, colon + 1);
        seed = s;
    }
    memcpy(site_name, spec, n);
    site_name[n] = '\0';
    /* as given, then each directory of the search path */
    const char *list = search_path ? search_path : getenv("RAILQUAKE_RECORDS");
    if (!list || !*list)
        list = "records";
    snprintf(path, sizeof path, "%s", site_name);
    snprintf(tried, sizeof tried, "%s", path);
    for (const char *p = list; !is_file(path) && site_name[0] != '/' && *p;) {
        const char *c = strchr(p, ':');
        int len = c ? (int)(c - p) : (int)strlen(p);
        snprintf(path, sizeof path, "%.*s/%s", len, p, site_name);
        size_t used = strlen(tried);
        snprintf(tried + used, sizeof tried - used, ", %s", path);
        p += len + (c ? 1 : 0);
    }
    if (!is_file(path) && site_name[0] != '/') {
        /* the shipped sites beside the program (datadir.h), as the models' files: the
         * installed demo campaign runs from any directory */
        char beside[4096];
        const char *b = datadir_find(site_name, beside, sizeof beside);
        if (b != site_name) {
            snprintf(path, sizeof path, "%s", b);
            size_t used = strlen(tried);
            snprintf(tried + used, sizeof tried - used, ", %s", path);
        }
    }
    if (!is_file(path))
        return strcmp(from_file, "command line") && from_line != RQ_LINE_COMMAND_LINE
                   ? error_input(from_file, from_line, "stochastic:%s: site file '%s' not found; tried: %s",
                                 spec, site_name, tried)
                   : error_input(site_name, 0, "site file not found; tried: %s", tried);
    struct stochastic_site site;
    int rc = stochastic_site_read(&site, path);
    if (rc < 0)
        return rc;
    rc = stochastic_generate(r, &site, seed);
    if (rc < 0)
        return rc;
    r->path = strdup(path);
    return r->path ? RQ_OK : error_run("out of memory");
}
