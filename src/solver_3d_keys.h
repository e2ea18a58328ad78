/* solver_3d_keys.h — the job keys of the 3D model's runs (solver_3d.c), read and checked
 * before any work: every key known, every value in range, the states' contradictions
 * (a motion on State B, a run at rest in A or B, a key the run would ignore) bad input
 * at the key's line.
 * Keys read here (besides the common ones of job.h: speed_kmh, seed, duration_s,
 * record, pga_g):
 *   params               model parameters (default models/crh-3d.params)
 *   irregularity_params  spectrum (default models/irregularity-class6.params)
 *   irregularity         on | off (default on in A and B, off in C)
 *   irregularity_scale   factor on the sample's amplitudes (default 1)
 *   irregularity_peak_mm scale each kind's sample to this largest |amplitude| (mm), or
 *                        none: the spectrum's own amplitudes (default: the spectrum
 *                        file's sample_peak_mm, the paper's +-4 mm in class 6)
 *   irregularity_ramp_m  fade-in length of the irregularity (default 20 m)
 *   track_length_m       run length of a State B run without duration_s (refused where
 *                        it would be ignored)
 *   track                rigid | lumped | fe (default: the params file's; fe:
 *                        model3d_fe.h, CVODE only)
 *   integrator           cvode (default) | zhai;   rtol, atol, dt_s as solver_2d.c (atol
 *                        default 1e-8 m on the vehicle, RAIL_ATOL_FACTOR times it on the rails)
 *   sample_dt_s          interval of the index samples (default 5e-4 s)
 *   history_dt_s         interval of the --history rows (default 5e-3 s)
 *   sampling             knots (default) | exact, as solver_2d.c
 *   creep, dampers       on | off
 *   bump_stop            rubber | steel | none (default: the params file)
 *   wheel_profile, rail_profile, tread, relative_roll, valley_law  as solver_2d.c, but
 *                        wheel_profile a profile file only (the cone-and-flange wheel's
 *                        cone_* keys are the 2D params files')
 *   events               on (default) | off: CVODE restarts at contact and stop events
 *   max_order            CVODE's BDF order limit 1 ... 5 (default 2, MAX_ORDER_DEFAULT)
 *   initial_lateral_m    initial lateral offset of every wheelset (stability checks), an
 *                        equilibrium of its own (model3d_static_solve_offset)
 *   vertical             a vertical record (manifest or file), scaled as the horizontal
 *                        one; or vertical_ratio, the vertical as R times the horizontal
 *                        (solver.h, as model 2d; default none; applied with the record,
 *                        so in States A and C)
 */
#ifndef RQ_SOLVER_3D_KEYS_H
#define RQ_SOLVER_3D_KEYS_H

#include "job.h"
#include "model3d.h"

struct keys3d {
    const char *integrator, *params, *irr_params;
    double rtol, atol, dt_s, sample_dt_s, history_dt_s, irr_scale, irr_ramp_m, track_length_m;
    double initial_lateral_m, irr_peak_mm;   /* NAN with irr_peak_given: none */
    int irr_peak_given;
    int irregularity, earthquake, events;
    const char *sampling;       /* knots | exact (solver.h) */
    long max_order;     /* 0: MAX_ORDER_DEFAULT (solver_3d.c) */
    struct model3d_options opt;
};

/* Reads and checks job's keys into k (RQ_ERR_INPUT naming the key's FILE:LINE). */
int solver_3d_read_keys(struct job *job, struct keys3d *k);

#endif
