/*
 * pid_fmu.c -- the FMI 2.0 Co-Simulation functions of the JointPID FMU, in
 * the form of ContinuumArm's (fmu_src/arm_fmu/fmi2_arm.c): every value in
 * v[] by value reference, getters and setters through the table
 * (pid_variables.h, fmu_src/common/fmu_vars.c), the state as a versioned
 * byte layout (pid_state.c). The law is in pid_law.c; the FMI functions
 * common to every FMU in fmu_src/common/.
 */
#include <string.h>

#include "fmu_state.h"
#include "pid_fmu.h"

enum { MSG_SIZE = 1024 };

/* ---- the instance (fmi2Instantiate, fmi2Reset, fmi2SetupExperiment, fmi2Terminate,
   fmi2FreeInstance: fmu_common_fmi2.c; no solver, so none of its hooks) ---- */

const fmu_kind fmu_model_kind = {.model_name = PID_MODEL_NAME,
                                 .size = sizeof(pid_instance),
                                 .guid = PID_GUID,
                                 .vars = &pid_fmu_table,
                                 .v_offset = offsetof(pid_instance, v),
                                 .n_states = 2 * PID_N,
                                 .n_event_indicators = PID_CT_NZ};

void fmu_model_reset(fmu_base *b)
{
    pid_instance *inst = (pid_instance *)b;
    pid_fmu_start_values(inst->v);
    pid_params_default(&inst->p);
    pid_state_reset(&inst->s);
    inst->base.time = 0.0;
}

/* Validates the parameters in v and fills inst->p; logs each problem. */
static fmi2Status check_params(pid_instance *inst, const char *fn)
{
    char msg[MSG_SIZE];
    pid_fmu_params(inst->v, &inst->p);
    if (pid_params_validate(&inst->p, msg, sizeof msg) == 0) return fmi2OK;
    fmu_log_lines(&inst->base, fn, "invalid parameter: ", msg);
    return fmi2Error;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2ExitInitializationMode", FMU_MASK_EXIT_INIT);
    pid_instance *inst = (pid_instance *)c;
    FMU_CHECK(check_params(inst, FMU_FN));
    pid_state_reset(&inst->s);
    if (FMU_BASE->type == fmi2ModelExchange) pid_fmu_me_start(inst, &inst->p);
    FMU_BASE->state = fmu_initialised_state(FMU_BASE);
    fmu_log(FMU_BASE, fmi2OK, FMU_LOG_EVENTS, "initialised at t = %g", FMU_BASE->time);
    FMU_END();
}

/* ---- outputs for the getters (fmu_vars_get of fmu_src/common/fmu_vars.c) ---- */

/* Whether vr[] holds one of the law's local variables (states, rates). */
static int locals_asked(const fmi2ValueReference vr[], size_t nvr)
{
    size_t i;
    for (i = 0; i < nvr; i++)
        if (vr[i] >= PID_VR_INTEGRAL && vr[i] <= PID_VR_X_FILT_RATE_LAST_) return 1;
    return 0;
}

fmi2Status fmu_model_outputs(fmu_base *b, const char *fn, const fmi2ValueReference vr[], size_t nvr)
{
    pid_instance *inst = (pid_instance *)b;
    char msg[MSG_SIZE];
    pid_params p = inst->p;
    int i;
    if (!fmu_vars_any_output(&pid_fmu_table, vr, nvr)) return fmi2OK;
    /* u feeds through from r and y: computed at each get. In initialisation
       mode the parameters are those set so far. */
    if (b->state == FMU_ST_INIT_MODE) pid_fmu_params(inst->v, &p);
    if (b->type == fmi2ModelExchange) return pid_fmu_law(inst, fn, &p, 1);
    if (pid_output(&p, &inst->s, inst->v + PID_VR_R, inst->v + PID_VR_Y, inst->v + PID_VR_U, msg,
                   sizeof msg) != 0) {
        fmu_log_status(b, fmi2Error, fn, "u at t = %.17g: %s", b->time, msg);
        return fmi2Error;
    }
    if (!locals_asked(vr, nvr)) return fmi2OK;
    /* co-simulation: the sampled law's states, the continuous law's rates at them */
    for (i = 0; i < PID_N; i++) {
        inst->v[PID_VR_INTEGRAL + i] = inst->s.integral[i];
        inst->v[PID_VR_X_FILT + i] = inst->s.x_filt[i];
    }
    return pid_fmu_law(inst, fn, &p, 0);
}

/* ---- input derivatives (output derivatives: not provided, fmu_common_fmi2.c) ---- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    FMU_BEGIN(c, "fmi2SetRealInputDerivatives", FMU_MASK_SET_INPUT_DERIVATIVES);
    (void)vr;
    (void)order;
    (void)value;
    if (nvr > 0) FMU_FAIL(fmi2Error, "not supported (canInterpolateInputs is false)");
    FMU_END();
}

/* ---- stepping ---- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    FMU_BEGIN(c, "fmi2DoStep", FMU_MASK_DO_STEP);
    pid_instance *inst = (pid_instance *)c;
    const double t = currentCommunicationPoint, h = communicationStepSize;
    char msg[MSG_SIZE];
    (void)noSetFMUStatePriorToCurrentPoint;
    FMU_CHECK(fmu_check_step(FMU_BASE, FMU_FN, t, h));
    if (pid_step(&inst->p, &inst->s, inst->v + PID_VR_R, inst->v + PID_VR_Y, h, msg, sizeof msg) !=
        0)
        FMU_FAIL(fmi2Error, "the step from t = %.17g: %s", t, msg);
    inst->base.time = t + h;
    FMU_END();
}

/* ---- FMU states ---- */

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    FMU_BEGIN(c, "fmi2GetFMUstate", FMU_MASK_GET_FMU_STATE);
    if (FMU_BASE->type == fmi2ModelExchange)
        FMU_FAIL(fmi2Error, "not provided in model exchange (canGetAndSetFMUstate is false there)");
    FMU_CHECK(pid_fmu_state_take((const pid_instance *)c, FMU_FN, FMUstate));
    FMU_END();
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    FMU_BEGIN(c, "fmi2SetFMUstate", FMU_MASK_SET_FMU_STATE);
    const fmu_snapshot *s = (const fmu_snapshot *)FMUstate;
    char msg[MSG_SIZE];
    if (FMU_BASE->type == fmi2ModelExchange)
        FMU_FAIL(fmi2Error, "not provided in model exchange (canGetAndSetFMUstate is false there)");
    if (s == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    if (pid_fmu_state_restore((pid_instance *)c, s->data, s->size, msg, sizeof msg) != 0) {
        fmu_log_lines(FMU_BASE, FMU_FN, "", msg);
        FMU_CHECK(fmi2Error);
    }
    FMU_END();
}

/* fmi2DeSerializeFMUstate (fmu_common_fmi2.c) takes what a restore would. */
fmi2Status fmu_model_state_check(const fmu_base *b, const char *fn, const unsigned char *buf,
                                 size_t size)
{
    char msg[1024];
    return fmu_state_check_lines(b, fn, pid_fmu_state_check(buf, size, msg, sizeof msg), msg);
}
