/*
 * chain.c -- an arm of several sections (docs/model.md section 10): set-up and
 * validation, the map between joint space and the curve coordinates u, and
 * the choice of evaluation (chain_recursive.c, chain_general.c, or for one
 * section the functions of arm.h).
 */
#include <string.h>

#include "chain_internal.h"
#include "param_rows.h"

/* --- set-up -------------------------------------------------------------- */

/* The parameters that the whole arm shares (ARM_PARAMS_SHARED_TABLE, the rows
   after the per-section ones): equal in every section. */
static void check_shared(prow_problems *m, int j, const arm_params *p, const arm_params *base)
{
    for (int k = ARM_PARAMS_NSECTION; k < ARM_PARAMS_NROWS; k++) {
        const prow *row = &arm_params_rows[k];
        int same = 1;
        for (int i = 0; i < row->count; i++) same &= prow_get(p, row, i) == prow_get(base, row, i);
        if (!same) {
            prow_problem(
                m, "section %d: %s differs from section 1: one value holds for the whole arm\n",
                j + 1, row->name);
        }
    }
}

int arm_chain_init(arm_chain *chain, int n, const arm_params params[], char *msg, size_t msg_size)
{
    prow_problems list;
    prow_problems_init(&list, msg, msg_size);
    if (n < 1 || n > ARM_MAX_SECTIONS) {
        prow_problem(&list, "n = %d: the number of sections must be in 1..%d\n", n,
                     ARM_MAX_SECTIONS);
    } else {
        for (int j = 0; j < n; j++) {
            char one[1024];
            const int problems = arm_params_validate(&params[j], one, sizeof one);
            /* each of the section's lines, prefixed with its number; the count is the
               validation's even if its message was truncated */
            const int before = list.count;
            for (char *line = one; problems && *line;) {
                char *end = strchr(line, '\n');
                if (end) *end = '\0';
                prow_problem(&list, "section %d: %s\n", j + 1, line);
                line = end ? end + 1 : line + strlen(line);
            }
            list.count = before + problems;
            if (j > 0) check_shared(&list, j, &params[j], &params[0]);
        }
    }
    const int count = prow_problems_finish(&list);
    if (count) return count;
    memset(chain, 0, sizeof *chain);
    chain->n = n;
    for (int j = 0; j < n; j++) arm_model_init(&chain->section[j], &params[j], NULL, 0);
    return 0;
}

void arm_chain_layout(size_t *chain, size_t *model, size_t *terms)
{
    *chain = sizeof(arm_chain);
    *model = sizeof(arm_model);
    *terms = sizeof(arm_chain_terms);
}

/* --- joint space and u --------------------------------------------------- */

void arm_chain_u_of_q(const arm_chain *chain, const double q[], double u[])
{
    for (int j = 0; j < chain->n; j++) arm_u_of_q(&chain->section[j], q + 3 * j, u + 3 * j);
}

/* f_q = A^T f_u, section by section. */
static void forces_to_q(const arm_chain *chain, const double f_u[], double f_q[])
{
    for (int j = 0; j < chain->n; j++) {
        arm_mat3_transpose_apply(&chain->section[j].A[0][0], f_u + 3 * j, f_q + 3 * j);
    }
}

/* The 3x3 block (j, k) of A^T X A for a 3n x 3n X with row stride ld. */
static void block_congruence(const arm_chain *chain, const double *X, int ld, int j, int k,
                             double out[3][3])
{
    const double(*Aj)[3] = chain->section[j].A, (*Ak)[3] = chain->section[k].A;
    double XA[3][3];
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++) {
            const double *row = X + ld * (3 * j + a) + 3 * k;
            XA[a][b] = row[0] * Ak[0][b] + row[1] * Ak[1][b] + row[2] * Ak[2][b];
        }
    }
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++)
            out[a][b] = Aj[0][a] * XA[0][b] + Aj[1][a] * XA[1][b] + Aj[2][a] * XA[2][b];
    }
}

