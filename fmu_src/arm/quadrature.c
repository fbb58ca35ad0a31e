/* quadrature.c -- Gauss-Legendre rules on [0, 1], computed, not tabulated. */
#include <math.h>

#include "arm_internal.h"

/*
 * Newton's method on P_n from the Chebyshev-like initial guess converges to
 * full precision in a few iterations for every n we accept (<= 64).
 */
void arm_gauss_legendre(int n, double xi[], double w[])
{
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < (n + 1) / 2; i++) {
        double x = cos(pi * (i + 0.75) / (n + 0.5));
        double dp = 1.0;
        for (int iter = 0; iter < 100; iter++) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= n; k++) {
                double pk = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = pk;
            }
            if (n == 1) {
                p1 = x;
                p0 = 1.0;
            }
            dp = n * (x * p1 - p0) / (x * x - 1.0);
            double dx = p1 / dp;
            x -= dx;
            if (fabs(dx) < 1e-16) break;
        }
        double weight = 2.0 / ((1.0 - x * x) * dp * dp);
        /* map [-1, 1] to [0, 1]; node i and its mirror */
        xi[i] = 0.5 * (1.0 - x);
        xi[n - 1 - i] = 0.5 * (1.0 + x);
        w[i] = w[n - 1 - i] = 0.5 * weight;
    }
}
