/*
 * state.c -- the serialised FMU state of the arm FMUs (NQ = ARM_FMU_NQ
 * actuators, NU = NQ + 3 inputs: tau_e, then F_tip).
 *
 * Byte layout (native byte order, checked by a marker; no pointers):
 *   header   fmu_state.h's: char magic[4] "CARM", uint32 version, uint32
 *            byte-order marker 0x01020304, uint32 total size, uint32 VR_COUNT
 *   payload  uint32 FMI state bit, double time,
 *            double v[VR_COUNT] (every variable), double der(u)[NU],
 *            int32 tolerance_defined, double tolerance, double start_time,
 *            int32 stop_time_defined, double stop_time,
 *            then the integrator's arm_integ_snapshot: double t, double y[2 NQ]
 *            (l, ldot), double u[NU], du[NU], t_tau (the input of the last
 *            step), int64 statistics[6] (the arm_integ_stats fields in the
 *            order of ARM_FMU_STATS)
 *
 * Version 2: t and t_tau are times since start_time (the integrator's time),
 * no longer absolute times. Version 3: the input F_tip (in v, der(u), u, du).
 * Version 4: the outputs p_end (in v).
 * A state is only read by the version that wrote it.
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

/* Every counter of arm_integ_stats is in ARM_FMU_STATS (and so in the layout). */
#define STAT_ONE(ctx, id, name, field, desc) +1
typedef char arm_fmu_stats_listed[(0 ARM_FMU_STATS(STAT_ONE, ~)) == ARM_INTEG_NSTATS ? 1 : -1];
#undef STAT_ONE

#define io(b, x, n) fmu_state_io(b, x, n, reading)

/* The payload in the layout's fixed-width types: converted to them before
   writing, from them after reading. */
static void transfer(fmu_buf *b, void *payload, int reading)
{
    arm_fmu_saved *p = (arm_fmu_saved *)payload;
    const arm_integ_snapshot *g = &p->integ;
    uint32_t fmu_state = p->fmu_state;
    int32_t tolerance_defined = p->tolerance_defined, stop_time_defined = p->stop_time_defined;
#define STAT_GET(g, id, name, field, desc) (g)->stats.field,
    int64_t stats[ARM_INTEG_NSTATS] = {ARM_FMU_STATS(STAT_GET, g)};
#undef STAT_GET
    int k = 0;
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
#define STAT_SET(g, id, name, field, desc) (g)->stats.field = (long)stats[k++];
    ARM_FMU_STATS(STAT_SET, &p->integ)
#undef STAT_SET
}

#undef io

/* version 4: with p_end */
static const fmu_state_layout layout = {ARM_FMU_MODEL_NAME, {'C', 'A', 'R', 'M'},  4,
                                        VR_COUNT,           sizeof(arm_fmu_saved), transfer};

fmi2Status arm_fmu_state_take(const fmu_base *b, const char *fn, const arm_fmu_saved *saved,
                              fmi2FMUstate *FMUstate)
{
    arm_fmu_saved p = *saved; /* transfer takes a writable one (it also reads) */
    return fmu_snapshot_take(b, fn, &layout, &p, FMUstate);
}

int arm_fmu_state_read(const unsigned char *buf, size_t size, arm_fmu_saved *p, char *msg,
                       size_t msg_size)
{
    const arm_integ_stats *st = &p->integ.stats;
    if (fmu_state_read(&layout, p, buf, size, msg, msg_size) != 0) return -1;
    if (fmu_state_check_fmi_state(p->fmu_state, msg, msg_size) != 0) return -1;
    if (st->steps < 0 || st->rhs_evals < 0 || st->jac_evals < 0 || st->err_test_fails < 0 ||
        st->restarts < 0 || st->roots < 0) {
        snprintf(msg, msg_size, "negative solver statistics in the saved state");
        return -1;
    }
    return 0;
}
