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

/* "field" or, for a per-section row of section > 0, "field[section]". */
static const char *param_name(int k, int elem, int section, char *buf, size_t size)
{
    if (section > 0 && k < ARM_PARAMS_NSECTION)
        snprintf(buf, size, "%s[%d]", arm_params_rows[k].name, section);
    else
        prow_elem_name(&arm_params_rows[k], elem, buf, size);
    return buf;
}

int arm_params_validate_section(const arm_params *p, int section, int shared, char *msg,
                                size_t msg_size)
{
    prow_problems list;
    char a[64], b[64];
    int k, i;
    prow_problems_init(&list, msg, msg_size);
    for (k = 0; k < (shared ? ARM_PARAMS_NROWS : ARM_PARAMS_NSECTION); k++) {
        for (i = 0; i < arm_params_rows[k].count; i++)
            prow_check_value(&list, &arm_params_rows[k], param_name(k, i, section, a, sizeof a),
                             prow_get(p, &arm_params_rows[k], i));
    }
    param_name(ARM_PARAM_l_min, 0, section, a, sizeof a);
    if (isfinite(p->l_min) && isfinite(p->l_max) && !(p->l_min < p->l_max)) {
        prow_problem(&list, "%s = %g: must be < %s = %g\n", a, p->l_min,
                     param_name(ARM_PARAM_l_max, 0, section, b, sizeof b), p->l_max);
    }
    /* An actuator shorter than nothing is no actuator: the limits must keep
       L0 + l positive, or the arm can be driven through zero length. */
    if (isfinite(p->l_min) && isfinite(p->L0) && p->L0 > 0 && !(p->L0 + p->l_min > 0)) {
        prow_problem(&list, "%s = %g: must be > -%s = %g\n", a, p->l_min,
                     param_name(ARM_PARAM_L0, 0, section, b, sizeof b), -p->L0);
    }
    return prow_problems_finish(&list);
}

int arm_params_validate(const arm_params *p, char *msg, size_t msg_size)
{
    return arm_params_validate_section(p, 0, 1, msg, msg_size);
}
