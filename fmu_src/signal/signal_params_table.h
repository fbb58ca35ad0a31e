/*
 * signal_params_table.h -- the one declaration of each parameter of the
 * signal source (signal_law.h): the forms of contarm/cosim/signals.py, one
 * row per field of theirs. Made from it: the struct sig_params, its defaults
 * and range checks (signal_law.c); the Signal FMU's parameter variables
 * (signal_variables.h), modelDescription.xml and documentation.
 *
 *   X(ctx, field, dims, type, default, lo, hi, unit, quantity, description)
 *
 * with the columns of fmu_src/arm/arm_params_table.h (param_rows.h). A
 * signal's value has no unit of its own (it takes that of the input it drives).
 * `kind` is an Integer, not an Enumeration: ecos (0.7) sets no Enumeration
 * variable from an SSP parameter set, and the SSP packages must run there.
 */
#ifndef SIGNAL_PARAMS_TABLE_H
#define SIGNAL_PARAMS_TABLE_H

#define SIG_MAX_POINTS 32 /* table: breakpoints */
#define SIG_MAX_SINES  8  /* sines: terms */

#define SIG_PARAMS_TABLE(X, ctx)                                                                  \
    X(ctx, kind, , INT, SIG_CONSTANT, GE(0), LE(4), "", "",                                       \
      "the form: 0 constant, 1 step, 2 ramp, 3 table, 4 sines")                                   \
    X(ctx, level, , REAL, 0.0, UNBOUNDED, UNBOUNDED, "", "", "constant: the value")               \
    X(ctx, t0, , REAL, 0.0, UNBOUNDED, UNBOUNDED, "s", "Time",                                    \
      "step: switching time (the new value from t0 on); ramp: start")                             \
    X(ctx, before, , REAL, 0.0, UNBOUNDED, UNBOUNDED, "", "", "step: the value for t < t0")       \
    X(ctx, after, , REAL, 1.0, UNBOUNDED, UNBOUNDED, "", "",                                      \
      "step: the value from t0 on; ramp: the value from t1 on if after_given")                    \
    X(ctx, slope, , REAL, 1.0, UNBOUNDED, UNBOUNDED, "", "", "ramp: slope (per second)")          \
    X(ctx, t1_given, , BOOL, 0, UNBOUNDED, UNBOUNDED, "", "", "ramp: it ends at t1 (else never)") \
    X(ctx, t1, , REAL, 0.0, UNBOUNDED, UNBOUNDED, "s", "Time", "ramp: end (if t1_given)")         \
    X(ctx, offset, , REAL, 0.0, UNBOUNDED, UNBOUNDED, "", "",                                     \
      "ramp: the value before t0; sines: the constant term")                                      \
    X(ctx, after_given, , BOOL, 0, UNBOUNDED, UNBOUNDED, "", "",                                  \
      "ramp: from t1 on the value `after` (else held at the ramp's end value)")                   \
    X(ctx, n_points, , INT, 1, GE(1), LE(SIG_MAX_POINTS), "", "",                                 \
      "table: breakpoints used (times[1..n_points] strictly increasing)")                         \
    X(ctx, times, [SIG_MAX_POINTS], REAL, 0.0, UNBOUNDED, UNBOUNDED, "s", "Time",                 \
      "table: values[j] on [times[j], times[j+1]), values[1] before times[1], the last held")     \
    X(ctx, values, [SIG_MAX_POINTS], REAL, 0.0, UNBOUNDED, UNBOUNDED, "", "", "table: values")    \
    X(ctx, n_sines, , INT, 0, GE(0), LE(SIG_MAX_SINES), "", "", "sines: terms used")              \
    X(ctx, amplitudes, [SIG_MAX_SINES], REAL, 0.0, UNBOUNDED, UNBOUNDED, "", "",                  \
      "sines: amplitude of each term")                                                            \
    X(ctx, frequencies, [SIG_MAX_SINES], REAL, 0.0, UNBOUNDED, UNBOUNDED, "Hz", "Frequency",      \
      "sines: frequency of each term")                                                            \
    X(ctx, phases, [SIG_MAX_SINES], REAL, 0.0, UNBOUNDED, UNBOUNDED, "rad", "Angle",              \
      "sines: phase of each term")

#endif /* SIGNAL_PARAMS_TABLE_H */
