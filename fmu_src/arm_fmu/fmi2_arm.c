/* fmi2_arm.c -- the FMI 2.0 Co-Simulation functions of the arm FMUs
   (ContinuumArm, ContinuumArm<N>; those not shared through fmu_common_fmi2.c). */
#include <stdio.h>
#include <string.h>

#include "arm_fmu.h"
#include "fmu_state.h"

enum { MSG_SIZE = 2048 };

static void integ_log(void *ctx, int level, const char *msg)
{
    const arm_instance *inst = (const arm_instance *)ctx;
    if (level == 0)
        fmu_log(&inst->base, fmi2OK, FMU_LOG_EVENTS, "%s", msg);
    else
        fmu_log(&inst->base, fmi2Warning, FMU_LOG_SOLVER, "%s", msg);
}

/* ---- the instance (fmi2Instantiate, fmi2Reset, fmi2FreeInstance: fmu_common_fmi2.c) ---- */

void fmu_model_reset(fmu_base *b)
{
    arm_instance *inst = (arm_instance *)b;
    arm_integ_free(&inst->integ);
    arm_fmu_start_values(inst->v);
    memset(inst->dtau, 0, sizeof inst->dtau);
    inst->tolerance_defined = 0;
    inst->tolerance = 0.0;
    inst->start_time = 0.0;
    inst->stop_time_defined = 0;
    inst->stop_time = 0.0;
    inst->base.time = 0.0;
}

static void release(fmu_base *b)
{
    arm_integ_free(&((arm_instance *)b)->integ);
}

/* fmi2SetupExperiment (fmu_common_fmi2.c): the tolerance, start and stop time, checked. */
static fmi2Status setup_experiment(fmu_base *b, const char *fn, fmi2Boolean toleranceDefined,
                                   fmi2Real tolerance, fmi2Real startTime,
                                   fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    arm_instance *inst = (arm_instance *)b;
    char msg[MSG_SIZE];
    if (arm_fmu_check_experiment(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime,
                                 msg, sizeof msg) != 0) {
        arm_fmu_log_lines(inst, fn, "invalid argument", msg);
        return fmi2Error;
    }
    inst->tolerance_defined = toleranceDefined ? 1 : 0;
    inst->tolerance = tolerance;
    inst->start_time = startTime;
    inst->stop_time_defined = stopTimeDefined ? 1 : 0;
    inst->stop_time = stopTime;
    inst->base.time = startTime;
    return fmi2OK;
}

/* fmi2Terminate (fmu_common_fmi2.c): the solver's statistics to the log. */
static void terminate(fmu_base *b)
{
    arm_integ_stats st = arm_integ_get_stats(&((arm_instance *)b)->integ);
    fmu_log(b, fmi2OK, FMU_LOG_SOLVER,
            "statistics at t = %g: %ld steps, %ld RHS evaluations, %ld Jacobians, "
            "%ld error-test failures, %ld restarts, %ld limit events",
            b->time, st.steps, st.rhs_evals, st.jac_evals, st.err_test_fails, st.restarts,
            st.roots);
}

const fmu_kind fmu_model_kind = {.model_name = ARM_FMU_MODEL_NAME,
                                 .size = sizeof(arm_instance),
                                 .guid = ARM_FMU_GUID,
                                 .vars = &arm_fmu_table,
                                 .v_offset = offsetof(arm_instance, v),
                                 .n_states = ARM_INTEG_NY,
                                 .n_event_indicators = ARM_INTEG_NROOTS,
                                 .setup_experiment = setup_experiment,
                                 .terminate = terminate,
                                 .release = release};

/* The input variables: tau_e, then F_tip. */
static void input_values(const arm_instance *inst, double u[ARM_FMU_NU])
{
    int i;
    for (i = 0; i < ARM_FMU_NU; i++) u[i] = inst->v[arm_fmu_input_vr(i)];
}

/* The integrator's settings from the (validated) parameters. */
static void integ_config(const arm_instance *inst, arm_integ_config *cfg)
{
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
    cfg->param_name = arm_fmu_section_param_name;
}

/* (Re)creates the integrator at (t0, y0) with the current input
   (inst->chain must be valid). */
