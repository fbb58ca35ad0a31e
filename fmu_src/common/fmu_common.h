/*
 * fmu_common.h -- FMI 2.0 Co-Simulation glue shared by our FMUs.
 *
 * An FMU's instance struct starts with an fmu_base (first member), so an
 * fmi2Component can be read as an fmu_base *. The base holds what every FMU
 * needs: the host's callbacks, the instance name, the state of the FMI state
 * machine, the enabled log categories and the current time.
 *
 * Every FMI function of an FMU is written as
 *
 *     fmi2Status fmi2DoStep(fmi2Component c, ...) {
 *         FMU_BEGIN(c, "fmi2DoStep", FMU_MASK_DO_STEP);
 *         my_instance *inst = (my_instance *)c;
 *         if (bad) FMU_FAIL(fmi2Error, "why: %g", x);     // log + leave
 *         FMU_CHECK(some_call(inst));                      // escalate, leave on >= Error
 *         FMU_END();
 *     }
 *
 * FMU_BEGIN rejects a NULL instance and a call that the current state does
 * not allow ("illegal call sequence", fmi2Error). FMU_END returns the
 * escalated status. Every fmi2Error, an illegal call sequence's too, puts
 * the instance into the error state of FMI 2.0 (section 2.1.3: "the
 * simulation cannot be continued with this FMU instance"), where only the
 * getters, fmi2SetDebugLogging, the FMU-state functions (a good saved state
 * is the way back), fmi2Reset and fmi2FreeInstance are allowed (FMU_MASK_*);
 * fmi2Fatal puts it into the fatal state, where only fmi2FreeInstance is.
 *
 * Logging: fmu_log formats the message itself and hands the host logger a
 * finished string (hosts such as fmpy cannot expand varargs). Messages of
 * status fmi2Discard, fmi2Error and fmi2Fatal are always passed on; the
 * others only when their category is enabled (fmi2Instantiate's loggingOn enables all,
 * fmi2SetDebugLogging chooses).
 *
 * fmu_common_fmi2.c defines the FMI functions that are the same for every
 * FMU (listed at the end of this header); an FMU defines all the others.
 * No global mutable state anywhere.
 */
#ifndef FMU_COMMON_H
#define FMU_COMMON_H

#include <stddef.h>

#include "fmi2Functions.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- states of the FMI 2.0 state machines (one bit each): co-simulation,
   and model exchange's event and continuous-time modes ---- */
enum {
    FMU_ST_INSTANTIATED = 1u << 0,
    FMU_ST_INIT_MODE = 1u << 1,
    FMU_ST_STEP_COMPLETE = 1u << 2, /* slaveInitialized, stepComplete */
    FMU_ST_STEP_FAILED = 1u << 3,   /* after fmi2Discard from fmi2DoStep */
    FMU_ST_TERMINATED = 1u << 4,
    FMU_ST_ERROR = 1u << 5,
    FMU_ST_FATAL = 1u << 6,
    FMU_ST_EVENT_MODE = 1u << 7, /* model exchange */
    FMU_ST_CT_MODE = 1u << 8     /* model exchange: continuous-time mode */
};

#define FMU_ST_ME_RUNNING (FMU_ST_EVENT_MODE | FMU_ST_CT_MODE)
/* Not a state: a mask with this bit belongs to a co-simulation function, which
   an instance for model exchange refuses in every state (fmu_check_state). */
#define FMU_CS_ONLY       (1u << 31)
#define FMU_ST_ANY_NONFATAL                                                               \
    (FMU_ST_INSTANTIATED | FMU_ST_INIT_MODE | FMU_ST_STEP_COMPLETE | FMU_ST_STEP_FAILED | \
     FMU_ST_TERMINATED | FMU_ST_ERROR | FMU_ST_ME_RUNNING)

/* ---- the states in which each function may be called ---- */
#define FMU_MASK_FREE_INSTANCE     FMU_ST_ANY_NONFATAL
#define FMU_MASK_SET_DEBUG_LOGGING FMU_ST_ANY_NONFATAL
#define FMU_MASK_SETUP_EXPERIMENT  FMU_ST_INSTANTIATED
#define FMU_MASK_ENTER_INIT        FMU_ST_INSTANTIATED
#define FMU_MASK_EXIT_INIT         FMU_ST_INIT_MODE
#define FMU_MASK_TERMINATE         (FMU_ST_STEP_COMPLETE | FMU_ST_STEP_FAILED | FMU_ST_ME_RUNNING)
#define FMU_MASK_RESET             FMU_ST_ANY_NONFATAL
#define FMU_MASK_GET                                                                    \
    (FMU_ST_INIT_MODE | FMU_ST_STEP_COMPLETE | FMU_ST_STEP_FAILED | FMU_ST_TERMINATED | \
     FMU_ST_ERROR | FMU_ST_ME_RUNNING)
