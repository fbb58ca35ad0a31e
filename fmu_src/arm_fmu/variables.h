/*
 * variables.h -- the one table of the ContinuumArm FMU's variables.
 *
 * Everything else is derived from ARM_FMU_VARIABLES: the value references
 * (consecutive in table order, from 0), the rows that the getters and
 * setters work through (vars.c, fmu_src/common/fmu_vars.c), the start
 * values, the checks of the FMU's own parameters, modelDescription.xml and
 * the documentation's variable table (gen_model_description.c).
 *
 * The physical parameters are not repeated here: the core's table
 * (fmu_src/arm/arm_params_table.h) is expanded inside this one, one
 * parameter per field of arm_params, with its default as start value (each
 * per-section parameter an array of ARM_FMU_NSEC elements, section 1 first;
 * a scalar in the one-section FMU); and
 * the solver statistics are one row each of ARM_FMU_STATS (outputs.c and
 * state.c copy the fields of arm_integ_stats by that list).
 *
 * Columns (fmu_src/common/fmu_vars.h):
 *   X(ctx, ID, name, count, type, role, start, lo, hi, unit, quantity, description)
 * VR_<ID> is the value reference of the first element; in `start`, i is
 * the element index.
 */
#ifndef ARM_FMU_VARIABLES_H
#define ARM_FMU_VARIABLES_H

#include "arm.h"
#include "arm_fmu_sections.h"
#include "fmu_vars.h"
#include "integrator.h"

/* The solver statistics: one Integer per field of arm_integ_stats, X(ctx, ID,
   name, field, description); causality local (readable, not signals to
   connect: an importer that reads every output as a Real, cofmupy, skips them). */
#define ARM_FMU_STATS(X, ctx)                                                            \
    X(ctx, N_STEPS, "n_steps", steps, "internal steps since initialisation")             \
    X(ctx, N_RHS, "n_rhs_evals", rhs_evals,                                              \
      "right-hand-side evaluations (incl. difference-quotient Jacobians)")               \
    X(ctx, N_JAC, "n_jac_evals", jac_evals, "Jacobian evaluations")                      \
    X(ctx, N_ERR_FAILS, "n_err_test_fails", err_test_fails, "local error test failures") \
    X(ctx, N_RESTARTS, "n_restarts", restarts,                                           \
      "solver restarts (changed input, limit event, state set)")                         \
    X(ctx, N_ROOTS, "n_limit_events", roots, "limit crossings located by rootfinding")
#define ARM_FMU_STAT_VAR_(X_ctx, id, name, field, desc)                              \
    FMU_X_CALL(X_ctx, id, name, 1, INT, LOCAL_DISCRETE, 0, GE(0), UNBOUNDED, "", "", \
               "solver statistics: " desc)

/* Descriptions that say more in an FMU of several sections. */
#if ARM_FMU_NSEC == 1
#define ARM_FMU_PER_SECTION(desc) desc
#define ARM_FMU_TIP_DESC          "tip position (base frame: x, y, z)"
#define ARM_FMU_END_DESC          "centre of the end plate (base frame: x, y, z; equals p_tip)"
#else
#define ARM_FMU_PER_SECTION(desc) desc " (one per section, section 1 at the base)"
#define ARM_FMU_TIP_DESC          "tip position of the last section (base frame: x, y, z)"
#define ARM_FMU_END_DESC                                                     \
    "centre of each section's end plate (base frame: x, y, z; section j at " \
    "3 (j - 1) + 1 .. 3 j; the last one equals p_tip)"
#endif

/* Inputs and outputs (actuator i of section j is element 3 (j - 1) + i). An
   output's bounds are what physics gives (the state check keeps every actuator
   length L0 + l[i] > 0, so s > 0), written into modelDescription.xml as min,
   never checked. */
