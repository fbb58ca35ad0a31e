/* pid_law.c -- the sampled joint PID (see pid_law.h). */
#include "pid_law.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const prow pid_params_rows[PID_PARAMS_NROWS] = {PID_PARAMS_TABLE(PROW_X_ROW, pid_params)};

void pid_params_default(pid_params *p)
{
    memset(p, 0, sizeof *p);
    PID_PARAMS_TABLE(PROW_X_DEFAULT, p)
}

int pid_params_validate(const pid_params *p, char *msg, size_t size)
{
    prow_problems list;
    prow_problems_init(&list, msg, size);
    prow_check_record(&list, p, pid_params_rows, PID_PARAMS_NROWS);
    if (isfinite(p->u_min) && isfinite(p->u_max) && !(p->u_min <= p->u_max))
        prow_problem(&list, "u_min = %g: must be <= u_max = %g\n", p->u_min, p->u_max);
    /* the filter's gain must be a number: T_f = 1e-310 made it inf, and inf*0 a NaN */
    if (isfinite(p->Kd) && p->T_f > 0.0 && !isfinite(p->Kd / p->T_f))
        prow_problem(&list, "T_f = %g: the filter gain Kd/T_f = %g is not finite\n", p->T_f,
                     p->Kd / p->T_f);
    return prow_problems_finish(&list);
}

void pid_state_reset(pid_state *s)
{
    memset(s, 0, sizeof *s);
}

int pid_state_check(const pid_params *p, const pid_state *s, char *msg, size_t size)
{
    int i, zero = s->h_prev == 0.0;
    if (s->started != 0 && s->started != 1) {
        snprintf(msg, size, "started = %d: not 0 or 1", s->started);
        return -1;
    }
    for (i = 0; i < PID_N; i++) {
        if (!isfinite(s->integral[i]) || !isfinite(s->v_prev[i]) || !isfinite(s->x_filt[i])) {
            snprintf(msg, size, "channel %d: integral = %g, v_prev = %g, x_filt = %g: not finite",
                     i + 1, s->integral[i], s->v_prev[i], s->x_filt[i]);
            return -1;
        }
        if (p != NULL && !isfinite(p->Ki * s->integral[i])) {
            snprintf(msg, size, "channel %d: Ki*I = %g: not finite", i + 1, p->Ki * s->integral[i]);
            return -1;
        }
        zero = zero && s->integral[i] == 0.0 && s->v_prev[i] == 0.0 && s->x_filt[i] == 0.0;
    }
    if (s->started && !(s->h_prev > 0.0 && isfinite(s->h_prev))) {
        snprintf(msg, size, "h_prev = %g: must be > 0 and finite after a step", s->h_prev);
        return -1;
    }
    if (!s->started && !zero) {
        snprintf(msg, size,
                 "not the initial law state, although the law has not stepped "
                 "(started = 0)");
        return -1;
    }
    return 0;
}

/* The terms of channel i at the inputs and the state (the same expressions,
   in the same order, as pid.py). */
typedef struct {
    double e, v, P, I, D, raw;
} terms;

static terms channel(const pid_params *p, const pid_state *s, const double r[PID_N],
                     const double y[PID_N], int i)
{
    terms t;
    t.e = r[i] - y[i];
    t.v = p->derivative_on_measurement ? -y[i] : t.e;
    if (!s->started) {
        t.D = 0.0;
    } else if (p->T_f > 0.0) {
        t.D = p->Kd / p->T_f * (t.v - s->x_filt[i]);
    } else {
        t.D = p->Kd * (t.v - s->v_prev[i]) / s->h_prev;
    }
    t.P = p->Kp * t.e;
    t.I = p->Ki * s->integral[i];
    t.raw = t.P + t.I + t.D;
    return t;
}

/* 0 if every term is finite, else -1 with "channel <i>: ...: not finite"
   (raw is finite when the terms are, but an overflow in the sum is caught too). */
