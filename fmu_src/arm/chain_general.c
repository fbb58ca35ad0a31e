/*
 * chain_general.c -- the terms of a multi-section arm from the definitions of
 * docs/model.md section 10, read literally: every slice's world pose
 * T_w = T_w,base T_j(xi), with its derivatives in every u_c, along udot, and
 * (for dM) the mixed ones; then body twist, body Jacobian and
 *
 *   M = sum J^T Lambda J,
 *   C udot = sum J^T (Lambda A + Lambda_dot V) + D^T Lambda V - 1/2 V^T dLambda/dsigma V,
 *
 * with A = Jdot udot and D_c = Jdot_c - d(J udot)/du_c (the one-section
 * generator's form of C udot = Mdot udot - grad(udot^T M udot)/2). Nothing
 * here assumes R orthogonal, so msf kinematics, whose chain multiplies
 * non-orthogonal rotation blocks, is computed exactly as the definitions say.
 *
 * Each section's local poses come from a generated kernel in its bending plane
 * (chain_slice.c), turned out by theta (the model is symmetric about the base
 * z axis); for dM, which needs mixed second derivatives, from the jets of
 * kinematics.c. The cost is O(n) per slice for the Jacobians and O(n^2) per
 * slice for M:
 * this is the reference and the msf path; exact kinematics has the faster
 * chain_recursive.c, and a test holds the two together.
 */
#include <string.h>

#include "chain_internal.h"

/* A 3x4 block [R | p] of a 4x4 matrix: a pose (last row 0 0 0 1) or a
   derivative of one (last row 0). */
typedef struct {
    double R[9], p[3];
} frame;

/* out += c X Y: the translation of X is carried when Y is a pose. */
static void frame_mul_add(const frame *X, const frame *Y, int y_is_pose, double c, frame *out)
{
    for (int i = 0; i < 3; i++) {
        const double *x = X->R + 3 * i;
        for (int k = 0; k < 3; k++) {
            out->R[3 * i + k] += c * (x[0] * Y->R[k] + x[1] * Y->R[3 + k] + x[2] * Y->R[6 + k]);
        }
        double t = x[0] * Y->p[0] + x[1] * Y->p[1] + x[2] * Y->p[2];
        if (y_is_pose) t += X->p[i];
        out->p[i] += c * t;
    }
}

static void frame_mul(const frame *X, const frame *Y, int y_is_pose, frame *out)
{
    memset(out, 0, sizeof *out);
    frame_mul_add(X, Y, y_is_pose, 1.0, out);
}

/* A frame with derivatives: in u_c for c < ncol, along udot (first and, for
   uddot = 0, second), and the u_c derivatives of the first (for Mdot). */
typedef struct {
    int ncol;
    frame X, dX[ARM_CHAIN_MAX_NQ];
    frame Xd, Xdd, dXd[ARM_CHAIN_MAX_NQ];
} frame_jet;

/* The local pose of a section's slice and its derivatives in that section's u. */
typedef struct {
    frame T, dT[3], Td, Tdd, dTd[3];
} local_jet;

/* Entry e of the 3x4 block: R row-major (0..8), then p (9..11). */
static double *entry(frame *f, int e)
{
    return e < 9 ? &f->R[e] : &f->p[e - 9];
}

static void local_jet_at(const arm_model *model, const double u[3], const double udot[3], double xi,
                         local_jet *L)
{
    arm_pose_jet pose;
    arm_pose_jet_at(model, u, xi, &pose);
    memset(L, 0, sizeof *L);
    for (int e = 0; e < 12; e++) {
        const jet *x = e < 9 ? &pose.R[e] : &pose.p[e - 9];
        *entry(&L->T, e) = x->v;
        for (int k = 0; k < 3; k++) {
            *entry(&L->dT[k], e) = x->g[k];
            *entry(&L->Td, e) += x->g[k] * udot[k];
            for (int l = 0; l < 3; l++) {
                const double h = x->h[JET_H(k, l)];
                *entry(&L->dTd[k], e) += h * udot[l];
                *entry(&L->Tdd, e) += h * udot[k] * udot[l];
            }
        }
    }
}

