/* pid_vars.c -- the JointPID variable table's rows, start values, and the
   parameters from the variable values. */
#include "pid_variables.h"

const fmu_var pid_fmu_vars[PID_FMU_NROWS] = {PID_FMU_VARIABLES(FMU_X_ROW, PID_VR_)};

const fmu_var_table pid_fmu_table = {pid_fmu_vars, PID_FMU_NROWS, PID_VR_END};

void pid_fmu_start_values(double v[PID_VR_END])
{
    int i;
    v[PID_VR_NONE_] = 0.0;
    PID_FMU_VARIABLES(FMU_X_START, PID_VR_)
}

void pid_fmu_params(const double v[PID_VR_END], pid_params *p)
{
    pid_params_default(p);
    fmu_vars_to_record(&pid_fmu_table, v, pid_params_rows, PID_PARAMS_NROWS, p);
}
