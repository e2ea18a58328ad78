/* test_linsol.c — the linear solver reduced by the kinematic rows (linsol_reduced.h):
 * on a second-order system's iteration matrix A = I - gamma J (q rows x_q - gamma x_v,
 * the rest random and sparse, some q rows held as identity rows, first-order states
 * too) its solution against A itself (the residual) and against KLU on the whole matrix;
 * its factors against the whole matrix's; a kinematic row with another entry fails the
 * setup; refactoring at another gamma still solves. */
#include "linsol_reduced.h"
#include "tap.h"

#include <klu.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#define NQ 60                   /* q and v pairs */
#define NW 12                   /* first-order states */
#define N (2 * NQ + NW)
#define HELD 5                  /* the first q rows held (dq/dt = 0, J's row empty) */

static uint64_t seed = 12345;
static double rnd(void)         /* in (-1, 1) */
{
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(seed >> 11) / 4503599627370496.0 - 1.0;
}

/* J's pattern: q rows (diagonal, v; and one structural zero, as the FE track's held rail
 * sections have); v and w rows a band of random couplings */
static int dep(int row, int col)
{
    if (row == col)
        return 1;
    if (row < NQ)
        return col == row + NQ || (row == HELD + 1 && col == NQ + HELD + 2);
    int a = row % NQ, b = col % NQ;
    return abs(a - b) <= 2 || (row >= 2 * NQ && col >= 2 * NQ) || (a * 7 + b) % 29 == 0;
}

struct system {
    int cp[N + 1], ri[N * N], rate_of[N], nnz;
    double j[N * N];
};

static void build(struct system *s)
{
    s->nnz = 0;
    for (int col = 0; col < N; col++) {
        s->cp[col] = s->nnz;
        for (int row = 0; row < N; row++)
            if (dep(row, col)) {
                double v = 0;
                if (row < NQ)
                    v = col == row + NQ && row >= HELD ? 1.0 : 0.0;   /* dq/dt = v, or held */
                else
                    v = row == col ? -50.0 * (1 + fabs(rnd())) : 20.0 * rnd();
                s->ri[s->nnz] = row;
                s->j[s->nnz++] = v;
            }
    }
    s->cp[N] = s->nnz;
    for (int i = 0; i < N; i++)
        s->rate_of[i] = i < NQ ? i + NQ : -1;
}

static void iteration_matrix(const struct system *s, double gamma, SUNMatrix A)
{
    sunindextype *cp = SUNSparseMatrix_IndexPointers(A), *ri = SUNSparseMatrix_IndexValues(A);
    double *a = SUNSparseMatrix_Data(A);
    for (int c = 0; c <= N; c++)
        cp[c] = s->cp[c];
    for (int col = 0; col < N; col++)
        for (int k = s->cp[col]; k < s->cp[col + 1]; k++) {
            ri[k] = s->ri[k];
            a[k] = (s->ri[k] == col ? 1.0 : 0.0) - gamma * s->j[k];
        }
}

/* |A x - b|_inf / |b|_inf */
static double residual(const struct system *s, SUNMatrix A, const double *x, const double *b)
{
    double r[N], worst = 0, bmax = 0;
    const double *a = SUNSparseMatrix_Data(A);
    memcpy(r, b, sizeof r);
    for (int col = 0; col < N; col++)
        for (int k = s->cp[col]; k < s->cp[col + 1]; k++)
            r[s->ri[k]] -= a[k] * x[col];
    for (int i = 0; i < N; i++) {
        worst = fmax(worst, fabs(r[i]));
        bmax = fmax(bmax, fabs(b[i]));
    }
    return worst / bmax;
}

