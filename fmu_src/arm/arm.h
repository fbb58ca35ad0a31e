/*
 * arm.h -- dynamics of one variable-length continuum arm section.
 *
 * The model is docs/model.md (Godage et al., ROBIO 2011, made exact).
 * Joint space q = (l1, l2, l3) [m] are the actuator extensions; the
 * equation of motion is
 *
 *     M(q) qddot + C(q, qdot) qdot + D_F qdot + G(q) = tau_e + tau_D(q, qdot)
 *
 * This library knows nothing of FMI or of any ODE solver. Usage:
 *
 *     arm_params p;  arm_params_default(&p);   // Table I
 *     p.in_water = 1;
 *     char msg[512];
 *     arm_model model;
 *     if (arm_model_init(&model, &p, msg, sizeof msg) != 0) { puts(msg); ... }
 *     arm_qddot(&model, q, qdot, tau_e, qddot);
 *
 * An arm_model is a plain value (no pointers, no heap): copy it, embed it in
 * another struct, share it read-only between threads. Every evaluation
 * function takes it as const and uses only stack memory, so evaluations are
 * thread-safe and allocate nothing.
 *
 * Multi-section arms are chain.h: the pose functions here give a section's
 * slice frames in the section's own base frame, which the chain composes base
 * to tip; its mass matrix couples every section with those below it.
 */
#ifndef ARM_H
#define ARM_H

#include <stddef.h>

#include "param_rows.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    ARM_NQ = 3,        /* joint-space dimension: three actuators */
    ARM_MAX_QUAD = 64, /* largest accepted n_quad */
    ARM_MAX_MSF_ORDER = 16
};

typedef enum { ARM_KINEMATICS_EXACT = 0, ARM_KINEMATICS_MSF = 1 } arm_kinematics;
typedef enum { ARM_LIMIT_CONTINUOUS = 0, ARM_LIMIT_PAPER = 1 } arm_limit_law;

#include "arm_params_table.h"

/* Physical and numerical parameters: one field per row of ARM_PARAMS_TABLE
   (arm_params_table.h, which gives each its unit, default and range). */
typedef struct {
    ARM_PARAMS_TABLE(PROW_X_FIELD, ~)
} arm_params;

/* The rows of the table in order: ARM_PARAM_<field> is the index of field. */
enum { ARM_PARAMS_TABLE(PROW_X_INDEX, ARM_PARAM_) ARM_PARAMS_NROWS };

/* The rows of ARM_PARAMS_SECTION_TABLE (each section's own): rows 0..ARM_PARAMS_NSECTION-1. */
#define ARM_PARAMS_ONE_(...) +1
enum { ARM_PARAMS_NSECTION = 0 ARM_PARAMS_SECTION_TABLE(ARM_PARAMS_ONE_, ~) };
#undef ARM_PARAMS_ONE_

/* Name, offset, elements, type, bounds, unit, quantity and description of
   each field of arm_params, in table order. */
extern const prow arm_params_rows[ARM_PARAMS_NROWS];

/*
 * For bindings that mirror arm_params (a test compares the ctypes struct
 * with it): the name and byte offset of row k, or NULL past the last row;
 * *size is sizeof(arm_params).
 */
const char *arm_params_layout(int k, size_t *offset, size_t *size);

/* The table's defaults: Table I, in air, exact kinematics, continuous limit law. */
void arm_params_default(arm_params *p);

/*
 * Checks every field: the table's ranges, then the checks between fields.
 * Returns the number of problems (0: valid) and writes into msg one
 * "name = value: reason" line per problem (truncated to msg_size; msg may be
 * NULL).
 */
int arm_params_validate(const arm_params *p, char *msg, size_t msg_size);

/*
 * The same checks for section `section` (1-based) of an arm of several
 * sections whose per-section parameters (ARM_PARAMS_SECTION_TABLE) are
 * arrays: the lines name those "field[section]" ("l_max[2] = ...", "l_min[3]
 * = 0.05: must be < l_max[3] = 0.04"), the shared ones "field"; the shared
 * rows are checked only if `shared` (an arm checks them once). section 0 and
 * shared 1: exactly arm_params_validate.
 */
