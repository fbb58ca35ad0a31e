/*
 * kinematics.c -- curve parameters, slice poses and body Jacobians
 * (MODEL.md sections 1-3).
 *
 * The pose is written once, on jets in u = (sigma, a, b), in the closed form
 * of Rodrigues' formula for w = xi (-b, a, 0):
 *
 *   R = [ 1 - F2 a^2    -F2 a b       F1 a       ]      F1 = xi f1(y)
 *       [ -F2 a b        1 - F2 b^2   F1 b       ]      F2 = xi^2 f2(y)
 *       [ -F1 a         -F1 b         1 - F2 phi^2 ]    y = xi^2 (a^2 + b^2)
 *
 *   p = xi (xi a g2, xi b g2, g1),   g_i = L0 f_i(y) + sigma f_i(y)
 *
 * (in msf mode each f is its own truncated series; see shape_functions.c).
 * Nothing divides by phi, so the straight arm is an ordinary point.
 */
#include <math.h>

#include "arm_internal.h"

void arm_u_of_q(const arm_model *model, const double q[ARM_NQ], double u[3])
{
    for (int i = 0; i < 3; i++) {
        u[i] = model->A[i][0] * q[0] + model->A[i][1] * q[1] + model->A[i][2] * q[2];
    }
}

arm_shape arm_shape_of(const arm_model *model, const double q[ARM_NQ])
{
    double u[3];
    arm_u_of_q(model, q, u);
    arm_shape shape;
    shape.s = model->p.L0 + u[0];
    shape.phi = sqrt(u[1] * u[1] + u[2] * u[2]);
    shape.theta = shape.phi > 0.0 ? atan2(u[2], u[1]) : 0.0;
    return shape;
}

/* The pose formula, once for each jet type (see pose_formula.h). */
#define POSE_JET jet
#define POSE_OP(name) jet_##name
#define POSE_RESULT arm_pose_jet
#define POSE_FUNCTION pose_with_hessian
#include "pose_formula.h"

#define POSE_JET djet
#define POSE_OP(name) djet_##name
#define POSE_RESULT arm_pose_djet
#define POSE_FUNCTION pose_along_velocity
#include "pose_formula.h"

void arm_pose_jet_at(const arm_model *model, const double u[3], double xi, arm_pose_jet *pose)
{
    const double no_direction[3] = {0, 0, 0};
    pose_with_hessian(model, u, no_direction, xi, pose);
}

void arm_pose_djet_at(const arm_model *model, const double u[3], const double udot[3],
                      double xi, arm_pose_djet *pose)
{
    pose_along_velocity(model, u, udot, xi, pose);
}

void arm_pose(const arm_model *model, const double q[ARM_NQ], double xi, double R[9], double p[3])
{
    double u[3];
    arm_u_of_q(model, q, u);
    arm_pose_jet pose;
    arm_pose_jet_at(model, u, xi, &pose);
    for (int i = 0; i < 9; i++) R[i] = pose.R[i].v;
    for (int i = 0; i < 3; i++) p[i] = pose.p[i].v;
}

/*
 * vee(X^T Y) for row-major 3x3 X, Y: the skew part of X^T Y as a vector.
 * For X = R and Y = dR/du_k this is the body angular velocity per unit
 * du_k; in msf mode R is not orthogonal and vee keeps the skew part, as the
 * paper uses eq. (6).
 */
static void vee_of_transpose_product(const double X[9], const double Y[9], double out[3])
{
    double x21 = 0, x12 = 0, x02 = 0, x20 = 0, x10 = 0, x01 = 0;
    for (int m = 0; m < 3; m++) {
        const double *xr = X + 3 * m, *yr = Y + 3 * m;
        x21 += xr[2] * yr[1];
        x12 += xr[1] * yr[2];
        x02 += xr[0] * yr[2];
        x20 += xr[2] * yr[0];
        x10 += xr[1] * yr[0];
        x01 += xr[0] * yr[1];
    }
    out[0] = 0.5 * (x21 - x12);
    out[1] = 0.5 * (x02 - x20);
    out[2] = 0.5 * (x10 - x01);
}

void arm_body_jacobian_of(const arm_pose_jet *pose, arm_jacobian_jet *bj)
{
    double R[9], dR[3][9], ddR[6][9], dp[3][3], ddp[6][3];
    for (int e = 0; e < 9; e++) {
        R[e] = pose->R[e].v;
        for (int k = 0; k < 3; k++) dR[k][e] = pose->R[e].g[k];
        for (int h = 0; h < 6; h++) ddR[h][e] = pose->R[e].h[h];
    }
    for (int e = 0; e < 3; e++) {
        for (int k = 0; k < 3; k++) dp[k][e] = pose->p[e].g[k];
        for (int h = 0; h < 6; h++) ddp[h][e] = pose->p[e].h[h];
    }

    for (int k = 0; k < 3; k++) {
        /* v_k = R^T dp/du_k */
        for (int i = 0; i < 3; i++) {
            bj->J[i][k] = R[i] * dp[k][0] + R[3 + i] * dp[k][1] + R[6 + i] * dp[k][2];
        }
        double w[3];
        vee_of_transpose_product(R, dR[k], w);
        for (int i = 0; i < 3; i++) bj->J[3 + i][k] = w[i];
    }

    for (int j = 0; j < 3; j++) {
        for (int k = 0; k < 3; k++) {
            const int h = JET_H(j, k);
            /* d/du_j (R^T dp_k) = dR_j^T dp_k + R^T ddp_jk */
            for (int i = 0; i < 3; i++) {
                double acc = 0.0;
                for (int m = 0; m < 3; m++) {
                    acc += dR[j][3 * m + i] * dp[k][m] + R[3 * m + i] * ddp[h][m];
                }
                bj->dJ[j][i][k] = acc;
            }
            /* d/du_j vee(R^T dR_k) = vee(dR_j^T dR_k) + vee(R^T ddR_jk) */
            double w1[3], w2[3];
            vee_of_transpose_product(dR[j], dR[k], w1);
            vee_of_transpose_product(R, ddR[h], w2);
            for (int i = 0; i < 3; i++) bj->dJ[j][3 + i][k] = w1[i] + w2[i];
        }
    }
}

void arm_body_jacobian(const arm_model *model, const double q[ARM_NQ], double xi,
                       double J[6 * ARM_NQ])
{
    double u[3];
    arm_u_of_q(model, q, u);
    arm_pose_jet pose;
    arm_pose_jet_at(model, u, xi, &pose);
    arm_jacobian_jet bj;
    arm_body_jacobian_of(&pose, &bj);
    /* J_q = J_u A */
    for (int row = 0; row < 6; row++) {
        for (int k = 0; k < 3; k++) {
            J[3 * row + k] = bj.J[row][0] * model->A[0][k] + bj.J[row][1] * model->A[1][k]
                           + bj.J[row][2] * model->A[2][k];
        }
    }
}
