/* fmu_vars.c -- lookups, getters and setters over an FMU's variable table
   (fmu_vars.h). */
#include "fmu_vars.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

fmu_type fmu_var_type(const fmu_var *x)
{
    switch (x->p.type) {
    case PROW_REAL:
        return FMU_REAL;
    case PROW_BOOL:
        return FMU_BOOLEAN;
    default:
        return FMU_INTEGER;
    }
}

const char *fmu_type_name(fmu_type type)
{
    return type == FMU_REAL ? "Real" : type == FMU_INTEGER ? "Integer" : "Boolean";
}

const fmu_var *fmu_var_find(const fmu_var_table *t, fmi2ValueReference vr, int *elem)
{
    int lo = 0, hi = t->n_vars - 1;
    while (lo <= hi) { /* rows are in value-reference order */
        const int mid = lo + (hi - lo) / 2;
        const fmu_var *x = &t->vars[mid];
        if (vr < x->vr)
            hi = mid - 1;
        else if (vr >= x->vr + (fmi2ValueReference)x->p.count)
            lo = mid + 1;
        else {
            if (elem != NULL) *elem = (int)(vr - x->vr);
            return x;
        }
    }
    return NULL;
}

void fmu_var_name(const fmu_var *x, int elem, char *buf, size_t size)
{
    prow_elem_name(&x->p, elem, buf, size);
}

void fmu_vars_to_record(const fmu_var_table *t, const double v[], const prow rows[], int n_rows,
                        void *rec)
{
    int k, j, i;
    for (k = 0; k < n_rows; k++)
        for (j = 0; j < t->n_vars; j++) {
            const fmu_var *x = &t->vars[j];
            if (x->causality != FMU_PARAMETER || strcmp(x->p.name, rows[k].name) != 0) continue;
            for (i = 0; i < rows[k].count && i < x->p.count; i++)
                prow_set(rec, &rows[k], i, v[x->vr + (unsigned)i]);
        }
}

const char *fmu_vars_name(const fmu_var_table *t, fmi2ValueReference vr, char *buf, size_t size)
{
    int elem;
    const fmu_var *x = fmu_var_find(t, vr, &elem);
    if (x != NULL)
        fmu_var_name(x, elem, buf, size);
    else
        snprintf(buf, size, "?");
    return buf;
}

const char *fmu_var_value_problem(const fmu_var *x, double v)
{
    switch (fmu_var_type(x)) {
    case FMU_REAL:
        return isfinite(v) ? NULL : "not a finite number";
    case FMU_INTEGER:
        return v == floor(v) && v >= -2147483648.0 && v <= 2147483647.0 ? NULL : "not an Integer";
    case FMU_BOOLEAN:
        return v == 0.0 || v == 1.0 ? NULL : "not a Boolean (0 or 1)";
    }
    return "of an unknown type";
}

int fmu_vars_check_values(const fmu_base *b, const fmu_var_table *t, const double v[],
                          const char *fn, const fmi2ValueReference vr[], size_t nvr)
{
    size_t i;
    for (i = 0; i < nvr; i++) {
        int elem;
        const fmu_var *x = fmu_var_find(t, vr[i], &elem);
        const char *why = fmu_var_value_problem(x, v[vr[i]]);
        if (why != NULL) {
            char name[64];
            fmu_var_name(x, elem, name, sizeof name);
            fmu_log_status(b, fmi2Error, fn, "%s = %g at t = %.17g: %s", name, v[vr[i]], b->time,
                           why);
            return -1;
        }
    }
    return 0;
}

int fmu_vars_check(const fmu_base *b, const fmu_var_table *t, const char *fn, fmu_type type,
                   const fmi2ValueReference vr[], size_t nvr, const void *value)
{
    size_t i;
    if (fmu_check_array_args(b, fn, vr, nvr, value) != 0) return -1;
    for (i = 0; i < nvr; i++) {
        int elem;
        const fmu_var *x = fmu_var_find(t, vr[i], &elem);
        char name[64];
        if (x == NULL) {
            fmu_log_status(b, fmi2Error, fn, "unknown value reference %u of type %s",
                           (unsigned)vr[i], fmu_type_name(type));
            return -1;
        }
        if (fmu_var_type(x) != type) {
            fmu_var_name(x, elem, name, sizeof name);
            fmu_log_status(b, fmi2Error, fn, "unknown value reference %u of type %s (%s is %s)",
                           (unsigned)vr[i], fmu_type_name(type), name,
                           fmu_type_name(fmu_var_type(x)));
            return -1;
        }
    }
    return 0;
}