static fmi2Status create_integrator(arm_instance *inst, const char *fn, const arm_integ_config *cfg,
                                    double t0, const double y0[ARM_INTEG_NY])
{
    double u[ARM_FMU_NU];
    input_values(inst, u);
    arm_integ_free(&inst->integ);
    if (arm_integ_create(&inst->integ, cfg, &inst->chain, integ_log, inst, t0, y0, u) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "solver setup failed: %s", inst->integ.msg);
        arm_integ_free(&inst->integ);
        return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2ExitInitializationMode", FMU_MASK_EXIT_INIT);
    arm_instance *inst = (arm_instance *)c;
    double y0[ARM_INTEG_NY];
    arm_integ_config cfg;
    FMU_CHECK(arm_fmu_check_params(inst, FMU_FN));
    arm_fmu_initial_state(inst, y0);
    integ_config(inst, &cfg);
    /* model exchange: the importer integrates (fmi2_arm_me.c) */
    if (FMU_BASE->type == fmi2ModelExchange) cfg.solver = ARM_SOLVER_RK4;
    FMU_CHECK(create_integrator(inst, FMU_FN, &cfg, inst->start_time, y0));
    inst->base.time = inst->start_time;
    if (arm_fmu_update_outputs(inst) != 0)
        FMU_FAIL(fmi2Error, "non-finite outputs at the start values");
    FMU_BASE->state = fmu_initialised_state(FMU_BASE);
    fmu_log(FMU_BASE, fmi2OK, FMU_LOG_EVENTS,
            "initialised at t = %g: solver %d, rtol %g, atol %g, in_water %d", inst->start_time,
            (int)cfg.solver, cfg.rtol, cfg.atol, inst->chain.section[0].p.in_water);
    FMU_END();
}

/* ---- outputs for the getters (fmu_vars_get of fmu_src/common/fmu_vars.c) ---- */

/* Whether vr[] holds an element of lddot (computed at each get: it follows
   the input, which the setters change without telling the outputs). */
static int lddot_asked(const fmi2ValueReference vr[], size_t nvr)
{
    size_t i;
    for (i = 0; i < nvr; i++)
        if (vr[i] >= VR_LDDOT && vr[i] <= VR_LDDOT_LAST_) return 1;
    return 0;
}

fmi2Status fmu_model_outputs(fmu_base *b, const char *fn, const fmi2ValueReference vr[], size_t nvr)
{
    arm_instance *inst = (arm_instance *)b;
    size_t i;
    int groups = 0;
    for (i = 0; i < nvr; i++) groups |= arm_fmu_outputs_needed((arm_fmu_vr)vr[i]);
    if (b->state == FMU_ST_INIT_MODE && fmu_vars_any_output(&arm_fmu_table, vr, nvr)) {
        const fmi2Status st = arm_fmu_init_mode_outputs(inst, fn);
        if (st != fmi2OK || !lddot_asked(vr, nvr)) return st;
    }
    if (lddot_asked(vr, nvr)) {
        double dx[ARM_INTEG_NY];
        const fmi2Status st = arm_fmu_derivatives(inst, fn, dx);
        if (st != fmi2OK) return st;
    }
    if ((groups & inst->stale) != 0 && arm_fmu_refresh_outputs(inst, groups) != 0) {
        /* model exchange: at states of the importer that the model cannot evaluate */
        const fmi2Status st = b->type == fmi2ModelExchange ? fmi2Discard : fmi2Error;
        fmu_log_status(b, st, fn, "non-finite outputs at t = %.17g", b->time);
        return st;
    }
    return fmi2OK;
}

