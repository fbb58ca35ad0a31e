/*
 * param_rows.h -- rows of a parameter table: what a parameter is (name,
 * element count, type, bounds, unit, quantity, description) and the checks
 * and messages that follow from it. Plain C99, no FMI: the dynamics core and
 * the PID law use it for their parameter records, the FMUs for their own
 * variables, the build-time writers for modelDescription.xml, the
 * documentation and the Python mirrors.
 *
 * A table is an X-macro whose rows carry these columns as tokens:
 *
 *   type   REAL (double), INT (int), BOOL (int, 0 or 1), or
 *          ENUM("label0|label1|...") (int; the values lo..hi, one label each)
 *   lo     UNBOUNDED, GT(x) (exclusive) or GE(x) (inclusive)
 *   hi     UNBOUNDED, LT(x) (exclusive) or LE(x) (inclusive)
 *
 * The PROW_* macros below turn them into C (PROW_CTYPE_##type is the C type,
 * PROW_LO_##lo the initialiser of the lower bound, ...). A record's rows are
 * `prow` values made with PROW_ROW; the functions read, write and check any
 * record through them.
 */
#ifndef PARAM_ROWS_H
#define PARAM_ROWS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The column tokens are pasted, never expanded on their own: a macro of the
   same name would break every table that passes them through another macro. */
#if defined(REAL) || defined(INT) || defined(BOOL) || defined(ENUM) || defined(UNBOUNDED) || \
    defined(GT) || defined(GE) || defined(LT) || defined(LE)
#error "param_rows.h: a table column token is defined as a macro"
#endif

typedef enum { PROW_REAL, PROW_INT, PROW_BOOL, PROW_ENUM } prow_type;
typedef enum { PROW_UNBOUNDED, PROW_INCLUSIVE, PROW_EXCLUSIVE } prow_bound_kind;

typedef struct {
    prow_bound_kind kind;
    double value;
} prow_bound;

typedef struct {
    const char *name; /* the C field; element k is "name[k]" (1-based) if count > 1 */
    size_t offset;    /* byte offset of the field in its record (0 if none) */
    int count;        /* elements */
    prow_type type;
    prow_bound lo, hi;
    const char *items;    /* PROW_ENUM: labels of lo, lo + 1, ... separated by '|'; else "" */
    const char *unit;     /* "" for none */
    const char *quantity; /* Modelica-style quantity name, "" for none */
    const char *description;
} prow;

/* ---- the column tokens ---- */
#define PROW_CTYPE_REAL        double
#define PROW_CTYPE_INT         int
#define PROW_CTYPE_BOOL        int
#define PROW_CTYPE_ENUM(items) int
#define PROW_TYPE_REAL         PROW_REAL
#define PROW_TYPE_INT          PROW_INT
#define PROW_TYPE_BOOL         PROW_BOOL
#define PROW_TYPE_ENUM(items)  PROW_ENUM
#define PROW_ITEMS_REAL        ""
#define PROW_ITEMS_INT         ""
#define PROW_ITEMS_BOOL        ""
#define PROW_ITEMS_ENUM(items) items
#define PROW_LO_UNBOUNDED   \
    {                       \
        PROW_UNBOUNDED, 0.0 \
    }
#define PROW_LO_GT(x)       \
    {                       \
        PROW_EXCLUSIVE, (x) \
    }
#define PROW_LO_GE(x)       \
    {                       \
        PROW_INCLUSIVE, (x) \
    }
#define PROW_HI_UNBOUNDED   \
    {                       \
        PROW_UNBOUNDED, 0.0 \
    }
#define PROW_HI_LT(x)       \
    {                       \
        PROW_EXCLUSIVE, (x) \
    }
#define PROW_HI_LE(x)       \
    {                       \
        PROW_INCLUSIVE, (x) \
    }

