/* record.h — earthquake ground motions: manifests, readers, units, baseline, scaling.
 *
 * A record is a uniformly sampled horizontal ground acceleration in m/s^2 (SI inside;
 * g, gal and m/s^2 are converted when reading). Sample k is at t = k * dt_s, k = 0 ...
 * npts-1 (the convention of ../shared/records/SOURCES.md).
 * spec, as given to record_load():
 *   NAME.rec                a manifest (key = value: name, earthquake, station, component,
 *                           file, format, units, dt, source, licence); its 'file' is looked
 *                           up on the records search path
 *   a data file             read with its layout detected (or format= in options)
 *   sine:CYCLES:FREQ_HZ     the paper's n-cycle sine, amplitude 1 m/s^2 before scaling
 *   stochastic:SITE[:SEED]  filtered white noise with an envelope; SITE is a .site file
 * Search path for a manifest's 'file' (and for a bare name that is not found as given):
 * the manifest's own directory first, then the option (colon-separated), else
 * $RAILQUAKE_RECORDS, else records/, ../shared/records, and MDIR/../shared/records,
 * MDIR/../../shared/records (MDIR the manifest's directory, so a manifest under the
 * project's records/ finds ../shared/records from any working directory).
 * A file not found names every place tried.
 * Order of processing: read, convert to m/s^2, (with use_cut) drop the samples before the
 * manifest's start_s, trim to trim_s, baseline correction.
 * Errors name FILE:LINE and return RQ_ERR_INPUT; nothing is written.
 * The record owns every pointer in it; record_release() frees them. */
#ifndef RQ_RECORD_H
#define RQ_RECORD_H

#include <stddef.h>

struct record {
    char *name;           /* manifest name, or the spec */
    char *path;           /* the data file read (NULL for analytic motions) */
    char *format;         /* layout: "two-column", "dollar-header", "at2-old", "at2-peknold",
                           * "at2", "knet", "plain", "sine", "stochastic" */
    char *earthquake, *station, *component, *source, *licence;  /* from the manifest, may be NULL */
    size_t npts;
    double dt_s;
    double *accel_m_s2;   /* npts samples */
    /* Added after the first interface (append only): */
    char *manifest;       /* the manifest read, NULL for a bare data file or analytic motion */
    char *units;          /* units of the data file: "g", "gal", "m/s2" (NULL: analytic) */
    char *paper_slot;     /* manifest: the paper's slot, e.g. "Chi-Chi 1999" (may be NULL) */
    char *match;          /* manifest: exact | close | substitute | other-component (may be NULL) */
    double paper_pga_gal; /* manifest: the paper's PGA for the slot, signed (NaN if absent) */
    double cut_s;         /* manifest duration_s: the paper's cut. Applied by record_load only
                           * with options.use_cut (jobs do); NaN if absent */
    size_t pad_rows;      /* leading padding rows detected (P695 (0,0) row), kept as the t = 0 sample */
    double t0_file_s;     /* time of the first sample in the file's time column (0 for most) */
    size_t npts_file;     /* samples read, before trimming */
    char *role;           /* manifest: "paper" (one of the six paper slots) or "alternate" */
    double cut_start_s;   /* manifest start_s: where the paper's cut begins in the file (a
                           * window [start_s, start_s + duration_s]); applied with the cut
                           * (options.use_cut), the window's first sample becoming t = 0;
                           * 0 if absent */
};

/* Bounds of a ground motion (chosen, so that an absurd input is bad input before any
 * work, never a hang, an exhausted memory or undefined behaviour): accelerographs
 * sample at 50 Hz to 1 kHz, so dt is taken in [1e-4, 1] s (the SDOF recurrence of the
 * SI sub-steps a coarse record, so only a fine dt costs time: period / dt steps); the
 * longest records (K-NET, Tohoku 2011) last about 300 s, so a record is at most one
 * hour. */
/* sine:CYCLES:FREQ_HZ's samples a cycle when no DT_S is given (dt = 1 / (200 f)); a DT_S
 * equal to that to 1e-12 is the same motion (record.c, record_spec.c). */
#define RECORD_SINE_SAMPLES_PER_CYCLE 200
#define RECORD_MIN_DT_S 1e-4
#define RECORD_MAX_DT_S 1.0
#define RECORD_MAX_DURATION_S 3600.0

enum record_baseline { RECORD_BASELINE_NONE = 0, RECORD_BASELINE_MEAN, RECORD_BASELINE_LINEAR };

struct record_options {
    const char *search_path;       /* NULL: environment, then defaults */
    double trim_s;                 /* keep t <= trim_s; <= 0 or NaN: everything */
    enum record_baseline baseline;
    /* Added (append only): overrides for a bare data file (NULL / 0: from manifest or file) */
    const char *format;            /* layout name, see struct record.format */
    const char *units;             /* "g", "gal", "m/s2" */
    double dt_s;                   /* <= 0 or NaN: from the manifest or the file */
    int use_cut;                   /* 1: when trim_s is not given, trim to the manifest's
                                    * duration_s (the paper's cut), as a job does */
    /* where the record was named, for the messages of a bad sine: or stochastic: spec
     * (NULL: "command line") */
    const char *spec_file;
    long spec_line;
};

/* Units name -> factor to m/s^2 (g: RQ_G_M_S2, gal = cm/s^2: 0.01, m/s2: 1);
 * accepts g, gal, cm/s2, cm/s^2, m/s2, m/s^2 (any case). Returns 0 when unknown. */
double record_units_factor(const char *units);

int record_load(struct record *r, const char *spec, const struct record_options *opt);
/* 1 when spec names a manifest (NAME.rec), as record_load reads it. */
int record_spec_is_manifest(const char *spec);
/* Peak |a| in m/s^2, its signed value and time. */
double record_pga(const struct record *r, double *signed_peak, double *t_peak_s);
/* Multiply so that |peak| equals pga_m_s2 exactly (to rounding). */
int record_scale_to_pga(struct record *r, double pga_m_s2);
/* Linear interpolation between samples; 0 before t = 0 and after the last sample. */
double record_accel_at(const struct record *r, double t_s);
/* factor times record_accel_at (m/s^2); 0 when r is NULL: a component of the ground
 * motion that a run does not have (the models' vertical base motion, solver.h). */
double record_accel_scaled_at(const struct record *r, double factor, double t_s);
double record_duration_s(const struct record *r);
/* Two-column text (t in s, a in m/s^2, %.17g): reads back identically. */
int record_write(const struct record *r, const char *path);
void record_release(struct record *r);

#endif
