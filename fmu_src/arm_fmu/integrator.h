/*
 * integrator.h -- time integration of the arm's equation of motion for the
 * FMU: CVODE BDF or Adams (Newton iteration, dense linear solver, Jacobian by
 * difference quotients computed here without allocation) or fixed-step explicit RK4.
 *
 * State y = (l[1..3], ldot[1..3]). The input over a step is linear:
 * tau_e(t) = tau + dtau * (t - t_tau).
 *
 * arm_integ_advance integrates from the current time to t_end, stopping
 * exactly there (CVodeSetStopTime). CVODE's history is kept from step to step
 * unless a restart is due: a changed input, a state set from outside, a
 * limit crossing located by rootfinding (l_i - l_max, l_i - l_min).
 */
#ifndef ARM_FMU_INTEGRATOR_H
#define ARM_FMU_INTEGRATOR_H

#include "arm.h"

enum { ARM_INTEG_NY = 2 * ARM_NQ, ARM_INTEG_NROOTS = 2 * ARM_NQ, ARM_INTEG_MSG = 512 };

/* Limit events allowed in one communication step. A discontinuous law (the
   paper's, limit_law = 1) pushed into a limit switches ever faster (a sliding
   motion it cannot leave): past this count doStep returns fmi2Discard
   instead of chasing the switches forever. */
enum { ARM_INTEG_MAX_EVENTS_PER_STEP = 100 };

typedef enum { ARM_SOLVER_BDF = 0, ARM_SOLVER_ADAMS = 1, ARM_SOLVER_RK4 = 2 } arm_solver_kind;

typedef enum {
    ARM_INTEG_OK = 0,
    ARM_INTEG_DISCARD = 1, /* the solver failed; the state is at t (< t_end) */
    ARM_INTEG_ERROR = 2    /* setup failure or non-finite state */
} arm_integ_result;

/* Called for limit events and solver messages; level 0 info, 1 warning. */
typedef void (*arm_integ_log_fn)(void *ctx, int level, const char *msg);

typedef struct {
    long steps, rhs_evals, jac_evals, err_test_fails, restarts, roots;
} arm_integ_stats;

typedef struct {
    /* settings, fixed after arm_integ_create */
    int solver;         /* arm_solver_kind */
    double rtol, atol, h_max;
    int rk4_substeps;
    int limit_events;
    int overstep;       /* CVODE may step past t_end and interpolate */
    int t_stop_defined; /* the experiment's stop time, never passed */
    double t_stop;
    /* the model and the logger (not owned) */
    const arm_model *model;
    arm_integ_log_fn log;
    void *log_ctx;
    /* state */
    double t;
    double y[ARM_INTEG_NY];
    double tau[ARM_NQ], dtau[ARM_NQ], t_tau;
    int need_restart;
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

/* Creates the solver at (t0, y0); settings must be filled in before.
   Returns 0, or -1 with a message in integ->msg. */
int arm_integ_create(arm_integ *integ, double t0, const double y0[ARM_INTEG_NY]);

/* Frees the CVODE objects (safe on a zeroed or freed struct). */
void arm_integ_free(arm_integ *integ);

/* Sets the state from outside (restarts the solver at the next advance). */
void arm_integ_set_state(arm_integ *integ, double t, const double y[ARM_INTEG_NY]);

/* Sets state and statistics from a saved FMU state (restarts the solver). */
void arm_integ_restore(arm_integ *integ, double t, const double y[ARM_INTEG_NY],
                       const arm_integ_stats *stats);

/* Integrates to t_end. On DISCARD the state is the last successful one. */
arm_integ_result arm_integ_advance(arm_integ *integ, double t_end);

/* Totals of the statistics, including the current CVODE run. */
arm_integ_stats arm_integ_get_stats(const arm_integ *integ);

/* The right-hand side dy/dt at (t, y). Returns 0, or nonzero if not finite. */
int arm_integ_rhs(const arm_integ *integ, double t, const double y[ARM_INTEG_NY],
                  double ydot[ARM_INTEG_NY]);

#endif /* ARM_FMU_INTEGRATOR_H */
