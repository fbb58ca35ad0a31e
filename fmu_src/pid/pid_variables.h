/*
 * pid_variables.h -- the one table of the JointPID FMU's variables, in the
 * form of the ContinuumArm's (fmu_src/arm_fmu/variables.h): the value
 * references (consecutive in table order, from 1), the rows that getters and
 * setters work through (fmu_src/common/fmu_vars.c), the start values,
 * modelDescription.xml and the documentation (pid_gen_md.c) are made from
 * PID_FMU_VARIABLES. The parameters are the law's table
 * (pid_params_table.h), not repeated here.
 *
 *   X(ctx, ID, name, count, type, role, start, lo, hi, unit, quantity, description)
 *
 * PID_VR_<ID> is the value reference of the first element; in `start`, i is
 * the element index.
 */
#ifndef PID_VARIABLES_H
#define PID_VARIABLES_H

#include "fmu_vars.h"
#include "pid_law.h"

#define PID_GUID       "{4b7c1f0e-5a3d-4d8e-9a61-2f3c0d6e9b17}"
#define PID_MODEL_NAME "JointPID"

#define PID_FMU_IO(X, ctx)                                                                         \
    FMU_X_REAL_IO(X, ctx, INPUT, R, "r", PID_N, "m", "Length",                                     \
                  "reference length of each actuator")                                             \
    FMU_X_REAL_IO(X, ctx, INPUT, Y, "y", PID_N, "m", "Length", "measured length of each actuator") \
    FMU_X_REAL_IO(X, ctx, OUTPUT, U, "u", PID_N, "N", "Force", "force on each actuator")

/* Model exchange (pid_me.c): the measured rate (used by the continuous law
   with T_f = 0), the states of the law and their derivatives. In
   co-simulation the states show the sampled law's. Last, so that the value
   references above stay as they were. */
#define PID_FMU_ME_VARS(X, ctx)                                                                 \
    FMU_X_REAL_IO(X, ctx, INPUT, YDOT, "ydot", PID_N, "m/s", "Velocity",                        \
                  "measured rate of each actuator (model exchange with T_f = 0: D = -Kd*ydot)") \
    X(ctx, INTEGRAL, "integral", PID_N, REAL, LOCAL, 0.0, UNBOUNDED, UNBOUNDED, "m.s", "",      \
      "integral of the error (state)")                                                          \
    X(ctx, X_FILT, "x_filt", PID_N, REAL, LOCAL, 0.0, UNBOUNDED, UNBOUNDED, "m", "Length",      \
      "derivative filter state (state; used with T_f > 0)")                                     \
    X(ctx, INTEGRAL_RATE, "integral_rate", PID_N, REAL, LOCAL, 0.0, UNBOUNDED, UNBOUNDED, "m",  \
      "Length", "der(integral) of the continuous law")                                          \
    X(ctx, X_FILT_RATE, "x_filt_rate", PID_N, REAL, LOCAL, 0.0, UNBOUNDED, UNBOUNDED, "m/s",    \
      "Velocity", "der(x_filt) of the continuous law")

/* Inputs and outputs, then the law's parameters (one per row of
   PID_PARAMS_TABLE), then model exchange's variables. */
#define PID_FMU_VARIABLES(X, ctx) \
    PID_FMU_IO(X, ctx) PID_PARAMS_TABLE(FMU_X_PARAM, (X, ctx, pid_params)) PID_FMU_ME_VARS(X, ctx)

/* Value references: PID_VR_<ID> for the first element of each row; they
   start at 1, as they always have (the Python twin of the FMU uses them). */
typedef enum { PID_VR_NONE_ = 0, PID_FMU_VARIABLES(FMU_X_VR, PID_VR_) PID_VR_END } pid_fmu_vr;

/* Row indices: PID_FMU_ROW_<ID>. */
enum { PID_FMU_VARIABLES(FMU_X_INDEX, PID_FMU_ROW_) PID_FMU_NROWS };

extern const fmu_var pid_fmu_vars[PID_FMU_NROWS];
extern const fmu_var_table pid_fmu_table;

/* Writes the start values into v[PID_VR_END] (indexed by value reference). */
void pid_fmu_start_values(double v[PID_VR_END]);

/* The parameters from the values. */
void pid_fmu_params(const double v[PID_VR_END], pid_params *p);

#endif /* PID_VARIABLES_H */
