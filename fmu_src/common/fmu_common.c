/* fmu_common.c -- helpers of fmu_common.h: state checks, logging, times, buffers. */
#include "fmu_common.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { FMU_MSG_SIZE = 1024 };

static const char *const category_names[FMU_LOG_N] = {
    "logEvents",      "logStatusWarning", "logStatusDiscard", "logStatusError",
    "logStatusFatal", "logCalls",         "logSolver"};

const char *fmu_log_category_name(fmu_log_category cat)
{
    return (cat >= 0 && cat < FMU_LOG_N) ? category_names[cat] : "logAll";
}

/* The names of the states, by bit (FMU_ST_*). */
static const char *const state_names[] = {
    "instantiated", "initializationMode", "stepComplete",      "stepFailed", "terminated", "error",
    "fatal",        "eventMode",          "continuousTimeMode"};

static const char *state_name(unsigned state)
{
    unsigned k;
    for (k = 0; k < sizeof state_names / sizeof state_names[0]; k++)
        if (state == 1u << k) return state_names[k];
    return "unknown";
}

static fmu_log_category status_category(fmi2Status status)
{
    switch (status) {
    case fmi2Warning:
        return FMU_LOG_WARNING;
    case fmi2Discard:
        return FMU_LOG_DISCARD;
    case fmi2Error:
        return FMU_LOG_ERROR;
    case fmi2Fatal:
        return FMU_LOG_FATAL;
    default:
        return FMU_LOG_EVENTS;
    }
}

void *fmu_alloc(const fmi2CallbackFunctions *cb, size_t n, size_t size)
{
    if (cb != NULL && cb->allocateMemory != NULL) return cb->allocateMemory(n, size);
    return calloc(n, size);
}

void fmu_free(const fmi2CallbackFunctions *cb, void *p)
{
    if (p == NULL) return;
    if (cb != NULL && cb->freeMemory != NULL)
        cb->freeMemory(p);
    else
        free(p);
}

static void vlog_raw(const fmi2CallbackFunctions *cb, const char *name, fmi2Status status,
                     const char *category, const char *fmt, va_list ap)
{
    char msg[FMU_MSG_SIZE];
    if (cb == NULL || cb->logger == NULL) return;
    vsnprintf(msg, sizeof msg, fmt, ap);
    /* the host gets a finished message: no conversions left to expand */
    cb->logger(cb->componentEnvironment, name != NULL ? name : "?", status, category, msg);
}

static void log_raw(const fmi2CallbackFunctions *cb, const char *name, fmi2Status status,
                    const char *category, const char *fmt, ...) FMU_PRINTF(5, 6);
static void log_raw(const fmi2CallbackFunctions *cb, const char *name, fmi2Status status,
                    const char *category, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog_raw(cb, name, status, category, fmt, ap);
    va_end(ap);
}

static int instantiate_check(fmi2String instance_name, fmi2Type fmu_type, fmi2String guid,
                             const fmu_kind *kind, const fmi2CallbackFunctions *functions)
{
    const char *cat = category_names[FMU_LOG_ERROR];
    if (functions == NULL || functions->logger == NULL) return -1;
    if (instance_name == NULL || instance_name[0] == '\0') {
        log_raw(functions, "?", fmi2Error, cat, "fmi2Instantiate: missing instance name");
        return -1;
    }
    if (fmu_type != fmi2CoSimulation && !(fmu_type == fmi2ModelExchange && kind->n_states > 0)) {
        log_raw(functions, instance_name, fmi2Error, cat,
                "fmi2Instantiate: fmuType %d: only fmi2CoSimulation%s is supported", (int)fmu_type,
                kind->n_states > 0 ? " and fmi2ModelExchange" : "");
        return -1;
    }
    if (guid == NULL || strcmp(guid, kind->guid) != 0) {
        log_raw(functions, instance_name, fmi2Error, cat,
                "fmi2Instantiate: GUID '%s' does not match '%s'", guid != NULL ? guid : "(null)",
                kind->guid);
        return -1;
    }
    return 0;
}

