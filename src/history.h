/* history.h — the column names and the wheel columns of a solve's time history
 * (solve --history), one spelling for both models, so a spreadsheet or a script reads a
 * 2D and a 3D history alike: the state's DOF by model2d_dof_name / model3d_dof_name
 * (NAME_m, NAME_rad), their rates as NAME_rate_m_s / NAME_rate_rad_s, then per wheel
 * (label l, r in 2D; w1l ... w4r in 3D, wheelset 1 leading) q_W_kn, p_W_kn, qp_W (Q/P,
 * empty while the wheel is lifted or unloaded), lift_W_mm and ds_W_mm; a model may add
 * its own columns after those five. No state: the writers take the stream. */
#ifndef RQ_HISTORY_H
#define RQ_HISTORY_H

#include <stddef.h>
#include <stdio.h>

/* The rate column of DOF column dof ("car_y_m" -> "car_y_rate_m_s", "car_roll_rad" ->
 * "car_roll_rate_rad_s"), in buf. */
void history_rate_name(const char *dof, char *buf, size_t size);
/* The five wheel columns' names for wheel label w. */
void history_wheel_header(FILE *fp, const char *w);
/* Their values (forces in N, lengths in m, converted to the columns' units). */
void history_wheel_values(FILE *fp, double q_n, double p_n, int lifted, double lift_m, double ds_m);

#endif
