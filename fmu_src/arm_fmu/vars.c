/* vars.c -- the variable table's rows and start values, the parameters
   from the variable values, and the checks of the FMU's own parameters. */
#include <math.h>
#include <stdio.h>

#include "arm_fmu.h"

const fmu_var arm_fmu_vars[ARM_FMU_NROWS] = {
#define ROW(id, name, count, type, role, start, lo, hi, unit, quantity, desc) \
    FMU_VAR(VR_##id, name, count, type, role, lo, hi, unit, quantity, desc),
    ARM_FMU_VARIABLES(ROW)
#undef ROW
};

const fmu_var_table arm_fmu_table = {arm_fmu_vars, ARM_FMU_NROWS, VR_COUNT};

void arm_fmu_start_values(double v[VR_COUNT])
{
    arm_params dp;
    int i;
    arm_params_default(&dp);
#define START(id, name, count, type, role, start, ...) \
    for (i = 0; i < (count); i++) v[VR_##id + i] = (double)(start);
    ARM_FMU_VARIABLES(START)
#undef START
}

void arm_fmu_params(const arm_instance *inst, arm_params *p)
{
    int i;
    arm_params_default(p);
#define FROM_VALUES(ctx, field, dims, type, ...)              \
    for (i = 0; i < PROW_COUNT(arm_params, field, type); i++) \
        PROW_ELEM(p, field, type, i) = (PROW_CTYPE_##type)inst->v[VR_##field + i];
    ARM_PARAMS_TABLE(FROM_VALUES, ~)
#undef FROM_VALUES
}

/* The rows of ARM_FMU_SETTINGS, checked here (the core checks the others). */
static const int settings[] = {
#define SETTING(id, ...) ARM_FMU_ROW_##id,
    ARM_FMU_SETTINGS(SETTING)
#undef SETTING
};

int arm_fmu_check_solver(const arm_instance *inst, char *msg, size_t size)
{
    prow_problems list;
    size_t k;
    int i;
    prow_problems_init(&list, msg, size);
    for (k = 0; k < sizeof settings / sizeof settings[0]; k++) {
        const fmu_var *x = &arm_fmu_vars[settings[k]];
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
