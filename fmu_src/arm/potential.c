/*
 * potential.c -- gravity and buoyancy, bending, and the actuators' elastic
 * law with its mechanical limits (docs/model.md section 4).
 */
#include <math.h>

#include "arm_internal.h"

static const double PI = 3.14159265358979323846;

double arm_effective_mass(const arm_params *p, double s)
{
    double rho_env = p->in_water ? p->rho_w : 0.0;
    return arm_section_mass(p, s) - rho_env * PI * p->r * p->r * s;
}

double arm_effective_mass_ds(const arm_params *p)
{
    double rho_env = p->in_water ? p->rho_w : 0.0;
    return arm_section_mass_ds(p) - rho_env * PI * p->r * p->r;
}

void arm_gravity_accumulate(const double g_vec[3], const double pos[3], const double *dpos,
                            double weight, double *Ig, double dIg[3])
{
    for (int e = 0; e < 3; e++) {
        const double g = -g_vec[e] * weight;
        *Ig += g * pos[e];
        for (int k = 0; k < 3; k++) dIg[k] += g * dpos[3 * k + e];
    }
}

double arm_bending_potential(const arm_params *p, const double u[3], double grad_u[3])
{
    /* P_b = K_b (phi/2)^2 / 2 = K_b (a^2 + b^2) / 8 */
    grad_u[0] = 0.0;
    grad_u[1] = 0.25 * p->K_b * u[1];
    grad_u[2] = 0.25 * p->K_b * u[2];
    return 0.125 * p->K_b * (u[1] * u[1] + u[2] * u[2]);
}

double arm_elastic_force(const arm_params *p, double l)
{
    if (p->limit_law == ARM_LIMIT_PAPER) {
        /* eq. (12-13) read literally: the stiffness, not the force, switches */
        double k = (l >= p->l_min && l <= p->l_max) ? p->k1 : p->k2;
        return k * l;
    }
    double beyond = fmax(0.0, l - p->l_max) + fmin(0.0, l - p->l_min);
    return p->k1 * l + (p->k2 - p->k1) * beyond;
}

/* An antiderivative of arm_elastic_force, continuous in l. */
static double elastic_antiderivative(const arm_params *p, double l)
{
    if (p->limit_law == ARM_LIMIT_PAPER) {
        if (l > p->l_max) return 0.5 * p->k2 * l * l + 0.5 * (p->k1 - p->k2) * p->l_max * p->l_max;
        if (l < p->l_min) return 0.5 * p->k2 * l * l + 0.5 * (p->k1 - p->k2) * p->l_min * p->l_min;
        return 0.5 * p->k1 * l * l;
    }
    double over = fmax(0.0, l - p->l_max), under = fmin(0.0, l - p->l_min);
    return 0.5 * p->k1 * l * l + 0.5 * (p->k2 - p->k1) * (over * over + under * under);
}

double arm_elastic_potential(const arm_params *p, double l)
{
    return elastic_antiderivative(p, l) - elastic_antiderivative(p, 0.0);
}