/* ---- input derivatives (output derivatives: not provided, fmu_common_fmi2.c) ---- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    FMU_BEGIN(c, "fmi2SetRealInputDerivatives", FMU_MASK_SET_INPUT_DERIVATIVES);
    arm_instance *inst = (arm_instance *)c;
    size_t i;
    if (fmu_check_array_args(FMU_BASE, FMU_FN, vr, nvr, value) != 0) FMU_CHECK(fmi2Error);
    if (nvr > 0 && order == NULL) FMU_FAIL(fmi2Error, "NULL order");
    for (i = 0; i < nvr; i++) {
        const fmu_var *x;
        const char *why;
        char name[64];
        int elem;
        if (arm_fmu_input_index(vr[i]) < 0)
            FMU_FAIL(fmi2Error, "value reference %u is not a Real input", (unsigned)vr[i]);
        x = fmu_var_find(&arm_fmu_table, vr[i], &elem);
        fmu_var_name(x, elem, name, sizeof name);
        if (order[i] != 1)
            FMU_FAIL(fmi2Error, "order %d of %s: only order 1 is supported", (int)order[i], name);
        why = fmu_var_value_problem(x, value[i]);
        if (why != NULL) FMU_FAIL(fmi2Error, "der(%s) = %g: %s", name, value[i], why);
    }
    for (i = 0; i < nvr; i++) inst->dtau[arm_fmu_input_index(vr[i])] = value[i];
    FMU_END();
}

/* ---- stepping ---- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    FMU_BEGIN(c, "fmi2DoStep", FMU_MASK_DO_STEP);
    arm_instance *inst = (arm_instance *)c;
    arm_integ *g = &inst->integ;
    const double t = currentCommunicationPoint, h = communicationStepSize;
    double t_end, tau[ARM_FMU_NU];
    arm_integ_result res;
    (void)noSetFMUStatePriorToCurrentPoint;
    FMU_CHECK(fmu_check_step(FMU_BASE, FMU_FN, t, h));
    t_end = t + h;
    if (inst->stop_time_defined && t_end > inst->stop_time + fmu_time_slack(t_end))
        FMU_FAIL(fmi2Error, "the step to %.17g passes the stop time %.17g", t_end, inst->stop_time);
    /* the input over this step: u(t') = u + der(u) (t' - t), u = (tau_e, F_tip) */
    input_values(inst, tau);
    arm_integ_set_input(g, tau, inst->dtau);
    res = arm_integ_advance(g, t, h);
    memset(inst->dtau, 0, sizeof inst->dtau); /* derivatives hold for one step */
    if (res == ARM_INTEG_ERROR) FMU_FAIL(fmi2Error, "at t = %.17g: %s", arm_integ_time(g), g->msg);
    inst->base.time = res == ARM_INTEG_OK ? t_end : arm_integ_time(g);
    arm_fmu_update_state_outputs(inst); /* the rest on demand (the state is finite) */
    if (res == ARM_INTEG_DISCARD) {
        FMU_BASE->state = FMU_ST_STEP_FAILED;
        FMU_FAIL(fmi2Discard,
                 "the solver stopped at t = %.17g before %.17g: %s (fmi2LastSuccessfulTime "
                 "gives the time reached)",
                 inst->base.time, t_end, g->msg);
    }
    FMU_END();
}

/* ---- FMU states ---- */

/* The fields that an instance and a saved state share by name. */
#define SHARED_FIELDS(X) \
    X(v) X(dtau) X(tolerance_defined) X(tolerance) X(start_time) X(stop_time_defined) X(stop_time)
#define COPY(dst, src, f)                                              \
    do {                                                               \
        (void)sizeof(char[sizeof(dst)->f == sizeof(src)->f ? 1 : -1]); \
        memcpy(&(dst)->f, &(src)->f, sizeof(dst)->f);                  \
    } while (0);

/* The instance's FMU state. Saving restarts the live integrator at this
   point (see arm_integ_save). */