#define FMU_MASK_SET \
    (FMU_ST_INSTANTIATED | FMU_ST_INIT_MODE | FMU_ST_STEP_COMPLETE | FMU_ST_ME_RUNNING)
/* fmi2SetInteger, fmi2SetBoolean, fmi2SetString: not in continuous-time mode
   (discrete variables change only at events, FMI 2.0 section 3.2.3) */
#define FMU_MASK_SET_DISCRETE  (FMU_MASK_SET & ~FMU_ST_CT_MODE)
#define FMU_MASK_GET_FMU_STATE FMU_ST_ANY_NONFATAL
#define FMU_MASK_SET_FMU_STATE FMU_ST_ANY_NONFATAL
#define FMU_MASK_SERIALIZE     FMU_ST_ANY_NONFATAL
#define FMU_MASK_DIRECTIONAL   FMU_MASK_GET
/* co-simulation only (FMI 2.0 section 4.2.4) */
#define FMU_MASK_SET_INPUT_DERIVATIVES \
    (FMU_CS_ONLY | FMU_ST_INSTANTIATED | FMU_ST_INIT_MODE | FMU_ST_STEP_COMPLETE)
#define FMU_MASK_GET_OUTPUT_DERIVATIVES \
    (FMU_CS_ONLY | FMU_ST_STEP_COMPLETE | FMU_ST_STEP_FAILED | FMU_ST_TERMINATED | FMU_ST_ERROR)
#define FMU_MASK_DO_STEP     (FMU_CS_ONLY | FMU_ST_STEP_COMPLETE)
#define FMU_MASK_CANCEL_STEP FMU_CS_ONLY /* doStep is synchronous: never in progress */
#define FMU_MASK_GET_STATUS \
    (FMU_CS_ONLY | FMU_ST_STEP_COMPLETE | FMU_ST_STEP_FAILED | FMU_ST_TERMINATED)
/* model exchange (FMI 2.0, section 3.2.3; ME_BEGIN of fmu_common_me.c refuses
   them on a co-simulation instance) */
#define FMU_MASK_SET_TIME   FMU_ST_ME_RUNNING
#define FMU_MASK_SET_STATES FMU_ST_CT_MODE
/* fmi2GetContinuousStates, fmi2GetEventIndicators: also in initialisation mode */
#define FMU_MASK_GET_STATES \
    (FMU_ST_INIT_MODE | FMU_ST_ME_RUNNING | FMU_ST_TERMINATED | FMU_ST_ERROR)
/* fmi2GetDerivatives: not in initialisation mode */
#define FMU_MASK_GET_DERIVATIVES (FMU_ST_ME_RUNNING | FMU_ST_TERMINATED | FMU_ST_ERROR)
/* fmi2GetNominalsOfContinuousStates: right after instantiation too, not in
   initialisation mode */
#define FMU_MASK_GET_NOMINALS \
    (FMU_ST_INSTANTIATED | FMU_ST_ME_RUNNING | FMU_ST_TERMINATED | FMU_ST_ERROR)
#define FMU_MASK_ENTER_EVENT_MODE     FMU_ST_ME_RUNNING
#define FMU_MASK_NEW_DISCRETE_STATES  FMU_ST_EVENT_MODE
#define FMU_MASK_ENTER_CT_MODE        FMU_ST_EVENT_MODE
#define FMU_MASK_COMPLETED_INTEGRATOR FMU_ST_CT_MODE

/* ---- log categories (names as listed in modelDescription.xml) ---- */
typedef enum {
    FMU_LOG_EVENTS = 0, /* "logEvents": initialisation, resets, limit events */
    FMU_LOG_WARNING,    /* "logStatusWarning" */
    FMU_LOG_DISCARD,    /* "logStatusDiscard" */
    FMU_LOG_ERROR,      /* "logStatusError" */
    FMU_LOG_FATAL,      /* "logStatusFatal" */
    FMU_LOG_CALLS,      /* "logCalls": every FMI function call */
    FMU_LOG_SOLVER,     /* "logSolver": integrator statistics and messages */
    FMU_LOG_N
} fmu_log_category;

