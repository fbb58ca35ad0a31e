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
#define JET_H(i, j) ((i) <= (j) ? (i) * 3 - ((i) * ((i) - 1)) / 2 + (j) - (i) \
                                : (j) * 3 - ((j) * ((j) - 1)) / 2 + (i) - (j))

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

/* The independent variable number k with value v (direction: see djet). */
static inline jet jet_var(double v, int k, double direction)
{
    (void)direction;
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

/*
 * A cheaper jet for the equation of motion: the gradient, and the first and
 * second derivatives along one direction (the current velocity udot). The
 * Coriolis terms need the Hessian of the pose only contracted with udot, so
 * this carries 6 numbers instead of 10 and multiplies in 13 flops, not 31.
 */
typedef struct {
    double v;
    double g[3];
    double d1, d2;
} djet;

static inline djet djet_const(double v)
{
    djet r = {v, {0, 0, 0}, 0, 0};
    return r;
}

/* Variable k, moving at rate `direction` (its component of udot). */
static inline djet djet_var(double v, int k, double direction)
{
    djet r = djet_const(v);
    r.g[k] = 1.0;
    r.d1 = direction;
    return r;
}

static inline djet djet_add(djet x, djet y)
{
    djet r = {x.v + y.v, {x.g[0] + y.g[0], x.g[1] + y.g[1], x.g[2] + y.g[2]},
              x.d1 + y.d1, x.d2 + y.d2};
    return r;
}

static inline djet djet_scale(djet x, double c)
{
    djet r = {c * x.v, {c * x.g[0], c * x.g[1], c * x.g[2]}, c * x.d1, c * x.d2};
    return r;
}

static inline djet djet_lin2(djet x, double c, djet y, double d)
{
    return djet_add(djet_scale(x, c), djet_scale(y, d));
}

static inline djet djet_mul(djet x, djet y)
{
    djet r;
    r.v = x.v * y.v;
    for (int i = 0; i < 3; i++) r.g[i] = x.v * y.g[i] + x.g[i] * y.v;
    r.d1 = x.v * y.d1 + x.d1 * y.v;
    r.d2 = x.v * y.d2 + 2.0 * x.d1 * y.d1 + x.d2 * y.v;
    return r;
}

static inline djet djet_compose(djet x, double f, double df, double d2f)
{
    djet r = {f, {df * x.g[0], df * x.g[1], df * x.g[2]}, df * x.d1,
              df * x.d2 + d2f * x.d1 * x.d1};
    return r;
}

#endif /* ARM_JET_H */
