/* fmi2_arm.c -- the FMI 2.0 Co-Simulation functions of the ContinuumArm FMU
   (those not shared through fmu_common_fmi2.c). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "arm_fmu.h"
#include "fmu_state.h"

enum { MSG_SIZE = 2048 };

static void integ_log(void *ctx, int level, const char *msg) {
    const arm_instance *inst = (const arm_instance *)ctx;
    if (level == 0) fmu_log(&inst->base, fmi2OK, FMU_LOG_EVENTS, "%s", msg);
    else fmu_log(&inst->base, fmi2Warning, FMU_LOG_SOLVER, "%s", msg);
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
    if (!isfinite(startTime)) FMU_FAIL(fmi2Error, "startTime = %g: not finite", startTime);
    if (toleranceDefined && !(tolerance > 0 && tolerance < 1))
        FMU_FAIL(fmi2Error, "tolerance = %g: must be in (0, 1)", tolerance);
    if (stopTimeDefined && !(stopTime >= startTime))
        FMU_FAIL(fmi2Error, "stopTime = %g: must be >= startTime = %g", stopTime, startTime);
    inst->tolerance_defined = toleranceDefined ? 1 : 0;
    inst->tolerance = tolerance;
    inst->start_time = startTime;
    inst->stop_time_defined = stopTimeDefined ? 1 : 0;
    inst->stop_time = stopTime;
    inst->base.time = startTime;
    FMU_END();
}

/* Validates all parameters and fills inst->model; logs each problem. */
static fmi2Status check_params(arm_instance *inst, const char *fn) {
    char msg[MSG_SIZE];
    arm_params p;
    int bad;
    arm_fmu_params(inst, &p);
    bad = arm_model_init(&inst->model, &p, msg, sizeof msg);
    if (bad != 0) fmu_log_lines(&inst->base, fn, "invalid parameter: ", msg);
    if (arm_fmu_check_solver(inst, msg, sizeof msg) != 0) {
        fmu_log_lines(&inst->base, fn, "invalid parameter: ", msg);
        bad = 1;
    }
    return bad ? fmi2Error : fmi2OK;
}

static void initial_state(const arm_instance *inst, double y[ARM_INTEG_NY]) {
    int i;
    for (i = 0; i < ARM_NQ; i++) {
        y[i] = inst->v[VR_L_START + i];
        y[ARM_NQ + i] = inst->v[VR_LDOT_START + i];
    }
}

/* Outputs during initialisation mode: from the start values. */
static fmi2Status init_mode_outputs(arm_instance *inst, const char *fn) {
    fmi2Status st = check_params(inst, fn);
    if (st != fmi2OK) return st;
    inst->integ.model = &inst->model;
    initial_state(inst, inst->integ.y);
    if (arm_fmu_update_outputs(inst) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "non-finite outputs at the start values");
        return fmi2Error;
    }
    return fmi2OK;
}

/* Creates the integrator from the parameters (inst->model must be valid). */
static fmi2Status create_integrator(arm_instance *inst, const char *fn, double t0,
                                    const double y0[ARM_INTEG_NY]) {
    arm_integ *g = &inst->integ;
    int i;
    arm_integ_free(g);
    memset(g, 0, sizeof *g);
    g->solver = (int)inst->v[VR_SOLVER];
    g->rtol = inst->tolerance_defined ? inst->tolerance : inst->v[VR_RTOL];
    g->atol = inst->v[VR_ATOL];
    g->h_max = inst->v[VR_H_MAX];
    g->rk4_substeps = (int)inst->v[VR_RK4_SUBSTEPS];
    g->limit_events = inst->v[VR_LIMIT_EVENTS] != 0;
    g->overstep = inst->v[VR_OVERSTEP] != 0;
    g->t_stop_defined = inst->stop_time_defined;
    g->t_stop = inst->stop_time;
    g->model = &inst->model;
    g->log = integ_log;
    g->log_ctx = inst;
    for (i = 0; i < ARM_NQ; i++) {
        g->tau[i] = inst->v[VR_TAU_E + i];
        g->dtau[i] = 0.0;
    }
    g->t_tau = t0;
    if (arm_integ_create(g, t0, y0) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "solver setup failed: %s", g->msg);
        arm_integ_free(g);
        return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    FMU_BEGIN(c, "fmi2ExitInitializationMode", FMU_MASK_EXIT_INIT);
    arm_instance *inst = (arm_instance *)c;
    double y0[ARM_INTEG_NY];
    FMU_CHECK(check_params(inst, FMU_FN));
    initial_state(inst, y0);
    FMU_CHECK(create_integrator(inst, FMU_FN, inst->start_time, y0));
    inst->base.time = inst->start_time;
    if (arm_fmu_update_outputs(inst) != 0)
        FMU_FAIL(fmi2Error, "non-finite outputs at the start values");
    FMU_BASE->state = FMU_ST_STEP_COMPLETE;
    fmu_log(FMU_BASE, fmi2OK, FMU_LOG_EVENTS,
            "initialised at t = %g: solver %d, rtol %g, atol %g, in_water %d",
            inst->start_time, inst->integ.solver, inst->integ.rtol, inst->integ.atol,
            inst->model.p.in_water);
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
    memset(&inst->integ, 0, sizeof inst->integ);
    reset_values(inst);
    FMU_BASE->state = FMU_ST_INSTANTIATED;
    FMU_END();
}

