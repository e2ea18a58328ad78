/* solver_3d_observe.h — what the 3D run observes at an index sample, and the same as a
 * knot of sample_knots.h: the model's evaluation on its track (the vehicle alone on the
 * rigid and lumped tracks, on the FE track model3d_fe.h), the wheels' contact, the bump
 * stops' travel and force; packed into doubles and a regime word for interpolation.
 *
 * Measured against sampling = exact (every sample observed), the same steps: over the
 * lumped design grid (246 jobs, seed 1) the indices within 1.4e-4 at rest and 8.4e-4 at
 * 100 km/h (max Q/P of Northridge 0.1 g: 1.0e-3 from exact sampling, which is itself
 * 3.8e-3 from rtol 1e-9 / atol 1e-11), at 200-400 km/h the same (the 2 m mean within 1e-6:
 * the steps, 0.3-0.5 ms, hold less than two samples); make table6's cells within 7.2e-5;
 * CPU at rest about half (El Centro 0.1 g, 30 s, lumped: 0.82 against 1.67 s), at
 * 100 km/h -9 to -13 % (two 10 s jobs). Without sample_knots.h's tolerance check a crown-to-shoulder
 * passage at 100 km/h left max Q/P 8.3e-3 low. */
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
