/* checks.c -- the rules for what enters an instance from outside: variable
   values (the setters), the experiment (fmi2SetupExperiment), the motion
   state (the start values at initialisation) and, made of the same rules, a
   saved state that fmi2SetFMUstate is to restore. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "arm_fmu.h"

enum { CHECK_MSG_SIZE = 2048 };

/* Appends one printf-formatted line to msg (truncated at size). */
static void add_line(char *msg, size_t size, size_t *used, const char *fmt, ...) FMU_PRINTF(4, 5);
static void add_line(char *msg, size_t size, size_t *used, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (msg == NULL || *used + 1 >= size) return;
    va_start(ap, fmt);
    n = vsnprintf(msg + *used, size - *used, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    *used += (size_t)n;
    if (*used + 1 < size) {
        msg[(*used)++] = '\n';
        msg[*used] = '\0';
    } else {
        *used = size - 1;
    }
}

static void clear(char *msg, size_t size, size_t *used)
{
    *used = 0;
    if (msg != NULL && size > 0) msg[0] = '\0';
}

const char *arm_fmu_value_problem(arm_fmu_vr vr, double x)
{
    const fmu_var *row = fmu_var_find(&arm_fmu_table, vr, NULL);
    return row != NULL ? fmu_var_value_problem(row, x) : "of no variable";
}

/* The name of the variable element vr. */
static const char *name_of(arm_fmu_vr vr, char buf[64])
{
    return fmu_vars_name(&arm_fmu_table, vr, buf, 64);
}

static int check_experiment(int tolerance_defined, double tolerance, double start, int stop_defined,
                            double stop, char *msg, size_t size, size_t *used)
{
    int count = 0;
    if (!isfinite(start)) {
        add_line(msg, size, used, "startTime = %g: not finite", start);
        count++;
    }
    if (tolerance_defined && !(tolerance > 0 && tolerance < 1)) {
        add_line(msg, size, used, "tolerance = %g: must be in (0, 1)", tolerance);
        count++;
    }
    if (stop_defined && !(stop >= start)) {
        add_line(msg, size, used, "stopTime = %g: must be >= startTime = %g", stop, start);
        count++;
    }
    return count;
}

int arm_fmu_check_experiment(int tolerance_defined, double tolerance, double start,
                             int stop_defined, double stop, char *msg, size_t size)
{
    size_t used;
    clear(msg, size, &used);
    return check_experiment(tolerance_defined, tolerance, start, stop_defined, stop, msg, size,
                            &used);
}

static int check_motion(const arm_params p[ARM_FMU_NSEC], const double y[ARM_INTEG_NY],
                        arm_fmu_vr l_vr, arm_fmu_vr ldot_vr, char *msg, size_t size, size_t *used)
{
    int count = 0, i;
    /* the names are formatted only for a problem: model exchange checks every
       state it is given, at each derivative evaluation */
    for (i = 0; i < ARM_FMU_NQ; i++) {
        char l[64], ldot[64], L0[64];
        const double L0_i = p[i / 3].L0; /* of actuator i's section */
        if (!isfinite(y[i])) {
            add_line(msg, size, used, "%s = %g: not a finite number",
                     name_of((arm_fmu_vr)(l_vr + i), l), y[i]);
            count++;
        } else if (!(L0_i + y[i] > 0)) {
            name_of((arm_fmu_vr)(l_vr + i), l);
            name_of((arm_fmu_vr)(VR_L0 + i / 3), L0);
            add_line(msg, size, used,
                     "%s = %g: %s + %s must be > 0 (%s = %g): an actuator of "
                     "positive length",
                     l, y[i], L0, l, L0, L0_i);
            count++;
        }
        if (!isfinite(y[ARM_FMU_NQ + i])) {
            add_line(msg, size, used, "%s = %g: not a finite number",
                     name_of((arm_fmu_vr)(ldot_vr + i), ldot), y[ARM_FMU_NQ + i]);
            count++;
        }
    }
    return count;
}

int arm_fmu_check_motion(const arm_params p[ARM_FMU_NSEC], const double y[ARM_INTEG_NY],
                         arm_fmu_vr l_vr, arm_fmu_vr ldot_vr, char *msg, size_t size)
{
    size_t used;
    clear(msg, size, &used);
    return check_motion(p, y, l_vr, ldot_vr, msg, size, &used);
}

int arm_fmu_saved_initialised(const arm_fmu_saved *s)
{
    return (s->fmu_state &
            (FMU_ST_STEP_COMPLETE | FMU_ST_STEP_FAILED | FMU_ST_TERMINATED | FMU_ST_ERROR)) != 0;
}

/* The input of the last step: the rules of the input variables. */
static int check_last_input(const arm_integ_snapshot *g, char *msg, size_t size, size_t *used)
{
    int count = 0, i;
    for (i = 0; i < ARM_INTEG_NU; i++) {
        const arm_fmu_vr vr = (arm_fmu_vr)arm_fmu_input_vr(i);
        char name[64];
        const char *why = arm_fmu_value_problem(vr, g->tau[i]);
        name_of(vr, name);
        if (why != NULL) {
            add_line(msg, size, used, "%s of the last step = %g: %s", name, g->tau[i], why);
            count++;
        }
        why = arm_fmu_value_problem(vr, g->dtau[i]);
        if (why != NULL) {
            add_line(msg, size, used, "der(%s) of the last step = %g: %s", name, g->dtau[i], why);
            count++;
        }
    }
    return count;
}

/* The times: the FMU's time after its start (and before its stop time),
   and for an initialised state the solver's time since the start that
   denotes the same instant, as doStep's communication point must. */
static int check_times(const arm_fmu_saved *s, char *msg, size_t size, size_t *used)
{
    const arm_integ_snapshot *g = &s->integ;
    const double slack = fmu_time_slack(s->time);
    if (!isfinite(s->time)) {
        add_line(msg, size, used, "time = %g: not finite", s->time);
        return 1;
    }
    if (!isfinite(s->start_time)) return 0; /* reported with the experiment */
    if (!(s->time >= s->start_time - slack)) {
        add_line(msg, size, used, "time = %.17g: before the start time %.17g", s->time,
                 s->start_time);
        return 1;
    }
    if (s->stop_time_defined && !(s->time <= s->stop_time + slack)) {
        add_line(msg, size, used, "time = %.17g: after the stop time %.17g", s->time, s->stop_time);
        return 1;
    }
    if (!arm_fmu_saved_initialised(s)) {
        if (s->time == s->start_time) return 0;
        add_line(msg, size, used,
                 "time = %.17g: before initialisation it is the start time "
                 "%.17g",
                 s->time, s->start_time);
        return 1;
    }
    if (!(isfinite(g->t) && g->t >= -slack && fabs(s->start_time + g->t - s->time) <= slack)) {
        add_line(msg, size, used,
                 "time = %.17g does not match the solver's time %.17g s "
                 "since the start time %.17g",
                 s->time, g->t, s->start_time);
        return 1;
    }
    if (!(isfinite(g->t_tau) && g->t_tau >= -slack && g->t_tau <= g->t)) {
        add_line(msg, size, used,
                 "the last step's start time %.17g s since the start: not "
                 "within 0..%.17g",
                 g->t_tau, g->t);
        return 1;
    }
    return 0;
}

int arm_fmu_check_saved(const arm_fmu_saved *s, char *msg, size_t size)
{
    size_t used;
    int count = 0, i;
    char name[64];
    clear(msg, size, &used);
    for (i = 0; i < VR_COUNT; i++) {
        const char *why = arm_fmu_value_problem((arm_fmu_vr)i, s->v[i]);
        if (why != NULL) {
            add_line(msg, size, &used, "%s = %g: %s", name_of((arm_fmu_vr)i, name), s->v[i], why);
            count++;
        }
    }
    for (i = 0; i < ARM_FMU_NU; i++) {
        const arm_fmu_vr vr = (arm_fmu_vr)arm_fmu_input_vr(i);
        const char *why = arm_fmu_value_problem(vr, s->dtau[i]);
        if (why != NULL) {
            add_line(msg, size, &used, "der(%s) = %g: %s", name_of(vr, name), s->dtau[i], why);
            count++;
        }
    }
    count += check_experiment(s->tolerance_defined, s->tolerance, s->start_time,
                              s->stop_time_defined, s->stop_time, msg, size, &used);
    count += check_times(s, msg, size, &used);
    if (arm_fmu_saved_initialised(s)) count += check_last_input(&s->integ, msg, size, &used);
    return count;
}

void arm_fmu_section_param_name(const char *base, int actuator, char *buf, size_t size)
{
    if (ARM_FMU_NSEC > 1)
        snprintf(buf, size, "%s[%d]", base, actuator / 3 + 1);
    else
        snprintf(buf, size, "%s", base);
}

/* Logs each "name = value: reason" line of msg as "<fn>: <what>: <line>". */
void arm_fmu_log_lines(const arm_instance *inst, const char *fn, const char *what, const char *msg)
{
    char prefix[64];
    snprintf(prefix, sizeof prefix, "%s: ", what);
    fmu_log_lines(&inst->base, fn, prefix, msg);
}

/* The start state: l_start, ldot_start. */
void arm_fmu_initial_state(const arm_instance *inst, double y[ARM_INTEG_NY])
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
 * stays at y). Every parameter set the table's ranges allow and the model
 * evaluates this way is accepted; one that only overflows (K_b = 1.1e307
 * gives infinite forces as soon as the arm bends, m0 = 1e300 an infinite mass
 * matrix) is refused at initialisation instead of failing at the first step.
 */
