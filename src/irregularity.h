/* irregularity.h — random track irregularities: the American (FRA) track spectra and
 * samples drawn from them by inverse FFT.
 *
 * Spectra (one-sided PSD in m^2/(rad/m) of the spatial frequency Omega in rad/m; the
 * usual form of Garg & Dukkipati, Dynamics of Railway Vehicle Systems, 1984, sec. 2.4,
 * and Zhai, Vehicle-Track Coupled Dynamics, 2020, sec. 3.2, from the FRA class
 * constants A_v, A_a (cm^2 rad/m), Omega_s, Omega_c (rad/m) and k = 0.25):
 *   vertical profile  S_v = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2))
 *   alignment         S_a = k A_a Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2))
 *   cross-level       S_c = 4 k A_v Omega_c^2 / ((Omega^2 + Omega_c^2)(Omega^2 + Omega_s^2))
 *   gauge             S_g = 4 k A_a Omega_c^2 / ((Omega^2 + Omega_c^2)(Omega^2 + Omega_s^2))
 * (cross-level as a height difference of the two rails, gauge as a gauge change).
 * Sample: over N points dx apart (N a power of two covering length_m), every FFT bin
 * Omega_j = j dOmega (dOmega = 2 pi / (N dx)) inside the band [2 pi / lambda_max,
 * 2 pi / lambda_min] gets amplitude sqrt(2 S(Omega_j) dOmega) and a uniform random
 * phase; the inverse real FFT (FFTW) is the sample, so its variance over the period is
 * the band's sum S dOmega, the Riemann sum of the spectrum's integral, and bins outside
 * the band are exactly zero. Phases from rng.h seeded by the seed; each kind draws its
 * own stream in a fixed order (vertical, alignment, cross-level, gauge), so a seed gives
 * the same bytes everywhere (FFTW_ESTIMATE | FFTW_NO_SIMD, as stochastic.c).
 * Evaluation: periodic in x (period N dx) by the C1 cubic of Catmull and Rom through
 * the samples; O(1), no allocation, no I/O. */
#ifndef RQ_IRREGULARITY_H
#define RQ_IRREGULARITY_H

#include "kvfile.h"

#include <stddef.h>
#include <stdint.h>

enum irregularity_kind {
    IRREGULARITY_VERTICAL, IRREGULARITY_ALIGNMENT, IRREGULARITY_CROSS_LEVEL,
    IRREGULARITY_GAUGE, IRREGULARITY_KINDS
};

struct irregularity_spectrum {
    double a_v_cm2_rad_per_m, a_a_cm2_rad_per_m;
    double omega_s_rad_per_m, omega_c_rad_per_m, k;
    double lambda_min_m, lambda_max_m;      /* wavelength band */
    double dx_m, length_m;                  /* sample spacing and the length to cover */
    double scale;                           /* amplitude factor (1; 0 = smooth track) */
    double peak_m;                          /* sample_peak_mm: each kind scaled to this
                                               largest |amplitude|; NAN: none */
    int enabled[IRREGULARITY_KINDS];        /* which kinds to generate */
};

struct irregularity {
    size_t n;
    double dx_m;
    double *x[IRREGULARITY_KINDS];          /* samples (m); NULL: identically zero */
};

/* Read the spectrum keys (models/irregularity-class6.params lists them). */
int irregularity_spectrum_read(struct irregularity_spectrum *s, const struct kvfile *kv);
/* One-sided PSD S(Omega) in m^2/(rad/m) (the formulas above, A in cm^2 -> m^2). */
double irregularity_psd(const struct irregularity_spectrum *s, enum irregularity_kind kind,
                        double omega_rad_per_m);
/* Integral of the PSD over the band (m^2): the sample variance it aims at (Simpson on
 * ln Omega, 4000 panels). */
double irregularity_band_variance(const struct irregularity_spectrum *s,
                                  enum irregularity_kind kind);
int irregularity_generate(struct irregularity *irr, const struct irregularity_spectrum *s,
                          uint64_t seed);
/* Scale every generated kind so that its largest |sample| is peak_m (the paper states
 * its class-6 samples as amplitudes within +-4 mm; a Gaussian sample of this spectrum
 * over 2 km peaks at ~4 sigma, about 9 mm). */
void irregularity_scale_peak(struct irregularity *irr, double peak_m);
/* Value at x (m), periodic; 0 for a kind not generated. */
double irregularity_at(const struct irregularity *irr, enum irregularity_kind kind, double x_m);
void irregularity_release(struct irregularity *irr);

#endif