int arm_params_validate_section(const arm_params *p, int section, int shared, char *msg,
                                size_t msg_size);

/* Precomputed, immutable data for one parameter set. Treat as opaque. */
typedef struct {
    arm_params p;
    int n_quad;
    double xi[ARM_MAX_QUAD]; /* quadrature nodes on [0, 1] */
    double w[ARM_MAX_QUAD];  /* and weights */
    double A[3][3];          /* u = (s - L0, a, b) = A q */
    double B[3][3];          /* q = B u, the exact inverse of A */
    /* Scalar shape functions of y = xi^2 phi^2, as polynomials in msf mode:
       index 0 f1 (rotation), 1 f2 (rotation), 2 f1 (L0 part of p), 3 f1
       (extension part of p), 4 f2 (L0 part), 5 f2 (extension part). */
    int n_coef[6];
    double coef[6][ARM_MAX_MSF_ORDER + 1];
} arm_model;

/* Validates p and fills model. Returns 0, or the arm_params_validate count. */
int arm_model_init(arm_model *model, const arm_params *p, char *msg, size_t msg_size);

/* Curve parameters of docs/model.md section 1. theta is 0 when phi == 0. */
typedef struct {
    double s;     /* [m] neutral-axis length */
    double phi;   /* [rad] bending angle >= 0 */
    double theta; /* [rad] bending-plane angle in (-pi, pi] */
} arm_shape;

arm_shape arm_shape_of(const arm_model *model, const double q[ARM_NQ]);

/* Pose of the slice at xi in [0, 1]: R row-major 3x3, p [m]. */
void arm_pose(const arm_model *model, const double q[ARM_NQ], double xi, double R[9], double p[3]);

/*
 * Body Jacobian of the slice at xi, 6x3 row-major: rows (v, omega) of its
 * body twist per unit qdot (docs/model.md section 3).
 */
void arm_body_jacobian(const arm_model *model, const double q[ARM_NQ], double xi,
                       double J[6 * ARM_NQ]);

/* The terms of the equation of motion at one state. */
typedef struct {
    double M[ARM_NQ][ARM_NQ]; /* [kg] mass matrix (incl. added mass if on) */
    double C[ARM_NQ][ARM_NQ]; /* [kg/s] Coriolis matrix, Christoffel form */
    double Cqdot[ARM_NQ];     /* [N] C(q, qdot) qdot */
    double G[ARM_NQ];         /* [N] dP_gb/dq + dP_b/dq + F(q) */
    double F_elastic[ARM_NQ]; /* [N] the actuator elastic force F(q), part of G */
    double D_qdot[ARM_NQ];    /* [N] D_F qdot */
    double tau_D[ARM_NQ];     /* [N] fluid drag and lift (0 in air) */
} arm_terms;

/* Every term at (q, qdot). dM[k] = dM/dq_k, if dM is not NULL. */
void arm_eval_terms(const arm_model *model, const double q[ARM_NQ], const double qdot[ARM_NQ],
                    arm_terms *terms, double dM[ARM_NQ][ARM_NQ][ARM_NQ]);

/*
 * The acceleration: solves M qddot = tau_e + tau_D - C qdot - D_F qdot - G.
 * Returns 0, or -1 if M is not positive definite (qddot then NaN).
 */
int arm_qddot(const arm_model *model, const double q[ARM_NQ], const double qdot[ARM_NQ],
              const double tau_e[ARM_NQ], double qddot[ARM_NQ]);

/* Energies [J]: E_pot = P_gb + P_b + P_e, P_e the integral of F from 0. */
typedef struct {
    double E_kin;
    double E_pot;
    double P_gb, P_b, P_e;
} arm_energy;

arm_energy arm_energy_of(const arm_model *model, const double q[ARM_NQ], const double qdot[ARM_NQ]);

/* Actuator elastic force F_i(l_i) [N] of the chosen limit law. */
double arm_elastic_force(const arm_params *p, double l);

#ifdef __cplusplus
}
#endif

#endif /* ARM_H */
