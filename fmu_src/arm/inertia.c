/*
 * inertia.c -- mass matrix, its derivatives and the Coriolis matrix
 * (docs/model.md sections 3, 5 "added mass" and 6).
 *
 * K = 1/2 qdot^T M qdot with M = int_0^1 J^T Lambda(q) J dxi, where the slice
 * inertia is m(s) diag(1,1,1, r^2/4, r^2/4, r^2/2) plus, with added mass in
 * water, mu_a(s) diag(1,1,0, 0,0,0). Both coefficients are affine in s, so
 * the two integrals are accumulated separately and combined afterwards.
 */
#include <math.h>

#include "arm_internal.h"

static const double PI = 3.14159265358979323846;

double arm_section_mass(const arm_params *p, double s)
{
    /* m0 plus the water in three bores of length L0 + l_i, sum = 3 s */
    return p->m0 + 3.0 * p->rho_w * PI * p->r_h * p->r_h * s;
}

double arm_section_mass_ds(const arm_params *p)
{
    return 3.0 * p->rho_w * PI * p->r_h * p->r_h;
}

static int added_mass_active(const arm_params *p)
{
    return p->added_mass && p->in_water;
}

double arm_added_mass_coefficient(const arm_params *p, double s)
{
    return added_mass_active(p) ? p->rho_w * PI * p->r * p->r * s * p->C_a : 0.0;
}

double arm_added_mass_coefficient_ds(const arm_params *p)
{
    return added_mass_active(p) ? p->rho_w * PI * p->r * p->r * p->C_a : 0.0;
}

/* L = m Lambda_disc + mu_a Pi for the coefficients m, mu_a. */
static void slice_inertia_of(double r, double m, double mu_a, double L[6])
{
    const double r2 = r * r;
    L[0] = L[1] = m + mu_a;
    L[2] = m;
    L[3] = L[4] = 0.25 * r2 * m;
    L[5] = 0.5 * r2 * m;
}

void arm_slice_inertia(const arm_params *p, double s, double L[6], double dL[6])
{
    slice_inertia_of(p->r, arm_section_mass(p, s), arm_added_mass_coefficient(p, s), L);
    slice_inertia_of(p->r, arm_section_mass_ds(p), arm_added_mass_coefficient_ds(p), dL);
}

void arm_inertia_accumulate(const arm_model *model, const arm_jacobian_jet *bj, double weight,
                            arm_inertia_integrals *acc)
{
    const double r2 = model->p.r * model->p.r;
    const double disc[6] = {1.0, 1.0, 1.0, 0.25 * r2, 0.25 * r2, 0.5 * r2};
    const int lateral = added_mass_active(&model->p);

    for (int i = 0; i < 3; i++) {
        for (int k = i; k < 3; k++) {
            double sd = 0.0;
            for (int row = 0; row < 6; row++) sd += disc[row] * bj->J[row][i] * bj->J[row][k];
            acc->I_disc[i][k] += weight * sd;
            if (lateral) {
                acc->I_lateral[i][k] +=
                    weight * (bj->J[0][i] * bj->J[0][k] + bj->J[1][i] * bj->J[1][k]);
            }
        }
    }
    for (int j = 0; j < 3; j++) {
        const double(*dJ)[3] = bj->dJ[j];
        for (int i = 0; i < 3; i++) {
            for (int k = i; k < 3; k++) {
                double sd = 0.0;
                for (int row = 0; row < 6; row++) {
                    sd += disc[row] * (dJ[row][i] * bj->J[row][k] + bj->J[row][i] * dJ[row][k]);
                }
                acc->dI_disc[j][i][k] += weight * sd;
                if (lateral) {
                    double sl = 0.0;
                    for (int row = 0; row < 2; row++) {
                        sl += dJ[row][i] * bj->J[row][k] + bj->J[row][i] * dJ[row][k];
                    }
                    acc->dI_lateral[j][i][k] += weight * sl;
                }
            }
        }
    }
}

static void symmetrise_upper(double X[3][3])
{
    X[1][0] = X[0][1];
    X[2][0] = X[0][2];
    X[2][1] = X[1][2];
}

void arm_inertia_mass_matrix_u(const arm_model *model, const double u[3],
                               const arm_inertia_integrals *acc, double M_u[3][3],
                               double dM_u[3][3][3])
{
    const arm_params *p = &model->p;
    const double s = p->L0 + u[0];
    const double m = arm_section_mass(p, s), dm = arm_section_mass_ds(p);
    const double ma = arm_added_mass_coefficient(p, s), dma = arm_added_mass_coefficient_ds(p);
    for (int i = 0; i < 3; i++) {
        for (int k = i; k < 3; k++) {
            M_u[i][k] = m * acc->I_disc[i][k] + ma * acc->I_lateral[i][k];
        }
    }
    symmetrise_upper(M_u);
    if (!dM_u) return;
    for (int j = 0; j < 3; j++) {
        for (int i = 0; i < 3; i++) {
            for (int k = i; k < 3; k++) {
                double v = m * acc->dI_disc[j][i][k] + ma * acc->dI_lateral[j][i][k];
                /* only sigma = u_0 changes the mass coefficients */
                if (j == 0) v += dm * acc->I_disc[i][k] + dma * acc->I_lateral[i][k];
                dM_u[j][i][k] = v;
            }
        }
        symmetrise_upper(dM_u[j]);
    }
}

void arm_coriolis_matrix(double dM[3][3][3], const double qdot[3], double C[3][3])
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            double c = 0.0;
            for (int k = 0; k < 3; k++) {
                c += 0.5 * (dM[k][i][j] + dM[j][i][k] - dM[i][j][k]) * qdot[k];
            }
            C[i][j] = c;
        }
    }
}