int fmu_vars_any_output(const fmu_var_table *t, const fmi2ValueReference vr[], size_t nvr)
{
    size_t i;
    for (i = 0; i < nvr; i++) {
        const fmu_var *x = fmu_var_find(t, vr[i], NULL);
        if (x != NULL && (x->causality == FMU_OUTPUT || x->causality == FMU_LOCAL)) return 1;
    }
    return 0;
}

void fmu_vars_copy_out(const double v[], fmu_type type, const fmi2ValueReference vr[], size_t nvr,
                       void *value)
{
    size_t i;
    for (i = 0; i < nvr; i++) {
        const double x = v[vr[i]];
        switch (type) {
        case FMU_REAL:
            ((fmi2Real *)value)[i] = x;
            break;
        case FMU_INTEGER:
            ((fmi2Integer *)value)[i] = x > 2147483647.0 ? 2147483647 : (fmi2Integer)x;
            break;
        case FMU_BOOLEAN:
            ((fmi2Boolean *)value)[i] = x != 0 ? fmi2True : fmi2False;
            break;
        }
    }
}

/* fmi2Boolean values other than fmi2True (1) and fmi2False (0) are taken as
   fmi2True (C's rule), with fmi2Warning and a message naming the variable:
   a host that passes a wrong integer for a Boolean (fmi4j did) is told. */
static fmi2Status boolean_warnings(const fmu_base *b, const fmu_var_table *t, const char *fn,
                                   const fmi2ValueReference vr[], size_t nvr, const void *value)
{
    fmi2Status st = fmi2OK;
    size_t i;
    for (i = 0; i < nvr; i++) {
        const fmi2Boolean x = ((const fmi2Boolean *)value)[i];
        char name[64];
        if (x == fmi2True || x == fmi2False) continue;
        fmu_vars_name(t, vr[i], name, sizeof name);
        fmu_log_status(b, fmi2Warning, fn,
                       "%s = %d: neither fmi2True (1) nor fmi2False (0), taken as fmi2True", name,
                       (int)x);
        st = fmi2Warning;
    }
    return st;
}

fmi2Status fmu_vars_set(const fmu_base *b, const fmu_var_table *t, double v[], const char *fn,
                        fmu_type type, const fmi2ValueReference vr[], size_t nvr, const void *value)
{
    size_t i;
    if (fmu_vars_check(b, t, fn, type, vr, nvr, value) != 0) return fmi2Error;
    for (i = 0; i < nvr; i++) {
        int elem;
        const fmu_var *x = fmu_var_find(t, vr[i], &elem);
        char name[64];
        fmu_var_name(x, elem, name, sizeof name);
        if (x->causality == FMU_OUTPUT || x->causality == FMU_LOCAL) {
            fmu_log_status(b, fmi2Error, fn, "%s is %s: it cannot be set", name,
                           x->causality == FMU_OUTPUT ? "an output" : "computed by the FMU");
            return fmi2Error;
        }
        if (x->causality == FMU_PARAMETER && b->state != FMU_ST_INSTANTIATED &&
            b->state != FMU_ST_INIT_MODE) {
            fmu_log_status(b, fmi2Error, fn,
                           "%s is a fixed parameter: set it before fmi2ExitInitializationMode",
                           name);
            return fmi2Error;
        }
        if (type == FMU_REAL) { /* fmi2Integer and fmi2Boolean values are all valid */
            const double v_new = ((const fmi2Real *)value)[i];
            const char *why = fmu_var_value_problem(x, v_new);
            if (why != NULL) {
                fmu_log_status(b, fmi2Error, fn, "%s = %g: %s", name, v_new, why);
                return fmi2Error;
            }
        }
    }
    for (i = 0; i < nvr; i++) {
        switch (type) {
        case FMU_REAL:
            v[vr[i]] = ((const fmi2Real *)value)[i];
            break;
        case FMU_INTEGER:
            v[vr[i]] = (double)((const fmi2Integer *)value)[i];
            break;
        case FMU_BOOLEAN:
            v[vr[i]] = ((const fmi2Boolean *)value)[i] ? 1.0 : 0.0;
            break;
        }
    }
    return type == FMU_BOOLEAN ? boolean_warnings(b, t, fn, vr, nvr, value) : fmi2OK;
}

fmi2Status fmu_vars_get(fmu_base *b, const char *fn, fmu_type type, const fmi2ValueReference vr[],
                        size_t nvr, void *value)
{
    const double *v = fmu_values(b);
    fmi2Status st;
    if (fmu_vars_check(b, b->vars, fn, type, vr, nvr, value) != 0) return fmi2Error;
    st = fmu_model_outputs(b, fn, vr, nvr);
    if (st != fmi2OK) return st;
    if (fmu_vars_check_values(b, b->vars, v, fn, vr, nvr) != 0) return fmi2Error;
    fmu_vars_copy_out(v, type, vr, nvr, value);
    return fmi2OK;
}