/* A section's slices in its bending plane (generated kernel), and the turning by theta. */
typedef struct {
    double c, sn; /* cos, sin theta */
    arm_chain_local_out out;
} section_plane;

/* The nodes of section j and, as column n_quad, its tip (xi = 1), in the plane. */
static void plane_of_section(const arm_model *model, const double u[3], const double udot[3],
                             arm_chain_local_in *in, section_plane *sp)
{
    const int nq = model->n_quad;
    const double phi = sqrt(u[1] * u[1] + u[2] * u[2]);
    sp->c = phi > 0.0 ? u[1] / phi : 1.0;
    sp->sn = phi > 0.0 ? u[2] / phi : 0.0;
    in->n = nq + 1;
    in->L0 = model->p.L0;
    in->sigma = u[0];
    in->a = phi;
    in->udot[0] = udot[0]; /* Q^T udot */
    in->udot[1] = sp->c * udot[1] + sp->sn * udot[2];
    in->udot[2] = -sp->sn * udot[1] + sp->c * udot[2];
    const int exact = model->p.kinematics == ARM_KINEMATICS_EXACT;
    for (int n = 0; n <= nq; n++) {
        const double xi = n < nq ? model->xi[n] : 1.0;
        double f[ARM_SF_COUNT][3];
        arm_shape_functions_eval(model, xi * xi * phi * phi, f);
        in->xi[n] = xi;
        for (int k = 0; k < (exact ? 2 : ARM_SF_COUNT); k++) {
            for (int o = 0; o < 3; o++) in->f[k][o][n] = f[k][o];
        }
    }
    if (exact) {
        arm_chain_local_exact(in, &sp->out);
    } else {
        arm_chain_local_msf(in, &sp->out);
    }
}

/* F -> Z F Z^T for Z the rotation by theta about z: the plane's frames turned out. */
static void turn_frame(double c, double sn, const frame *F, frame *out)
{
    double RZ[9]; /* F.R Z^T */
    for (int i = 0; i < 3; i++) {
        const double *r = F->R + 3 * i;
        RZ[3 * i] = c * r[0] - sn * r[1];
        RZ[3 * i + 1] = sn * r[0] + c * r[1];
        RZ[3 * i + 2] = r[2];
    }
    for (int k = 0; k < 3; k++) {
        out->R[k] = c * RZ[k] - sn * RZ[3 + k];
        out->R[3 + k] = sn * RZ[k] + c * RZ[3 + k];
        out->R[6 + k] = RZ[6 + k];
    }
    out->p[0] = c * F->p[0] - sn * F->p[1];
    out->p[1] = sn * F->p[0] + c * F->p[1];
    out->p[2] = F->p[2];
}

static void frame_at(const double (*F)[ARM_CHAIN_NODES], int n, frame *out)
{
    for (int e = 0; e < 12; e++) *entry(out, e) = F[e][n];
}

/* Node n's local jet from the plane: T(u) = Z T(Q^T u) Z^T, so dT/du_k = Z (sum_m dT_m
   (Q^T)_mk) Z^T and Tdd = Z Tdd(udot_plane) Z^T. The mixed derivatives are not formed (the
   general terms need them for Mdot only, and take them from the jets). */
static void local_from_plane(const section_plane *sp, int n, const double udot[3], local_jet *L)
{
    const arm_chain_local_out *o = &sp->out;
    const double c = sp->c, s = sp->sn;
    frame T, d0, d1, d2, dd, d1u, d2u;
    frame_at(o->T, n, &T);
    frame_at(o->dT0, n, &d0);
    frame_at(o->dT1, n, &d1);
    frame_at(o->dT2, n, &d2);
    frame_at(o->Tdd, n, &dd);
    for (int e = 0; e < 12; e++) {
        *entry(&d1u, e) = c * *entry(&d1, e) - s * *entry(&d2, e);
        *entry(&d2u, e) = s * *entry(&d1, e) + c * *entry(&d2, e);
    }
    memset(L, 0, sizeof *L);
    turn_frame(c, s, &T, &L->T);
    turn_frame(c, s, &d0, &L->dT[0]);
    turn_frame(c, s, &d1u, &L->dT[1]);
    turn_frame(c, s, &d2u, &L->dT[2]);
    turn_frame(c, s, &dd, &L->Tdd);
    for (int e = 0; e < 12; e++) {
        *entry(&L->Td, e) = *entry(&L->dT[0], e) * udot[0] + *entry(&L->dT[1], e) * udot[1] +
                            *entry(&L->dT[2], e) * udot[2];
    }
}