#define ARM_FMU_IO(X, ctx)                                                                         \
    FMU_X_REAL_IO(X, ctx, INPUT, TAU_E, "tau_e", ARM_FMU_NQ, "N", "Force",                         \
                  "force of each actuator (pressure force)")                                       \
    FMU_X_REAL_IO(X, ctx, OUTPUT, L, "l", ARM_FMU_NQ, "m", "Length", "extension of each actuator") \
    FMU_X_REAL_IO(X, ctx, OUTPUT, LDOT, "ldot", ARM_FMU_NQ, "m/s", "Velocity",                     \
                  "extension rate of each actuator")                                               \
    X(ctx, PHI, "phi", ARM_FMU_NSEC, REAL, OUTPUT, 0.0, GE(0), UNBOUNDED, "rad", "Angle",          \
      ARM_FMU_PER_SECTION("bending angle (>= 0)"))                                                 \
    FMU_X_REAL_IO(X, ctx, OUTPUT, THETA, "theta", ARM_FMU_NSEC, "rad", "Angle",                    \
                  ARM_FMU_PER_SECTION("bending-plane angle (0 when straight)"))                    \
    X(ctx, S, "s", ARM_FMU_NSEC, REAL, OUTPUT, 0.0, GT(0), UNBOUNDED, "m", "Length",               \
      ARM_FMU_PER_SECTION("neutral-axis length"))                                                  \
    FMU_X_REAL_IO(X, ctx, OUTPUT, P_TIP, "p_tip", 3, "m", "Length", ARM_FMU_TIP_DESC)              \
    X(ctx, E_KIN, "E_kin", 1, REAL, OUTPUT, 0.0, GE(0), UNBOUNDED, "J", "Energy",                  \
      "kinetic energy")                                                                            \
    FMU_X_REAL_IO(X, ctx, OUTPUT, E_POT, "E_pot", 1, "J", "Energy",                                \
                  "potential energy: gravity and buoyancy, bending, elastic")                      \
    ARM_FMU_STATS(ARM_FMU_STAT_VAR_, (X, ctx))

/* The FMU's own parameters: the start state and the solver. */
#define ARM_FMU_SETTINGS(X, ctx)                                                              \
    X(ctx, L_START, "l_start", ARM_FMU_NQ, REAL, PARAMETER, 0.0, UNBOUNDED, UNBOUNDED, "m",   \
      "Length", "initial l")                                                                  \
    X(ctx, LDOT_START, "ldot_start", ARM_FMU_NQ, REAL, PARAMETER, 0.0, UNBOUNDED, UNBOUNDED,  \
      "m/s", "Velocity", "initial ldot")                                                      \
    X(ctx, SOLVER, "solver", 1, ENUM("CVODE BDF|CVODE Adams|RK4"), PARAMETER, ARM_SOLVER_BDF, \
      GE(0), LE(2), "", "", "integrator: 0 CVODE BDF, 1 CVODE Adams, 2 fixed-step RK4")       \
    X(ctx, RTOL, "rtol", 1, REAL, PARAMETER, 1e-6, GT(0), LT(1), "", "",                      \
      "relative tolerance (fmi2SetupExperiment's tolerance overrides it when defined)")       \
    X(ctx, ATOL, "atol", 1, REAL, PARAMETER, 1e-8, GT(0), UNBOUNDED, "", "",                  \
      "absolute tolerance of every state (m and m/s)")                                        \
    X(ctx, H_MAX, "h_max", 1, REAL, PARAMETER, 0.0, GE(0), UNBOUNDED, "s", "Time",            \
      "largest internal step (0: no limit)")                                                  \
    X(ctx, RK4_SUBSTEPS, "rk4_substeps", 1, INT, PARAMETER, 10, GE(1), LE(1000000), "", "",   \
      "RK4 steps per communication step (solver 2)")                                          \
    X(ctx, LIMIT_EVENTS, "limit_events", 1, BOOL, PARAMETER, 1, UNBOUNDED, UNBOUNDED, "", "", \
      "locate limit crossings by rootfinding and restart the solver there (CVODE)")           \
    X(ctx, OVERSTEP, "overstep", 1, BOOL, PARAMETER, 1, UNBOUNDED, UNBOUNDED, "", "",         \
      "CVODE may step past communication points and interpolate while the input is "          \
      "unchanged (off: it stops at each communication point)")

/* The external load: optional inputs, zero unless set. Last in the table, so
   that it kept every other variable's value reference when it was added. */
