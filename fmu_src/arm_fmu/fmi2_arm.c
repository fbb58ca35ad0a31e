/* fmi2_arm.c -- the FMI 2.0 Co-Simulation functions of the arm FMUs
   (ContinuumArm, ContinuumArm<N>; those not shared through fmu_common_fmi2.c). */
#include <math.h>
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

/* Logs each "name = value: reason" line of msg as "<fn>: <what>: <line>". */
static void log_lines(const arm_instance *inst, const char *fn, const char *what, const char *msg)
{
    char prefix[64];
    snprintf(prefix, sizeof prefix, "%s: ", what);
    fmu_log_lines(&inst->base, fn, prefix, msg);
}

/* ---- the instance (fmi2Instantiate, fmi2Reset, fmi2FreeInstance: fmu_common_fmi2.c) ---- */

const fmu_kind fmu_model_kind = {ARM_FMU_MODEL_NAME, sizeof(arm_instance),      ARM_FMU_GUID,
                                 &arm_fmu_table,     offsetof(arm_instance, v), ARM_INTEG_NY,
                                 ARM_INTEG_NROOTS};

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

void fmu_model_release(fmu_base *b)
{
    arm_integ_free(&((arm_instance *)b)->integ);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    FMU_BEGIN(c, "fmi2SetupExperiment", FMU_MASK_SETUP_EXPERIMENT);
    arm_instance *inst = (arm_instance *)c;
    char msg[MSG_SIZE];
    if (arm_fmu_check_experiment(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime,
                                 msg, sizeof msg) != 0) {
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

static void initial_state(const arm_instance *inst, double y[ARM_INTEG_NY])
{
    int i;
    for (i = 0; i < ARM_FMU_NQ; i++) {
        y[i] = inst->v[VR_L_START + i];
        y[ARM_FMU_NQ + i] = inst->v[VR_LDOT_START + i];
    }
}

/*
 * Whether the model can be evaluated around the motion state y without input
 * (the parameters' own model; an input that it cannot take is a failure of
 * the step that takes it): finite accelerations at y, and at y moved both
 * ways by a tenth of each state's nominal value times the weights (1, -0.3,
 * -0.6) of the section's three actuators (a bend in both planes and a little
 * extension, at the nominal rates; an actuator that would lose its length
 * stays at y). Every parameter set the table's ranges allow and the
 * model evaluates this way is accepted; one that only overflows (K_b = 1.1e307
 * gives infinite forces as soon as an actuator moves, m0 = 1e300 an infinite
 * mass matrix) is refused here, at initialisation, instead of failing at the
 * first step.
 */
static int evaluates(const arm_chain *chain, const double y[ARM_INTEG_NY])
{
    static const double shift[3] = {0.0, 0.1, -0.1}, weight[3] = {1.0, -0.3, -0.6};
    const double u[ARM_FMU_NU] = {0.0};
    double q[ARM_FMU_NQ], qdot[ARM_FMU_NQ], qddot[ARM_FMU_NQ];
    int k, i;
    for (k = 0; k < 3; k++) {
        for (i = 0; i < ARM_FMU_NQ; i++) {
            const arm_params *p = &chain->section[i / 3].p;
            const double s = shift[k] * weight[i % 3];
            q[i] = y[i] + s * arm_fmu_nominal_l(p);
            if (!(p->L0 + q[i] > 0)) q[i] = y[i];
            qdot[i] = y[ARM_FMU_NQ + i] + s * arm_fmu_nominal_ldot(p);
        }
        if (arm_chain_qddot(chain, q, qdot, u, u + ARM_FMU_NQ, qddot) != 0) return 0;
        for (i = 0; i < ARM_FMU_NQ; i++)
            if (!isfinite(qddot[i])) return 0;
    }
    return 1;
}

/* The chain of valid parameters v and whether it evaluates at their start
   state; 0 for parameters that are not valid. */
static int evaluates_with(arm_instance *tmp)
{
    char msg[256];
    arm_params p[ARM_FMU_NSEC];
    double y0[ARM_INTEG_NY];
    arm_fmu_params(tmp, p);
    if (arm_fmu_init_chain(p, &tmp->chain, msg, sizeof msg) != 0) return 0;
    initial_state(tmp, y0);
    return evaluates(&tmp->chain, y0);
}

/* The parameters that the model cannot be evaluated with (evaluates()): each
   one whose start value alone makes it evaluate again, named in msg; else
   one line that says so. */
static void name_unevaluable(const arm_instance *inst, char *msg, size_t size)
{
    arm_instance tmp = *inst; /* only its values and chain are used */
    double start[VR_COUNT];
    size_t used = 0;
    int r, e;
    msg[0] = '\0';
    arm_fmu_start_values(start);
    for (r = 0; r < ARM_FMU_NROWS; r++) {
        const fmu_var *x = &arm_fmu_vars[r];
        if (x->causality != FMU_PARAMETER) continue;
        for (e = 0; e < x->p.count; e++) {
            const fmi2ValueReference vr = x->vr + (fmi2ValueReference)e;
            char name[64];
            int ok;
            if (inst->v[vr] == start[vr]) continue;
            tmp.v[vr] = start[vr];
            ok = evaluates_with(&tmp);
            tmp.v[vr] = inst->v[vr];
            if (!ok || used + 1 >= size) continue;
            fmu_var_name(x, e, name, sizeof name);
            used += (size_t)snprintf(msg + used, size - used,
                                     "%s = %g: the model cannot be evaluated with it (its "
                                     "accelerations overflow at the start state or a tenth of "
                                     "a nominal value from it; with %s = %g they do not)\n",
                                     name, inst->v[vr], name, start[vr]);
            if (used >= size) used = size - 1;
        }
    }
    if (used == 0)
        snprintf(msg, size,
                 "the model cannot be evaluated with these parameters (its accelerations "
                 "overflow at the start state or a tenth of a nominal value from it), and no "
                 "single parameter at its start value changes that");
}

/* Validates all parameters, the solver settings and the start values, and
   fills inst->chain; logs each problem. */
static fmi2Status check_params(arm_instance *inst, const char *fn)
{
    char msg[MSG_SIZE];
    arm_params p[ARM_FMU_NSEC];
    double y0[ARM_INTEG_NY];
    int bad;
    arm_fmu_params(inst, p);
    bad = arm_fmu_init_chain(p, &inst->chain, msg, sizeof msg);
    if (bad != 0) log_lines(inst, fn, "invalid parameter", msg);
    if (arm_fmu_check_solver(inst, msg, sizeof msg) != 0) {
        log_lines(inst, fn, "invalid parameter", msg);
        bad = 1;
    }
    initial_state(inst, y0);
    if (bad == 0 && arm_fmu_check_motion(p, y0, VR_L_START, VR_LDOT_START, msg, sizeof msg) != 0) {
        log_lines(inst, fn, "invalid parameter", msg);
        bad = 1;
    }
    if (bad == 0 && !evaluates(&inst->chain, y0)) {
        name_unevaluable(inst, msg, sizeof msg);
        log_lines(inst, fn, "invalid parameter", msg);
        bad = 1;
    }
    return bad ? fmi2Error : fmi2OK;
}

/* The input variables: tau_e, then F_tip. */
static void input_values(const arm_instance *inst, double u[ARM_FMU_NU])
{
    int i;
    for (i = 0; i < ARM_FMU_NU; i++) u[i] = inst->v[arm_fmu_input_vr(i)];
}

/* Outputs during initialisation mode: from the start values. */
fmi2Status arm_fmu_init_mode_outputs(arm_instance *inst, const char *fn)
{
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
    FMU_CHECK(check_params(inst, FMU_FN));
    initial_state(inst, y0);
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

fmi2Status fmi2Terminate(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2Terminate", FMU_MASK_TERMINATE);
    arm_integ_stats st = arm_integ_get_stats(&((arm_instance *)c)->integ);
    fmu_log(FMU_BASE, fmi2OK, FMU_LOG_SOLVER,
            "statistics at t = %g: %ld steps, %ld RHS evaluations, %ld Jacobians, "
            "%ld error-test failures, %ld restarts, %ld limit events",
            FMU_BASE->time, st.steps, st.rhs_evals, st.jac_evals, st.err_test_fails, st.restarts,
            st.roots);
    FMU_BASE->state = FMU_ST_TERMINATED;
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
        log_lines(inst, fn, "invalid saved state", msg);
        return fmi2Error;
    }
    if (!arm_fmu_saved_initialised(s)) return fmi2OK;
    load(&tmp, s);
    memset(&tmp.integ, 0, sizeof tmp.integ); /* never run: holds the state for the outputs */
    if (check_params(&tmp, fn) != fmi2OK) return fmi2Error;
    arm_fmu_params(&tmp, p);
    if (arm_fmu_check_motion(p, s->integ.y, VR_L, VR_LDOT, msg, sizeof msg) != 0) {
        log_lines(inst, fn, "invalid saved state", msg);
        return fmi2Error;
    }
    if (!evaluates(&tmp.chain, s->integ.y)) {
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

/* fmi2DeSerializeFMUstate (fmu_common_fmi2.c) takes what fmi2SetFMUstate
   would restore: the layout and all of its contents (check_saved). */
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
