/*
 * state.c -- the serialised FMU state of ContinuumArm.
 *
 * Byte layout (native byte order, checked by a marker; no pointers):
 *   header   fmu_state.h's: char magic[4] "CARM", uint32 version, uint32
 *            byte-order marker 0x01020304, uint32 total size, uint32 VR_COUNT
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
#include "fmu_state.h"

/* version 2: the solver's times relative to the start time */
static const fmu_state_layout layout = {ARM_FMU_MODEL_NAME, {'C', 'A', 'R', 'M'}, 2, VR_COUNT};

/* Every field through one function, so that writing, reading and counting
   agree by construction. */
#define io(b, x, n) fmu_state_io(b, x, n, reading)

/* The payload in the layout's fixed-width types: converted to them before
   writing, from them after reading. */
static void transfer(fmu_buf *b, arm_fmu_saved *p, int reading)
{
    const arm_integ_snapshot *g = &p->integ;
    uint32_t fmu_state = p->fmu_state;
    int32_t tolerance_defined = p->tolerance_defined, stop_time_defined = p->stop_time_defined;
    int64_t stats[ARM_INTEG_NSTATS] = {g->stats.steps,     g->stats.rhs_evals,
                                       g->stats.jac_evals, g->stats.err_test_fails,
                                       g->stats.restarts,  g->stats.roots};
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

#undef io

size_t arm_fmu_state_size(void)
{
    fmu_buf b;
    arm_fmu_saved p;
    memset(&p, 0, sizeof p);
    fmu_state_open_count(&b, &layout);
    transfer(&b, &p, 0);
    return b.pos;
}

int arm_fmu_state_write(const arm_fmu_saved *saved, unsigned char *buf, size_t size)
{
    fmu_buf b;
    arm_fmu_saved p = *saved; /* transfer takes a writable one (it also reads) */
    if (size != arm_fmu_state_size()) return -1;
    fmu_state_open_write(&b, &layout, buf, size);
    transfer(&b, &p, 0);
    return b.ok && b.pos == size ? 0 : -1;
}

int arm_fmu_state_read(const unsigned char *buf, size_t size, arm_fmu_saved *p, char *msg,
                       size_t msg_size)
{
    fmu_buf b;
    const arm_integ_stats *st = &p->integ.stats;
    if (fmu_state_open_read(&b, &layout, buf, size, arm_fmu_state_size(), msg, msg_size) != 0)
        return -1;
    memset(p, 0, sizeof *p);
    transfer(&b, p, 1);
    if (fmu_state_close_read(&b, msg, msg_size) != 0) return -1;
    if (fmu_state_check_fmi_state(p->fmu_state, msg, msg_size) != 0) return -1;
    if (st->steps < 0 || st->rhs_evals < 0 || st->jac_evals < 0 || st->err_test_fails < 0 ||
        st->restarts < 0 || st->roots < 0) {
        snprintf(msg, msg_size, "negative solver statistics in the saved state");
        return -1;
    }
    return 0;
}
