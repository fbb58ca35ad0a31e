/* integrator.c -- CVODE (BDF, Adams) and fixed-step RK4 for the arm FMU. */
#include "integrator.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

/* The callbacks read CVODE's vectors as double arrays and memcpy them into
   the double fields here: SUNDIALS must be built in double precision. */
#if !defined(SUNDIALS_DOUBLE_PRECISION)
#error "SUNDIALS must be built with double precision (sunrealtype = double)"
#endif
typedef char arm_integ_sunrealtype_is_double[sizeof(sunrealtype) == sizeof(double) ? 1 : -1];

/* arm_integ_stats is serialised as an array of ARM_INTEG_NSTATS counters. */
typedef char
    arm_integ_nstats_matches[sizeof(arm_integ_stats) == ARM_INTEG_NSTATS * sizeof(long) ? 1 : -1];

/* Most internal steps CVODE may take within one communication step. */
enum { ARM_INTEG_MAX_STEPS = 100000 };

/* The difference-quotient Jacobian perturbs y_j by sqrt(DBL_EPSILON) *
   max(|y_j|, scale_j): relative to y_j where it is large, and relative to a
   typical magnitude where y_j is near zero. The straight start (l = 0, ldot =
   0) is such a point: a purely relative perturbation would vanish there and
   the quotient would be rounding noise. The scales are small against each
   state's range, so that the perturbation stays local: 1 mm against the
   stroke (l_max = 44 mm by default), 1 cm/s against the rates in the scenes
   (0.05 to 2 m/s). */
static const double JAC_SQRT_EPS = 1.4901161193847656e-08; /* sqrt(DBL_EPSILON) */
static const double JAC_SCALE_L = 1e-3;                    /* [m] */
static const double JAC_SCALE_LDOT = 1e-2;                 /* [m/s] */

static void input_at(const arm_integ *integ, double t, double u[ARM_INTEG_NU])
{
    int i;
    for (i = 0; i < ARM_INTEG_NU; i++) u[i] = integ->tau[i] + integ->dtau[i] * (t - integ->t_tau);
}

/* L0 of actuator i's section. */
static double rest_length(const arm_integ *integ, int i)
{
    return integ->chain->section[i / 3].p.L0;
}

/* The first actuator without a length (L0 + l_i <= 0), or -1. The model (and
   the validation of every value set from outside) ends there: forces that
   crush an actuator through zero length end the step in a Discard at the last
   state before, never in a state past it. */
static int unphysical_actuator(const arm_integ *integ, const double y[ARM_INTEG_NY])
{
    int i;
    for (i = 0; i < ARM_FMU_NQ; i++)
        if (!(rest_length(integ, i) + y[i] > 0)) return i;
    return -1;
}

static int state_physical(const arm_integ *integ, const double y[ARM_INTEG_NY])
{
    return unphysical_actuator(integ, y) < 0;
}

/* The FMU's name of parameter base of actuator i's section (cfg.param_name). */
static void param_name(const arm_integ *integ, const char *base, int i, char *buf, size_t size)
{
    if (integ->cfg.param_name != NULL)
        integ->cfg.param_name(base, i, buf, size);
    else
        snprintf(buf, size, "%s", base);
}

/* "actuator <i> compressed to zero length ..." into integ->msg if y is not
   physical; 1 then, else 0. */
static int report_unphysical(arm_integ *integ, double t, const double y[ARM_INTEG_NY])
{
    const int i = unphysical_actuator(integ, y);
    char L0[16];
    if (i < 0) return 0;
    param_name(integ, "L0", i, L0, sizeof L0);
    snprintf(integ->msg, sizeof integ->msg,
             "actuator %d compressed to zero length (%s + l[%d] = %g m) at t = %.17g: the model "
             "ends there",
             i + 1, L0, i + 1, rest_length(integ, i) + y[i], integ->cfg.t_origin + t);
    return 1;
}

