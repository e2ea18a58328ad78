/* peaks.h — the result of one job: the peaks row, its CSV columns and their units.
 *
 * This is the file contract between the solver, the spooler and the reducer: a job's
 * result file results/NAME/jobs/ID.csv is a header and one peaks row, with the job's
 * identity (params, seed, options: peaks_write_identified_row) after the record, so a
 * results directory names its jobs without their queue. Readers take columns by name.
 * Column names carry their units. Text columns first, then numbers; add columns at the
 * end of the table in peaks.c only. A quantity that is not defined (for example Q/P
 * while the wheel is lifted everywhere, or a 3D-only column in a 2D run) is NaN,
 * written as an empty cell.
 * Timing (cpu_s and the solver counters) varies between runs of the same job, so a
 * result file written for the queue (peaks_write_file with timing = 0) leaves those
 * cells empty: the same job always gives the same bytes. */
#ifndef RQ_PEAKS_H
#define RQ_PEAKS_H

#include <stdio.h>

struct peaks {
    /* identity: copied from the job */
    char job_id[24];
    char model[8];          /* "2d", "3d", "test" */
    char state[4];          /* "A", "B", "C" */
    char record[256];       /* the job's record key (manifest path or sine:...) */
    char status[16];        /* "ok", or why the peaks are partial ("lifted", ...) */
    double pga_g, pga_gal, speed_kmh, duration_s;
    /* derailment indices, max over wheels (track axes; Q positive toward the flange) */
    double max_qp, t_max_qp_s;              /* raw peak of Q/P */
    double max_qp_005, t_max_qp_005_s;      /* Q/P held for >= 0.05 s (duration rule) */
    double max_qp_2m;                       /* 2 m running mean (running train; else NaN) */
    double max_unloading, t_max_unloading_s;/* dP/P = (Pbar - P) / Pbar */
    double max_lift_mm, t_max_lift_s;       /* wheel lift */
    double max_rel_lat_mm, t_max_rel_lat_s; /* wheel-rail relative lateral displacement */
    double max_q_kn, max_p_kn, min_p_kn;    /* peak lateral and vertical wheel-rail forces */
    double static_p_kn;                     /* static wheel load Pbar */
    double qp_wheel;                        /* index of the wheel that governs max_qp */
    /* intensity measures of the scaled motion (intensity.h) */
    double pgv_cm_s, pgd_cm, arias_m_s, cav_m_s, si_cm;
    /* timing (omitted from queue results) */
    double cpu_s, steps, rhs_evals, jac_evals;
    /* times of the peak forces (added after the timing columns) */
    double t_max_q_s, t_max_p_s, t_min_p_s;
    /* secondary lateral bump stop: impacts (closings of its clearance) and the largest
     * stop force, kN (0 and 0 without a stop; NaN when the model does not report them).
     * A threshold reached with stop_impacts > 0 is stop-governed (reduce says so). */
    double stop_impacts, max_stop_force_kn;
    /* the record window run (added after the stop columns): the ground motion's length
     * in s, from t = 0, and where the cut came from: "duration_s" (the job's key),
     * "start_s+duration_s" (the job's key from the manifest's start_s), "manifest" (the
     * record's start_s and duration_s, the paper's cut) or "record" (all of it); empty
     * for a job without a record */
    double motion_s;
    char window[24];
    /* wheelset lateral force over the static wheel load |Q_0 - Q_1| / Pbar (indices.h) */
    double max_hp, t_max_hp_s;
    /* CVODE's linear solver (added after max_hp): KLU's factor entries of the iteration
     * matrix at t0 with the AMD and the COLAMD ordering; the run uses the smaller
     * (integrator.h). Solver effort, omitted from queue results like the timing. */
    double klu_fill_amd, klu_fill_colamd;
    /* the solver's system (integrator.h): states and nonzeros of the Jacobian's fixed
     * pattern (added after the KLU fill) */
    double states, jac_nnz;
    /* CVODE: CPU time in KLU's factorisations and solves (s); timing, omitted from queue
     * results like cpu_s */
    double klu_cpu_s;
    /* the model's exact observations (a contact evaluation each) for the index samples:
     * the samples observed and the knots between which the others were interpolated
     * (sample_knots.h); NaN where the model observes every sample. Solver effort,
     * omitted from queue results like the timing */
    double observations;
};

/* All numbers NaN, strings empty, status "ok". */
void peaks_init(struct peaks *p);
/* A row for people (peaks.csv, solve's standard output): the job file's params, seed
 * and solver options (job_options: two rows that differ by an option alone are two
 * vehicles or solvers) after the text columns the solver writes first; the numbers at
 * `digits` significant digits, rounded (csv_put_rounded) when rounded is 1. */
struct peaks_identity {
    const char *params, *seed, *options;    /* "" when default, unknown or none */
};
void peaks_write_identified_header(FILE *fp);
void peaks_write_identified_row(FILE *fp, const struct peaks *p, const struct peaks_identity *id,
                                int timing, int digits, int rounded);
/* Header + one row with its identity at 10 digits, to path atomically (textfile.h): a
 * job's result file, which thereby names its params, seed and options itself (the
 * reducer takes them from the job file, and reads the columns by name). */
int peaks_write_file(const char *path, const struct peaks *p, const struct peaks_identity *id,
                     int timing);

/* Column table for readers (the reducer). */
enum peaks_column_kind { PEAKS_TEXT, PEAKS_NUMBER };
struct peaks_column {
    const char *name;
    enum peaks_column_kind kind;
    size_t offset;          /* into struct peaks */
    size_t size;            /* text: buffer size */
    int timing;             /* 1: varies between runs */
};
extern const struct peaks_column peaks_columns[];
extern const int peaks_column_count;

/* The number column whose name is closest to name (a misspelling), or NULL. */
const char *peaks_closest_number_column(const char *name);

/* Fill p from one CSV row (cells in header order); unknown columns ignored. */
struct csv_table;
int peaks_from_csv_row(struct peaks *p, const struct csv_table *t, size_t row);
/* The identity columns (params, seed, options) of a row peaks_write_identified_row wrote:
 * 1 and the three copied, or 0 when the row has none of them (a result file of 0.4 and
 * before). */
int peaks_identity_from_csv_row(const struct csv_table *t, size_t row, char *params,
                                size_t params_size, char *seed, size_t seed_size, char *options,
                                size_t options_size);

#endif
