/*
 * variables.h -- the one table of the ContinuumArm FMU's variables.
 *
 * Everything else is derived from ARM_FMU_VARIABLES: the value reference
 * enum (a variable's value reference is its row number), the getters and
 * setters (vars.c), and modelDescription.xml (gen_model_description.c, whose
 * output a test compares with the canonical copy at the repository's top).
 *
 * Columns: X(ID, name, type, causality, variability, initial, unit, start,
 *            description)
 *   type        R Real, I Integer, B Boolean
 *   causality   IN input, OUT output, PAR parameter
 *   variability CONT continuous, DISC discrete, FIXED fixed
 *   initial     EXACT, CALC calculated, NONE (inputs: no attribute)
 *   unit        a name from the UnitDefinitions, or "" (none)
 *   start       an expression; `dp` is the arm_params of arm_params_default()
 *               in scope wherever the table is expanded (ignored for CALC)
 */
#ifndef ARM_FMU_VARIABLES_H
#define ARM_FMU_VARIABLES_H

#define ARM_FMU_GUID "{3f1c8a52-6b0e-4c8e-9a51-c0a7a1e5d201}"
#define ARM_FMU_MODEL_NAME "ContinuumArm"

/* Solver defaults (the physical defaults come from arm_params_default). */
#define ARM_FMU_DEFAULT_RTOL 1e-6
#define ARM_FMU_DEFAULT_ATOL 1e-8
#define ARM_FMU_DEFAULT_RK4_SUBSTEPS 10

