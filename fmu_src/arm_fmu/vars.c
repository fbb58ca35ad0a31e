/* vars.c -- the variable table's rows and start values, the parameters
   from the variable values, and the checks of the FMU's own parameters. */
#include <math.h>
#include <stdio.h>

#include "arm_fmu.h"

const fmu_var arm_fmu_vars[ARM_FMU_NROWS] = {ARM_FMU_VARIABLES(FMU_X_ROW, VR_)};

const fmu_var_table arm_fmu_table = {arm_fmu_vars, ARM_FMU_NROWS, VR_COUNT};

const int arm_fmu_setting_rows[ARM_FMU_N_SETTINGS] = {ARM_FMU_SETTINGS(FMU_X_INDEX, ARM_FMU_ROW_)};

void arm_fmu_start_values(double v[VR_COUNT])
{
    int i;
    ARM_FMU_VARIABLES(FMU_X_START, VR_)
}

void arm_fmu_params(const arm_instance *inst, arm_params *p)
{
    arm_params_default(p);
    fmu_vars_to_record(&arm_fmu_table, inst->v, arm_params_rows, ARM_PARAMS_NROWS, p);
}

int arm_fmu_check_solver(const arm_instance *inst, char *msg, size_t size)
{
    prow_problems list;
    int k, i;
    prow_problems_init(&list, msg, size);
    for (k = 0; k < ARM_FMU_N_SETTINGS; k++) {
        const fmu_var *x = &arm_fmu_vars[arm_fmu_setting_rows[k]];
        for (i = 0; i < x->p.count; i++) {
            char name[64];
            fmu_var_name(x, i, name, sizeof name);
            if (x->vr == VR_RTOL && inst->tolerance_defined) /* what the solver will use */
                prow_check_value(&list, &x->p, "tolerance (fmi2SetupExperiment)", inst->tolerance);
            else
                prow_check_value(&list, &x->p, name, inst->v[x->vr + (unsigned)i]);
        }
    }
    return prow_problems_finish(&list);
}
