/* stochastic.h — the seeded stochastic default motion: Clough–Penzien filtered white
 * noise times a Jennings envelope, with its site parameters in a records/NAME.site file.
 *
 * Model (Clough & Penzien, Dynamics of Structures, 1975, sec. 25-3): white noise w(t)
 * passes the Kanai–Tajimi ground filter and the Clough–Penzien high-pass filter,
 *   H(w) = H_g(w) H_f(w),
 *   H_g = (wg^2 + 2i zg wg w) / (wg^2 - w^2 + 2i zg wg w),  H_f = w^2 / (wf^2 - w^2 + 2i zf wf w),
 * so that the stationary PSD is S0 |H|^2 (the Clough–Penzien spectrum). The stationary
 * sample is multiplied by the envelope of Jennings, Housner & Tsai (1968):
 *   e(t) = (t/t1)^2 (t < t1), 1 (t1 <= t <= t2), exp(-c (t - t2)) (t > t2).
 * The filtering is done on the FFT (FFTW, circular over the padded length: the noise is
 * generated over the whole FFT length, so the filtered sample is stationary, with no
 * start-up transient) and the result is scaled to |peak| = 1 m/s^2 (like the sine; jobs
 * scale it to their PGA).
 * Determinism: the noise is xoshiro256** seeded by splitmix64 from SEED; a normal deviate
 * is the Irwin–Hall sum of 12 uniforms minus 6 (only + and -, exact across machines; the
 * filtered sample is Gaussian by the central limit theorem anyway). FFTW is planned with
 * FFTW_ESTIMATE | FFTW_NO_SIMD (a fixed plan, scalar code), and the samples are rounded
 * to multiples of 2^-30 m/s^2 so that last-bit differences of libm between machines do
 * not reach the bytes. Same SITE and SEED: the same bytes.
 * FFTW planning is not thread-safe: call from one thread at a time. */
#ifndef RQ_STOCHASTIC_H
#define RQ_STOCHASTIC_H

#include "record.h"

#include <stdint.h>

struct stochastic_site {
    double omega_g_rad_s, zeta_g;     /* Kanai–Tajimi ground filter */
    double omega_f_rad_s, zeta_f;     /* Clough–Penzien high-pass filter */
    double t1_s, t2_s, c_1_s;         /* Jennings envelope: rise end, plateau end, decay rate */
    double duration_s, dt_s;
};

/* Read a .site file (key = value; every key required, see records/NAME.site). */
int stochastic_site_read(struct stochastic_site *site, const char *path);
/* |H(omega)|^2 of the site's filters (the shape of the stationary PSD). */
double stochastic_filter_gain2(const struct stochastic_site *site, double omega_rad_s);
/* Jennings envelope e(t) in [0, 1]. */
double stochastic_envelope(const struct stochastic_site *site, double t_s);
/* Fill r (npts, dt, accel; format "stochastic") from the site and seed. */
int stochastic_generate(struct record *r, const struct stochastic_site *site, uint64_t seed);
/* spec after "stochastic:": SITE[:SEED] (SEED a decimal integer, default 1); SITE is
 * looked up as given, then under each directory of search_path (NULL: records/). */
int stochastic_load(struct record *r, const char *spec, const char *search_path, const char *from_file,
                    long from_line);

#endif
