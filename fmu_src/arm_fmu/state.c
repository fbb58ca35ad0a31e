/*
 * state.c -- the serialised FMU state of ContinuumArm.
 *
 * Byte layout (native byte order, checked by a marker; no pointers):
 *   header   fmu_state.h's: magic "CARM", version, byte-order marker, total
 *            size, VR_COUNT
 *   payload  uint32 FMI state bit, double time,
 *            double v[VR_COUNT] (every variable), double der(tau_e)[3],
 *            int32 tolerance_defined, double tolerance, double start_time,
 *            int32 stop_time_defined, double stop_time,
 *            double t, double y[6] (l, ldot), double tau[3], dtau[3], t_tau
 *            (the input of the last step), int64 statistics[6]
 *
 * CVODE's history (Nordsieck array, step size, order) is not part of it: a
 * restored instance restarts CVODE at the saved time. fmi2GetFMUstate makes
 * the live instance restart there too, so both continue bit-identically.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "arm_fmu.h"
#include "fmu_state.h"

static const fmu_state_layout layout = {ARM_FMU_MODEL_NAME, {'C', 'A', 'R', 'M'}, 1, VR_COUNT};

typedef struct {
    uint32_t fmu_state;
    double time;
    double v[VR_COUNT];
    double dtau_next[ARM_NQ];
    int32_t tolerance_defined;
    double tolerance, start_time;
    int32_t stop_time_defined;
    double stop_time;
    double t, y[ARM_INTEG_NY], tau[ARM_NQ], dtau[ARM_NQ], t_tau;
    int64_t stats[6];
} payload;

/* Every field through one function, so that writing, reading and counting
   agree by construction. */
#define io(b, x, n) fmu_state_io(b, x, n, reading)

static void transfer(fmu_buf *b, payload *p, int reading) {
    io(b, &p->fmu_state, sizeof p->fmu_state);
    io(b, &p->time, sizeof p->time);
    io(b, p->v, sizeof p->v);
    io(b, p->dtau_next, sizeof p->dtau_next);
    io(b, &p->tolerance_defined, sizeof p->tolerance_defined);
    io(b, &p->tolerance, sizeof p->tolerance);
    io(b, &p->start_time, sizeof p->start_time);
    io(b, &p->stop_time_defined, sizeof p->stop_time_defined);
    io(b, &p->stop_time, sizeof p->stop_time);
    io(b, &p->t, sizeof p->t);
    io(b, p->y, sizeof p->y);
    io(b, p->tau, sizeof p->tau);
    io(b, p->dtau, sizeof p->dtau);
    io(b, &p->t_tau, sizeof p->t_tau);
    io(b, p->stats, sizeof p->stats);
}

#undef io

size_t arm_fmu_state_size(void) {
    fmu_buf b;
    payload p;
    memset(&p, 0, sizeof p);
    fmu_state_open_count(&b, &layout);
    transfer(&b, &p, 0);
    return b.pos;
}

int arm_fmu_state_write(const arm_instance *inst, unsigned char *buf, size_t size) {
    fmu_buf b;
    payload p;
    arm_integ_stats st = arm_integ_get_stats(&inst->integ);
    memset(&p, 0, sizeof p);
    p.fmu_state = inst->base.state;
    p.time = inst->base.time;
    memcpy(p.v, inst->v, sizeof p.v);
    memcpy(p.dtau_next, inst->dtau, sizeof p.dtau_next);
    p.tolerance_defined = inst->tolerance_defined;
    p.tolerance = inst->tolerance;
    p.start_time = inst->start_time;
    p.stop_time_defined = inst->stop_time_defined;
    p.stop_time = inst->stop_time;
    p.t = inst->integ.t;
    memcpy(p.y, inst->integ.y, sizeof p.y);
    memcpy(p.tau, inst->integ.tau, sizeof p.tau);
    memcpy(p.dtau, inst->integ.dtau, sizeof p.dtau);
    p.t_tau = inst->integ.t_tau;
    p.stats[0] = st.steps;
    p.stats[1] = st.rhs_evals;
    p.stats[2] = st.jac_evals;
    p.stats[3] = st.err_test_fails;
    p.stats[4] = st.restarts;
    p.stats[5] = st.roots;
    if (size != arm_fmu_state_size()) return -1;
    fmu_state_open_write(&b, &layout, buf, size);
    transfer(&b, &p, 0);
    return b.ok && b.pos == size ? 0 : -1;
}

static int read_all(const unsigned char *buf, size_t size, payload *p, char *msg,
                    size_t msg_size) {
    fmu_buf b;
    int i;
    if (fmu_state_open_read(&b, &layout, buf, size, arm_fmu_state_size(), msg, msg_size) != 0)
        return -1;
    transfer(&b, p, 1);
    if (fmu_state_close_read(&b, msg, msg_size) != 0) return -1;
    if (fmu_state_check_fmi_state(p->fmu_state, msg, msg_size) != 0) return -1;
    for (i = 0; i < 6; i++)
        if (p->stats[i] < 0) {
            snprintf(msg, msg_size, "negative solver statistics in the saved state");
            return -1;
        }
    return 0;
}

int arm_fmu_state_check(const unsigned char *buf, size_t size, char *msg, size_t msg_size) {
    payload p;
    return read_all(buf, size, &p, msg, msg_size);
}

void arm_fmu_state_read(arm_instance *inst, const unsigned char *buf, size_t size) {
    payload p;
    char msg[256];
    if (read_all(buf, size, &p, msg, sizeof msg) != 0) return;
    inst->base.state = p.fmu_state;
    inst->base.time = p.time;
    memcpy(inst->v, p.v, sizeof p.v);
    memcpy(inst->dtau, p.dtau_next, sizeof p.dtau_next);
    inst->tolerance_defined = p.tolerance_defined;
    inst->tolerance = p.tolerance;
    inst->start_time = p.start_time;
    inst->stop_time_defined = p.stop_time_defined;
    inst->stop_time = p.stop_time;
    inst->integ.t = p.t;
    memcpy(inst->integ.y, p.y, sizeof p.y);
    memcpy(inst->integ.tau, p.tau, sizeof p.tau);
    memcpy(inst->integ.dtau, p.dtau, sizeof p.dtau);
    inst->integ.t_tau = p.t_tau;
    inst->integ.stats.steps = p.stats[0];
    inst->integ.stats.rhs_evals = p.stats[1];
    inst->integ.stats.jac_evals = p.stats[2];
    inst->integ.stats.err_test_fails = p.stats[3];
    inst->integ.stats.restarts = p.stats[4];
    inst->integ.stats.roots = p.stats[5];
}
