/* nvector_kernels.c — the serial vector's operations, compiled with the project's flags
 * (nvector_kernels.h). Every loop runs i = 0 ... n-1 and computes exactly the expression
 * the serial vector documents for its case, so the bits agree with Debian's build. */
#include "nvector_kernels.h"

#include <nvector/nvector_serial.h>

#include <math.h>

#define LEN(v) ((long)NV_LENGTH_S(v))
#define DATA(v) NV_DATA_S(v)

/* ---- the linear sum z = a x + b y and its special cases ------------------------------ */

/* y <- a x + y (a = 1 and a = -1 without the product) */
static void axpy(double a, N_Vector x, N_Vector y)
{
    long n = LEN(x);
    const double *xd = DATA(x);
    double *yd = DATA(y);
    if (a == 1.0)
        for (long i = 0; i < n; i++)
            yd[i] += xd[i];
    else if (a == -1.0)
        for (long i = 0; i < n; i++)
            yd[i] -= xd[i];
    else
        for (long i = 0; i < n; i++)
            yd[i] += a * xd[i];
}

enum lin_kind { LIN_SUM, LIN_DIFF, LIN_AXPY, LIN_AXMY, LIN_SCALE_SUM, LIN_SCALE_DIFF, LIN_FULL };

/* z = one of the special forms, element by element */
static void lin(enum lin_kind k, double a, double b, N_Vector x, N_Vector y, N_Vector z)
{
    long n = LEN(x);
    const double *xd = DATA(x), *yd = DATA(y);
    double *zd = DATA(z);
    switch (k) {
    case LIN_SUM:
        for (long i = 0; i < n; i++)
            zd[i] = xd[i] + yd[i];
        break;
    case LIN_DIFF:
        for (long i = 0; i < n; i++)
            zd[i] = xd[i] - yd[i];
        break;
    case LIN_AXPY:
        for (long i = 0; i < n; i++)
            zd[i] = (a * xd[i]) + yd[i];
        break;
    case LIN_AXMY:
        for (long i = 0; i < n; i++)
            zd[i] = (a * xd[i]) - yd[i];
        break;
    case LIN_SCALE_SUM:
        for (long i = 0; i < n; i++)
            zd[i] = a * (xd[i] + yd[i]);
        break;
    case LIN_SCALE_DIFF:
        for (long i = 0; i < n; i++)
            zd[i] = a * (xd[i] - yd[i]);
        break;
    case LIN_FULL:
        for (long i = 0; i < n; i++)
            zd[i] = (a * xd[i]) + (b * yd[i]);
        break;
    }
}

static void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z)
{
    if (b == 1.0 && z == y) {
        axpy(a, x, y);
    } else if (a == 1.0 && z == x) {
        axpy(b, y, x);
    } else if (a == 1.0 && b == 1.0) {
        lin(LIN_SUM, 0, 0, x, y, z);
    } else if (a == 1.0 && b == -1.0) {
        lin(LIN_DIFF, 0, 0, x, y, z);
    } else if (a == -1.0 && b == 1.0) {
        lin(LIN_DIFF, 0, 0, y, x, z);
    } else if (a == 1.0) {
        lin(LIN_AXPY, b, 0, y, x, z);       /* b y + x */
    } else if (b == 1.0) {
        lin(LIN_AXPY, a, 0, x, y, z);       /* a x + y */
    } else if (a == -1.0) {
        lin(LIN_AXMY, b, 0, y, x, z);       /* b y - x */
    } else if (b == -1.0) {
        lin(LIN_AXMY, a, 0, x, y, z);       /* a x - y */
    } else if (a == b) {
        lin(LIN_SCALE_SUM, a, 0, x, y, z);
    } else if (a == -b) {
        lin(LIN_SCALE_DIFF, a, 0, x, y, z);
    } else {
        lin(LIN_FULL, a, b, x, y, z);
    }
}

/* ---- element-wise operations ------------------------------------------------------- */

static void vconst(double c, N_Vector z)
{
    long n = LEN(z);
    double *zd = DATA(z);
    for (long i = 0; i < n; i++)
        zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z)
{
    long n = LEN(x);
    const double *xd = DATA(x), *yd = DATA(y);
    double *zd = DATA(z);
    for (long i = 0; i < n; i++)
        zd[i] = xd[i] * yd[i];
}

static void vdiv(N_Vector x, N_Vector y, N_Vector z)
{
    long n = LEN(x);
    const double *xd = DATA(x), *yd = DATA(y);
    double *zd = DATA(z);
    for (long i = 0; i < n; i++)
        zd[i] = xd[i] / yd[i];
}

static void scale(double c, N_Vector x, N_Vector z)
{
    long n = LEN(x);
    const double *xd = DATA(x);
    double *zd = DATA(z);
    if (z == x)
        for (long i = 0; i < n; i++)
            zd[i] *= c;
    else if (c == 1.0)
        for (long i = 0; i < n; i++)
            zd[i] = xd[i];
    else if (c == -1.0)
        for (long i = 0; i < n; i++)
            zd[i] = -xd[i];
    else
        for (long i = 0; i < n; i++)
            zd[i] = c * xd[i];
}

static void vabs(N_Vector x, N_Vector z)
{
    long n = LEN(x);
    const double *xd = DATA(x);
    double *zd = DATA(z);
    for (long i = 0; i < n; i++)
        zd[i] = fabs(xd[i]);
}

static void inv(N_Vector x, N_Vector z)
{
    long n = LEN(x);
    const double *xd = DATA(x);
    double *zd = DATA(z);
    for (long i = 0; i < n; i++)
        zd[i] = 1.0 / xd[i];
}

