/*
 * signal_law.h -- the input signals of a scene, in C: the forms of
 * contarm/cosim/signals.py, operation for operation (a test holds both to
 * the same bits), for the Signal FMU that feeds reference signals to other
 * co-simulation tools (an SSP package of a scene). No FMI dependency.
 *
 *   constant  level
 *   step      before for t < t0, after from t0 on
 *   ramp      offset for t < t0; offset + slope*(t - t0) on [t0, t1); from t1
 *             on after (after_given) or the end value offset + slope*(t1 - t0);
 *             no t1 unless t1_given
 *   table     piecewise constant: values[j] on [times[j], times[j+1]),
 *             values[0] before times[0], the last value held
 *   sines     offset + sum_j amplitudes[j]*sin(2*pi*frequencies[j]*t + phases[j])
 *
 * Right-continuous at every switching time.
 */
#ifndef SIGNAL_LAW_H
#define SIGNAL_LAW_H

#include <stddef.h>

#include "param_rows.h"
#include "signal_params_table.h"

enum { SIG_CONSTANT, SIG_STEP, SIG_RAMP, SIG_TABLE, SIG_SINES };

/* One field per row of SIG_PARAMS_TABLE. */
typedef struct {
    SIG_PARAMS_TABLE(PROW_X_FIELD, ~)
} sig_params;

enum { SIG_PARAMS_TABLE(PROW_X_INDEX, SIG_PARAM_) SIG_PARAMS_NROWS };

extern const prow sig_params_rows[SIG_PARAMS_NROWS];

/* The table's defaults: the constant 0. */
void sig_params_default(sig_params *p);

/* The table's ranges, then the used table times strictly increasing. One
   "name = value: reason" line per problem into msg (may be NULL); the count. */
int sig_params_validate(const sig_params *p, char *msg, size_t size);

/* The signal at time t (valid parameters). */
double sig_value(const sig_params *p, double t);

#endif /* SIGNAL_LAW_H */
