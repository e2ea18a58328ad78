/* test_nvector.c — the project's vector kernels (nvector_kernels.h) give the bits of
 * Debian's serial vector: every operation, every special case of the linear sum and the
 * scale (coefficients 1, -1, equal, opposite, other; the result in place of x, of y, or
 * apart), on vectors with values of every sign and magnitude, NaN-free. */
#include "nvector_kernels.h"
#include "tap.h"

#include <nvector/nvector_serial.h>

#include <string.h>

#define N 37

static SUNContext ctx;

static N_Vector filled(unsigned seed, int ours)
{
    N_Vector v = N_VNew_Serial(N, ctx);
    double *d = N_VGetArrayPointer(v);
    unsigned s = seed * 2654435761u + 12345u;
    for (int i = 0; i < N; i++) {
        s = s * 1103515245u + 12345u;
        double u = (double)(s >> 8) / 16777216.0 - 0.5;    /* -0.5 ... 0.5 */
        d[i] = u * pow(10.0, (double)((int)(s % 13u) - 6));
        if (i % 11 == 5)
            d[i] = 0.0;
    }
    if (ours)
        nvector_kernels_attach(v);
    return v;
}

static int same(N_Vector a, N_Vector b)
{
    return !memcmp(N_VGetArrayPointer(a), N_VGetArrayPointer(b), sizeof(double) * N);
}

static int same_real(double a, double b) { return !memcmp(&a, &b, sizeof a); }

/* z = a x + b y with z apart (0), in x (1) or in y (2), both ways */
static int linear_sum_case(double a, double b, int alias)
{
    N_Vector x[2], y[2], z[2];
    for (int k = 0; k < 2; k++) {
        x[k] = filled(1, k);
        y[k] = filled(2, k);
        z[k] = alias == 1 ? x[k] : alias == 2 ? y[k] : filled(3, k);
    }
    N_VLinearSum_Serial(a, x[0], b, y[0], z[0]);
    N_VLinearSum(a, x[1], b, y[1], z[1]);
    int ok = same(z[0], z[1]);
    for (int k = 0; k < 2; k++) {
        if (alias == 0)
            N_VDestroy(z[k]);
        N_VDestroy(x[k]);
        N_VDestroy(y[k]);
    }
    return ok;
}

static void test_linear_sum(void)
{
    static const double coef[][2] = {{1, 1}, {1, -1}, {-1, 1}, {1, 0.3}, {0.3, 1}, {-1, 0.3},
                                     {0.3, -1}, {0.7, 0.7}, {0.7, -0.7}, {0.3, 2.5}, {-1, -1},
                                     {0, 0.4}, {0.4, 0}};
    int bad = 0, cases = 0;
    for (size_t c = 0; c < sizeof coef / sizeof coef[0]; c++)
        for (int alias = 0; alias < 3; alias++, cases++)
            bad += !linear_sum_case(coef[c][0], coef[c][1], alias);
    ok(bad == 0, "linear sum: %d cases (13 coefficient pairs x result apart / in x / in y) "
       "bit-identical to the serial vector (%d differ)", cases, bad);
}