/* Elements of field (scalar: 1, array: its length) of a record type. */
#define PROW_COUNT(rec_type, field, type) \
    ((int)(sizeof(((rec_type *)0)->field) / sizeof(PROW_CTYPE_##type)))

/* Element i of field of the record *rec (a scalar is an array of one). */
#define PROW_ELEM(rec, field, type, i) (((PROW_CTYPE_##type *)&(rec)->field)[i])

/* The prow of a field of a record type. */
#define PROW_ROW(rec_type, field, type, lo, hi, unit, quantity, desc)                           \
    {                                                                                           \
#field, offsetof(rec_type, field), PROW_COUNT(rec_type, field, type), PROW_TYPE_##type, \
            PROW_LO_##lo, PROW_HI_##hi, PROW_ITEMS_##type, unit, quantity, desc                 \
    }

/* Expanders of a record's table TABLE(X, ctx), ctx as noted:
     struct { TABLE(PROW_X_FIELD, ~) } rec_type;      the fields
     enum { TABLE(PROW_X_INDEX, PREFIX_) N };         PREFIX_field: row index
     const prow rows[] = { TABLE(PROW_X_ROW, rec_type) };
     TABLE(PROW_X_DEFAULT, rec)                       *rec = the defaults */
#define PROW_X_FIELD(ctx, field, dims, type, ...) PROW_CTYPE_##type field dims;
#define PROW_X_INDEX(prefix, field, ...)          prefix##field,
#define PROW_X_ROW(rec_type, field, dims, type, def, lo, hi, unit, quantity, desc) \
    PROW_ROW(rec_type, field, type, lo, hi, unit, quantity, desc),
#define PROW_X_DEFAULT(rec, field, dims, type, def, ...)                              \
    {                                                                                 \
        int i;                                                                        \
        for (i = 0; i < (int)(sizeof((rec)->field) / sizeof(PROW_CTYPE_##type)); i++) \
            PROW_ELEM(rec, field, type, i) = (def);                                   \
    }

/* ---- reading and writing a record through its rows ---- */
double prow_get(const void *rec, const prow *row, int elem);
void prow_set(void *rec, const prow *row, int elem, double value);

/* "name" or "name[elem + 1]". */
void prow_elem_name(const prow *row, int elem, char *buf, size_t size);

/* Number of labels of a PROW_ENUM row (0 for other types). */
int prow_enum_count(const prow *row);

/* Shortest decimal that reads back as x ("%.*g"). */
void prow_format_real(double x, char *buf, size_t size);

/* The same digits as Python's repr writes them: no exponent from 1e-4 to
   1e16, always a point or an exponent ("700.0", "1e-05", "0.15"): a float
   literal in Python and a Real literal in Modelica. */
void prow_format_decimal(double x, char *buf, size_t size);

/* What the row allows, for documentation: "> 0", "in 1..16", "in (0, 1)",
   "0 or 1", "0 (exact) or 1 (msf)"; "" if any (finite) value. */
void prow_range_text(const prow *row, char *buf, size_t size);

/* ---- checks ---- */

/* 0 if value is allowed by the row's type and bounds; else -1 and the reason
   ("must be > 0", "must be in 1..16", "must be 0 (exact) or 1 (msf)") in reason. */
int prow_check(const prow *row, double value, char *reason, size_t size);

/* A list of "name = value: reason" lines in a caller's buffer (truncated to
   its size; buf may be NULL), and their count. */
typedef struct {
    char *buf;
    size_t size, used;
    int count;
} prow_problems;

void prow_problems_init(prow_problems *list, char *buf, size_t size);
/* Adds one problem: fmt is a whole line, ending in "\n". */
void prow_problem(prow_problems *list, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Checks value against row under the given name; adds a line if it fails. 0 or -1. */
int prow_check_value(prow_problems *list, const prow *row, const char *name, double value);
/* Checks every element of every row of the record rec. */
void prow_check_record(prow_problems *list, const void *rec, const prow rows[], int n_rows);
/* Drops the trailing newline (a log message has none); returns the count. */
int prow_problems_finish(prow_problems *list);

/* For the build-time writers: 0 if the row is well-formed (BOOL without
   bounds, ENUM with GE, LE and one label per value, a non-empty range), else
   -1 with a message. */
int prow_row_error(const prow *row, char *msg, size_t size);

#ifdef __cplusplus
}
#endif

#endif /* PARAM_ROWS_H */
