/*
 * state.c -- the serialised FMU state of ContinuumArm.
 *
 * Byte layout (native byte order, checked by a marker; no pointers):
 *   header   char magic[4] "CARM", uint32 version, uint32 byte-order marker
 *            0x01020304, uint32 total size, uint32 VR_COUNT
 *   payload  uint32 FMI state bit, double time,
 *            double v[VR_COUNT] (every variable), double der(tau_e)[3],
 *            int32 tolerance_defined, double tolerance, double start_time,
 *            int32 stop_time_defined, double stop_time,
 *            then the integrator's arm_integ_snapshot: double t, double y[6]
 *            (l, ldot), double tau[3], dtau[3], t_tau (the input of the last
 *            step), int64 statistics[6] (the arm_integ_stats fields in order)
 *
 * Version 2: t and t_tau are times since start_time (the integrator's time),
 * no longer absolute times. A state is only read by the version that wrote it.
 *
 * CVODE's history (Nordsieck array, step size, order) is not part of it: a
 * restored instance restarts CVODE at the saved time. Saving makes the live
 * instance restart there too (arm_integ_save), so both continue
 * bit-identically.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "arm_fmu.h"

#define STATE_MAGIC "CARM"
enum { STATE_VERSION = 2 }; /* 2: the solver's times relative to the start time */
static const uint32_t BYTE_ORDER_MARK = 0x01020304u;

/* Every field through one function, so that writing, reading and counting
   agree by construction. */
static void io_field(fmu_buf *b, void *x, size_t n, int reading) {
    if (reading) fmu_buf_get(b, x, n);
    else fmu_buf_put(b, x, n);
}

#define io(b, x, n) io_field(b, x, n, reading)

/* The payload in the layout's fixed-width types: converted to them before
   writing, from them after reading. */
static void transfer(fmu_buf *b, arm_fmu_saved *p, int reading) {
    const arm_integ_snapshot *g = &p->integ;
    uint32_t fmu_state = p->fmu_state;
    int32_t tolerance_defined = p->tolerance_defined, stop_time_defined = p->stop_time_defined;
    int64_t stats[ARM_INTEG_NSTATS] = {g->stats.steps, g->stats.rhs_evals, g->stats.jac_evals,
                                       g->stats.err_test_fails, g->stats.restarts,
                                       g->stats.roots};
    io(b, &fmu_state, sizeof fmu_state);
    io(b, &p->time, sizeof p->time);
    io(b, p->v, sizeof p->v);
    io(b, p->dtau, sizeof p->dtau);
    io(b, &tolerance_defined, sizeof tolerance_defined);
    io(b, &p->tolerance, sizeof p->tolerance);
    io(b, &p->start_time, sizeof p->start_time);
    io(b, &stop_time_defined, sizeof stop_time_defined);
    io(b, &p->stop_time, sizeof p->stop_time);
    io(b, &p->integ.t, sizeof p->integ.t);
    io(b, p->integ.y, sizeof p->integ.y);
    io(b, p->integ.tau, sizeof p->integ.tau);
    io(b, p->integ.dtau, sizeof p->integ.dtau);
    io(b, &p->integ.t_tau, sizeof p->integ.t_tau);
    io(b, stats, sizeof stats);
    if (!reading) return;
    p->fmu_state = fmu_state;
    p->tolerance_defined = tolerance_defined;
    p->stop_time_defined = stop_time_defined;
    p->integ.stats.steps = (long)stats[0];
    p->integ.stats.rhs_evals = (long)stats[1];
    p->integ.stats.jac_evals = (long)stats[2];
    p->integ.stats.err_test_fails = (long)stats[3];
    p->integ.stats.restarts = (long)stats[4];
    p->integ.stats.roots = (long)stats[5];
}

