/*
 * msf_precompute.c -- is precomputing the msf integrals faster than quadrature?
 * (docs/core.md, "msf: quadrature or precomputed polynomials").
 *
 * In msf kinematics every entry of the pose is a polynomial in (xi, u), so the
 * integrals over xi that one qddot needs (M_u, C_u udot, int p dxi and its
 * gradient) are polynomials in u whose coefficients can be computed once: the
 * paper's argument. scripts/msf_precompute.py writes, for one msf order and
 * L0, those polynomials in the bending plane (msf_poly_integrals) and a kernel
 * of only the planar Jacobian at the nodes (msf_poly_jacobians, which the fluid
 * forces still need: they are not polynomial), then compiles this file with
 * the core and runs it:
 *
 *   msf_precompute <evals> <msf order> <L0>
 *
 * prints the largest relative difference of the two ways over 64 states, and
 * for air and water the ns per evaluation of arm_velocity_integrals_eval
 * (quadrature) and of the same integrals from the polynomials (best of runs, in
 * thread CPU time: bench/clock.h).
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "arm_internal.h"
#include "clock.h"

/* generated: o = M[0] M[1] M[3] M[5] Cu[0] Cu[1] Cu[2] pos[0] dpos[0] dpos[3] dpos[7]
   pos[2] dpos[2] dpos[5] in the plane */
void msf_poly_integrals(double sigma, double a, const double ud[3], const double L[6],
                        const double dL[6], double o[14]);
/* generated: the planar J at the nodes (msf shape functions), as arm_planar_slices_msf's J */
void msf_poly_jacobians(const arm_planar_in *restrict in, arm_planar_out *restrict out);

enum { STATES = 64, REPS = 15 };

/* The fluid part of velocity_terms.c: slices at the nodes, and the top plate. */
static void fluid_at_nodes(const arm_model *m, const arm_planar_in *in, double s, double phi,
                           double tau[3])
{
    arm_planar_out out;
    msf_poly_jacobians(in, &out);
    tau[0] = tau[1] = tau[2] = 0.0;
    arm_fluid_planar_accumulate(&m->p, s, &out, m->n_quad, in->udot, m->w, tau);
    double f[ARM_SF_COUNT][3], J_tip[6][3] = {{0}};
    arm_shape_functions_eval(m, phi * phi, f);
    arm_planar_axial_jacobian(in, 1.0, f, J_tip[2]);
    arm_fluid_top_accumulate(&m->p, &J_tip[0][0], in->udot, tau);
}

/* arm_velocity_integrals_eval's results, with M, C u and gravity from the polynomials. */
static void poly_integrals(const arm_model *m, const double u[3], const double udot[3],
                           arm_velocity_integrals *acc)
{
    const arm_params *p = &m->p;
    const double s = p->L0 + u[0], phi = sqrt(u[1] * u[1] + u[2] * u[2]);
    const double c = phi > 0 ? u[1] / phi : 1.0, sn = phi > 0 ? u[2] / phi : 0.0;
    arm_planar_in in;
    in.n = m->n_quad;
    in.L0 = p->L0;
    in.sigma = u[0];
    in.a = phi;
    in.udot[0] = udot[0]; /* Q^T udot */
    in.udot[1] = c * udot[1] + sn * udot[2];
    in.udot[2] = -sn * udot[1] + c * udot[2];
    arm_slice_inertia(p, s, in.L, in.dL);
    double o[14];
    msf_poly_integrals(u[0], phi, in.udot, in.L, in.dL, o);
    const double g[3] = {c * p->g_vec[0] + sn * p->g_vec[1], -sn * p->g_vec[0] + c * p->g_vec[1],
                         p->g_vec[2]};
    const double M[6] = {o[0], o[1], 0.0, o[2], 0.0, o[3]};
    const double dIg[3] = {-(g[0] * o[8] + g[2] * o[12]), -(g[0] * o[9] + g[2] * o[13]),
                           -g[1] * o[10]};
    const double Ig = -(g[0] * o[7] + g[2] * o[11]);
    double tau[3] = {0.0, 0.0, 0.0};
    if (p->in_water) {
        for (int j = 0; j < in.n; j++) {
            double f[ARM_SF_COUNT][3];
            arm_shape_functions_eval(m, m->xi[j] * m->xi[j] * phi * phi, f);
            in.xi[j] = m->xi[j];
            for (int k = 0; k < ARM_SF_COUNT; k++) {
                for (int d = 0; d < 3; d++) in.f[k][d][j] = f[k][d];
            }
        }
        fluid_at_nodes(m, &in, s, phi, tau);
    }
    arm_velocity_integrals_from_plane(c, sn, M, o + 4, Ig, dIg, tau, acc);
}

