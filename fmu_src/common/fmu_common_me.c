/* fmu_common_me.c -- the FMI 2.0 Model Exchange functions that are the same
   for every FMU here: the state machine of FMI 2.0 section 3.2.3, the checks
   of the arrays the importer passes, and the event iteration of models
   without discrete states or time events. The model itself answers through
   the fmu_me_* functions of fmu_common.h. */
#include <math.h>

#include "fmu_common.h"

/* The ME functions exist only for an instance of fmi2ModelExchange. */
#define ME_BEGIN(c, name, mask)              \
    FMU_BEGIN(c, name, mask);                \
    if (FMU_BASE->type != fmi2ModelExchange) \
    FMU_FAIL(fmi2Error, "a model-exchange function, but the instance is for co-simulation")

/* 0 if the array is given and has the FMU's length, else logs, -1. */
static int check_vector(const fmu_base *b, const char *fn, const void *a, size_t n, size_t expected,
                        const char *what)
{
    if (n != expected) {
        fmu_log_status(b, fmi2Error, fn, "%s = %lu: the FMU has %lu", what, (unsigned long)n,
                       (unsigned long)expected);
        return -1;
    }
    if (n > 0 && a == NULL) {
        fmu_log_status(b, fmi2Error, fn, "NULL array with %s = %lu", what, (unsigned long)n);
        return -1;
    }
    return 0;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    ME_BEGIN(c, "fmi2SetTime", FMU_MASK_SET_TIME);
    if (!isfinite(time)) FMU_FAIL(fmi2Error, "time = %g: not finite", time);
    FMU_BASE->time = time;
    FMU_END();
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    size_t i;
    ME_BEGIN(c, "fmi2SetContinuousStates", FMU_MASK_SET_STATES);
    if (check_vector(FMU_BASE, FMU_FN, x, nx, fmu_model_kind.n_states, "nx") != 0)
        FMU_CHECK(fmi2Error);
    for (i = 0; i < nx; i++)
        if (!isfinite(x[i])) FMU_FAIL(fmi2Error, "x[%lu] = %g: not finite", (unsigned long)i, x[i]);
    FMU_CHECK(fmu_me_set_states(FMU_BASE, FMU_FN, x));
    FMU_END();
}

/* The getters of vectors: x[n] of length `expected` through get. */
static fmi2Status get_vector(fmi2Component c, const char *name, unsigned mask, double x[], size_t n,
                             size_t expected, const char *what,
                             fmi2Status (*get)(fmu_base *, const char *, double *))
{
    ME_BEGIN(c, name, mask);
    if (check_vector(FMU_BASE, FMU_FN, x, n, expected, what) != 0) FMU_CHECK(fmi2Error);
    if (n > 0) FMU_CHECK(get(FMU_BASE, FMU_FN, x));
    FMU_END();
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    return get_vector(c, "fmi2GetContinuousStates", FMU_MASK_GET_STATES, x, nx,
                      fmu_model_kind.n_states, "nx", fmu_me_get_states);
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
    return get_vector(c, "fmi2GetNominalsOfContinuousStates", FMU_MASK_GET_NOMINALS, x_nominal, nx,
                      fmu_model_kind.n_states, "nx", fmu_me_nominals);
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    return get_vector(c, "fmi2GetDerivatives", FMU_MASK_GET_DERIVATIVES, derivatives, nx,
                      fmu_model_kind.n_states, "nx", fmu_me_derivatives);
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    return get_vector(c, "fmi2GetEventIndicators", FMU_MASK_GET_STATES, eventIndicators, ni,
                      fmu_model_kind.n_event_indicators, "ni", fmu_me_indicators);
}

fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    ME_BEGIN(c, "fmi2EnterEventMode", FMU_MASK_ENTER_EVENT_MODE);
    FMU_BASE->state = FMU_ST_EVENT_MODE;
    FMU_END();
}

/* Neither model has discrete states or time events: the right-hand sides
   switch with the continuous variables themselves (the event indicators
   only tell the importer's solver where), so an event iteration converges
   at once and never changes the states. */
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *eventInfo)
{
    ME_BEGIN(c, "fmi2NewDiscreteStates", FMU_MASK_NEW_DISCRETE_STATES);
    if (eventInfo == NULL) FMU_FAIL(fmi2Error, "NULL eventInfo");
    eventInfo->newDiscreteStatesNeeded = fmi2False;
    eventInfo->terminateSimulation = fmi2False;
    eventInfo->nominalsOfContinuousStatesChanged = fmi2False;
    eventInfo->valuesOfContinuousStatesChanged = fmi2False;
    eventInfo->nextEventTimeDefined = fmi2False;
    eventInfo->nextEventTime = 0.0;
    FMU_END();
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    ME_BEGIN(c, "fmi2EnterContinuousTimeMode", FMU_MASK_ENTER_CT_MODE);
    FMU_BASE->state = FMU_ST_CT_MODE;
    FMU_END();
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
                                       fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation)
{
    ME_BEGIN(c, "fmi2CompletedIntegratorStep", FMU_MASK_COMPLETED_INTEGRATOR);
    (void)noSetFMUStatePriorToCurrentPoint;
    if (enterEventMode == NULL || terminateSimulation == NULL) FMU_FAIL(fmi2Error, "NULL argument");
    *enterEventMode = fmi2False; /* no step events */
    *terminateSimulation = fmi2False;
    FMU_END();
}
