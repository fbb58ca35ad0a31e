/* pid_law.c -- the sampled joint PID (see pid_law.h). */
#include "pid_law.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void pid_params_default(pid_params *p) {
    p->Kp = 2e4;
    p->Ki = 4e4;
    p->Kd = 1e2;
    p->u_min = 0.0;
    p->u_max = 50.0;
    p->T_f = 0.0;
    p->derivative_on_measurement = 0;
}

static void append(char *msg, size_t size, int *count, const char *text) {
    size_t len;
    if (msg == NULL || size == 0) {
        (*count)++;
        return;
    }
    len = strlen(msg);
    if (*count > 0 && len + 2 < size) {
        strcat(msg, "; ");
        len += 2;
    }
    if (len < size) {
        strncat(msg, text, size - len - 1);
    }
    (*count)++;
}

int pid_params_validate(const pid_params *p, char *msg, size_t size) {
    const char *names[6] = {"Kp", "Ki", "Kd", "u_min", "u_max", "T_f"};
    double vals[6];
    char line[160];
    int count = 0, i;
    vals[0] = p->Kp; vals[1] = p->Ki; vals[2] = p->Kd;
    vals[3] = p->u_min; vals[4] = p->u_max; vals[5] = p->T_f;
    if (msg != NULL && size > 0) msg[0] = '\0';
    for (i = 0; i < 6; i++) {
        if (!isfinite(vals[i])) {
            snprintf(line, sizeof line, "%s = %g is not finite", names[i], vals[i]);
            append(msg, size, &count, line);
        }
    }
    if (p->T_f < 0.0) {
        snprintf(line, sizeof line, "T_f = %g must be >= 0", p->T_f);
        append(msg, size, &count, line);
    }
    if (!(p->u_min <= p->u_max)) {
        snprintf(line, sizeof line, "u_min = %g must be <= u_max = %g", p->u_min, p->u_max);
        append(msg, size, &count, line);
    }
    return count;
}

void pid_state_reset(pid_state *s) { memset(s, 0, sizeof *s); }

/* e, v and u_raw of channel i (the same expressions, in the same order, as pid.py) */
static double channel(const pid_params *p, const pid_state *s, const double r[PID_N],
                      const double y[PID_N], int i, double *e_out, double *v_out) {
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
                const double y[PID_N], double u[PID_N], double u_raw[PID_N]) {
    int i;
    for (i = 0; i < PID_N; i++) {
        double e, v;
        const double raw = channel(p, s, r, y, i, &e, &v);
        u[i] = fmin(fmax(raw, p->u_min), p->u_max);
        if (u_raw != NULL) u_raw[i] = raw;
    }
}

void pid_step(const pid_params *p, pid_state *s, const double r[PID_N], const double y[PID_N],
              double h) {
    int i;
    for (i = 0; i < PID_N; i++) {
        double e, v;
        const double raw = channel(p, s, r, y, i, &e, &v);
        const int windup = (raw > p->u_max && p->Ki * e > 0.0) ||
                           (raw < p->u_min && p->Ki * e < 0.0);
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