#define ARM_FMU_VARIABLES(X)                                                                   \
    X(TAU_E_1, "tau_e[1]", R, IN, CONT, NONE, "N", 0.0, "force of actuator 1 (pressure force)") \
    X(TAU_E_2, "tau_e[2]", R, IN, CONT, NONE, "N", 0.0, "force of actuator 2 (pressure force)") \
    X(TAU_E_3, "tau_e[3]", R, IN, CONT, NONE, "N", 0.0, "force of actuator 3 (pressure force)") \
    X(L_1, "l[1]", R, OUT, CONT, CALC, "m", 0.0, "extension of actuator 1")                  \
    X(L_2, "l[2]", R, OUT, CONT, CALC, "m", 0.0, "extension of actuator 2")                  \
    X(L_3, "l[3]", R, OUT, CONT, CALC, "m", 0.0, "extension of actuator 3")                  \
    X(LDOT_1, "ldot[1]", R, OUT, CONT, CALC, "m/s", 0.0, "extension rate of actuator 1")     \
    X(LDOT_2, "ldot[2]", R, OUT, CONT, CALC, "m/s", 0.0, "extension rate of actuator 2")     \
    X(LDOT_3, "ldot[3]", R, OUT, CONT, CALC, "m/s", 0.0, "extension rate of actuator 3")     \
    X(PHI, "phi", R, OUT, CONT, CALC, "rad", 0.0, "bending angle (>= 0)")                    \
    X(THETA, "theta", R, OUT, CONT, CALC, "rad", 0.0, "bending-plane angle (0 when straight)") \
    X(S, "s", R, OUT, CONT, CALC, "m", 0.0, "neutral-axis length")                           \
    X(P_TIP_1, "p_tip[1]", R, OUT, CONT, CALC, "m", 0.0, "tip position x (base frame)")      \
    X(P_TIP_2, "p_tip[2]", R, OUT, CONT, CALC, "m", 0.0, "tip position y (base frame)")      \
    X(P_TIP_3, "p_tip[3]", R, OUT, CONT, CALC, "m", 0.0, "tip position z (base frame)")      \
    X(E_KIN, "E_kin", R, OUT, CONT, CALC, "J", 0.0, "kinetic energy")                        \
    X(E_POT, "E_pot", R, OUT, CONT, CALC, "J", 0.0,                                          \
      "potential energy: gravity and buoyancy, bending, elastic")                            \
    X(N_STEPS, "n_steps", I, OUT, DISC, CALC, "", 0,                                         \
      "solver statistics: internal steps since initialisation")                              \
    X(N_RHS, "n_rhs_evals", I, OUT, DISC, CALC, "", 0,                                       \
      "solver statistics: right-hand-side evaluations (incl. difference-quotient Jacobians)") \
    X(N_JAC, "n_jac_evals", I, OUT, DISC, CALC, "", 0,                                       \
      "solver statistics: Jacobian evaluations")                                             \
    X(N_ERR_FAILS, "n_err_test_fails", I, OUT, DISC, CALC, "", 0,                            \
      "solver statistics: local error test failures")                                        \
    X(N_RESTARTS, "n_restarts", I, OUT, DISC, CALC, "", 0,                                   \
      "solver statistics: solver restarts (changed input, limit event, state set)")          \
    X(N_ROOTS, "n_limit_events", I, OUT, DISC, CALC, "", 0,                                  \
      "solver statistics: limit crossings located by rootfinding")                           \
    X(L0, "L0", R, PAR, FIXED, EXACT, "m", dp.L0, "actuator length at l = 0")                \
    X(R_PITCH, "r", R, PAR, FIXED, EXACT, "m", dp.r, "actuator pitch radius")                \
    X(L_MIN, "l_min", R, PAR, FIXED, EXACT, "m", dp.l_min, "lower mechanical limit of l[i]") \
    X(L_MAX, "l_max", R, PAR, FIXED, EXACT, "m", dp.l_max, "upper mechanical limit of l[i]") \
    X(M0, "m0", R, PAR, FIXED, EXACT, "kg", dp.m0, "construction mass")                      \
    X(R_H, "r_h", R, PAR, FIXED, EXACT, "m", dp.r_h, "actuator bore radius")                 \
    X(K1, "k1", R, PAR, FIXED, EXACT, "N/m", dp.k1, "actuator stiffness inside the limits")  \
    X(K2, "k2", R, PAR, FIXED, EXACT, "N/m", dp.k2, "actuator stiffness beyond the limits")  \
    X(K_B, "K_b", R, PAR, FIXED, EXACT, "N.m/rad", dp.K_b, "bending stiffness")              \
    X(D, "d", R, PAR, FIXED, EXACT, "N.s/m", dp.d, "joint-space damping")                    \
    X(RHO_W, "rho_w", R, PAR, FIXED, EXACT, "kg/m3", dp.rho_w, "density of water")           \
    X(G_VEC_1, "g_vec[1]", R, PAR, FIXED, EXACT, "m/s2", dp.g_vec[0], "gravity x")           \
    X(G_VEC_2, "g_vec[2]", R, PAR, FIXED, EXACT, "m/s2", dp.g_vec[1], "gravity y")           \
    X(G_VEC_3, "g_vec[3]", R, PAR, FIXED, EXACT, "m/s2", dp.g_vec[2], "gravity z")           \
    X(IN_WATER, "in_water", B, PAR, FIXED, EXACT, "", dp.in_water,                           \
      "in water: buoyancy, drag and lift")                                                   \
    X(C_N, "C_n", R, PAR, FIXED, EXACT, "", dp.C_n, "normal (cross-flow) drag coefficient")  \
    X(C_F, "C_f", R, PAR, FIXED, EXACT, "", dp.C_f, "skin-friction coefficient")             \
    X(C_TOP, "C_top", R, PAR, FIXED, EXACT, "", dp.C_top, "drag coefficient of the top plate") \
    X(ADDED_MASS, "added_mass", B, PAR, FIXED, EXACT, "", dp.added_mass,                     \
      "added mass of the entrained water (in water only)")                                   \
    X(C_A, "C_a", R, PAR, FIXED, EXACT, "", dp.C_a, "added-mass coefficient")                \
    X(KINEMATICS, "kinematics", I, PAR, FIXED, EXACT, "", dp.kinematics,                     \
      "kinematics: 0 exact, 1 msf (modal Taylor form)")                                      \
    X(MSF_ORDER, "msf_order", I, PAR, FIXED, EXACT, "", dp.msf_order,                        \
      "total Taylor degree of the msf form")                                                 \
    X(LIMIT_LAW, "limit_law", I, PAR, FIXED, EXACT, "", dp.limit_law,                        \
      "elastic law at the limits: 0 continuous, 1 paper")                                    \
    X(N_QUAD, "n_quad", I, PAR, FIXED, EXACT, "", dp.n_quad,                                 \
      "Gauss-Legendre nodes along the backbone")                                             \
    X(L_START_1, "l_start[1]", R, PAR, FIXED, EXACT, "m", 0.0, "initial l[1]")               \
    X(L_START_2, "l_start[2]", R, PAR, FIXED, EXACT, "m", 0.0, "initial l[2]")               \
    X(L_START_3, "l_start[3]", R, PAR, FIXED, EXACT, "m", 0.0, "initial l[3]")               \
    X(LDOT_START_1, "ldot_start[1]", R, PAR, FIXED, EXACT, "m/s", 0.0, "initial ldot[1]")    \
    X(LDOT_START_2, "ldot_start[2]", R, PAR, FIXED, EXACT, "m/s", 0.0, "initial ldot[2]")    \
    X(LDOT_START_3, "ldot_start[3]", R, PAR, FIXED, EXACT, "m/s", 0.0, "initial ldot[3]")    \
    X(SOLVER, "solver", I, PAR, FIXED, EXACT, "", 0,                                         \
      "integrator: 0 CVODE BDF, 1 CVODE Adams, 2 fixed-step RK4")                            \
    X(RTOL, "rtol", R, PAR, FIXED, EXACT, "", ARM_FMU_DEFAULT_RTOL,                          \
      "relative tolerance (fmi2SetupExperiment's tolerance overrides it when defined)")      \
    X(ATOL, "atol", R, PAR, FIXED, EXACT, "", ARM_FMU_DEFAULT_ATOL,                          \
      "absolute tolerance of every state (m and m/s)")                                       \
    X(H_MAX, "h_max", R, PAR, FIXED, EXACT, "s", 0.0, "largest internal step (0: no limit)") \
    X(RK4_SUBSTEPS, "rk4_substeps", I, PAR, FIXED, EXACT, "", ARM_FMU_DEFAULT_RK4_SUBSTEPS,  \
      "RK4 steps per communication step (solver 2)")                                         \
    X(LIMIT_EVENTS, "limit_events", B, PAR, FIXED, EXACT, "", 1,                             \
      "locate limit crossings by rootfinding and restart the solver there (CVODE)")          \
    X(OVERSTEP, "overstep", B, PAR, FIXED, EXACT, "", 0,                                     \
      "CVODE may step past communication points and interpolate while the input is "         \
      "unchanged (off: it stops at each communication point)")