static int finite_terms(const terms *t, int i, char *msg, size_t size)
{
    if (isfinite(t->e) && isfinite(t->P) && isfinite(t->I) && isfinite(t->D) && isfinite(t->raw))
        return 0;
    snprintf(msg, size, "channel %d: e = %g, Kp*e = %g, Ki*I = %g, D = %g, u_raw = %g: not finite",
             i + 1, t->e, t->P, t->I, t->D, t->raw);
    return -1;
}

/* The anti-windup rule, only with anti_windup set (the paper's eq. 23
   integrates plainly): the integral stops while the output is saturated and
   the error pushes further out. */
static int winding_up(const pid_params *p, const terms *t)
{
    if (!p->anti_windup) return 0;
    return (t->raw > p->u_max && p->Ki * t->e > 0.0) || (t->raw < p->u_min && p->Ki * t->e < 0.0);
}

int pid_output(const pid_params *p, const pid_state *s, const double r[PID_N],
               const double y[PID_N], double u[PID_N], char *msg, size_t size)
{
    double out[PID_N];
    int i;
    for (i = 0; i < PID_N; i++) {
        const terms t = channel(p, s, r, y, i);
        if (finite_terms(&t, i, msg, size) != 0) return -1;
        out[i] = fmin(fmax(t.raw, p->u_min), p->u_max);
    }
    memcpy(u, out, sizeof out);
    return 0;
}

int pid_step(const pid_params *p, pid_state *s, const double r[PID_N], const double y[PID_N],
             double h, char *msg, size_t size)
{
    pid_state next = *s;
    int i;
    for (i = 0; i < PID_N; i++) {
        const terms t = channel(p, s, r, y, i);
        const int windup = winding_up(p, &t);
        if (finite_terms(&t, i, msg, size) != 0) return -1;
        if (!windup) next.integral[i] += h * t.e;
        if (p->T_f > 0.0) {
            const double x0 = s->started ? s->x_filt[i] : t.v;
            next.x_filt[i] = t.v + (x0 - t.v) * exp(-h / p->T_f);
        }
        next.v_prev[i] = t.v;
    }
    next.h_prev = h;
    next.started = 1;
    if (pid_state_check(p, &next, msg, size) != 0) return -1; /* the state after the step */
    *s = next;
    return 0;
}

/* ---- the continuous-time law (model exchange) ---- */

int pid_ct_eval(const pid_params *p, const pid_ct_in *in, pid_ct_out *out, char *msg, size_t size)
{
    pid_ct_out o;
    int i;
    for (i = 0; i < PID_N; i++) {
        terms t;
        t.e = in->r[i] - in->y[i];
        t.v = p->derivative_on_measurement ? -in->y[i] : t.e;
        if (p->T_f > 0.0) {
            t.D = p->Kd / p->T_f * (t.v - in->x_filt[i]);
            o.x_filt_rate[i] = (t.v - in->x_filt[i]) / p->T_f;
        } else {
            /* d(r - y)/dt = d(-y)/dt = -ydot between the steps of a
               piecewise-constant r; a step's impulse lasts one sample in the
               sampled law and vanishes in its limit */
            t.D = -p->Kd * in->ydot[i];
            o.x_filt_rate[i] = 0.0;
        }
        t.P = p->Kp * t.e;
        t.I = p->Ki * in->integral[i];
        t.raw = t.P + t.I + t.D;
        if (finite_terms(&t, i, msg, size) != 0 || !isfinite(o.x_filt_rate[i])) {
            if (isfinite(o.x_filt_rate[i]) == 0)
                snprintf(msg, size, "channel %d: der(x_filt) = %g: not finite", i + 1,
                         o.x_filt_rate[i]);
            return -1;
        }
        o.u[i] = fmin(fmax(t.raw, p->u_min), p->u_max);
        o.integral_rate[i] = winding_up(p, &t) ? 0.0 : t.e;
        o.z[3 * i] = t.raw - p->u_max;
        o.z[3 * i + 1] = t.raw - p->u_min;
        o.z[3 * i + 2] = t.e;
    }
    *out = o;
    return 0;
}