/* Name of a category; fmi2SetDebugLogging also accepts "logAll". */
const char *fmu_log_category_name(fmu_log_category cat);

/* ---- the instance base ---- */
struct fmu_var_table; /* fmu_vars.h */

typedef struct {
    fmi2CallbackFunctions cb;         /* the host's callbacks (copied) */
    char *instance_name;              /* owned copy */
    unsigned state;                   /* one FMU_ST_* bit */
    unsigned log_mask;                /* bit k: category k enabled */
    fmi2Real time;                    /* current (last successful) time */
    fmi2Type type;                    /* the interface it was instantiated for */
    const struct fmu_var_table *vars; /* the FMU's variables (fmu_vars.h) */
    size_t v_offset;                  /* where the instance keeps their values (fmu_values) */
} fmu_base;

/* The instance's value array (double[vars->vr_end], by value reference):
   at b->v_offset from the base, so that a copy of an instance has its own. */
#define fmu_values(b) ((double *)(void *)((char *)(b) + (b)->v_offset))

/* Zeroed memory from the host's allocator (calloc semantics); NULL on failure. */
void *fmu_alloc(const fmi2CallbackFunctions *cb, size_t n, size_t size);
void fmu_free(const fmi2CallbackFunctions *cb, void *p);

/* What fmi2Instantiate needs to know of an FMU. */
typedef struct {
    const char *model_name;
    size_t size;                      /* of its instance struct (fmu_base first) */
    const char *guid;                 /* the GUID of its modelDescription.xml */
    const struct fmu_var_table *vars; /* its variables */
    size_t v_offset;                  /* offsetof(instance, value array) */
    /* model exchange (fmu_common_me.c): the numbers of continuous states and
       event indicators; 0 states: co-simulation only */
    size_t n_states, n_event_indicators;
    /* Optional hooks of an FMU with a solver (NULL: the glue's default, for
       the solver-free FMUs):
         setup_experiment  fmi2SetupExperiment's checks and settings (default:
                           the start time, which must be finite; no tolerance
                           to take, nothing that ends at a stop time)
         terminate         before fmi2Terminate's change of state (e.g. the
                           solver statistics to the log)
         release           frees what the instance holds (fmi2FreeInstance;
                           default: nothing beyond the instance itself) */
    fmi2Status (*setup_experiment)(fmu_base *b, const char *fn, fmi2Boolean tolerance_defined,
                                   fmi2Real tolerance, fmi2Real start_time,
                                   fmi2Boolean stop_time_defined, fmi2Real stop_time);
    void (*terminate)(fmu_base *b);
    void (*release)(fmu_base *b);
} fmu_kind;

/*
 * The shared part of fmi2Instantiate: checks the arguments (logging through
 * functions->logger where possible: missing name, an interface the FMU does
 * not provide, wrong GUID), allocates a zeroed instance of kind->size bytes with the
 * host's allocator and fills the fmu_base at its start (state instantiated,
 * all log categories on if logging_on, the variables). NULL on any failure,
 * nothing left allocated. The FMU then sets its own start values.
 */
void *fmu_instance_new(const fmu_kind *kind, fmi2String instance_name, fmi2Type fmu_type,
                       fmi2String guid, const fmi2CallbackFunctions *functions,
                       fmi2Boolean logging_on);

/* The last step of fmi2FreeInstance: frees the base's allocations and the
   instance that starts with it (with the host's callbacks). */
void fmu_instance_free(fmu_base *b);

/* Provided by each FMU, for fmi2Instantiate, fmi2Reset, fmi2SetupExperiment,
   fmi2Terminate and fmi2FreeInstance of fmu_common_fmi2.c:
     fmu_model_kind     its fmu_kind (with its optional hooks)
     fmu_model_reset    the start values of everything (the base's time
                        too), releasing what the instance holds (called on
                        a zeroed instance by fmi2Instantiate, then by fmi2Reset) */
extern const fmu_kind fmu_model_kind;
void fmu_model_reset(fmu_base *b);