/* Y = A^T X A for 3n x 3n matrices (row stride ARM_CHAIN_MAX_NQ), exactly symmetric if X is. */
static void matrix_to_q(const arm_chain *chain, const double X[][ARM_CHAIN_MAX_NQ],
                        double Y[][ARM_CHAIN_MAX_NQ], int symmetric)
{
    for (int j = 0; j < chain->n; j++) {
        for (int k = symmetric ? j : 0; k < chain->n; k++) {
            double b[3][3];
            block_congruence(chain, &X[0][0], ARM_CHAIN_MAX_NQ, j, k, b);
            for (int a = 0; a < 3; a++) {
                for (int c = 0; c < 3; c++) {
                    Y[3 * j + a][3 * k + c] = b[a][c];
                    if (symmetric) Y[3 * k + c][3 * j + a] = b[a][c];
                }
            }
        }
    }
    if (!symmetric) return;
    for (int j = 0; j < chain->n; j++) { /* the diagonal blocks themselves */
        for (int a = 0; a < 3; a++) {
            for (int c = a + 1; c < 3; c++) Y[3 * j + c][3 * j + a] = Y[3 * j + a][3 * j + c];
        }
    }
}

/* The joint-space forces tau_e - D_F qdot - F(q) in u: B^T (...). */
static void joint_forces_u(const arm_chain *chain, const double q[], const double qdot[],
                           const double tau_e[], double f_u[])
{
    for (int j = 0; j < chain->n; j++) {
        const arm_model *model = &chain->section[j];
        double f[3];
        for (int i = 0; i < 3; i++) {
            const int k = 3 * j + i;
            f[i] = tau_e[k] - model->p.d * qdot[k] - arm_elastic_force(&model->p, q[k]);
        }
        arm_mat3_transpose_apply(&model->B[0][0], f, f_u + 3 * j);
    }
}

/* Solves M_u uddot = rhs_u and returns qddot = B uddot. */
static int solve_u(const arm_chain *chain, const double *M_u, int ld, const double rhs_u[],
                   double qddot[])
{
    const int nq = 3 * chain->n;
    double uddot[ARM_CHAIN_MAX_NQ], L[ARM_CHAIN_MAX_NQ * ARM_CHAIN_MAX_NQ];
    if (arm_matn_solve_spd(nq, M_u, ld, rhs_u, uddot, L) != 0) {
        for (int k = 0; k < nq; k++) qddot[k] = NAN;
        return -1;
    }
    for (int j = 0; j < chain->n; j++) {
        const double(*B)[3] = chain->section[j].B;
        const double *ud = uddot + 3 * j;
        for (int i = 0; i < 3; i++)
            qddot[3 * j + i] = B[i][0] * ud[0] + B[i][1] * ud[1] + B[i][2] * ud[2];
    }
    return 0;
}

/* --- geometry ------------------------------------------------------------ */

arm_shape arm_chain_shape(const arm_chain *chain, const double q[], int j)
{
    return arm_shape_of(&chain->section[j], q + 3 * j);
}

void arm_chain_pose(const arm_chain *chain, const double q[], int j, double xi, double R[9],
                    double p[3])
{
    if (chain->n == 1) { /* the one-section function itself, as for the other terms */
        arm_pose(&chain->section[0], q, xi, R, p);
        return;
    }
    double u[ARM_CHAIN_MAX_NQ] = {0};
    arm_chain_u_of_q(chain, q, u);
    arm_chain_general_pose(chain, u, j, xi, R, p, NULL, NULL);
}

void arm_chain_tip_pose(const arm_chain *chain, const double q[], double R[9], double p[3])
{
    arm_chain_pose(chain, q, chain->n - 1, 1.0, R, p);
}

/* J_q = J_u A, for a 6 x 3n (rows) or 3 x 3n Jacobian in u. */
static void jacobian_to_q(const arm_chain *chain, int rows, const double *J_u, double *J_q)
{
    const int nq = 3 * chain->n;
    for (int r = 0; r < rows; r++) {
        for (int j = 0; j < chain->n; j++) {
            const double(*A)[3] = chain->section[j].A;
            const double *ju = J_u + nq * r + 3 * j;
            for (int i = 0; i < 3; i++)
                J_q[nq * r + 3 * j + i] = ju[0] * A[0][i] + ju[1] * A[1][i] + ju[2] * A[2][i];
        }
    }
}

