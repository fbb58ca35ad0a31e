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

/* version 1 was the layout before the common header and the value array */
static const fmu_state_layout layout = {PID_MODEL_NAME, {'J', 'P', 'I', 'D'}, 2, PID_VR_END};

typedef struct {
    uint32_t fmu_state;
    double time;
    double v[PID_VR_END];
    double integral[PID_N], v_prev[PID_N], x_filt[PID_N], h_prev;
    int32_t started;
} payload;

/* Every field through one function, so that writing, reading and counting
   agree by construction. */
#define io(b, x, n) fmu_state_io(b, x, n, reading)

static void transfer(fmu_buf *b, payload *p, int reading)
{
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

size_t pid_fmu_state_size(void)
{
    fmu_buf b;
    payload p;
    memset(&p, 0, sizeof p);
    fmu_state_open_count(&b, &layout);
    transfer(&b, &p, 0);
    return b.pos;
}

int pid_fmu_state_write(const pid_instance *inst, unsigned char *buf, size_t size)
{
    fmu_buf b;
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
    if (size != pid_fmu_state_size()) return -1;
    fmu_state_open_write(&b, &layout, buf, size);
    transfer(&b, &p, 0);
    return b.ok && b.pos == size ? 0 : -1;
}

/* Every value a value of its variable's type (as the setters take them),
   the law's state finite. */
static int check_contents(const payload *p, char *msg, size_t msg_size)
{
    char name[64];
    int k, i;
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
    for (i = 0; i < PID_N; i++)
        if (!isfinite(p->integral[i]) || !isfinite(p->v_prev[i]) || !isfinite(p->x_filt[i])) {
            snprintf(msg, msg_size, "non-finite law state of channel %d in the saved state", i + 1);
            return -1;
        }
    if (!isfinite(p->h_prev) || (p->started != 0 && p->started != 1)) {
        snprintf(msg, msg_size, "invalid law state in the saved state");
        return -1;
    }
    return 0;
}

static int read_all(const unsigned char *buf, size_t size, payload *p, char *msg, size_t msg_size)
{
    fmu_buf b;
    if (fmu_state_open_read(&b, &layout, buf, size, pid_fmu_state_size(), msg, msg_size) != 0)
        return -1;
    transfer(&b, p, 1);
    if (fmu_state_close_read(&b, msg, msg_size) != 0) return -1;
    if (fmu_state_check_fmi_state(p->fmu_state, msg, msg_size) != 0) return -1;
    return check_contents(p, msg, msg_size);
}

int pid_fmu_state_check(const unsigned char *buf, size_t size, char *msg, size_t msg_size)
{
    payload p;
    return read_all(buf, size, &p, msg, msg_size);
}

void pid_fmu_state_read(pid_instance *inst, const unsigned char *buf, size_t size)
{
    payload p;
    char msg[256];
    if (read_all(buf, size, &p, msg, sizeof msg) != 0) return;
    inst->base.state = p.fmu_state;
    inst->base.time = p.time;
    memcpy(inst->v, p.v, sizeof p.v);
    memcpy(inst->s.integral, p.integral, sizeof p.integral);
    memcpy(inst->s.v_prev, p.v_prev, sizeof p.v_prev);
    memcpy(inst->s.x_filt, p.x_filt, sizeof p.x_filt);
    inst->s.h_prev = p.h_prev;
    inst->s.started = p.started;
}
