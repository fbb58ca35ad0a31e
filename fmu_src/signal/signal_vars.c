/* signal_vars.c -- the Signal variable table's rows, start values, and the
   parameters from the variable values. */
#include "signal_variables.h"

const fmu_var sig_fmu_vars[SIG_FMU_NROWS] = {SIG_FMU_VARIABLES(FMU_X_ROW, SIG_VR_)};

const fmu_var_table sig_fmu_table = {sig_fmu_vars, SIG_FMU_NROWS, SIG_VR_END};

void sig_fmu_start_values(double v[SIG_VR_END])
{
    int i;
    SIG_FMU_VARIABLES(FMU_X_START, SIG_VR_)
}

void sig_fmu_params(const double v[SIG_VR_END], sig_params *p)
{
    sig_params_default(p);
    fmu_vars_to_record(&sig_fmu_table, v, sig_params_rows, SIG_PARAMS_NROWS, p);
}
