/* Compiled serial vector kernels for CVODE (see sim_nvector.h). Same semantics as
 * nvector_serial.c; outputs may alias inputs, as SUNDIALS allows. */
#include "sim_nvector.h"

#include <math.h>

#define LEN(v) ((int)NV_LENGTH_S(v))
#define DAT(v) NV_DATA_S(v)

static void linearsum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
{
    const realtype *xd = DAT(x), *yd = DAT(y);
    realtype *zd = DAT(z);
    for (int i = 0, n = LEN(x); i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

static void cnst(realtype c, N_Vector z)
{
    realtype *zd = DAT(z);
    for (int i = 0, n = LEN(z); i < n; i++) zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z)
{
    const realtype *xd = DAT(x), *yd = DAT(y);
    realtype *zd = DAT(z);
    for (int i = 0, n = LEN(x); i < n; i++) zd[i] = xd[i] * yd[i];
}

static void divide(N_Vector x, N_Vector y, N_Vector z)
{
    const realtype *xd = DAT(x), *yd = DAT(y);
    realtype *zd = DAT(z);
    for (int i = 0, n = LEN(x); i < n; i++) zd[i] = xd[i] / yd[i];
}

static void scale(realtype c, N_Vector x, N_Vector z)
{
    const realtype *xd = DAT(x);
    realtype *zd = DAT(z);
    for (int i = 0, n = LEN(x); i < n; i++) zd[i] = c * xd[i];
}

static void vabs(N_Vector x, N_Vector z)
{
    const realtype *xd = DAT(x);
    realtype *zd = DAT(z);
    for (int i = 0, n = LEN(x); i < n; i++) zd[i] = fabs(xd[i]);
}

static void inv(N_Vector x, N_Vector z)
{
    const realtype *xd = DAT(x);
    realtype *zd = DAT(z);
    for (int i = 0, n = LEN(x); i < n; i++) zd[i] = 1.0 / xd[i];
}

static void addconst(N_Vector x, realtype b, N_Vector z)
{
    const realtype *xd = DAT(x);
    realtype *zd = DAT(z);
    for (int i = 0, n = LEN(x); i < n; i++) zd[i] = xd[i] + b;
}

static realtype dotprod(N_Vector x, N_Vector y)
{
    const realtype *xd = DAT(x), *yd = DAT(y);
    realtype s = 0;
    for (int i = 0, n = LEN(x); i < n; i++) s += xd[i] * yd[i];
    return s;
}

static realtype maxnorm(N_Vector x)
{
    const realtype *xd = DAT(x);
    realtype m = 0;
    for (int i = 0, n = LEN(x); i < n; i++)
        if (fabs(xd[i]) > m) m = fabs(xd[i]);
    return m;
}

static realtype wsqrsum(N_Vector x, N_Vector w)
{
    const realtype *xd = DAT(x), *wd = DAT(w);
    realtype s = 0;
    for (int i = 0, n = LEN(x); i < n; i++) {
        realtype p = xd[i] * wd[i];
        s += p * p;
    }
    return s;
}

static realtype wsqrsummask(N_Vector x, N_Vector w, N_Vector id)
{
    const realtype *xd = DAT(x), *wd = DAT(w), *md = DAT(id);
    realtype s = 0;
    for (int i = 0, n = LEN(x); i < n; i++)
        if (md[i] > 0) {
            realtype p = xd[i] * wd[i];
            s += p * p;
        }
    return s;
}

static realtype wrmsnorm(N_Vector x, N_Vector w)
{
    return sqrt(wsqrsum(x, w) / LEN(x));
}

static realtype wrmsnormmask(N_Vector x, N_Vector w, N_Vector id)
{
    return sqrt(wsqrsummask(x, w, id) / LEN(x));
}

static realtype vmin(N_Vector x)
{
    const realtype *xd = DAT(x);
    realtype m = xd[0];
    for (int i = 1, n = LEN(x); i < n; i++)
        if (xd[i] < m) m = xd[i];
    return m;
}

static realtype wl2norm(N_Vector x, N_Vector w)
{
    return sqrt(wsqrsum(x, w));
}

static realtype l1norm(N_Vector x)
{
    const realtype *xd = DAT(x);
    realtype s = 0;
    for (int i = 0, n = LEN(x); i < n; i++) s += fabs(xd[i]);
    return s;
}

static void compare(realtype c, N_Vector x, N_Vector z)
{
    const realtype *xd = DAT(x);
    realtype *zd = DAT(z);
    for (int i = 0, n = LEN(x); i < n; i++) zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static booleantype invtest(N_Vector x, N_Vector z)
{
    const realtype *xd = DAT(x);
    realtype *zd = DAT(z);
    booleantype ok = SUNTRUE;
    for (int i = 0, n = LEN(x); i < n; i++) {
        if (xd[i] == 0) ok = SUNFALSE;
        else zd[i] = 1.0 / xd[i];
    }
    return ok;
}

static realtype minquotient(N_Vector num, N_Vector denom)
{
    const realtype *nd = DAT(num), *dd = DAT(denom);
    realtype m = BIG_REAL;
    for (int i = 0, n = LEN(num); i < n; i++)
        if (dd[i] != 0 && nd[i] / dd[i] < m) m = nd[i] / dd[i];
    return m;
}

/* z = sum_j c_j x_j; z may be x_0 */
static int lincomb(int nv, realtype *c, N_Vector *X, N_Vector z)
{
    int n = LEN(z);
    realtype *zd = DAT(z);
    const realtype *x0 = DAT(X[0]);
    if (zd == x0) {
        for (int i = 0; i < n; i++) zd[i] *= c[0];
    } else {
        for (int i = 0; i < n; i++) zd[i] = c[0] * x0[i];
    }
    for (int j = 1; j < nv; j++) {
        const realtype *xj = DAT(X[j]);
        realtype cj = c[j];
        for (int i = 0; i < n; i++) zd[i] += cj * xj[i];
    }
    return 0;
}

/* z_j = a_j x + y_j */
static int scaleaddmulti(int nv, realtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
    int n = LEN(x);
    const realtype *xd = DAT(x);
    for (int j = 0; j < nv; j++) {
        const realtype *yd = DAT(Y[j]);
        realtype *zd = DAT(Z[j]), aj = a[j];
        for (int i = 0; i < n; i++) zd[i] = aj * xd[i] + yd[i];
    }
    return 0;
}

static int dotprodmulti(int nv, N_Vector x, N_Vector *Y, realtype *d)
{
    for (int j = 0; j < nv; j++) d[j] = dotprod(x, Y[j]);
    return 0;
}

static int linearsumarray(int nv, realtype a, N_Vector *X, realtype b, N_Vector *Y, N_Vector *Z)
{
    for (int j = 0; j < nv; j++) linearsum(a, X[j], b, Y[j], Z[j]);
    return 0;
}

static int scalearray(int nv, realtype *c, N_Vector *X, N_Vector *Z)
{
    for (int j = 0; j < nv; j++) scale(c[j], X[j], Z[j]);
    return 0;
}

static int constarray(int nv, realtype c, N_Vector *Z)
{
    for (int j = 0; j < nv; j++) cnst(c, Z[j]);
    return 0;
}

static int wrmsarray(int nv, N_Vector *X, N_Vector *W, realtype *nrm)
{
    for (int j = 0; j < nv; j++) nrm[j] = wrmsnorm(X[j], W[j]);
    return 0;
}

static int wrmsmaskarray(int nv, N_Vector *X, N_Vector *W, N_Vector id, realtype *nrm)
{
    for (int j = 0; j < nv; j++) nrm[j] = wrmsnormmask(X[j], W[j], id);
    return 0;
}

/* Z[j][i] = a[j] X[i] + Y[j][i] */
static int scaleaddmultiarray(int nvec, int nsum, realtype *a, N_Vector *X, N_Vector **Y,
                              N_Vector **Z)
{
    for (int i = 0; i < nvec; i++)
        for (int j = 0; j < nsum; j++) linearsum(a[j], X[i], 1.0, Y[j][i], Z[j][i]);
    return 0;
}

/* Z[i] = sum_j c[j] X[j][i] */
static int lincombarray(int nvec, int nsum, realtype *c, N_Vector **X, N_Vector *Z)
{
    N_Vector col[64];
    if (nsum > 64) return -1;
    for (int i = 0; i < nvec; i++) {
        for (int j = 0; j < nsum; j++) col[j] = X[j][i];
        lincomb(nsum, c, col, Z[i]);
    }
    return 0;
}

void mlpv__nvector_fast_ops(N_Vector v)
{
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = linearsum, o->nvconst = cnst, o->nvprod = prod, o->nvdiv = divide;
    o->nvscale = scale, o->nvabs = vabs, o->nvinv = inv, o->nvaddconst = addconst;
    o->nvdotprod = dotprod, o->nvmaxnorm = maxnorm, o->nvwrmsnorm = wrmsnorm;
    o->nvwrmsnormmask = wrmsnormmask, o->nvmin = vmin, o->nvwl2norm = wl2norm;
    o->nvl1norm = l1norm, o->nvcompare = compare, o->nvinvtest = invtest;
    o->nvminquotient = minquotient;
    o->nvlinearcombination = lincomb, o->nvscaleaddmulti = scaleaddmulti;
    o->nvdotprodmulti = dotprodmulti;
    o->nvlinearsumvectorarray = linearsumarray, o->nvscalevectorarray = scalearray;
    o->nvconstvectorarray = constarray, o->nvwrmsnormvectorarray = wrmsarray;
    o->nvwrmsnormmaskvectorarray = wrmsmaskarray;
    o->nvscaleaddmultivectorarray = scaleaddmultiarray;
    o->nvlinearcombinationvectorarray = lincombarray;
    o->nvdotprodlocal = dotprod, o->nvmaxnormlocal = maxnorm, o->nvminlocal = vmin;
    o->nvl1normlocal = l1norm, o->nvinvtestlocal = invtest, o->nvminquotientlocal = minquotient;
    o->nvwsqrsumlocal = wsqrsum, o->nvwsqrsummasklocal = wsqrsummask;
}
