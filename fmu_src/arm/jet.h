/*
 * jet.h -- second-order forward-mode differentiation in three variables.
 *
 * A jet carries a value with its exact gradient and Hessian with respect to
 * the curve coordinates u = (s - L0, a, b). The kinematics is written once on
 * jets, and the body Jacobian and its derivatives (needed by the Coriolis
 * terms) fall out exactly, with no finite differences and no hand-derived
 * second derivatives to get wrong.
 */
#ifndef ARM_JET_H
#define ARM_JET_H

/* Hessian storage: the upper triangle, h[JET_H(i, j)]. */
#define JET_H(i, j) \
    ((i) <= (j) ? (i)*3 - ((i) * ((i)-1)) / 2 + (j) - (i) : (j)*3 - ((j) * ((j)-1)) / 2 + (i) - (j))

typedef struct {
    double v;
    double g[3];
    double h[6];
} jet;

static inline jet jet_const(double v)
{
    jet r = {v, {0, 0, 0}, {0, 0, 0, 0, 0, 0}};
    return r;
}

/* The independent variable number k with value v. */
static inline jet jet_var(double v, int k)
{
    jet r = jet_const(v);
    r.g[k] = 1.0;
    return r;
}

static inline jet jet_add(jet x, jet y)
{
    jet r;
    r.v = x.v + y.v;
    for (int i = 0; i < 3; i++) r.g[i] = x.g[i] + y.g[i];
    for (int i = 0; i < 6; i++) r.h[i] = x.h[i] + y.h[i];
    return r;
}

static inline jet jet_scale(jet x, double c)
{
    jet r;
    r.v = c * x.v;
    for (int i = 0; i < 3; i++) r.g[i] = c * x.g[i];
    for (int i = 0; i < 6; i++) r.h[i] = c * x.h[i];
    return r;
}

/* x*c + y*d, the common case of a linear combination. */
static inline jet jet_lin2(jet x, double c, jet y, double d)
{
    jet r;
    r.v = c * x.v + d * y.v;
    for (int i = 0; i < 3; i++) r.g[i] = c * x.g[i] + d * y.g[i];
    for (int i = 0; i < 6; i++) r.h[i] = c * x.h[i] + d * y.h[i];
    return r;
}

static inline jet jet_mul(jet x, jet y)
{
    jet r;
    r.v = x.v * y.v;
    for (int i = 0; i < 3; i++) r.g[i] = x.v * y.g[i] + x.g[i] * y.v;
    int n = 0;
    for (int i = 0; i < 3; i++) {
        for (int j = i; j < 3; j++, n++) {
            r.h[n] = x.v * y.h[n] + x.h[n] * y.v + x.g[i] * y.g[j] + x.g[j] * y.g[i];
        }
    }
    return r;
}

/*
 * f(x) for a scalar function with known f, f', f'' at x.v (the chain rule to
 * second order).
 */
static inline jet jet_compose(jet x, double f, double df, double d2f)
{
    jet r;
    r.v = f;
    for (int i = 0; i < 3; i++) r.g[i] = df * x.g[i];
    int n = 0;
    for (int i = 0; i < 3; i++) {
        for (int j = i; j < 3; j++, n++) {
            r.h[n] = df * x.h[n] + d2f * x.g[i] * x.g[j];
        }
    }
    return r;
}

#endif /* ARM_JET_H */