/* The right-hand side at a physical state (the callers check that first). */
static int rhs_at_physical(const arm_integ *integ, double t, const double y[ARM_INTEG_NY],
                           double ydot[ARM_INTEG_NY])
{
    double u[ARM_INTEG_NU];
    int i, rc;
    input_at(integ, t, u);
    for (i = 0; i < ARM_FMU_NQ; i++) ydot[i] = y[ARM_FMU_NQ + i];
    rc = arm_chain_qddot(integ->chain, y, y + ARM_FMU_NQ, u, u + ARM_FMU_NQ, ydot + ARM_FMU_NQ);
    if (rc != 0) return 1;
    for (i = 0; i < ARM_INTEG_NY; i++)
        if (!isfinite(ydot[i])) return 1;
    return 0;
}

int arm_integ_rhs(const arm_integ *integ, double t, const double y[ARM_INTEG_NY],
                  double ydot[ARM_INTEG_NY])
{
    if (!state_physical(integ, y)) return 1;
    return rhs_at_physical(integ, t, y, ydot);
}

static int cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user_data)
{
    /* 1: recoverable (CVODE retries with a smaller step) */
    arm_integ *integ = (arm_integ *)user_data;
    const double *yy = N_VGetArrayPointer(y);
    if (!state_physical(integ, yy)) {
        integ->rhs_unphysical++;
        return 1;
    }
    return rhs_at_physical(integ, t, yy, N_VGetArrayPointer(ydot));
}

/* Difference-quotient Jacobian, as CVODE's own but without its per-call
   vector allocations (doStep allocates nothing). */
static int cvode_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user_data,
                     N_Vector tmp1, N_Vector tmp2, N_Vector tmp3)
{
    arm_integ *integ = (arm_integ *)user_data;
    const double *y0 = N_VGetArrayPointer(y), *f0 = N_VGetArrayPointer(fy);
    double yy[ARM_INTEG_NY], f1[ARM_INTEG_NY];
    int i, j;
    (void)tmp1;
    (void)tmp2;
    (void)tmp3;
    memcpy(yy, y0, sizeof yy);
    for (j = 0; j < ARM_INTEG_NY; j++) {
        const double scale = j < ARM_FMU_NQ ? JAC_SCALE_L : JAC_SCALE_LDOT;
        double *col = SUNDenseMatrix_Column(J, j);
        double dy;
        yy[j] = y0[j] + JAC_SQRT_EPS * fmax(fabs(y0[j]), scale);
        dy = yy[j] - y0[j];
        integ->jac_rhs_evals++;
        if (arm_integ_rhs(integ, t, yy, f1) != 0) return 1;
        for (i = 0; i < ARM_INTEG_NY; i++) col[i] = (f1[i] - f0[i]) / dy;
        yy[j] = y0[j];
    }
    return 0;
}

void arm_integ_limit_indicators(const arm_chain *chain, const double y[ARM_INTEG_NY],
                                double g[ARM_INTEG_NROOTS])
{
    int i;
    for (i = 0; i < ARM_FMU_NQ; i++) {
        const arm_params *p = &chain->section[i / 3].p;
        g[2 * i] = y[i] - p->l_max;
        g[2 * i + 1] = y[i] - p->l_min;
    }
}

static int cvode_roots(sunrealtype t, N_Vector y, sunrealtype *g, void *user_data)
{
    const arm_integ *integ = (const arm_integ *)user_data;
    (void)t;
    arm_integ_limit_indicators(integ->chain, N_VGetArrayPointer(y), g);
    return 0;
}