#define ARM_FMU_LOADS(X, ctx)                                                  \
    FMU_X_REAL_IO(X, ctx, INPUT, F_TIP, "F_tip", 3, "N", "Force",              \
                  "external force on the tip point of the last section (base " \
                  "frame: x, y, z; generalised force (d p_tip/d l)^T F_tip)")

/* Model exchange: the derivative of the state ldot (the states are l and
   ldot, der(l) = ldot; fmi2_arm_me.c). Last, so that every other value
   reference stays as it was. */
#define ARM_FMU_ME_VARS(X, ctx)                                                        \
    X(ctx, LDDOT, "lddot", ARM_FMU_NQ, REAL, LOCAL, 0.0, UNBOUNDED, UNBOUNDED, "m/s2", \
      "Acceleration",                                                                  \
      "extension acceleration of each actuator (der(ldot)) at the current "            \
      "state and input")

/* The shape outputs (docs/model.md section 11): the centre of each section's
   end plate. Last, so that every other value reference stays as it was. */
#define ARM_FMU_SHAPE_OUTPUTS(X, ctx) \
    FMU_X_REAL_IO(X, ctx, OUTPUT, P_END, "p_end", 3 * ARM_FMU_NSEC, "m", "Length", ARM_FMU_END_DESC)

/* A per-section row of the core's table (ARM_PARAMS_SECTION_TABLE) as an
   array parameter of ARM_FMU_NSEC elements, every element the default. */
#define ARM_FMU_SECTION_PARAM(X_ctx, field, dims, type, def, lo, hi, unit, quantity, desc)         \
    FMU_X_CALL(X_ctx, field, #field, ARM_FMU_NSEC, type, PARAMETER, (def), lo, hi, unit, quantity, \
               ARM_FMU_PER_SECTION(desc))

/* Inputs and outputs, the core's parameters (one per row of
   ARM_PARAMS_TABLE: the per-section ones first), the FMU's own parameters,
   the external load, model exchange's locals, the shape outputs. */
#define ARM_FMU_VARIABLES(X, ctx)                              \
    ARM_FMU_IO(X, ctx)                                         \
    ARM_PARAMS_SECTION_TABLE(ARM_FMU_SECTION_PARAM, (X, ctx))  \
    ARM_PARAMS_SHARED_TABLE(FMU_X_PARAM, (X, ctx, arm_params)) \
    ARM_FMU_SETTINGS(X, ctx)                                   \
    ARM_FMU_LOADS(X, ctx) ARM_FMU_ME_VARS(X, ctx) ARM_FMU_SHAPE_OUTPUTS(X, ctx)

/* Value references: VR_<ID> for the first element of each row. */
typedef enum { ARM_FMU_VARIABLES(FMU_X_VR, VR_) VR_COUNT } arm_fmu_vr;

/* Row indices: ARM_FMU_ROW_<ID>. */
enum { ARM_FMU_VARIABLES(FMU_X_INDEX, ARM_FMU_ROW_) ARM_FMU_NROWS };

/* The rows, in value-reference order, and the table the getters use. */
extern const fmu_var arm_fmu_vars[ARM_FMU_NROWS];
extern const fmu_var_table arm_fmu_table;

/* The rows of ARM_FMU_SETTINGS (start state and solver), and their number. */
#define ARM_FMU_ONE_(...) +1
enum { ARM_FMU_N_SETTINGS = 0 ARM_FMU_SETTINGS(ARM_FMU_ONE_, ~) };
#undef ARM_FMU_ONE_
extern const int arm_fmu_setting_rows[ARM_FMU_N_SETTINGS];

/* Writes the start values of every variable (as doubles) into v[VR_COUNT]. */
void arm_fmu_start_values(double v[VR_COUNT]);

/* The value reference of input k of the integrator's input vector: tau_e[k + 1]
   for k < ARM_FMU_NQ, then F_tip[k - ARM_FMU_NQ + 1]; and back (-1: not a Real input). */
fmi2ValueReference arm_fmu_input_vr(int k);
int arm_fmu_input_index(fmi2ValueReference vr);

#endif /* ARM_FMU_VARIABLES_H */
