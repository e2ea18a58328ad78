/* irregularity.c — FRA track spectra and their inverse-FFT samples (irregularity.h). */
#include "irregularity.h"
#include "error.h"
#include "rng.h"

#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CM2_TO_M2 1e-4
#define IRREGULARITY_MAX_POINTS (1u << 24)

static const char *const kind_keys[IRREGULARITY_KINDS] = {
    "irregularity_vertical", "irregularity_alignment", "irregularity_cross_level",
    "irregularity_gauge",
};

static int read_positive(const struct kvfile *kv, const char *key, double *out)
{
    int rc = kvfile_get_double(kv, key, out, 1);
    if (rc < 0)
        return rc;
    if (!(*out > 0))
        return error_input(kv->path, kvfile_find(kv, key)->line, "%s = %g must be > 0", key, *out);
    return RQ_OK;
}

int irregularity_spectrum_read(struct irregularity_spectrum *s, const struct kvfile *kv)
{
    int rc;
    memset(s, 0, sizeof *s);
    s->scale = 1.0;
    if ((rc = read_positive(kv, "a_v_cm2_rad_per_m", &s->a_v_cm2_rad_per_m)) < 0 ||
        (rc = read_positive(kv, "a_a_cm2_rad_per_m", &s->a_a_cm2_rad_per_m)) < 0 ||
        (rc = read_positive(kv, "omega_s_rad_per_m", &s->omega_s_rad_per_m)) < 0 ||
        (rc = read_positive(kv, "omega_c_rad_per_m", &s->omega_c_rad_per_m)) < 0 ||
        (rc = read_positive(kv, "k", &s->k)) < 0 ||
        (rc = read_positive(kv, "wavelength_min_m", &s->lambda_min_m)) < 0 ||
        (rc = read_positive(kv, "wavelength_max_m", &s->lambda_max_m)) < 0 ||
        (rc = read_positive(kv, "sample_spacing_m", &s->dx_m)) < 0 ||
        (rc = read_positive(kv, "track_length_m", &s->length_m)) < 0)
        return rc;
    const char *peak = NULL;
    if ((rc = kvfile_get_string(kv, "sample_peak_mm", &peak, 1)) < 0)
        return rc;
    char *end = NULL;
    s->peak_m = strcmp(peak, "none") ? 1e-3 * strtod(peak, &end) : NAN;
    if (end && (*end || !(s->peak_m > 0)))
        return error_input(kv->path, kvfile_find(kv, "sample_peak_mm")->line,
                           "sample_peak_mm = '%s': expected a length > 0 (mm) or none", peak);
    if (!(s->lambda_max_m > s->lambda_min_m) || !(s->lambda_min_m >= 2 * s->dx_m))
        return error_input(kv->path, kvfile_find(kv, "wavelength_min_m")->line,
                           "need 2 sample_spacing_m <= wavelength_min_m < wavelength_max_m");
    for (int k = 0; k < IRREGULARITY_KINDS; k++) {
        const char *v = NULL;
        if ((rc = kvfile_get_string(kv, kind_keys[k], &v, 1)) < 0)
            return rc;
        if (strcmp(v, "on") && strcmp(v, "off"))
            return error_input(kv->path, kvfile_find(kv, kind_keys[k])->line,
                               "%s = '%s': expected on or off", kind_keys[k], v);
        s->enabled[k] = !strcmp(v, "on");
    }
    return RQ_OK;
}

double irregularity_psd(const struct irregularity_spectrum *s, enum irregularity_kind kind,
                        double w)
{
    double wc2 = s->omega_c_rad_per_m * s->omega_c_rad_per_m;
    double ws2 = s->omega_s_rad_per_m * s->omega_s_rad_per_m, w2 = w * w;
    double av = s->a_v_cm2_rad_per_m * CM2_TO_M2, aa = s->a_a_cm2_rad_per_m * CM2_TO_M2;
    switch (kind) {
    case IRREGULARITY_VERTICAL:
        return s->k * av * wc2 / (w2 * (w2 + wc2));
    case IRREGULARITY_ALIGNMENT:
        return s->k * aa * wc2 / (w2 * (w2 + wc2));
    case IRREGULARITY_CROSS_LEVEL:
        return 4 * s->k * av * wc2 / ((w2 + wc2) * (w2 + ws2));
    case IRREGULARITY_GAUGE:
        return 4 * s->k * aa * wc2 / ((w2 + wc2) * (w2 + ws2));
    default:
        return 0.0;
    }
}

double irregularity_band_variance(const struct irregularity_spectrum *s,
                                  enum irregularity_kind kind)
{
    /* substitution Omega = e^u: integral of S(e^u) e^u du, Simpson */
    const int n = 4000;
    double u0 = log(2 * M_PI / s->lambda_max_m), u1 = log(2 * M_PI / s->lambda_min_m);
    double h = (u1 - u0) / n, sum = 0;
    for (int i = 0; i <= n; i++) {
        double w = exp(u0 + i * h), f = irregularity_psd(s, kind, w) * w;
        sum += f * (i == 0 || i == n ? 1 : i % 2 ? 4 : 2);
    }
    return s->scale * s->scale * sum * h / 3;
}

