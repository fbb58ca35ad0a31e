/*
 * arm_fmu.h -- the ContinuumArm FMU's instance and its internal functions.
 *
 *   variables.h   the variable table (one source of truth, with the core's
 *                 parameter table inside)
 *   vars.c        rows, start values, parameters -> arm_params, own checks
 *   outputs.c     outputs from the integrator state and the core
 *   integrator.c  CVODE BDF / Adams and RK4
 *   state.c       FMU states: get, set, serialise (versioned byte layout)
 *   fmi2_arm.c    the FMI 2.0 functions
 */
#ifndef ARM_FMU_H
#define ARM_FMU_H

#include "arm.h"
#include "fmu_common.h"
#include "fmu_vars.h"
#include "integrator.h"
#include "variables.h"

typedef struct {
    fmu_base base;               /* first member (see fmu_common.h) */
    double v[VR_COUNT];          /* every variable's value, Integer and Boolean as 0/1.. */
    double dtau[ARM_NQ];         /* input derivatives for the next doStep */
    int tolerance_defined;       /* from fmi2SetupExperiment */
    double tolerance;
    double start_time;
    int stop_time_defined;
    double stop_time;
    arm_model model;             /* valid from fmi2ExitInitializationMode on */
    arm_integ integ;             /* created in fmi2ExitInitializationMode */
    int stale;                   /* ARM_FMU_STALE_* groups of outputs not yet computed */
} arm_instance;

/* Output groups computed on demand (a doStep only copies l and ldot). */
enum { ARM_FMU_STALE_SHAPE = 1, ARM_FMU_STALE_ENERGY = 2 };

/* Parameters from the variable values. */
void arm_fmu_params(const arm_instance *inst, arm_params *p);

/* Validates the FMU's own parameters (ARM_FMU_SETTINGS: start state and
   solver) by their rows; returns the number of problems, writes
   "name = value: reason" lines into msg. */
int arm_fmu_check_solver(const arm_instance *inst, char *msg, size_t size);

/* Recomputes every output from the integrator state; 0, or -1 if not finite. */
int arm_fmu_update_outputs(arm_instance *inst);
/* Copies l, ldot from the integrator state and marks the other outputs stale. */
void arm_fmu_update_state_outputs(arm_instance *inst);
/* The stale groups an output vr belongs to (0 for l, ldot, non-outputs). */
int arm_fmu_outputs_needed(arm_fmu_vr vr);
/* Computes the stale groups among `groups`; 0, or -1 if an output is not finite. */
int arm_fmu_refresh_outputs(arm_instance *inst, int groups);

/* FMU state snapshots (state.c). */
size_t arm_fmu_state_size(void);
int arm_fmu_state_write(const arm_instance *inst, unsigned char *buf, size_t size);
/* Checks magic, version, byte order, size and contents. 0, or -1 with msg. */
int arm_fmu_state_check(const unsigned char *buf, size_t size, char *msg, size_t msg_size);
/* Fills the state of inst (time, values, integrator state and statistics,
   not the callbacks) from a buffer that arm_fmu_state_check accepted. */
void arm_fmu_state_read(arm_instance *inst, const unsigned char *buf, size_t size);

#endif /* ARM_FMU_H */
