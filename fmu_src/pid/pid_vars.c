/* pid_vars.c -- the JointPID variable table's rows, start values, and the
   parameters from the variable values. */
#include "pid_variables.h"

const fmu_var pid_fmu_vars[PID_FMU_NROWS] = {
#define ROW(id, name, count, type, role, start, lo, hi, unit, quantity, desc) \
    FMU_VAR(PID_VR_##id, name, count, type, role, lo, hi, unit, quantity, desc),
    PID_FMU_VARIABLES(ROW)
#undef ROW
};

const fmu_var_table pid_fmu_table = {pid_fmu_vars, PID_FMU_NROWS, PID_VR_END};

void pid_fmu_start_values(double v[PID_VR_END])
{
    pid_params dp;
    int i;
    pid_params_default(&dp);
    v[PID_VR_NONE_] = 0.0;
#define START(id, name, count, type, role, start, ...) \
    for (i = 0; i < (count); i++) v[PID_VR_##id + i] = (double)(start);
    PID_FMU_VARIABLES(START)
#undef START
}

void pid_fmu_params(const double v[PID_VR_END], pid_params *p)
{
    int i;
    pid_params_default(p);
#define FROM_VALUES(ctx, field, dims, type, ...)              \
    for (i = 0; i < PROW_COUNT(pid_params, field, type); i++) \
        PROW_ELEM(p, field, type, i) = (PROW_CTYPE_##type)v[PID_VR_##field + i];
    PID_PARAMS_TABLE(FROM_VALUES, ~)
#undef FROM_VALUES
}
