/*
 * chain_recursive.c -- the equation of motion of a multi-section arm in exact
 * kinematics (docs/model.md section 10) with O(n) work per slice, as for a
 * serial robot whose links are the slices:
 *
 *   forward, base to tip: the body twist V and bias acceleration A (the
 *     acceleration at uddot = 0) of each section's base frame. A slice at
 *     local pose T of its section has V = Ad(T^-1) V_base + J udot and
 *     A = Ad(T^-1) A_base + Jdot udot + [Ad(T^-1) V_base, J udot]; its force
 *     is F = Lambda A + Lambda_dot V - ad(V)^T Lambda V minus gravity and fluid
 *     (Newton-Euler in the slice frame; Lambda_dot because the mass changes
 *     with the length);
 *   backward, tip to base: each section's generalised force J^T F summed over
 *     its slices plus the wrench from the sections above through its tip
 *     Jacobian, and that wrench carried down with Ad(T_tip^-1)^T;
 *   mass matrix by composite inertias: a section's inertia seen from its base,
 *     I = sum Ad^T Lambda Ad, its coupling H = sum Ad^T Lambda J and local
 *     L = sum J^T Lambda J, composed tip to base (M_jk for j < k is the
 *     coupling of section k carried down to section j's tip).
 *
 * The one-section fast path's symmetry trick carries over: each section is
 * computed in its bending plane (chain_slice.c, generated), i.e. in the
 * coordinates of its base frame turned by theta_j about its z axis, where the
 * slices' rotations are about y. The slice inertia and the fluid law are
 * symmetric about the slice axis, so they read the same in these coordinates;
 * between sections the coordinates turn by theta_{j+1} - theta_j.
 *
 * The body-twist recursion uses R^T = R^-1, so it holds for exact kinematics
 * only; msf goes through chain_general.c. A test checks that both agree.
 */
#include <string.h>

#include "chain_internal.h"

/* The pose of a planar slice: R = [[c, 0, s], [0, 1, 0], [-s, 0, c]], p = (px, 0, pz). */
typedef struct {
    double c, s, px, pz;
} planar_pose;

/* Y = Ad(T^-1) X: a twist of the section's base seen in the slice frame,
   (R^T (v + omega x p), R^T omega). */
static inline void twist_in_slice(double c, double s, double px, double pz, const double X[6],
                                  double Y[6])
{
    const double t0 = X[0] + X[4] * pz, t1 = X[1] + X[5] * px - X[3] * pz, t2 = X[2] - X[4] * px;
    Y[0] = c * t0 - s * t2;
    Y[1] = t1;
    Y[2] = s * t0 + c * t2;
    Y[3] = c * X[3] - s * X[5];
    Y[4] = X[4];
    Y[5] = s * X[3] + c * X[5];
}

/* W = Ad(T^-1)^T F: a wrench of the slice frame seen at the base, (R f, p x R f + R tau). */
static inline void wrench_at_base(double c, double s, double px, double pz, const double F[6],
                                  double W[6])
{
    const double f0 = c * F[0] + s * F[2], f2 = -s * F[0] + c * F[2];
    const double t0 = c * F[3] + s * F[5], t2 = -s * F[3] + c * F[5];
    W[0] = f0;
    W[1] = F[1];
    W[2] = f2;
    W[3] = t0 - pz * F[1];
    W[4] = F[4] + pz * f0 - px * f2;
    W[5] = t2 + px * F[1];
}

static inline void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* [X, Y] = (omega_X x v_Y - omega_Y x v_X, omega_X x omega_Y). */
static inline void bracket(const double X[6], const double Y[6], double out[6])
{
    double a[3], b[3];
    cross(X + 3, Y, a);
    cross(Y + 3, X, b);
    cross(X + 3, Y + 3, out + 3);
    for (int i = 0; i < 3; i++) out[i] = a[i] - b[i];
}

