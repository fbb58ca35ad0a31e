/*
 * pid_fmu.c -- the FMI 2.0 Co-Simulation functions of the JointPID FMU.
 * The law is in pid_law.c; the variable table in pid_variables.h; the FMI
 * functions common to every FMU in fmu_src/common/.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "fmu_common.h"
#include "pid_law.h"
#include "pid_variables.h"

typedef struct {
    pid_params p;
    pid_state s;
    double r[PID_N], y[PID_N];
    double time;
    unsigned fmi_state;
    fmi2Boolean terminated;
} pid_snapshot;

typedef struct {
    fmu_base base; /* first member */
    pid_snapshot v;
} pid_instance;

#define PID_STATE_MAGIC 0x4450494au /* "JIPD" */
#define PID_STATE_VERSION 1u

static void set_defaults(pid_instance *inst) {
    memset(&inst->v, 0, sizeof inst->v);
    pid_params_default(&inst->v.p);
    pid_state_reset(&inst->v.s);
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    pid_instance *inst = (pid_instance *)fmu_instance_new(
        sizeof *inst, instanceName, fmuType, fmuGUID, PID_GUID, functions, loggingOn);
    (void)fmuResourceLocation;
    (void)visible;
    if (inst == NULL) return NULL;
    set_defaults(inst);
    return (fmi2Component)inst;
}