/* S = E T with every derivative (product rule); the local columns follow E's. */
static void compose(const frame_jet *E, const local_jet *L, int with_velocity, int with_mixed,
                    frame_jet *S)
{
    const int nb = E->ncol;
    S->ncol = nb + 3;
    frame_mul(&E->X, &L->T, 1, &S->X);
    for (int c = 0; c < nb; c++) frame_mul(&E->dX[c], &L->T, 1, &S->dX[c]);
    for (int k = 0; k < 3; k++) frame_mul(&E->X, &L->dT[k], 0, &S->dX[nb + k]);
    if (!with_velocity) return;
    frame_mul(&E->Xd, &L->T, 1, &S->Xd);
    frame_mul_add(&E->X, &L->Td, 0, 1.0, &S->Xd);
    frame_mul(&E->Xdd, &L->T, 1, &S->Xdd);
    frame_mul_add(&E->Xd, &L->Td, 0, 2.0, &S->Xdd);
    frame_mul_add(&E->X, &L->Tdd, 0, 1.0, &S->Xdd);
    if (!with_mixed) return;
    for (int c = 0; c < nb; c++) {
        frame_mul(&E->dXd[c], &L->T, 1, &S->dXd[c]);
        frame_mul_add(&E->dX[c], &L->Td, 0, 1.0, &S->dXd[c]);
    }
    for (int k = 0; k < 3; k++) {
        frame_mul(&E->Xd, &L->dT[k], 0, &S->dXd[nb + k]);
        frame_mul_add(&E->X, &L->dTd[k], 0, 1.0, &S->dXd[nb + k]);
    }
}

/* The base frame of section 0: OXYZ, fixed. */
static void ground(frame_jet *E)
{
    memset(E, 0, sizeof *E);
    E->X.R[0] = E->X.R[4] = E->X.R[8] = 1.0;
}

/* y = X^T x for row-major 3x3 X. */
static void transpose_apply(const double X[9], const double x[3], double y[3])
{
    for (int i = 0; i < 3; i++) y[i] = X[i] * x[0] + X[3 + i] * x[1] + X[6 + i] * x[2];
}

/* A twist-like 6-vector (X^T y, vee(X^T Y)). */
static void twist_of(const double X[9], const double y[3], const double Y[9], double out[6])
{
    transpose_apply(X, y, out);
    arm_vee_transpose_product(X, Y, out + 3);
}

/* The body quantities of one slice, per column c < ncol. */
typedef struct {
    int ncol;
    double V[6], A[6];              /* twist; Jdot udot */
    double J[ARM_CHAIN_MAX_NQ][6];  /* body Jacobian in u */
    double D[ARM_CHAIN_MAX_NQ][6];  /* Jdot_c - d(J udot)/du_c */
    double Jd[ARM_CHAIN_MAX_NQ][6]; /* Jdot_c (with_mixed) */
} slice_body;