/* ad(V)^T P for a momentum P = (f, tau): (f x omega, tau x omega + f x v). */
static inline void coadjoint(const double V[6], const double P[6], double out[6])
{
    double a[3], b[3];
    cross(P, V + 3, out);
    cross(P + 3, V + 3, a);
    cross(P, V, b);
    for (int i = 0; i < 3; i++) out[3 + i] = a[i] + b[i];
}

/* What one section's slices need besides their kernel outputs. */
typedef struct {
    int n;               /* quadrature nodes */
    const double *w;     /* their weights */
    double V[6], A[6];   /* base twist and bias acceleration (plane coordinates) */
    double udot[3];      /* u velocity in the plane */
    double L[6], dL[6];  /* slice inertia per unit xi and d/ds */
    double g[3];         /* gravity in the plane coordinates of the base */
    double mu;           /* effective mass for gravity and buoyancy */
    double c_fluid;      /* -rho/2 dA/dxi, 0 in air */
    const arm_params *p; /* the fluid coefficients */
} section_in;

/* Per node: the slice's generalised force on its section, its wrench at the
   base, kinetic energy, and the composite-inertia contributions. */
enum {
    OUT_Q = 0,  /* 3: J^T F (plane coordinates) */
    OUT_QS = 3, /* -1/2 V^T dLambda V, on sigma */
    OUT_W = 4,  /* 6: Ad^T F */
    OUT_K = 10, /* V^T Lambda V / 2 */
    OUT_I = 11, /* 12: Ad^T Lambda Ad, see inertia_entries */
    OUT_H = 23, /* 9: Ad^T Lambda J, see coupling_entries */
    OUT_L = 32, /* 4: J^T Lambda J at 00 01 11 22 (02 and 12 vanish in the plane) */
    OUT_P = 36, /* 2: w px, w pz */
    OUT_COUNT = 38
};

/*
 * Ad^T Lambda Ad of a planar slice is block diagonal in the in-plane
 * components (vx, vz, wy) and the out-of-plane ones (vy, wx, wz): 12 entries,
 * at these (row, column) of the 6x6 matrix (and their mirrors).
 */
static const int inertia_entries[12][2] = {
    {0, 0}, {0, 2}, {2, 2}, {0, 4}, {2, 4}, {4, 4}, {1, 1}, {1, 3}, {1, 5}, {3, 3}, {3, 5}, {5, 5},
};
/* Ad^T Lambda J: columns sigma and a are in-plane wrenches (rows 0, 2, 4),
   column b out of plane (rows 1, 3, 5). */
static const int coupling_entries[9][2] = {
    {0, 0}, {2, 0}, {4, 0}, {0, 1}, {2, 1}, {4, 1}, {1, 2}, {3, 2}, {5, 2},
};

