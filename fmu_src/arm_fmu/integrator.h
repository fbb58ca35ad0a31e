/*
 * integrator.h -- time integration of the arm's equation of motion for the
 * FMU: CVODE BDF or Adams (Newton iteration, dense linear solver, Jacobian by
 * difference quotients computed here without allocation) or fixed-step explicit RK4.
 *
 * State y = (l[1..NQ], ldot[1..NQ]), NQ = ARM_FMU_NQ (three actuators per
 * section of the arm_chain). The input u = (tau_e[1..NQ], F_tip[1..3]) over
 * a step is linear: u(t) = tau + dtau * (t - t_tau).
 *
 * The integrator owns its state: the FMU fills an arm_integ_config, creates
 * the integrator from it, sets the input and advances through the functions
 * below, and saves or restores it as an arm_integ_snapshot. It reads the
 * state y and the message msg, and writes no field.
 *
 * Times: the functions take and give the FMU's (absolute) time; inside,
 * CVODE and RK4 integrate in the time since the experiment's start
 * (cfg.t_origin), whose resolution does not degrade with a large start time
 * (the spacing of doubles near 1e12 is 1.2e-4 s). With t_origin = 0 that is
 * the absolute time, in the same arithmetic. The fields t and t_tau and a
 * snapshot's times are such times since the start.
 *
 * arm_integ_advance integrates from the current time to t_end, stopping
 * exactly there (CVodeSetStopTime). CVODE's history is kept from step to step
 * unless a restart is due: a changed input, a state set from outside, a
 * saved or restored snapshot, a limit crossing located by rootfinding
 * (l_i - l_max, l_i - l_min with the limits of actuator i's section).
 */
#ifndef ARM_FMU_INTEGRATOR_H
#define ARM_FMU_INTEGRATOR_H

#include <stddef.h>

#include "arm_fmu_sections.h"
#include "chain.h"

enum {
    ARM_INTEG_NY = 2 * ARM_FMU_NQ,     /* the state size: l and ldot */
    ARM_INTEG_NU = ARM_FMU_NU,         /* the input size: tau_e and F_tip */
    ARM_INTEG_NROOTS = 2 * ARM_FMU_NQ, /* each l_i against l_max and l_min */
    ARM_INTEG_MSG = 512
};

/* Limit events allowed in one communication step. A discontinuous law (the
   paper's, limit_law = 1) pushed into a limit switches ever faster (a sliding
   motion it cannot leave): past this count doStep returns fmi2Discard
   instead of chasing the switches forever. */
enum { ARM_INTEG_MAX_EVENTS_PER_STEP = 100 };

typedef enum { ARM_SOLVER_BDF = 0, ARM_SOLVER_ADAMS = 1, ARM_SOLVER_RK4 = 2 } arm_solver_kind;

typedef enum {
    ARM_INTEG_OK = 0,
    ARM_INTEG_DISCARD = 1, /* the solver did not reach t_end; the state is at t */
    ARM_INTEG_ERROR = 2    /* setup failure or non-finite state */
} arm_integ_result;

/* Called for limit events and solver messages; level 0 info, 1 warning. */
typedef void (*arm_integ_log_fn)(void *ctx, int level, const char *msg);

/* The FMU's name of the per-section parameter `base` ("L0", "l_max", "l_min")
   of actuator i's section ("L0", or "L0[2]" in an arm of several), for the
   solver's messages: the solver layer does not know the FMU's names. */
typedef void (*arm_integ_name_fn)(const char *base, int actuator, char *buf, size_t size);

typedef struct {
    long steps, rhs_evals, jac_evals, err_test_fails, restarts, roots;
} arm_integ_stats;

/* The number of counters in arm_integ_stats (a serialised state stores them
   as an array). */
enum { ARM_INTEG_NSTATS = 6 };

/* What the FMU sets: fixed for the integrator's life. */
typedef struct {
    arm_solver_kind solver;
    double rtol, atol;
    double h_max;       /* largest internal step, 0: no limit */
    int rk4_substeps;   /* RK4 steps per communication step */
    int limit_events;   /* locate limit crossings and restart there (CVODE) */
    int overstep;       /* CVODE may step past t_end and interpolate */
    int t_stop_defined; /* the experiment's stop time, never passed */
    double t_stop;
    double t_origin;              /* the experiment's start time: CVODE's time is t - t_origin */
    arm_integ_name_fn param_name; /* NULL: the bare base name */
} arm_integ_config;

/* Everything an FMU state needs to continue a run: the time, the state, the
   input of the last step and the statistics. CVODE's history is not in it
   (it cannot be saved): a restored run restarts CVODE at t. */
