/* The compiled vector kernels give what SUNDIALS's own serial operations give: the same
 * loops in the same order, so results agree to a few ulps (2e-15 relative asserted; the
 * fused ones combine several single operations, one rounding per term). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>

#include "sim_nvector.h"

enum { N = 37 };

static void fill(N_Vector v, double seed)
{
    double *d = N_VGetArrayPointer(v);
    for (int i = 0; i < N; i++) d[i] = sin(seed * (i + 1)) * (1 + i % 3) - (i % 5 == 0 ? 0.3 : 0);
}

static void same(N_Vector a, N_Vector b)
{
    double *x = N_VGetArrayPointer(a), *y = N_VGetArrayPointer(b);
    for (int i = 0; i < N; i++) assert_true(fabs(x[i] - y[i]) <= 2e-15 * fmax(1, fabs(x[i])));
}

static void close_to(double a, double b)
{
    assert_true(fabs(a - b) <= 2e-15 * fmax(1, fabs(a)));
}

static void test_ops_match_sundials(void **state)
{
    SUNContext sun;
    assert_int_equal(SUNContext_Create(NULL, &sun), 0);
    N_Vector ref = N_VNew_Serial(N, sun), fast = N_VNew_Serial(N, sun);
    mlpv__nvector_fast_ops(fast);
    N_Vector rx = N_VClone(ref), ry = N_VClone(ref), rz = N_VClone(ref), rw = N_VClone(ref);
    N_Vector fx = N_VClone(fast), fy = N_VClone(fast), fz = N_VClone(fast), fw = N_VClone(fast);
    assert_ptr_equal(fx->ops->nvwrmsnorm, fast->ops->nvwrmsnorm); /* clones inherit */
    assert_ptr_not_equal(fx->ops->nvwrmsnorm, rx->ops->nvwrmsnorm);
    fill(rx, 0.7), fill(fx, 0.7), fill(ry, 1.3), fill(fy, 1.3), fill(rw, 2.1), fill(fw, 2.1);
    N_VLinearSum(0.3, rx, -1.7, ry, rz), N_VLinearSum(0.3, fx, -1.7, fy, fz), same(rz, fz);
    N_VProd(rx, ry, rz), N_VProd(fx, fy, fz), same(rz, fz);
    N_VDiv(rx, rw, rz), N_VDiv(fx, fw, fz), same(rz, fz);
    N_VScale(2.5, rx, rz), N_VScale(2.5, fx, fz), same(rz, fz);
    N_VAbs(rx, rz), N_VAbs(fx, fz), same(rz, fz);
    N_VInv(ry, rz), N_VInv(fy, fz), same(rz, fz);
    N_VAddConst(rx, 0.25, rz), N_VAddConst(fx, 0.25, fz), same(rz, fz);
    N_VCompare(0.5, rx, rz), N_VCompare(0.5, fx, fz), same(rz, fz);
    close_to(N_VDotProd(rx, ry), N_VDotProd(fx, fy));
    close_to(N_VMaxNorm(rx), N_VMaxNorm(fx));
    close_to(N_VWrmsNorm(rx, rw), N_VWrmsNorm(fx, fw));
    N_VCompare(0.4, rw, rz), N_VCompare(0.4, fw, fz);
    close_to(N_VWrmsNormMask(rx, rw, rz), N_VWrmsNormMask(fx, fw, fz));
    close_to(N_VMin(rx), N_VMin(fx));
    close_to(N_VWL2Norm(rx, rw), N_VWL2Norm(fx, fw));
    close_to(N_VL1Norm(rx), N_VL1Norm(fx));
    close_to(N_VMinQuotient(rx, ry), N_VMinQuotient(fx, fy));
    assert_int_equal(N_VInvTest(rx, rz), N_VInvTest(fx, fz));
    same(rz, fz);
    /* fused: z = sum c_j x_j (also in place), z_j = a_j x + y_j, dot products */
    double c[3] = {0.5, -2, 3.25}, dr[3], df[3];
    N_Vector RX[3] = {rx, ry, rw}, FX[3] = {fx, fy, fw}, RZ[3], FZ[3];
    for (int j = 0; j < 3; j++) RZ[j] = N_VClone(ref), FZ[j] = N_VClone(fast);
    N_VLinearCombination(3, c, RX, rz), N_VLinearCombination(3, c, FX, fz), same(rz, fz);
    N_VScaleAddMulti(3, c, rx, RX, RZ), N_VScaleAddMulti(3, c, fx, FX, FZ);
    for (int j = 0; j < 3; j++) same(RZ[j], FZ[j]);
    N_VDotProdMulti(3, rx, RX, dr), N_VDotProdMulti(3, fx, FX, df);
    for (int j = 0; j < 3; j++) close_to(dr[j], df[j]);
    N_VLinearSumVectorArray(3, 0.5, RX, -1, RZ, RZ), N_VLinearSumVectorArray(3, 0.5, FX, -1, FZ, FZ);
    for (int j = 0; j < 3; j++) same(RZ[j], FZ[j]);
    N_VWrmsNormVectorArray(3, RX, RZ, dr), N_VWrmsNormVectorArray(3, FX, FZ, df);
    for (int j = 0; j < 3; j++) close_to(dr[j], df[j]);
    /* in place, as CVODE uses it: z = c0 z + c1 x1 + c2 x2 */
    fill(rz, 3.3), fill(fz, 3.3);
    N_Vector RI[3] = {rz, rx, ry}, FI[3] = {fz, fx, fy};
    N_VLinearCombination(3, c, RI, rz), N_VLinearCombination(3, c, FI, fz), same(rz, fz);
    for (int j = 0; j < 3; j++) N_VDestroy(RZ[j]), N_VDestroy(FZ[j]);
    N_VDestroy(rx), N_VDestroy(ry), N_VDestroy(rz), N_VDestroy(rw);
    N_VDestroy(fx), N_VDestroy(fy), N_VDestroy(fz), N_VDestroy(fw);
    N_VDestroy(ref), N_VDestroy(fast);
    SUNContext_Free(&sun);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_ops_match_sundials)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
