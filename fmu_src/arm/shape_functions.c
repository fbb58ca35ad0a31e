/*
 * shape_functions.c -- f1(x) = sin(x)/x and f2(x) = (1 - cos x)/x^2 as
 * functions of y = x^2, with two derivatives in y.
 *
 * Both are even in x, so as functions of y they are entire: the kinematics
 * never divides by phi and is smooth through the straight arm.
 *
 * Exact mode: the Taylor series below Y_SWITCH, where the closed forms lose
 * digits to cancellation, and the closed forms above it. Y_SWITCH = 1 keeps
 * the series short (12 terms leave < 1e-23) and the closed forms'
 * second derivatives accurate to a few ulps.
 *
 * msf mode: the paper's modal form is the Taylor polynomial of T(xi, q) of
 * total degree <= N in q. Every entry of T is a monomial in (s - L0, a, b)
 * times one of the series below, of y^k which has degree 2k. Truncating T by
 * total degree therefore truncates each series at its own k, depending on the
 * degree of the monomial it multiplies (1 for f1 in R, 2 for f2 in R, ...).
 * That makes the msf polynomial exact and cheap to evaluate, with no
 * multivariate coefficient tables.
 */
#include <math.h>

#include "arm_internal.h"

enum { SERIES_TERMS = 12 }; /* the 13th term is below 1e-23 at y = 1, even in f'' */
static const double Y_SWITCH = 1.0;

/* Degree in u of the monomial that each shape function multiplies. */
static const int monomial_degree[ARM_SF_COUNT] = {
    [ARM_SF_F1_ROT] = 1,     /* f1 * a in R[0][2] */
    [ARM_SF_F2_ROT] = 2,     /* f2 * a^2 in R[0][0] */
    [ARM_SF_F1_POS_L0] = 0,  /* L0 * f1 in p_z */
    [ARM_SF_F1_POS_EXT] = 1, /* sigma * f1 in p_z */
    [ARM_SF_F2_POS_L0] = 1,  /* L0 * f2 * a in p_x */
    [ARM_SF_F2_POS_EXT] = 2, /* sigma * f2 * a in p_x */
};
/* 0 for the f1 family, 1 for the f2 family. */
static const int family[ARM_SF_COUNT] = {0, 1, 0, 0, 1, 1};

/* k-th Taylor coefficient in y: (-1)^k / (2k+1)! for f1, (-1)^k / (2k+2)! for f2. */
static double series_coefficient(int fam, int k)
{
    double c = 1.0;
    int top = 2 * k + 1 + fam;
    for (int i = 2; i <= top; i++) c /= i;
    return (k % 2) ? -c : c;
}

void arm_shape_functions_init(arm_model *model)
{
    int exact = model->p.kinematics == ARM_KINEMATICS_EXACT;
    for (int f = 0; f < ARM_SF_COUNT; f++) {
        int n;
        if (exact) {
            n = SERIES_TERMS; /* the series branch below Y_SWITCH */
        } else {
            /* terms with 2k + degree <= N */
            int room = model->p.msf_order - monomial_degree[f];
            n = room < 0 ? 0 : room / 2 + 1;
        }
        model->n_coef[f] = n;
        for (int k = 0; k <= ARM_MAX_MSF_ORDER; k++) {
            model->coef[f][k] = k < n ? series_coefficient(family[f], k) : 0.0;
        }
    }
}

/* Horner for a polynomial in y with its first two derivatives. */
static void polynomial_eval(const double *c, int n, double y, double out[3])
{
    double v = 0.0, d1 = 0.0, d2 = 0.0;
    for (int k = n - 1; k >= 0; k--) {
        d2 = d2 * y + 2.0 * d1;
        d1 = d1 * y + v;
        v = v * y + c[k];
    }
    out[0] = v;
    out[1] = d1;
    out[2] = d2;
}

