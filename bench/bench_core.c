/*
 * bench_core.c -- nanoseconds per qddot evaluation of the core, for exact and
 * msf kinematics in air and in water. Prints one line per configuration:
 *   <name> <ns per evaluation>
 * States cycle through a fixed set of 64 so that the timing is not of one
 * cached point. Best of 25 repetitions: on a shared machine the fastest run is
 * the one least disturbed by other jobs.
 *
 *   arm_core_bench [evals]          one section
 *   arm_core_bench [evals] chain    N = 1..8 sections in water (chain.h): lines
 *                                   chain-<exact|msf|exact-general>-<N> <ns>, in
 *                                   thread CPU time (clock.h)
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <string.h>

#include "chain.h"
#include "clock.h"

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

/* The fixed states: uniform in [0, l_max] and [-0.5, 0.5] m/s, the same for every run. */
static void fill_states(int nq, double q[][ARM_CHAIN_MAX_NQ], double qdot[][ARM_CHAIN_MAX_NQ])
{
    unsigned long long s = 12345;
    for (int n = 0; n < N_STATES; n++) {
        for (int i = 0; i < nq; i++) {
            s = s * 6364136223846793005ULL + 1442695040888963407ULL;
            q[n][i] = 0.044 * (double)(s >> 11) / 9007199254740992.0;
            qdot[n][i] = 0.5 - (double)(s & 0xffff) / 65536.0;
        }
    }
}

/* ns per arm_chain_qddot_by, best of reps in thread CPU time (clock.h). */
static double ns_per_chain_qddot(const arm_chain *chain, arm_chain_method method, long evals,
                                 int reps)
{
    static double q[N_STATES][ARM_CHAIN_MAX_NQ], qdot[N_STATES][ARM_CHAIN_MAX_NQ];
    const int nq = 3 * chain->n;
    fill_states(nq, q, qdot);
    double tau[ARM_CHAIN_MAX_NQ] = {25.0}, best = 1e300, sink = 0.0;
    for (int rep = 0; rep < reps; rep++) {
        double t0 = cpu_seconds();
        for (long k = 0; k < evals; k++) {
            double qddot[ARM_CHAIN_MAX_NQ];
            arm_chain_qddot_by(chain, method, q[k % N_STATES], qdot[k % N_STATES], tau, NULL,
                               qddot);
            sink += qddot[0];
        }
        const double t = (cpu_seconds() - t0) / evals * 1e9;
        if (t < best) best = t;
    }
    if (sink == 12345.678) puts("");
    return best;
}

/* Every N in water, exact (the recursive evaluation), msf and exact through the general
   evaluation; fewer evaluations for the slower ones (about evals / N^2). */
static void chain_benchmark(long evals)
{
    static const struct {
        const char *name;
        int kinematics;
        arm_chain_method method;
    } configs[] = {
        {"exact", ARM_KINEMATICS_EXACT, ARM_CHAIN_AUTO},
        {"msf", ARM_KINEMATICS_MSF, ARM_CHAIN_AUTO},
        {"exact-general", ARM_KINEMATICS_EXACT, ARM_CHAIN_GENERAL},
    };
    for (size_t c = 0; c < sizeof configs / sizeof configs[0]; c++) {
        for (int n = 1; n <= ARM_MAX_SECTIONS; n++) {
            arm_params p[ARM_MAX_SECTIONS];
            for (int j = 0; j < n; j++) {
                arm_params_default(&p[j]);
                p[j].in_water = 1;
                p[j].kinematics = configs[c].kinematics;
            }
            arm_chain chain;
            char msg[256];
            if (arm_chain_init(&chain, n, p, msg, sizeof msg) != 0) {
                fprintf(stderr, "%s\n", msg);
                exit(2);
            }
            const int slow = configs[c].method == ARM_CHAIN_GENERAL ||
                             configs[c].kinematics == ARM_KINEMATICS_MSF;
            long count = evals / (slow ? n * n : n);
            if (count < 50) count = 50;
            printf("chain-%s-%d %.1f\n", configs[c].name, n,
                   ns_per_chain_qddot(&chain, configs[c].method, count, 15));
            fflush(stdout);
        }
    }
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
    if (argc > 2 && strcmp(argv[2], "chain") == 0) {
        chain_benchmark(evals);
        return 0;
    }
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
