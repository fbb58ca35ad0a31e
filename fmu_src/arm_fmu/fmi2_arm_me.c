/* fmi2_arm_me.c -- the arm FMUs' answers to the model-exchange functions of
   fmu_src/common/fmu_common_me.c (ContinuumArm, ContinuumArm3, ...: any
   section count): continuous states x = (l, ldot), their derivatives (ldot,
   qddot of the chain at the inputs tau_e and F_tip), the limit crossings as
   event indicators and the states' nominal magnitudes.

   In model exchange the importer integrates: fmi2ExitInitializationMode
   creates the integrator as fixed-step RK4, which allocates nothing and is
   never advanced; it only holds the state (and the model) that the outputs
   are computed from (outputs.c), as in co-simulation. */
#include <math.h>
#include <stdio.h>

#include "arm_fmu.h"

enum { MSG_SIZE = 1024 };

/* The model and state to answer from: in initialisation mode those of the
   values set so far (checked first), later the initialised ones. */
static fmi2Status ready(arm_instance *inst, const char *fn)
{
    if (inst->base.state == FMU_ST_INIT_MODE) return arm_fmu_init_mode_outputs(inst, fn);
    if (inst->integ.chain != NULL) return fmi2OK;
    fmu_log_status(&inst->base, fmi2Error, fn, "the FMU was never initialised");
    return fmi2Error;
}

fmi2Status fmu_me_get_states(fmu_base *b, const char *fn, double x[])
{
    arm_instance *inst = (arm_instance *)b;
    int i;
    const fmi2Status st = ready(inst, fn);
    if (st != fmi2OK) return st;
    for (i = 0; i < ARM_INTEG_NY; i++) x[i] = inst->integ.y[i];
    return fmi2OK;
}

fmi2Status fmu_me_set_states(fmu_base *b, const char *fn, const double x[])
{
    arm_instance *inst = (arm_instance *)b;
    (void)fn;
    arm_integ_set_state(&inst->integ, b->time, x);
    arm_fmu_update_state_outputs(inst); /* the rest on demand */
    return fmi2OK;
}

/* Nominal magnitudes: arm_fmu_nominal_l and _ldot of each actuator's section,
   from the parameters as they are (FMI 2.0 allows the call right after
   instantiation, before any check; both are finite and >= 1e-3 for any finite
   parameters, which is all the setters take). */
fmi2Status fmu_me_nominals(fmu_base *b, const char *fn, double x[])
{
    arm_instance *inst = (arm_instance *)b;
    arm_params p[ARM_FMU_NSEC];
    int i;
    (void)fn;
    arm_fmu_params(inst, p);
    for (i = 0; i < ARM_FMU_NQ; i++) {
        x[i] = arm_fmu_nominal_l(&p[i / 3]); /* actuator i's section */
        x[ARM_FMU_NQ + i] = arm_fmu_nominal_ldot(&p[i / 3]);
    }
    return fmi2OK;
}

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
    const fmi2Status st = ready(inst, fn);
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

fmi2Status fmu_me_derivatives(fmu_base *b, const char *fn, double dx[])
{
    return arm_fmu_derivatives((arm_instance *)b, fn, dx);
}

fmi2Status fmu_me_indicators(fmu_base *b, const char *fn, double z[])
{
    arm_instance *inst = (arm_instance *)b;
    const fmi2Status st = ready(inst, fn);
    if (st != fmi2OK) return st;
    arm_integ_limit_indicators(&inst->chain, inst->integ.y, z);
    return fmi2OK;
}