#if SUNDIALS_VERSION_MAJOR >= 7
static void cvode_error(int line, const char *func, const char *file, const char *msg,
                        SUNErrCode code, void *user_data, SUNContext ctx)
{
    arm_integ *integ = (arm_integ *)user_data;
    (void)line;
    (void)file;
    (void)ctx;
    snprintf(integ->msg, sizeof integ->msg, "CVODE %s (%d): %s", func, (int)code, msg);
    if (integ->log) integ->log(integ->log_ctx, 1, integ->msg);
}
#else
static void cvode_error(int code, const char *module, const char *function, char *msg,
                        void *user_data)
{
    arm_integ *integ = (arm_integ *)user_data;
    if (code < 0) {
        snprintf(integ->msg, sizeof integ->msg, "%s %s (%d): %s", module, function, code, msg);
        if (integ->log) integ->log(integ->log_ctx, 1, integ->msg);
    } else if (integ->log) {
        char buf[ARM_INTEG_MSG];
        snprintf(buf, sizeof buf, "%s %s warning: %s", module, function, msg);
        integ->log(integ->log_ctx, 0, buf);
    }
}
#endif

static void stats_add(arm_integ_stats *a, const arm_integ_stats *b)
{
    a->steps += b->steps;
    a->rhs_evals += b->rhs_evals;
    a->jac_evals += b->jac_evals;
    a->err_test_fails += b->err_test_fails;
}

/* CVODE's counters since its last (re)initialisation into *s (zeros if they
   do not belong to this run). 0, or -1 with "<call> failed (<flag>)" in err
   (*s then zeros). */
static int cvode_counts(const arm_integ *integ, arm_integ_stats *s, char *err, size_t err_size)
{
    long nfe = 0, nfe_ls = 0;
    int rc = 0;
    const char *call = "";
    memset(s, 0, sizeof *s);
    if (integ->cvode == NULL || !integ->counts_valid) return 0;
#define GET(c) (rc = (c), call = #c, rc >= 0)
    if (GET(CVodeGetNumSteps(integ->cvode, &s->steps)) &&
        GET(CVodeGetNumRhsEvals(integ->cvode, &nfe)) &&
        GET(CVodeGetNumLinRhsEvals(integ->cvode, &nfe_ls)) &&
        GET(CVodeGetNumJacEvals(integ->cvode, &s->jac_evals)) &&
        GET(CVodeGetNumErrTestFails(integ->cvode, &s->err_test_fails))) {
        s->rhs_evals = nfe + nfe_ls;
        return 0;
    }
#undef GET
    snprintf(err, err_size, "%s failed (%d)", call, rc);
    memset(s, 0, sizeof *s);
    return -1;
}

/* The totals of arm_integ_get_stats; -1 with a message in err if CVODE's
   counters could not be read (*out then leaves the current run out). */
static int stats_total(const arm_integ *integ, arm_integ_stats *out, char *err, size_t err_size)
{
    arm_integ_stats c;
    int rc;
    *out = integ->stats;
    if (integ->cfg.solver == ARM_SOLVER_RK4) return 0;
    rc = cvode_counts(integ, &c, err, err_size);
    *out = integ->cvode_acc;
    out->restarts = integ->stats.restarts;
    out->roots = integ->stats.roots;
    stats_add(out, &c);
    out->rhs_evals += integ->jac_rhs_evals;
    return rc;
}

arm_integ_stats arm_integ_get_stats(const arm_integ *integ)
{
    arm_integ_stats s;
    char err[ARM_INTEG_MSG];
    if (stats_total(integ, &s, err, sizeof err) != 0 && integ->log)
        integ->log(integ->log_ctx, 1, err);
    return s;
}