/* One kind's sample into x (n points), phases from g. */
static void fill_bins(const struct irregularity_spectrum *s, enum irregularity_kind kind,
                      struct rng *g, size_t n, fftw_complex *X)
{
    double dw = 2 * M_PI / ((double)n * s->dx_m);
    double w_lo = 2 * M_PI / s->lambda_max_m, w_hi = 2 * M_PI / s->lambda_min_m;
    for (size_t j = 0; j <= n / 2; j++) {
        double w = (double)j * dw, phase = 2 * M_PI * rng_uniform(g);
        X[j] = 0;
        /* the Nyquist bin has no phase freedom; the band stays below it (lambda_min >=
         * 2 dx), so it is left out along with everything outside the band */
        if (j == 0 || 2 * j == n || w < w_lo || w > w_hi)
            continue;
        double amp = s->scale * sqrt(2 * irregularity_psd(s, kind, w) * dw);
        /* c2r gives x_k = sum over the full spectrum: X_j and its conjugate at n - j,
         * so amp/2 here is the cosine amplitude amp */
        X[j] = 0.5 * amp * cexp(I * phase);
    }
}

int irregularity_generate(struct irregularity *irr, const struct irregularity_spectrum *s,
                          uint64_t seed)
{
    int rc = RQ_ERR_RUN;
    memset(irr, 0, sizeof *irr);
    size_t n = 2;
    while ((double)n * s->dx_m < s->length_m && n < IRREGULARITY_MAX_POINTS)
        n *= 2;
    if ((double)n * s->dx_m < s->length_m)
        return error_run("irregularity: track_length_m %g needs more than %u samples",
                         s->length_m, IRREGULARITY_MAX_POINTS);
    irr->n = n;
    irr->dx_m = s->dx_m;
    double *x = fftw_malloc(n * sizeof *x);
    fftw_complex *X = fftw_malloc((n / 2 + 1) * sizeof *X);
    fftw_plan inv = NULL;
    if (!x || !X) {
        error_run("out of memory generating a track irregularity");
        goto fail;
    }
    inv = fftw_plan_dft_c2r_1d((int)n, X, x, FFTW_ESTIMATE | FFTW_NO_SIMD);
    if (!inv) {
        error_run("FFTW could not plan a transform of length %zu", n);
        goto fail;
    }
    struct rng g;
    rng_seed(&g, seed);
    for (int k = 0; k < IRREGULARITY_KINDS; k++) {
        /* every kind consumes its draws, enabled or not, so switching one kind on does
         * not change the others' samples */
        fill_bins(s, (enum irregularity_kind)k, &g, n, X);
        if (!s->enabled[k])
            continue;
        fftw_execute(inv);
        irr->x[k] = malloc(n * sizeof(double));
        if (!irr->x[k]) {
            error_run("out of memory generating a track irregularity");
            goto fail;
        }
        memcpy(irr->x[k], x, n * sizeof(double));
    }
    rc = RQ_OK;
fail:
    if (inv)
        fftw_destroy_plan(inv);
    fftw_free(x);
    fftw_free(X);
    if (rc != RQ_OK)
        irregularity_release(irr);
    return rc;
}

double irregularity_at(const struct irregularity *irr, enum irregularity_kind kind, double x_m)
{
    const double *v = irr->x[kind];
    if (!v || irr->n < 4)
        return 0.0;
    double period = (double)irr->n * irr->dx_m, u = fmod(x_m, period);
    if (u < 0)
        u += period;
    u /= irr->dx_m;
    size_t i = (size_t)u, n = irr->n;
    if (i >= n)
        i = n - 1;
    double t = u - (double)i;
    double p0 = v[(i + n - 1) % n], p1 = v[i], p2 = v[(i + 1) % n], p3 = v[(i + 2) % n];
    /* Catmull-Rom: C1, through the samples */
    return p1 + 0.5 * t * (p2 - p0 + t * (2 * p0 - 5 * p1 + 4 * p2 - p3 + t * (3 * (p1 - p2) + p3 - p0)));
}

void irregularity_scale_peak(struct irregularity *irr, double peak_m)
{
    for (int k = 0; k < IRREGULARITY_KINDS; k++) {
        double *v = irr->x[k], m = 0;
        if (!v)
            continue;
        for (size_t i = 0; i < irr->n; i++)
            m = fmax(m, fabs(v[i]));
        for (size_t i = 0; m > 0 && i < irr->n; i++)
            v[i] *= peak_m / m;
    }
}

void irregularity_release(struct irregularity *irr)
{
    for (int k = 0; k < IRREGULARITY_KINDS; k++) {
        free(irr->x[k]);
        irr->x[k] = NULL;
    }
    irr->n = 0;
}
