/* param_rows.c -- reading, writing and checking records through their rows
   (param_rows.h). */
#include "param_rows.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

double prow_get(const void *rec, const prow *row, int elem)
{
    const unsigned char *base = (const unsigned char *)rec + row->offset;
    if (row->type == PROW_REAL) return ((const double *)(const void *)base)[elem];
    return (double)((const int *)(const void *)base)[elem];
}

void prow_set(void *rec, const prow *row, int elem, double value)
{
    unsigned char *base = (unsigned char *)rec + row->offset;
    if (row->type == PROW_REAL)
        ((double *)(void *)base)[elem] = value;
    else
        ((int *)(void *)base)[elem] = (int)value;
}

void prow_elem_name(const prow *row, int elem, char *buf, size_t size)
{
    if (row->count > 1)
        snprintf(buf, size, "%s[%d]", row->name, elem + 1);
    else
        snprintf(buf, size, "%s", row->name);
}

int prow_enum_count(const prow *row)
{
    const char *s;
    int n = 1;
    if (row->type != PROW_ENUM) return 0;
    for (s = row->items; *s != '\0'; s++)
        if (*s == '|') n++;
    return n;
}

void prow_format_real(double x, char *buf, size_t size)
{
    int prec;
    for (prec = 1; prec <= 17; prec++) {
        snprintf(buf, size, "%.*g", prec, x);
        if (strtod(buf, NULL) == x) return;
    }
}

void prow_format_decimal(double x, char *buf, size_t size)
{
    const char *e;
    prow_format_real(x, buf, size);
    e = strchr(buf, 'e');
    if (e != NULL) {
        const int exponent = atoi(e + 1);
        int digits = 0;
        const char *c;
        for (c = buf; c < e; c++)
            if (*c >= '0' && *c <= '9') digits++;
        if (exponent >= -4 && exponent < 16) {
            const int decimals = digits - 1 - exponent;
            snprintf(buf, size, "%.*f", decimals > 0 ? decimals : 0, x);
        }
    }
    if (strpbrk(buf, ".e") == NULL && strlen(buf) + 2 < size) strcat(buf, ".0");
}

/* "0 (exact), 1 (msf) or 2 (x)" from the labels of an enumeration row. */
static void enum_text(const prow *row, char *buf, size_t size)
{
    const int n = prow_enum_count(row);
    const char *s = row->items;
    size_t used = 0;
    int k;
    if (size > 0) buf[0] = '\0';
    for (k = 0; k < n && used < size; k++) {
        const size_t len = strcspn(s, "|");
        const char *sep = k == 0 ? "" : k == n - 1 ? " or " : ", ";
        int w = snprintf(buf + used, size - used, "%s%.17g (%.*s)", sep, row->lo.value + k,
                         (int)len, s);
        if (w < 0) return;
        used += (size_t)w;
        s += len + (s[len] == '|');
    }
}

static int below(const prow_bound *lo, double v)
{
    return (lo->kind == PROW_INCLUSIVE && !(v >= lo->value)) ||
           (lo->kind == PROW_EXCLUSIVE && !(v > lo->value));
}

static int above(const prow_bound *hi, double v)
{
    return (hi->kind == PROW_INCLUSIVE && !(v <= hi->value)) ||
           (hi->kind == PROW_EXCLUSIVE && !(v < hi->value));
}

/* "> 0", "in 1..16", "in (0, 1)"; "" if unbounded. */
static void bounds_text(const prow *row, char *buf, size_t size)
{
    char lo[32], hi[32];
    const prow_bound_kind lk = row->lo.kind, hk = row->hi.kind;
    prow_format_real(row->lo.value, lo, sizeof lo);
    prow_format_real(row->hi.value, hi, sizeof hi);
    if (lk != PROW_UNBOUNDED && hk != PROW_UNBOUNDED) {
        if (row->type != PROW_REAL && lk == PROW_INCLUSIVE && hk == PROW_INCLUSIVE)
            snprintf(buf, size, "in %s..%s", lo, hi);
        else
            snprintf(buf, size, "in %c%s, %s%c", lk == PROW_INCLUSIVE ? '[' : '(', lo, hi,
                     hk == PROW_INCLUSIVE ? ']' : ')');
    } else if (lk != PROW_UNBOUNDED) {
        snprintf(buf, size, "%s %s", lk == PROW_INCLUSIVE ? ">=" : ">", lo);
    } else if (hk != PROW_UNBOUNDED) {
        snprintf(buf, size, "%s %s", hk == PROW_INCLUSIVE ? "<=" : "<", hi);
    } else if (size > 0) {
        buf[0] = '\0';
    }
}

