/*
 * arm_internal.h -- what the core's modules offer each other (not installed).
 *
 * Inside the core everything is computed in the curve coordinates
 * u = (sigma, a, b) = A q with sigma = s - L0 (MODEL.md section 1). They are
 * linear in q, so a term computed in u maps to joint space with the constant
 * matrix A: M_q = A^T M_u A, C_q = A^T C_u A, generalised forces f_q = A^T f_u.
 */
#ifndef ARM_INTERNAL_H
#define ARM_INTERNAL_H

#include "arm.h"
#include "jet.h"

/* --- quadrature.c ------------------------------------------------------ */

/* Gauss-Legendre nodes and weights on [0, 1]. */
void arm_gauss_legendre(int n, double xi[], double w[]);

/* --- shape_functions.c ------------------------------------------------- */

/* The six scalar shape functions of y = (xi*phi)^2 used by the kinematics. */
enum {
    ARM_SF_F1_ROT = 0,   /* sin(x)/x in R */
    ARM_SF_F2_ROT = 1,   /* (1 - cos x)/x^2 in R */
    ARM_SF_F1_POS_L0 = 2,  /* sin(x)/x in p_z, L0 part */
    ARM_SF_F1_POS_EXT = 3, /* sin(x)/x in p_z, (s - L0) part */
    ARM_SF_F2_POS_L0 = 4,  /* (1 - cos x)/x^2 in p_x, p_y, L0 part */
    ARM_SF_F2_POS_EXT = 5, /* (1 - cos x)/x^2 in p_x, p_y, (s - L0) part */
    ARM_SF_COUNT = 6
};

/* Fills model->n_coef/coef: the truncated series of the msf mode. */
void arm_shape_functions_init(arm_model *model);

/* Value, first and second derivative in y of each shape function. */
void arm_shape_functions_eval(const arm_model *model, double y,
                              double f[ARM_SF_COUNT][3]);

/* --- kinematics.c ------------------------------------------------------ */

void arm_u_of_q(const arm_model *model, const double q[ARM_NQ], double u[3]);

/* The pose of the slice at xi as jets in u: exact first and second derivatives. */
typedef struct {
    jet R[9];   /* row-major */
    jet p[3];
} arm_pose_jet;

void arm_pose_jet_at(const arm_model *model, const double u[3], double xi,
                     arm_pose_jet *pose);

/* The same with derivatives along udot only, to second order (see djet). */
typedef struct {
    djet R[9];
    djet p[3];
} arm_pose_djet;

void arm_pose_djet_at(const arm_model *model, const double u[3], const double udot[3],
                      double xi, arm_pose_djet *pose);

/*
 * Body Jacobian J (6x3, rows v then omega) with respect to u, and dJ[j] its
 * derivative with respect to u_j.
 */
typedef struct {
    double J[6][3];
    double dJ[3][6][3];
} arm_jacobian_jet;

void arm_body_jacobian_of(const arm_pose_jet *pose, arm_jacobian_jet *bj);

/* --- inertia.c --------------------------------------------------------- */

/* Integrals over xi of J^T Lambda J (and of its u-derivatives). */
typedef struct {
    double I_disc[3][3];        /* Lambda = diag(1,1,1, r^2/4, r^2/4, r^2/2) */
    double I_lateral[3][3];     /* Lambda = diag(1,1,0, 0,0,0): added mass */
    double dI_disc[3][3][3];    /* [j]: d/du_j */
    double dI_lateral[3][3][3];
} arm_inertia_integrals;

void arm_inertia_clear(arm_inertia_integrals *acc);
void arm_inertia_accumulate(const arm_model *model, const arm_jacobian_jet *bj,
                            double weight, int with_derivatives,
                            arm_inertia_integrals *acc);
/* M_u and dM_u/du_j from the integrals and the q-dependent mass coefficients. */
void arm_inertia_mass_matrix_u(const arm_model *model, const double u[3],
                               const arm_inertia_integrals *acc,
                               double M_u[3][3], double dM_u[3][3][3]);
/* Christoffel Coriolis matrix from dM: C_ij = sum_k Gamma_ijk qdot_k. */
void arm_coriolis_matrix(double dM[3][3][3], const double qdot[3], double C[3][3]);

/* Mass of the section and of the water in it [kg], affine in s. */
double arm_section_mass(const arm_params *p, double s);
double arm_section_mass_ds(const arm_params *p);
/* Coefficient of the added-mass quadratic form, 0 when not active. */
double arm_added_mass_coefficient(const arm_params *p, double s);
double arm_added_mass_coefficient_ds(const arm_params *p);

/* --- velocity_terms.c -------------------------------------------------- */

/*
 * The integrals the equation of motion needs at one state, with the Coriolis
 * terms already contracted with the velocity: C_u udot = Mdot udot -
 * 1/2 grad(udot^T M udot), from the pose's derivatives along udot only.
 */
typedef struct {
    double M_u[3][3];   /* upper triangle accumulated, mirrored at the end */
    double Cu[3];       /* C_u udot */
    double Ig, dIg[3];  /* int -g . p dxi and its u-gradient */
    double tau_u[3];    /* fluid forces in u */
} arm_velocity_integrals;

void arm_velocity_integrals_eval(const arm_model *model, const double u[3],
                                 const double udot[3], arm_velocity_integrals *acc);

/* --- potential.c ------------------------------------------------------- */

/* mu_gb(s) = m(s) - rho_env pi r^2 s: the effective mass of eq. (10). */
double arm_effective_mass(const arm_params *p, double s);
double arm_effective_mass_ds(const arm_params *p);
/* Adds weight * (-g . pos) and its u-gradient to Ig, dIg; dpos[3k + e] = d pos_e/du_k. */
void arm_gravity_accumulate(const arm_params *p, const double pos[3], const double *dpos,
                            double weight, double *Ig, double dIg[3]);
/* P_b and its u-gradient. */
double arm_bending_potential(const arm_params *p, const double u[3], double grad_u[3]);
/* Elastic energy of one actuator, the integral of F from 0 to l. */
double arm_elastic_potential(const arm_params *p, double l);

/* --- fluid.c ----------------------------------------------------------- */

/* Adds weight * J_v^T dF/dxi of drag + lift at one slice (u-coordinates). */
/* J is the body Jacobian, 6x3 row-major (arm_body_jacobian.J). */
void arm_fluid_slice_accumulate(const arm_params *p, double s, const double *J,
                                const double udot[3], double weight, double tau_u[3]);
/* Adds J_v(1)^T F_top of the top plate. */
void arm_fluid_top_accumulate(const arm_params *p, const double *J,
                              const double udot[3], double tau_u[3]);

/* --- linalg.c ---------------------------------------------------------- */

/* Matrices are row-major 3x3 (pass &X[0][0]): C99 cannot pass a double[3][3]
   to a const double[3][3] parameter. */

/* y = A^T x. */
void arm_mat3_transpose_apply(const double *A, const double x[3], double y[3]);
/* B = A^T X A. */
void arm_mat3_congruence(const double *A, const double *X, double *B);
/* The same for symmetric X, with B exactly symmetric. */
void arm_mat3_congruence_symmetric(const double *A, const double *X, double *B);
/* Solves S x = b for symmetric positive definite S; returns -1 if not SPD. */
int arm_mat3_solve_spd(const double *S, const double b[3], double x[3]);

#endif /* ARM_INTERNAL_H */
