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

/* The variable row of each row of the core's table, in its order. */
static const int param_rows[ARM_PARAMS_NROWS] = {ARM_PARAMS_TABLE(PROW_X_INDEX, ARM_FMU_ROW_)};

/* The per-section rows are scalars of arm_params: one variable element per section. */
#define SCALAR_ROW_(ctx, field, dims, type, ...) \
    typedef char arm_fmu_scalar_##field[PROW_COUNT(arm_params, field, type) == 1 ? 1 : -1];
ARM_PARAMS_SECTION_TABLE(SCALAR_ROW_, ~)
#undef SCALAR_ROW_

void arm_fmu_params(const arm_instance *inst, arm_params p[ARM_FMU_NSEC])
{
    int j, k, i;
    for (j = 0; j < ARM_FMU_NSEC; j++) {
        arm_params_default(&p[j]);
        for (k = 0; k < ARM_PARAMS_NROWS; k++) {
            const prow *row = &arm_params_rows[k];
            const fmi2ValueReference vr = arm_fmu_vars[param_rows[k]].vr;
            if (k < ARM_PARAMS_NSECTION) /* element j of the section's array */
                prow_set(&p[j], row, 0, inst->v[vr + (unsigned)j]);
            else
                for (i = 0; i < row->count; i++) prow_set(&p[j], row, i, inst->v[vr + (unsigned)i]);
        }
    }
}

int arm_fmu_init_chain(const arm_params p[ARM_FMU_NSEC], arm_chain *chain, char *msg, size_t size)
{
    char one[2048];
    prow_problems list;
    int j;
    prow_problems_init(&list, msg, size);
    /* the shared parameters are the same variables for every section: checked with section 1 */
    for (j = 0; j < ARM_FMU_NSEC; j++) {
        const int n = arm_params_validate_section(&p[j], ARM_FMU_NSEC > 1 ? j + 1 : 0, j == 0, one,
                                                  sizeof one);
        if (n == 0) continue;
        prow_problem(&list, "%s\n", one);
        list.count += n - 1; /* the count even if the text was truncated */
    }
    if (prow_problems_finish(&list) != 0) return list.count;
    return arm_chain_init(chain, ARM_FMU_NSEC, p, msg, size);
}

double arm_fmu_nominal_l(const arm_params *p)
{
    return fmax(fmax(fabs(p->l_min), fabs(p->l_max)), 1e-3);
}

double arm_fmu_nominal_ldot(const arm_params *p)
{
    return arm_fmu_nominal_l(p) / 0.1;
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

fmi2ValueReference arm_fmu_input_vr(int k)
{
    return k < ARM_FMU_NQ ? (fmi2ValueReference)(VR_TAU_E + k)
                          : (fmi2ValueReference)(VR_F_TIP + (k - ARM_FMU_NQ));
}

int arm_fmu_input_index(fmi2ValueReference vr)
{
    if (vr - (fmi2ValueReference)VR_TAU_E < (fmi2ValueReference)ARM_FMU_NQ)
        return (int)(vr - VR_TAU_E);
    if (vr - (fmi2ValueReference)VR_F_TIP < 3u) return ARM_FMU_NQ + (int)(vr - VR_F_TIP);
    return -1;
}