static void test_elementwise(void)
{
    static const double scales[] = {1, -1, 0.37, 0};
    int bad = 0;
    for (size_t c = 0; c < sizeof scales / sizeof scales[0]; c++)
        for (int in_place = 0; in_place < 2; in_place++) {
            N_Vector x0 = filled(4, 0), x1 = filled(4, 1);
            N_Vector z0 = in_place ? x0 : filled(5, 0), z1 = in_place ? x1 : filled(5, 1);
            N_VScale_Serial(scales[c], x0, z0);
            N_VScale(scales[c], x1, z1);
            bad += !same(z0, z1);
            if (!in_place) {
                N_VDestroy(z0);
                N_VDestroy(z1);
            }
            N_VDestroy(x0);
            N_VDestroy(x1);
        }
    ok(bad == 0, "scale: 1, -1, other, 0, in place and apart, bit-identical (%d differ)", bad);
    N_Vector x[2], y[2], z[2];
    for (int k = 0; k < 2; k++) {
        x[k] = filled(6, k);
        y[k] = filled(7, k);
        z[k] = filled(8, k);
    }
    double *y0 = N_VGetArrayPointer(y[0]), *y1 = N_VGetArrayPointer(y[1]);
    for (int i = 0; i < N; i++)     /* no division by zero */
        if (y0[i] == 0.0)
            y0[i] = y1[i] = 0.25;
    int n_bad = 0;
    N_VConst_Serial(0.125, z[0]), N_VConst(0.125, z[1]), n_bad += !same(z[0], z[1]);
    N_VProd_Serial(x[0], y[0], z[0]), N_VProd(x[1], y[1], z[1]), n_bad += !same(z[0], z[1]);
    N_VDiv_Serial(x[0], y[0], z[0]), N_VDiv(x[1], y[1], z[1]), n_bad += !same(z[0], z[1]);
    N_VAbs_Serial(x[0], z[0]), N_VAbs(x[1], z[1]), n_bad += !same(z[0], z[1]);
    N_VInv_Serial(y[0], z[0]), N_VInv(y[1], z[1]), n_bad += !same(z[0], z[1]);
    N_VAddConst_Serial(x[0], -0.3, z[0]), N_VAddConst(x[1], -0.3, z[1]), n_bad += !same(z[0], z[1]);
    N_VCompare_Serial(1e-3, x[0], z[0]), N_VCompare(1e-3, x[1], z[1]), n_bad += !same(z[0], z[1]);
    int t0 = N_VInvTest_Serial(x[0], z[0]), t1 = N_VInvTest(x[1], z[1]);
    n_bad += t0 != t1 || !same(z[0], z[1]);
    N_Vector c[2];
    for (int k = 0; k < 2; k++) {
        c[k] = filled(9, k);
        double *cd = N_VGetArrayPointer(c[k]);
        for (int i = 0; i < N; i++)
            cd[i] = (double)(i % 5) - 2.0;      /* -2, -1, 0, 1, 2 */
    }
    t0 = N_VConstrMask_Serial(c[0], x[0], z[0]);
    t1 = N_VConstrMask(c[1], x[1], z[1]);
    n_bad += t0 != t1 || !same(z[0], z[1]);
    ok(n_bad == 0, "const, prod, div, abs, inv, addconst, compare, invtest, constrmask: "
       "bit-identical (%d differ)", n_bad);
    int r_bad = 0;
    r_bad += !same_real(N_VDotProd_Serial(x[0], y[0]), N_VDotProd(x[1], y[1]));
    r_bad += !same_real(N_VMaxNorm_Serial(x[0]), N_VMaxNorm(x[1]));
    r_bad += !same_real(N_VWrmsNorm_Serial(x[0], y[0]), N_VWrmsNorm(x[1], y[1]));
    r_bad += !same_real(N_VWrmsNormMask_Serial(x[0], y[0], c[0]), N_VWrmsNormMask(x[1], y[1], c[1]));
    r_bad += !same_real(N_VMin_Serial(x[0]), N_VMin(x[1]));
    r_bad += !same_real(N_VWL2Norm_Serial(x[0], y[0]), N_VWL2Norm(x[1], y[1]));
    r_bad += !same_real(N_VL1Norm_Serial(x[0]), N_VL1Norm(x[1]));
    r_bad += !same_real(N_VMinQuotient_Serial(x[0], c[0]), N_VMinQuotient(x[1], c[1]));
    r_bad += !same_real(N_VWSqrSumLocal_Serial(x[0], y[0]), N_VWSqrSumLocal(x[1], y[1]));
    ok(r_bad == 0, "dot, max norm, WRMS norm (and masked), min, WL2, L1, min quotient, "
       "weighted square sum: bit-identical (%d differ)", r_bad);
    N_Vector clone = N_VClone(x[1]);
    ok(clone && clone->ops->nvlinearsum == x[1]->ops->nvlinearsum &&
       clone->ops->nvlinearsum != x[0]->ops->nvlinearsum, "a clone keeps the project's kernels");
    N_VDestroy(clone);
    for (int k = 0; k < 2; k++) {
        N_VDestroy(x[k]);
        N_VDestroy(y[k]);
        N_VDestroy(z[k]);
        N_VDestroy(c[k]);
    }
}

int main(void)
{
    if (SUNContext_Create(NULL, &ctx) != 0) {
        ok(0, "SUNContext_Create");
        return tap_done();
    }
    test_linear_sum();
    test_elementwise();
    SUNContext_Free(&ctx);
    return tap_done();
}
