/* params.c -- the parameter table's defaults, rows and range checks
   (arm_params_table.h), and the checks between fields. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "arm.h"

const prow arm_params_rows[ARM_PARAMS_NROWS] = {ARM_PARAMS_TABLE(PROW_X_ROW, arm_params)};

void arm_params_default(arm_params *p)
{
    memset(p, 0, sizeof *p);
    ARM_PARAMS_TABLE(PROW_X_DEFAULT, p)
}

const char *arm_params_layout(int k, size_t *offset, size_t *size)
{
    if (size != NULL) *size = sizeof(arm_params);
    if (k < 0 || k >= ARM_PARAMS_NROWS) return NULL;
    if (offset != NULL) *offset = arm_params_rows[k].offset;
    return arm_params_rows[k].name;
}

int arm_params_validate(const arm_params *p, char *msg, size_t msg_size)
{
    prow_problems list;
    prow_problems_init(&list, msg, msg_size);
    prow_check_record(&list, p, arm_params_rows, ARM_PARAMS_NROWS);
    if (isfinite(p->l_min) && isfinite(p->l_max) && !(p->l_min < p->l_max)) {
        prow_problem(&list, "l_min = %g: must be < l_max = %g\n", p->l_min, p->l_max);
    }
    /* An actuator shorter than nothing is no actuator: the limits must keep
       L0 + l positive, or the arm can be driven through zero length. */
    if (isfinite(p->l_min) && isfinite(p->L0) && p->L0 > 0 && !(p->L0 + p->l_min > 0)) {
        prow_problem(&list, "l_min = %g: must be > -L0 = %g\n", p->l_min, -p->L0);
    }
    return prow_problems_finish(&list);
}
