/*
 * pid_law.h -- the sampled three-channel joint PID of docs/model.md sections 7 and 9.
 * No FMI dependency. The same law, operation for operation, as contarm/pid.py
 * (read its docstring for the definition). Per channel i, with the inputs held
 * over each communication step [t_k, t_k + h_k):
 *
 *   e = r - y;  v = derivative_on_measurement ? -y : e
 *   D = 0 before the first step; else
 *       T_f == 0: Kd*(v - v_prev)/h_prev            (backward difference)
 *       T_f  > 0: Kd/T_f*(v - x)                    (filter Kd*s/(T_f*s + 1))
 *   u_raw = Kp*e + Ki*I + D;  u = min(max(u_raw, u_min), u_max)
 *   step h: I += h*e (the paper's plain integral), except with anti_windup
 *           while saturated outward (u_raw > u_max and Ki*e > 0, or
 *           u_raw < u_min and Ki*e < 0);  x = v + (x - v)*exp(-h/T_f)
 *           (x = v first, before the first step);  v_prev = v;  h_prev = h.
 *
 * Every one of these values is finite, or the call fails (see pid_output):
 * a NaN never becomes a clamp value, an overflowing integral never latches.
 */
#ifndef PID_LAW_H
#define PID_LAW_H

#include <stddef.h>

#include "param_rows.h"
#include "pid_params_table.h"

#define PID_N 3

/* One field per row of PID_PARAMS_TABLE (pid_params_table.h). */
typedef struct {
    PID_PARAMS_TABLE(PROW_X_FIELD, ~)
} pid_params;

enum { PID_PARAMS_TABLE(PROW_X_INDEX, PID_PARAM_) PID_PARAMS_NROWS };

/* The rows of pid_params, in table order. */
extern const prow pid_params_rows[PID_PARAMS_NROWS];

typedef struct {
    double integral[PID_N]; /* integral of e [m s] */
    double v_prev[PID_N];   /* derivative signal at the start of the last step */
    double x_filt[PID_N];   /* derivative filter state */
    double h_prev;          /* last step [s] */
    int started;            /* 0 until the first step */
} pid_state;

/* The table's defaults: Kp 2e4, Ki 4e4, Kd 1e2, u in [0, 50], T_f 0, D on the error,
   plain integral (anti_windup 0). */
void pid_params_default(pid_params *p);

/* Checks the table's ranges, then u_min <= u_max and a finite filter gain
   Kd/T_f. Writes one "name = value: reason" line per problem into msg (up to
   `size` bytes, msg may be NULL); returns the number of problems (0: valid). */
int pid_params_validate(const pid_params *p, char *msg, size_t size);

/* Zero state (no step taken). */
void pid_state_reset(pid_state *s);

/* 0 if s is a state the law can be in (under p, if not NULL): started 0 or
   1, every value finite (with p: Ki*I too), the zero state before the first
   step, h_prev > 0 after it. Else -1 with the reason in msg. */
int pid_state_check(const pid_params *p, const pid_state *s, char *msg, size_t size);

/* The law computes in finite doubles: an error, a term or a state beyond
   them (inputs or gains so large that a force exceeds ~1.8e308 N) is no
   saturation but a failure, reported as "channel <i>: ...: not finite" in
   msg with -1, the outputs or the state left as they were. */

/* u[i] for the inputs r, y and the state (valid parameters). 0, or -1. */
int pid_output(const pid_params *p, const pid_state *s, const double r[PID_N],
               const double y[PID_N], double u[PID_N], char *msg, size_t size);

/* Advances the state over a step h > 0 with r, y held. 0, or -1 (s unchanged). */
int pid_step(const pid_params *p, pid_state *s, const double r[PID_N], const double y[PID_N],
             double h, char *msg, size_t size);

/*
 * The continuous-time law (the limit h -> 0 of the sampled one, the
 * JointPID FMU's model exchange), per channel i with states I (integral) and
 * x (filter):
 *
 *   e = r - y;  v = derivative_on_measurement ? -y : e
 *   T_f  > 0: D = Kd/T_f*(v - x),  dx/dt = (v - x)/T_f
 *   T_f == 0: D = -Kd*ydot (ydot: the measured rate; x unused, dx/dt = 0)
 *   u_raw = Kp*e + Ki*I + D;  u = min(max(u_raw, u_min), u_max)
 *   dI/dt = e (with anti_windup: 0 while saturated outward, the sampled rule)
 *
 * Its right-hand side switches where u_raw crosses u_max or u_min and where
 * e changes sign (the rule's condition): the event indicators z = (u_raw -
 * u_max, u_raw - u_min, e) per channel.
 */
enum { PID_CT_NZ = 3 * PID_N };

typedef struct {
    double r[PID_N], y[PID_N], ydot[PID_N];
    double integral[PID_N], x_filt[PID_N];
} pid_ct_in;

typedef struct {
    double u[PID_N];
    double integral_rate[PID_N], x_filt_rate[PID_N];
    double z[PID_CT_NZ];
} pid_ct_out;

/* The continuous law at in (valid parameters). 0, or -1 (a non-finite term,
   reported in msg; out unchanged). */
int pid_ct_eval(const pid_params *p, const pid_ct_in *in, pid_ct_out *out, char *msg, size_t size);

#endif /* PID_LAW_H */