void arm_chain_body_jacobian(const arm_chain *chain, const double q[], int j, double xi, double J[])
{
    double u[ARM_CHAIN_MAX_NQ] = {0}, R[9], p[3], J_u[6 * ARM_CHAIN_MAX_NQ];
    arm_chain_u_of_q(chain, q, u);
    arm_chain_general_pose(chain, u, j, xi, R, p, J_u, NULL);
    jacobian_to_q(chain, 6, J_u, J);
}

void arm_chain_tip_jacobian(const arm_chain *chain, const double q[], double Jp[])
{
    /* d p_tip / du from the world pose's derivatives (not R_tip J_v: in msf R is not
       orthogonal, and the body velocity is R^T dp/dt) */
    double u[ARM_CHAIN_MAX_NQ] = {0}, R[9], p[3], Jp_u[3 * ARM_CHAIN_MAX_NQ];
    arm_chain_u_of_q(chain, q, u);
    arm_chain_general_pose(chain, u, chain->n - 1, 1.0, R, p, NULL, Jp_u);
    jacobian_to_q(chain, 3, Jp_u, Jp);
}

/* tau_tip = (dp_tip/dq)^T F_tip in joint space; zero for F_tip NULL or zero. */
static int tip_force_q(const arm_chain *chain, const double q[], const double F_tip[3],
                       double tau[])
{
    const int nq = 3 * chain->n;
    for (int k = 0; k < nq; k++) tau[k] = 0.0;
    if (!F_tip || (F_tip[0] == 0.0 && F_tip[1] == 0.0 && F_tip[2] == 0.0)) return 0;
    double Jp[3 * ARM_CHAIN_MAX_NQ];
    arm_chain_tip_jacobian(chain, q, Jp);
    for (int k = 0; k < nq; k++)
        tau[k] = Jp[k] * F_tip[0] + Jp[nq + k] * F_tip[1] + Jp[2 * nq + k] * F_tip[2];
    return 1;
}

/* --- the equation of motion ---------------------------------------------- */

static arm_chain_method method_for(const arm_chain *chain, arm_chain_method method)
{
    if (method != ARM_CHAIN_AUTO) return method;
    if (chain->n == 1) return ARM_CHAIN_ONE_SECTION;
    return chain->section[0].p.kinematics == ARM_KINEMATICS_EXACT ? ARM_CHAIN_RECURSIVE
                                                                  : ARM_CHAIN_GENERAL;
}

int arm_chain_qddot_by(const arm_chain *chain, arm_chain_method method, const double q[],
                       const double qdot[], const double tau_e[], const double F_tip[3],
                       double qddot[])
{
    method = method_for(chain, method);
    const int nq = 3 * chain->n;
    if (method == ARM_CHAIN_ONE_SECTION) {
        if (chain->n != 1) return -2;
        double tau[3];
        if (tip_force_q(chain, q, F_tip, tau)) {
            for (int i = 0; i < 3; i++) tau[i] += tau_e[i];
            return arm_qddot(&chain->section[0], q, qdot, tau, qddot);
        }
        return arm_qddot(&chain->section[0], q, qdot, tau_e, qddot);
    }
    double u[ARM_CHAIN_MAX_NQ] = {0}, udot[ARM_CHAIN_MAX_NQ] = {0}, joint_u[ARM_CHAIN_MAX_NQ] = {0};
    arm_chain_u_of_q(chain, q, u);
    arm_chain_u_of_q(chain, qdot, udot);
    joint_forces_u(chain, q, qdot, tau_e, joint_u);
    if (method == ARM_CHAIN_RECURSIVE) {
        if (chain->section[0].p.kinematics != ARM_KINEMATICS_EXACT) return -2;
        double M_u[ARM_CHAIN_MAX_NQ * ARM_CHAIN_MAX_NQ], rhs[ARM_CHAIN_MAX_NQ];
        arm_chain_recursive_terms(chain, u, udot, F_tip, M_u, rhs);
        for (int k = 0; k < nq; k++) rhs[k] += joint_u[k];
        return solve_u(chain, M_u, nq, rhs, qddot);
    }
    if (method != ARM_CHAIN_GENERAL) return -2;
    arm_chain_u_terms t;
    arm_chain_general_terms(chain, u, udot, F_tip, 0, &t);
    double rhs[ARM_CHAIN_MAX_NQ];
    for (int k = 0; k < nq; k++) rhs[k] = joint_u[k] + t.tau_D[k] + t.tau_tip[k] - t.Cu[k] - t.G[k];
    return solve_u(chain, &t.M[0][0], ARM_CHAIN_MAX_NQ, rhs, qddot);
}

