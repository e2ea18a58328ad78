/* model3d_fe.h — the 3D vehicle on the finite-element track (track = fe, track_fe.h).
 *
 * STATE. y = [the vehicle's MODEL3D_NY states, track q (n_dof), track v (n_dof)]: the
 * vehicle's 24 rail-section DOF (MODEL3D_RAIL_DOF) are held at zero; before each force
 * evaluation they are filled, in a copy, with the FE rails' lateral, vertical
 * displacement and roll at each wheel and their rates (the Hermite and linear shape
 * functions, track_fe_rail_at), so model3d_contact.c sees the rail under the wheel as on
 * the lumped track; the contact's force and roll moment on that section go to the FE
 * nodes through the same shape functions (track_fe_add_load: the transpose, so the
 * coupling does no work of its own). The irregularity stays a prescribed offset of the
 * rail head (model3d_contact.c).
 * THE WINDOW. The track moves under the train as a window of track_fe_slabs slabs: the
 * leading wheelset starts three slabs behind its front end; each time the train has run
 * one slab length (every L / V) the state shifts by one slab toward the rear (the rear
 * slab and its rails dropped, a slab at rest added at the front), so every wheel stays
 * within the same 18 nodes of its rail and the Jacobian's pattern is fixed (analysed
 * once by KLU). Chosen over a track as long as the run (27 s at 300 km/h: 2.25 km, 72,000
 * rail DOF) because the coupling of a wheel to every node it will cross would fill the
 * pattern; the cost is one CVODE restart per slab (the state is re-indexed, unchanged).
 * The window must hold the train with two slabs ahead of the leading wheel and one
 * behind the trailing one (track_fe_slabs is checked against it).
 * STATIC. The vehicle settles on the track condensed at its eight wheel points (the
 * 24 x 24 static stiffness of the rail sections there, exact for the linear track),
 * then the FE state is the track's static response to those contact forces.
 * Owns nothing: model3d.c's struct model3d holds the track (model3d_release frees it).
 * No I/O. */
#ifndef RQ_MODEL3D_FE_H
#define RQ_MODEL3D_FE_H

#include "model3d.h"

/* Builds m->fe from m->fe_params (model3d_init, track = fe): the window, the wheels'
 * places in it and the condensed static stiffness. Bad window: FILE:LINE of kv. */
int model3d_fe_build(struct model3d *m, const struct kvfile *kv, double rail_semi_spacing_m);
/* Number of states of the coupled system. */
int model3d_fe_states(const struct model3d *m);
/* Mesh coordinate of wheelset j at t (after m->fe_shifts shifts). */
double model3d_fe_xi(const struct model3d *m, int wheelset, double t);
/* The vehicle's states yb[MODEL3D_NY] with its rail sections (and their rates) taken
 * from the FE rails at each wheel at t. */
void model3d_fe_vehicle_state(const struct model3d *m, double t, const double *y, double *yb);
/* The coupled system's right-hand side; wheels may be NULL. Returns model3d_forces'. */
int model3d_fe_eval(const struct model3d *m, double t, const double *y, double *ydot,
                    struct model3d_wheel wheels[MODEL3D_WHEELS]);
void model3d_fe_events(const struct model3d *m, double t, const double *y, double g[MODEL3D_EVENTS]);
/* Shift the window by one slab at t (the train has run one slab length since the last). */
void model3d_fe_shift(struct model3d *m, double *y);
/* The coupled pattern (CSC, diagonal included): *col_ptr, *row_idx allocated here. */
int model3d_fe_pattern(const struct model3d *m, int **col_ptr, int **row_idx, int *nnz);
/* Tolerances and finite-difference scales per state (model3d_fe.c says why): the
 * vehicle's model3d_scales, the track's rail_factor times atol but on the roll. */
void model3d_fe_scales(const struct model3d *m, double atol, double rail_factor, double *atol_vec,
                       double *typical);
/* The static track under the settled vehicle: y (model3d_fe_states) from the vehicle's
 * equilibrium y_vehicle (MODEL3D_NY, its rail sections at the condensed solution). */
int model3d_fe_static_track(const struct model3d *m, const double *y_vehicle, double *y);

#endif