static double relative(const double *x, const double *y, int n)
{
    double d = 0.0, s = 0.0;
    for (int i = 0; i < n; i++) {
        d = fmax(d, fabs(x[i] - y[i]));
        s = fmax(s, fabs(y[i]));
    }
    return s > 0.0 ? d / s : d;
}

int main(int argc, char **argv)
{
    const long evals = argc > 1 ? atol(argv[1]) : 20000;
    const int order = argc > 2 ? atoi(argv[2]) : 8;
    const double L0 = argc > 3 ? atof(argv[3]) : 0.15;
    for (int water = 0; water <= 1; water++) {
        arm_params p;
        arm_params_default(&p);
        p.kinematics = ARM_KINEMATICS_MSF;
        p.msf_order = order; /* as the polynomials were written */
        p.L0 = L0;
        p.in_water = water;
        p.g_vec[0] = 1.0; /* every gravity term nonzero */
        arm_model m;
        arm_model_init(&m, &p, NULL, 0);
        double u[STATES][3], ud[STATES][3];
        unsigned long long r = 12345;
        for (int n = 0; n < STATES; n++) {
            double q[3], qd[3];
            for (int i = 0; i < 3; i++) {
                r = r * 6364136223846793005ULL + 1442695040888963407ULL;
                q[i] = 0.044 * (double)(r >> 11) / 9007199254740992.0;
                qd[i] = 0.5 - (double)(r & 0xffff) / 65536.0;
            }
            arm_u_of_q(&m, q, u[n]);
            arm_u_of_q(&m, qd, ud[n]);
        }
        double worst = 0.0;
        for (int n = 0; n < STATES; n++) {
            arm_velocity_integrals a, b;
            arm_velocity_integrals_eval(&m, u[n], ud[n], &a);
            poly_integrals(&m, u[n], ud[n], &b);
            worst = fmax(worst, relative(&b.M_u[0][0], &a.M_u[0][0], 9));
            worst = fmax(worst, relative(b.Cu, a.Cu, 3));
            worst = fmax(worst, relative(b.dIg, a.dIg, 3));
            worst = fmax(worst, relative(&b.Ig, &a.Ig, 1));
            if (water) worst = fmax(worst, relative(b.tau_u, a.tau_u, 3));
        }
        double best[2] = {1e300, 1e300}, sink = 0.0;
        for (int rep = 0; rep < REPS; rep++) {
            for (int way = 0; way < 2; way++) {
                const double t0 = cpu_seconds();
                for (long k = 0; k < evals; k++) {
                    arm_velocity_integrals x;
                    if (way) {
                        poly_integrals(&m, u[k % STATES], ud[k % STATES], &x);
                    } else {
                        arm_velocity_integrals_eval(&m, u[k % STATES], ud[k % STATES], &x);
                    }
                    sink += x.Cu[0];
                }
                const double t = (cpu_seconds() - t0) / evals * 1e9;
                if (t < best[way]) best[way] = t;
            }
        }
        printf("%s %.1f %.1f %.3g%s\n", water ? "water" : "air", best[0], best[1], worst,
               sink == 1.5 ? " " : "");
    }
    return 0;
}