int main(void)
{
    static struct system s;
    SUNContext ctx;
    if (SUNContext_Create(NULL, &ctx) != 0)
        return 1;
    build(&s);
    SUNMatrix A = SUNSparseMatrix(N, N, s.nnz, CSC_MAT, ctx);
    N_Vector x = N_VNew_Serial(N, ctx), b = N_VNew_Serial(N, ctx), xf = N_VNew_Serial(N, ctx);
    SUNLinearSolver ls = linsol_reduced_create(N, s.cp, s.ri, s.nnz, s.rate_of, 0, ctx);
    SUNLinearSolver full = SUNLinSol_KLU(x, A, ctx);
    if (!ok(A && x && b && xf && ls && full, "the reduced solver and KLU on the whole matrix"))
        return tap_done();
    double *bv = N_VGetArrayPointer(b);
    for (int i = 0; i < N; i++)
        bv[i] = rnd();
    for (int pass = 0; pass < 2; pass++) {
        double gamma = pass ? 3e-3 : 1e-4;     /* a refactorisation at another gamma */
        iteration_matrix(&s, gamma, A);
        int rc = SUNLinSolSetup(ls, A), rf = SUNLinSolSetup(full, A);
        rc |= SUNLinSolSolve(ls, A, x, b, 0.0);
        rf |= SUNLinSolSolve(full, A, xf, b, 0.0);
        double res = residual(&s, A, N_VGetArrayPointer(x), bv), diff = 0;
        for (int i = 0; i < N; i++)
            diff = fmax(diff, fabs(N_VGetArrayPointer(x)[i] - N_VGetArrayPointer(xf)[i]) /
                                  fmax(1e-300, fabs(N_VGetArrayPointer(xf)[i])));
        ok(rc == 0 && rf == 0 && res < 1e-13 && diff < 1e-10,
           "gamma %g: the reduced solve's residual %.2g, against KLU on the whole matrix %.2g "
           "(relative, largest)", gamma, res, diff);
    }
    /* the factors of the reduced matrix against the whole matrix's (AMD both) */
    long fill = -1;
    int order = 0;
    klu_l_common common;
    klu_l_defaults(&common);
    common.ordering = 0;
    SuiteSparse_long cp[N + 1], *ri = malloc(sizeof *ri * (size_t)s.nnz);
    for (int c = 0; c <= N; c++)
        cp[c] = s.cp[c];
    for (int k = 0; k < s.nnz && ri; k++)
        ri[k] = s.ri[k];
    klu_l_symbolic *sym = ri ? klu_l_analyze(N, cp, ri, &common) : NULL;
    klu_l_numeric *num = sym ? klu_l_factor(cp, ri, SUNSparseMatrix_Data(A), sym, &common) : NULL;
    int rc = linsol_reduced_fill(N, s.cp, s.ri, s.nnz, s.rate_of, SUNSparseMatrix_Data(A), 0, &fill, &order);
    long whole = num ? (long)(num->lnz + num->unz + num->nzoff) : -1;
    ok(rc == 0 && num && order == N - NQ && fill > 0 && fill < whole,
       "the reduced matrix (order %d of %d) factors into %ld entries, the whole one %ld", order, N,
       fill, whole);
    klu_l_free_numeric(&num, &common);
    klu_l_free_symbolic(&sym, &common);
    free(ri);
    /* a kinematic row with an entry besides its diagonal and rate: the setup fails */
    for (int k = s.cp[NQ + HELD + 2]; k < s.cp[NQ + HELD + 3]; k++)
        if (s.ri[k] == HELD + 1)
            s.j[k] = 0.5;   /* x_q's row HELD + 1 now depends on v_{HELD + 2}: not kinematic */
    iteration_matrix(&s, 1e-4, A);
    ok(SUNLinSolSetup(ls, A) != 0, "a kinematic row with another entry fails the setup");
    SUNLinSolFree(ls);
    SUNLinSolFree(full);
    SUNMatDestroy(A);
    N_VDestroy(x);
    N_VDestroy(b);
    N_VDestroy(xf);
    SUNContext_Free(&ctx);
    return tap_done();
}