typedef enum {
#define ARM_FMU_X_ENUM(id, name, type, caus, var, init, unit, start, desc) VR_##id,
    ARM_FMU_VARIABLES(ARM_FMU_X_ENUM)
#undef ARM_FMU_X_ENUM
    VR_COUNT
} arm_fmu_vr;

typedef enum { ARM_FMU_R, ARM_FMU_I, ARM_FMU_B } arm_fmu_type;
typedef enum { ARM_FMU_IN, ARM_FMU_OUT, ARM_FMU_PAR } arm_fmu_causality;
typedef enum { ARM_FMU_CONT, ARM_FMU_DISC, ARM_FMU_FIXED } arm_fmu_variability;
typedef enum { ARM_FMU_NONE, ARM_FMU_EXACT, ARM_FMU_CALC } arm_fmu_initial;

/* One row of the table, for code that iterates over it. */
typedef struct {
    const char *name;
    arm_fmu_type type;
    arm_fmu_causality causality;
    arm_fmu_variability variability;
    arm_fmu_initial initial;
    const char *unit;
    const char *description;
} arm_fmu_var_info;

/* The rows, indexed by value reference. */
extern const arm_fmu_var_info arm_fmu_vars[VR_COUNT];

/* Writes the start values of every variable (as doubles) into v[VR_COUNT]. */
void arm_fmu_start_values(double v[VR_COUNT]);

#endif /* ARM_FMU_VARIABLES_H */
