/* contarm_modelica.c -- the core behind the Modelica calling convention
   (contarm_modelica.h): unpack, check, build the model, evaluate. */
#include "contarm_modelica.h"

#include <math.h>

#include "arm.h"

/* The packed vector has one element per element of each table row. */
#define COUNT_ROW(ctx, field, dims, type, ...) PROW_COUNT(arm_params, field, type) +
enum { PACKED_COUNT = ARM_PARAMS_TABLE(COUNT_ROW, ~) 0 };
#undef COUNT_ROW
/* The header's constant is what Modelica code and C callers size with. */
typedef char packed_count_matches_header[PACKED_COUNT == CONTARM_MO_NP ? 1 : -1];

/* p[np] into *params, every value checked against its row before it is
   stored (an Integer row must not receive 8.5 or 1e300: the cast would be
   undefined). 0, the count of values out of their rows' ranges, or BAD_SIZE;
   the checks between fields are arm_params_validate's. */
static int unpack(const double *p, int np, arm_params *params)
{
    prow_problems list;
    int k = 0, row, elem;
    if (np != CONTARM_MO_NP) return CONTARM_MO_BAD_SIZE;
    arm_params_default(params);
    prow_problems_init(&list, NULL, 0);
    for (row = 0; row < ARM_PARAMS_NROWS; row++) {
        for (elem = 0; elem < arm_params_rows[row].count; elem++, k++) {
            if (prow_check_value(&list, &arm_params_rows[row], arm_params_rows[row].name, p[k]) ==
                0)
                prow_set(params, &arm_params_rows[row], elem, p[k]);
        }
    }
    return list.count;
}

/* The model of p, or the status that prevents it. */
static int model_of(const double *p, int np, arm_model *model)
{
    arm_params params;
    const int rc = unpack(p, np, &params);
    return rc != 0 ? rc : arm_model_init(model, &params, NULL, 0);
}

/* 0 if every actuator has a length and the values are finite; the core's
   functions are defined there (the FMU's integrator refuses the same states). */
static int state_ok(const arm_model *model, const double *q, const double *qdot)
{
    int i;
    for (i = 0; i < ARM_NQ; i++) {
        if (!isfinite(q[i]) || !(model->p.L0 + q[i] > 0)) return CONTARM_MO_UNPHYSICAL;
        if (qdot != NULL && !isfinite(qdot[i])) return CONTARM_MO_UNPHYSICAL;
    }
    return 0;
}

/* The status of a computed result: NO_RESULT unless all n values are finite. */
static int result_status(const double *y, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(y[i])) return CONTARM_MO_NO_RESULT;
    return CONTARM_MO_OK;
}

/* Returns rc, after filling y[n] with NaN if rc is a failure. */
static int finish(int rc, double *y, int n)
{
    int i;
    if (rc != CONTARM_MO_OK)
        for (i = 0; i < n; i++) y[i] = NAN;
    return rc;
}

int contarm_mo_check(const double *p, int np)
{
    arm_params params;
    const int rc = unpack(p, np, &params);
    return rc != 0 ? rc : arm_params_validate(&params, NULL, 0);
}

int contarm_mo_qddot(const double *p, int np, const double *q, const double *qdot,
                     const double *tau, double *qddot)
{
    arm_model model;
    int rc = model_of(p, np, &model);
    if (rc == 0) rc = state_ok(&model, q, qdot);
    if (rc == 0) {
        rc = arm_qddot(&model, q, qdot, tau, qddot) == 0 ? result_status(qddot, ARM_NQ)
                                                         : CONTARM_MO_NO_RESULT;
    }
    return finish(rc, qddot, ARM_NQ);
}

int contarm_mo_shape(const double *p, int np, const double *q, double *shape)
{
    arm_model model;
    int rc = model_of(p, np, &model);
    if (rc == 0) rc = state_ok(&model, q, NULL);
    if (rc == 0) {
        const arm_shape s = arm_shape_of(&model, q);
        shape[0] = s.s;
        shape[1] = s.phi;
        shape[2] = s.theta;
        rc = result_status(shape, 3);
    }
    return finish(rc, shape, 3);
}

int contarm_mo_tip(const double *p, int np, const double *q, double *p_tip)
{
    arm_model model;
    int rc = model_of(p, np, &model);
    if (rc == 0) rc = state_ok(&model, q, NULL);
    if (rc == 0) {
        double R[9];
        arm_pose(&model, q, 1.0, R, p_tip);
        rc = result_status(p_tip, 3);
    }
    return finish(rc, p_tip, 3);
}

int contarm_mo_energy(const double *p, int np, const double *q, const double *qdot, double *energy)
{
    arm_model model;
    int rc = model_of(p, np, &model);
    if (rc == 0) rc = state_ok(&model, q, qdot);
    if (rc == 0) {
        const arm_energy e = arm_energy_of(&model, q, qdot);
        energy[0] = e.E_kin;
        energy[1] = e.E_pot;
        rc = result_status(energy, 2);
    }
    return finish(rc, energy, 2);
}