static void header(fmu_buf *b, uint32_t *version, uint32_t *bom, uint32_t *size,
                   uint32_t *count, char magic[4], int reading) {
    io(b, magic, 4);
    io(b, version, sizeof *version);
    io(b, bom, sizeof *bom);
    io(b, size, sizeof *size);
    io(b, count, sizeof *count);
}

#undef io

size_t arm_fmu_state_size(void) {
    fmu_buf b = {NULL, 0, 0, 1};
    arm_fmu_saved p;
    uint32_t version = 0, bom = 0, size = 0, count = 0;
    char magic[4] = {0, 0, 0, 0};
    memset(&p, 0, sizeof p);
    header(&b, &version, &bom, &size, &count, magic, 0);
    transfer(&b, &p, 0);
    return b.pos;
}

int arm_fmu_state_write(const arm_fmu_saved *saved, unsigned char *buf, size_t size) {
    fmu_buf b;
    arm_fmu_saved p = *saved; /* transfer takes a writable one (it also reads) */
    uint32_t version = STATE_VERSION, bom = BYTE_ORDER_MARK, total = (uint32_t)size,
             count = VR_COUNT;
    char magic[4];
    memcpy(magic, STATE_MAGIC, 4);
    if (size != arm_fmu_state_size()) return -1;
    b.data = buf;
    b.size = size;
    b.pos = 0;
    b.ok = 1;
    header(&b, &version, &bom, &total, &count, magic, 0);
    transfer(&b, &p, 0);
    return b.ok && b.pos == size ? 0 : -1;
}

int arm_fmu_state_read(const unsigned char *buf, size_t size, arm_fmu_saved *p, char *msg,
                       size_t msg_size) {
    fmu_buf b;
    uint32_t version = 0, bom = 0, total = 0, count = 0;
    char magic[4];
    const uint32_t valid_states = FMU_ST_INSTANTIATED | FMU_ST_INIT_MODE | FMU_ST_STEP_COMPLETE |
                                  FMU_ST_STEP_FAILED | FMU_ST_TERMINATED | FMU_ST_ERROR;
    const arm_integ_stats *st = &p->integ.stats;
    if (buf == NULL || size != arm_fmu_state_size()) {
        snprintf(msg, msg_size, "serialised state of %lu bytes: expected %lu",
                 (unsigned long)size, (unsigned long)arm_fmu_state_size());
        return -1;
    }
    b.data = (unsigned char *)buf; /* only read */
    b.size = size;
    b.pos = 0;
    b.ok = 1;
    header(&b, &version, &bom, &total, &count, magic, 1);
    if (memcmp(magic, STATE_MAGIC, 4) != 0) {
        snprintf(msg, msg_size, "not a ContinuumArm state (bad magic)");
        return -1;
    }
    if (bom != BYTE_ORDER_MARK) {
        snprintf(msg, msg_size, "state written with another byte order");
        return -1;
    }
    if (version != STATE_VERSION || total != size || count != VR_COUNT) {
        snprintf(msg, msg_size,
                 "state layout version %u (size %u, %u variables) does not match version %d "
                 "(size %lu, %d variables)", (unsigned)version, (unsigned)total,
                 (unsigned)count, STATE_VERSION, (unsigned long)size, (int)VR_COUNT);
        return -1;
    }
    memset(p, 0, sizeof *p);
    transfer(&b, p, 1);
    if (!b.ok || b.pos != size) {
        snprintf(msg, msg_size, "truncated state");
        return -1;
    }
    if ((p->fmu_state & valid_states) == 0 || (p->fmu_state & (p->fmu_state - 1)) != 0) {
        snprintf(msg, msg_size, "invalid FMI state %u in the saved state", (unsigned)p->fmu_state);
        return -1;
    }
    if (st->steps < 0 || st->rhs_evals < 0 || st->jac_evals < 0 || st->err_test_fails < 0 ||
        st->restarts < 0 || st->roots < 0) {
        snprintf(msg, msg_size, "negative solver statistics in the saved state");
        return -1;
    }
    return 0;
}