static void body_of(const frame_jet *S, int with_velocity, int with_mixed, slice_body *b)
{
    const double *R = S->X.R;
    b->ncol = S->ncol;
    for (int c = 0; c < S->ncol; c++) twist_of(R, S->dX[c].p, S->dX[c].R, b->J[c]);
    if (!with_velocity) return;
    const double *Rd = S->Xd.R, *pd = S->Xd.p;
    twist_of(R, pd, Rd, b->V);
    /* A = (Rd^T pd + R^T pdd, vee(R^T Rdd)): vee(Rd^T Rd) = 0 */
    twist_of(R, S->Xdd.p, S->Xdd.R, b->A);
    double t[3];
    transpose_apply(Rd, pd, t);
    for (int i = 0; i < 3; i++) b->A[i] += t[i];
    for (int c = 0; c < S->ncol; c++) {
        const frame *dX = &S->dX[c];
        /* D_c = (Rd^T dp_c - dR_c^T pd, 2 vee(Rd^T dR_c)) */
        double w[3], s[3];
        transpose_apply(Rd, dX->p, t);
        transpose_apply(dX->R, pd, s);
        arm_vee_transpose_product(Rd, dX->R, w);
        for (int i = 0; i < 3; i++) {
            b->D[c][i] = t[i] - s[i];
            b->D[c][3 + i] = 2.0 * w[i];
        }
        if (with_mixed) {
            /* Jdot_c = (Rd^T dp_c + R^T dpd_c, vee(Rd^T dR_c) + vee(R^T dRd_c)) */
            twist_of(R, S->dXd[c].p, S->dXd[c].R, b->Jd[c]);
            for (int i = 0; i < 3; i++) {
                b->Jd[c][i] += t[i];
                b->Jd[c][3 + i] += w[i];
            }
        }
    }
}

/* Adds one slice of section j (weight w, inertia diagonal L, dL per unit xi). */
static void accumulate_slice(const arm_params *p, int j, double s, double w, const double L[6],
                             const double dL[6], double sigma_dot, const frame_jet *S,
                             const slice_body *b, int with_Mdot, arm_chain_u_terms *t, double *Ig)
{
    const int ncol = b->ncol;
    double lam[6], dlam[6], LV[6], Fin[6];
    for (int r = 0; r < 6; r++) {
        lam[r] = w * L[r];
        dlam[r] = w * dL[r];
        LV[r] = lam[r] * b->V[r];
        Fin[r] = lam[r] * b->A[r] + sigma_dot * dlam[r] * b->V[r];
    }
    double half_dV = 0.0, kin = 0.0;
    for (int r = 0; r < 6; r++) {
        half_dV += 0.5 * dlam[r] * b->V[r] * b->V[r];
        kin += 0.5 * b->V[r] * LV[r];
    }
    t->E_kin += kin;
    t->Cu[3 * j] -= half_dV;
    for (int c = 0; c < ncol; c++) {
        double cu = 0.0;
        for (int r = 0; r < 6; r++) cu += b->J[c][r] * Fin[r] + b->D[c][r] * LV[r];
        t->Cu[c] += cu;
        for (int d = c; d < ncol; d++) {
            double m = 0.0;
            for (int r = 0; r < 6; r++) m += lam[r] * b->J[c][r] * b->J[d][r];
            t->M[c][d] += m;
            if (with_Mdot) {
                double md = 0.0;
                for (int r = 0; r < 6; r++) {
                    md += lam[r] * (b->Jd[c][r] * b->J[d][r] + b->J[c][r] * b->Jd[d][r]) +
                          sigma_dot * dlam[r] * b->J[c][r] * b->J[d][r];
                }
                t->Mdot[c][d] += md;
            }
        }
    }
    /* gravity: P_gb = mu(s) int -g . p_w dxi (section 4), its u-gradient */
    const double *g = p->g_vec, mu = arm_effective_mass(p, s);
    *Ig -= w * (g[0] * S->X.p[0] + g[1] * S->X.p[1] + g[2] * S->X.p[2]);
    for (int c = 0; c < ncol; c++) {
        const double *dp = S->dX[c].p;
        t->G[c] -= mu * w * (g[0] * dp[0] + g[1] * dp[1] + g[2] * dp[2]);
    }
    if (p->in_water) {
        double f[3];
        arm_fluid_slice_force(p, w * arm_fluid_slice_coefficient(p, s), b->V, f);
        for (int c = 0; c < ncol; c++)
            t->tau_D[c] += b->J[c][0] * f[0] + b->J[c][1] * f[1] + b->J[c][2] * f[2];
    }
}

