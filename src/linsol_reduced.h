/* linsol_reduced.h — CVODE's linear solver for a mechanical system, KLU on the iteration
 * matrix reduced by its kinematic rows.
 *
 * In y = [q, v, w] with dq/dt = v, the rows of q in CVODE's iteration matrix
 * A = I - gamma J are exactly x_q - gamma x_v = b_q (J's q rows hold a one in v's column
 * and nothing else). Solving them for x_q = (b_q - A_qv x_v) / A_qq and substituting
 * leaves the system in (v, w) alone,
 *     S(r, v_j) = A(r, v_j) - A(r, q_j) A(q_j, v_j) / A(q_j, q_j),   S(r, w) = A(r, w),
 *     S x' = b_r - sum_j A(r, q_j) b_{q_j} / A(q_j, q_j),
 * the Schur complement of the q block, exact (no approximation: the same solution as
 * the full matrix's, to rounding). S has half the rows of a second-order system and the
 * pattern of the stiffness and damping blocks' union, so KLU's factors of S are several
 * times cheaper than those of A (the FE track: measured in make bench). KLU's symbolic
 * analysis of S is done once; every setup refactors it with the first pivot order, and
 * factors afresh when the refactored pivots are poor (KLU's rcond below eps^(2/3), as
 * SUNDIALS' KLU does).
 * rate_of[i] (integrator.h's integrator_system): the state whose value is dy_i/dt, or -1;
 * a row eliminated must hold its diagonal and that column only: an entry elsewhere
 * fails the setup (unrecoverable, named). */
#ifndef RQ_LINSOL_REDUCED_H
#define RQ_LINSOL_REDUCED_H

#include <sundials/sundials_linearsolver.h>

/* The solver for the CSC pattern (col_ptr[n + 1], row_idx[nnz], the diagonal in it) of
 * A; ordering 0 AMD, 1 COLAMD. NULL on failure (reported). */
SUNLinearSolver linsol_reduced_create(int n, const int *col_ptr, const int *row_idx, int nnz,
                                      const int *rate_of, int ordering, SUNContext ctx);
/* The entries of KLU's factors of the reduced matrix of A's values a[nnz] (the same
 * pattern) with ordering 0 AMD or 1 COLAMD: *fill, or -1 and RQ_ERR_RUN. *n_reduced: S's
 * order (may be NULL). */
int linsol_reduced_fill(int n, const int *col_ptr, const int *row_idx, int nnz, const int *rate_of,
                        const double *a, int ordering, long *fill, int *n_reduced);

#endif
