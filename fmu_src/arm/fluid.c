/*
 * fluid.c -- drag and lift on the slices and drag on the top plate
 * (docs/model.md section 5, eq. 17-21), in the body frame of each slice.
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
    for (int i = 0; i < 3; i++)
        v[i] = J[3 * i] * udot[0] + J[3 * i + 1] * udot[1] + J[3 * i + 2] * udot[2];
}

double arm_fluid_slice_coefficient(const arm_params *p, double s)
{
    return -0.5 * p->rho_w * PI * p->r * s; /* dA = pi r s dxi */
}

void arm_fluid_slice_accumulate(const arm_params *p, double s, const double *J,
                                const double udot[3], double weight, double tau_u[3])
{
    double v[3], f[3];
    body_velocity(J, udot, v);
    arm_fluid_slice_force(p, weight * arm_fluid_slice_coefficient(p, s), v, f);
    for (int k = 0; k < 3; k++) tau_u[k] += J[k] * f[0] + J[3 + k] * f[1] + J[6 + k] * f[2];
}

ARM_VECTOR_CLONES
void arm_fluid_planar_accumulate(const arm_params *p, double s, const arm_planar_out *out, int n,
                                 const double udot[3], const double w[], double tau_u[3])
{
    /* In the plane sigma and a move the slice in x-z, b along y: of J's linear
       rows only J00, J01, J12, J20, J21 are nonzero (and the kernels write only
       those; scripts/gen_planar_slice.py checks the pattern). */
    const double c = arm_fluid_slice_coefficient(p, s);
    const double(*J)[3][ARM_PLANAR_MAX] = out->J;
    double t[3][ARM_PLANAR_MAX];
    for (int j = 0; j < n; j++) {
        const double v[3] = {J[0][0][j] * udot[0] + J[0][1][j] * udot[1], J[1][2][j] * udot[2],
                             J[2][0][j] * udot[0] + J[2][1][j] * udot[1]};
        double f[3];
        arm_fluid_slice_force(p, w[j] * c, v, f);
        t[0][j] = J[0][0][j] * f[0] + J[2][0][j] * f[2];
        t[1][j] = J[0][1][j] * f[0] + J[2][1][j] * f[2];
        t[2][j] = J[1][2][j] * f[1];
    }
    for (int k = 0; k < 3; k++) {
        for (int j = 0; j < n; j++) tau_u[k] += t[k][j];
    }
}

void arm_fluid_top_accumulate(const arm_params *p, const double *J, const double udot[3],
                              double tau_u[3])
{
    double v[3];
    body_velocity(J, udot, v);
    const double Fz = arm_fluid_top_force(p, v[2]);
    for (int k = 0; k < 3; k++) tau_u[k] += J[6 + k] * Fz;
}

double arm_fluid_top_force(const arm_params *p, double v_z)
{
    /* a disc in axial flow: drag along its normal only */
    return -0.5 * p->rho_w * PI * p->r * p->r * p->C_top * fabs(v_z) * v_z;
}
