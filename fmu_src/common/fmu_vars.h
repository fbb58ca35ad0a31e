/*
 * fmu_vars.h -- an FMU's variables as one table, and the getters and setters
 * made from it.
 *
 * An FMU declares its variables in an X-macro TABLE(X, ctx) (see
 * arm_fmu/variables.h) whose rows are
 *
 *   X(ctx, ID, name, count, type, role, start, lo, hi, unit, quantity, description)
 *
 *   ctx     passed through unchanged (the expanders below take a prefix)
 *   ID      <prefix>ID is the value reference of the first element; element
 *           k (1-based, "name[k]" if count > 1) has that + k - 1. Value
 *           references are consecutive in table order.
 *   type    REAL, INT, BOOL, ENUM("...") as in param_rows.h (ENUM is an FMI
 *           Integer)
 *   role    INPUT, OUTPUT, OUTPUT_DISCRETE, LOCAL, LOCAL_DISCRETE, PARAMETER
 *           (causality, variability and initial, see FMU_ROLE_*; LOCAL: a
 *           calculated continuous variable, such as a model-exchange
 *           derivative; LOCAL_DISCRETE: the solver statistics)
 *   start   an expression (i: the element index); ignored for outputs
 *   lo, hi, unit, quantity, description  as in param_rows.h
 *
 * The FMU keeps every value as a double in an array indexed by value
 * reference (Integer and Boolean values exactly), so that getting, setting,
 * saving and restoring are the same code for every variable.
 */
#ifndef FMU_VARS_H
#define FMU_VARS_H

#include <stddef.h>

#include "fmu_common.h"
#include "param_rows.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(INPUT) || defined(OUTPUT) || defined(OUTPUT_DISCRETE) || defined(LOCAL) || \
    defined(LOCAL_DISCRETE) || defined(PARAMETER)
#error "fmu_vars.h: a table role token is defined as a macro"
#endif

/* FMU_LOCAL: computed by the FMU like an output, readable, but not a signal
   to connect (model-exchange derivatives, solver statistics). */
typedef enum { FMU_INPUT, FMU_OUTPUT, FMU_LOCAL, FMU_PARAMETER } fmu_causality;
typedef enum { FMU_CONTINUOUS, FMU_DISCRETE, FMU_FIXED } fmu_variability;
typedef enum { FMU_INITIAL_NONE, FMU_INITIAL_EXACT, FMU_INITIAL_CALCULATED } fmu_initial;
typedef enum { FMU_REAL, FMU_INTEGER, FMU_BOOLEAN } fmu_type;

#define FMU_ROLE_INPUT           FMU_INPUT, FMU_CONTINUOUS, FMU_INITIAL_NONE
#define FMU_ROLE_OUTPUT          FMU_OUTPUT, FMU_CONTINUOUS, FMU_INITIAL_CALCULATED
#define FMU_ROLE_OUTPUT_DISCRETE FMU_OUTPUT, FMU_DISCRETE, FMU_INITIAL_CALCULATED
#define FMU_ROLE_LOCAL_DISCRETE  FMU_LOCAL, FMU_DISCRETE, FMU_INITIAL_CALCULATED
#define FMU_ROLE_PARAMETER       FMU_PARAMETER, FMU_FIXED, FMU_INITIAL_EXACT
#define FMU_ROLE_LOCAL           FMU_LOCAL, FMU_CONTINUOUS, FMU_INITIAL_CALCULATED

/* One row: a variable of `count` elements. */
typedef struct {
    prow p;                /* name, count, type, bounds, unit, ... (offset unused) */
    fmi2ValueReference vr; /* of the first element */
    fmu_causality causality;
    fmu_variability variability;
    fmu_initial initial;
} fmu_var;

/* The initialiser of a row (the columns of the X-macro, vr first). */
#define FMU_VAR(vr, name, count, type, role, lo, hi, unit, quantity, desc)                         \
    {                                                                                              \
        {name, 0,        (count), PROW_TYPE_##type, PROW_LO_##lo, PROW_HI_##hi, PROW_ITEMS_##type, \
         unit, quantity, desc},                                                                    \
            (vr), FMU_ROLE_##role                                                                  \
    }

/* Expanders of a table TABLE(X, ctx), ctx as noted:
     enum { TABLE(FMU_X_VR, PREFIX_) END };     PREFIX_ID: value reference of the
                                                first element, PREFIX_ID_LAST_ of the last
     enum { TABLE(FMU_X_INDEX, PREFIX_) N };    PREFIX_ID: row index
     const fmu_var rows[] = { TABLE(FMU_X_ROW, VR_PREFIX_) };
     TABLE(FMU_X_START, VR_PREFIX_)             v[VR_PREFIX_ID + i] = start (int i
                                                declared, v indexed by value reference) */
#define FMU_X_VR(prefix, id, name, count, ...) \
    prefix##id, prefix##id##_LAST_ = prefix##id + (count)-1,
