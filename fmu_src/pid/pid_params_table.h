/*
 * pid_params_table.h -- the one declaration of each parameter of the joint
 * PID (names of docs/model.md section 9, defaults of section 7).
 *
 * Made from it: the struct pid_params, pid_params_default and the range
 * checks of pid_params_validate (pid_law.c); in the FMU (pid_variables.h)
 * the parameter variables with their value references, start values,
 * getters, setters, modelDescription.xml and documentation; and the Python
 * mirror contarm/control/pid_params_table.py (PIDParams).
 *
 *   X(ctx, field, dims, type, default, lo, hi, unit, quantity, description)
 *
 * with the columns of fmu_src/arm/arm_params_table.h (param_rows.h).
 */
#ifndef PID_PARAMS_TABLE_H
#define PID_PARAMS_TABLE(X, ctx)                                                          \
    X(ctx, Kp, , REAL, 2e4, GE(0), UNBOUNDED, "N/m", "TranslationalSpringConstant",       \
      "proportional gain")                                                                \
    X(ctx, Ki, , REAL, 4e4, GE(0), UNBOUNDED, "N/(m.s)", "", "integral gain")             \
    X(ctx, Kd, , REAL, 1e2, GE(0), UNBOUNDED, "N.s/m", "TranslationalDampingConstant",    \
      "derivative gain")                                                                  \
    X(ctx, u_min, , REAL, 0.0, UNBOUNDED, UNBOUNDED, "N", "Force", "lower output bound")  \
    X(ctx, u_max, , REAL, 50.0, UNBOUNDED, UNBOUNDED, "N", "Force", "upper output bound") \
    X(ctx, T_f, , REAL, 0.0, GE(0), UNBOUNDED, "s", "Time",                               \
      "derivative filter time constant (0 = no filter: backward difference)")             \
    X(ctx, derivative_on_measurement, , BOOL, 0, UNBOUNDED, UNBOUNDED, "", "",            \
      "derivative acts on -y instead of the error")                                       \
    X(ctx, anti_windup, , BOOL, 0, UNBOUNDED, UNBOUNDED, "", "",                          \
      "integral frozen while the output is clamped outward (false: the plain integral of eq. 23)")

#endif /* PID_PARAMS_TABLE_H */