ARM_VECTOR_CLONES
static void section_slices(const section_in *restrict in, const arm_chain_slices *restrict sl,
                           double (*restrict out)[ARM_CHAIN_NODES])
{
    /* the invariants in locals, so that the loop reads nothing that its stores might change */
    const double ud0 = in->udot[0], ud1 = in->udot[1], ud2 = in->udot[2];
    const double *restrict weights = in->w;
    const arm_params fluid = *in->p;
    double L[6], dL[6], Vbase[6], Abase[6];
    for (int r = 0; r < 6; r++) {
        L[r] = in->L[r];
        dL[r] = in->dL[r];
        Vbase[r] = in->V[r];
        Abase[r] = in->A[r];
    }
    const double g0 = in->g[0], g1 = in->g[1], g2 = in->g[2], mu = in->mu, c_fluid = in->c_fluid;
    const int nodes = in->n;
    for (int n = 0; n < nodes; n++) {
        const double c = sl->R00[n], s = sl->R02[n], px = sl->px[n], pz = sl->pz[n];
        const double J00 = sl->J[0][0][n], J01 = sl->J[0][1][n], J12 = sl->J[1][2][n];
        const double J20 = sl->J[2][0][n], J21 = sl->J[2][1][n], J32 = sl->J[3][2][n];
        const double J41 = sl->J[4][1][n], J52 = sl->J[5][2][n];
        const double w = weights[n];
        double lam[6], dlam[6];
        for (int r = 0; r < 6; r++) {
            lam[r] = w * L[r];
            dlam[r] = w * dL[r];
        }
        /* twist and bias acceleration of the slice */
        double Vb[6], Ab[6], Vl[6], V[6], Acc[6], br[6];
        twist_in_slice(c, s, px, pz, Vbase, Vb);
        twist_in_slice(c, s, px, pz, Abase, Ab);
        Vl[0] = J00 * ud0 + J01 * ud1;
        Vl[1] = J12 * ud2;
        Vl[2] = J20 * ud0 + J21 * ud1;
        Vl[3] = J32 * ud2;
        Vl[4] = J41 * ud1;
        Vl[5] = J52 * ud2;
        bracket(Vb, Vl, br);
        for (int r = 0; r < 6; r++) {
            V[r] = Vb[r] + Vl[r];
            Acc[r] = Ab[r] + sl->A[r][n] + br[r];
        }
        /* Newton-Euler with the changing mass, minus gravity and the fluid */
        double P[6], F[6], co[6], f[3];
        for (int r = 0; r < 6; r++) P[r] = lam[r] * V[r];
        coadjoint(V, P, co);
        for (int r = 0; r < 6; r++) F[r] = lam[r] * Acc[r] + ud0 * dlam[r] * V[r] - co[r];
        const double wmu = w * mu;
        F[0] -= wmu * (c * g0 - s * g2); /* R^T g */
        F[1] -= wmu * g1;
        F[2] -= wmu * (s * g0 + c * g2);
        /* in air c_fluid = 0 and f = 0: computed anyway, a branch would keep
           the loop from being vectorised */
        arm_fluid_slice_force(&fluid, w * c_fluid, V, f);
        for (int i = 0; i < 3; i++) F[i] -= f[i];

        out[OUT_Q + 0][n] = J00 * F[0] + J20 * F[2];
        out[OUT_Q + 1][n] = J01 * F[0] + J21 * F[2] + J41 * F[4];
        out[OUT_Q + 2][n] = J12 * F[1] + J32 * F[3] + J52 * F[5];
        double qs = 0.0, kin = 0.0;
        for (int r = 0; r < 6; r++) {
            qs += dlam[r] * V[r] * V[r];
            kin += V[r] * P[r];
        }
        out[OUT_QS][n] = -0.5 * qs;
        out[OUT_K][n] = 0.5 * kin;
        double Wb[6];
        wrench_at_base(c, s, px, pz, F, Wb);
        for (int r = 0; r < 6; r++) out[OUT_W + r][n] = Wb[r];

        /* composite inertia: N = R diag(lam) R^T, blocks [[Nv, -Nv [p]x], [[p]x Nv, Nw - [p]x Nv
         * [p]x]] */
        const double cc = c * c, ss = s * s, cs = c * s;
        const double nxx = lam[0] * cc + lam[2] * ss, nxz = (lam[2] - lam[0]) * cs;
        const double nzz = lam[0] * ss + lam[2] * cc, nyy = lam[1];
        const double oxx = lam[3] * cc + lam[5] * ss, oxz = (lam[5] - lam[3]) * cs;
        const double ozz = lam[3] * ss + lam[5] * cc, oyy = lam[4];
        const double Kxy = -nxx * pz + nxz * px, Kzy = -nxz * pz + nzz * px; /* Nv [p]x */
        const double Kyx = nyy * pz, Kyz = -nyy * px;
        out[OUT_I + 0][n] = nxx;
        out[OUT_I + 1][n] = nxz;
        out[OUT_I + 2][n] = nzz;
        out[OUT_I + 3][n] = -Kxy;
        out[OUT_I + 4][n] = -Kzy;
        out[OUT_I + 5][n] = oyy - pz * Kxy + px * Kzy;
        out[OUT_I + 6][n] = nyy;
        out[OUT_I + 7][n] = -Kyx;
        out[OUT_I + 8][n] = -Kyz;
        out[OUT_I + 9][n] = oxx + pz * Kyx;
        out[OUT_I + 10][n] = oxz + pz * Kyz;
        out[OUT_I + 11][n] = ozz - px * Kyz;

        /* coupling: the wrenches Lambda J_k seen at the base; sigma and a are
           in-plane wrenches (vx, vz, wy), b out of plane (vy, wx, wz) */
        const double l00 = lam[0] * J00, l20 = lam[2] * J20, l01 = lam[0] * J01;
        const double l21 = lam[2] * J21, l41 = lam[4] * J41;
        const double l12 = lam[1] * J12, l32 = lam[3] * J32, l52 = lam[5] * J52;
        const double h0x = c * l00 + s * l20, h0z = -s * l00 + c * l20;
        const double h1x = c * l01 + s * l21, h1z = -s * l01 + c * l21;
        out[OUT_H + 0][n] = h0x;
        out[OUT_H + 1][n] = h0z;
        out[OUT_H + 2][n] = pz * h0x - px * h0z;
        out[OUT_H + 3][n] = h1x;
        out[OUT_H + 4][n] = h1z;
        out[OUT_H + 5][n] = l41 + pz * h1x - px * h1z;
        out[OUT_H + 6][n] = l12;
        out[OUT_H + 7][n] = c * l32 + s * l52 - pz * l12;
        out[OUT_H + 8][n] = -s * l32 + c * l52 + px * l12;
        out[OUT_L + 0][n] = l00 * J00 + l20 * J20;
        out[OUT_L + 1][n] = l00 * J01 + l20 * J21;
        out[OUT_L + 2][n] = l01 * J01 + l21 * J21 + l41 * J41;
        out[OUT_L + 3][n] = l12 * J12 + l32 * J32 + l52 * J52;
        out[OUT_P + 0][n] = w * px;
        out[OUT_P + 1][n] = w * pz;
    }
}

