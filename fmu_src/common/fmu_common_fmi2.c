/* fmu_common_fmi2.c -- the FMI 2.0 functions that are the same for every FMU
   built on fmu_common.h (instance struct starting with an fmu_base). */
#include <math.h>
#include <string.h>

#include "fmu_common.h"
#include "fmu_state.h"
#include "fmu_vars.h"

const char *fmi2GetTypesPlatform(void)
{
    return fmi2TypesPlatform;
}

const char *fmi2GetVersion(void)
{
    return fmi2Version;
}

/* ---- the instance: the FMU's fmu_model_kind (and its hooks), fmu_model_reset ---- */

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    fmu_base *b = (fmu_base *)fmu_instance_new(&fmu_model_kind, instanceName, fmuType, fmuGUID,
                                               functions, loggingOn);
    (void)fmuResourceLocation;
    (void)visible;
    if (b == NULL) return NULL;
    fmu_model_reset(b);
    fmu_log(b, fmi2OK, FMU_LOG_EVENTS, "fmi2Instantiate: instance of %s created",
            fmu_model_kind.model_name);
    return b;
}

void fmi2FreeInstance(fmi2Component c)
{
    fmu_base *b = (fmu_base *)c;
    if (b == NULL) return;
    if (fmu_check_state(b, "fmi2FreeInstance", FMU_MASK_FREE_INSTANCE) != 0 &&
        b->state != FMU_ST_FATAL)
        return;
    if (fmu_model_kind.release != NULL) fmu_model_kind.release(b);
    fmu_instance_free(b);
}

fmi2Status fmi2Reset(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2Reset", FMU_MASK_RESET);
    fmu_model_reset(FMU_BASE);
    FMU_BASE->state = FMU_ST_INSTANTIATED;
    FMU_END();
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    size_t i;
    unsigned mask = 0;
    FMU_BEGIN(c, "fmi2SetDebugLogging", FMU_MASK_SET_DEBUG_LOGGING);
    if (nCategories == 0) {
        FMU_BASE->log_mask = loggingOn ? (1u << FMU_LOG_N) - 1u : 0u;
    } else {
        if (categories == NULL) FMU_FAIL(fmi2Error, "NULL categories with nCategories > 0");
        for (i = 0; i < nCategories; i++) {
            int k, found = 0;
            if (categories[i] == NULL) FMU_FAIL(fmi2Error, "NULL category name");
            if (strcmp(categories[i], "logAll") == 0) {
                mask |= (1u << FMU_LOG_N) - 1u;
                continue;
            }
            for (k = 0; k < FMU_LOG_N; k++) {
                if (strcmp(categories[i], fmu_log_category_name((fmu_log_category)k)) == 0) {
                    mask |= 1u << k;
                    found = 1;
                }
            }
            if (!found) FMU_FAIL(fmi2Error, "unknown log category '%s'", categories[i]);
        }
        if (loggingOn)
            FMU_BASE->log_mask |= mask;
        else
            FMU_BASE->log_mask &= ~mask;
    }
    FMU_END();
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    FMU_BEGIN(c, "fmi2SetupExperiment", FMU_MASK_SETUP_EXPERIMENT);
    if (fmu_model_kind.setup_experiment != NULL) {
        FMU_CHECK(fmu_model_kind.setup_experiment(FMU_BASE, FMU_FN, toleranceDefined, tolerance,
                                                  startTime, stopTimeDefined, stopTime));
    } else {
        if (!isfinite(startTime)) FMU_FAIL(fmi2Error, "startTime = %g: not finite", startTime);
        FMU_BASE->time = startTime;
    }
    FMU_END();
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2Terminate", FMU_MASK_TERMINATE);
    if (fmu_model_kind.terminate != NULL) fmu_model_kind.terminate(FMU_BASE);
    FMU_BASE->state = FMU_ST_TERMINATED;
    FMU_END();
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2EnterInitializationMode", FMU_MASK_ENTER_INIT);
    FMU_BASE->state = FMU_ST_INIT_MODE;
    FMU_END();
}

/* ---- getters and setters: the FMU's variable table and values (fmu_vars.h) ---- */

