/* fmu_common_fmi2.c -- the FMI 2.0 functions that are the same for every FMU
   built on fmu_common.h (instance struct starting with an fmu_base). */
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

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2EnterInitializationMode", FMU_MASK_ENTER_INIT);
    FMU_BASE->state = FMU_ST_INIT_MODE;
    FMU_END();
}

/* ---- getters and setters: the FMU's fmu_model_get and fmu_model_set ---- */

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    FMU_BEGIN(c, "fmi2GetReal", FMU_MASK_GET);
    FMU_CHECK(fmu_model_get(FMU_BASE, FMU_FN, FMU_REAL, vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    FMU_BEGIN(c, "fmi2GetInteger", FMU_MASK_GET);
    FMU_CHECK(fmu_model_get(FMU_BASE, FMU_FN, FMU_INTEGER, vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    FMU_BEGIN(c, "fmi2GetBoolean", FMU_MASK_GET);
    FMU_CHECK(fmu_model_get(FMU_BASE, FMU_FN, FMU_BOOLEAN, vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    FMU_BEGIN(c, "fmi2SetReal", FMU_MASK_SET);
    FMU_CHECK(fmu_model_set(FMU_BASE, FMU_FN, FMU_REAL, vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    FMU_BEGIN(c, "fmi2SetInteger", FMU_MASK_SET);
    FMU_CHECK(fmu_model_set(FMU_BASE, FMU_FN, FMU_INTEGER, vr, nvr, value));
    FMU_END();
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    FMU_BEGIN(c, "fmi2SetBoolean", FMU_MASK_SET);
    FMU_CHECK(fmu_model_set(FMU_BASE, FMU_FN, FMU_BOOLEAN, vr, nvr, value));
    FMU_END();
}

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
    FMU_BEGIN(c, "fmi2SetString", FMU_MASK_SET);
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

fmi2Status fmi2CancelStep(fmi2Component c)
{
    FMU_BEGIN(c, "fmi2CancelStep", FMU_MASK_CANCEL_STEP);
    FMU_END();
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    FMU_BEGIN(c, "fmi2GetStatus", FMU_MASK_GET_STATUS);
    (void)value;
    FMU_FAIL(fmi2Discard, "status kind %d not provided (doStep is synchronous)", (int)s);
    FMU_END();
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    FMU_BEGIN(c, "fmi2GetRealStatus", FMU_MASK_GET_STATUS);
    if (value == NULL) FMU_FAIL(fmi2Error, "NULL value");
    if (s != fmi2LastSuccessfulTime) FMU_FAIL(fmi2Discard, "status kind %d not provided", (int)s);
    *value = FMU_BASE->time;
    FMU_END();
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    FMU_BEGIN(c, "fmi2GetIntegerStatus", FMU_MASK_GET_STATUS);
    (void)value;
    FMU_FAIL(fmi2Discard, "status kind %d not provided", (int)s);
    FMU_END();
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    FMU_BEGIN(c, "fmi2GetBooleanStatus", FMU_MASK_GET_STATUS);
    if (value == NULL) FMU_FAIL(fmi2Error, "NULL value");
    if (s != fmi2Terminated) FMU_FAIL(fmi2Discard, "status kind %d not provided", (int)s);
    /* fmi2True would mean that the model wants the simulation to end; neither
       FMU ever does (a discarded step is a solver failure, from which the
       master may go on from a restored state with a smaller step). */
    *value = fmi2False;
    FMU_END();
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    FMU_BEGIN(c, "fmi2GetStringStatus", FMU_MASK_GET_STATUS);
    (void)value;
    FMU_FAIL(fmi2Discard, "status kind %d not provided", (int)s);
    FMU_END();
}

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