/* ---- getters and setters (rows of variables.h, through fmu_vars.c) ---- */

fmi2Status fmu_model_get(fmu_base *b, const char *fn, fmu_type type,
                         const fmi2ValueReference vr[], size_t nvr, void *value) {
    arm_instance *inst = (arm_instance *)b;
    size_t i;
    int groups = 0;
    if (fmu_vars_check(b, &arm_fmu_table, fn, type, vr, nvr, value) != 0) return fmi2Error;
    for (i = 0; i < nvr; i++) groups |= arm_fmu_outputs_needed((arm_fmu_vr)vr[i]);
    if (b->state == FMU_ST_INIT_MODE && fmu_vars_any_output(&arm_fmu_table, vr, nvr)) {
        fmi2Status st = init_mode_outputs(inst, fn);
        if (st != fmi2OK) return st;
    } else if ((groups & inst->stale) != 0 && arm_fmu_refresh_outputs(inst, groups) != 0) {
        fmu_log_status(b, fmi2Error, fn, "non-finite outputs at t = %.17g", b->time);
        return fmi2Error;
    }
    fmu_vars_copy_out(inst->v, type, vr, nvr, value);
    return fmi2OK;
}

fmi2Status fmu_model_set(fmu_base *b, const char *fn, fmu_type type,
                         const fmi2ValueReference vr[], size_t nvr, const void *value) {
    return fmu_vars_set(b, &arm_fmu_table, ((arm_instance *)b)->v, fn, type, vr, nvr, value);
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
        char name[64];
        if (vr[i] - (fmi2ValueReference)VR_TAU_E >= (fmi2ValueReference)ARM_NQ)
            FMU_FAIL(fmi2Error, "value reference %u is not a Real input", (unsigned)vr[i]);
        fmu_var_name(&arm_fmu_vars[ARM_FMU_ROW_TAU_E], (int)(vr[i] - VR_TAU_E), name,
                     sizeof name);
        if (order[i] != 1)
            FMU_FAIL(fmi2Error, "order %d of %s: only order 1 is supported", (int)order[i],
                     name);
        if (!isfinite(value[i]))
            FMU_FAIL(fmi2Error, "der(%s) = %g: not a finite number", name, value[i]);
    }
    for (i = 0; i < nvr; i++) inst->dtau[vr[i] - VR_TAU_E] = value[i];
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
    double t_end;
    arm_integ_result res;
    int i, changed = 0;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!isfinite(t) || fabs(t - inst->base.time) > 1e-9 * fmax(1.0, fabs(inst->base.time)))
        FMU_FAIL(fmi2Error, "currentCommunicationPoint = %.17g does not match the time %.17g",
                 t, inst->base.time);
    if (!(h > 0) || !isfinite(h))
        FMU_FAIL(fmi2Error, "communicationStepSize = %g: must be > 0 and finite", h);
    t_end = t + h;
    if (inst->stop_time_defined && t_end > inst->stop_time + 1e-9 * fmax(1.0, fabs(t_end)))
        FMU_FAIL(fmi2Error, "the step to %.17g passes the stop time %.17g", t_end,
                 inst->stop_time);
    /* the input over this step: tau_e(t') = tau_e + der(tau_e) (t' - t) */
    for (i = 0; i < ARM_NQ; i++) {
        const double tau = inst->v[VR_TAU_E + i], dtau = inst->dtau[i];
        if (tau != g->tau[i] || dtau != g->dtau[i] || (dtau != 0 && t != g->t_tau)) changed = 1;
        g->tau[i] = tau;
        g->dtau[i] = dtau;
    }
    if (changed) g->need_restart = 1;
    g->t_tau = t;
    g->t = t; /* the host's time value, to avoid drift */
    res = arm_integ_advance(g, t_end);
    memset(inst->dtau, 0, sizeof inst->dtau); /* derivatives hold for one step */
    if (res == ARM_INTEG_ERROR) FMU_FAIL(fmi2Error, "at t = %.17g: %s", g->t, g->msg);
    inst->base.time = res == ARM_INTEG_OK ? t_end : g->t;
    arm_fmu_update_state_outputs(inst); /* the rest on demand (the state is finite) */
    if (res == ARM_INTEG_DISCARD) {
        FMU_BASE->state = FMU_ST_STEP_FAILED;
        FMU_FAIL(fmi2Discard,
                 "the solver stopped at t = %.17g before %.17g: %s (fmi2LastSuccessfulTime "
                 "gives the time reached)", g->t, t_end, g->msg);
    }
    FMU_END();
}

