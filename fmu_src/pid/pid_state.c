/*
 * pid_state.c -- the serialised FMU state of JointPID, in the form of
 * ContinuumArm's (fmu_src/arm_fmu/state.c).
 *
 * Byte layout (native byte order, checked by a marker; no pointers):
 *   header   fmu_state.h's: magic "JPID", version, byte-order marker, total
 *            size, PID_VR_END
 *   payload  uint32 FMI state bit, double time, double v[PID_VR_END] (every
 *            variable), and the law's state: double integral[3], v_prev[3],
 *            x_filt[3], h_prev, int32 started
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "fmu_state.h"
#include "pid_fmu.h"

typedef struct {
    uint32_t fmu_state;
    double time;
    double v[PID_VR_END];
    double integral[PID_N], v_prev[PID_N], x_filt[PID_N], h_prev;
    int32_t started;
} payload;

#define io(b, x, n) fmu_state_io(b, x, n, reading)

static void transfer(fmu_buf *b, void *payload_, int reading)
{
    payload *p = (payload *)payload_;
    io(b, &p->fmu_state, sizeof p->fmu_state);
    io(b, &p->time, sizeof p->time);
    io(b, p->v, sizeof p->v);
    io(b, p->integral, sizeof p->integral);
    io(b, p->v_prev, sizeof p->v_prev);
    io(b, p->x_filt, sizeof p->x_filt);
    io(b, &p->h_prev, sizeof p->h_prev);
    io(b, &p->started, sizeof p->started);
}

#undef io

/* version 1 was the layout before the common header and the value array */
static const fmu_state_layout layout = {PID_MODEL_NAME, {'J', 'P', 'I', 'D'}, 2,
                                        PID_VR_END,     sizeof(payload),      transfer};

fmi2Status pid_fmu_state_take(const pid_instance *inst, const char *fn, fmi2FMUstate *FMUstate)
{
    payload p;
    memset(&p, 0, sizeof p);
    p.fmu_state = inst->base.state;
    p.time = inst->base.time;
    memcpy(p.v, inst->v, sizeof p.v);
    memcpy(p.integral, inst->s.integral, sizeof p.integral);
    memcpy(p.v_prev, inst->s.v_prev, sizeof p.v_prev);
    memcpy(p.x_filt, inst->s.x_filt, sizeof p.x_filt);
    p.h_prev = inst->s.h_prev;
    p.started = inst->s.started;
    return fmu_snapshot_take(&inst->base, fn, &layout, &p, FMUstate);
}

/* The FMI states a JointPID instance can be saved in: any but fatal, and not
   stepFailed (its doStep never discards). */
static int check_fmi_state(uint32_t st, char *msg, size_t msg_size)
{
    if (fmu_state_check_fmi_state(st, msg, msg_size) != 0) return -1;
    if (st != FMU_ST_STEP_FAILED) return 0;
    snprintf(msg, msg_size,
             "invalid FMI state %u in the saved state (JointPID never discards a step)",
             (unsigned)st);
    return -1;
}

/* Every value a value of its variable's type (as the setters take them). */
static int check_values(const payload *p, char *msg, size_t msg_size)
{
    char name[64];
    int k, i;
    if (p->v[PID_VR_NONE_] != 0.0) {
        snprintf(msg, msg_size, "value %g at the unused value reference 0 in the saved state",
                 p->v[PID_VR_NONE_]);
        return -1;
    }
    for (k = 0; k < pid_fmu_table.n_vars; k++) {
        const fmu_var *x = &pid_fmu_vars[k];
        for (i = 0; i < x->p.count; i++) {
            const double v = p->v[x->vr + (unsigned)i];
            const char *why = fmu_var_value_problem(x, v);
            if (why != NULL) {
                fmu_var_name(x, i, name, sizeof name);
                snprintf(msg, msg_size, "%s = %g in the saved state: %s", name, v, why);
                return -1;
            }
        }
    }
    return 0;
}

static void law_state_of(const payload *p, pid_state *s)
{
    memcpy(s->integral, p->integral, sizeof s->integral);
    memcpy(s->v_prev, p->v_prev, sizeof s->v_prev);
    memcpy(s->x_filt, p->x_filt, sizeof s->x_filt);
    s->h_prev = p->h_prev;
    s->started = (int)p->started;
}

/* Whether the parameters were fixed and validated when the state was saved:
   after initialisation (in the error state only if the law has stepped: an
   error at fmi2ExitInitializationMode may have left invalid ones). */
static int initialised(uint32_t st, const pid_state *s)
{
    return (st & (FMU_ST_STEP_COMPLETE | FMU_ST_TERMINATED)) != 0 ||
           (st == FMU_ST_ERROR && s->started);
}

/* Reads and checks everything the setters, fmi2SetupExperiment and the
   initialisation would check, and the law's state: a layout of this version,
   a JointPID FMI state, a finite time, every value of its type, a law state
   the law can be in (the initial one before initialisation), and once
   initialised valid parameters (*par) under which the state holds. */
static int read_checked(const unsigned char *buf, size_t size, payload *p, pid_state *s,
                        pid_params *par, char *msg, size_t msg_size)
{
    char why[512];
    const int n = snprintf(msg, msg_size, "invalid saved state: ");
    char *rest = msg + (n > 0 && (size_t)n < msg_size ? n : 0);
    const size_t rest_size = msg_size - (size_t)(rest - msg);
    if (fmu_state_read(&layout, p, buf, size, rest, rest_size) != 0) return -1;
    if (check_fmi_state(p->fmu_state, rest, rest_size) != 0) return -1;
    if (!isfinite(p->time)) {
        snprintf(rest, rest_size, "time = %g in the saved state: not a finite number", p->time);
        return -1;
    }
    if (check_values(p, rest, rest_size) != 0) return -1;
    law_state_of(p, s);
    pid_fmu_params(p->v, par);
    if ((p->fmu_state & (FMU_ST_INSTANTIATED | FMU_ST_INIT_MODE)) != 0 && s->started) {
        snprintf(rest, rest_size, "started = 1 before initialisation");
        return -1;
    }
    if (!initialised(p->fmu_state, s)) return pid_state_check(NULL, s, rest, rest_size);
    if (pid_params_validate(par, why, sizeof why) != 0) {
        snprintf(msg, msg_size, "invalid parameter in the saved state: %s", why);
        return -1;
    }
    return pid_state_check(par, s, rest, rest_size);
}

int pid_fmu_state_check(const unsigned char *buf, size_t size, char *msg, size_t msg_size)
{
    payload p;
    pid_state s;
    pid_params par;
    return read_checked(buf, size, &p, &s, &par, msg, msg_size);
}

int pid_fmu_state_restore(pid_instance *inst, const unsigned char *buf, size_t size, char *msg,
                          size_t msg_size)
{
    payload p;
    pid_state s;
    pid_params par;
    if (read_checked(buf, size, &p, &s, &par, msg, msg_size) != 0) return -1;
    inst->base.state = p.fmu_state;
    inst->base.time = p.time;
    memcpy(inst->v, p.v, sizeof p.v);
    inst->s = s;
    inst->p = par; /* before initialisation: those set so far, not yet validated */
    return 0;
}