/* fmi2Get<Name> and fmi2Set<Name> for the FMI type ctype (fmu_type tag). */
#define FMU_GET_SET(Name, ctype, tag, set_mask)                                                 \
    fmi2Status fmi2Get##Name(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,        \
                             ctype value[])                                                     \
    {                                                                                           \
        FMU_BEGIN(c, "fmi2Get" #Name, FMU_MASK_GET);                                            \
        FMU_CHECK(fmu_vars_get(FMU_BASE, FMU_FN, tag, vr, nvr, value));                         \
        FMU_END();                                                                              \
    }                                                                                           \
    fmi2Status fmi2Set##Name(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,        \
                             const ctype value[])                                               \
    {                                                                                           \
        FMU_BEGIN(c, "fmi2Set" #Name, set_mask);                                                \
        FMU_CHECK(fmu_vars_set(FMU_BASE, FMU_BASE->vars, fmu_values(FMU_BASE), FMU_FN, tag, vr, \
                               nvr, value));                                                    \
        FMU_END();                                                                              \
    }

FMU_GET_SET(Real, fmi2Real, FMU_REAL, FMU_MASK_SET)
FMU_GET_SET(Integer, fmi2Integer, FMU_INTEGER, FMU_MASK_SET_DISCRETE)
FMU_GET_SET(Boolean, fmi2Boolean, FMU_BOOLEAN, FMU_MASK_SET_DISCRETE)

#undef FMU_GET_SET

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    FMU_BEGIN(c, "fmi2GetString", FMU_MASK_GET);
    FMU_CHECK(fmu_no_variables(FMU_BASE, FMU_FN, "String", vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    FMU_BEGIN(c, "fmi2SetString", FMU_MASK_SET_DISCRETE);
    FMU_CHECK(fmu_no_variables(FMU_BASE, FMU_FN, "String", vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    FMU_BEGIN(c, "fmi2GetDirectionalDerivative", FMU_MASK_DIRECTIONAL);
    (void)vUnknown_ref;
    (void)nUnknown;
    (void)vKnown_ref;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    FMU_FAIL(fmi2Error, "not provided (providesDirectionalDerivative is false)");
    FMU_END();
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    FMU_BEGIN(c, "fmi2GetRealOutputDerivatives", FMU_MASK_GET_OUTPUT_DERIVATIVES);
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    FMU_FAIL(fmi2Error, "not provided (maxOutputDerivativeOrder is 0)");
    FMU_END();
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2CancelStep", FMU_MASK_CANCEL_STEP);
    FMU_END();
}

/* ---- status queries: only fmi2LastSuccessfulTime and fmi2Terminated ---- */

/* fmi2Get<Name>Status of a type with no status kind provided: fmi2Discard. */
#define FMU_NO_STATUS(Name, ctype, why)                                                     \
    fmi2Status fmi2Get##Name##Status(fmi2Component c, const fmi2StatusKind s, ctype *value) \
    {                                                                                       \
        FMU_BEGIN(c, "fmi2Get" #Name "Status", FMU_MASK_GET_STATUS);                        \
        (void)value;                                                                        \
        FMU_FAIL(fmi2Discard, "status kind %d not provided" why, (int)s);                   \
        FMU_END();                                                                          \
    }

/* fmi2Get<Name>Status answering status kind `kind` with `answer`. */
#define FMU_ONE_STATUS(Name, ctype, kind, answer)                                           \
    fmi2Status fmi2Get##Name##Status(fmi2Component c, const fmi2StatusKind s, ctype *value) \
    {                                                                                       \
        FMU_BEGIN(c, "fmi2Get" #Name "Status", FMU_MASK_GET_STATUS);                        \
        if (value == NULL) FMU_FAIL(fmi2Error, "NULL value");                               \
        if (s != (kind)) FMU_FAIL(fmi2Discard, "status kind %d not provided", (int)s);      \
        *value = (answer);                                                                  \
        FMU_END();                                                                          \
    }

FMU_NO_STATUS(, fmi2Status, " (doStep is synchronous)")
FMU_NO_STATUS(Integer, fmi2Integer, "")
FMU_NO_STATUS(String, fmi2String, "")
FMU_ONE_STATUS(Real, fmi2Real, fmi2LastSuccessfulTime, FMU_BASE->time)
/* fmi2True would mean that the model wants the simulation to end; neither
   FMU ever does (a discarded step is a solver failure, from which the master
   may go on from a restored state with a smaller step). */
FMU_ONE_STATUS(Boolean, fmi2Boolean, fmi2Terminated, fmi2False)

#undef FMU_NO_STATUS
#undef FMU_ONE_STATUS

/* ---- FMU states: the snapshot container of fmu_state.h ---- */

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    FMU_BEGIN(c, "fmi2FreeFMUstate", FMU_MASK_SERIALIZE);
    if (FMUstate == NULL) FMU_FAIL(fmi2Error, "NULL FMUstate");
    fmu_free(&FMU_BASE->cb, *FMUstate);
    *FMUstate = NULL;
    FMU_END();
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    FMU_BEGIN(c, "fmi2SerializedFMUstateSize", FMU_MASK_SERIALIZE);
    const fmu_snapshot *s = (const fmu_snapshot *)FMUstate;
    if (s == NULL || size == NULL) FMU_FAIL(fmi2Error, "NULL argument");
    *size = s->size;
    FMU_END();
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size)
{
    FMU_BEGIN(c, "fmi2SerializeFMUstate", FMU_MASK_SERIALIZE);
    const fmu_snapshot *s = (const fmu_snapshot *)FMUstate;
    if (s == NULL || serializedState == NULL) FMU_FAIL(fmi2Error, "NULL argument");
    if (size != s->size)
        FMU_FAIL(fmi2Error, "size = %lu: the serialised state has %lu bytes", (unsigned long)size,
                 (unsigned long)s->size);
    memcpy(serializedState, s->data, s->size);
    FMU_END();
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate)
{
    FMU_BEGIN(c, "fmi2DeSerializeFMUstate", FMU_MASK_SERIALIZE);
    FMU_CHECK(fmu_snapshot_from_bytes(FMU_BASE, FMU_FN, serializedState, size,
                                      fmu_model_state_check, FMUstate));
    FMU_END();
}
