/* Compiled vector kernels for the serial N_Vector CVODE uses.
 *
 * Why: Debian's SUNDIALS 6.4.1 (libsundials-dev) is built without optimisation - its serial vector
 * kernels run at ~20 instructions per element (disassembly of N_VWSqrSumLocal_Serial: every
 * operand goes through the stack). With ~500 states, CVODE's vector work (Nordsieck updates,
 * norms, the Newton update) was about half of the drive's run time. The ops table of an N_Vector
 * is public (sundials_nvector.h: generic code calls through it) and clones copy it, so the state
 * vector handed to CVodeInit gets these kernels and every internal vector CVODE clones from it
 * does too. (The sparse matrix's copy/scale kernels are avoided altogether: jac.c forms
 * I - gamma J itself, CVodeSetLinSysFn.)
 *
 * The kernels do the same floating-point operations in the same order as the SUNDIALS originals
 * (no reassociation: -std=c11, no -ffast-math), so results match those of the library to the
 * last bit except where an original special-cases a coefficient (it then does the same sum
 * with fewer roundings; either way deterministic). */
#include "drive_impl.h"

#include <math.h>
#include <string.h>

#include <nvector/nvector_serial.h>

#define LEN(v) ((int)NV_LENGTH_S(v))
#define DAT(v) (NV_DATA_S(v))