static void add_const(N_Vector x, double b, N_Vector z)
{
    long n = LEN(x);
    const double *xd = DATA(x);
    double *zd = DATA(z);
    for (long i = 0; i < n; i++)
        zd[i] = xd[i] + b;
}

static void compare(double c, N_Vector x, N_Vector z)
{
    long n = LEN(x);
    const double *xd = DATA(x);
    double *zd = DATA(z);
    for (long i = 0; i < n; i++)
        zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static booleantype inv_test(N_Vector x, N_Vector z)
{
    long n = LEN(x);
    const double *xd = DATA(x);
    double *zd = DATA(z);
    booleantype no_zero = SUNTRUE;
    for (long i = 0; i < n; i++) {
        if (xd[i] == 0.0)
            no_zero = SUNFALSE;
        else
            zd[i] = 1.0 / xd[i];
    }
    return no_zero;
}

/* m_i = 1 where x_i breaks constraint c_i (c = +-2: x c > 0, c = +-1: x c >= 0) */
static booleantype constr_mask(N_Vector c, N_Vector x, N_Vector m)
{
    long n = LEN(x);
    const double *cd = DATA(c), *xd = DATA(x);
    double *md = DATA(m);
    int violated = 0;
    for (long i = 0; i < n; i++) {
        md[i] = 0.0;
        if (cd[i] == 0.0)
            continue;
        if ((fabs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) || (fabs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0)) {
            md[i] = 1.0;
            violated = 1;
        }
    }
    return violated ? SUNFALSE : SUNTRUE;
}

/* ---- reductions (summed in index order) -------------------------------------------- */

static double dot(N_Vector x, N_Vector y)
{
    long n = LEN(x);
    const double *xd = DATA(x), *yd = DATA(y);
    double sum = 0.0;
    for (long i = 0; i < n; i++)
        sum += xd[i] * yd[i];
    return sum;
}

static double max_norm(N_Vector x)
{
    long n = LEN(x);
    const double *xd = DATA(x);
    double max = 0.0;
    for (long i = 0; i < n; i++)
        if (fabs(xd[i]) > max)
            max = fabs(xd[i]);
    return max;
}

static double wsqr_sum(N_Vector x, N_Vector w)
{
    long n = LEN(x);
    const double *xd = DATA(x), *wd = DATA(w);
    double sum = 0.0;
    for (long i = 0; i < n; i++) {
        double p = xd[i] * wd[i];
        sum += p * p;
    }
    return sum;
}

static double wsqr_sum_mask(N_Vector x, N_Vector w, N_Vector id)
{
    long n = LEN(x);
    const double *xd = DATA(x), *wd = DATA(w), *idd = DATA(id);
    double sum = 0.0;
    for (long i = 0; i < n; i++)
        if (idd[i] > 0.0) {
            double p = xd[i] * wd[i];
            sum += p * p;
        }
    return sum;
}

/* SUNRsqrt: 0 for a non-positive argument */
static double root(double s) { return s <= 0.0 ? 0.0 : sqrt(s); }

static double wrms_norm(N_Vector x, N_Vector w) { return root(wsqr_sum(x, w) / (double)LEN(x)); }

static double wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id)
{
    return root(wsqr_sum_mask(x, w, id) / (double)LEN(x));
}

static double wl2_norm(N_Vector x, N_Vector w) { return root(wsqr_sum(x, w)); }

static double vmin(N_Vector x)
{
    long n = LEN(x);
    const double *xd = DATA(x);
    double min = xd[0];
    for (long i = 1; i < n; i++)
        if (xd[i] < min)
            min = xd[i];
    return min;
}

static double l1_norm(N_Vector x)
{
    long n = LEN(x);
    const double *xd = DATA(x);
    double sum = 0.0;
    for (long i = 0; i < n; i++)
        sum += fabs(xd[i]);
    return sum;
}

/* min over denom_i != 0 of num_i / denom_i (BIG_REAL when there is none) */
static double min_quotient(N_Vector num, N_Vector denom)
{
    long n = LEN(num);
    const double *nd = DATA(num), *dd = DATA(denom);
    double min = BIG_REAL;
    int first = 1;
    for (long i = 0; i < n; i++) {
        if (dd[i] == 0.0)
            continue;
        double q = nd[i] / dd[i];
        min = first ? q : (min < q ? min : q);
        first = 0;
    }
    return min;
}

void nvector_kernels_attach(N_Vector v)
{
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = linear_sum;
    o->nvconst = vconst;
    o->nvprod = prod;
    o->nvdiv = vdiv;
    o->nvscale = scale;
    o->nvabs = vabs;
    o->nvinv = inv;
    o->nvaddconst = add_const;
    o->nvdotprod = dot;
    o->nvmaxnorm = max_norm;
    o->nvwrmsnorm = wrms_norm;
    o->nvwrmsnormmask = wrms_norm_mask;
    o->nvmin = vmin;
    o->nvwl2norm = wl2_norm;
    o->nvl1norm = l1_norm;
    o->nvcompare = compare;
    o->nvinvtest = inv_test;
    o->nvconstrmask = constr_mask;
    o->nvminquotient = min_quotient;
    o->nvdotprodlocal = dot;
    o->nvmaxnormlocal = max_norm;
    o->nvminlocal = vmin;
    o->nvl1normlocal = l1_norm;
    o->nvinvtestlocal = inv_test;
    o->nvconstrmasklocal = constr_mask;
    o->nvminquotientlocal = min_quotient;
    o->nvwsqrsumlocal = wsqr_sum;
    o->nvwsqrsummasklocal = wsqr_sum_mask;
}
