/* track_fe_response.h — linear responses of the finite-element track (track_fe.h) for
 * its checks: the static deflection and the point receptance, by KLU (AMD ordering).
 * No I/O but the error messages. */
#ifndef RQ_TRACK_FE_RESPONSE_H
#define RQ_TRACK_FE_RESPONSE_H

#include "track_fe.h"

/* Static deflection K q = F, q[n_dof]. */
int track_fe_response_static(const struct track_fe *t, const double *F, double *q);
/* Point receptance of rail 'rail' at mesh coordinate x in direction c (0 lateral, 1
 * vertical), at n_f frequencies f_hz: (K - w^2 M + i w C) u = N^T e_c with the unit load
 * through the shape functions, the magnitude (m/N) and phase (rad) of N u. */
int track_fe_response_receptance(const struct track_fe *t, int rail, double x, int c,
                                 const double *f_hz, int n_f, double *magnitude, double *phase);

#endif
