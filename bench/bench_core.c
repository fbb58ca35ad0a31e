/*
 * bench_core.c -- nanoseconds per qddot evaluation of the core, for exact and
 * msf kinematics in air and in water. Prints one line per configuration:
 *   <name> <ns per evaluation>
 * States cycle through a fixed set of 64 so that the timing is not of one
 * cached point. Best of 25 repetitions: on a shared machine the fastest run is
 * the one least disturbed by other jobs.
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "arm.h"

enum { N_STATES = 64, REPS = 25 };

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double ns_per_qddot(const arm_params *p, long evals)
{
    arm_model model;
    char msg[256];
    if (arm_model_init(&model, p, msg, sizeof msg) != 0) {
        fprintf(stderr, "%s\n", msg);
        exit(2);
    }
    double q[N_STATES][3], qdot[N_STATES][3];
    unsigned long long s = 12345;
    for (int n = 0; n < N_STATES; n++) {
        for (int i = 0; i < 3; i++) {
            s = s * 6364136223846793005ULL + 1442695040888963407ULL;
            q[n][i] = 0.044 * (double)(s >> 11) / 9007199254740992.0;
            qdot[n][i] = 0.5 - (double)(s & 0xffff) / 65536.0;
        }
    }
    const double tau[3] = {25.0, 0.0, 0.0};
    double times[REPS], sink = 0.0;
    for (int rep = 0; rep < REPS; rep++) {
        double t0 = now();
        for (long k = 0; k < evals; k++) {
            double qddot[3];
            arm_qddot(&model, q[k % N_STATES], qdot[k % N_STATES], tau, qddot);
            sink += qddot[0];
        }
        times[rep] = (now() - t0) / evals * 1e9;
    }
    qsort(times, REPS, sizeof times[0], by_value);
    if (sink == 12345.678) puts(""); /* keeps the loop from being optimised away */
    return times[0];
}

int main(int argc, char **argv)
{
    long evals = argc > 1 ? atol(argv[1]) : 20000;
    static const struct {
        const char *name;
        int kinematics, in_water;
    } configs[] = {
        {"exact-air", ARM_KINEMATICS_EXACT, 0},
        {"exact-water", ARM_KINEMATICS_EXACT, 1},
        {"msf-air", ARM_KINEMATICS_MSF, 0},
        {"msf-water", ARM_KINEMATICS_MSF, 1},
    };
    for (size_t c = 0; c < sizeof configs / sizeof configs[0]; c++) {
        arm_params p;
        arm_params_default(&p);
        p.kinematics = configs[c].kinematics;
        p.in_water = configs[c].in_water;
        printf("%s %.1f\n", configs[c].name, ns_per_qddot(&p, evals));
    }
    return 0;
}