/* A section's sums and what its neighbours need of it. */
typedef struct {
    double c, sn;          /* the plane: cos, sin theta */
    double cd, sd;         /* cos, sin (theta_{j+1} - theta_j) */
    double sum[OUT_COUNT]; /* the node outputs summed */
    planar_pose tip;       /* pose of the tip in the plane coordinates of the base */
    double J_tip[6][3];    /* body Jacobian at the tip (plane coordinates) */
    double V_tip[6];       /* twist of the tip frame */
    double g[3], f_tip[3]; /* gravity and F_tip in the plane coordinates of the base */
    double height;         /* -g . (base position) */
} section_sums;

/* x' = Rz(angle)^T x on both halves of a 6-vector, (c, s) = cos, sin angle. */
static void turn_in(double c, double s, const double x[6], double y[6])
{
    for (int h = 0; h < 6; h += 3) {
        const double x0 = x[h], x1 = x[h + 1];
        y[h] = c * x0 + s * x1;
        y[h + 1] = -s * x0 + c * x1;
        y[h + 2] = x[h + 2];
    }
}

static void turn_out(double c, double s, const double x[6], double y[6])
{
    turn_in(c, -s, x, y);
}

/* y = R^T x for the planar rotation of a pose. */
static void rotate_in(const planar_pose *T, const double x[3], double y[3])
{
    const double x0 = x[0], x2 = x[2];
    y[0] = T->c * x0 - T->s * x2;
    y[1] = x[1];
    y[2] = T->s * x0 + T->c * x2;
}

/* x[0] + ... + x[n-1] in four interleaved partial sums: a fixed order (the
   same in every build) whose additions overlap instead of waiting on each other. */
static double node_sum(const double *x, int n)
{
    double a[4] = {0.0, 0.0, 0.0, 0.0};
    int i = 0;
    for (; i + 4 <= n; i += 4) {
        for (int l = 0; l < 4; l++) a[l] += x[i + l];
    }
    for (int l = 0; i < n; i++, l++) a[l] += x[i];
    return (a[0] + a[1]) + (a[2] + a[3]);
}

