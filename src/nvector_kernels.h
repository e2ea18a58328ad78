/* nvector_kernels.h — the project's vector kernels for SUNDIALS' serial N_Vector.
 *
 * Why: Debian's libsundials (6.4.1) is built without optimisation, and about 30 % of a
 * CVODE job is its vector operations. SUNDIALS lets a program supply a vector's
 * operations (the N_Vector_Ops table, "Description of the NVECTOR Modules" in the
 * SUNDIALS documentation); nvector_kernels_attach puts the project's in a serial vector,
 * compiled with the project's flags. The content (length, data) stays the serial
 * vector's, so N_VGetArrayPointer, KLU and every clone CVODE makes (clones copy the
 * ops) work unchanged, and Debian's package stays the dependency.
 *
 * Each operation does, element by element, the same floating-point operations in the
 * same order as the serial vector's, including its special cases (a linear sum with a
 * = 1 is x + y, not 1 * x + y; z == y is y += a x; ...), so results are byte-identical
 * (tests/test_nvector.c compares every operation and branch with Debian's). The fused
 * and vector-array operations stay unset, as in the serial vector by default: SUNDIALS
 * then composes them from these. */
#ifndef RQ_NVECTOR_KERNELS_H
#define RQ_NVECTOR_KERNELS_H

#include <sundials/sundials_nvector.h>

/* Replace the standard operations (and their local reductions) of the serial vector v
 * by the project's. Clones made afterwards inherit them. */
void nvector_kernels_attach(N_Vector v);

#endif