#define FMU_X_INDEX(prefix, id, ...) prefix##id,
#define FMU_X_ROW(prefix, id, name, count, type, role, start, lo, hi, unit, quantity, desc) \
    FMU_VAR(prefix##id, name, count, type, role, lo, hi, unit, quantity, desc),
#define FMU_X_START(prefix, id, name, count, type, role, start, ...) \
    for (i = 0; i < (count); i++) v[prefix##id + i] = (double)(start);

/* The row of an unbounded Real input or output (role INPUT or OUTPUT) with
   start 0 (an output's start is not used): most inputs and outputs. */
#define FMU_X_REAL_IO(X, ctx, role, id, name, count, unit, quantity, desc) \
    X(ctx, id, name, count, REAL, role, 0.0, UNBOUNDED, UNBOUNDED, unit, quantity, desc)

/* A table inside a table: the inner table is expanded with the outer
   table's (X, ctx) as its ctx, and its rows call X through FMU_X_CALL. */
#define FMU_X_UNPACK_(...)       __VA_ARGS__
#define FMU_X_CALL_(X, ctx, ...) X(ctx, __VA_ARGS__)
#define FMU_X_CALL__(...)        FMU_X_CALL_(__VA_ARGS__)
#define FMU_X_CALL(X_ctx, ...)   FMU_X_CALL__(FMU_X_UNPACK_ X_ctx, __VA_ARGS__)

/* A record's parameter table (param_rows.h: RECORD(X, ctx) with rows
   X(ctx, field, dims, type, default, lo, hi, unit, quantity, description))
   as parameter variables of an FMU table: RECORD(FMU_X_PARAM, (X, ctx,
   record_type)) gives one row per field, named and identified by the field,
   its default (i: the element index) as start value. */
#define FMU_X_PARAM(X_ctx_rec, field, dims, type, def, lo, hi, unit, quantity, desc) \
    FMU_X_PARAM__(FMU_X_UNPACK_ X_ctx_rec, field, type, def, lo, hi, unit, quantity, desc)
#define FMU_X_PARAM__(...) FMU_X_PARAM_(__VA_ARGS__)
#define FMU_X_PARAM_(X, ctx, rec_type, field, type, def, lo, hi, unit, quantity, desc)             \
    X(ctx, field, #field, PROW_COUNT(rec_type, field, type), type, PARAMETER, (def), lo, hi, unit, \
      quantity, desc)

typedef struct fmu_var_table {
    const fmu_var *vars; /* in value-reference order */
    int n_vars;
    fmi2ValueReference vr_end; /* one past the last value reference */
} fmu_var_table;

/* The FMI type of a row: Real, Integer (INT and ENUM) or Boolean. */
fmu_type fmu_var_type(const fmu_var *x);
const char *fmu_type_name(fmu_type type);

/* The row holding vr and the element index; NULL if there is none. */
const fmu_var *fmu_var_find(const fmu_var_table *t, fmi2ValueReference vr, int *elem);

/* "name" or "name[elem + 1]". */
void fmu_var_name(const fmu_var *x, int elem, char *buf, size_t size);

/* Fills a record from the values of its parameter variables (the rows of
   FMU_X_PARAM: one variable per row of `rows`, of the same name). */
void fmu_vars_to_record(const fmu_var_table *t, const double v[], const prow rows[], int n_rows,
                        void *rec);

/* The name of the element with value reference vr into buf ("?" if none); buf. */
const char *fmu_vars_name(const fmu_var_table *t, fmi2ValueReference vr, char *buf, size_t size);

/* Why v is not a value of the row's FMI type (NULL if it is): Reals finite,
   Integers integral within 32 bits, Booleans 0 or 1. */
const char *fmu_var_value_problem(const fmu_var *x, double v);

/* 0 if the arrays are given and every vr names a variable of the FMI type
   `type`, else logs ("unknown value reference ...") and -1. */
int fmu_vars_check(const fmu_base *b, const fmu_var_table *t, const char *fn, fmu_type type,
                   const fmi2ValueReference vr[], size_t nvr, const void *value);

/* 1 if one of vr[] is computed by the FMU, an output or a local variable
   (vr[] checked by fmu_vars_check). */
int fmu_vars_any_output(const fmu_var_table *t, const fmi2ValueReference vr[], size_t nvr);

/* 0 if every v[vr[i]] is a value of its type (fmu_var_value_problem), else
   logs "<name> = <value> at t = <time>: <why>" and -1 (after fmu_vars_check). */
int fmu_vars_check_values(const fmu_base *b, const fmu_var_table *t, const double v[],
                          const char *fn, const fmi2ValueReference vr[], size_t nvr);

/* The values v[vr[i]] as fmi2Real, fmi2Integer or fmi2Boolean (after fmu_vars_check). */
void fmu_vars_copy_out(const double v[], fmu_type type, const fmi2ValueReference vr[], size_t nvr,
                       void *value);

/* fmi2Set*: checks every value first (known, of the type, not an output, a
   fixed parameter only before fmi2ExitInitializationMode, a value of its
   type: Real values finite), so that a failed call changes nothing; then
   stores into v[]. */
fmi2Status fmu_vars_set(const fmu_base *b, const fmu_var_table *t, double v[], const char *fn,
                        fmu_type type, const fmi2ValueReference vr[], size_t nvr,
                        const void *value);

/* fmi2Get*: checks the arguments, brings the outputs among vr[] up to date
   (fmu_model_outputs), checks every value (fmu_vars_check_values: never a
   non-finite Real) and copies them out; b's own variables and values. */
fmi2Status fmu_vars_get(fmu_base *b, const char *fn, fmu_type type, const fmi2ValueReference vr[],
                        size_t nvr, void *value);

/* Provided by each FMU, called by fmu_vars_get (the fmi2Get* functions of
   fmu_common_fmi2.c): computes the outputs among vr[] (checked by
   fmu_vars_check) into the instance's values if they are not current.
   fmi2Status, logged on failure. */
fmi2Status fmu_model_outputs(fmu_base *b, const char *fn, const fmi2ValueReference vr[],
                             size_t nvr);

#ifdef __cplusplus
}
#endif

#endif /* FMU_VARS_H */
