/* outputs.c -- the FMU's outputs from the integrator state and the core:
   l and ldot after every step, the others on demand; the outputs in
   initialisation mode; the state derivatives (model exchange, lddot). Below
   both fmi2_arm.c and fmi2_arm_me.c, which call it and not each other. */
#include <math.h>
#include <string.h>

#include "arm_fmu.h"

enum { MSG_SIZE = 1024 };

void arm_fmu_update_state_outputs(arm_instance *inst)
{
    int i;
    for (i = 0; i < ARM_FMU_NQ; i++) {
        inst->v[VR_L + i] = inst->integ.y[i];
        inst->v[VR_LDOT + i] = inst->integ.y[ARM_FMU_NQ + i];
    }
    inst->stale = ARM_FMU_STALE_SHAPE | ARM_FMU_STALE_ENERGY;
}

int arm_fmu_outputs_needed(arm_fmu_vr vr)
{
    if (vr >= VR_PHI && vr <= VR_P_TIP_LAST_) return ARM_FMU_STALE_SHAPE;
    if (vr >= VR_P_END && vr <= VR_P_END_LAST_) return ARM_FMU_STALE_SHAPE;
    if (vr >= VR_N_STEPS && vr <= VR_N_ROOTS) return ARM_FMU_STALE_SHAPE;
    if (vr == VR_E_KIN || vr == VR_E_POT) return ARM_FMU_STALE_ENERGY;
    return 0;
}

int arm_fmu_refresh_outputs(arm_instance *inst, int groups)
{
    double *v = inst->v;
    const double *q = inst->integ.y, *qdot = inst->integ.y + ARM_FMU_NQ;
    int i;
    groups &= inst->stale;
    if (groups & ARM_FMU_STALE_SHAPE) {
        double R[9], p[3];
        arm_integ_stats st = arm_integ_get_stats(&inst->integ);
        arm_chain_tip_pose(&inst->chain, q, R, p);
        for (i = 0; i < 3; i++) v[VR_P_TIP + i] = p[i];
        for (i = 0; i < ARM_FMU_NSEC; i++) {
            const arm_shape shape = arm_chain_shape(&inst->chain, q, i);
            /* the end plate of section i: its slice at xi = 1 (the last is p_tip) */
            if (i == ARM_FMU_NSEC - 1) {
                memcpy(&v[VR_P_END + 3 * i], p, sizeof p);
            } else {
                double Rj[9];
                arm_chain_pose(&inst->chain, q, i, 1.0, Rj, &v[VR_P_END + 3 * i]);
            }
            v[VR_PHI + i] = shape.phi;
            v[VR_THETA + i] = shape.theta;
            v[VR_S + i] = shape.s;
        }
#define STAT_OUT(st, id, name, field, desc) v[VR_##id] = (double)(st).field;
        ARM_FMU_STATS(STAT_OUT, st)
#undef STAT_OUT
    }
    if (groups & ARM_FMU_STALE_ENERGY) {
        arm_energy e = arm_chain_energy(&inst->chain, q, qdot);
        v[VR_E_KIN] = e.E_kin;
        v[VR_E_POT] = e.E_pot;
    }
    inst->stale &= ~groups;
    for (i = VR_L; i <= VR_E_POT; i++)
        if (!isfinite(v[i])) return -1;
    for (i = VR_P_END; i <= VR_P_END_LAST_; i++)
        if (!isfinite(v[i])) return -1;
    return 0;
}

int arm_fmu_update_outputs(arm_instance *inst)
{
    arm_fmu_update_state_outputs(inst);
    return arm_fmu_refresh_outputs(inst, ARM_FMU_STALE_SHAPE | ARM_FMU_STALE_ENERGY);
}

/* The model and state to answer from: in initialisation mode those of the
   values set so far (checked first), later the initialised ones. */
fmi2Status arm_fmu_ready(arm_instance *inst, const char *fn)
{
    if (inst->base.state == FMU_ST_INIT_MODE) return arm_fmu_init_mode_outputs(inst, fn);
    if (inst->integ.chain != NULL) return fmi2OK;
    fmu_log_status(&inst->base, fmi2Error, fn, "the FMU was never initialised");
    return fmi2Error;
}

/* Outputs during initialisation mode: from the start values. */
fmi2Status arm_fmu_init_mode_outputs(arm_instance *inst, const char *fn)
{
    double y0[ARM_INTEG_NY];
    fmi2Status st = arm_fmu_check_params(inst, fn);
    if (st != fmi2OK) return st;
    arm_fmu_initial_state(inst, y0);
    arm_integ_set_state(&inst->integ, inst->start_time, y0); /* not created yet */
    if (arm_fmu_update_outputs(inst) != 0) {
        fmu_log_status(&inst->base, fmi2Error, fn, "non-finite outputs at the start values");
        return fmi2Error;
    }
    return fmi2OK;
}

/* dx/dt = (ldot, qddot) at the current state and input (arm_fmu.h). */
fmi2Status arm_fmu_derivatives(arm_instance *inst, const char *fn, double dx[ARM_INTEG_NY])
{
    char msg[MSG_SIZE];
    const double *y = inst->integ.y;
    arm_params p[ARM_FMU_NSEC];
    double u[ARM_FMU_NU];
    int i;
    /* where the model cannot be evaluated: fmi2Discard in model exchange (the
       states are the importer's, which may retry a smaller step), fmi2Error in
       co-simulation (they are the FMU's own, checked where they were made) */
    const fmi2Status cannot = inst->base.type == fmi2ModelExchange ? fmi2Discard : fmi2Error;
    const fmi2Status st = arm_fmu_ready(inst, fn);
    if (st != fmi2OK) return st;
    /* finite (the setters' rule) and L0 + l_i > 0: the model ends at zero length */
    arm_fmu_params(inst, p);
    if (arm_fmu_check_motion(p, y, VR_L, VR_LDOT, msg, sizeof msg) != 0) {
        fmu_log_lines_status(&inst->base, fmi2Discard, fn,
                             "outside the model at the current states: ", msg);
        return fmi2Discard;
    }
    for (i = 0; i < ARM_FMU_NU; i++) u[i] = inst->v[arm_fmu_input_vr(i)]; /* tau_e, F_tip */
    for (i = 0; i < ARM_FMU_NQ; i++) dx[i] = y[ARM_FMU_NQ + i];
    if (arm_chain_qddot(&inst->chain, y, y + ARM_FMU_NQ, u, u + ARM_FMU_NQ, dx + ARM_FMU_NQ) != 0) {
        fmu_log_status(&inst->base, cannot, fn,
                       "the model cannot be evaluated at the current states and inputs (t = "
                       "%.17g): the mass matrix is not positive definite there",
                       inst->base.time);
        return cannot;
    }
    for (i = 0; i < ARM_FMU_NQ; i++) {
        if (!isfinite(dx[ARM_FMU_NQ + i])) {
            fmu_log_status(&inst->base, cannot, fn,
                           "the model cannot be evaluated at the current states and inputs (t = "
                           "%.17g): lddot[%d] = %g, not finite",
                           inst->base.time, i + 1, dx[ARM_FMU_NQ + i]);
            return cannot;
        }
        inst->v[VR_LDDOT + i] = dx[ARM_FMU_NQ + i];
    }
    return fmi2OK;
}
