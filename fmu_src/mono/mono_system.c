/* mono_system.c -- the monolithic master's right-hand side in C (mono_system.h). */
#include "mono_system.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    mono_fmu_functions f;
    fmi2Component c;
    size_t nx, nz, x_off, z_off;
    size_t n_in;
    fmi2ValueReference *in_vr;
    double *in_val;
} unit;

typedef struct {
    size_t dst, pos, src, n;
    fmi2ValueReference *src_vr;
} wire;

typedef struct {
    size_t unit, pos;
    sig_params p;
} signal;

struct mono_system {
    size_t n_units;
    unit *units;
    size_t *order;
    wire *wires;
    size_t n_wires;
    signal *signals;
    size_t n_signals;
    double *(*array_of)(void *n_vector);
    int last_status;
};

mono_system *mono_new(size_t n_units, double *(*array_of)(void *n_vector))
{
    mono_system *s = (mono_system *)calloc(1, sizeof *s);
    size_t k;
    if (s == NULL) return NULL;
    s->n_units = n_units;
    s->array_of = array_of;
    s->units = (unit *)calloc(n_units, sizeof *s->units);
    s->order = (size_t *)calloc(n_units, sizeof *s->order);
    if (s->units == NULL || s->order == NULL) {
        mono_free(s);
        return NULL;
    }
    for (k = 0; k < n_units; k++) s->order[k] = k;
    return s;
}

void mono_free(mono_system *s)
{
    size_t k;
    if (s == NULL) return;
    for (k = 0; s->units != NULL && k < s->n_units; k++) {
        free(s->units[k].in_vr);
        free(s->units[k].in_val);
    }
    for (k = 0; k < s->n_wires; k++) free(s->wires[k].src_vr);
    free(s->units);
    free(s->order);
    free(s->wires);
    free(s->signals);
    free(s);
}

/* A copy of n value references (NULL for n = 0 or out of memory). */
static fmi2ValueReference *copy_vrs(const fmi2ValueReference *vr, size_t n)
{
    fmi2ValueReference *out;
    if (n == 0) return NULL;
    out = (fmi2ValueReference *)malloc(n * sizeof *out);
    if (out != NULL) memcpy(out, vr, n * sizeof *out);
    return out;
}

int mono_set_unit(mono_system *s, size_t k, const mono_fmu_functions *f, fmi2Component c, size_t nx,
                  size_t nz, size_t n_in, const fmi2ValueReference *in_vr)
{
    unit *u;
    size_t j, x_off = 0, z_off = 0;
    if (k >= s->n_units) return -1;
    for (j = 0; j < k; j++) {
        x_off += s->units[j].nx;
        z_off += s->units[j].nz;
    }
    u = &s->units[k];
    u->f = *f;
    u->c = c;
    u->nx = nx;
    u->nz = nz;
    u->x_off = x_off;
    u->z_off = z_off;
    u->n_in = n_in;
    u->in_vr = copy_vrs(in_vr, n_in);
    u->in_val = n_in > 0 ? (double *)calloc(n_in, sizeof(double)) : NULL;
    return n_in > 0 && (u->in_vr == NULL || u->in_val == NULL) ? -1 : 0;
}

int mono_add_wire(mono_system *s, size_t dst, size_t pos, size_t src, size_t n,
                  const fmi2ValueReference *src_vr)
{
    wire *w = (wire *)realloc(s->wires, (s->n_wires + 1) * sizeof *w);
    if (w == NULL) return -1;
    s->wires = w;
    if (dst >= s->n_units || src >= s->n_units || pos + n > s->units[dst].n_in) return -1;
    w[s->n_wires].dst = dst;
    w[s->n_wires].pos = pos;
    w[s->n_wires].src = src;
    w[s->n_wires].n = n;
    w[s->n_wires].src_vr = copy_vrs(src_vr, n);
    if (w[s->n_wires].src_vr == NULL) return -1;
    s->n_wires++;
    return 0;
}