static void exact_eval(const arm_model *model, double y, double f1[3], double f2[3])
{
    if (y < Y_SWITCH) {
        /* below y = 1/4 nine terms already leave < 1e-19, in f'' too */
        const int terms = y < 0.25 ? 9 : SERIES_TERMS;
        polynomial_eval(model->coef[ARM_SF_F1_ROT], terms, y, f1);
        polynomial_eval(model->coef[ARM_SF_F2_ROT], terms, y, f2);
        return;
    }
    /* one division: every closed form divides by a power of x */
    const double x = sqrt(y), sx = sin(x), cx = cos(x), xsx = x * sx, xcx = x * cx;
    const double i1 = 1.0 / x, i2 = i1 * i1, i3 = i2 * i1, i4 = i2 * i2, i5 = i4 * i1, i6 = i4 * i2;
    f1[0] = sx * i1;
    f1[1] = 0.5 * (xcx - sx) * i3;
    f1[2] = 0.25 * (3.0 * sx - 3.0 * xcx - y * sx) * i5;
    f2[0] = (1.0 - cx) * i2;
    f2[1] = (0.5 * xsx - 1.0 + cx) * i4;
    f2[2] = 0.25 * (y * cx - 5.0 * xsx + 8.0 - 8.0 * cx) * i6;
}

void arm_shape_functions_eval(const arm_model *model, double y, double f[ARM_SF_COUNT][3])
{
    if (model->p.kinematics == ARM_KINEMATICS_EXACT) {
        exact_eval(model, y, f[ARM_SF_F1_ROT], f[ARM_SF_F2_ROT]);
        return;
    }
    /* the same family and monomial degree give the same truncation: the
       extension parts equal the rotation's series (see monomial_degree) */
    static const int distinct[4] = {ARM_SF_F1_ROT, ARM_SF_F2_ROT, ARM_SF_F1_POS_L0,
                                    ARM_SF_F2_POS_L0};
    for (int i = 0; i < 4; i++) {
        const int k = distinct[i];
        polynomial_eval(model->coef[k], model->n_coef[k], y, f[k]);
    }
    for (int i = 0; i < 3; i++) {
        f[ARM_SF_F1_POS_EXT][i] = f[ARM_SF_F1_ROT][i];
        f[ARM_SF_F2_POS_EXT][i] = f[ARM_SF_F2_ROT][i];
    }
}

/* One Horner step of both series with their derivatives at n points (restrict
   parameters: the compiler may vectorise without checking for overlap). */
static inline void horner_step(int n, const double *restrict y, double a1, double a2,
                               double *restrict v1, double *restrict d1, double *restrict e1,
                               double *restrict v2, double *restrict d2, double *restrict e2)
{
    for (int k = 0; k < n; k++) {
        const double yk = y[k];
        e1[k] = e1[k] * yk + 2.0 * d1[k];
        d1[k] = d1[k] * yk + v1[k];
        v1[k] = v1[k] * yk + a1;
        e2[k] = e2[k] * yk + 2.0 * d2[k];
        d2[k] = d2[k] * yk + v2[k];
        v2[k] = v2[k] * yk + a2;
    }
}

ARM_VECTOR_CLONES
void arm_shape_functions_exact_at(const arm_model *model, int n, const double *restrict y,
                                  double *restrict f, int stride)
{
    /* The series at every point (12 terms, as below Y_SWITCH in exact_eval),
       Horner's steps taken for all points together so that each step is one
       vectorised loop; then the closed form where it applies. */
    double *v1 = f, *d1 = f + stride, *e1 = f + 2 * stride;
    double *v2 = f + 3 * stride, *d2 = f + 4 * stride, *e2 = f + 5 * stride;
    for (int k = 0; k < n; k++) v1[k] = d1[k] = e1[k] = v2[k] = d2[k] = e2[k] = 0.0;
    for (int c = SERIES_TERMS - 1; c >= 0; c--) {
        horner_step(n, y, model->coef[ARM_SF_F1_ROT][c], model->coef[ARM_SF_F2_ROT][c], v1, d1, e1,
                    v2, d2, e2);
    }
    for (int k = 0; k < n; k++) {
        if (y[k] < Y_SWITCH) continue;
        double g1[3], g2[3];
        exact_eval(model, y[k], g1, g2);
        v1[k] = g1[0];
        d1[k] = g1[1];
        e1[k] = g1[2];
        v2[k] = g2[0];
        d2[k] = g2[1];
        e2[k] = g2[2];
    }
}