int arm_fmu_evaluates(const arm_chain *chain, const double y[ARM_INTEG_NY])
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

/* Whether valid parameters in tmp's values give a model that evaluates at
   their start state (into tmp->chain); 0 for parameters that are not valid. */
static int evaluates_with(arm_instance *tmp)
{
    char msg[256];
    arm_params p[ARM_FMU_NSEC];
    double y0[ARM_INTEG_NY];
    arm_fmu_params(tmp, p);
    if (arm_fmu_init_chain(p, &tmp->chain, msg, sizeof msg) != 0) return 0;
    arm_fmu_initial_state(tmp, y0);
    return arm_fmu_evaluates(&tmp->chain, y0);
}

/* The parameters that the model cannot be evaluated with (arm_fmu_evaluates):
   each one whose start value alone makes it evaluate again, named in msg;
   else one line that says so. */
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
fmi2Status arm_fmu_check_params(arm_instance *inst, const char *fn)
{
    char msg[CHECK_MSG_SIZE];
    arm_params p[ARM_FMU_NSEC];
    double y0[ARM_INTEG_NY];
    int bad;
    arm_fmu_params(inst, p);
    bad = arm_fmu_init_chain(p, &inst->chain, msg, sizeof msg);
    if (bad != 0) arm_fmu_log_lines(inst, fn, "invalid parameter", msg);
    if (arm_fmu_check_solver(inst, msg, sizeof msg) != 0) {
        arm_fmu_log_lines(inst, fn, "invalid parameter", msg);
        bad = 1;
    }
    arm_fmu_initial_state(inst, y0);
    if (bad == 0 && arm_fmu_check_motion(p, y0, VR_L_START, VR_LDOT_START, msg, sizeof msg) != 0) {
        arm_fmu_log_lines(inst, fn, "invalid parameter", msg);
        bad = 1;
    }
    if (bad == 0 && !arm_fmu_evaluates(&inst->chain, y0)) {
        name_unevaluable(inst, msg, sizeof msg);
        arm_fmu_log_lines(inst, fn, "invalid parameter", msg);
        bad = 1;
    }
    return bad ? fmi2Error : fmi2OK;
}
