/*
 * fluid.c -- drag and lift on the slices and drag on the top plate
 * (MODEL.md section 5, eq. 17-21), in the body frame of each slice.
 *
 * Drag plus lift with the cross-flow coefficients C_D = C_f + C_n sin^3,
 * C_L = C_n sin^2 cos add up to the normal-drag law
 *   dF = -rho/2 dA (C_n vn (vx, vy, 0) + C_f U v),
 * which is used here: it has no 0/0 at U = 0 or vn = 0, where it is
 * continuous and vanishes, exactly as the limit of eq. (17-18).
 */
#include <math.h>

#include "arm_internal.h"

static const double PI = 3.14159265358979323846;

static void body_velocity(const double *J, const double udot[3], double v[3])
{
    for (int i = 0; i < 3; i++) v[i] = J[3 * i] * udot[0] + J[3 * i + 1] * udot[1] + J[3 * i + 2] * udot[2];
}

void arm_fluid_slice_accumulate(const arm_params *p, double s, const double *J,
                                const double udot[3], double weight, double tau_u[3])
{
    double v[3];
    body_velocity(J, udot, v);
    const double U = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double vn = sqrt(v[0] * v[0] + v[1] * v[1]);
    const double area = PI * p->r * s;  /* dA per unit xi */
    const double c = -0.5 * p->rho_w * area * weight;
    const double f[3] = {
        c * (p->C_n * vn * v[0] + p->C_f * U * v[0]),
        c * (p->C_n * vn * v[1] + p->C_f * U * v[1]),
        c * (p->C_f * U * v[2]),
    };
    for (int k = 0; k < 3; k++) tau_u[k] += J[k] * f[0] + J[3 + k] * f[1] + J[6 + k] * f[2];
}

void arm_fluid_top_accumulate(const arm_params *p, const double *J,
                              const double udot[3], double tau_u[3])
{
    double v[3];
    body_velocity(J, udot, v);
    /* a disc in axial flow: drag along its normal only */
    const double Fz = -0.5 * p->rho_w * PI * p->r * p->r * p->C_top * fabs(v[2]) * v[2];
    for (int k = 0; k < 3; k++) tau_u[k] += J[6 + k] * Fz;
}
