/*
 * chain.h -- dynamics of an arm of N sections (docs/model.md section 10).
 *
 * Section j (0-based here: j = 0 at the base, n - 1 at the tip) is the
 * one-section model of arm.h with its own parameters, mounted on the top
 * plate of section j - 1. Joint space q has 3n entries, section by section:
 * q[3 j + i] is actuator i of section j. The equation of motion is
 *
 *     M(q) qddot + C(q, qdot) qdot + D_F qdot + G(q) = tau_e + tau_D + tau_tip
 *
 * with M dense (3n x 3n) and tau_tip = (d p_tip / dq)^T F_tip, the work of a
 * force F_tip [N] (components in the base frame) on the tip point of the last
 * section. Usage:
 *
 *     arm_params p[3];
 *     for (int j = 0; j < 3; j++) arm_params_default(&p[j]);
 *     p[0].k1 = 900.0;                       // per-section values may differ
 *     arm_chain chain;
 *     char msg[1024];
 *     if (arm_chain_init(&chain, 3, p, msg, sizeof msg) != 0) { puts(msg); ... }
 *     arm_chain_qddot(&chain, q, qdot, tau_e, F_tip, qddot);   // F_tip may be NULL
 *
 * An arm_chain is a plain value like arm_model (no pointers, no heap, no
 * globals): evaluations take it as const and use only stack memory.
 *
 * For n = 1, every function gives what the one-section function of arm.h
 * gives (it calls it): bit for bit when F_tip is zero.
 */
#ifndef ARM_CHAIN_H
#define ARM_CHAIN_H

#include "arm.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { ARM_MAX_SECTIONS = 8, ARM_CHAIN_MAX_NQ = 3 * ARM_MAX_SECTIONS };

typedef struct {
    int n;                               /* number of sections, 1..ARM_MAX_SECTIONS */
    arm_model section[ARM_MAX_SECTIONS]; /* section[0] at the base */
} arm_chain;

/*
 * Validates every section's parameters (each message line starts with
 * "section <j>: ", j counted from 1 as in docs/model.md) and that the
 * parameters shared by the whole arm are equal in every section: rho_w,
 * g_vec, in_water, C_n, C_f, C_top, added_mass, C_a, kinematics, msf_order,
 * limit_law, n_quad. The per-section ones are L0, r, l_min, l_max, m0, r_h,
 * k1, k2, K_b, d. Returns the number of problems (0: chain filled).
 */
int arm_chain_init(arm_chain *chain, int n, const arm_params params[], char *msg, size_t msg_size);

/* sizeof(arm_chain), sizeof(arm_model), sizeof(arm_chain_terms): for bindings that mirror
   the structs (the Python one checks its layout against these). */
void arm_chain_layout(size_t *chain, size_t *model, size_t *terms);

/* Curve parameters of section j (docs/model.md section 1), in its own base frame. */
arm_shape arm_chain_shape(const arm_chain *chain, const double q[], int j);

/* Pose of the slice at xi of section j in the base frame OXYZ: R row-major, p [m]. */
void arm_chain_pose(const arm_chain *chain, const double q[], int j, double xi, double R[9],
                    double p[3]);

/* The tip frame of the last section (p is p_tip). */
void arm_chain_tip_pose(const arm_chain *chain, const double q[], double R[9], double p[3]);

/*
 * Body Jacobian of the slice at xi of section j: 6 x 3n row-major, rows
 * (v, omega) of its body twist per unit qdot; the columns of sections above j
 * are zero.
 */
void arm_chain_body_jacobian(const arm_chain *chain, const double q[], int j, double xi,
                             double J[]);

/* d p_tip / dq, 3 x 3n row-major: the tip point's velocity in OXYZ per unit qdot. */
void arm_chain_tip_jacobian(const arm_chain *chain, const double q[], double Jp[]);

/* The terms of the equation of motion at one state; entries [0, 3n) are used. */
typedef struct {
    int nq;                                       /* 3n */
    double M[ARM_CHAIN_MAX_NQ][ARM_CHAIN_MAX_NQ]; /* [kg] */
    double C[ARM_CHAIN_MAX_NQ][ARM_CHAIN_MAX_NQ]; /* [kg/s] Christoffel form; see below */
    double Cqdot[ARM_CHAIN_MAX_NQ];               /* [N] C(q, qdot) qdot */
    double G[ARM_CHAIN_MAX_NQ];                   /* [N] gravity, buoyancy, bending, elastic */
    double F_elastic[ARM_CHAIN_MAX_NQ];           /* [N] the actuators' elastic force, in G */
    double D_qdot[ARM_CHAIN_MAX_NQ];              /* [N] D_F qdot */
    double tau_D[ARM_CHAIN_MAX_NQ];               /* [N] fluid drag and lift */
    double tau_tip[ARM_CHAIN_MAX_NQ];             /* [N] (d p_tip/dq)^T F_tip */
} arm_chain_terms;

/*
 * Every term at (q, qdot), F_tip (NULL: zero). The Coriolis matrix C is made
 * of dM: it is filled only when dM is not NULL (else zero). dM, if not NULL,
 * receives dM/dq_k at dM[(k * nq + a) * nq + b] (nq^3 doubles).
 */
void arm_chain_eval_terms(const arm_chain *chain, const double q[], const double qdot[],
                          const double F_tip[3], arm_chain_terms *terms, double dM[]);

/*
 * The acceleration: solves M qddot = tau_e + tau_D + tau_tip - C qdot - D_F qdot - G.
 * F_tip may be NULL (zero). Returns 0, or -1 if M is not positive definite
 * (qddot then NaN).
 */
int arm_chain_qddot(const arm_chain *chain, const double q[], const double qdot[],
                    const double tau_e[], const double F_tip[3], double qddot[]);

/* Energies [J], summed over the sections (docs/model.md section 10). */
arm_energy arm_chain_energy(const arm_chain *chain, const double q[], const double qdot[]);

/*
 * The evaluations behind the functions above, for tests and benchmarks:
 *   ONE_SECTION  n = 1 only: the functions of arm.h;
 *   RECURSIVE    exact kinematics only: twists base to tip, forces tip to
 *                base, composite inertias for M (O(n) work per slice);
 *   GENERAL      both kinematics: every slice's full body Jacobian, the
 *                definitions of docs/model.md section 10 read literally.
 * AUTO picks ONE_SECTION for n = 1, else RECURSIVE in exact and GENERAL in
 * msf kinematics. The _by functions return -2 for a method that does not
 * apply (eval_terms knows ONE_SECTION and GENERAL).
 */
typedef enum {
    ARM_CHAIN_AUTO = 0,
    ARM_CHAIN_ONE_SECTION = 1,
    ARM_CHAIN_RECURSIVE = 2,
    ARM_CHAIN_GENERAL = 3
} arm_chain_method;

int arm_chain_qddot_by(const arm_chain *chain, arm_chain_method method, const double q[],
                       const double qdot[], const double tau_e[], const double F_tip[3],
                       double qddot[]);
int arm_chain_eval_terms_by(const arm_chain *chain, arm_chain_method method, const double q[],
                            const double qdot[], const double F_tip[3], arm_chain_terms *terms,
                            double dM[]);
int arm_chain_energy_by(const arm_chain *chain, arm_chain_method method, const double q[],
                        const double qdot[], arm_energy *energy);

#ifdef __cplusplus
}
#endif

#endif /* ARM_CHAIN_H */
