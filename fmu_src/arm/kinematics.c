/*
 * kinematics.c -- curve parameters, slice poses and body Jacobians
 * (docs/model.md sections 1-3).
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

static jet jet_one_minus(jet x)
{
    return jet_lin2(jet_const(1.0), 1.0, x, -1.0);
}

void arm_pose_jet_at(const arm_model *model, const double u[3], double xi, arm_pose_jet *pose)
{
    const jet sigma = jet_var(u[0], 0);
    const jet a = jet_var(u[1], 1);
    const jet b = jet_var(u[2], 2);
    const double xi2 = xi * xi;

    const jet aa = jet_mul(a, a), ab = jet_mul(a, b), bb = jet_mul(b, b);
    const jet y = jet_scale(jet_add(aa, bb), xi2);

    /* exact mode: the six shape functions are two, f1 and f2 */
    const int exact = model->p.kinematics == ARM_KINEMATICS_EXACT;
    double f[ARM_SF_COUNT][3];
    arm_shape_functions_eval(model, y.v, f);
    jet F[ARM_SF_COUNT];
    for (int k = 0; k < (exact ? 2 : ARM_SF_COUNT); k++) {
        F[k] = jet_compose(y, f[k][0], f[k][1], f[k][2]);
    }

    const jet F1 = jet_scale(F[ARM_SF_F1_ROT], xi);
    const jet F2 = jet_scale(F[ARM_SF_F2_ROT], xi2);
    const jet F1a = jet_mul(F1, a), F1b = jet_mul(F1, b);
    const jet F2aa = jet_mul(F2, aa), F2ab = jet_mul(F2, ab);
    const jet F2bb = jet_mul(F2, bb);

    pose->R[0] = jet_one_minus(F2aa);
    pose->R[1] = jet_scale(F2ab, -1.0);
    pose->R[2] = F1a;
    pose->R[3] = pose->R[1];
    pose->R[4] = jet_one_minus(F2bb);
    pose->R[5] = F1b;
    pose->R[6] = jet_scale(F1a, -1.0);
    pose->R[7] = jet_scale(F1b, -1.0);
    pose->R[8] = jet_one_minus(jet_add(F2aa, F2bb));

    /* g_i = L0 f_i + sigma f_i, each f_i its own series in msf mode */
    const double L0 = model->p.L0;
    jet g1, g2;
    if (exact) {
        const jet s = jet_add(sigma, jet_const(L0));
        g1 = jet_mul(s, F[ARM_SF_F1_ROT]);
        g2 = jet_mul(s, F2);
    } else {
        g1 = jet_add(jet_scale(F[ARM_SF_F1_POS_L0], L0), jet_mul(sigma, F[ARM_SF_F1_POS_EXT]));
        g2 = jet_scale(
            jet_add(jet_scale(F[ARM_SF_F2_POS_L0], L0), jet_mul(sigma, F[ARM_SF_F2_POS_EXT])), xi2);
    }
    pose->p[0] = jet_mul(a, g2);
    pose->p[1] = jet_mul(b, g2);
    pose->p[2] = jet_scale(g1, xi);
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
void arm_vee_transpose_product(const double X[9], const double Y[9], double out[3])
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
        arm_vee_transpose_product(R, dR[k], w);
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
            arm_vee_transpose_product(dR[j], dR[k], w1);
            arm_vee_transpose_product(R, ddR[h], w2);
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
            J[3 * row + k] = bj.J[row][0] * model->A[0][k] + bj.J[row][1] * model->A[1][k] +
                             bj.J[row][2] * model->A[2][k];
        }
    }
}
