/* outputs.c -- the FMU's outputs from the integrator state and the core:
   l and ldot after every step, the others on demand. */
#include <math.h>
#include <string.h>

#include "arm_fmu.h"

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