/* The slices of section j from the base's twist, acceleration, gravity. Fills
   the section's sums and the tip's twist and acceleration (tip coordinates). */
static void forward_section(const arm_model *model, const double u[3], const double udot_plane[3],
                            const section_in *base, section_sums *ss, double A_tip[6])
{
    const arm_params *p = &model->p;
    const int nq = model->n_quad;
    const double phi = sqrt(u[1] * u[1] + u[2] * u[2]);
    arm_chain_slice_in in;
    in.n = nq + 1;
    in.L0 = p->L0;
    in.sigma = u[0];
    in.a = phi;
    memcpy(in.udot, udot_plane, sizeof in.udot);
    double y[ARM_CHAIN_NODES];
    for (int n = 0; n <= nq; n++) {
        in.xi[n] = n < nq ? model->xi[n] : 1.0;
        y[n] = in.xi[n] * in.xi[n] * phi * phi;
    }
    arm_shape_functions_exact_at(model, nq + 1, y, &in.f[0][0][0], ARM_CHAIN_NODES);
    arm_chain_slices sl;
    arm_chain_slices_exact(&in, &sl);

    double out[OUT_COUNT][ARM_CHAIN_NODES];
    section_slices(base, &sl, out);
    for (int k = 0; k < OUT_COUNT; k++) ss->sum[k] = node_sum(out[k], nq);

    /* the tip, xi = 1 (column nq) */
    planar_pose *T = &ss->tip;
    T->c = sl.R00[nq];
    T->s = sl.R02[nq];
    T->px = sl.px[nq];
    T->pz = sl.pz[nq];
    memset(ss->J_tip, 0, sizeof ss->J_tip);
    static const int nz[8][2] = {{0, 0}, {0, 1}, {1, 2}, {2, 0}, {2, 1}, {3, 2}, {4, 1}, {5, 2}};
    for (int e = 0; e < 8; e++) ss->J_tip[nz[e][0]][nz[e][1]] = sl.J[nz[e][0]][nz[e][1]][nq];
    double Vb[6], Ab[6], Vl[6], br[6];
    twist_in_slice(T->c, T->s, T->px, T->pz, base->V, Vb);
    twist_in_slice(T->c, T->s, T->px, T->pz, base->A, Ab);
    for (int r = 0; r < 6; r++) {
        Vl[r] = ss->J_tip[r][0] * udot_plane[0] + ss->J_tip[r][1] * udot_plane[1] +
                ss->J_tip[r][2] * udot_plane[2];
    }
    bracket(Vb, Vl, br);
    for (int r = 0; r < 6; r++) {
        ss->V_tip[r] = Vb[r] + Vl[r];
        A_tip[r] = Ab[r] + sl.A[r][nq] + br[r];
    }
}

/* --- the composite-inertia mass matrix ----------------------------------- */

typedef double mat6[6][6];

/* The map of section j's base twist to section j+1's base twist, and of its
   plane velocity udot to the same: X = Rz(delta)^T Ad(T_tip^-1), S = Rz(delta)^T J_tip. */
static void tip_maps(const section_sums *ss, mat6 X, double S[6][3])
{
    const planar_pose *T = &ss->tip;
    for (int k = 0; k < 6; k++) {
        double e[6] = {0.0}, y[6];
        e[k] = 1.0;
        twist_in_slice(T->c, T->s, T->px, T->pz, e, y);
        double z[6];
        turn_in(ss->cd, ss->sd, y, z);
        for (int r = 0; r < 6; r++) X[r][k] = z[r];
    }
    for (int k = 0; k < 3; k++) {
        double y[6], z[6];
        for (int r = 0; r < 6; r++) y[r] = ss->J_tip[r][k];
        turn_in(ss->cd, ss->sd, y, z);
        for (int r = 0; r < 6; r++) S[r][k] = z[r];
    }
}

