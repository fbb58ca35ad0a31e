/* signal_law.c -- the signal forms (signal_law.h), as contarm/cosim/signals.py
   computes them: the same operations in the same order. */
#include "signal_law.h"

#include <math.h>
#include <string.h>

/* Python's math.pi */
#define SIG_PI 3.141592653589793

const prow sig_params_rows[SIG_PARAMS_NROWS] = {SIG_PARAMS_TABLE(PROW_X_ROW, sig_params)};

void sig_params_default(sig_params *p)
{
    memset(p, 0, sizeof *p);
    SIG_PARAMS_TABLE(PROW_X_DEFAULT, p)
}

int sig_params_validate(const sig_params *p, char *msg, size_t size)
{
    prow_problems list;
    int j;
    prow_problems_init(&list, msg, size);
    prow_check_record(&list, p, sig_params_rows, SIG_PARAMS_NROWS);
    if (p->kind == SIG_TABLE && p->n_points >= 1 && p->n_points <= SIG_MAX_POINTS)
        for (j = 1; j < p->n_points; j++)
            if (!(p->times[j] > p->times[j - 1]))
                prow_problem(&list, "times[%d] = %g: must be > times[%d] = %g\n", j + 1,
                             p->times[j], j, p->times[j - 1]);
    return prow_problems_finish(&list);
}

static double ramp(const sig_params *p, double t)
{
    if (t < p->t0) return p->offset;
    if (p->t1_given && t >= p->t1)
        return p->after_given ? p->after : p->offset + p->slope * (p->t1 - p->t0);
    return p->offset + p->slope * (t - p->t0);
}

/* bisect_right(times, t) - 1, at least 0 */
static double table(const sig_params *p, double t)
{
    int j = p->n_points - 1;
    while (j > 0 && !(p->times[j] <= t)) j--;
    return p->values[j];
}

static double sines(const sig_params *p, double t)
{
    double sum = 0.0;
    int j;
    for (j = 0; j < p->n_sines; j++)
        sum += p->amplitudes[j] * sin(2 * SIG_PI * p->frequencies[j] * t + p->phases[j]);
    return p->offset + sum;
}

double sig_value(const sig_params *p, double t)
{
    switch (p->kind) {
    case SIG_STEP:
        return t >= p->t0 ? p->after : p->before;
    case SIG_RAMP:
        return ramp(p, t);
    case SIG_TABLE:
        return table(p, t);
    case SIG_SINES:
        return sines(p, t);
    default:
        return p->level;
    }
}
