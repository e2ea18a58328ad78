/* linsol_reduced.c — KLU on CVODE's iteration matrix reduced by its kinematic rows
 * (linsol_reduced.h). */
#include "linsol_reduced.h"
#include "error.h"

#include <klu.h>
#include <sundials/sundials_nvector.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct reduced {
    int n, ns, nnz, n_elim, n_zero;
    int *keep;                  /* state -> row of S, -1 eliminated */
    int *elim, *rate;           /* the eliminated states and their rates */
    int *qdiag, *qrate;         /* per eliminated state: A's entries (q, q) and (q, rate) */
    int *zero;                  /* A's entries in eliminated rows that must be zero */
    const int *acp, *ari;       /* A's pattern (the caller's, fixed) */
    long *dpos, *qpos;          /* per A entry: S entry of its direct / eliminated term */
    int *qstart, *qrow, *qk;    /* per eliminated state e, [qstart[e], qstart[e + 1]): the
                                 * kept rows of its column (S's rows) and A's entries */
    double *qval;               /* A(r, q) / A(q, q) there, at the last setup */
    SuiteSparse_long *scp, *sri;
    double *sval, *a, *rhs;
    klu_l_symbolic *sym;
    klu_l_numeric *num;
    klu_l_common common;
    long last_flag;
};

static void reduced_free(struct reduced *r)
{
    if (r->num)
        klu_l_free_numeric(&r->num, &r->common);
    if (r->sym)
        klu_l_free_symbolic(&r->sym, &r->common);
    free(r->keep);
    free(r->elim);
    free(r->rate);
    free(r->qdiag);
    free(r->qrate);
    free(r->zero);
    free(r->dpos);
    free(r->qpos);
    free(r->qstart);
    free(r->qrow);
    free(r->qk);
    free(r->qval);
    free(r->scp);
    free(r->sri);
    free(r->sval);
    free(r->a);
    free(r->rhs);
    free(r);
}

static int cmp_long(const void *x, const void *y)
{
    SuiteSparse_long a = *(const SuiteSparse_long *)x, b = *(const SuiteSparse_long *)y;
    return (a > b) - (a < b);
}

/* the eliminated states and the pattern of S; -1 if rate_of is not a kinematic map */
static int build_maps(struct reduced *r, const int *rate_of)
{
    int n = r->n, *src = malloc(sizeof(int) * (size_t)n);
    if (!src)
        return error_run("out of memory");
    for (int i = 0; i < n; i++)
        src[i] = -1;
    for (int i = 0; i < n; i++) {
        int v = rate_of[i];
        if (v < 0)
            continue;
        if (v >= n || v == i || rate_of[v] >= 0 || src[v] >= 0) {
            free(src);
            return error_run("reduced linear solver: state %d's rate %d is not a kinematic pair", i, v);
        }
        src[v] = i;
        r->elim[r->n_elim] = i;
        r->rate[r->n_elim++] = v;
    }
    for (int i = 0, k = 0; i < n; i++)
        r->keep[i] = rate_of[i] >= 0 ? -1 : k++;
    r->ns = n - r->n_elim;
    /* S's columns: a kept column's kept rows, and its source q's kept rows */
    long *where = malloc(sizeof(long) * (size_t)n), cap = r->nnz, count = 0;
    r->scp = calloc((size_t)r->ns + 1, sizeof *r->scp);
    r->sri = malloc(sizeof *r->sri * (size_t)(cap ? cap : 1));
    int rc = where && r->scp && r->sri ? RQ_OK : error_run("out of memory");
    for (int i = 0; i < n && rc >= 0; i++)
        where[i] = -1;
    for (int j = 0; j < n && rc >= 0; j++) {
        if (r->keep[j] < 0)
            continue;
        long start = count;
        for (int pass = 0; pass < 2; pass++) {
            int c = pass ? src[j] : j;
            for (int k = c < 0 ? 0 : r->acp[c]; c >= 0 && k < r->acp[c + 1]; k++) {
                int row = r->ari[k];
                if (r->keep[row] < 0 || where[row] >= start)
                    continue;
                where[row] = count;
                r->sri[count++] = r->keep[row];
            }
        }
        qsort(r->sri + start, (size_t)(count - start), sizeof *r->sri, cmp_long);
        r->scp[r->keep[j] + 1] = count;
    }
    free(where);
    free(src);
    return rc;
}