void prow_range_text(const prow *row, char *buf, size_t size)
{
    if (row->type == PROW_BOOL)
        snprintf(buf, size, "0 or 1");
    else if (row->type == PROW_ENUM)
        enum_text(row, buf, size);
    else
        bounds_text(row, buf, size);
}

int prow_check(const prow *row, double value, char *reason, size_t size)
{
    char range[192];
    if (row->type == PROW_REAL) {
        if (!isfinite(value)) {
            snprintf(reason, size, "must be a finite number");
            return -1;
        }
    } else if (row->type == PROW_BOOL || row->type == PROW_ENUM) {
        const int bad = row->type == PROW_BOOL ? value != 0 && value != 1
                                               : value != floor(value) || below(&row->lo, value) ||
                                                     above(&row->hi, value);
        if (!bad) return 0;
        prow_range_text(row, range, sizeof range);
        snprintf(reason, size, "must be %s", range);
        return -1;
    } else if (!isfinite(value) || value != floor(value)) {
        snprintf(reason, size, "must be an integer");
        return -1;
    }
    if (below(&row->lo, value) || above(&row->hi, value)) {
        bounds_text(row, range, sizeof range);
        snprintf(reason, size, "must be %s", range);
        return -1;
    }
    return 0;
}

void prow_problems_init(prow_problems *list, char *buf, size_t size)
{
    list->buf = buf;
    list->size = size;
    list->used = 0;
    list->count = 0;
    if (buf != NULL && size > 0) buf[0] = '\0';
}

void prow_problem(prow_problems *list, const char *fmt, ...)
{
    va_list args;
    int n;
    list->count++;
    if (list->buf == NULL || list->used + 1 >= list->size) return;
    va_start(args, fmt);
    n = vsnprintf(list->buf + list->used, list->size - list->used, fmt, args);
    va_end(args);
    if (n < 0) return;
    list->used += (size_t)n;
    if (list->used >= list->size) list->used = list->size - 1;
}

int prow_check_value(prow_problems *list, const prow *row, const char *name, double value)
{
    char reason[256];
    if (prow_check(row, value, reason, sizeof reason) == 0) return 0;
    if (row->type == PROW_REAL)
        prow_problem(list, "%s = %g: %s\n", name, value, reason);
    else
        prow_problem(list, "%s = %.17g: %s\n", name, value, reason);
    return -1;
}

void prow_check_record(prow_problems *list, const void *rec, const prow rows[], int n_rows)
{
    char name[64];
    int k, i;
    for (k = 0; k < n_rows; k++) {
        for (i = 0; i < rows[k].count; i++) {
            prow_elem_name(&rows[k], i, name, sizeof name);
            prow_check_value(list, &rows[k], name, prow_get(rec, &rows[k], i));
        }
    }
}

int prow_problems_finish(prow_problems *list)
{
    if (list->buf != NULL && list->used > 0 && list->buf[list->used - 1] == '\n')
        list->buf[list->used - 1] = '\0';
    return list->count;
}

int prow_row_error(const prow *row, char *msg, size_t size)
{
    const int labels = prow_enum_count(row);
    if (row->count < 1) {
        snprintf(msg, size, "%s: no elements", row->name);
        return -1;
    }
    if (row->type == PROW_BOOL &&
        (row->lo.kind != PROW_UNBOUNDED || row->hi.kind != PROW_UNBOUNDED)) {
        snprintf(msg, size, "%s: a BOOL row has no bounds (it is 0 or 1)", row->name);
        return -1;
    }
    if (row->type == PROW_ENUM &&
        (row->lo.kind != PROW_INCLUSIVE || row->hi.kind != PROW_INCLUSIVE ||
         row->hi.value - row->lo.value + 1 != labels)) {
        snprintf(msg, size, "%s: an ENUM row needs GE(lo), LE(hi) and one label per value",
                 row->name);
        return -1;
    }
    if (row->lo.kind != PROW_UNBOUNDED && row->hi.kind != PROW_UNBOUNDED &&
        !(row->lo.value < row->hi.value)) {
        snprintf(msg, size, "%s: empty range", row->name);
        return -1;
    }
    return 0;
}
