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

#include "arm_fmu.h"

enum { MSG_SIZE = 1024 };

fmi2Status fmu_me_get_states(fmu_base *b, const char *fn, double x[])
{
    arm_instance *inst = (arm_instance *)b;
    int i;
    const fmi2Status st = arm_fmu_ready(inst, fn);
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

fmi2Status fmu_me_derivatives(fmu_base *b, const char *fn, double dx[])
{
    return arm_fmu_derivatives((arm_instance *)b, fn, dx);
}

fmi2Status fmu_me_indicators(fmu_base *b, const char *fn, double z[])
{
    arm_instance *inst = (arm_instance *)b;
    const fmi2Status st = arm_fmu_ready(inst, fn);
    if (st != fmi2OK) return st;
    arm_integ_limit_indicators(&inst->chain, inst->integ.y, z);
    return fmi2OK;
}
