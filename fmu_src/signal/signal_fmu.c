/*
 * signal_fmu.c -- the Signal FMU: one reference signal (signal_law.h) as an
 * output, for co-simulation tools that take inputs only from other units
 * (an SSP package of a scene, contarm/cosim/ssp.py). In the form of the
 * JointPID's (fmu_src/pid/pid_fmu.c): every value in v[] by value
 * reference, getters and setters through the table (signal_variables.h);
 * y is the signal at the instance's time (fmi2SetupExperiment's start time,
 * then t + h after each doStep), computed at each get. Its state is its FMI
 * state, time and values.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "fmu_common.h"
#include "fmu_state.h"
#include "signal_variables.h"

enum { MSG_SIZE = 1024 };

typedef struct {
    fmu_base base;        /* first member (see fmu_common.h) */
    double v[SIG_VR_END]; /* every variable's value by value reference (Boolean 0/1) */
    sig_params p;         /* from v, valid from fmi2ExitInitializationMode on */
} sig_instance;

/* ---- the instance ---- */

/* co-simulation only (no states), no solver (no hooks) */
const fmu_kind fmu_model_kind = {.model_name = SIG_MODEL_NAME,
                                 .size = sizeof(sig_instance),
                                 .guid = SIG_GUID,
                                 .vars = &sig_fmu_table,
                                 .v_offset = offsetof(sig_instance, v)};

void fmu_model_reset(fmu_base *b)
{
    sig_instance *inst = (sig_instance *)b;
    sig_fmu_start_values(inst->v);
    sig_params_default(&inst->p);
    inst->base.time = 0.0;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2ExitInitializationMode", FMU_MASK_EXIT_INIT);
    sig_instance *inst = (sig_instance *)c;
    char msg[MSG_SIZE];
    sig_fmu_params(inst->v, &inst->p);
    if (sig_params_validate(&inst->p, msg, sizeof msg) != 0) {
        fmu_log_lines(FMU_BASE, FMU_FN, "invalid parameter: ", msg);
        FMU_CHECK(fmi2Error);
    }
    FMU_BASE->state = FMU_ST_STEP_COMPLETE;
    fmu_log(FMU_BASE, fmi2OK, FMU_LOG_EVENTS, "initialised at t = %g: kind %d", FMU_BASE->time,
            inst->p.kind);
    FMU_END();
}

/* y at the instance's time; in initialisation mode with the parameters set
   so far (checked: an invalid table is refused rather than read). */
fmi2Status fmu_model_outputs(fmu_base *b, const char *fn, const fmi2ValueReference vr[], size_t nvr)
{
    sig_instance *inst = (sig_instance *)b;
    sig_params p = inst->p;
    char msg[MSG_SIZE];
    if (!fmu_vars_any_output(&sig_fmu_table, vr, nvr)) return fmi2OK;
    if (b->state == FMU_ST_INIT_MODE) {
        sig_fmu_params(inst->v, &p);
        if (sig_params_validate(&p, msg, sizeof msg) != 0) {
            fmu_log_lines(b, fn, "invalid parameter: ", msg);
            return fmi2Error;
        }
    }
    inst->v[SIG_VR_Y] = sig_value(&p, b->time);
    if (isfinite(inst->v[SIG_VR_Y])) return fmi2OK;
    fmu_log_status(b, fmi2Error, fn, "y at t = %.17g is not finite", b->time);
    return fmi2Error;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    FMU_BEGIN(c, "fmi2SetRealInputDerivatives", FMU_MASK_SET_INPUT_DERIVATIVES);
    (void)vr;
    (void)order;
    (void)value;
    if (nvr > 0) FMU_FAIL(fmi2Error, "not supported (the FMU has no inputs)");
    FMU_END();
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    FMU_BEGIN(c, "fmi2DoStep", FMU_MASK_DO_STEP);
    (void)noSetFMUStatePriorToCurrentPoint;
    FMU_CHECK(fmu_check_step(FMU_BASE, FMU_FN, currentCommunicationPoint, communicationStepSize));
    FMU_BASE->time = currentCommunicationPoint + communicationStepSize;
    FMU_END();
}

