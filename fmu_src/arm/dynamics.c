/*
 * dynamics.c -- the equation of motion assembled from the modules
 * (docs/model.md section 6), and the model's set-up.
 *
 * One pass over the quadrature nodes computes every integral; the terms are
 * formed in u = (sigma, a, b) and mapped to joint space with the constant A.
 */
#include <math.h>
#include <string.h>

#include "arm_internal.h"

int arm_model_init(arm_model *model, const arm_params *p, char *msg, size_t msg_size)
{
    int problems = arm_params_validate(p, msg, msg_size);
    if (problems) return problems;
    memset(model, 0, sizeof *model);
    model->p = *p;
    model->n_quad = p->n_quad;
    arm_gauss_legendre(p->n_quad, model->xi, model->w);
    const double r = p->r, sqrt3 = sqrt(3.0);
    const double A[3][3] = {
        {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0},
        {-2.0 / (3.0 * r), 1.0 / (3.0 * r), 1.0 / (3.0 * r)},
        {0.0, -1.0 / (sqrt3 * r), 1.0 / (sqrt3 * r)},
    };
    /* B in closed form, not by inverting A: its rows are exactly symmetric, so
       equal joint forces give exactly zero bending forces in u and the straight
       arm stays exactly straight (docs/model.md section 6). */
    const double B[3][3] = {
        {1.0, -r, 0.0},
        {1.0, 0.5 * r, -0.5 * sqrt3 * r},
        {1.0, 0.5 * r, 0.5 * sqrt3 * r},
    };
    memcpy(model->A, A, sizeof A);
    memcpy(model->B, B, sizeof B);
    arm_shape_functions_init(model);
    return 0;
}

/* The integrals over the backbone that the terms are made of. */
typedef struct {
    arm_inertia_integrals inertia;
    double Ig, dIg[3]; /* int -g . p dxi and its u-gradient */
    double tau_u[3];   /* fluid forces in u */
} backbone_integrals;

static void integrate_backbone(const arm_model *model, const double u[3], const double udot[3],
                               int with_fluid, backbone_integrals *bi)
{
    memset(bi, 0, sizeof *bi);
    const double s = model->p.L0 + u[0];
    arm_pose_jet pose;
    arm_jacobian_jet bj;
    for (int n = 0; n < model->n_quad; n++) {
        arm_pose_jet_at(model, u, model->xi[n], &pose);
        arm_body_jacobian_of(&pose, &bj);
        arm_inertia_accumulate(model, &bj, model->w[n], &bi->inertia);
        double pos[3], dpos[3][3];
        for (int e = 0; e < 3; e++) {
            pos[e] = pose.p[e].v;
            for (int k = 0; k < 3; k++) dpos[k][e] = pose.p[e].g[k];
        }
        arm_gravity_accumulate(model->p.g_vec, pos, &dpos[0][0], model->w[n], &bi->Ig, bi->dIg);
        if (with_fluid)
            arm_fluid_slice_accumulate(&model->p, s, &bj.J[0][0], udot, model->w[n], bi->tau_u);
    }
    if (with_fluid) {
        arm_pose_jet_at(model, u, 1.0, &pose);
        arm_body_jacobian_of(&pose, &bj);
        arm_fluid_top_accumulate(&model->p, &bj.J[0][0], udot, bi->tau_u);
    }
}

/* dP_gb/du + dP_b/du, with Ig = int -g.p dxi: P_gb = mu_gb(s) Ig. */
static void potential_force_u(const arm_params *p, const double u[3], double Ig,
                              const double dIg[3], double G_u[3])
{
    arm_bending_potential(p, u, G_u);
    const double s = p->L0 + u[0];
    const double mu = arm_effective_mass(p, s);
    for (int k = 0; k < 3; k++) G_u[k] += mu * dIg[k];
    G_u[0] += arm_effective_mass_ds(p) * Ig;
}

/* The terms in u that both the full evaluation and qddot need. */
typedef struct {
    double u[3], udot[3];
    backbone_integrals bi;
    double M_u[3][3], dM_u[3][3][3], C_u[3][3], G_u[3];
} u_space_terms;

static void eval_u_space_terms(const arm_model *model, const double q[ARM_NQ],
                               const double qdot[ARM_NQ], u_space_terms *t)
{
    arm_u_of_q(model, q, t->u);
    arm_u_of_q(model, qdot, t->udot);
    integrate_backbone(model, t->u, t->udot, model->p.in_water, &t->bi);
    arm_inertia_mass_matrix_u(model, t->u, &t->bi.inertia, t->M_u, t->dM_u);
    arm_coriolis_matrix(t->dM_u, t->udot, t->C_u);
    potential_force_u(&model->p, t->u, t->bi.Ig, t->bi.dIg, t->G_u);
}