/* the S entry (row, col) of S's sorted column col */
static long spos(const struct reduced *r, int row, int col)
{
    long lo = r->scp[col], hi = r->scp[col + 1] - 1;
    while (lo <= hi) {
        long mid = (lo + hi) / 2;
        if (r->sri[mid] == row)
            return mid;
        if (r->sri[mid] < row)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

/* each A entry's place in S, and the entries of the eliminated rows */
static void build_positions(struct reduced *r, const int *rate_of)
{
    for (int j = 0; j < r->n; j++)
        for (int k = r->acp[j]; k < r->acp[j + 1]; k++) {
            int row = r->ari[k];
            r->dpos[k] = r->qpos[k] = -1;
            if (r->keep[row] >= 0 && r->keep[j] >= 0)
                r->dpos[k] = spos(r, r->keep[row], r->keep[j]);
            else if (r->keep[row] >= 0)
                r->qpos[k] = spos(r, r->keep[row], r->keep[rate_of[j]]);
            else if (j != row && j != rate_of[row])
                r->zero[r->n_zero++] = k;
        }
    for (int e = 0, m = 0; e < r->n_elim; e++) {
        int q = r->elim[e];
        r->qstart[e] = m;
        for (int k = r->acp[q]; k < r->acp[q + 1]; k++)
            if (r->keep[r->ari[k]] >= 0) {
                r->qrow[m] = r->keep[r->ari[k]];
                r->qk[m++] = k;
            }
        r->qstart[e + 1] = m;
        r->qdiag[e] = r->qrate[e] = -1;
        for (int k = r->acp[q]; k < r->acp[q + 1]; k++)
            if (r->ari[k] == q)
                r->qdiag[e] = k;
        for (int k = r->acp[r->rate[e]]; k < r->acp[r->rate[e] + 1]; k++)
            if (r->ari[k] == q)
                r->qrate[e] = k;
    }
}

static struct reduced *reduced_new(int n, const int *col_ptr, const int *row_idx, int nnz,
                                   const int *rate_of)
{
    struct reduced *r = calloc(1, sizeof *r);
    if (!r) {
        error_run("out of memory");
        return NULL;
    }
    r->n = n;
    r->nnz = nnz;
    r->acp = col_ptr;
    r->ari = row_idx;
    size_t un = (size_t)n, unz = (size_t)(nnz ? nnz : 1);
    r->keep = malloc(sizeof(int) * un);
    r->elim = malloc(sizeof(int) * un);
    r->rate = malloc(sizeof(int) * un);
    r->qdiag = malloc(sizeof(int) * un);
    r->qrate = malloc(sizeof(int) * un);
    r->zero = malloc(sizeof(int) * unz);
    r->dpos = malloc(sizeof(long) * unz);
    r->qpos = malloc(sizeof(long) * unz);
    r->a = malloc(sizeof(double) * unz);
    r->rhs = malloc(sizeof(double) * un);
    r->qstart = malloc(sizeof(int) * (un + 1));
    r->qrow = malloc(sizeof(int) * unz);
    r->qk = malloc(sizeof(int) * unz);
    r->qval = malloc(sizeof(double) * unz);
    if (!r->qval || !r->qstart || !r->qrow || !r->qk || !r->keep || !r->elim || !r->rate || !r->qdiag || !r->qrate || !r->zero || !r->dpos ||
        !r->qpos || !r->a || !r->rhs) {
        error_run("out of memory");
        reduced_free(r);
        return NULL;
    }
    if (build_maps(r, rate_of) < 0 || !(r->sval = malloc(sizeof(double) * (size_t)(r->scp[r->ns] + 1)))) {
        if (!r->sval)
            error_run("out of memory");
        reduced_free(r);
        return NULL;
    }
    build_positions(r, rate_of);
    for (int e = 0; e < r->n_elim; e++)
        if (r->qdiag[e] < 0) {
            error_run("reduced linear solver: state %d has no diagonal entry", r->elim[e]);
            reduced_free(r);
            return NULL;
        }
    klu_l_defaults(&r->common);
    return r;
}

/* S's values from A's a[nnz] (kept in r->a for the solves) */
static int assemble(struct reduced *r, const double *a)
{
    memcpy(r->a, a, sizeof(double) * (size_t)r->nnz);
    for (int z = 0; z < r->n_zero; z++)
        if (a[r->zero[z]] != 0.0)
            return error_run("reduced linear solver: entry %d of a kinematic row is not zero",
                             r->zero[z]);
    memset(r->sval, 0, sizeof(double) * (size_t)r->scp[r->ns]);
    for (int k = 0; k < r->nnz; k++)
        if (r->dpos[k] >= 0)
            r->sval[r->dpos[k]] += a[k];
    for (int e = 0; e < r->n_elim; e++) {
        double d = a[r->qdiag[e]], f = r->qrate[e] >= 0 ? a[r->qrate[e]] / d : 0.0;
        for (int m = r->qstart[e]; m < r->qstart[e + 1]; m++) {
            r->qval[m] = a[r->qk[m]] / d;
            if (f != 0.0)
                r->sval[r->qpos[r->qk[m]]] -= a[r->qk[m]] * f;
        }
    }
    return RQ_OK;
}

/* factor S (the first time, or when the refactored pivots are poor) or refactor it */
static int factor(struct reduced *r)
{
    if (!r->sym && !(r->sym = klu_l_analyze(r->ns, r->scp, r->sri, &r->common)))
        return -1;
    if (r->num) {
        if (klu_l_refactor(r->scp, r->sri, r->sval, r->sym, r->num, &r->common) &&
            klu_l_rcond(r->sym, r->num, &r->common) && r->common.rcond >= pow(DBL_EPSILON, 2.0 / 3.0))
            return 0;
        klu_l_free_numeric(&r->num, &r->common);
    }
    r->num = klu_l_factor(r->scp, r->sri, r->sval, r->sym, &r->common);
    return r->num && r->common.status == KLU_OK ? 0 : -1;
}

int linsol_reduced_fill(int n, const int *col_ptr, const int *row_idx, int nnz, const int *rate_of,
                        const double *a, int ordering, long *fill, int *n_reduced)
{
    struct reduced *r = reduced_new(n, col_ptr, row_idx, nnz, rate_of);
    *fill = -1;
    if (!r)
        return RQ_ERR_RUN;
    r->common.ordering = ordering;
    int rc = assemble(r, a);
    if (rc >= 0 && factor(r) < 0)
        rc = error_run("KLU: factoring the reduced iteration matrix at t0 failed (status %d, "
                       "ordering %d)", (int)r->common.status, ordering);
    if (rc >= 0)
        *fill = (long)(r->num->lnz + r->num->unz + r->num->nzoff);
    if (n_reduced)
        *n_reduced = r->ns;
    reduced_free(r);
    return rc;
}

/* ---- the SUNLinearSolver --------------------------------------------------------------- */

static SUNLinearSolver_Type ls_type(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_DIRECT;
}

static int ls_initialize(SUNLinearSolver S)
{
    ((struct reduced *)S->content)->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
}

static int ls_setup(SUNLinearSolver S, SUNMatrix A)
{
    struct reduced *r = S->content;
    if (SUNSparseMatrix_IndexPointers(A)[r->n] != r->nnz || assemble(r, SUNSparseMatrix_Data(A)) < 0)
        return (int)(r->last_flag = SUNLS_PACKAGE_FAIL_UNREC);
    /* a singular S: recoverable, CVODE retries with another step */
    return (int)(r->last_flag = factor(r) < 0 ? SUNLS_PACKAGE_FAIL_REC : SUNLS_SUCCESS);
}

static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
    struct reduced *r = S->content;
    const double *bv = N_VGetArrayPointer(b), *a = r->a;
    double *xv = N_VGetArrayPointer(x);
    (void)A, (void)tol;
    for (int i = 0; i < r->n; i++)
        if (r->keep[i] >= 0)
            r->rhs[r->keep[i]] = bv[i];
    for (int e = 0; e < r->n_elim; e++) {
        double bq = bv[r->elim[e]];
        for (int m = r->qstart[e]; m < r->qstart[e + 1] && bq != 0.0; m++)
            r->rhs[r->qrow[m]] -= r->qval[m] * bq;
    }
    if (!klu_l_solve(r->sym, r->num, r->ns, 1, r->rhs, &r->common))
        return (int)(r->last_flag = SUNLS_PACKAGE_FAIL_REC);
    for (int i = 0; i < r->n; i++)
        if (r->keep[i] >= 0)
            xv[i] = r->rhs[r->keep[i]];
    for (int e = 0; e < r->n_elim; e++) {
        int q = r->elim[e];
        double av = r->qrate[e] >= 0 ? a[r->qrate[e]] : 0.0;
        xv[q] = (bv[q] - av * xv[r->rate[e]]) / a[r->qdiag[e]];
    }
    return (int)(r->last_flag = SUNLS_SUCCESS);
}

static sunindextype ls_last_flag(SUNLinearSolver S)
{
    return (sunindextype)((struct reduced *)S->content)->last_flag;
}

static int ls_free(SUNLinearSolver S)
{
    if (!S)
        return SUNLS_SUCCESS;
    if (S->content)
        reduced_free(S->content);
    S->content = NULL;
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
}

SUNLinearSolver linsol_reduced_create(int n, const int *col_ptr, const int *row_idx, int nnz,
                                      const int *rate_of, int ordering, SUNContext ctx)
{
    struct reduced *r = reduced_new(n, col_ptr, row_idx, nnz, rate_of);
    SUNLinearSolver S = r ? SUNLinSolNewEmpty(ctx) : NULL;
    if (!S) {
        if (r) {
            error_run("SUNLinSolNewEmpty failed");
            reduced_free(r);
        }
        return NULL;
    }
    r->common.ordering = ordering;
    S->content = r;
    S->ops->gettype = ls_type;
    S->ops->initialize = ls_initialize;
    S->ops->setup = ls_setup;
    S->ops->solve = ls_solve;
    S->ops->lastflag = ls_last_flag;
    S->ops->free = ls_free;
    return S;
}