static int base_init(fmu_base *b, fmi2String instance_name, const fmi2CallbackFunctions *functions,
                     fmi2Boolean logging_on)
{
    size_t n = strlen(instance_name) + 1;
    b->cb = *functions;
    b->instance_name = (char *)fmu_alloc(functions, n, 1);
    if (b->instance_name == NULL) return -1;
    memcpy(b->instance_name, instance_name, n);
    b->state = FMU_ST_INSTANTIATED;
    b->log_mask = logging_on ? (1u << FMU_LOG_N) - 1u : 0u;
    b->time = 0.0;
    return 0;
}

void *fmu_instance_new(const fmu_kind *kind, fmi2String instance_name, fmi2Type fmu_type,
                       fmi2String guid, const fmi2CallbackFunctions *functions,
                       fmi2Boolean logging_on)
{
    fmu_base *b;
    if (instantiate_check(instance_name, fmu_type, guid, kind, functions) != 0) return NULL;
    b = (fmu_base *)fmu_alloc(functions, 1, kind->size);
    if (b == NULL) return NULL;
    memset(b, 0, kind->size);
    if (base_init(b, instance_name, functions, logging_on) != 0) {
        fmu_free(functions, b);
        return NULL;
    }
    b->vars = kind->vars;
    b->v_offset = kind->v_offset;
    b->type = fmu_type;
    return b;
}

unsigned fmu_initialised_state(const fmu_base *b)
{
    return b->type == fmi2ModelExchange ? FMU_ST_EVENT_MODE : FMU_ST_STEP_COMPLETE;
}

void fmu_instance_free(fmu_base *b)
{
    const fmi2CallbackFunctions cb = b->cb; /* b itself is freed with it */
    fmu_free(&cb, b->instance_name);
    fmu_free(&cb, b);
}

int fmu_log_enabled(const fmu_base *b, fmu_log_category cat)
{
    return cat >= 0 && cat < FMU_LOG_N && (b->log_mask & (1u << cat)) != 0;
}

void fmu_log(const fmu_base *b, fmi2Status status, fmu_log_category cat, const char *fmt, ...)
{
    va_list ap;
    if (status < fmi2Discard && !fmu_log_enabled(b, cat)) return;
    va_start(ap, fmt);
    vlog_raw(&b->cb, b->instance_name, status, fmu_log_category_name(cat), fmt, ap);
    va_end(ap);
}

void fmu_log_status(const fmu_base *b, fmi2Status status, const char *fn, const char *fmt, ...)
{
    char msg[FMU_MSG_SIZE];
    va_list ap;
    fmu_log_category cat = status_category(status);
    if (status < fmi2Discard && !fmu_log_enabled(b, cat)) return;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    fmu_log(b, status, cat, "%s: %s", fn, msg);
}

void fmu_log_lines(const fmu_base *b, const char *fn, const char *prefix, const char *msg)
{
    fmu_log_lines_status(b, fmi2Error, fn, prefix, msg);
}

void fmu_log_lines_status(const fmu_base *b, fmi2Status status, const char *fn, const char *prefix,
                          const char *msg)
{
    char line[512];
    const char *p = msg;
    while (*p != '\0') {
        size_t n = strcspn(p, "\n");
        size_t k = n < sizeof line - 1 ? n : sizeof line - 1;
        memcpy(line, p, k);
        line[k] = '\0';
        if (k > 0) fmu_log_status(b, status, fn, "%s%s", prefix, line);
        p += n;
        if (*p == '\n') p++;
    }
}

