/*
 * velocity_terms.c -- the fast path of the equation of motion: M_u, C_u udot,
 * gravity and fluid integrals in one pass over the backbone.
 *
 * The arm is symmetric about the base z axis: the configuration (s, a, b) is
 * the planar one (s, phi, 0) turned by theta, and its body twists turn with
 * it (the slice inertia and the fluid law are symmetric about the backbone).
 * So every integrand is evaluated in the x-z plane, where most entries of the
 * pose and its derivatives vanish (planar_slice.c, generated), with the
 * velocity and gravity turned into the plane, and the results are turned
 * back with T = diag(1, Q(theta)) acting on (a, b):
 *     M_u = T M_plane T^T,  C_u udot = T (C udot)_plane,  f_u = T f_plane.
 *
 * The Coriolis terms come contracted with udot, as
 *     C_u udot = Mdot udot - 1/2 grad_u (udot^T M_u udot),
 * which needs the pose's second derivatives only along udot.
 */
#include <math.h>
#include <string.h>

#include "arm_internal.h"

/* v = T x for T = diag(1, [[c, -sn], [sn, c]]), and its transpose. */
static void turn(double c, double sn, const double x[3], double v[3])
{
    v[0] = x[0];
    v[1] = c * x[1] - sn * x[2];
    v[2] = sn * x[1] + c * x[2];
}

static void turn_back(double c, double sn, const double x[3], double v[3])
{
    turn(c, -sn, x, v);
}

void arm_velocity_integrals_eval(const arm_model *model, const double u[3], const double udot[3],
                                 arm_velocity_integrals *acc)
{
    const arm_params *p = &model->p;
    const double s = p->L0 + u[0];
    const double phi = sqrt(u[1] * u[1] + u[2] * u[2]); /* a, b are O(1): no overflow */
    const double c = phi > 0.0 ? u[1] / phi : 1.0, sn = phi > 0.0 ? u[2] / phi : 0.0;
    const int nq = model->n_quad, fluid = p->in_water;

    arm_planar_in in;
    in.n = nq;
    in.L0 = p->L0;
    in.sigma = u[0];
    in.a = phi;
    turn_back(c, sn, udot, in.udot);
    arm_slice_inertia(p, s, in.L, in.dL);
    const int n_functions = p->kinematics == ARM_KINEMATICS_EXACT ? 2 : ARM_SF_COUNT;
    for (int j = 0; j < in.n; j++) {
        const double xi = model->xi[j];
        double f[ARM_SF_COUNT][3];
        arm_shape_functions_eval(model, xi * xi * phi * phi, f);
        in.xi[j] = xi;
        for (int k = 0; k < n_functions; k++) {
            for (int o = 0; o < 3; o++) in.f[k][o][j] = f[k][o];
        }
    }
    arm_planar_out out;
    if (n_functions == 2)
        arm_planar_slices_exact(&in, &out);
    else
        arm_planar_slices_msf(&in, &out);

    /* gravity in the plane's frame: Q^T g */
    const double g[3] = {c * p->g_vec[0] + sn * p->g_vec[1], -sn * p->g_vec[0] + c * p->g_vec[1],
                         p->g_vec[2]};
    double M[6] = {0}, Cu[3] = {0}, dIg[3] = {0}, tau[3] = {0}, Ig = 0.0;
    const arm_planar_rows *nz = &arm_planar_nonzero;
    for (int j = 0; j < nq; j++) {
        const double w = model->w[j];
        for (int e = 0; e < 6; e++) {
            if (nz->M[e]) M[e] += w * out.M[e][j];
        }
        for (int i = 0; i < 3; i++) Cu[i] += w * out.Cu[i][j];
        for (int e = 0; e < 3; e++) {
            if (g[e] == 0.0) continue; /* usually only g_z: skip the zeros */
            if (nz->pos[e]) Ig -= w * g[e] * out.pos[e][j];
            for (int k = 0; k < 3; k++) {
                if (nz->dpos[3 * k + e]) dIg[k] -= w * g[e] * out.dpos[3 * k + e][j];
            }
        }
    }
    if (fluid) {
        arm_fluid_planar_accumulate(p, s, &out, nq, in.udot, model->w, tau);
        /* the top plate at the tip: only v_z matters */
        double f[ARM_SF_COUNT][3], J_tip[6][3] = {{0}};
        arm_shape_functions_eval(model, phi * phi, f);
        if (p->kinematics == ARM_KINEMATICS_EXACT) {
            for (int o = 0; o < 3; o++) {
                f[ARM_SF_F1_POS_L0][o] = f[ARM_SF_F1_POS_EXT][o] = f[ARM_SF_F1_ROT][o];
                f[ARM_SF_F2_POS_L0][o] = f[ARM_SF_F2_POS_EXT][o] = f[ARM_SF_F2_ROT][o];
            }
        }
        arm_planar_axial_jacobian(&in, 1.0, f, J_tip[2]);
        arm_fluid_top_accumulate(p, &J_tip[0][0], in.udot, tau);
    }

    arm_velocity_integrals_from_plane(c, sn, M, Cu, Ig, dIg, tau, acc);
}

void arm_velocity_integrals_from_plane(double c, double sn, const double M[6], const double Cu[3],
                                       double Ig, const double dIg[3], const double tau[3],
                                       arm_velocity_integrals *acc)
{
    /* turn back: M_u = T M T^T */
    const double Mp[3][3] = {{M[0], M[1], M[2]}, {M[1], M[3], M[4]}, {M[2], M[4], M[5]}};
    double TM[3][3];
    for (int k = 0; k < 3; k++) {
        const double col[3] = {Mp[0][k], Mp[1][k], Mp[2][k]};
        double t[3];
        turn(c, sn, col, t);
        for (int i = 0; i < 3; i++) TM[i][k] = t[i];
    }
    for (int i = 0; i < 3; i++) turn(c, sn, TM[i], acc->M_u[i]);
    for (int i = 0; i < 3; i++) {
        for (int k = i + 1; k < 3; k++) acc->M_u[k][i] = acc->M_u[i][k];
    }
    turn(c, sn, Cu, acc->Cu);
    turn(c, sn, dIg, acc->dIg);
    turn(c, sn, tau, acc->tau_u);
    acc->Ig = Ig;
}