/* out = X^T Y for X 6 x a, Y 6 x b (row-major with the given widths). */
static void transpose_times(const double *X, int a, const double *Y, int b, double *out)
{
    for (int i = 0; i < a; i++) {
        for (int k = 0; k < b; k++) {
            double v = 0.0;
            for (int r = 0; r < 6; r++) v += X[a * r + i] * Y[b * r + k];
            out[b * i + k] = v;
        }
    }
}

/* out = Y X for Y 6 x 6, X 6 x b. */
static void times(const mat6 Y, const double *X, int b, double *out)
{
    for (int i = 0; i < 6; i++) {
        for (int k = 0; k < b; k++) {
            double v = 0.0;
            for (int r = 0; r < 6; r++) v += Y[i][r] * X[b * r + k];
            out[b * i + k] = v;
        }
    }
}

/* M_u from the sections' sums, n sections; M_u row stride nq. */
static void mass_matrix(int n, const section_sums ss[], double M_u[])
{
    const int nq = 3 * n;
    mat6 Ic, X;
    double S[6][3], F[ARM_MAX_SECTIONS][6][3]; /* F[k]: coupling of section k carried down */
    for (int j = n - 1; j >= 0; j--) {
        const double *sum = ss[j].sum;
        mat6 I = {{0}};
        for (int e = 0; e < 12; e++) {
            const int r = inertia_entries[e][0], c = inertia_entries[e][1];
            I[r][c] = I[c][r] = sum[OUT_I + e];
        }
        double H[6][3] = {{0}}, Mjj[3][3] = {{0}};
        for (int e = 0; e < 9; e++)
            H[coupling_entries[e][0]][coupling_entries[e][1]] = sum[OUT_H + e];
        Mjj[0][0] = sum[OUT_L + 0];
        Mjj[0][1] = Mjj[1][0] = sum[OUT_L + 1];
        Mjj[1][1] = sum[OUT_L + 2];
        Mjj[2][2] = sum[OUT_L + 3];
        if (j < n - 1) {
            /* the sections above, seen from this base: Ic <- I + X^T Ic X */
            tip_maps(&ss[j], X, S);
            double IcX[6][6], IcS[6][3], XtIcX[6][6], XtIcS[6][3], StIcS[3][3];
            times((const double(*)[6])Ic, &X[0][0], 6, &IcX[0][0]);
            times((const double(*)[6])Ic, &S[0][0], 3, &IcS[0][0]);
            transpose_times(&X[0][0], 6, &IcX[0][0], 6, &XtIcX[0][0]);
            transpose_times(&X[0][0], 6, &IcS[0][0], 3, &XtIcS[0][0]);
            transpose_times(&S[0][0], 3, &IcS[0][0], 3, &StIcS[0][0]);
            for (int r = 0; r < 6; r++) {
                for (int c = 0; c < 6; c++) I[r][c] += 0.5 * (XtIcX[r][c] + XtIcX[c][r]);
                for (int c = 0; c < 3; c++) H[r][c] += XtIcS[r][c];
            }
            for (int a = 0; a < 3; a++) {
                for (int b = 0; b < 3; b++) Mjj[a][b] += 0.5 * (StIcS[a][b] + StIcS[b][a]);
            }
            /* off-diagonal blocks: M_jk = S^T F_k, then F_k carried to this base */
            for (int k = j + 1; k < n; k++) {
                double Mjk[3][3], XtF[6][3];
                transpose_times(&S[0][0], 3, &F[k][0][0], 3, &Mjk[0][0]);
                for (int a = 0; a < 3; a++) {
                    for (int b = 0; b < 3; b++) M_u[nq * (3 * j + a) + 3 * k + b] = Mjk[a][b];
                }
                transpose_times(&X[0][0], 6, &F[k][0][0], 3, &XtF[0][0]);
                memcpy(F[k], XtF, sizeof XtF);
            }
        }
        memcpy(F[j], H, sizeof H);
        memcpy(Ic, I, sizeof I);
        for (int a = 0; a < 3; a++) {
            for (int b = 0; b < 3; b++) M_u[nq * (3 * j + a) + 3 * j + b] = Mjj[a][b];
        }
    }
    /* turn every block out of the planes, M_u,jk = Q_j M_jk Q_k^T, and mirror */
    for (int j = 0; j < n; j++) {
        for (int k = j; k < n; k++) {
            double B[3][3], QB[3][3];
            for (int a = 0; a < 3; a++) {
                for (int b = 0; b < 3; b++) B[a][b] = M_u[nq * (3 * j + a) + 3 * k + b];
            }
            const double cj = ss[j].c, sj = ss[j].sn, ck = ss[k].c, sk = ss[k].sn;
            for (int b = 0; b < 3; b++) {
                QB[0][b] = B[0][b];
                QB[1][b] = cj * B[1][b] - sj * B[2][b];
                QB[2][b] = sj * B[1][b] + cj * B[2][b];
            }
            for (int a = 0; a < 3; a++) {
                double *row = M_u + nq * (3 * j + a) + 3 * k;
                row[0] = QB[a][0];
                row[1] = ck * QB[a][1] - sk * QB[a][2];
                row[2] = sk * QB[a][1] + ck * QB[a][2];
            }
        }
    }
    for (int r = 0; r < nq; r++) {
        for (int c = r + 1; c < nq; c++) M_u[nq * c + r] = M_u[nq * r + c];
    }
}

