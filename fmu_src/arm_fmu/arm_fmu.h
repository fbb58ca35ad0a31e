/*
 * arm_fmu.h -- the instance of the arm FMUs (ContinuumArm, and ContinuumArm<N>
 * of N = ARM_FMU_NSEC sections, arm_fmu_sections.h) and its internal functions.
 *
 *   variables.h   the variable table (one source of truth, with the core's
 *                 parameter table inside)
 *   vars.c        rows, start values, parameters -> arm_params, own checks
 *   outputs.c     outputs from the integrator state and the core
 *   integrator.c  CVODE BDF / Adams and RK4
 *   checks.c      the rules for values from outside (setters, experiment,
 *                 start values, restored states)
 *   state.c       the serialised FMU state (versioned byte layout)
 *   fmi2_arm.c    the FMI 2.0 functions
 *   fmi2_arm_me.c the model-exchange answers (states, derivatives, events)
 */
#ifndef ARM_FMU_H
#define ARM_FMU_H

#include "arm.h"
#include "arm_fmu_sections.h"
#include "chain.h"
#include "fmu_common.h"
#include "fmu_vars.h"
#include "integrator.h"
#include "variables.h"

typedef struct {
    fmu_base base;           /* first member (see fmu_common.h) */
    double v[VR_COUNT];      /* every variable's value, Integer and Boolean as 0/1.. */
    double dtau[ARM_FMU_NU]; /* input derivatives for the next doStep (tau_e, F_tip) */
    int tolerance_defined;   /* from fmi2SetupExperiment */
    double tolerance;
    double start_time;
    int stop_time_defined;
    double stop_time;
    arm_chain chain; /* valid from fmi2ExitInitializationMode on */
    arm_integ integ; /* created in fmi2ExitInitializationMode */
    int stale;       /* ARM_FMU_STALE_* groups of outputs not yet computed */
} arm_instance;

/* Output groups computed on demand (a doStep only copies l and ldot). */
enum { ARM_FMU_STALE_SHAPE = 1, ARM_FMU_STALE_ENERGY = 2 };

/* Each section's parameters from the variable values (section 1 first). */
void arm_fmu_params(const arm_instance *inst, arm_params p[ARM_FMU_NSEC]);

/* The nominal magnitudes of an actuator's states (FMI's nominal: an importer
   scales its absolute tolerances by them), from its section's parameters: the
   stroke for l, the stroke per 0.1 s for ldot (the rates of the scenes, 0.05
   to 2 m/s). modelDescription.xml gives them for the default parameters. */
double arm_fmu_nominal_l(const arm_params *p);
double arm_fmu_nominal_ldot(const arm_params *p);

/* Validates every section's parameters, naming them as the variables are
   named ("l_max[2] = ...: ..." in an FMU of several sections), and fills
   *chain if they are valid. Returns the number of problems; msg as below. */
int arm_fmu_init_chain(const arm_params p[ARM_FMU_NSEC], arm_chain *chain, char *msg, size_t size);

/* Validates the FMU's own parameters (ARM_FMU_SETTINGS: start state and
   solver) by their rows; returns the number of problems, writes
   "name = value: reason" lines into msg. */
int arm_fmu_check_solver(const arm_instance *inst, char *msg, size_t size);

/* The FMU's name of per-section parameter base of actuator i's section: "L0"
   in ContinuumArm, "L0[2]" in an arm of several (arm_integ_name_fn). */
void arm_fmu_section_param_name(const char *base, int actuator, char *buf, size_t size);

/* Recomputes every output from the integrator state; 0, or -1 if not finite. */
int arm_fmu_update_outputs(arm_instance *inst);
/* Copies l, ldot from the integrator state and marks the other outputs stale. */
void arm_fmu_update_state_outputs(arm_instance *inst);
/* The stale groups an output vr belongs to (0 for l, ldot, non-outputs). */
int arm_fmu_outputs_needed(arm_fmu_vr vr);
/* Computes the stale groups among `groups`; 0, or -1 if an output is not finite. */
int arm_fmu_refresh_outputs(arm_instance *inst, int groups);

/* dx/dt = (ldot, qddot) at the current state and input into dx (and lddot
   into v); fmi2Discard if an actuator has no length (outputs.c; for model
   exchange and the getters). */
