/*
 * py_writer.h -- a Python module mirroring a parameter record's rows
 * (param_rows.h): one ParamRow per field (name, C type, elements, type,
 * default, bounds, items, unit, quantity, description) and a frozen
 * dataclass with a typed field and default per row. Written at build time
 * by a generator program; the module is committed and a test regenerates
 * and compares it, so that the Python side is made from the C table.
 */
#ifndef PY_WRITER_H
#define PY_WRITER_H

#include <stdio.h>

#include "param_rows.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const char *doc;          /* the module docstring's first line */
    const char *generator;    /* the generator program's source */
    const char *source;       /* the table header */
    const char *import_line;  /* imports ParamRow, e.g. "from .param_rows import ParamRow" */
    const char *rows_name;    /* the tuple of rows, e.g. "ARM_PARAM_ROWS" */
    const char *class_name;   /* the dataclass, e.g. "ArmParamsFields" */
    const char *class_doc;
    const prow *rows;
    int n_rows;
    const void *defaults;     /* a record holding the defaults */
} fmu_py_module;

void fmu_py_write(FILE *f, const fmu_py_module *m);

#ifdef __cplusplus
}
#endif

#endif /* PY_WRITER_H */