static void mirror(double X[][ARM_CHAIN_MAX_NQ], int nq)
{
    for (int c = 0; c < nq; c++) {
        for (int d = c + 1; d < nq; d++) X[d][c] = X[c][d];
    }
}

void arm_chain_general_terms(const arm_chain *chain, const double u[], const double udot[],
                             const double F_tip[3], int with_Mdot, arm_chain_u_terms *t)
{
    const int nq = 3 * chain->n;
    memset(t, 0, sizeof *t);
    /* two base frames in turn, and the slice */
    frame_jet E, S;
    ground(&E);
    local_jet L;
    slice_body b;
    arm_chain_local_in in;
    section_plane plane;
    for (int j = 0; j < chain->n; j++) {
        const arm_model *model = &chain->section[j];
        const arm_params *p = &model->p;
        const double *uj = u + 3 * j, *udj = udot + 3 * j;
        const double s = p->L0 + uj[0];
        double Ls[6], dLs[6], Ig = 0.0;
        arm_slice_inertia(p, s, Ls, dLs);
        if (!with_Mdot) plane_of_section(model, uj, udj, &in, &plane);
        for (int n = 0; n < model->n_quad; n++) {
            if (with_Mdot) {
                local_jet_at(model, uj, udj, model->xi[n], &L);
            } else {
                local_from_plane(&plane, n, udj, &L);
            }
            compose(&E, &L, 1, with_Mdot, &S);
            body_of(&S, 1, with_Mdot, &b);
            accumulate_slice(p, j, s, model->w[n], Ls, dLs, udj[0], &S, &b, with_Mdot, t, &Ig);
        }
        t->G[3 * j] += arm_effective_mass_ds(p) * Ig;
        t->P_gb += arm_effective_mass(p, s) * Ig;
        double grad[3];
        t->P_b += arm_bending_potential(p, uj, grad);
        for (int k = 0; k < 3; k++) t->G[3 * j + k] += grad[k];

        /* the tip: the next section's base, or the arm's end */
        if (with_Mdot) {
            local_jet_at(model, uj, udj, 1.0, &L);
        } else {
            local_from_plane(&plane, model->n_quad, udj, &L);
        }
        compose(&E, &L, 1, with_Mdot, &S);
        if (j == chain->n - 1) {
            body_of(&S, 1, 0, &b);
            if (p->in_water) {
                const double Fz = arm_fluid_top_force(p, b.V[2]);
                for (int c = 0; c < b.ncol; c++) t->tau_D[c] += b.J[c][2] * Fz;
            }
            if (F_tip) {
                for (int c = 0; c < S.ncol; c++) {
                    const double *dp = S.dX[c].p;
                    t->tau_tip[c] = dp[0] * F_tip[0] + dp[1] * F_tip[1] + dp[2] * F_tip[2];
                }
            }
        }
        E = S;
    }
    mirror(t->M, nq);
    if (with_Mdot) mirror(t->Mdot, nq);
}

void arm_chain_general_pose(const arm_chain *chain, const double u[], int j, double xi, double R[9],
                            double p[3], double *J, double *dp)
{
    static const double no_velocity[3] = {0.0, 0.0, 0.0};
    const int nq = 3 * chain->n;
    frame_jet E, S;
    ground(&E);
    local_jet L;
    for (int k = 0; k <= j; k++) {
        local_jet_at(&chain->section[k], u + 3 * k, no_velocity, k == j ? xi : 1.0, &L);
        compose(&E, &L, 0, 0, &S);
        E = S;
    }
    memcpy(R, E.X.R, sizeof E.X.R);
    memcpy(p, E.X.p, sizeof E.X.p);
    if (dp) {
        for (int e = 0; e < 3; e++) {
            for (int c = 0; c < nq; c++) dp[nq * e + c] = c < E.ncol ? E.dX[c].p[e] : 0.0;
        }
    }
    if (!J) return;
    slice_body b;
    body_of(&E, 0, 0, &b);
    for (int r = 0; r < 6; r++) {
        for (int c = 0; c < nq; c++) J[nq * r + c] = c < b.ncol ? b.J[c][r] : 0.0;
    }
}
