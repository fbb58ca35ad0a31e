/*
 * variables.h -- the one table of the ContinuumArm FMU's variables.
 *
 * Everything else is derived from ARM_FMU_VARIABLES: the value references
 * (consecutive in table order, from 0), the rows that the getters and
 * setters work through (vars.c, fmu_src/common/fmu_vars.c), the start
 * values, the checks of the FMU's own parameters, modelDescription.xml and
 * the documentation's variable table (gen_model_description.c).
 *
 * The physical parameters are not repeated here: ARM_FMU_PHYSICAL expands
 * the core's table (fmu_src/arm/arm_params_table.h), one parameter per
 * field of arm_params, with its default as start value.
 *
 * Columns (fmu_src/common/fmu_vars.h):
 *   X(ID, name, count, type, role, start, lo, hi, unit, quantity, description)
 * VR_<ID> is the value reference of the first element. In `start`, i is
 * the element index and dp the arm_params of arm_params_default().
 */
#ifndef ARM_FMU_VARIABLES_H
#define ARM_FMU_VARIABLES_H

#include "arm.h"
#include "fmu_vars.h"
#include "integrator.h"

#define ARM_FMU_GUID       "{3f1c8a52-6b0e-4c8e-9a51-c0a7a1e5d201}"
#define ARM_FMU_MODEL_NAME "ContinuumArm"

/* Inputs and outputs. */
#define ARM_FMU_IO(X)                                                                              \
    X(TAU_E, "tau_e", ARM_NQ, REAL, INPUT, 0.0, UNBOUNDED, UNBOUNDED, "N", "Force",                \
      "force of each actuator (pressure force)")                                                   \
    X(L, "l", ARM_NQ, REAL, OUTPUT, 0.0, UNBOUNDED, UNBOUNDED, "m", "Length",                      \
      "extension of each actuator")                                                                \
    X(LDOT, "ldot", ARM_NQ, REAL, OUTPUT, 0.0, UNBOUNDED, UNBOUNDED, "m/s", "Velocity",            \
      "extension rate of each actuator")                                                           \
    X(PHI, "phi", 1, REAL, OUTPUT, 0.0, UNBOUNDED, UNBOUNDED, "rad", "Angle",                      \
      "bending angle (>= 0)")                                                                      \
    X(THETA, "theta", 1, REAL, OUTPUT, 0.0, UNBOUNDED, UNBOUNDED, "rad", "Angle",                  \
      "bending-plane angle (0 when straight)")                                                     \
    X(S, "s", 1, REAL, OUTPUT, 0.0, UNBOUNDED, UNBOUNDED, "m", "Length", "neutral-axis length")    \
    X(P_TIP, "p_tip", 3, REAL, OUTPUT, 0.0, UNBOUNDED, UNBOUNDED, "m", "Length",                   \
      "tip position (base frame: x, y, z)")                                                        \
    X(E_KIN, "E_kin", 1, REAL, OUTPUT, 0.0, UNBOUNDED, UNBOUNDED, "J", "Energy", "kinetic energy") \
    X(E_POT, "E_pot", 1, REAL, OUTPUT, 0.0, UNBOUNDED, UNBOUNDED, "J", "Energy",                   \
      "potential energy: gravity and buoyancy, bending, elastic")                                  \
    X(N_STEPS, "n_steps", 1, INT, OUTPUT_DISCRETE, 0, UNBOUNDED, UNBOUNDED, "", "",                \
      "solver statistics: internal steps since initialisation")                                    \
    X(N_RHS, "n_rhs_evals", 1, INT, OUTPUT_DISCRETE, 0, UNBOUNDED, UNBOUNDED, "", "",              \
      "solver statistics: right-hand-side evaluations (incl. difference-quotient Jacobians)")      \
    X(N_JAC, "n_jac_evals", 1, INT, OUTPUT_DISCRETE, 0, UNBOUNDED, UNBOUNDED, "", "",              \
      "solver statistics: Jacobian evaluations")                                                   \
    X(N_ERR_FAILS, "n_err_test_fails", 1, INT, OUTPUT_DISCRETE, 0, UNBOUNDED, UNBOUNDED, "", "",   \
      "solver statistics: local error test failures")                                              \
    X(N_RESTARTS, "n_restarts", 1, INT, OUTPUT_DISCRETE, 0, UNBOUNDED, UNBOUNDED, "", "",          \
      "solver statistics: solver restarts (changed input, limit event, state set)")                \
    X(N_ROOTS, "n_limit_events", 1, INT, OUTPUT_DISCRETE, 0, UNBOUNDED, UNBOUNDED, "", "",         \
      "solver statistics: limit crossings located by rootfinding")

