/* fmi2_arm.c -- the FMI 2.0 Co-Simulation functions of the ContinuumArm FMU
   (those not shared through fmu_common_fmi2.c). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "arm_fmu.h"

enum { MSG_SIZE = 2048 };

static const char *type_name(arm_fmu_type t) {
    return t == ARM_FMU_R ? "Real" : t == ARM_FMU_I ? "Integer" : "Boolean";
}

static void integ_log(void *ctx, int level, const char *msg) {
    const arm_instance *inst = (const arm_instance *)ctx;
    if (level == 0) fmu_log(&inst->base, fmi2OK, FMU_LOG_EVENTS, "%s", msg);
    else fmu_log(&inst->base, fmi2Warning, FMU_LOG_SOLVER, "%s", msg);
}

/* Logs each "name = value: reason" line of msg as "<fn>: <what>: <line>". */
static void log_lines(const arm_instance *inst, const char *fn, const char *what,
                      const char *msg) {
    char line[512];
    const char *p = msg;
    while (*p != '\0') {
        size_t n = strcspn(p, "\n");
        size_t k = n < sizeof line - 1 ? n : sizeof line - 1;
        memcpy(line, p, k);
        line[k] = '\0';
        if (k > 0) fmu_log_status(&inst->base, fmi2Error, fn, "%s: %s", what, line);
        p += n;
        if (*p == '\n') p++;
    }
}

static void reset_values(arm_instance *inst) {
    arm_fmu_start_values(inst->v);
    memset(inst->dtau, 0, sizeof inst->dtau);
    inst->tolerance_defined = 0;
    inst->tolerance = 0.0;
    inst->start_time = 0.0;
    inst->stop_time_defined = 0;
    inst->stop_time = 0.0;
    inst->base.time = 0.0;
    inst->base.terminated = fmi2False;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    arm_instance *inst = (arm_instance *)fmu_instance_new(
        sizeof *inst, instanceName, fmuType, fmuGUID, ARM_FMU_GUID, functions, loggingOn);
    (void)fmuResourceLocation;
    (void)visible;
    if (inst == NULL) return NULL;
    reset_values(inst);
    fmu_log(&inst->base, fmi2OK, FMU_LOG_EVENTS, "fmi2Instantiate: instance of %s created",
            ARM_FMU_MODEL_NAME);
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    arm_instance *inst = (arm_instance *)c;
    if (inst == NULL) return;
    if (fmu_check_state(&inst->base, "fmi2FreeInstance", FMU_MASK_FREE_INSTANCE) != 0 &&
        inst->base.state != FMU_ST_FATAL)
        return;
    arm_integ_free(&inst->integ);
    fmu_instance_free(&inst->base);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    FMU_BEGIN(c, "fmi2SetupExperiment", FMU_MASK_SETUP_EXPERIMENT);
    arm_instance *inst = (arm_instance *)c;
    char msg[MSG_SIZE];
    if (arm_fmu_check_experiment(toleranceDefined, tolerance, startTime, stopTimeDefined,
                                 stopTime, msg, sizeof msg) != 0) {
        log_lines(inst, FMU_FN, "invalid argument", msg);
        FMU_CHECK(fmi2Error);
    }
    inst->tolerance_defined = toleranceDefined ? 1 : 0;
    inst->tolerance = tolerance;
    inst->start_time = startTime;
    inst->stop_time_defined = stopTimeDefined ? 1 : 0;
    inst->stop_time = stopTime;
    inst->base.time = startTime;
    FMU_END();
}

static void initial_state(const arm_instance *inst, double y[ARM_INTEG_NY]) {
    int i;
    for (i = 0; i < ARM_NQ; i++) {
        y[i] = inst->v[VR_L_START_1 + i];
        y[ARM_NQ + i] = inst->v[VR_LDOT_START_1 + i];
    }
}

/* Validates all parameters, the solver settings and the start values, and
   fills inst->model; logs each problem. */
