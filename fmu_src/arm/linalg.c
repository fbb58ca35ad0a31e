/* linalg.c -- the few 3x3 operations the core needs. */
#include <math.h>

#include "arm_internal.h"

void arm_mat3_transpose_apply(const double *A, const double x[3], double y[3])
{
    for (int i = 0; i < 3; i++) y[i] = A[i] * x[0] + A[3 + i] * x[1] + A[6 + i] * x[2];
}

void arm_mat3_congruence(const double *A, const double *X, double *B)
{
    double XA[3][3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            XA[i][j] = X[3 * i] * A[j] + X[3 * i + 1] * A[3 + j] + X[3 * i + 2] * A[6 + j];
        }
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            B[3 * i + j] = A[i] * XA[0][j] + A[3 + i] * XA[1][j] + A[6 + i] * XA[2][j];
        }
    }
}

void arm_mat3_congruence_symmetric(const double *A, const double *X, double *B)
{
    arm_mat3_congruence(A, X, B);
    for (int i = 0; i < 3; i++) {
        for (int j = i + 1; j < 3; j++) B[3 * j + i] = B[3 * i + j];
    }
}

int arm_mat3_solve_spd(const double *S, const double b[3], double x[3])
{
    /* Cholesky S = L L^T; the "not positive" test also catches NaN. */
    double L[3][3] = {{0}};
    for (int j = 0; j < 3; j++) {
        double diag = S[3 * j + j];
        for (int k = 0; k < j; k++) diag -= L[j][k] * L[j][k];
        if (!(diag > 0.0)) return -1;
        L[j][j] = sqrt(diag);
        for (int i = j + 1; i < 3; i++) {
            double v = S[3 * i + j];
            for (int k = 0; k < j; k++) v -= L[i][k] * L[j][k];
            L[i][j] = v / L[j][j];
        }
    }
    double z[3];
    for (int i = 0; i < 3; i++) {
        double v = b[i];
        for (int k = 0; k < i; k++) v -= L[i][k] * z[k];
        z[i] = v / L[i][i];
    }
    for (int i = 2; i >= 0; i--) {
        double v = z[i];
        for (int k = i + 1; k < 3; k++) v -= L[k][i] * x[k];
        x[i] = v / L[i][i];
    }
    return 0;
}

int arm_matn_solve_spd(int n, const double *S, int ld, const double b[], double x[], double *L)
{
    /* Cholesky S = L L^T into L (n x n, row stride n), with the reciprocals of
       the diagonal: one division per column instead of one per entry. */
    double inv[ARM_MATN_MAX];
    for (int j = 0; j < n; j++) {
        double diag = S[ld * j + j];
        for (int k = 0; k < j; k++) diag -= L[n * j + k] * L[n * j + k];
        if (!(diag > 0.0)) return -1;
        L[n * j + j] = sqrt(diag);
        inv[j] = 1.0 / L[n * j + j];
        for (int i = j + 1; i < n; i++) {
            double v = S[ld * i + j];
            for (int k = 0; k < j; k++) v -= L[n * i + k] * L[n * j + k];
            L[n * i + j] = v * inv[j];
        }
    }
    for (int i = 0; i < n; i++) {
        double v = b[i];
        for (int k = 0; k < i; k++) v -= L[n * i + k] * x[k];
        x[i] = v * inv[i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double v = x[i];
        for (int k = i + 1; k < n; k++) v -= L[n * k + i] * x[k];
        x[i] = v * inv[i];
    }
    return 0;
}