/* The core's parameters, one per row of ARM_PARAMS_TABLE. */
#define ARM_FMU_FROM_CORE_(X, field, dims, type, def, lo, hi, unit, quantity, desc) \
    X(field, #field, PROW_COUNT(arm_params, field, type), type, PARAMETER,          \
      PROW_ELEM(&dp, field, type, i), lo, hi, unit, quantity, desc)
#define ARM_FMU_PHYSICAL(X) ARM_PARAMS_TABLE(ARM_FMU_FROM_CORE_, X)

/* The FMU's own parameters: the start state and the solver. */
#define ARM_FMU_SETTINGS(X)                                                                     \
    X(L_START, "l_start", ARM_NQ, REAL, PARAMETER, 0.0, UNBOUNDED, UNBOUNDED, "m", "Length",    \
      "initial l")                                                                              \
    X(LDOT_START, "ldot_start", ARM_NQ, REAL, PARAMETER, 0.0, UNBOUNDED, UNBOUNDED, "m/s",      \
      "Velocity", "initial ldot")                                                               \
    X(SOLVER, "solver", 1, ENUM("CVODE BDF|CVODE Adams|RK4"), PARAMETER, ARM_SOLVER_BDF, GE(0), \
      LE(2), "", "", "integrator: 0 CVODE BDF, 1 CVODE Adams, 2 fixed-step RK4")                \
    X(RTOL, "rtol", 1, REAL, PARAMETER, 1e-6, GT(0), LT(1), "", "",                             \
      "relative tolerance (fmi2SetupExperiment's tolerance overrides it when defined)")         \
    X(ATOL, "atol", 1, REAL, PARAMETER, 1e-8, GT(0), UNBOUNDED, "", "",                         \
      "absolute tolerance of every state (m and m/s)")                                          \
    X(H_MAX, "h_max", 1, REAL, PARAMETER, 0.0, GE(0), UNBOUNDED, "s", "Time",                   \
      "largest internal step (0: no limit)")                                                    \
    X(RK4_SUBSTEPS, "rk4_substeps", 1, INT, PARAMETER, 10, GE(1), LE(1000000), "", "",          \
      "RK4 steps per communication step (solver 2)")                                            \
    X(LIMIT_EVENTS, "limit_events", 1, BOOL, PARAMETER, 1, UNBOUNDED, UNBOUNDED, "", "",        \
      "locate limit crossings by rootfinding and restart the solver there (CVODE)")             \
    X(OVERSTEP, "overstep", 1, BOOL, PARAMETER, 0, UNBOUNDED, UNBOUNDED, "", "",                \
      "CVODE may step past communication points and interpolate while the input is "            \
      "unchanged (off: it stops at each communication point)")

#define ARM_FMU_VARIABLES(X) ARM_FMU_IO(X) ARM_FMU_PHYSICAL(X) ARM_FMU_SETTINGS(X)

/* Value references: VR_<ID> for the first element of each row. */
typedef enum {
#define ARM_FMU_VR_(id, name, count, ...) FMU_VR_ENUM(VR_, id, count)
    ARM_FMU_VARIABLES(ARM_FMU_VR_)
#undef ARM_FMU_VR_
        VR_COUNT
} arm_fmu_vr;

/* Row indices: ARM_FMU_ROW_<ID>. */
enum {
#define ARM_FMU_ROW_INDEX_(id, ...) ARM_FMU_ROW_##id,
    ARM_FMU_VARIABLES(ARM_FMU_ROW_INDEX_)
#undef ARM_FMU_ROW_INDEX_
        ARM_FMU_NROWS
};

/* The rows, in value-reference order, and the table the getters use. */
extern const fmu_var arm_fmu_vars[ARM_FMU_NROWS];
extern const fmu_var_table arm_fmu_table;

/* Writes the start values of every variable (as doubles) into v[VR_COUNT]. */
void arm_fmu_start_values(double v[VR_COUNT]);

#endif /* ARM_FMU_VARIABLES_H */