static fmi2Status check_params(arm_instance *inst, const char *fn) {
    char msg[MSG_SIZE];
    arm_params p;
    double y0[ARM_INTEG_NY];
    int bad;
    arm_fmu_params(inst, &p);
    bad = arm_model_init(&inst->model, &p, msg, sizeof msg);
    if (bad != 0) log_lines(inst, fn, "invalid parameter", msg);
    if (arm_fmu_check_solver(inst, msg, sizeof msg) != 0) {
        log_lines(inst, fn, "invalid parameter", msg);
        bad = 1;
    }
    initial_state(inst, y0);
    if (bad == 0 && arm_fmu_check_motion(&p, y0, VR_L_START_1, VR_LDOT_START_1, msg,
                                         sizeof msg) != 0) {
        log_lines(inst, fn, "invalid parameter", msg);
        bad = 1;
    }
    return bad ? fmi2Error : fmi2OK;
}

/* The input variables tau_e. */
static void input_values(const arm_instance *inst, double tau[ARM_NQ]) {
    int i;
    for (i = 0; i < ARM_NQ; i++) tau[i] = inst->v[VR_TAU_E_1 + i];
}

/* Outputs during initialisation mode: from the start values. */
static fmi2Status init_mode_outputs(arm_instance *inst, const char *fn) {
    double y0[ARM_INTEG_NY];
    fmi2Status st = check_params(inst, fn);
    if (st != fmi2OK) return st;
    initial_state(inst, y0);
    arm_integ_set_state(&inst->integ, inst->start_time, y0); /* not created yet */
    if (arm_fmu_update_outputs(inst) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "non-finite outputs at the start values");
        return fmi2Error;
    }
    return fmi2OK;
}

/* The integrator's settings from the (validated) parameters. */
static void integ_config(const arm_instance *inst, arm_integ_config *cfg) {
    memset(cfg, 0, sizeof *cfg);
    cfg->solver = (arm_solver_kind)(int)inst->v[VR_SOLVER];
    cfg->rtol = inst->tolerance_defined ? inst->tolerance : inst->v[VR_RTOL];
    cfg->atol = inst->v[VR_ATOL];
    cfg->h_max = inst->v[VR_H_MAX];
    cfg->rk4_substeps = (int)inst->v[VR_RK4_SUBSTEPS];
    cfg->limit_events = inst->v[VR_LIMIT_EVENTS] != 0;
    cfg->overstep = inst->v[VR_OVERSTEP] != 0;
    cfg->t_stop_defined = inst->stop_time_defined;
    cfg->t_stop = inst->stop_time;
    cfg->t_origin = inst->start_time;
}

/* (Re)creates the integrator at (t0, y0) with the current input
   (inst->model must be valid). */
static fmi2Status create_integrator(arm_instance *inst, const char *fn,
                                    const arm_integ_config *cfg, double t0,
                                    const double y0[ARM_INTEG_NY]) {
    double tau[ARM_NQ];
    input_values(inst, tau);
    arm_integ_free(&inst->integ);
    if (arm_integ_create(&inst->integ, cfg, &inst->model, integ_log, inst, t0, y0, tau) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "solver setup failed: %s", inst->integ.msg);
        arm_integ_free(&inst->integ);
        return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    FMU_BEGIN(c, "fmi2ExitInitializationMode", FMU_MASK_EXIT_INIT);
    arm_instance *inst = (arm_instance *)c;
    double y0[ARM_INTEG_NY];
    arm_integ_config cfg;
    FMU_CHECK(check_params(inst, FMU_FN));
    initial_state(inst, y0);
    integ_config(inst, &cfg);
    FMU_CHECK(create_integrator(inst, FMU_FN, &cfg, inst->start_time, y0));
    inst->base.time = inst->start_time;
    if (arm_fmu_update_outputs(inst) != 0)
        FMU_FAIL(fmi2Error, "non-finite outputs at the start values");
    FMU_BASE->state = FMU_ST_STEP_COMPLETE;
    fmu_log(FMU_BASE, fmi2OK, FMU_LOG_EVENTS,
            "initialised at t = %g: solver %d, rtol %g, atol %g, in_water %d",
            inst->start_time, (int)cfg.solver, cfg.rtol, cfg.atol, inst->model.p.in_water);
    FMU_END();
}