void fmi2FreeInstance(fmi2Component c) {
    if (c != NULL) fmu_instance_free((fmu_base *)c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    FMU_BEGIN(c, "fmi2SetupExperiment", FMU_MASK_SETUP_EXPERIMENT);
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    if (!isfinite(startTime)) FMU_FAIL(fmi2Error, "startTime = %g is not finite", startTime);
    ((pid_instance *)c)->v.time = startTime;
    FMU_BASE->time = startTime;
    FMU_END();
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    pid_instance *inst = (pid_instance *)c;
    char msg[512];
    FMU_BEGIN(c, "fmi2ExitInitializationMode", FMU_MASK_EXIT_INIT);
    if (pid_params_validate(&inst->v.p, msg, sizeof msg) != 0)
        FMU_FAIL(fmi2Error, "invalid parameters: %s", msg);
    pid_state_reset(&inst->v.s);
    FMU_BASE->state = FMU_ST_STEP_COMPLETE;
    fmu_log(FMU_BASE, fmi2OK, FMU_LOG_EVENTS, "initialised at t = %g", inst->v.time);
    FMU_END();
}

fmi2Status fmi2Terminate(fmi2Component c) {
    FMU_BEGIN(c, "fmi2Terminate", FMU_MASK_TERMINATE);
    FMU_BASE->state = FMU_ST_TERMINATED;
    FMU_END();
}

fmi2Status fmi2Reset(fmi2Component c) {
    FMU_BEGIN(c, "fmi2Reset", FMU_MASK_RESET);
    set_defaults((pid_instance *)c);
    FMU_BASE->time = 0.0;
    FMU_BASE->terminated = fmi2False;
    FMU_BASE->state = FMU_ST_INSTANTIATED;
    FMU_END();
}

/* ---- getters and setters ---- */

static const char *real_name(fmi2ValueReference vr) {
    static const char *const names[] = {"?", "r[1]", "r[2]", "r[3]", "y[1]", "y[2]", "y[3]",
                                        "u[1]", "u[2]", "u[3]", "Kp", "Ki", "Kd", "u_min",
                                        "u_max", "T_f"};
    return vr >= PID_VR_FIRST_REAL && vr <= PID_VR_LAST_REAL ? names[vr] : "?";
}

static double *param_slot(pid_instance *inst, fmi2ValueReference vr) {
    switch (vr) {
    case PID_VR_KP: return &inst->v.p.Kp;
    case PID_VR_KI: return &inst->v.p.Ki;
    case PID_VR_KD: return &inst->v.p.Kd;
    case PID_VR_U_MIN: return &inst->v.p.u_min;
    case PID_VR_U_MAX: return &inst->v.p.u_max;
    case PID_VR_T_F: return &inst->v.p.T_f;
    default: return NULL;
    }
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    pid_instance *inst = (pid_instance *)c;
    double u[PID_N];
    size_t k;
    FMU_BEGIN(c, "fmi2GetReal", FMU_MASK_GET);
    if (fmu_check_array_args(FMU_BASE, FMU_FN, vr, nvr, value)) FMU_CHECK(fmi2Error);
    pid_output(&inst->v.p, &inst->v.s, inst->v.r, inst->v.y, u, NULL);
    for (k = 0; k < nvr; k++) {
        const fmi2ValueReference v = vr[k];
        if (v >= PID_VR_R1 && v < PID_VR_R1 + PID_N) value[k] = inst->v.r[v - PID_VR_R1];
        else if (v >= PID_VR_Y1 && v < PID_VR_Y1 + PID_N) value[k] = inst->v.y[v - PID_VR_Y1];
        else if (v >= PID_VR_U1 && v < PID_VR_U1 + PID_N) value[k] = u[v - PID_VR_U1];
        else if (param_slot(inst, v) != NULL) value[k] = *param_slot(inst, v);
        else FMU_FAIL(fmi2Error, "unknown value reference %u of type Real", (unsigned)v);
    }
    FMU_END();
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    pid_instance *inst = (pid_instance *)c;
    size_t k;
    FMU_BEGIN(c, "fmi2SetReal", FMU_MASK_SET);
    if (fmu_check_array_args(FMU_BASE, FMU_FN, vr, nvr, value)) FMU_CHECK(fmi2Error);
    for (k = 0; k < nvr; k++) {
        const fmi2ValueReference v = vr[k];
        double *slot = param_slot(inst, v);
        if (v >= PID_VR_U1 && v < PID_VR_U1 + PID_N)
            FMU_FAIL(fmi2Error, "%s is an output and cannot be set", real_name(v));
        if (slot == NULL && !(v >= PID_VR_R1 && v < PID_VR_Y1 + PID_N))
            FMU_FAIL(fmi2Error, "unknown value reference %u of type Real", (unsigned)v);
        if (!isfinite(value[k]))
            FMU_FAIL(fmi2Error, "%s = %g is not finite", real_name(v), value[k]);
        if (slot != NULL) {
            if (FMU_BASE->state == FMU_ST_STEP_COMPLETE)
                FMU_FAIL(fmi2Error, "parameter %s is fixed: set it before "
                                    "fmi2ExitInitializationMode", real_name(v));
            *slot = value[k];
        } else if (v < PID_VR_Y1) {
            inst->v.r[v - PID_VR_R1] = value[k];
        } else {
            inst->v.y[v - PID_VR_Y1] = value[k];
        }
    }
    FMU_END();
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    FMU_BEGIN(c, "fmi2GetInteger", FMU_MASK_GET);
    FMU_CHECK(fmu_no_variables(FMU_BASE, FMU_FN, "Integer", vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    FMU_BEGIN(c, "fmi2SetInteger", FMU_MASK_SET);
    FMU_CHECK(fmu_no_variables(FMU_BASE, FMU_FN, "Integer", vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    pid_instance *inst = (pid_instance *)c;
    size_t k;
    FMU_BEGIN(c, "fmi2GetBoolean", FMU_MASK_GET);
    if (fmu_check_array_args(FMU_BASE, FMU_FN, vr, nvr, value)) FMU_CHECK(fmi2Error);
    for (k = 0; k < nvr; k++) {
        if (vr[k] != PID_VR_DOM)
            FMU_FAIL(fmi2Error, "unknown value reference %u of type Boolean", (unsigned)vr[k]);
        value[k] = inst->v.p.derivative_on_measurement ? fmi2True : fmi2False;
    }
    FMU_END();
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    pid_instance *inst = (pid_instance *)c;
    size_t k;
    FMU_BEGIN(c, "fmi2SetBoolean", FMU_MASK_SET);
    if (fmu_check_array_args(FMU_BASE, FMU_FN, vr, nvr, value)) FMU_CHECK(fmi2Error);
    for (k = 0; k < nvr; k++) {
        if (vr[k] != PID_VR_DOM)
            FMU_FAIL(fmi2Error, "unknown value reference %u of type Boolean", (unsigned)vr[k]);
        if (FMU_BASE->state == FMU_ST_STEP_COMPLETE)
            FMU_FAIL(fmi2Error, "parameter derivative_on_measurement is fixed: set it before "
                                "fmi2ExitInitializationMode");
        inst->v.p.derivative_on_measurement = value[k] ? 1 : 0;
    }
    FMU_END();
}

/* ---- stepping ---- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[]) {
    FMU_BEGIN(c, "fmi2SetRealInputDerivatives", FMU_MASK_SET_INPUT_DERIVATIVES);
    (void)vr; (void)order; (void)value;
    if (nvr > 0) FMU_FAIL(fmi2Error, "not supported (canInterpolateInputs is false)");
    FMU_END();
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[]) {
    FMU_BEGIN(c, "fmi2GetRealOutputDerivatives", FMU_MASK_GET_OUTPUT_DERIVATIVES);
    (void)vr; (void)order; (void)value;
    if (nvr > 0) FMU_FAIL(fmi2Error, "not supported (maxOutputDerivativeOrder is 0)");
    FMU_END();
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentCommunicationPoint) {
    pid_instance *inst = (pid_instance *)c;
    const double t = currentCommunicationPoint, h = communicationStepSize;
    FMU_BEGIN(c, "fmi2DoStep", FMU_MASK_DO_STEP);
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (!isfinite(t) || fabs(t - inst->v.time) > 1e-9 * fmax(1.0, fabs(inst->v.time)))
        FMU_FAIL(fmi2Error, "currentCommunicationPoint = %.17g, but the FMU is at t = %.17g",
                 t, inst->v.time);
    if (!(h > 0.0) || !isfinite(h))
        FMU_FAIL(fmi2Error, "communicationStepSize = %g must be positive and finite", h);
    pid_step(&inst->v.p, &inst->v.s, inst->v.r, inst->v.y, h);
    inst->v.time = t + h;
    FMU_BASE->time = inst->v.time;
    FMU_END();
}

/* ---- FMU state ---- */

static void snapshot_take(pid_instance *inst, pid_snapshot *snap) {
    *snap = inst->v;
    snap->fmi_state = inst->base.state;
    snap->terminated = inst->base.terminated;
}

static void snapshot_put(pid_instance *inst, const pid_snapshot *snap) {
    inst->v = *snap;
    inst->base.state = snap->fmi_state;
    inst->base.terminated = snap->terminated;
    inst->base.time = snap->time;
}

/* *FMUstate, allocated first if it is NULL; NULL when out of memory. */
static pid_snapshot *snapshot_slot(const fmu_base *b, fmi2FMUstate *FMUstate) {
    if (*FMUstate == NULL) *FMUstate = fmu_alloc(&b->cb, 1, sizeof(pid_snapshot));
    return (pid_snapshot *)*FMUstate;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    pid_instance *inst = (pid_instance *)c;
    pid_snapshot *snap;
    FMU_BEGIN(c, "fmi2GetFMUstate", FMU_MASK_GET_FMU_STATE);
    if (FMUstate == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate pointer");
    snap = snapshot_slot(FMU_BASE, FMUstate);
    if (snap == NULL) FMU_FAIL(fmi2Error, "out of memory");
    snapshot_take(inst, snap);
    FMU_END();
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    FMU_BEGIN(c, "fmi2SetFMUstate", FMU_MASK_SET_FMU_STATE);
    if (FMUstate == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    snapshot_put((pid_instance *)c, (const pid_snapshot *)FMUstate);
    FMU_END();
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    FMU_BEGIN(c, "fmi2FreeFMUstate", FMU_MASK_GET_FMU_STATE);
    if (FMUstate != NULL && *FMUstate != NULL) {
        fmu_free(&FMU_BASE->cb, *FMUstate);
        *FMUstate = NULL;
    }
    FMU_END();
}

/* Versioned layout, no pointers: magic, version, size (uint32), then the
   fields one by one (doubles and int32 in host byte order). */
static void serialize(fmu_buf *b, pid_snapshot *s, int out) {
    uint32_t magic = PID_STATE_MAGIC, version = PID_STATE_VERSION, size = 0;
    int32_t dom = s->p.derivative_on_measurement, started = s->s.started;
    int32_t fmi_state = (int32_t)s->fmi_state, term = s->terminated;
    double *d[] = {&s->p.Kp, &s->p.Ki, &s->p.Kd, &s->p.u_min, &s->p.u_max, &s->p.T_f,
                   &s->s.h_prev, &s->time};
    size_t k;
#define IO(ptr, n) (out ? fmu_buf_put(b, (ptr), (n)) : fmu_buf_get(b, (ptr), (n)))
    IO(&magic, 4); IO(&version, 4); IO(&size, 4);
    for (k = 0; k < sizeof d / sizeof d[0]; k++) IO(d[k], 8);
    IO(s->s.integral, sizeof s->s.integral);
    IO(s->s.v_prev, sizeof s->s.v_prev);
    IO(s->s.x_filt, sizeof s->s.x_filt);
    IO(s->r, sizeof s->r);
    IO(s->y, sizeof s->y);
    IO(&dom, 4); IO(&started, 4); IO(&fmi_state, 4); IO(&term, 4);
#undef IO
    if (!out) {
        s->p.derivative_on_measurement = dom;
        s->s.started = started;
        s->fmi_state = (unsigned)fmi_state;
        s->terminated = term;
        if (magic != PID_STATE_MAGIC || version != PID_STATE_VERSION) b->ok = 0;
    }
}

static size_t serialized_size(void) {
    pid_snapshot s;
    fmu_buf b = {NULL, 0, 0, 1};
    memset(&s, 0, sizeof s);
    serialize(&b, &s, 1);
    return b.pos;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    FMU_BEGIN(c, "fmi2SerializedFMUstateSize", FMU_MASK_SERIALIZE);
    if (FMUstate == NULL || size == NULL) FMU_FAIL(fmi2Error, "NULL argument");
    *size = serialized_size();
    FMU_END();
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte data[],
                                 size_t size) {
    fmu_buf b;
    FMU_BEGIN(c, "fmi2SerializeFMUstate", FMU_MASK_SERIALIZE);
    if (FMUstate == NULL || data == NULL) FMU_FAIL(fmi2Error, "NULL argument");
    if (size != serialized_size())
        FMU_FAIL(fmi2Error, "buffer of %lu bytes, expected %lu", (unsigned long)size,
                 (unsigned long)serialized_size());
    b.data = (unsigned char *)data; b.size = size; b.pos = 0; b.ok = 1;
    serialize(&b, (pid_snapshot *)FMUstate, 1);
    {
        uint32_t sz = (uint32_t)size;
        memcpy(data + 8, &sz, 4);
    }
    if (!b.ok) FMU_FAIL(fmi2Error, "serialisation overflow");
    FMU_END();
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[],
                                   size_t size, fmi2FMUstate *FMUstate) {
    pid_snapshot tmp, *snap;
    fmu_buf b;
    uint32_t sz;
    FMU_BEGIN(c, "fmi2DeSerializeFMUstate", FMU_MASK_SERIALIZE);
    if (serializedState == NULL || FMUstate == NULL) FMU_FAIL(fmi2Error, "NULL argument");
    if (size != serialized_size())
        FMU_FAIL(fmi2Error, "serialised state of %lu bytes, expected %lu",
                 (unsigned long)size, (unsigned long)serialized_size());
    memcpy(&sz, serializedState + 8, 4);
    if (sz != size) FMU_FAIL(fmi2Error, "serialised state records size %u, got %lu",
                             (unsigned)sz, (unsigned long)size);
    memset(&tmp, 0, sizeof tmp);
    b.data = (unsigned char *)(uintptr_t)serializedState; b.size = size; b.pos = 0; b.ok = 1;
    serialize(&b, &tmp, 0);
    if (!b.ok) FMU_FAIL(fmi2Error, "not a JointPID state of version %u", PID_STATE_VERSION);
    snap = snapshot_slot(FMU_BASE, FMUstate);
    if (snap == NULL) FMU_FAIL(fmi2Error, "out of memory");
    *snap = tmp;
    FMU_END();
}