int arm_chain_qddot(const arm_chain *chain, const double q[], const double qdot[],
                    const double tau_e[], const double F_tip[3], double qddot[])
{
    return arm_chain_qddot_by(chain, ARM_CHAIN_AUTO, q, qdot, tau_e, F_tip, qddot);
}

static void clear_terms(arm_chain_terms *terms, int nq)
{
    memset(terms, 0, sizeof *terms);
    terms->nq = nq;
}

static void one_section_terms(const arm_chain *chain, const double q[], const double qdot[],
                              const double F_tip[3], arm_chain_terms *terms, double dM[])
{
    arm_terms t;
    double dM3[3][3][3];
    arm_eval_terms(&chain->section[0], q, qdot, &t, dM ? dM3 : NULL);
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < 3; k++) {
            terms->M[i][k] = t.M[i][k];
            if (dM) terms->C[i][k] = t.C[i][k];
        }
        terms->Cqdot[i] = t.Cqdot[i];
        terms->G[i] = t.G[i];
        terms->F_elastic[i] = t.F_elastic[i];
        terms->D_qdot[i] = t.D_qdot[i];
        terms->tau_D[i] = t.tau_D[i];
    }
    tip_force_q(chain, q, F_tip, terms->tau_tip);
    if (dM) memcpy(dM, dM3, sizeof dM3);
}

/* dM/dq_k from dM_u/du_l = Mdot_u along udot = e_l (one general pass each). */
static void mass_derivatives(const arm_chain *chain, const double u[], double dM[])
{
    const int nq = 3 * chain->n;
    arm_chain_u_terms t;
    double dM_q[ARM_CHAIN_MAX_NQ][ARM_CHAIN_MAX_NQ];
    for (int k = 0; k < nq * nq * nq; k++) dM[k] = 0.0;
    for (int l = 0; l < nq; l++) {
        double e[ARM_CHAIN_MAX_NQ] = {0.0};
        e[l] = 1.0;
        arm_chain_general_terms(chain, u, e, NULL, 1, &t);
        matrix_to_q(chain, (const double(*)[ARM_CHAIN_MAX_NQ])t.Mdot, dM_q, 1);
        /* du_l/dq_k = A_j[l'][k'] within section j */
        const int j = l / 3;
        const double *A_row = chain->section[j].A[l % 3];
        for (int kk = 0; kk < 3; kk++) {
            double *out = dM + (size_t)(3 * j + kk) * nq * nq;
            for (int a = 0; a < nq; a++) {
                for (int b = 0; b < nq; b++) out[a * nq + b] += A_row[kk] * dM_q[a][b];
            }
        }
    }
}

