/*
 * velocity_terms.c -- the fast path of the equation of motion: M_u, C_u udot,
 * gravity and fluid integrals in one pass over the backbone.
 *
 * With V = J udot the body twist, Jd = dJ/dt and H_i = dV/du_i (udot fixed),
 *   Mdot udot           = int J^T L' sdot V + Jd^T L V + J^T L (Jd udot)
 *   1/2 d/du_i (V^T L V) = 1/2 delta_{i,sigma} V^T L' V + H_i^T L V
 * where L = m(s) Lambda_disc + mu_a(s) Pi is the slice inertia, L' = dL/ds.
 * In Jd - H the Hessian of p cancels and that of R drops out (see below),
 * and Jd udot needs only the second derivative of the pose along udot: the
 * djet. So C udot costs a fraction of the full Christoffel tensor.
 */
#include <string.h>

#include "arm_internal.h"

/* vee(X^T Y) for row-major 3x3 X and Y. */
static void vee_xty(const double X[9], const double Y[9], double out[3])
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

/* X^T y for row-major 3x3 X. */
static void xt_y(const double X[9], const double y[3], double out[3])
{
    for (int i = 0; i < 3; i++) out[i] = X[i] * y[0] + X[3 + i] * y[1] + X[6 + i] * y[2];
}

/* The parts of a djet pose as plain arrays. */
typedef struct {
    double R[9], dR[3][9], Rd[9], Rdd[9];
    double p[3], dp[3][3], pd[3], pdd[3];
} pose_parts;

static void unpack(const arm_pose_djet *pose, pose_parts *pp)
{
    for (int e = 0; e < 9; e++) {
        pp->R[e] = pose->R[e].v;
        for (int k = 0; k < 3; k++) pp->dR[k][e] = pose->R[e].g[k];
        pp->Rd[e] = pose->R[e].d1;
        pp->Rdd[e] = pose->R[e].d2;
    }
    for (int e = 0; e < 3; e++) {
        pp->p[e] = pose->p[e].v;
        for (int k = 0; k < 3; k++) pp->dp[k][e] = pose->p[e].g[k];
        pp->pd[e] = pose->p[e].d1;
        pp->pdd[e] = pose->p[e].d2;
    }
}

/* Body Jacobian J (6x3) from the pose parts. R does not depend on sigma. */
static void body_jacobian(const pose_parts *pp, double J[6][3])
{
    for (int k = 0; k < 3; k++) {
        double v[3], w[3] = {0, 0, 0};
        xt_y(pp->R, pp->dp[k], v);
        if (k > 0) vee_xty(pp->R, pp->dR[k], w);
        for (int i = 0; i < 3; i++) {
            J[i][k] = v[i];
            J[3 + i][k] = w[i];
        }
    }
}

/* Slice inertia diagonal L = m Lambda_disc + mu_a Pi, for coefficients m, mu_a. */
static void slice_inertia(double r, double m, double mu_a, double L[6])
{
    const double r2 = r * r;
    L[0] = L[1] = m + mu_a;
    L[2] = m;
    L[3] = L[4] = 0.25 * r2 * m;
    L[5] = 0.5 * r2 * m;
}

static void accumulate_slice(const arm_model *model, const pose_parts *pp, const double udot[3],
                             const double L[6], const double dL[6], double weight, double s,
                             arm_velocity_integrals *acc)
{
    double J[6][3];
    body_jacobian(pp, J);

    double V[6];
    for (int r = 0; r < 6; r++) V[r] = J[r][0] * udot[0] + J[r][1] * udot[1] + J[r][2] * udot[2];

    /* Jd udot = (Rd^T pd + R^T pdd, vee(R^T Rdd)); vee(Rd^T Rd) = 0, symmetric */
    double A[6], t[3];
    xt_y(pp->Rd, pp->pd, A);
    xt_y(pp->R, pp->pdd, t);
    for (int i = 0; i < 3; i++) A[i] += t[i];
    vee_xty(pp->R, pp->Rdd, A + 3);

    /* (Jd - H)[:, k] = (Rd^T dp_k - dR_k^T pd, 2 vee(Rd^T dR_k)) */
    double D[6][3];
    for (int k = 0; k < 3; k++) {
        double a[3], b[3], w[3] = {0, 0, 0};
        xt_y(pp->Rd, pp->dp[k], a);
        xt_y(pp->dR[k], pp->pd, b);
        if (k > 0) vee_xty(pp->Rd, pp->dR[k], w);
        for (int i = 0; i < 3; i++) {
            D[i][k] = a[i] - b[i];
            D[3 + i][k] = 2.0 * w[i];
        }
    }

    double LV[6], force[6], VdLV = 0.0;
    for (int r = 0; r < 6; r++) {
        LV[r] = L[r] * V[r];
        force[r] = udot[0] * dL[r] * V[r] + L[r] * A[r];  /* L' sdot V + L Jd udot */
        VdLV += V[r] * dL[r] * V[r];
    }
    for (int i = 0; i < 3; i++) {
        for (int k = i; k < 3; k++) {
            double m = 0.0;
            for (int r = 0; r < 6; r++) m += L[r] * J[r][i] * J[r][k];
            acc->M_u[i][k] += weight * m;
        }
        double c = 0.0;
        for (int r = 0; r < 6; r++) c += J[r][i] * force[r] + D[r][i] * LV[r];
        acc->Cu[i] += weight * c;
    }
    acc->Cu[0] -= 0.5 * weight * VdLV;

    arm_gravity_accumulate(&model->p, pp->p, &pp->dp[0][0], weight, &acc->Ig, acc->dIg);
    if (model->p.in_water) arm_fluid_slice_accumulate(&model->p, s, &J[0][0], udot, weight, acc->tau_u);
}

void arm_velocity_integrals_eval(const arm_model *model, const double u[3],
                                 const double udot[3], arm_velocity_integrals *acc)
{
    const arm_params *p = &model->p;
    const double s = p->L0 + u[0];
    double L[6], dL[6];
    slice_inertia(p->r, arm_section_mass(p, s), arm_added_mass_coefficient(p, s), L);
    slice_inertia(p->r, arm_section_mass_ds(p), arm_added_mass_coefficient_ds(p), dL);

    memset(acc, 0, sizeof *acc);
    arm_pose_djet pose;
    pose_parts pp;
    for (int n = 0; n < model->n_quad; n++) {
        arm_pose_djet_at(model, u, udot, model->xi[n], &pose);
        unpack(&pose, &pp);
        accumulate_slice(model, &pp, udot, L, dL, model->w[n], s, acc);
    }
    acc->M_u[1][0] = acc->M_u[0][1];
    acc->M_u[2][0] = acc->M_u[0][2];
    acc->M_u[2][1] = acc->M_u[1][2];

    if (p->in_water) {
        double J[6][3];
        arm_pose_djet_at(model, u, udot, 1.0, &pose);
        unpack(&pose, &pp);
        body_jacobian(&pp, J);
        arm_fluid_top_accumulate(p, &J[0][0], udot, acc->tau_u);
    }
}
