/* pid_me.c -- JointPID's continuous-time law for model exchange (the
   fmu_me_* answers of fmu_src/common/fmu_common_me.c) and the law's
   variables (states and their derivatives) in both interfaces.

   Continuous states x = (integral[1..3], x_filt[1..3]), kept in the value
   array at their variables; the law is pid_ct_eval (pid_law.c). */
#include <math.h>
#include <string.h>

#include "pid_fmu.h"

enum { MSG_SIZE = 1024 };

/* The derivative signal v of each channel at the current inputs. */
static double deriv_signal(const pid_params *p, const double v[PID_VR_END], int i)
{
    return p->derivative_on_measurement ? -v[PID_VR_Y + i] : v[PID_VR_R + i] - v[PID_VR_Y + i];
}

void pid_fmu_me_start(pid_instance *inst, const pid_params *p)
{
    int i;
    for (i = 0; i < PID_N; i++) {
        inst->v[PID_VR_INTEGRAL + i] = 0.0;
        /* the filter starts settled, as the sampled law's first step */
        inst->v[PID_VR_X_FILT + i] = deriv_signal(p, inst->v, i);
    }
}

fmi2Status pid_fmu_law(pid_instance *inst, const char *fn, const pid_params *p, int set_u)
{
    char msg[MSG_SIZE];
    pid_ct_in in;
    pid_ct_out out;
    double *v = inst->v;
    int i;
    if (inst->base.type == fmi2ModelExchange && inst->base.state == FMU_ST_INIT_MODE)
        pid_fmu_me_start(inst, p); /* the initial states follow the inputs set so far */
    for (i = 0; i < PID_N; i++) {
        in.r[i] = v[PID_VR_R + i];
        in.y[i] = v[PID_VR_Y + i];
        in.ydot[i] = v[PID_VR_YDOT + i];
        in.integral[i] = v[PID_VR_INTEGRAL + i];
        in.x_filt[i] = v[PID_VR_X_FILT + i];
    }
    if (pid_ct_eval(p, &in, &out, msg, sizeof msg) != 0) {
        /* model exchange after initialisation: at states (or inputs) of the
           importer, which may retry a smaller step: fmi2Discard */
        const fmi2Status st =
            inst->base.type == fmi2ModelExchange && inst->base.state != FMU_ST_INIT_MODE
                ? fmi2Discard
                : fmi2Error;
        fmu_log_status(&inst->base, st, fn, "the continuous law at t = %.17g: %s", inst->base.time,
                       msg);
        return st;
    }
    for (i = 0; i < PID_N; i++) {
        if (set_u) v[PID_VR_U + i] = out.u[i];
        v[PID_VR_INTEGRAL_RATE + i] = out.integral_rate[i];
        v[PID_VR_X_FILT_RATE + i] = out.x_filt_rate[i];
    }
    memcpy(inst->z, out.z, sizeof inst->z);
    return fmi2OK;
}

/* The parameters to answer with: those set so far in initialisation mode
   (checked), later the initialised ones. */
static fmi2Status params_now(pid_instance *inst, const char *fn, pid_params *p)
{
    char msg[MSG_SIZE];
    *p = inst->p;
    if (inst->base.state != FMU_ST_INIT_MODE) return fmi2OK;
    pid_fmu_params(inst->v, p);
    if (pid_params_validate(p, msg, sizeof msg) == 0) return fmi2OK;
    fmu_log_lines(&inst->base, fn, "invalid parameter: ", msg);
    return fmi2Error;
}

static fmi2Status eval(fmu_base *b, const char *fn)
{
    pid_instance *inst = (pid_instance *)b;
    pid_params p;
    fmi2Status st = params_now(inst, fn, &p);
    if (st != fmi2OK) return st;
    return pid_fmu_law(inst, fn, &p, 1);
}

/* The law evaluated, then the values of two rows of PID_N (the states, or
   their rates) into out. */
static fmi2Status eval_rows(fmu_base *b, const char *fn, pid_fmu_vr first, pid_fmu_vr second,
                            double out[])
{
    const pid_instance *inst = (const pid_instance *)b;
    const fmi2Status st = eval(b, fn);
    if (st != fmi2OK) return st;
    memcpy(out, inst->v + first, PID_N * sizeof(double));
    memcpy(out + PID_N, inst->v + second, PID_N * sizeof(double));
    return fmi2OK;
}

fmi2Status fmu_me_get_states(fmu_base *b, const char *fn, double x[])
{
    return eval_rows(b, fn, PID_VR_INTEGRAL, PID_VR_X_FILT, x);
}

fmi2Status fmu_me_set_states(fmu_base *b, const char *fn, const double x[])
{
    pid_instance *inst = (pid_instance *)b;
    (void)fn;
    memcpy(inst->v + PID_VR_INTEGRAL, x, PID_N * sizeof(double));
    memcpy(inst->v + PID_VR_X_FILT, x + PID_N, PID_N * sizeof(double));
    return fmi2OK;
}

/* 1 mm s for the integral (the error's scale, a few mm, over ~1 s), 1 cm for
   the filter state (a length). */
fmi2Status fmu_me_nominals(fmu_base *b, const char *fn, double x[])
{
    int i;
    (void)b;
    (void)fn;
    for (i = 0; i < PID_N; i++) {
        x[i] = 1e-3;
        x[PID_N + i] = 1e-2;
    }
    return fmi2OK;
}

fmi2Status fmu_me_derivatives(fmu_base *b, const char *fn, double dx[])
{
    return eval_rows(b, fn, PID_VR_INTEGRAL_RATE, PID_VR_X_FILT_RATE, dx);
}

fmi2Status fmu_me_indicators(fmu_base *b, const char *fn, double z[])
{
    const pid_instance *inst = (const pid_instance *)b;
    const fmi2Status st = eval(b, fn);
    if (st != fmi2OK) return st;
    memcpy(z, inst->z, sizeof inst->z);
    return fmi2OK;
}
