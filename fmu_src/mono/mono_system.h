/*
 * mono_system.h -- the inner loop of the monolithic master
 * (contarm/cosim/monolithic.py) in C: the right-hand side and the root
 * functions of the ODE that joins the continuous states of several FMI 2.0
 * Model Exchange FMUs, called by CVODE directly (no interpreter per call).
 *
 * The master builds a system once: per unit the FMU's functions (pointers
 * into its loaded library), its instance, its numbers of states and event
 * indicators and its driven inputs (value references); the wires (a
 * destination unit's inputs from a position on, filled by one fmi2GetReal of
 * a source unit); the input signals, given by the Signal FMU's parameters and
 * evaluated by its law (fmu_src/signal/signal_law.h: one implementation of
 * the signal forms in C); the order in which the units' inputs are resolved
 * (the feedthrough order). Loading a state x at time t sets every unit's time
 * and states, then resolves the inputs in that order (signals, wires, one
 * fmi2SetReal per unit). The right-hand side then reads every unit's
 * derivatives, the root function its event indicators.
 *
 * CVODE's callbacks take N_Vectors; their data are read through the
 * N_VGetArrayPointer the master passes (that of its SUNDIALS), so that this
 * library does not link SUNDIALS. No global state: everything is in the
 * system.
 */
#ifndef MONO_SYSTEM_H
#define MONO_SYSTEM_H

#include <stddef.h>

#include "fmi2Functions.h"
#include "signal_law.h"

typedef struct mono_system mono_system;

/* The FMU functions of one unit, as the master found them in its library. */
typedef struct {
    fmi2SetTimeTYPE *set_time;
    fmi2SetContinuousStatesTYPE *set_states;
    fmi2GetDerivativesTYPE *get_derivatives;
    fmi2GetEventIndicatorsTYPE *get_indicators;
    fmi2GetRealTYPE *get_real;
    fmi2SetRealTYPE *set_real;
} mono_fmu_functions;

/* A system of n_units units (NULL if out of memory), and its release. */
mono_system *mono_new(size_t n_units, double *(*array_of)(void *n_vector));
void mono_free(mono_system *s);

/* Unit k: its functions, instance, numbers of states and event indicators,
   and its n_in driven inputs. 0, or -1 (bad k, out of memory). */
int mono_set_unit(mono_system *s, size_t k, const mono_fmu_functions *f, fmi2Component c, size_t nx,
                  size_t nz, size_t n_in, const fmi2ValueReference *in_vr);

/* Inputs of unit dst from position pos on: n outputs of unit src. */
int mono_add_wire(mono_system *s, size_t dst, size_t pos, size_t src, size_t n,
                  const fmi2ValueReference *src_vr);

/* Input pos of unit k: the signal that the Signal FMU computes with the n
   parameters names[j] = values[j] ("kind", "t0", "times[2]", ...; the others
   keep their defaults). 0, or -1 (bad k, unknown name, invalid parameters,
   out of memory). */
int mono_add_signal(mono_system *s, size_t k, size_t pos, size_t n, const char *const *names,
                    const double *values);

/* The order in which the units' inputs are resolved (n = n_units indices). */
int mono_set_order(mono_system *s, const size_t *order);

/* Time and states x into every unit, inputs resolved: the worst fmi2Status. */
int mono_load(mono_system *s, double t, const double *x);

/* CVODE's CVRhsFn and CVRootFn (user_data: the system): 0; 1 on fmi2Discard
   (CVODE retries a smaller step); -1 on a worse status. */
int mono_rhs(double t, void *y, void *ydot, void *user_data);
int mono_roots(double t, void *y, double *g, void *user_data);

/* The worst status of the last call that failed (0 if none), for messages. */
int mono_last_status(const mono_system *s);

#endif /* MONO_SYSTEM_H */