/* The state that fmi2ExitInitializationMode leaves the instance in: event
   mode in model exchange, stepComplete in co-simulation. */
unsigned fmu_initialised_state(const fmu_base *b);

/* Provided by each FMU with n_states > 0, for the model-exchange functions
   of fmu_common_me.c (which have checked the state machine, the array and
   its length, and that the states set are finite). Each returns fmi2OK,
   or its status after logging why:
     fmu_me_get_states      the continuous states x[n_states]
     fmu_me_set_states      takes new states x (the time is b->time)
     fmu_me_nominals        nominal magnitudes of the states
     fmu_me_derivatives     dx/dt at the current time, states and inputs
                            (fmi2Discard where the model ends: outside its
                            domain, the importer may retry a smaller step)
     fmu_me_indicators      the event indicators z[n_event_indicators] */
fmi2Status fmu_me_get_states(fmu_base *b, const char *fn, double x[]);
fmi2Status fmu_me_set_states(fmu_base *b, const char *fn, const double x[]);
fmi2Status fmu_me_nominals(fmu_base *b, const char *fn, double x[]);
fmi2Status fmu_me_derivatives(fmu_base *b, const char *fn, double dx[]);
fmi2Status fmu_me_indicators(fmu_base *b, const char *fn, double z[]);

/* ---- logging ---- */
#if defined(__GNUC__)
#define FMU_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define FMU_PRINTF(f, a)
#endif

/* Formats and logs if the category is enabled (always for >= fmi2Discard). */
void fmu_log(const fmu_base *b, fmi2Status status, fmu_log_category cat, const char *fmt, ...)
    FMU_PRINTF(4, 5);

/* Logs "<fn>: <message>" with the category implied by status. */
void fmu_log_status(const fmu_base *b, fmi2Status status, const char *fn, const char *fmt, ...)
    FMU_PRINTF(4, 5);

int fmu_log_enabled(const fmu_base *b, fmu_log_category cat);

/* Logs each line of msg as "<fn>: <prefix><line>" with status fmi2Error
   (for the "name = value: reason" lines of a parameter check). */
void fmu_log_lines(const fmu_base *b, const char *fn, const char *prefix, const char *msg);
/* The same with the status (and its category) of the call's result, for
   example fmi2Discard. */
void fmu_log_lines_status(const fmu_base *b, fmi2Status status, const char *fn, const char *prefix,
                          const char *msg);

/* ---- call checks ---- */

/* 0 if the state allows the call, else logs an illegal call sequence,
   puts the instance into the error state (unless fatal) and returns -1. */
int fmu_check_state(fmu_base *b, const char *fn, unsigned allowed);

/* 0 if (vr, value) are non-NULL where nvr > 0, else logs, -1. */
int fmu_check_array_args(const fmu_base *b, const char *fn, const fmi2ValueReference vr[],
                         size_t nvr, const void *values);

/* 0 if first <= vr < first + count, else logs "unknown value reference", -1. */
int fmu_check_vr_range(const fmu_base *b, const char *fn, const char *type_name,
                       fmi2ValueReference vr, fmi2ValueReference first, fmi2ValueReference count);

/* The getter or setter of a type the FMU has no variables of: fmi2OK for
   nvr == 0, else fmi2Error ("unknown value reference <vr[0]> of type <type_name>"). */
fmi2Status fmu_no_variables(const fmu_base *b, const char *fn, const char *type_name,
                            const fmi2ValueReference vr[], size_t nvr, const void *values);

/* Applies the state change of status (Error -> error state, Fatal -> fatal
   state), logs the call in category logCalls, returns status. */
fmi2Status fmu_finish(fmu_base *b, const char *fn, fmi2Status status);

#define FMU_ESCALATE(status, s)                   \
    do {                                          \
        fmi2Status fmu_s_ = (s);                  \
        if (fmu_s_ > (status)) (status) = fmu_s_; \
    } while (0)

#define FMU_BEGIN(c, name, mask)              \
    fmu_base *const fmu_b_ = (fmu_base *)(c); \
    const char *const fmu_fn_ = (name);       \
    fmi2Status fmu_status_ = fmi2OK;          \
    if (fmu_b_ == NULL) return fmi2Error;     \
    if (fmu_check_state(fmu_b_, fmu_fn_, (mask)) != 0) return fmi2Error