static void f_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    int n = LEN(x);
    const double *xd = DAT(x), *yd = DAT(y);
    double *zd = DAT(z);
    if (b == 1.0) { /* the forms the library uses for b = 1, a = +-1 (VSum, VDiff, VLin1) */
        if (a == 1.0)
            for (int i = 0; i < n; i++) zd[i] = xd[i] + yd[i];
        else if (a == -1.0)
            for (int i = 0; i < n; i++) zd[i] = yd[i] - xd[i];
        else
            for (int i = 0; i < n; i++) zd[i] = a * xd[i] + yd[i];
    } else if (a == 1.0) {
        if (b == -1.0)
            for (int i = 0; i < n; i++) zd[i] = xd[i] - yd[i];
        else
            for (int i = 0; i < n; i++) zd[i] = b * yd[i] + xd[i];
    } else if (a == b) {
        for (int i = 0; i < n; i++) zd[i] = a * (xd[i] + yd[i]);
    } else if (a == -b) {
        for (int i = 0; i < n; i++) zd[i] = a * (xd[i] - yd[i]);
    } else
        for (int i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

static void f_const(sunrealtype c, N_Vector z)
{
    int n = LEN(z);
    double *zd = DAT(z);
    for (int i = 0; i < n; i++) zd[i] = c;
}

static void f_prod(N_Vector x, N_Vector y, N_Vector z)
{
    int n = LEN(x);
    const double *xd = DAT(x), *yd = DAT(y);
    double *zd = DAT(z);
    for (int i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

static void f_div(N_Vector x, N_Vector y, N_Vector z)
{
    int n = LEN(x);
    const double *xd = DAT(x), *yd = DAT(y);
    double *zd = DAT(z);
    for (int i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

static void f_scale(sunrealtype c, N_Vector x, N_Vector z)
{
    int n = LEN(x);
    const double *xd = DAT(x);
    double *zd = DAT(z);
    if (z == x) {
        for (int i = 0; i < n; i++) zd[i] *= c;
    } else if (c == 1.0) {
        for (int i = 0; i < n; i++) zd[i] = xd[i];
    } else if (c == -1.0) {
        for (int i = 0; i < n; i++) zd[i] = -xd[i];
    } else
        for (int i = 0; i < n; i++) zd[i] = c * xd[i];
}

static void f_abs(N_Vector x, N_Vector z)
{
    int n = LEN(x);
    const double *xd = DAT(x);
    double *zd = DAT(z);
    for (int i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}

static void f_inv(N_Vector x, N_Vector z)
{
    int n = LEN(x);
    const double *xd = DAT(x);
    double *zd = DAT(z);
    for (int i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

static void f_addconst(N_Vector x, sunrealtype b, N_Vector z)
{
    int n = LEN(x);
    const double *xd = DAT(x);
    double *zd = DAT(z);
    for (int i = 0; i < n; i++) zd[i] = xd[i] + b;
}

static sunrealtype f_dotprod(N_Vector x, N_Vector y)
{
    int n = LEN(x);
    const double *xd = DAT(x), *yd = DAT(y);
    double s = 0;
    for (int i = 0; i < n; i++) s += xd[i] * yd[i];
    return s;
}

static sunrealtype f_maxnorm(N_Vector x)
{
    int n = LEN(x);
    const double *xd = DAT(x);
    double m = 0;
    for (int i = 0; i < n; i++)
        if (fabs(xd[i]) > m) m = fabs(xd[i]);
    return m;
}

static sunrealtype f_wsqrsum(N_Vector x, N_Vector w)
{
    int n = LEN(x);
    const double *xd = DAT(x), *wd = DAT(w);
    double s = 0;
    for (int i = 0; i < n; i++) {
        double p = xd[i] * wd[i];
        s += p * p;
    }
    return s;
}

static sunrealtype f_wrmsnorm(N_Vector x, N_Vector w) { return sqrt(f_wsqrsum(x, w) / LEN(x)); }

static sunrealtype f_min(N_Vector x)
{
    int n = LEN(x);
    const double *xd = DAT(x);
    double m = xd[0];
    for (int i = 1; i < n; i++)
        if (xd[i] < m) m = xd[i];
    return m;
}

static sunbooleantype f_invtest(N_Vector x, N_Vector z)
{
    int n = LEN(x);
    const double *xd = DAT(x);
    double *zd = DAT(z);
    sunbooleantype ok = SUNTRUE;
    for (int i = 0; i < n; i++) {
        if (xd[i] == 0.0) ok = SUNFALSE;
        else zd[i] = 1.0 / xd[i];
    }
    return ok;
}

static int f_linearcombination(int nv, sunrealtype *c, N_Vector *X, N_Vector z)
{
    int n = LEN(z);
    double *zd = DAT(z);
    if (nv == 1) {
        f_scale(c[0], X[0], z);
        return 0;
    }
    if (nv == 2) {
        f_linearsum(c[0], X[0], c[1], X[1], z);
        return 0;
    }
    /* as the library: z may be X[0] (then accumulate into it) */
    if (X[0] == z && c[0] == 1.0) {
        for (int v = 1; v < nv; v++) {
            const double *xd = DAT(X[v]);
            for (int i = 0; i < n; i++) zd[i] += c[v] * xd[i];
        }
        return 0;
    }
    if (X[0] == z) {
        for (int i = 0; i < n; i++) zd[i] *= c[0];
        for (int v = 1; v < nv; v++) {
            const double *xd = DAT(X[v]);
            for (int i = 0; i < n; i++) zd[i] += c[v] * xd[i];
        }
        return 0;
    }
    const double *x0 = DAT(X[0]);
    for (int i = 0; i < n; i++) zd[i] = c[0] * x0[i];
    for (int v = 1; v < nv; v++) {
        const double *xd = DAT(X[v]);
        for (int i = 0; i < n; i++) zd[i] += c[v] * xd[i];
    }
    return 0;
}

static int f_scaleaddmulti(int nv, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
    int n = LEN(x);
    const double *xd = DAT(x);
    for (int v = 0; v < nv; v++) {
        const double *yd = DAT(Y[v]);
        double *zd = DAT(Z[v]);
        if (Y[v] == Z[v])
            for (int i = 0; i < n; i++) zd[i] += a[v] * xd[i];
        else
            for (int i = 0; i < n; i++) zd[i] = a[v] * xd[i] + yd[i];
    }
    return 0;
}

static int f_dotprodmulti(int nv, N_Vector x, N_Vector *Y, sunrealtype *d)
{
    for (int v = 0; v < nv; v++) d[v] = f_dotprod(x, Y[v]);
    return 0;
}

void drive_nvec_fast(N_Vector v)
{
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = f_linearsum;
    o->nvconst = f_const;
    o->nvprod = f_prod;
    o->nvdiv = f_div;
    o->nvscale = f_scale;
    o->nvabs = f_abs;
    o->nvinv = f_inv;
    o->nvaddconst = f_addconst;
    o->nvdotprod = f_dotprod;
    o->nvmaxnorm = f_maxnorm;
    o->nvwrmsnorm = f_wrmsnorm;
    o->nvmin = f_min;
    o->nvinvtest = f_invtest;
    o->nvlinearcombination = f_linearcombination;
    o->nvscaleaddmulti = f_scaleaddmulti;
    o->nvdotprodmulti = f_dotprodmulti;
    o->nvdotprodlocal = f_dotprod;
    o->nvmaxnormlocal = f_maxnorm;
    o->nvminlocal = f_min;
    o->nvinvtestlocal = f_invtest;
    o->nvwsqrsumlocal = f_wsqrsum;
}