/* --- the passes ------------------------------------------------------------ */

/* The base-to-tip pass over all sections; F_tip may be NULL. */
static void forward(const arm_chain *chain, const double u[], const double udot[],
                    const double F_tip[3], section_sums ss[])
{
    const int n = chain->n;
    for (int j = 0; j < n; j++) {
        const double *uj = u + 3 * j;
        const double phi = sqrt(uj[1] * uj[1] + uj[2] * uj[2]);
        ss[j].c = phi > 0.0 ? uj[1] / phi : 1.0;
        ss[j].sn = phi > 0.0 ? uj[2] / phi : 0.0;
    }
    for (int j = 0; j < n; j++) {
        const int up = j + 1 < n;
        ss[j].cd = up ? ss[j].c * ss[j + 1].c + ss[j].sn * ss[j + 1].sn : 1.0;
        ss[j].sd = up ? ss[j].c * ss[j + 1].sn - ss[j].sn * ss[j + 1].c : 0.0;
    }
    section_in in;
    memset(&in, 0, sizeof in);
    /* section 0's base is OXYZ: at rest; its plane is turned by theta_0 */
    const double *g = chain->section[0].p.g_vec, zero[3] = {0.0, 0.0, 0.0};
    const double *F = F_tip ? F_tip : zero;
    const double c0 = ss[0].c, s0 = ss[0].sn;
    double g_plane[3] = {c0 * g[0] + s0 * g[1], -s0 * g[0] + c0 * g[1], g[2]};
    double f_plane[3] = {c0 * F[0] + s0 * F[1], -s0 * F[0] + c0 * F[1], F[2]};
    double height = 0.0;
    for (int j = 0; j < n; j++) {
        const arm_model *model = &chain->section[j];
        const arm_params *p = &model->p;
        const double *uj = u + 3 * j, *udj = udot + 3 * j;
        const double s = p->L0 + uj[0];
        section_sums *sj = &ss[j];
        in.n = model->n_quad;
        in.w = model->w;
        /* udot turned into the plane: Q^T udot */
        in.udot[0] = udj[0];
        in.udot[1] = sj->c * udj[1] + sj->sn * udj[2];
        in.udot[2] = -sj->sn * udj[1] + sj->c * udj[2];
        arm_slice_inertia(p, s, in.L, in.dL);
        memcpy(in.g, g_plane, sizeof in.g);
        in.mu = arm_effective_mass(p, s);
        in.c_fluid = p->in_water ? arm_fluid_slice_coefficient(p, s) : 0.0;
        in.p = p;
        memcpy(sj->g, g_plane, sizeof sj->g);
        memcpy(sj->f_tip, f_plane, sizeof sj->f_tip);
        sj->height = height;
        double A_tip[6];
        forward_section(model, uj, in.udot, &in, sj, A_tip);
        /* the next base: the tip frame, turned into the next plane */
        double t[3];
        height -= g_plane[0] * sj->tip.px + g_plane[2] * sj->tip.pz;
        turn_in(sj->cd, sj->sd, sj->V_tip, in.V);
        turn_in(sj->cd, sj->sd, A_tip, in.A);
        rotate_in(&sj->tip, g_plane, t);
        g_plane[0] = sj->cd * t[0] + sj->sd * t[1];
        g_plane[1] = -sj->sd * t[0] + sj->cd * t[1];
        g_plane[2] = t[2];
        rotate_in(&sj->tip, f_plane, t);
        f_plane[0] = sj->cd * t[0] + sj->sd * t[1];
        f_plane[1] = -sj->sd * t[0] + sj->cd * t[1];
        f_plane[2] = t[2];
    }
}