fmi2Status fmi2Terminate(fmi2Component c) {
    FMU_BEGIN(c, "fmi2Terminate", FMU_MASK_TERMINATE);
    arm_integ_stats st = arm_integ_get_stats(&((arm_instance *)c)->integ);
    fmu_log(FMU_BASE, fmi2OK, FMU_LOG_SOLVER,
            "statistics at t = %g: %ld steps, %ld RHS evaluations, %ld Jacobians, "
            "%ld error-test failures, %ld restarts, %ld limit events", FMU_BASE->time,
            st.steps, st.rhs_evals, st.jac_evals, st.err_test_fails, st.restarts, st.roots);
    FMU_BASE->state = FMU_ST_TERMINATED;
    FMU_END();
}

fmi2Status fmi2Reset(fmi2Component c) {
    FMU_BEGIN(c, "fmi2Reset", FMU_MASK_RESET);
    arm_instance *inst = (arm_instance *)c;
    arm_integ_free(&inst->integ);
    reset_values(inst);
    FMU_BASE->state = FMU_ST_INSTANTIATED;
    FMU_END();
}

/* ---- getters and setters ---- */

static int is_output(arm_fmu_vr vr) { return arm_fmu_vars[vr].causality == ARM_FMU_OUT; }

/* 0 if vr names a variable of the given type, else logs "unknown value reference", -1. */
static int check_var(const arm_instance *inst, const char *fn, arm_fmu_type type,
                     fmi2ValueReference vr) {
    if (fmu_check_vr_range(&inst->base, fn, type_name(type), vr, 0, VR_COUNT) != 0) return -1;
    if (arm_fmu_vars[vr].type != type) {
        fmu_log_status(&inst->base, fmi2Error, fn,
                       "unknown value reference %u of type %s (%s is %s)", (unsigned)vr,
                       type_name(type), arm_fmu_vars[vr].name, type_name(arm_fmu_vars[vr].type));
        return -1;
    }
    return 0;
}

static fmi2Status get_values(arm_instance *inst, const char *fn, arm_fmu_type type,
                             const fmi2ValueReference vr[], size_t nvr, void *value) {
    size_t i;
    int need_outputs = 0, groups = 0;
    if (fmu_check_array_args(&inst->base, fn, vr, nvr, value) != 0) return fmi2Error;
    for (i = 0; i < nvr; i++) {
        if (check_var(inst, fn, type, vr[i]) != 0) return fmi2Error;
        if (is_output((arm_fmu_vr)vr[i])) need_outputs = 1;
        groups |= arm_fmu_outputs_needed((arm_fmu_vr)vr[i]);
    }
    if (need_outputs && inst->base.state == FMU_ST_INIT_MODE) {
        fmi2Status st = init_mode_outputs(inst, fn);
        if (st != fmi2OK) return st;
    } else if ((groups & inst->stale) != 0 && arm_fmu_refresh_outputs(inst, groups) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "non-finite outputs at t = %.17g",
                       inst->base.time);
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++)
        if (!isfinite(inst->v[vr[i]])) {
            fmu_log_status(&inst->base, fmi2Error, fn, "%s = %g at t = %.17g: not a finite number",
                           arm_fmu_vars[vr[i]].name, inst->v[vr[i]], inst->base.time);
            return fmi2Error;
        }
    for (i = 0; i < nvr; i++) {
        double x = inst->v[vr[i]];
        switch (type) {
        case ARM_FMU_R: ((fmi2Real *)value)[i] = x; break;
        case ARM_FMU_I:
            ((fmi2Integer *)value)[i] = x > 2147483647.0 ? 2147483647 : (fmi2Integer)x;
            break;
        case ARM_FMU_B: ((fmi2Boolean *)value)[i] = x != 0 ? fmi2True : fmi2False; break;
        }
    }
    return fmi2OK;
}

