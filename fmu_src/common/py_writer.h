/*
 * py_writer.h -- a Python module mirroring parameter rows (param_rows.h) of
 * an FMU's variable table (fmu_vars.h):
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

/* One tuple: some rows of an FMU's variable table (a parameter record's
   rows as FMU_X_PARAM lays them out, or the FMU's own), with their start
   values as defaults. */
typedef struct {
    const char *name;    /* e.g. "ARM_PARAM_ROWS" */
    const char *comment; /* the comment line above it */
    const int *rows;     /* row indices into the variable table */
    int n_rows;
} fmu_py_rows;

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

/* Writes m, its rows from vars, the defaults from start (by value reference). */
void fmu_py_write(FILE *f, const fmu_py_module *m, const fmu_var *vars, const double start[]);

/* fmu_py_write to path; 0, or 1 (perror) on failure. */
int fmu_py_write_file(const char *path, const fmu_py_module *m, const fmu_var *vars,
                      const double start[]);

#ifdef __cplusplus
}
#endif

#endif /* PY_WRITER_H */
