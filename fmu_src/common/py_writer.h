/*
 * py_writer.h -- a Python module mirroring parameter rows (param_rows.h):
 * tuples of ParamRow (name, C type, elements, type, default, bounds, items,
 * unit, quantity, description), and a frozen dataclass with a typed field
 * and default per row of the first tuple. Written at build time by a
 * generator program; the module is committed and a test regenerates and
 * compares it, so that the Python side is made from the C tables.
 */
#ifndef PY_WRITER_H
#define PY_WRITER_H

#include <stdio.h>

#include "fmu_vars.h"
#include "param_rows.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One tuple of rows: row k and the default of its element elem, through ctx. */
typedef struct {
    const char *name;    /* e.g. "ARM_PARAM_ROWS" */
    const char *comment; /* the comment line above it */
    int n_rows;
    const prow *(*row)(const void *ctx, int k);
    double (*value)(const void *ctx, int k, int elem);
    const void *ctx;
} fmu_py_rows;

/* ctx of the rows of a record, with a record holding the defaults. */
typedef struct {
    const prow *rows;
    const void *defaults;
} fmu_py_record;
const prow *fmu_py_record_row(const void *ctx, int k);
double fmu_py_record_value(const void *ctx, int k, int elem);

/* ctx of some rows of an FMU's variable table, with its start values. */
typedef struct {
    const fmu_var *vars;
    const int *which;    /* row indices into vars */
    const double *start; /* indexed by value reference */
} fmu_py_vars;
const prow *fmu_py_vars_row(const void *ctx, int k);
double fmu_py_vars_value(const void *ctx, int k, int elem);

typedef struct {
    const char *doc;         /* the module docstring's first line */
    const char *generator;   /* the generator program's source */
    const char *source;      /* the table header(s) */
    const char *import_line; /* imports ParamRow: "from ..param_rows import ParamRow" */
    const fmu_py_rows *tables;
    int n_tables;
    const char *class_name; /* the dataclass of tables[0] */
    const char *class_doc;
} fmu_py_module;

void fmu_py_write(FILE *f, const fmu_py_module *m);

/* Writes m to path; 0, or 1 (perror) on failure. */
int fmu_py_write_file(const char *path, const fmu_py_module *m);

#ifdef __cplusplus
}
#endif

#endif /* PY_WRITER_H */
