/* pid_law.c -- the sampled joint PID (see pid_law.h). */
#include "pid_law.h"

#include <math.h>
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
    return prow_problems_finish(&list);
}

void pid_state_reset(pid_state *s)
{
    memset(s, 0, sizeof *s);
}

/* e, v and u_raw of channel i (the same expressions, in the same order, as pid.py) */
static double channel(const pid_params *p, const pid_state *s, const double r[PID_N],
                      const double y[PID_N], int i, double *e_out, double *v_out)
{
    const double e = r[i] - y[i];
    const double v = p->derivative_on_measurement ? -y[i] : e;
    double d;
    if (!s->started) {
        d = 0.0;
    } else if (p->T_f > 0.0) {
        d = p->Kd / p->T_f * (v - s->x_filt[i]);
    } else {
        d = p->Kd * (v - s->v_prev[i]) / s->h_prev;
    }
    *e_out = e;
    *v_out = v;
    return p->Kp * e + p->Ki * s->integral[i] + d;
}

void pid_output(const pid_params *p, const pid_state *s, const double r[PID_N],
                const double y[PID_N], double u[PID_N], double u_raw[PID_N])
{
    int i;
    for (i = 0; i < PID_N; i++) {
        double e, v;
        const double raw = channel(p, s, r, y, i, &e, &v);
        u[i] = fmin(fmax(raw, p->u_min), p->u_max);
        if (u_raw != NULL) u_raw[i] = raw;
    }
}

void pid_step(const pid_params *p, pid_state *s, const double r[PID_N], const double y[PID_N],
              double h)
{
    int i;
    for (i = 0; i < PID_N; i++) {
        double e, v;
        const double raw = channel(p, s, r, y, i, &e, &v);
        const int windup =
            (raw > p->u_max && p->Ki * e > 0.0) || (raw < p->u_min && p->Ki * e < 0.0);
        if (!windup) s->integral[i] += h * e;
        if (p->T_f > 0.0) {
            const double x0 = s->started ? s->x_filt[i] : v;
            s->x_filt[i] = v + (x0 - v) * exp(-h / p->T_f);
        }
        s->v_prev[i] = v;
    }
    s->h_prev = h;
    s->started = 1;
}