typedef struct {
    double t; /* time since the start */
    double y[ARM_INTEG_NY];
    double tau[ARM_INTEG_NU], dtau[ARM_INTEG_NU];
    double t_tau; /* start of the last step, since the start */
    arm_integ_stats stats;
} arm_integ_snapshot;

/* The integrator. Read y and msg (and the time through arm_integ_time);
   every other field is private. */
typedef struct {
    arm_integ_config cfg;
    /* the model and the logger (not owned) */
    const arm_chain *chain;
    arm_integ_log_fn log;
    void *log_ctx;
    /* state */
    double t; /* time since the start (cfg.t_origin) */
    double y[ARM_INTEG_NY];
    double tau[ARM_INTEG_NU], dtau[ARM_INTEG_NU], t_tau;
    int need_restart;
    int rhs_unphysical;        /* right-hand sides refused this step: an actuator at zero length */
    int counts_valid;          /* CVODE's counters belong to this run */
    long jac_rhs_evals;        /* RHS evaluations of the difference-quotient Jacobian */
    arm_integ_stats stats;     /* totals since creation */
    arm_integ_stats cvode_acc; /* totals up to CVODE's last (re)initialisation */
    char msg[ARM_INTEG_MSG];   /* last solver error message */
    /* CVODE objects (NULL for RK4) */
    void *sunctx;
    void *cvode;
    void *nv_y;
    void *mat;
    void *ls;
} arm_integ;

/* Creates the integrator in *integ (any previous content is overwritten, not
   freed) at (t0, y0) with the constant input tau0. chain and log_ctx must
   outlive it; log may be NULL. Returns 0, or -1 with a message in integ->msg
   (free it then too). */
int arm_integ_create(arm_integ *integ, const arm_integ_config *cfg, const arm_chain *chain,
                     arm_integ_log_fn log, void *log_ctx, double t0, const double y0[ARM_INTEG_NY],
                     const double tau0[ARM_INTEG_NU]);

/* Frees the CVODE objects and zeroes *integ, as if never created (safe on a
   zeroed or freed struct). */
void arm_integ_free(arm_integ *integ);

/* Sets the state from outside (restarts the solver at the next advance).
   Also on an integrator not created (zeroed): it then only holds the state,
   which the FMU's outputs are computed from during initialisation. */
void arm_integ_set_state(arm_integ *integ, double t, const double y[ARM_INTEG_NY]);

/* The input over the next step: u(t') = tau + dtau (t' - t_start) from the
   step's start (u = tau_e, F_tip). A changed input restarts the solver. */
void arm_integ_set_input(arm_integ *integ, const double tau[ARM_INTEG_NU],
                         const double dtau[ARM_INTEG_NU]);

/* Integrates a step of h from the host's communication point t_start (the
   FMU has checked that it is the current time). While the host's time value
   resolves time as finely as the time since the start, the step starts at
   it, so that the integrator stays in step with the host's clock; with a
   start time large against the time since the start, the host's value
   carries the rounding of the large number, and the step starts at the
   integrator's own time instead. DISCARD when the step vanishes against the
   time (below its resolution) or the solver stops short; the state is then
   the last successful one, at arm_integ_time. */
arm_integ_result arm_integ_advance(arm_integ *integ, double t_start, double h);

/* The current (last successful) time. */
double arm_integ_time(const arm_integ *integ);

/* Saves what a restored run needs. The live run restarts the solver at this
   point too (CVODE's history is not saved), so that it and any run restored
   from the snapshot continue bit-identically. Returns 0, or -1 with a message
   in integ->msg if the statistics could not be read. */
int arm_integ_save(arm_integ *integ, arm_integ_snapshot *snap);

/* Continues from a snapshot on a created integrator (restarts the solver). */
void arm_integ_restore(arm_integ *integ, const arm_integ_snapshot *snap);

/* Totals of the statistics, including the current CVODE run. Should CVODE's
   counters not be readable, it logs a warning and leaves the current run out. */
arm_integ_stats arm_integ_get_stats(const arm_integ *integ);

/* The right-hand side dy/dt at (t, y). Returns 0, or nonzero if it is not finite or an
   actuator has no length (L0 + l_i <= 0: outside the model). */
int arm_integ_rhs(const arm_integ *integ, double t, const double y[ARM_INTEG_NY],
                  double ydot[ARM_INTEG_NY]);

/* The functions whose zeros are the limit crossings, as CVODE's rootfinding
   locates them (and a model-exchange importer's solver): g[2i] = l_i -
   l_max, g[2i+1] = l_i - l_min, with the limits of actuator i's section. */
void arm_integ_limit_indicators(const arm_chain *chain, const double y[ARM_INTEG_NY],
                                double g[ARM_INTEG_NROOTS]);

#endif /* ARM_FMU_INTEGRATOR_H */