static fmi2Status capture(arm_instance *inst, const char *fn, arm_fmu_saved *s)
{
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

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    FMU_BEGIN(c, "fmi2GetFMUstate", FMU_MASK_GET_FMU_STATE);
    arm_fmu_saved saved;
    if (FMU_BASE->type == fmi2ModelExchange)
        FMU_FAIL(fmi2Error, "not provided in model exchange (canGetAndSetFMUstate is false there)");
    if (FMUstate == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate"); /* before saving restarts */
    FMU_CHECK(capture((arm_instance *)c, FMU_FN, &saved));
    FMU_CHECK(arm_fmu_state_take(FMU_BASE, FMU_FN, &saved, FMUstate));
    FMU_END();
}

/* The values of a saved state into an instance (not the integrator). */
static void load(arm_instance *inst, const arm_fmu_saved *s)
{
    inst->base.state = s->fmu_state;
    inst->base.time = s->time;
#define LOAD(f) COPY(inst, s, f)
    SHARED_FIELDS(LOAD)
#undef LOAD
}

/* Checks a saved state as the setters, fmi2SetupExperiment and the
   initialisation check what they take in, plus the state (the motion at the
   saved time and its outputs) by the start values' rules. Leaves inst as it
   is; fills *chain for an initialised state. Logs each problem. */
static fmi2Status check_saved(const arm_instance *inst, const char *fn, const arm_fmu_saved *s,
                              arm_chain *chain)
{
    char msg[MSG_SIZE];
    arm_params p[ARM_FMU_NSEC];
    arm_instance tmp = *inst; /* only for the checks that read an instance */
    if (arm_fmu_check_saved(s, msg, sizeof msg) != 0) {
        arm_fmu_log_lines(inst, fn, "invalid saved state", msg);
        return fmi2Error;
    }
    if (!arm_fmu_saved_initialised(s)) return fmi2OK;
    load(&tmp, s);
    memset(&tmp.integ, 0, sizeof tmp.integ); /* never run: holds the state for the outputs */
    if (arm_fmu_check_params(&tmp, fn) != fmi2OK) return fmi2Error;
    arm_fmu_params(&tmp, p);
    if (arm_fmu_check_motion(p, s->integ.y, VR_L, VR_LDOT, msg, sizeof msg) != 0) {
        arm_fmu_log_lines(inst, fn, "invalid saved state", msg);
        return fmi2Error;
    }
    if (!arm_fmu_evaluates(&tmp.chain, s->integ.y)) {
        fmu_log_status(&inst->base, fmi2Error, fn,
                       "invalid saved state: the model cannot be evaluated at its state "
                       "(accelerations not finite at it or a tenth of a nominal value from it)");
        return fmi2Error;
    }
    arm_integ_set_state(&tmp.integ, s->time, s->integ.y);
    if (arm_fmu_update_outputs(&tmp) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "invalid saved state: non-finite outputs");
        return fmi2Error;
    }
    *chain = tmp.chain;
    return fmi2OK;
}

/* Restores a serialised state after checking all of it: on any problem the
   instance stays as it was. Only a failed allocation while the integrator is
   rebuilt leaves it changed (then without an integrator, in the error state). */
static fmi2Status restore(arm_instance *inst, const char *fn, const unsigned char *data,
                          size_t size)
{
    char msg[MSG_SIZE];
    arm_fmu_saved s;
    arm_chain chain;
    arm_integ_config cfg;
    fmi2Status st;
    if (arm_fmu_state_read(data, size, &s, msg, sizeof msg) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "%s", msg);
        return fmi2Error;
    }
    if (check_saved(inst, fn, &s, &chain) != fmi2OK) return fmi2Error;
    load(inst, &s);
    if (!arm_fmu_saved_initialised(&s)) {
        arm_integ_free(&inst->integ);
        return fmi2OK;
    }
    inst->chain = chain;
    integ_config(inst, &cfg);
    st = create_integrator(inst, fn, &cfg, inst->start_time + s.integ.t, s.integ.y);
    if (st != fmi2OK) return st;
    arm_integ_restore(&inst->integ, &s.integ);
    arm_fmu_update_outputs(inst); /* finite: checked above */
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    FMU_BEGIN(c, "fmi2SetFMUstate", FMU_MASK_SET_FMU_STATE);
    const fmu_snapshot *s = (const fmu_snapshot *)FMUstate;
    if (FMU_BASE->type == fmi2ModelExchange)
        FMU_FAIL(fmi2Error, "not provided in model exchange (canGetAndSetFMUstate is false there)");
    if (s == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    FMU_CHECK(restore((arm_instance *)c, FMU_FN, s->data, s->size));
    FMU_END();
}

/* fmi2DeSerializeFMUstate (fmu_common_fmi2.c) takes a layout that reads. */
fmi2Status fmu_model_state_check(const fmu_base *b, const char *fn, const unsigned char *buf,
                                 size_t size)
{
    const arm_instance *inst = (const arm_instance *)b;
    char msg[MSG_SIZE];
    arm_fmu_saved s;
    arm_chain chain;
    if (arm_fmu_state_read(buf, size, &s, msg, sizeof msg) != 0) {
        fmu_log_status(b, fmi2Error, fn, "%s", msg);
        return fmi2Error;
    }
    return check_saved(inst, fn, &s, &chain);
}
