/*
 * pid_fmu.h -- the JointPID FMU's instance and its internal functions.
 *
 *   pid_params_table.h  the law's parameters (one source of truth)
 *   pid_variables.h     the variable table, with the parameters inside
 *   pid_vars.c          rows, start values, parameters from the values
 *   pid_state.c         FMU states: serialise (versioned byte layout)
 *   pid_fmu.c           the FMI 2.0 functions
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
} pid_instance;

/* FMU state snapshots (pid_state.c). */
size_t pid_fmu_state_size(void);
int pid_fmu_state_write(const pid_instance *inst, unsigned char *buf, size_t size);
/* Checks magic, version, byte order, size and contents. 0, or -1 with msg. */
int pid_fmu_state_check(const unsigned char *buf, size_t size, char *msg, size_t msg_size);
/* Fills FMI state, time, values and law state of inst (not p) from a
   buffer that pid_fmu_state_check accepted. */
void pid_fmu_state_read(pid_instance *inst, const unsigned char *buf, size_t size);

#endif /* PID_FMU_H */
