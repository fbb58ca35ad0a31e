/*
 * pid_fmu.c -- the FMI 2.0 Co-Simulation functions of the JointPID FMU, in
 * the form of ContinuumArm's (fmu_src/arm_fmu/fmi2_arm.c): every value in
 * v[] by value reference, getters and setters through the table
 * (pid_variables.h, fmu_src/common/fmu_vars.c), the state as a versioned
 * byte layout (pid_state.c). The law is in pid_law.c; the FMI functions
 * common to every FMU in fmu_src/common/.
 */
#include <math.h>
#include <string.h>

#include "fmu_state.h"
#include "pid_fmu.h"

enum { MSG_SIZE = 1024 };

static void reset_values(pid_instance *inst)
{
    pid_fmu_start_values(inst->v);
    pid_params_default(&inst->p);
    pid_state_reset(&inst->s);
    inst->base.time = 0.0;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    pid_instance *inst = (pid_instance *)fmu_instance_new(sizeof *inst, instanceName, fmuType,
                                                          fmuGUID, PID_GUID, functions, loggingOn);
    (void)fmuResourceLocation;
    (void)visible;
    if (inst == NULL) return NULL;
    reset_values(inst);
    return (fmi2Component)inst;
}

void fmi2FreeInstance(fmi2Component c)
{
    pid_instance *inst = (pid_instance *)c;
    if (inst == NULL) return;
    if (fmu_check_state(&inst->base, "fmi2FreeInstance", FMU_MASK_FREE_INSTANCE) != 0 &&
        inst->base.state != FMU_ST_FATAL)
        return;
    fmu_instance_free(&inst->base);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    FMU_BEGIN(c, "fmi2SetupExperiment", FMU_MASK_SETUP_EXPERIMENT);
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (!isfinite(startTime)) FMU_FAIL(fmi2Error, "startTime = %g: not finite", startTime);
    FMU_BASE->time = startTime;
    FMU_END();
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
    FMU_BASE->state = FMU_ST_STEP_COMPLETE;
    fmu_log(FMU_BASE, fmi2OK, FMU_LOG_EVENTS, "initialised at t = %g", FMU_BASE->time);
    FMU_END();
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2Terminate", FMU_MASK_TERMINATE);
    FMU_BASE->state = FMU_ST_TERMINATED;
    FMU_END();
}

fmi2Status fmi2Reset(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2Reset", FMU_MASK_RESET);
    reset_values((pid_instance *)c);
    FMU_BASE->state = FMU_ST_INSTANTIATED;
    FMU_END();
}

/* ---- getters and setters (rows of pid_variables.h, through fmu_vars.c) ---- */

fmi2Status fmu_model_get(fmu_base *b, const char *fn, fmu_type type, const fmi2ValueReference vr[],
                         size_t nvr, void *value)
{
    pid_instance *inst = (pid_instance *)b;
    if (fmu_vars_check(b, &pid_fmu_table, fn, type, vr, nvr, value) != 0) return fmi2Error;
    if (fmu_vars_any_output(&pid_fmu_table, vr, nvr)) {
        /* u feeds through from r and y: computed at each get. In
           initialisation mode the parameters are those set so far. */
        pid_params p = inst->p;
        if (b->state == FMU_ST_INIT_MODE) pid_fmu_params(inst->v, &p);
        pid_output(&p, &inst->s, inst->v + PID_VR_R, inst->v + PID_VR_Y, inst->v + PID_VR_U, NULL);
    }
    if (fmu_vars_check_values(b, &pid_fmu_table, inst->v, fn, vr, nvr) != 0) return fmi2Error;
    fmu_vars_copy_out(inst->v, type, vr, nvr, value);
    return fmi2OK;
}

fmi2Status fmu_model_set(fmu_base *b, const char *fn, fmu_type type, const fmi2ValueReference vr[],
                         size_t nvr, const void *value)
{
    return fmu_vars_set(b, &pid_fmu_table, ((pid_instance *)b)->v, fn, type, vr, nvr, value);
}

/* ---- input and output derivatives ---- */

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

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    FMU_BEGIN(c, "fmi2GetRealOutputDerivatives", FMU_MASK_GET_OUTPUT_DERIVATIVES);
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    FMU_FAIL(fmi2Error, "not provided (maxOutputDerivativeOrder is 0)");
    FMU_END();
}

/* ---- stepping ---- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    FMU_BEGIN(c, "fmi2DoStep", FMU_MASK_DO_STEP);
    pid_instance *inst = (pid_instance *)c;
    const double t = currentCommunicationPoint, h = communicationStepSize;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!isfinite(t) || fabs(t - inst->base.time) > 1e-9 * fmax(1.0, fabs(inst->base.time)))
        FMU_FAIL(fmi2Error, "currentCommunicationPoint = %.17g does not match the time %.17g", t,
                 inst->base.time);
    if (!(h > 0) || !isfinite(h))
        FMU_FAIL(fmi2Error, "communicationStepSize = %g: must be > 0 and finite", h);
    pid_step(&inst->p, &inst->s, inst->v + PID_VR_R, inst->v + PID_VR_Y, h);
    inst->base.time = t + h;
    FMU_END();
}

/* ---- FMU states ---- */

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    FMU_BEGIN(c, "fmi2GetFMUstate", FMU_MASK_GET_FMU_STATE);
    pid_instance *inst = (pid_instance *)c;
    const size_t size = pid_fmu_state_size();
    fmu_snapshot *s;
    if (FMUstate == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    s = fmu_snapshot_slot(FMU_BASE, FMU_FN, *FMUstate, size);
    if (s == NULL) FMU_CHECK(fmi2Error);
    if (pid_fmu_state_write(inst, s->data, size) != 0) {
        if (*FMUstate == NULL) fmu_free(&FMU_BASE->cb, s);
        FMU_FAIL(fmi2Error, "state layout overflow");
    }
    *FMUstate = s;
    FMU_END();
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    FMU_BEGIN(c, "fmi2SetFMUstate", FMU_MASK_SET_FMU_STATE);
    pid_instance *inst = (pid_instance *)c;
    const fmu_snapshot *s = (const fmu_snapshot *)FMUstate;
    char msg[MSG_SIZE];
    if (s == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    if (pid_fmu_state_check(s->data, s->size, msg, sizeof msg) != 0) FMU_FAIL(fmi2Error, "%s", msg);
    pid_fmu_state_read(inst, s->data, s->size);
    /* after initialisation the parameters are fixed: the law's, from v */
    if (inst->base.state &
        (FMU_ST_STEP_COMPLETE | FMU_ST_STEP_FAILED | FMU_ST_TERMINATED | FMU_ST_ERROR))
        FMU_CHECK(check_params(inst, FMU_FN));
    FMU_END();
}

int fmu_model_state_check(const unsigned char *buf, size_t size, char *msg, size_t msg_size)
{
    return pid_fmu_state_check(buf, size, msg, msg_size);
}