/* ---- FMU states ---- */

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    FMU_BEGIN(c, "fmi2GetFMUstate", FMU_MASK_GET_FMU_STATE);
    arm_instance *inst = (arm_instance *)c;
    const size_t size = arm_fmu_state_size();
    fmu_snapshot *s;
    if (FMUstate == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    s = fmu_snapshot_slot(&inst->base, FMU_FN, *FMUstate, size);
    if (s == NULL) FMU_CHECK(fmi2Error);
    if (arm_fmu_state_write(inst, s->data, size) != 0) {
        if (*FMUstate == NULL) fmu_free(&inst->base.cb, s);
        FMU_FAIL(fmi2Error, "state layout overflow");
    }
    *FMUstate = s;
    /* CVODE's history cannot be saved: the live run restarts here too, so that
       it and any run restored from this state continue bit-identically. */
    inst->integ.need_restart = 1;
    FMU_END();
}

/* Rebuilds model and integrator around a state read from a snapshot. */
static fmi2Status restore(arm_instance *inst, const char *fn, const unsigned char *data,
                          size_t size) {
    char msg[MSG_SIZE];
    if (arm_fmu_state_check(data, size, msg, sizeof msg) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "%s", msg);
        return fmi2Error;
    }
    arm_integ_free(&inst->integ);
    memset(&inst->integ, 0, sizeof inst->integ);
    arm_fmu_state_read(inst, data, size);
    if (inst->base.state & (FMU_ST_STEP_COMPLETE | FMU_ST_STEP_FAILED | FMU_ST_TERMINATED |
                            FMU_ST_ERROR)) {
        arm_integ saved = inst->integ; /* filled by arm_fmu_state_read */
        fmi2Status st = check_params(inst, fn);
        if (st != fmi2OK) return st;
        st = create_integrator(inst, fn, saved.t, saved.y);
        if (st != fmi2OK) return st;
        memcpy(inst->integ.tau, saved.tau, sizeof saved.tau);
        memcpy(inst->integ.dtau, saved.dtau, sizeof saved.dtau);
        inst->integ.t_tau = saved.t_tau;
        arm_integ_restore(&inst->integ, saved.t, saved.y, &saved.stats);
        if (arm_fmu_update_outputs(inst) != 0) {
            fmu_log_status(&inst->base, fmi2Error, fn, "non-finite outputs in the state");
            return fmi2Error;
        }
    } else {
        memset(&inst->integ, 0, sizeof inst->integ);
    }
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    FMU_BEGIN(c, "fmi2SetFMUstate", FMU_MASK_SET_FMU_STATE);
    const fmu_snapshot *s = (const fmu_snapshot *)FMUstate;
    if (s == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    FMU_CHECK(restore((arm_instance *)c, FMU_FN, s->data, s->size));
    FMU_END();
}

int fmu_model_state_check(const unsigned char *buf, size_t size, char *msg, size_t msg_size) {
    return arm_fmu_state_check(buf, size, msg, msg_size);
}
