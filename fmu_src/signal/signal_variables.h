/*
 * signal_variables.h -- the one table of the Signal FMU's variables, in the
 * form of the JointPID's (fmu_src/pid/pid_variables.h): one output y, then
 * the parameters of the signal (signal_params_table.h), not repeated here.
 *
 *   X(ctx, ID, name, count, type, role, start, lo, hi, unit, quantity, description)
 */
#ifndef SIGNAL_VARIABLES_H
#define SIGNAL_VARIABLES_H

#include "fmu_vars.h"
#include "signal_law.h"

#define SIG_GUID       "{8d2e6a41-93c5-4f7b-b1d0-5e4c2a7f9b63}"
#define SIG_MODEL_NAME "Signal"

#define SIG_FMU_VARIABLES(X, ctx)                                                    \
    FMU_X_REAL_IO(X, ctx, OUTPUT, Y, "y", 1, "", "", "the signal at the FMU's time") \
    SIG_PARAMS_TABLE(FMU_X_PARAM, (X, ctx, sig_params))

typedef enum { SIG_FMU_VARIABLES(FMU_X_VR, SIG_VR_) SIG_VR_END } sig_fmu_vr;

enum { SIG_FMU_VARIABLES(FMU_X_INDEX, SIG_FMU_ROW_) SIG_FMU_NROWS };

extern const fmu_var sig_fmu_vars[SIG_FMU_NROWS];
extern const fmu_var_table sig_fmu_table;

/* Writes the start values into v[SIG_VR_END] (indexed by value reference). */
void sig_fmu_start_values(double v[SIG_VR_END]);

/* The parameters from the values. */
void sig_fmu_params(const double v[SIG_VR_END], sig_params *p);

#endif /* SIGNAL_VARIABLES_H */
