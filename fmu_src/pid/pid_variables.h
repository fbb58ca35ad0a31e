/*
 * pid_variables.h -- the one table of the JointPID FMU's variables, in the
 * form of the ContinuumArm's (fmu_src/arm_fmu/variables.h): the value
 * references (consecutive in table order, from 1), the rows that getters and
 * setters work through (fmu_src/common/fmu_vars.c), the start values,
 * modelDescription.xml and the documentation (pid_gen_md.c) are made from
 * PID_FMU_VARIABLES. The parameters are the law's table
 * (pid_params_table.h), not repeated here.
 *
 *   X(ID, name, count, type, role, start, lo, hi, unit, quantity, description)
 *
 * PID_VR_<ID> is the value reference of the first element; in `start`, i is
 * the element index and dp the pid_params of pid_params_default().
 */
#ifndef PID_VARIABLES_H
#define PID_VARIABLES_H

#include "fmu_vars.h"
#include "pid_law.h"

#define PID_GUID       "{4b7c1f0e-5a3d-4d8e-9a61-2f3c0d6e9b17}"
#define PID_MODEL_NAME "JointPID"

#define PID_FMU_IO(X)                                                       \
    X(R, "r", PID_N, REAL, INPUT, 0.0, UNBOUNDED, UNBOUNDED, "m", "Length", \
      "reference length of each actuator")                                  \
    X(Y, "y", PID_N, REAL, INPUT, 0.0, UNBOUNDED, UNBOUNDED, "m", "Length", \
      "measured length of each actuator")                                   \
    X(U, "u", PID_N, REAL, OUTPUT, 0.0, UNBOUNDED, UNBOUNDED, "N", "Force", \
      "force on each actuator")

/* The law's parameters, one per row of PID_PARAMS_TABLE. */
#define PID_FMU_FROM_LAW_(X, field, dims, type, def, lo, hi, unit, quantity, desc) \
    X(field, #field, PROW_COUNT(pid_params, field, type), type, PARAMETER,         \
      PROW_ELEM(&dp, field, type, i), lo, hi, unit, quantity, desc)

#define PID_FMU_VARIABLES(X) PID_FMU_IO(X) PID_PARAMS_TABLE(PID_FMU_FROM_LAW_, X)

/* Value references: PID_VR_<ID> for the first element of each row; they
   start at 1, as they always have (the Python twin of the FMU uses them). */
typedef enum {
    PID_VR_NONE_ = 0,
#define PID_FMU_VR_(id, name, count, ...) FMU_VR_ENUM(PID_VR_, id, count)
    PID_FMU_VARIABLES(PID_FMU_VR_)
#undef PID_FMU_VR_
        PID_VR_END
} pid_fmu_vr;

enum {
#define PID_FMU_ROW_INDEX_(id, ...) PID_FMU_ROW_##id,
    PID_FMU_VARIABLES(PID_FMU_ROW_INDEX_)
#undef PID_FMU_ROW_INDEX_
        PID_FMU_NROWS
};

extern const fmu_var pid_fmu_vars[PID_FMU_NROWS];
extern const fmu_var_table pid_fmu_table;

/* Writes the start values into v[PID_VR_END] (indexed by value reference). */
void pid_fmu_start_values(double v[PID_VR_END]);

/* The parameters from the values. */
void pid_fmu_params(const double v[PID_VR_END], pid_params *p);

#endif /* PID_VARIABLES_H */