/* ---- FMU states: header, then uint32 FMI state, double time, double v[SIG_VR_END] ---- */

typedef struct {
    uint32_t fmu_state;
    double time;
    double v[SIG_VR_END];
} payload;

static void transfer(fmu_buf *b, void *payload_, int reading)
{
    payload *p = (payload *)payload_;
    fmu_state_io(b, &p->fmu_state, sizeof p->fmu_state, reading);
    fmu_state_io(b, &p->time, sizeof p->time, reading);
    fmu_state_io(b, p->v, sizeof p->v, reading);
}

static const fmu_state_layout layout = {SIG_MODEL_NAME, {'S', 'I', 'G', 'N'}, 1,
                                        SIG_VR_END,     sizeof(payload),      transfer};

/* The checks of the setters and the initialisation, on a saved state. */
static int read_checked(const unsigned char *buf, size_t size, payload *p, sig_params *par,
                        char *msg, size_t msg_size)
{
    char name[64], why[512];
    int k, i;
    if (fmu_state_read(&layout, p, buf, size, msg, msg_size) != 0) return -1;
    if (fmu_state_check_fmi_state(p->fmu_state, msg, msg_size) != 0) return -1;
    if (!isfinite(p->time)) {
        snprintf(msg, msg_size, "time = %g in the saved state: not a finite number", p->time);
        return -1;
    }
    for (k = 0; k < sig_fmu_table.n_vars; k++) {
        const fmu_var *x = &sig_fmu_vars[k];
        for (i = 0; i < x->p.count; i++) {
            const char *bad = fmu_var_value_problem(x, p->v[x->vr + (unsigned)i]);
            if (bad == NULL) continue;
            fmu_var_name(x, i, name, sizeof name);
            snprintf(msg, msg_size, "%s in the saved state: %s", name, bad);
            return -1;
        }
    }
    sig_fmu_params(p->v, par);
    if ((p->fmu_state & (FMU_ST_STEP_COMPLETE | FMU_ST_TERMINATED)) != 0 &&
        sig_params_validate(par, why, sizeof why) != 0) {
        snprintf(msg, msg_size, "invalid parameter in the saved state: %s", why);
        return -1;
    }
    return 0;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    FMU_BEGIN(c, "fmi2GetFMUstate", FMU_MASK_GET_FMU_STATE);
    const sig_instance *inst = (const sig_instance *)c;
    payload p;
    memset(&p, 0, sizeof p);
    p.fmu_state = inst->base.state;
    p.time = inst->base.time;
    memcpy(p.v, inst->v, sizeof p.v);
    FMU_CHECK(fmu_snapshot_take(FMU_BASE, FMU_FN, &layout, &p, FMUstate));
    FMU_END();
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    FMU_BEGIN(c, "fmi2SetFMUstate", FMU_MASK_SET_FMU_STATE);
    sig_instance *inst = (sig_instance *)c;
    const fmu_snapshot *s = (const fmu_snapshot *)FMUstate;
    char msg[MSG_SIZE];
    payload p;
    sig_params par;
    if (s == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    if (read_checked(s->data, s->size, &p, &par, msg, sizeof msg) != 0)
        FMU_FAIL(fmi2Error, "invalid saved state: %s", msg);
    inst->base.state = p.fmu_state;
    inst->base.time = p.time;
    memcpy(inst->v, p.v, sizeof p.v);
    inst->p = par;
    FMU_END();
}

fmi2Status fmu_model_state_check(const fmu_base *b, const char *fn, const unsigned char *buf,
                                 size_t size)
{
    char msg[1024];
    payload p;
    sig_params par;
    return fmu_state_check_lines(b, fn, read_checked(buf, size, &p, &par, msg, sizeof msg), msg);
}
