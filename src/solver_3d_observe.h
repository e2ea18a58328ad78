/* solver_3d_observe.h — what the 3D run observes at an index sample, and the same as a
 * knot of sample_knots.h: the model's evaluation on its track (the vehicle alone on the
 * rigid and lumped tracks, on the FE track model3d_fe.h), the wheels' contact, the bump
 * stops' travel and force; packed into doubles and a regime word for interpolation.
 *
 * Measured against sampling = exact (every sample observed): the same steps; at rest
 * (lumped: El Centro 0.1, 0.4 g, Tianjin 0.1 g, Kobe Kakogawa 0.6 g; rigid and FE, El
 * Centro 0.1 g) the indices within 1.4e-5 of their values (max Q/P within 1e-5), CPU -16
 * to -51 %; at speed, where irregularities put 50-100 Hz into P, State A at 100 km/h
 * (lumped, 10 s) within 2.1e-4 and B at 200 km/h (5 s) ΔP/P̄ 4.8e-4 off (max Q/P 1e-5
 * and 0), against the default tolerances' own 1.1e-3 and 3.8e-3 from rtol 1e-9 / atol
 * 1e-11 (the knots as close to that reference: 0.93e-3 and 4.3e-3); at 300 km/h the steps
 * (0.3 ms) hold less than two samples, so no knot is taken and the rows are the same. */
#ifndef RQ_SOLVER_3D_OBSERVE_H
#define RQ_SOLVER_3D_OBSERVE_H

#include "model3d.h"
#include "sample_knots.h"

#include <stdint.h>

/* the vehicle alone (rigid, lumped track) or on the FE track (model3d_fe.h) */
int solver3d_eval(const struct model3d *m, double t, const double *y, double *ydot,
                  struct model3d_wheel *wh);
void solver3d_events(const struct model3d *m, double t, const double *y, double *g);

struct observation3d {
    struct model3d_wheel wheels[MODEL3D_WHEELS];
    double stop_travel_m[2];        /* each bump stop's travel beyond its clearance */
    double stop_force_n[2];
};

/* The run's values of a sample at t, y, exactly. */
void observation3d_at(const struct model3d *m, double t, const double *y, struct observation3d *o);
/* Doubles of an observation (what the run reads of it), OBSERVATION3D_VALUES of them. */
#define OBSERVATION3D_VALUES (5 * MODEL3D_WHEELS + 4)
void observation3d_pack(const struct observation3d *o, double *v);
/* The exact observation at t, y, pushed as a knot (kept when it is the latest);
 * step_end: a step's end's, whose check may start the backoff (sample_knots.h). */
void observation3d_knot(const struct model3d *m, struct sample_knots *k, double t, const double *y,
                        struct observation3d *o, int step_end);
/* Empty knots of these values with sample_knots.h's tolerances (Q, P, ds and lift). */
int observation3d_knots_init(struct sample_knots *k, double static_wheel_load_n);
/* Its flags as one word: where any differs between two knots the observation has a kink
 * or a jump between them (a zone opening, a bristle sliding, a stop closing); bit 0 a
 * wheel clamped, beyond the first order or derailed (the run stops at such a sample). */
uint64_t observation3d_regime(const struct observation3d *o);
/* The observation of v and a regime word without bit 0 (the inverse of the two above,
 * for the fields they hold; the other fields 0). */
void observation3d_unpack(const double *v, uint64_t word, struct observation3d *o);

#endif
