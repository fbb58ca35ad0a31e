/* params.c -- Table I defaults and the validation of a parameter set. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "arm.h"

void arm_params_default(arm_params *p)
{
    arm_params d = {
        .L0 = 0.15, .r = 0.009, .l_min = 0.0, .l_max = 0.044,
        .m0 = 0.05, .r_h = 0.0025, .k1 = 700.0, .k2 = 1e6, .K_b = 0.1,
        .d = 15.0, .rho_w = 1000.0, .g_vec = {0.0, 0.0, -9.81},
        .in_water = 0, .C_n = 1.2, .C_f = 0.02, .C_top = 1.17,
        .added_mass = 0, .C_a = 1.0,
        .kinematics = ARM_KINEMATICS_EXACT, .msf_order = 8,
        .limit_law = ARM_LIMIT_CONTINUOUS, .n_quad = 12,
    };
    *p = d;
}

typedef struct {
    char *buf;
    size_t size;
    size_t used;
    int count;
} problem_list;

static void add_problem(problem_list *list, const char *fmt, ...)
{
    list->count++;
    if (!list->buf || list->used + 1 >= list->size) return;
    va_list args;
    va_start(args, fmt);
    int n = vsnprintf(list->buf + list->used, list->size - list->used, fmt, args);
    va_end(args);
    if (n < 0) return;
    list->used += (size_t)n;
    if (list->used >= list->size) list->used = list->size - 1;
}

static void check_finite(problem_list *list, const char *name, double v)
{
    if (!isfinite(v)) add_problem(list, "%s = %g: must be a finite number\n", name, v);
}

static void check_positive(problem_list *list, const char *name, double v)
{
    if (isfinite(v) && !(v > 0)) add_problem(list, "%s = %g: must be > 0\n", name, v);
}

static void check_non_negative(problem_list *list, const char *name, double v)
{
    if (isfinite(v) && !(v >= 0)) add_problem(list, "%s = %g: must be >= 0\n", name, v);
}

static void check_flag(problem_list *list, const char *name, int v)
{
    if (v != 0 && v != 1) add_problem(list, "%s = %d: must be 0 or 1\n", name, v);
}

int arm_params_validate(const arm_params *p, char *msg, size_t msg_size)
{
    problem_list list = {msg, msg_size, 0, 0};
    if (msg && msg_size) msg[0] = '\0';

    const struct { const char *name; double value; } reals[] = {
        {"L0", p->L0}, {"r", p->r}, {"l_min", p->l_min}, {"l_max", p->l_max},
        {"m0", p->m0}, {"r_h", p->r_h}, {"k1", p->k1}, {"k2", p->k2},
        {"K_b", p->K_b}, {"d", p->d}, {"rho_w", p->rho_w},
        {"g_vec[1]", p->g_vec[0]}, {"g_vec[2]", p->g_vec[1]}, {"g_vec[3]", p->g_vec[2]},
        {"C_n", p->C_n}, {"C_f", p->C_f}, {"C_top", p->C_top}, {"C_a", p->C_a},
    };
    for (size_t i = 0; i < sizeof reals / sizeof reals[0]; i++) {
        check_finite(&list, reals[i].name, reals[i].value);
    }
    check_positive(&list, "L0", p->L0);
    check_positive(&list, "r", p->r);
    check_positive(&list, "m0", p->m0);
    check_non_negative(&list, "r_h", p->r_h);
    check_non_negative(&list, "k1", p->k1);
    check_non_negative(&list, "k2", p->k2);
    check_non_negative(&list, "K_b", p->K_b);
    check_non_negative(&list, "d", p->d);
    check_non_negative(&list, "rho_w", p->rho_w);
    check_non_negative(&list, "C_n", p->C_n);
    check_non_negative(&list, "C_f", p->C_f);
    check_non_negative(&list, "C_top", p->C_top);
    check_non_negative(&list, "C_a", p->C_a);
    if (isfinite(p->l_min) && isfinite(p->l_max) && !(p->l_min < p->l_max)) {
        add_problem(&list, "l_min = %g: must be < l_max = %g\n", p->l_min, p->l_max);
    }
    /* An actuator shorter than nothing is no actuator: the limits must keep
       L0 + l positive, or the arm can be driven through zero length. */
    if (isfinite(p->l_min) && isfinite(p->L0) && p->L0 > 0 && !(p->L0 + p->l_min > 0)) {
        add_problem(&list, "l_min = %g: must be > -L0 = %g\n", p->l_min, -p->L0);
    }
    check_flag(&list, "in_water", p->in_water);
    check_flag(&list, "added_mass", p->added_mass);
    if (p->kinematics != ARM_KINEMATICS_EXACT && p->kinematics != ARM_KINEMATICS_MSF) {
        add_problem(&list, "kinematics = %d: must be 0 (exact) or 1 (msf)\n", p->kinematics);
    }
    if (p->msf_order < 1 || p->msf_order > ARM_MAX_MSF_ORDER) {
        add_problem(&list, "msf_order = %d: must be in 1..%d\n", p->msf_order, ARM_MAX_MSF_ORDER);
    }
    if (p->limit_law != ARM_LIMIT_CONTINUOUS && p->limit_law != ARM_LIMIT_PAPER) {
        add_problem(&list, "limit_law = %d: must be 0 (continuous) or 1 (paper)\n", p->limit_law);
    }
    if (p->n_quad < 4 || p->n_quad > ARM_MAX_QUAD) {
        add_problem(&list, "n_quad = %d: must be in 4..%d\n", p->n_quad, ARM_MAX_QUAD);
    }
    if (list.buf && list.used > 0 && list.buf[list.used - 1] == '\n') {
        list.buf[list.used - 1] = '\0';  /* no trailing newline in a log message */
    }
    return list.count;
}