int arm_chain_eval_terms_by(const arm_chain *chain, arm_chain_method method, const double q[],
                            const double qdot[], const double F_tip[3], arm_chain_terms *terms,
                            double dM[])
{
    const int nq = 3 * chain->n;
    if (method == ARM_CHAIN_AUTO)
        method = chain->n == 1 ? ARM_CHAIN_ONE_SECTION : ARM_CHAIN_GENERAL;
    clear_terms(terms, nq);
    if (method == ARM_CHAIN_ONE_SECTION) {
        if (chain->n != 1) return -2;
        one_section_terms(chain, q, qdot, F_tip, terms, dM);
        return 0;
    }
    if (method != ARM_CHAIN_GENERAL) return -2;
    double u[ARM_CHAIN_MAX_NQ] = {0}, udot[ARM_CHAIN_MAX_NQ] = {0};
    arm_chain_u_of_q(chain, q, u);
    arm_chain_u_of_q(chain, qdot, udot);
    arm_chain_u_terms t;
    arm_chain_general_terms(chain, u, udot, F_tip, 0, &t);
    matrix_to_q(chain, (const double(*)[ARM_CHAIN_MAX_NQ])t.M, terms->M, 1);
    forces_to_q(chain, t.Cu, terms->Cqdot);
    forces_to_q(chain, t.G, terms->G);
    forces_to_q(chain, t.tau_D, terms->tau_D);
    forces_to_q(chain, t.tau_tip, terms->tau_tip);
    for (int j = 0; j < chain->n; j++) {
        const arm_params *p = &chain->section[j].p;
        for (int i = 0; i < 3; i++) {
            const int k = 3 * j + i;
            terms->F_elastic[k] = arm_elastic_force(p, q[k]);
            terms->G[k] += terms->F_elastic[k];
            terms->D_qdot[k] = p->d * qdot[k];
        }
    }
    if (!dM) return 0;
    mass_derivatives(chain, u, dM);
    /* Christoffel: C_ab = 1/2 sum_k (dM_ab/dq_k + dM_ak/dq_b - dM_bk/dq_a) qdot_k */
    for (int a = 0; a < nq; a++) {
        for (int b = 0; b < nq; b++) {
            double c = 0.0;
            for (int k = 0; k < nq; k++) {
                c += 0.5 *
                     (dM[(k * nq + a) * nq + b] + dM[(b * nq + a) * nq + k] -
                      dM[(a * nq + b) * nq + k]) *
                     qdot[k];
            }
            terms->C[a][b] = c;
        }
    }
    return 0;
}

void arm_chain_eval_terms(const arm_chain *chain, const double q[], const double qdot[],
                          const double F_tip[3], arm_chain_terms *terms, double dM[])
{
    arm_chain_eval_terms_by(chain, ARM_CHAIN_AUTO, q, qdot, F_tip, terms, dM);
}

int arm_chain_energy_by(const arm_chain *chain, arm_chain_method method, const double q[],
                        const double qdot[], arm_energy *e)
{
    method = method_for(chain, method);
    if (method == ARM_CHAIN_ONE_SECTION) {
        if (chain->n != 1) return -2;
        *e = arm_energy_of(&chain->section[0], q, qdot);
        return 0;
    }
    double u[ARM_CHAIN_MAX_NQ] = {0}, udot[ARM_CHAIN_MAX_NQ] = {0};
    arm_chain_u_of_q(chain, q, u);
    arm_chain_u_of_q(chain, qdot, udot);
    if (method == ARM_CHAIN_RECURSIVE) {
        if (chain->section[0].p.kinematics != ARM_KINEMATICS_EXACT) return -2;
        arm_chain_recursive_energy(chain, u, udot, &e->E_kin, &e->P_gb);
    } else if (method == ARM_CHAIN_GENERAL) {
        arm_chain_u_terms t;
        arm_chain_general_terms(chain, u, udot, NULL, 0, &t);
        e->E_kin = t.E_kin;
        e->P_gb = t.P_gb;
    } else {
        return -2;
    }
    e->P_b = e->P_e = 0.0;
    for (int j = 0; j < chain->n; j++) {
        const arm_params *p = &chain->section[j].p;
        double grad[3];
        e->P_b += arm_bending_potential(p, u + 3 * j, grad);
        for (int i = 0; i < 3; i++) e->P_e += arm_elastic_potential(p, q[3 * j + i]);
    }
    e->E_pot = e->P_gb + e->P_b + e->P_e;
    return 0;
}

arm_energy arm_chain_energy(const arm_chain *chain, const double q[], const double qdot[])
{
    arm_energy e;
    arm_chain_energy_by(chain, ARM_CHAIN_AUTO, q, qdot, &e);
    return e;
}