static fmi2Status set_values(arm_instance *inst, const char *fn, arm_fmu_type type,
                             const fmi2ValueReference vr[], size_t nvr, const void *value) {
    size_t i;
    if (fmu_check_array_args(&inst->base, fn, vr, nvr, value) != 0) return fmi2Error;
    /* check everything first: a failed call changes nothing */
    for (i = 0; i < nvr; i++) {
        const arm_fmu_var_info *info;
        if (check_var(inst, fn, type, vr[i]) != 0) return fmi2Error;
        info = &arm_fmu_vars[vr[i]];
        if (info->causality == ARM_FMU_OUT) {
            fmu_log_status(&inst->base, fmi2Error, fn, "%s is an output: it cannot be set",
                           info->name);
            return fmi2Error;
        }
        if (info->causality == ARM_FMU_PAR && inst->base.state != FMU_ST_INSTANTIATED &&
            inst->base.state != FMU_ST_INIT_MODE) {
            fmu_log_status(&inst->base, fmi2Error, fn,
                           "%s is a fixed parameter: set it before fmi2ExitInitializationMode",
                           info->name);
            return fmi2Error;
        }
        if (type == ARM_FMU_R) {
            const double x = ((const fmi2Real *)value)[i];
            const char *why = arm_fmu_value_problem((arm_fmu_vr)vr[i], x);
            if (why != NULL) {
                fmu_log_status(&inst->base, fmi2Error, fn, "%s = %g: %s", info->name, x, why);
                return fmi2Error;
            }
        }
    }
    for (i = 0; i < nvr; i++) {
        switch (type) {
        case ARM_FMU_R: inst->v[vr[i]] = ((const fmi2Real *)value)[i]; break;
        case ARM_FMU_I: inst->v[vr[i]] = (double)((const fmi2Integer *)value)[i]; break;
        case ARM_FMU_B: inst->v[vr[i]] = ((const fmi2Boolean *)value)[i] ? 1.0 : 0.0; break;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    FMU_BEGIN(c, "fmi2GetReal", FMU_MASK_GET);
    FMU_CHECK(get_values((arm_instance *)c, FMU_FN, ARM_FMU_R, vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    FMU_BEGIN(c, "fmi2GetInteger", FMU_MASK_GET);
    FMU_CHECK(get_values((arm_instance *)c, FMU_FN, ARM_FMU_I, vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    FMU_BEGIN(c, "fmi2GetBoolean", FMU_MASK_GET);
    FMU_CHECK(get_values((arm_instance *)c, FMU_FN, ARM_FMU_B, vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    FMU_BEGIN(c, "fmi2SetReal", FMU_MASK_SET);
    FMU_CHECK(set_values((arm_instance *)c, FMU_FN, ARM_FMU_R, vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    FMU_BEGIN(c, "fmi2SetInteger", FMU_MASK_SET);
    FMU_CHECK(set_values((arm_instance *)c, FMU_FN, ARM_FMU_I, vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    FMU_BEGIN(c, "fmi2SetBoolean", FMU_MASK_SET);
    FMU_CHECK(set_values((arm_instance *)c, FMU_FN, ARM_FMU_B, vr, nvr, value));
    FMU_END();
}

/* ---- input and output derivatives ---- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[]) {
    FMU_BEGIN(c, "fmi2SetRealInputDerivatives", FMU_MASK_SET_INPUT_DERIVATIVES);
    arm_instance *inst = (arm_instance *)c;
    size_t i;
    if (fmu_check_array_args(FMU_BASE, FMU_FN, vr, nvr, value) != 0) FMU_CHECK(fmi2Error);
    if (nvr > 0 && order == NULL) FMU_FAIL(fmi2Error, "NULL order");
    for (i = 0; i < nvr; i++) {
        if (vr[i] > VR_TAU_E_3) /* VR_TAU_E_1 is 0 */
            FMU_FAIL(fmi2Error, "value reference %u is not a Real input", (unsigned)vr[i]);
        if (order[i] != 1)
            FMU_FAIL(fmi2Error, "order %d of %s: only order 1 is supported", (int)order[i],
                     arm_fmu_vars[vr[i]].name);
        if (arm_fmu_value_problem((arm_fmu_vr)vr[i], value[i]) != NULL)
            FMU_FAIL(fmi2Error, "der(%s) = %g: %s", arm_fmu_vars[vr[i]].name, value[i],
                     arm_fmu_value_problem((arm_fmu_vr)vr[i], value[i]));
    }
    for (i = 0; i < nvr; i++) inst->dtau[vr[i] - VR_TAU_E_1] = value[i];
    FMU_END();
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[]) {
    FMU_BEGIN(c, "fmi2GetRealOutputDerivatives", FMU_MASK_GET_OUTPUT_DERIVATIVES);
    (void)vr; (void)nvr; (void)order; (void)value;
    FMU_FAIL(fmi2Error, "not provided (maxOutputDerivativeOrder is 0)");
    FMU_END();
}

/* ---- stepping ---- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    FMU_BEGIN(c, "fmi2DoStep", FMU_MASK_DO_STEP);
    arm_instance *inst = (arm_instance *)c;
    arm_integ *g = &inst->integ;
    const double t = currentCommunicationPoint, h = communicationStepSize;
    double t_end, tau[ARM_NQ];
    arm_integ_result res;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!(fabs(t - inst->base.time) <= fmu_time_slack(inst->base.time))) /* also NaN */
        FMU_FAIL(fmi2Error, "currentCommunicationPoint = %.17g does not match the time %.17g",
                 t, inst->base.time);
    if (!(h > 0) || !isfinite(h))
        FMU_FAIL(fmi2Error, "communicationStepSize = %g: must be > 0 and finite", h);
    t_end = t + h;
    if (inst->stop_time_defined && t_end > inst->stop_time + fmu_time_slack(t_end))
        FMU_FAIL(fmi2Error, "the step to %.17g passes the stop time %.17g", t_end,
                 inst->stop_time);
    /* the input over this step: tau_e(t') = tau_e + der(tau_e) (t' - t) */
    input_values(inst, tau);
    arm_integ_set_input(g, tau, inst->dtau);
    res = arm_integ_advance(g, t, h);
    memset(inst->dtau, 0, sizeof inst->dtau); /* derivatives hold for one step */
    if (res == ARM_INTEG_ERROR)
        FMU_FAIL(fmi2Error, "at t = %.17g: %s", arm_integ_time(g), g->msg);
    inst->base.time = res == ARM_INTEG_OK ? t_end : arm_integ_time(g);
    arm_fmu_update_state_outputs(inst); /* the rest on demand (the state is finite) */
    if (res == ARM_INTEG_DISCARD) {
        FMU_BASE->state = FMU_ST_STEP_FAILED;
        FMU_FAIL(fmi2Discard,
                 "the solver stopped at t = %.17g before %.17g: %s (fmi2LastSuccessfulTime "
                 "gives the time reached)", inst->base.time, t_end, g->msg);
    }
    FMU_END();
}

/* ---- FMU states ---- */

typedef struct {
    size_t size;
    unsigned char data[1]; /* size bytes: the serialised layout of state.c */
} arm_state_blob;

/* The snapshot to hold `size` bytes: `given` if it is not NULL (it must have
   that size), else a new one. NULL (logged) on a wrong size or no memory. */
static arm_state_blob *snapshot_slot(const arm_instance *inst, const char *fn,
                                   fmi2FMUstate given, size_t size) {
    arm_state_blob *s = (arm_state_blob *)given;
    if (s != NULL && s->size != size) {
        fmu_log_status(&inst->base, fmi2Error, fn, "FMUstate of the wrong size");
        return NULL;
    }
    if (s == NULL) {
        s = (arm_state_blob *)fmu_alloc(&inst->base.cb, 1, sizeof(arm_state_blob) + size);
        if (s == NULL) fmu_log_status(&inst->base, fmi2Error, fn, "out of memory");
        else s->size = size;
    }
    return s;
}

/* The fields that an instance and a saved state share by name. */
#define SHARED_FIELDS(X) \
    X(v) X(dtau) X(tolerance_defined) X(tolerance) X(start_time) X(stop_time_defined) X(stop_time)
#define COPY(dst, src, f)                                                      \
    do {                                                                       \
        (void)sizeof(char[sizeof(dst)->f == sizeof(src)->f ? 1 : -1]);         \
        memcpy(&(dst)->f, &(src)->f, sizeof(dst)->f);                          \
    } while (0);

/* The instance's FMU state. Saving restarts the live integrator at this
   point (see arm_integ_save). */
static fmi2Status capture(arm_instance *inst, const char *fn, arm_fmu_saved *s) {
    memset(s, 0, sizeof *s);
    s->fmu_state = inst->base.state;
    s->time = inst->base.time;
#define SAVE(f) COPY(s, inst, f)
    SHARED_FIELDS(SAVE)
#undef SAVE
    if (arm_integ_save(&inst->integ, &s->integ) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "saving the solver state failed: %s",
                       inst->integ.msg);
        return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    FMU_BEGIN(c, "fmi2GetFMUstate", FMU_MASK_GET_FMU_STATE);
    arm_instance *inst = (arm_instance *)c;
    const size_t size = arm_fmu_state_size();
    arm_fmu_saved saved;
    arm_state_blob *s;
    if (FMUstate == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    FMU_CHECK(capture(inst, FMU_FN, &saved));
    s = snapshot_slot(inst, FMU_FN, *FMUstate, size);
    if (s == NULL) FMU_CHECK(fmi2Error);
    if (arm_fmu_state_write(&saved, s->data, size) != 0) {
        if (*FMUstate == NULL) fmu_free(&inst->base.cb, s);
        FMU_FAIL(fmi2Error, "state layout overflow");
    }
    *FMUstate = s;
    FMU_END();
}

/* The values of a saved state into an instance (not the integrator). */
static void load(arm_instance *inst, const arm_fmu_saved *s) {
    inst->base.state = s->fmu_state;
    inst->base.time = s->time;
#define LOAD(f) COPY(inst, s, f)
    SHARED_FIELDS(LOAD)
#undef LOAD
}

/* Checks a saved state as the setters, fmi2SetupExperiment and the
   initialisation check what they take in, plus the state (the motion at the
   saved time and its outputs) by the start values' rules. Leaves inst as it
   is; fills *model for an initialised state. Logs each problem. */
static fmi2Status check_saved(const arm_instance *inst, const char *fn, const arm_fmu_saved *s,
                              arm_model *model) {
    char msg[MSG_SIZE];
    arm_instance tmp = *inst; /* only for the checks that read an instance */
    if (arm_fmu_check_saved(s, msg, sizeof msg) != 0) {
        log_lines(inst, fn, "invalid saved state", msg);
        return fmi2Error;
    }
    if (!arm_fmu_saved_initialised(s)) return fmi2OK;
    load(&tmp, s);
    memset(&tmp.integ, 0, sizeof tmp.integ); /* never run: holds the state for the outputs */
    if (check_params(&tmp, fn) != fmi2OK) return fmi2Error;
    if (arm_fmu_check_motion(&tmp.model.p, s->integ.y, VR_L_1, VR_LDOT_1, msg, sizeof msg) != 0) {
        log_lines(inst, fn, "invalid saved state", msg);
        return fmi2Error;
    }
    arm_integ_set_state(&tmp.integ, s->time, s->integ.y);
    if (arm_fmu_update_outputs(&tmp) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "invalid saved state: non-finite outputs");
        return fmi2Error;
    }
    *model = tmp.model;
    return fmi2OK;
}

/* Restores a serialised state after checking all of it: on any problem the
   instance stays as it was. Only a failed allocation while the integrator is
   rebuilt leaves it changed (then without an integrator, in the error state). */
static fmi2Status restore(arm_instance *inst, const char *fn, const unsigned char *data,
                          size_t size) {
    char msg[MSG_SIZE];
    arm_fmu_saved s;
    arm_model model;
    arm_integ_config cfg;
    fmi2Status st;
    if (arm_fmu_state_read(data, size, &s, msg, sizeof msg) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "%s", msg);
        return fmi2Error;
    }
    if (check_saved(inst, fn, &s, &model) != fmi2OK) return fmi2Error;
    load(inst, &s);
    if (!arm_fmu_saved_initialised(&s)) {
        arm_integ_free(&inst->integ);
        return fmi2OK;
    }
    inst->model = model;
    integ_config(inst, &cfg);
    st = create_integrator(inst, fn, &cfg, inst->start_time + s.integ.t, s.integ.y);
    if (st != fmi2OK) return st;
    arm_integ_restore(&inst->integ, &s.integ);
    arm_fmu_update_outputs(inst); /* finite: checked above */
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    FMU_BEGIN(c, "fmi2SetFMUstate", FMU_MASK_SET_FMU_STATE);
    const arm_state_blob *s = (const arm_state_blob *)FMUstate;
    if (s == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    FMU_CHECK(restore((arm_instance *)c, FMU_FN, s->data, s->size));
    FMU_END();
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    FMU_BEGIN(c, "fmi2FreeFMUstate", FMU_MASK_SERIALIZE);
    if (FMUstate == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    fmu_free(&FMU_BASE->cb, *FMUstate);
    *FMUstate = NULL;
    FMU_END();
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    FMU_BEGIN(c, "fmi2SerializedFMUstateSize", FMU_MASK_SERIALIZE);
    const arm_state_blob *s = (const arm_state_blob *)FMUstate;
    if (s == NULL || size == NULL) FMU_FAIL(fmi2Error, "NULL argument");
    *size = s->size;
    FMU_END();
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate,
                                 fmi2Byte serializedState[], size_t size) {
    FMU_BEGIN(c, "fmi2SerializeFMUstate", FMU_MASK_SERIALIZE);
    const arm_state_blob *s = (const arm_state_blob *)FMUstate;
    if (s == NULL || serializedState == NULL) FMU_FAIL(fmi2Error, "NULL argument");
    if (size != s->size)
        FMU_FAIL(fmi2Error, "size = %lu: the serialised state has %lu bytes",
                 (unsigned long)size, (unsigned long)s->size);
    memcpy(serializedState, s->data, s->size);
    FMU_END();
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[],
                                   size_t size, fmi2FMUstate *FMUstate) {
    FMU_BEGIN(c, "fmi2DeSerializeFMUstate", FMU_MASK_SERIALIZE);
    arm_instance *inst = (arm_instance *)c;
    arm_state_blob *s;
    arm_fmu_saved saved;
    char msg[MSG_SIZE];
    if (serializedState == NULL || FMUstate == NULL) FMU_FAIL(fmi2Error, "NULL argument");
    if (size != arm_fmu_state_size())
        FMU_FAIL(fmi2Error, "size = %lu: a ContinuumArm state has %lu bytes",
                 (unsigned long)size, (unsigned long)arm_fmu_state_size());
    if (arm_fmu_state_read((const unsigned char *)serializedState, size, &saved, msg,
                           sizeof msg) != 0)
        FMU_FAIL(fmi2Error, "%s", msg);
    s = snapshot_slot(inst, FMU_FN, *FMUstate, size);
    if (s == NULL) FMU_CHECK(fmi2Error);
    memcpy(s->data, serializedState, size);
    *FMUstate = s;
    FMU_END();
}