/* Escalates the status with s; leaves the function if it is >= fmi2Error. */
#define FMU_CHECK(s)                                  \
    do {                                              \
        FMU_ESCALATE(fmu_status_, (s));               \
        if (fmu_status_ > fmi2Discard) goto fmu_end_; \
    } while (0)

/* Logs "<fn>: <message>" with status st, escalates, leaves the function. */
#define FMU_FAIL(st, ...)                                   \
    do {                                                    \
        fmu_log_status(fmu_b_, (st), fmu_fn_, __VA_ARGS__); \
        FMU_ESCALATE(fmu_status_, (st));                    \
        goto fmu_end_;                                      \
    } while (0)

#define FMU_STATUS fmu_status_
#define FMU_FN     fmu_fn_
#define FMU_BASE   fmu_b_

#define FMU_END()                             \
    goto fmu_end_; /* marks the label used */ \
    fmu_end_:                                 \
    return fmu_finish(fmu_b_, fmu_fn_, fmu_status_)

/* ---- communication times ---- */

/* Relative tolerance of time comparisons: a communication point matches the
   FMU's time t when they differ by at most fmu_time_slack(t). Hosts
   accumulate t += h in floating point, which drifts from the FMU's own sum by
   rounding (a few ulps per step); 1e-9 allows that for ~1e6 steps while
   catching any skipped or repeated step longer than 1e-9 |t|. */
#define FMU_TIME_RTOL 1e-9

/* FMU_TIME_RTOL * max(1, |t|). */
double fmu_time_slack(double t);

/* The checks that open every fmi2DoStep: the communication point t is the
   FMU's time (within fmu_time_slack of it; NaN never matches) and the step
   size h is > 0 and finite. fmi2OK, or fmi2Error (logged). */
fmi2Status fmu_check_step(const fmu_base *b, const char *fn, double t, double h);

/* ---- byte buffers for serialised FMU states (no pointers, size-checked) ---- */
typedef struct {
    unsigned char *data; /* NULL: only count the size */
    size_t size;         /* capacity (ignored when counting) */
    size_t pos;          /* bytes written / read so far */
    int ok;              /* 0 after an overflow */
} fmu_buf;

void fmu_buf_put(fmu_buf *buf, const void *src, size_t n);
void fmu_buf_get(fmu_buf *buf, void *dst, size_t n);

/*
 * FMI functions defined once in fmu_common_fmi2.c for every FMU:
 *   fmi2GetTypesPlatform, fmi2GetVersion, fmi2SetDebugLogging,
 *   fmi2Instantiate, fmi2FreeInstance, fmi2Reset, fmi2SetupExperiment,
 *   fmi2Terminate (through the FMU's fmu_model_kind and its hooks, and
 *   fmu_model_reset), fmi2EnterInitializationMode,
 *   fmi2GetString, fmi2SetString (no String variables: any vr is unknown),
 *   fmi2GetDirectionalDerivative, fmi2GetRealOutputDerivatives (not provided:
 *   fmi2Error),
 *   fmi2CancelStep, fmi2GetStatus, fmi2GetRealStatus (fmi2LastSuccessfulTime),
 *   fmi2GetIntegerStatus, fmi2GetBooleanStatus (fmi2Terminated: never, neither
 *   model asks to stop),
 *   fmi2GetStringStatus,
 *   fmi2GetReal, fmi2GetInteger, fmi2GetBoolean, fmi2SetReal, fmi2SetInteger,
 *   fmi2SetBoolean (through the FMU's variable table and values, and its
 *   fmu_model_outputs: fmu_vars.h),
 *   fmi2FreeFMUstate, fmi2SerializedFMUstateSize, fmi2SerializeFMUstate,
 *   fmi2DeSerializeFMUstate (the snapshots of fmu_state.h, checked by the
 *   FMU's fmu_model_state_check).
 * and in fmu_common_me.c the model-exchange functions (through the FMU's
 * fmu_me_*): fmi2SetTime, fmi2SetContinuousStates, fmi2GetContinuousStates,
 * fmi2GetNominalsOfContinuousStates, fmi2GetDerivatives,
 * fmi2GetEventIndicators, fmi2EnterEventMode, fmi2NewDiscreteStates,
 * fmi2EnterContinuousTimeMode, fmi2CompletedIntegratorStep.
 */

#ifdef __cplusplus
}
#endif

#endif /* FMU_COMMON_H */