int fmu_check_state(fmu_base *b, const char *fn, unsigned allowed)
{
    const int cs_only = (allowed & FMU_CS_ONLY) != 0 && b->type == fmi2ModelExchange;
    if ((b->state & allowed) != 0 && !cs_only) return 0;
    if (cs_only)
        fmu_log(b, fmi2Error, FMU_LOG_ERROR,
                "%s: illegal call sequence (a co-simulation function, but the instance is for "
                "model exchange)",
                fn);
    else
        fmu_log(b, fmi2Error, FMU_LOG_ERROR, "%s: illegal call sequence (state %s)", fn,
                state_name(b->state));
    /* FMI 2.0, section 2.1.3: after fmi2Error the instance is in the error
       state, whatever caused it (a fatal one stays fatal) */
    if (b->state != FMU_ST_FATAL) b->state = FMU_ST_ERROR;
    return -1;
}

int fmu_check_array_args(const fmu_base *b, const char *fn, const fmi2ValueReference vr[],
                         size_t nvr, const void *values)
{
    if (nvr == 0) return 0;
    if (vr == NULL || values == NULL) {
        fmu_log(b, fmi2Error, FMU_LOG_ERROR, "%s: NULL %s with nvr = %lu", fn,
                vr == NULL ? "vr" : "value", (unsigned long)nvr);
        return -1;
    }
    return 0;
}

int fmu_check_vr_range(const fmu_base *b, const char *fn, const char *type_name,
                       fmi2ValueReference vr, fmi2ValueReference first, fmi2ValueReference count)
{
    if (vr >= first && vr - first < count) return 0;
    fmu_log(b, fmi2Error, FMU_LOG_ERROR, "%s: unknown value reference %u of type %s", fn,
            (unsigned)vr, type_name);
    return -1;
}

fmi2Status fmu_no_variables(const fmu_base *b, const char *fn, const char *type_name,
                            const fmi2ValueReference vr[], size_t nvr, const void *values)
{
    if (fmu_check_array_args(b, fn, vr, nvr, values) != 0) return fmi2Error;
    if (nvr > 0 && fmu_check_vr_range(b, fn, type_name, vr[0], 0, 0) != 0) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmu_finish(fmu_base *b, const char *fn, fmi2Status status)
{
    if (status == fmi2Fatal)
        b->state = FMU_ST_FATAL;
    else if (status == fmi2Error)
        b->state = FMU_ST_ERROR;
    if (fmu_log_enabled(b, FMU_LOG_CALLS))
        log_raw(&b->cb, b->instance_name, status, category_names[FMU_LOG_CALLS], "%s -> %s", fn,
                status == fmi2OK        ? "fmi2OK"
                : status == fmi2Warning ? "fmi2Warning"
                : status == fmi2Discard ? "fmi2Discard"
                : status == fmi2Error   ? "fmi2Error"
                : status == fmi2Fatal   ? "fmi2Fatal"
                                        : "fmi2Pending");
    return status;
}

double fmu_time_slack(double t)
{
    return FMU_TIME_RTOL * fmax(1.0, fabs(t));
}

fmi2Status fmu_check_step(const fmu_base *b, const char *fn, double t, double h)
{
    if (!(fabs(t - b->time) <= fmu_time_slack(b->time))) { /* also NaN */
        fmu_log_status(b, fmi2Error, fn,
                       "currentCommunicationPoint = %.17g does not match the time %.17g", t,
                       b->time);
        return fmi2Error;
    }
    if (!(h > 0) || !isfinite(h)) {
        fmu_log_status(b, fmi2Error, fn, "communicationStepSize = %g: must be > 0 and finite", h);
        return fmi2Error;
    }
    return fmi2OK;
}

void fmu_buf_put(fmu_buf *buf, const void *src, size_t n)
{
    if (!buf->ok) return;
    if (buf->data != NULL) {
        if (n > buf->size - buf->pos) {
            buf->ok = 0;
            return;
        }
        memcpy(buf->data + buf->pos, src, n);
    }
    buf->pos += n;
}

void fmu_buf_get(fmu_buf *buf, void *dst, size_t n)
{
    if (!buf->ok || buf->data == NULL || n > buf->size - buf->pos) {
        buf->ok = 0;
        return;
    }
    memcpy(dst, buf->data + buf->pos, n);
    buf->pos += n;
}