/* The row of sig_params named by "name" or "name[k]" (elem: k - 1), or NULL. */
static const prow *signal_row(const char *name, int *elem)
{
    const char *bracket = strchr(name, '[');
    size_t len = bracket != NULL ? (size_t)(bracket - name) : strlen(name);
    int r;
    *elem = 0;
    if (bracket != NULL) {
        char *end = NULL;
        const long k = strtol(bracket + 1, &end, 10);
        if (end == NULL || *end != ']' || end[1] != '\0' || k < 1) return NULL;
        *elem = (int)(k - 1);
    }
    for (r = 0; r < SIG_PARAMS_NROWS; r++) {
        const prow *row = &sig_params_rows[r];
        if (strlen(row->name) == len && strncmp(row->name, name, len) == 0)
            return *elem < row->count && (bracket != NULL) == (row->count > 1) ? row : NULL;
    }
    return NULL;
}

int mono_add_signal(mono_system *s, size_t k, size_t pos, size_t n, const char *const *names,
                    const double *values)
{
    sig_params p;
    signal *g;
    size_t j;
    if (k >= s->n_units || pos >= s->units[k].n_in) return -1;
    sig_params_default(&p);
    for (j = 0; j < n; j++) {
        int elem;
        const prow *row = signal_row(names[j], &elem);
        if (row == NULL) return -1;
        prow_set(&p, row, elem, values[j]);
    }
    if (sig_params_validate(&p, NULL, 0) != 0) return -1;
    g = (signal *)realloc(s->signals, (s->n_signals + 1) * sizeof *g);
    if (g == NULL) return -1;
    s->signals = g;
    g[s->n_signals].unit = k;
    g[s->n_signals].pos = pos;
    g[s->n_signals].p = p;
    s->n_signals++;
    return 0;
}

int mono_set_order(mono_system *s, const size_t *order)
{
    size_t k;
    for (k = 0; k < s->n_units; k++)
        if (order[k] >= s->n_units) return -1;
    memcpy(s->order, order, s->n_units * sizeof *order);
    return 0;
}

#define WORST(st, call)             \
    do {                            \
        const int s_ = (int)(call); \
        if (s_ > (st)) (st) = s_;   \
    } while (0)

int mono_load(mono_system *s, double t, const double *x)
{
    int st = fmi2OK;
    size_t i, j;
    for (i = 0; i < s->n_units; i++) {
        unit *u = &s->units[i];
        WORST(st, u->f.set_time(u->c, t));
        if (u->nx > 0) WORST(st, u->f.set_states(u->c, x + u->x_off, u->nx));
    }
    for (i = 0; i < s->n_units; i++) {
        const size_t k = s->order[i];
        unit *u = &s->units[k];
        if (u->n_in == 0) continue;
        for (j = 0; j < s->n_signals; j++)
            if (s->signals[j].unit == k)
                u->in_val[s->signals[j].pos] = sig_value(&s->signals[j].p, t);
        for (j = 0; j < s->n_wires; j++) {
            const wire *w = &s->wires[j];
            if (w->dst != k) continue;
            const unit *src = &s->units[w->src];
            WORST(st, src->f.get_real(src->c, w->src_vr, w->n, u->in_val + w->pos));
        }
        WORST(st, u->f.set_real(u->c, u->in_vr, u->n_in, u->in_val));
    }
    return st;
}

/* CVODE's convention from the worst fmi2Status. */
static int cvode_flag(mono_system *s, int st)
{
    if (st <= fmi2Warning) return 0;
    s->last_status = st;
    return st == fmi2Discard ? 1 : -1;
}

int mono_rhs(double t, void *y, void *ydot, void *user_data)
{
    mono_system *s = (mono_system *)user_data;
    const double *x = s->array_of(y);
    double *dx = s->array_of(ydot);
    int st = mono_load(s, t, x);
    size_t i;
    for (i = 0; i < s->n_units; i++) {
        unit *u = &s->units[i];
        if (u->nx > 0) WORST(st, u->f.get_derivatives(u->c, dx + u->x_off, u->nx));
    }
    return cvode_flag(s, st);
}

int mono_roots(double t, void *y, double *g, void *user_data)
{
    mono_system *s = (mono_system *)user_data;
    int st = mono_load(s, t, s->array_of(y));
    size_t i;
    for (i = 0; i < s->n_units; i++) {
        unit *u = &s->units[i];
        if (u->nz > 0) WORST(st, u->f.get_indicators(u->c, g + u->z_off, u->nz));
    }
    return cvode_flag(s, st) != 0 ? -1 : 0;
}

int mono_last_status(const mono_system *s)
{
    return s->last_status;
}