void arm_eval_terms(const arm_model *model, const double q[ARM_NQ], const double qdot[ARM_NQ],
                    arm_terms *terms, double dM[ARM_NQ][ARM_NQ][ARM_NQ])
{
    const arm_params *p = &model->p;
    const double *A = &model->A[0][0];
    u_space_terms t;
    eval_u_space_terms(model, q, qdot, &t);

    arm_mat3_congruence_symmetric(A, &t.M_u[0][0], &terms->M[0][0]);
    arm_mat3_congruence(A, &t.C_u[0][0], &terms->C[0][0]);
    arm_mat3_transpose_apply(A, t.G_u, terms->G);
    arm_mat3_transpose_apply(A, t.bi.tau_u, terms->tau_D);
    for (int i = 0; i < 3; i++) {
        terms->Cqdot[i] =
            terms->C[i][0] * qdot[0] + terms->C[i][1] * qdot[1] + terms->C[i][2] * qdot[2];
        terms->F_elastic[i] = arm_elastic_force(p, q[i]);
        terms->G[i] += terms->F_elastic[i];
        terms->D_qdot[i] = p->d * qdot[i];
    }
    if (!dM) return;
    /* dM_q/dq_k = sum_j A_jk A^T (dM_u/du_j) A */
    double dM_q[3][3][3];
    for (int j = 0; j < 3; j++) arm_mat3_congruence_symmetric(A, &t.dM_u[j][0][0], &dM_q[j][0][0]);
    for (int k = 0; k < 3; k++) {
        for (int a = 0; a < 3; a++) {
            for (int b = 0; b < 3; b++) {
                dM[k][a][b] = model->A[0][k] * dM_q[0][a][b] + model->A[1][k] * dM_q[1][a][b] +
                              model->A[2][k] * dM_q[2][a][b];
            }
        }
    }
}

/* The fast path's integrals at (q, qdot), with u and udot for the caller. */
static void velocity_integrals_at(const arm_model *model, const double q[ARM_NQ],
                                  const double qdot[ARM_NQ], double u[3], double udot[3],
                                  arm_velocity_integrals *vi)
{
    arm_u_of_q(model, q, u);
    arm_u_of_q(model, qdot, udot);
    arm_velocity_integrals_eval(model, u, udot, vi);
}

/*
 * Solved in u: M_u uddot = B^T (joint-space forces) + (forces in u), then
 * qddot = B uddot. No transform of M is needed, and the exact symmetry of B
 * keeps symmetric motions exactly symmetric.
 */
int arm_qddot(const arm_model *model, const double q[ARM_NQ], const double qdot[ARM_NQ],
              const double tau_e[ARM_NQ], double qddot[ARM_NQ])
{
    const arm_params *p = &model->p;
    double u[3], udot[3];
    arm_velocity_integrals vi;
    velocity_integrals_at(model, q, qdot, u, udot, &vi);
    double G_u[3];
    potential_force_u(p, u, vi.Ig, vi.dIg, G_u);

    double joint[3], rhs[3], uddot[3];
    for (int i = 0; i < 3; i++) joint[i] = tau_e[i] - p->d * qdot[i] - arm_elastic_force(p, q[i]);
    arm_mat3_transpose_apply(&model->B[0][0], joint, rhs);
    for (int i = 0; i < 3; i++) rhs[i] += vi.tau_u[i] - vi.Cu[i] - G_u[i];
    if (arm_mat3_solve_spd(&vi.M_u[0][0], rhs, uddot) != 0) {
        qddot[0] = qddot[1] = qddot[2] = NAN;
        return -1;
    }
    for (int i = 0; i < 3; i++) {
        qddot[i] =
            model->B[i][0] * uddot[0] + model->B[i][1] * uddot[1] + model->B[i][2] * uddot[2];
    }
    return 0;
}

arm_energy arm_energy_of(const arm_model *model, const double q[ARM_NQ], const double qdot[ARM_NQ])
{
    const arm_params *p = &model->p;
    double u[3], udot[3];
    arm_velocity_integrals vi;
    velocity_integrals_at(model, q, qdot, u, udot, &vi);

    arm_energy e;
    e.E_kin = 0.0; /* K = udot^T M_u udot / 2, the same in u as in q */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) e.E_kin += 0.5 * udot[i] * vi.M_u[i][j] * udot[j];
    }
    double grad[3];
    e.P_gb = arm_effective_mass(p, p->L0 + u[0]) * vi.Ig;
    e.P_b = arm_bending_potential(p, u, grad);
    e.P_e = 0.0;
    for (int i = 0; i < 3; i++) e.P_e += arm_elastic_potential(p, q[i]);
    e.E_pot = e.P_gb + e.P_b + e.P_e;
    return e;
}
