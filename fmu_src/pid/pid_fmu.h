/*
 * pid_fmu.h -- the JointPID FMU's instance and its internal functions.
 *
 *   pid_params_table.h  the law's parameters (one source of truth)
 *   pid_variables.h     the variable table, with the parameters inside
 *   pid_vars.c          rows, start values, parameters from the values
 *   pid_state.c         FMU states: serialise (versioned byte layout)
 *   pid_fmu.c           the FMI 2.0 functions
 *   pid_me.c            the continuous law in model exchange
 *   pid_law.c           the law itself (no FMI)
 */
#ifndef PID_FMU_H
#define PID_FMU_H

#include <stddef.h>

#include "fmu_common.h"
#include "pid_law.h"
#include "pid_variables.h"

typedef struct {
    fmu_base base;        /* first member (see fmu_common.h) */
    double v[PID_VR_END]; /* every variable's value by value reference (Boolean 0/1) */
    pid_params p;         /* from v, valid from fmi2ExitInitializationMode on */
    pid_state s;
    double z[PID_CT_NZ]; /* the continuous law's event indicators, last evaluated */
} pid_instance;

/* The continuous law (pid_me.c). */
/* Initial states: integral 0, the filter settled at the current inputs. */
void pid_fmu_me_start(pid_instance *inst, const pid_params *p);
/* Evaluates the law at the inputs and the states in v under p: writes the
   derivatives (and u if set_u) into v, the event indicators into z. Logs a
   failure. */
fmi2Status pid_fmu_law(pid_instance *inst, const char *fn, const pid_params *p, int set_u);

/* FMU state snapshots (pid_state.c). */
/* The work of fmi2GetFMUstate: the instance serialised into *FMUstate
   (reused if not NULL). Logs what fails. */
fmi2Status pid_fmu_state_take(const pid_instance *inst, const char *fn, fmi2FMUstate *FMUstate);
/* Checks a serialised state as the setters, fmi2SetupExperiment and the
   initialisation check what they take in: the layout (magic, version, byte
   order, size), a JointPID FMI state, a finite time, every value of its
   type, a law state the law can be in (pid_state_check: the initial one
   before initialisation) and, once initialised, valid parameters. 0, or -1
   with "invalid ...: reason" in msg (a multi-line list for parameters). */
int pid_fmu_state_check(const unsigned char *buf, size_t size, char *msg, size_t msg_size);
/* Restores FMI state, time, values, law state and parameters of inst from
   a buffer after the checks of pid_fmu_state_check; on -1 (msg) inst is as
   it was. */
int pid_fmu_state_restore(pid_instance *inst, const unsigned char *buf, size_t size, char *msg,
                          size_t msg_size);

#endif /* PID_FMU_H */