fmi2Status arm_fmu_derivatives(arm_instance *inst, const char *fn, double dx[ARM_INTEG_NY]);
/* The outputs in initialisation mode, from the values set so far: checks
   them, fills the model, sets the start state (outputs.c). */
fmi2Status arm_fmu_init_mode_outputs(arm_instance *inst, const char *fn);
/* The model and state to answer from (outputs.c): in initialisation mode
   those of the values set so far (checked first), later the initialised
   ones; fmi2Error if the FMU was never initialised. */
fmi2Status arm_fmu_ready(arm_instance *inst, const char *fn);

/* checks.c: each "name = value: reason" line of msg logged as
   "<fn>: <what>: <line>"; the start state (l_start, ldot_start); every
   parameter, the solver settings and the start values validated, the model
   (inst->chain) filled, each problem logged. */
void arm_fmu_log_lines(const arm_instance *inst, const char *fn, const char *what, const char *msg);
void arm_fmu_initial_state(const arm_instance *inst, double y[ARM_INTEG_NY]);
fmi2Status arm_fmu_check_params(arm_instance *inst, const char *fn);
/* Whether the model gives finite accelerations without input at the motion
   state y and a tenth of a nominal value from it, bent both ways (checks.c;
   part of arm_fmu_check_params, and of the checks of a restored state). */
int arm_fmu_evaluates(const arm_chain *chain, const double y[ARM_INTEG_NY]);

/* The contents of an FMU state: what fmi2GetFMUstate saves of an instance
   and fmi2SetFMUstate gives back (not the callbacks, not the model, which
   follows from the parameters in v). */
typedef struct {
    unsigned fmu_state; /* one FMU_ST_* bit */
    double time;
    double v[VR_COUNT];
    double dtau[ARM_FMU_NU]; /* input derivatives for the next doStep */
    int tolerance_defined;
    double tolerance, start_time;
    int stop_time_defined;
    double stop_time;
    arm_integ_snapshot integ; /* the integrator's time, state, input, statistics */
} arm_fmu_saved;

/* Serialised FMU states (state.c): a versioned byte layout of arm_fmu_saved. */
/* The work of fmi2GetFMUstate: `saved` serialised into *FMUstate (reused
   if not NULL). Logs what fails. */
fmi2Status arm_fmu_state_take(const fmu_base *b, const char *fn, const arm_fmu_saved *saved,
                              fmi2FMUstate *FMUstate);
/* Reads a serialised state into *saved, checking magic, version, byte order,
   size, the FMI state and the statistics. 0, or -1 with a message in msg. */
int arm_fmu_state_read(const unsigned char *buf, size_t size, arm_fmu_saved *saved, char *msg,
                       size_t msg_size);

/* ---- the rules for values from outside (checks.c) ----
   Each check returns the number of problems and writes one "what = value:
   reason" line per problem into msg (truncated at size; msg may be NULL). */

/* Why x is not a valid value of variable vr (NULL if it is): Reals finite,
   Integers integral (32 bits), Booleans 0 or 1. */
const char *arm_fmu_value_problem(arm_fmu_vr vr, double x);
/* fmi2SetupExperiment's arguments. */
int arm_fmu_check_experiment(int tolerance_defined, double tolerance, double start,
                             int stop_defined, double stop, char *msg, size_t size);
/* A motion state y = (l, ldot), named by the variables from l_vr and ldot_vr:
   finite, and L0 + l_i > 0 (L0 of actuator i's section). */
int arm_fmu_check_motion(const arm_params p[ARM_FMU_NSEC], const double y[ARM_INTEG_NY],
                         arm_fmu_vr l_vr, arm_fmu_vr ldot_vr, char *msg, size_t size);
/* Whether a saved state is one after initialisation (with an integrator). */
int arm_fmu_saved_initialised(const arm_fmu_saved *s);
/* Everything of a saved state that needs no model: every variable value and
   input derivative, the experiment, the times (finite, from the start time
   on, not past the stop time, the solver's time the same instant), the
   input of the last step. The parameters and the motion state are checked
   by the initialisation's own checks (fmi2_arm.c). */
int arm_fmu_check_saved(const arm_fmu_saved *s, char *msg, size_t size);

#endif /* ARM_FMU_H */