/* int -g . p_w dxi over section j, from its base height and the nodes' sum of w p. */
static double gravity_integral(const section_sums *sj)
{
    return sj->height - (sj->g[0] * sj->sum[OUT_P + 0] + sj->g[2] * sj->sum[OUT_P + 1]);
}

int arm_chain_recursive_terms(const arm_chain *chain, const double u[], const double udot[],
                              const double F_tip[3], double M_u[], double rhs_u[])
{
    const int n = chain->n;
    section_sums ss[ARM_MAX_SECTIONS];
    forward(chain, u, udot, F_tip, ss);

    /* tip to base: the wrench W from the sections above, at each tip */
    double W[6] = {0.0};
    for (int j = n - 1; j >= 0; j--) {
        const arm_model *model = &chain->section[j];
        const arm_params *p = &model->p;
        section_sums *sj = &ss[j];
        double Wt[6];
        if (j == n - 1) {
            /* the top plate and F_tip act on the last tip (tip coordinates) */
            double f[3];
            rotate_in(&sj->tip, sj->f_tip, f);
            for (int i = 0; i < 3; i++) {
                Wt[i] = -f[i];
                Wt[3 + i] = 0.0;
            }
            if (p->in_water) Wt[2] -= arm_fluid_top_force(p, sj->V_tip[2]);
        } else {
            turn_out(sj->cd, sj->sd, W, Wt);
        }
        double Q[3];
        for (int k = 0; k < 3; k++) {
            Q[k] = sj->sum[OUT_Q + k];
            for (int r = 0; r < 6; r++) Q[k] += sj->J_tip[r][k] * Wt[r];
        }
        Q[0] += sj->sum[OUT_QS];
        double Wb[6];
        wrench_at_base(sj->tip.c, sj->tip.s, sj->tip.px, sj->tip.pz, Wt, Wb);
        for (int r = 0; r < 6; r++) W[r] = sj->sum[OUT_W + r] + Wb[r];

        /* out of the plane, plus the terms that are not forces on slices */
        const double *uj = u + 3 * j;
        double *f = rhs_u + 3 * j, grad[3];
        f[0] = -Q[0];
        f[1] = -(sj->c * Q[1] - sj->sn * Q[2]);
        f[2] = -(sj->sn * Q[1] + sj->c * Q[2]);
        f[0] -= arm_effective_mass_ds(p) * gravity_integral(sj);
        arm_bending_potential(p, uj, grad);
        for (int k = 0; k < 3; k++) f[k] -= grad[k];
    }
    mass_matrix(n, ss, M_u);
    return 0;
}

void arm_chain_recursive_energy(const arm_chain *chain, const double u[], const double udot[],
                                double *E_kin, double *P_gb)
{
    section_sums ss[ARM_MAX_SECTIONS];
    forward(chain, u, udot, NULL, ss);
    *E_kin = *P_gb = 0.0;
    for (int j = 0; j < chain->n; j++) {
        const arm_params *p = &chain->section[j].p;
        *E_kin += ss[j].sum[OUT_K];
        *P_gb += arm_effective_mass(p, p->L0 + u[3 * j]) * gravity_integral(&ss[j]);
    }
}