#define CV_TRY(call)                                                                   \
    do {                                                                               \
        int rc_ = (call);                                                              \
        if (rc_ < 0) {                                                                 \
            if (integ->msg[0] == '\0')                                                 \
                snprintf(integ->msg, sizeof integ->msg, "%s failed (%d)", #call, rc_); \
            return -1;                                                                 \
        }                                                                              \
    } while (0)

int arm_integ_create(arm_integ *integ, const arm_integ_config *cfg, const arm_chain *chain,
                     arm_integ_log_fn log, void *log_ctx, double t0, const double y0[ARM_INTEG_NY],
                     const double tau0[ARM_INTEG_NU])
{
    SUNContext ctx = NULL;
    N_Vector nv;
    SUNMatrix A;
    SUNLinearSolver LS;
    memset(integ, 0, sizeof *integ);
    integ->cfg = *cfg;
    integ->chain = chain;
    integ->log = log;
    integ->log_ctx = log_ctx;
    integ->t = t0 - cfg->t_origin;
    memcpy(integ->y, y0, sizeof integ->y);
    memcpy(integ->tau, tau0, sizeof integ->tau);
    integ->t_tau = integ->t;
    integ->counts_valid = 1;
    if (cfg->solver == ARM_SOLVER_RK4) return 0;

#if SUNDIALS_VERSION_MAJOR >= 7
    CV_TRY(SUNContext_Create(SUN_COMM_NULL, &ctx));
#else
    CV_TRY(SUNContext_Create(NULL, &ctx));
#endif
    integ->sunctx = ctx;
#if SUNDIALS_VERSION_MAJOR >= 7
    SUNContext_ClearErrHandlers(ctx);
    CV_TRY(SUNContext_PushErrHandler(ctx, cvode_error, integ));
#endif
    nv = N_VNew_Serial(ARM_INTEG_NY, ctx);
    if (nv == NULL) {
        snprintf(integ->msg, sizeof integ->msg, "N_VNew_Serial failed");
        return -1;
    }
    integ->nv_y = nv;
    N_VEnableFusedOps_Serial(nv, SUNTRUE); /* fewer vector calls per step */
    memcpy(N_VGetArrayPointer(nv), y0, sizeof integ->y);
    integ->cvode = CVodeCreate(cfg->solver == ARM_SOLVER_ADAMS ? CV_ADAMS : CV_BDF, ctx);
    if (integ->cvode == NULL) {
        snprintf(integ->msg, sizeof integ->msg, "CVodeCreate failed");
        return -1;
    }
#if SUNDIALS_VERSION_MAJOR < 7
    CV_TRY(CVodeSetErrHandlerFn(integ->cvode, cvode_error, integ));
#endif
    CV_TRY(CVodeInit(integ->cvode, cvode_rhs, integ->t, nv));
    CV_TRY(CVodeSetUserData(integ->cvode, integ));
    CV_TRY(CVodeSStolerances(integ->cvode, cfg->rtol, cfg->atol));
    CV_TRY(CVodeSetMaxNumSteps(integ->cvode, ARM_INTEG_MAX_STEPS));
    if (cfg->h_max > 0) CV_TRY(CVodeSetMaxStep(integ->cvode, cfg->h_max));
    A = SUNDenseMatrix(ARM_INTEG_NY, ARM_INTEG_NY, ctx);
    if (A == NULL) {
        snprintf(integ->msg, sizeof integ->msg, "SUNDenseMatrix failed");
        return -1;
    }
    integ->mat = A;
    LS = SUNLinSol_Dense(nv, A, ctx);
    if (LS == NULL) {
        snprintf(integ->msg, sizeof integ->msg, "SUNLinSol_Dense failed");
        return -1;
    }
    integ->ls = LS;
    CV_TRY(CVodeSetLinearSolver(integ->cvode, LS, A));
    CV_TRY(CVodeSetJacFn(integ->cvode, cvode_jac));
    if (cfg->limit_events) CV_TRY(CVodeRootInit(integ->cvode, ARM_INTEG_NROOTS, cvode_roots));
    return 0;
}

void arm_integ_free(arm_integ *integ)
{
    if (integ->cvode != NULL) CVodeFree(&integ->cvode);
    if (integ->ls != NULL) SUNLinSolFree((SUNLinearSolver)integ->ls);
    if (integ->mat != NULL) SUNMatDestroy((SUNMatrix)integ->mat);
    if (integ->nv_y != NULL) N_VDestroy((N_Vector)integ->nv_y);
    if (integ->sunctx != NULL) {
        SUNContext ctx = (SUNContext)integ->sunctx;
        SUNContext_Free(&ctx);
    }
    memset(integ, 0, sizeof *integ);
}

void arm_integ_set_state(arm_integ *integ, double t, const double y[ARM_INTEG_NY])
{
    integ->t = t - integ->cfg.t_origin;
    memcpy(integ->y, y, sizeof integ->y);
    integ->need_restart = 1;
}

void arm_integ_set_input(arm_integ *integ, const double tau[ARM_INTEG_NU],
                         const double dtau[ARM_INTEG_NU])
{
    int i, changed = 0;
    for (i = 0; i < ARM_INTEG_NU; i++) {
        if (tau[i] != integ->tau[i] || dtau[i] != integ->dtau[i]) changed = 1;
        integ->tau[i] = tau[i];
        integ->dtau[i] = dtau[i];
    }
    if (changed) integ->need_restart = 1;
}

double arm_integ_time(const arm_integ *integ)
{
    return integ->cfg.t_origin + integ->t;
}

int arm_integ_save(arm_integ *integ, arm_integ_snapshot *snap)
{
    if (stats_total(integ, &snap->stats, integ->msg, sizeof integ->msg) != 0) return -1;
    snap->t = integ->t;
    memcpy(snap->y, integ->y, sizeof snap->y);
    memcpy(snap->tau, integ->tau, sizeof snap->tau);
    memcpy(snap->dtau, integ->dtau, sizeof snap->dtau);
    snap->t_tau = integ->t_tau;
    integ->need_restart = 1;
    return 0;
}

void arm_integ_restore(arm_integ *integ, const arm_integ_snapshot *snap)
{
    integ->t = snap->t; /* since the start, as saved */
    memcpy(integ->y, snap->y, sizeof integ->y);
    integ->need_restart = 1;
    memcpy(integ->tau, snap->tau, sizeof integ->tau);
    memcpy(integ->dtau, snap->dtau, sizeof integ->dtau);
    integ->t_tau = snap->t_tau;
    integ->stats = snap->stats;
    integ->cvode_acc = snap->stats;
    integ->counts_valid = 0;  /* CVODE's counters belong to the abandoned run */
    integ->jac_rhs_evals = 0; /* included in stats */
}

static int state_finite(const double y[ARM_INTEG_NY])
{
    int i;
    for (i = 0; i < ARM_INTEG_NY; i++)
        if (!isfinite(y[i])) return 0;
    return 1;
}

static arm_integ_result advance_rk4(arm_integ *integ, double t_end)
{
    const int n = integ->cfg.rk4_substeps;
    const double t0 = integ->t, H = t_end - t0;
    double y[ARM_INTEG_NY], k1[ARM_INTEG_NY], k2[ARM_INTEG_NY], k3[ARM_INTEG_NY], k4[ARM_INTEG_NY],
        tmp[ARM_INTEG_NY];
    int j, i;
    memcpy(y, integ->y, sizeof y);
    for (j = 0; j < n; j++) {
        const double t = t0 + H * j / n, h = H / n;
        int bad = arm_integ_rhs(integ, t, y, k1);
        for (i = 0; i < ARM_INTEG_NY; i++) tmp[i] = y[i] + 0.5 * h * k1[i];
        bad |= arm_integ_rhs(integ, t + 0.5 * h, tmp, k2);
        for (i = 0; i < ARM_INTEG_NY; i++) tmp[i] = y[i] + 0.5 * h * k2[i];
        bad |= arm_integ_rhs(integ, t + 0.5 * h, tmp, k3);
        for (i = 0; i < ARM_INTEG_NY; i++) tmp[i] = y[i] + h * k3[i];
        bad |= arm_integ_rhs(integ, t + h, tmp, k4);
        integ->stats.rhs_evals += 4;
        for (i = 0; i < ARM_INTEG_NY; i++)
            tmp[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        if (report_unphysical(integ, t + h, tmp)) {
            const size_t used = strlen(integ->msg);
            snprintf(integ->msg + used, sizeof integ->msg - used,
                     " (or RK4 is unstable at h = %g: increase rk4_substeps)", h);
            return ARM_INTEG_DISCARD; /* integ->y, integ->t: still the step's start */
        }
        if (bad || !state_finite(tmp)) {
            if (report_unphysical(integ, t, y) == 0)
                snprintf(integ->msg, sizeof integ->msg,
                         "RK4: non-finite right-hand side or state at t = %.17g (h = %g), or an "
                         "actuator at zero length within the step; increase rk4_substeps",
                         integ->cfg.t_origin + t, h);
            return ARM_INTEG_DISCARD;
        }
        memcpy(y, tmp, sizeof y);
        integ->stats.steps++;
    }
    memcpy(integ->y, y, sizeof y);
    integ->t = t_end;
    return ARM_INTEG_OK;
}

static int cvode_restart(arm_integ *integ)
{
    arm_integ_stats c;
    int rc;
    if (cvode_counts(integ, &c, integ->msg, sizeof integ->msg) != 0) return -1;
    stats_add(&integ->cvode_acc, &c);
    memcpy(N_VGetArrayPointer((N_Vector)integ->nv_y), integ->y, sizeof integ->y);
    rc = CVodeReInit(integ->cvode, integ->t, (N_Vector)integ->nv_y);
    if (rc < 0) {
        if (integ->msg[0] == '\0')
            snprintf(integ->msg, sizeof integ->msg, "CVodeReInit failed (%d)", rc);
        return -1;
    }
    /* CVODE zeroes its counters here and its linear solver's at the next CVode */
    integ->counts_valid = 1;
    integ->stats.restarts++;
    return 0;
}

/* The stop time of the next CVode call: the communication point, or in
   overstep mode only the experiment's stop time. */
static int set_stop(arm_integ *integ, double t_end)
{
    int rc = 0;
    if (!integ->cfg.overstep)
        rc = CVodeSetStopTime(integ->cvode, t_end);
    else if (integ->cfg.t_stop_defined)
        rc = CVodeSetStopTime(integ->cvode, integ->cfg.t_stop - integ->cfg.t_origin);
    if (rc < 0 && integ->msg[0] == '\0')
        snprintf(integ->msg, sizeof integ->msg, "CVodeSetStopTime failed (%d)", rc);
    return rc;
}

/* "CVode failed with flag <flag> (<name>)" into integ->msg. */
static void flag_message(arm_integ *integ, int flag)
{
    char *name = CVodeGetReturnFlagName(flag); /* malloc'ed by SUNDIALS */
    snprintf(integ->msg, sizeof integ->msg, "CVode failed with flag %d (%s)", flag,
             name != NULL ? name : "?");
    free(name);
}

/* CVODE's message names only its symptom (a vanishing step, repeated
   right-hand-side failures) when the solution runs into zero actuator length. */
static void append_rhs_hint(arm_integ *integ)
{
    const size_t used = strlen(integ->msg);
    snprintf(integ->msg + used, sizeof integ->msg - used,
             "; the forces compress an actuator to zero length (L0 + l <= 0), where the model "
             "ends");
}

/* CVODE's FUZZ_FACTOR: its tests of "at the stop time" allow this many
   roundoffs of the time. */
static const double CVODE_FUZZ = 100.0;

/* Whether CVODE, reporting success at tret, stayed behind it. After a first
   step that underflowed to h = 0, CVode returns success with tret = tout
   although its time tn did not move (its interpolation to tout failed with
   CVodeGetDky's "illegal t"). At a stop time tn may fall short by roundoff,
   as CVODE's own stop test allows. 0: reached; 1: not (integ->t, integ->y
   then at tn, msg says why); -1: a CVodeGet* call failed (msg). */
static int stopped_short(arm_integ *integ, double tret)
{
    N_Vector nv = (N_Vector)integ->nv_y;
    sunrealtype tn = 0, hu = 0;
    char why[ARM_INTEG_MSG];
    int rc = CVodeGetCurrentTime(integ->cvode, &tn);
    if (rc >= 0) rc = CVodeGetLastStep(integ->cvode, &hu);
    if (rc < 0) {
        snprintf(integ->msg, sizeof integ->msg, "CVodeGetCurrentTime/LastStep failed (%d)", rc);
        return -1;
    }
    if (!(tret - tn > CVODE_FUZZ * DBL_EPSILON * (fabs(tn) + fabs(hu)))) return 0;
    snprintf(why, sizeof why, "%s", integ->msg[0] != '\0' ? integ->msg : "no message");
    snprintf(integ->msg, sizeof integ->msg,
             "CVODE did not reach t = %.17g: its step size vanished (h = %g) at t = %.17g "
             "(%.300s)",
             integ->cfg.t_origin + tret, hu, integ->cfg.t_origin + tn, why);
    if (tn > integ->t) {
        rc = CVodeGetDky(integ->cvode, tn, 0, nv);
        if (rc >= 0 && state_finite(N_VGetArrayPointer(nv)) &&
            state_physical(integ, N_VGetArrayPointer(nv))) {
            memcpy(integ->y, N_VGetArrayPointer(nv), sizeof integ->y);
            integ->t = tn;
        }
    }
    return 1;
}

static arm_integ_result advance_cvode(arm_integ *integ, double t_end)
{
    N_Vector nv = (N_Vector)integ->nv_y;
    integ->msg[0] = '\0';
    integ->rhs_unphysical = 0;
    if (integ->need_restart) {
        if (cvode_restart(integ) != 0) return ARM_INTEG_ERROR;
        integ->need_restart = 0;
    }
    if (set_stop(integ, t_end) < 0) return ARM_INTEG_ERROR;
    int events = 0;
    for (;;) {
        sunrealtype tret = integ->t;
        int flag = CVode(integ->cvode, t_end, nv, &tret, CV_NORMAL);
        if (flag < 0) {
            /* CVODE leaves y at the last successful internal time */
            const double *y = N_VGetArrayPointer(nv);
            if (state_finite(y) && state_physical(integ, y) && tret >= integ->t && tret <= t_end) {
                memcpy(integ->y, y, sizeof integ->y);
                integ->t = tret;
            }
            integ->need_restart = 1;
            if (integ->msg[0] == '\0') flag_message(integ, flag);
            if (integ->rhs_unphysical > 0) append_rhs_hint(integ);
            switch (flag) {
            case CV_TOO_MUCH_WORK:
            case CV_TOO_MUCH_ACC:
            case CV_ERR_FAILURE:
            case CV_CONV_FAILURE:
            case CV_LSETUP_FAIL:
            case CV_LSOLVE_FAIL:
            case CV_RHSFUNC_FAIL:
            case CV_REPTD_RHSFUNC_ERR:
            case CV_UNREC_RHSFUNC_ERR:
            case CV_FIRST_RHSFUNC_ERR:
            case CV_TOO_CLOSE:
                return ARM_INTEG_DISCARD;
            default:
                return ARM_INTEG_ERROR;
            }
        }
        switch (stopped_short(integ, tret)) {
        case 0:
            break;
        case 1:
            integ->need_restart = 1;
            return ARM_INTEG_DISCARD;
        default:
            return ARM_INTEG_ERROR;
        }
        if (report_unphysical(integ, tret, N_VGetArrayPointer(nv))) {
            integ->need_restart = 1; /* integ->y, integ->t: the last physical state */
            return ARM_INTEG_DISCARD;
        }
        memcpy(integ->y, N_VGetArrayPointer(nv), sizeof integ->y);
        integ->t = tret;
        if (!state_finite(integ->y)) {
            snprintf(integ->msg, sizeof integ->msg, "non-finite state at t = %.17g",
                     integ->cfg.t_origin + tret);
            return ARM_INTEG_ERROR;
        }
        if (flag == CV_ROOT_RETURN) {
            int roots[ARM_INTEG_NROOTS], k;
            char buf[ARM_INTEG_MSG];
            size_t used = 0;
            int rc = CVodeGetRootInfo(integ->cvode, roots);
            if (rc < 0) {
                snprintf(integ->msg, sizeof integ->msg, "CVodeGetRootInfo failed (%d)", rc);
                return ARM_INTEG_ERROR;
            }
            integ->stats.roots++;
            used += (size_t)snprintf(buf, sizeof buf,
                                     "limit event at t = %.17g:", integ->cfg.t_origin + tret);
            for (k = 0; k < ARM_INTEG_NROOTS && used < sizeof buf; k++) {
                char limit[16];
                if (roots[k] == 0) continue;
                /* the limit of actuator k / 2's section: l_max[j] in an arm of several */
                param_name(integ, k % 2 == 0 ? "l_max" : "l_min", k / 2, limit, sizeof limit);
                used += (size_t)snprintf(buf + used, sizeof buf - used, " l[%d] %s %s", k / 2 + 1,
                                         roots[k] > 0 ? "rises through" : "falls through", limit);
            }
            if (integ->log) integ->log(integ->log_ctx, 0, buf);
            if (++events > ARM_INTEG_MAX_EVENTS_PER_STEP) {
                integ->need_restart = 1;
                snprintf(integ->msg, sizeof integ->msg,
                         "%d limit events within one communication step, the last at t = %.17g: "
                         "the elastic law chatters at a limit (with limit_law = 1 its force jumps "
                         "there); use limit_law = 0, or limit_events = 0",
                         events, integ->cfg.t_origin + tret);
                return ARM_INTEG_DISCARD;
            }
            if (tret >= t_end) {
                integ->need_restart = 1; /* the law switches here: restart next step */
                break;
            }
            if (cvode_restart(integ) != 0) return ARM_INTEG_ERROR;
            if (set_stop(integ, t_end) < 0) return ARM_INTEG_ERROR;
            continue;
        }
        break; /* CV_SUCCESS (interpolated in overstep mode) or CV_TSTOP_RETURN: at t_end */
    }
    integ->t = t_end;
    return ARM_INTEG_OK;
}

/* Where a step from the host's communication point t starts, in time since
   the start. The host's value t - t_origin while t is not large against it:
   it keeps the integrator in step with the host's clock (and with t_origin
   = 0 it is t itself, the arithmetic of an absolute time). Once |t| exceeds
   4 |t - t_origin|, the spacing of doubles at t is more than twice that at
   t - t_origin: the host's value then carries the rounding of the large
   number (up to 6e-5 s at 1e12), and the integrator's own time is the better
   one (the FMU checked that the two denote the same communication point). */
static double step_start(const arm_integ *integ, double t)
{
    const double t_host = t - integ->cfg.t_origin;
    return fabs(t) > 4.0 * fabs(t_host) ? integ->t : t_host;
}

arm_integ_result arm_integ_advance(arm_integ *integ, double t_start, double h)
{
    const double t0 = step_start(integ, t_start), t_end = t0 + h;
    int i;
    integ->msg[0] = '\0';
    if (!(t_end > t0) || !(t_end > integ->t)) {
        snprintf(integ->msg, sizeof integ->msg,
                 "the step of %g s from t = %.17g ends at %.17g s since the start, not after "
                 "the solver's %.17g s: it is below the resolution of the time there",
                 h, t_start, t_end, integ->t);
        return ARM_INTEG_DISCARD;
    }
    /* a linear input is a new one at each step start */
    for (i = 0; i < ARM_INTEG_NU; i++)
        if (integ->dtau[i] != 0 && t0 != integ->t_tau) integ->need_restart = 1;
    integ->t_tau = t0;
    integ->t = t0;
    if (integ->cfg.solver == ARM_SOLVER_RK4) return advance_rk4(integ, t_end);
    return advance_cvode(integ, t_end);
}
