/*
 * test_arm_chain.c -- the N-section arm (chain.h) under AddressSanitizer and
 * UBSan: every entry point for N = 1..8, both kinematics, over many states,
 * with checks that need no oracle (finite results, exact symmetry, the two
 * evaluations agreeing, validation messages, no writes outside the caller's
 * buffers, thread safety). Exit status 0 means all passed.
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "chain.h"

static int failures = 0;

#include "check.h"

enum { NQ = ARM_CHAIN_MAX_NQ, GUARD = 8 };

static void defaults(arm_params p[], int n)
{
    for (int j = 0; j < n; j++) {
        arm_params_default(&p[j]);
        p[j].L0 = 0.15 - 0.01 * j;
        p[j].k1 = 700.0 + 50.0 * j;
    }
}

static void check_validation(void)
{
    arm_params p[ARM_MAX_SECTIONS];
    arm_chain chain;
    char msg[2048];
    defaults(p, 3);
    CHECK(arm_chain_init(&chain, 3, p, msg, sizeof msg) == 0, "defaults rejected: %s", msg);
    CHECK(arm_chain_init(&chain, 0, p, msg, sizeof msg) == 1 && strstr(msg, "n = 0"), "%s", msg);
    CHECK(arm_chain_init(&chain, ARM_MAX_SECTIONS + 1, p, msg, sizeof msg) == 1, "%s", msg);

    p[1].r = -1.0;
    p[2].g_vec[0] = 1.0;
    p[2].n_quad = 8;
    CHECK(arm_chain_init(&chain, 3, p, msg, sizeof msg) == 3, "expected 3 problems: %s", msg);
    CHECK(strstr(msg, "section 2: r = -1") != NULL, "r not named: %s", msg);
    CHECK(strstr(msg, "section 3: g_vec differs") != NULL, "g_vec not named: %s", msg);
    CHECK(strstr(msg, "section 3: n_quad differs") != NULL, "n_quad not named: %s", msg);

    /* a tiny buffer truncates but still counts, and never overflows */
    char tiny[8];
    CHECK(arm_chain_init(&chain, 3, p, tiny, sizeof tiny) == 3, "count changed with buffer size");
    CHECK(strlen(tiny) < sizeof tiny, "not terminated");
    CHECK(arm_chain_init(&chain, 3, p, NULL, 0) == 3, "NULL message buffer");
}

/* Every entry point at many states, with guard cells after each output. */
static void check_states(int n, int kinematics, int in_water, unsigned long long seed)
{
    arm_params p[ARM_MAX_SECTIONS];
    defaults(p, n);
    for (int j = 0; j < n; j++) {
        p[j].kinematics = kinematics;
        p[j].in_water = in_water;
        p[j].added_mass = in_water;
        p[j].g_vec[1] = 2.0;
    }
    arm_chain chain;
    char msg[1024];
    CHECK(arm_chain_init(&chain, n, p, msg, sizeof msg) == 0, "init: %s", msg);
    const int nq = 3 * n;
    unsigned long long rng = seed;
    static double dM[NQ * NQ * NQ + GUARD];
    for (int s = 0; s < 40; s++) {
        double q[NQ], qdot[NQ], tau[NQ], F[3];
        double a1[NQ + GUARD], a2[NQ + GUARD], J[6 * NQ + GUARD], Jp[3 * NQ + GUARD];
        for (int k = 0; k < nq; k++) {
            q[k] = uniform(&rng, -0.02, 0.06);
            qdot[k] = uniform(&rng, -1.0, 1.0);
            tau[k] = uniform(&rng, 0.0, 50.0);
        }
        if (s % 8 == 0) {
            for (int k = 0; k < nq; k++) q[k] = q[0]; /* every section exactly straight */
        }
        for (int e = 0; e < 3; e++) F[e] = uniform(&rng, -5.0, 5.0);
        for (int g = 0; g < GUARD; g++) {
            a1[nq + g] = a2[nq + g] = J[6 * nq + g] = Jp[3 * nq + g] = 12345.0;
        }
        CHECK(arm_chain_qddot(&chain, q, qdot, tau, F, a1) == 0, "qddot failed");
        CHECK(arm_chain_qddot_by(&chain, ARM_CHAIN_GENERAL, q, qdot, tau, F, a2) == 0, "general");
        double worst = 0.0, scale = 0.0;
        for (int k = 0; k < nq; k++) {
            CHECK(isfinite(a1[k]), "qddot not finite");
            worst = fmax(worst, fabs(a1[k] - a2[k]));
            scale = fmax(scale, fabs(a2[k]));
        }
        CHECK(worst <= 1e-8 * scale, "evaluations differ: %g of %g (n %d)", worst, scale, n);
        CHECK(arm_chain_qddot_by(&chain, ARM_CHAIN_RECURSIVE, q, qdot, tau, F, a2) ==
                  (kinematics == ARM_KINEMATICS_EXACT ? 0 : -2),
              "recursive applies to exact kinematics only");

        arm_chain_terms t;
        const int with_dM = s % 10 == 0;
        dM[nq * nq * nq] = 12345.0;
        arm_chain_eval_terms(&chain, q, qdot, F, &t, with_dM ? dM : NULL);
        CHECK(!with_dM || dM[nq * nq * nq] == 12345.0, "dM overrun");
        double power = 0.0;
        for (int a = 0; a < nq; a++) {
            power += qdot[a] * t.tau_D[a];
            for (int b = 0; b < nq; b++) {
                CHECK(t.M[a][b] == t.M[b][a], "M not exactly symmetric");
                CHECK(isfinite(t.C[a][b]), "C not finite");
            }
            CHECK(t.M[a][a] > 0.0, "M diagonal not positive");
        }
        CHECK(power <= 0.0, "fluid does work on the arm: %g", power);

        arm_energy e = arm_chain_energy(&chain, q, qdot);
        CHECK(isfinite(e.E_kin) && e.E_kin >= 0.0 && isfinite(e.E_pot), "energy");
        double R[9], pos[3];
        const int j = s % n;
        arm_chain_pose(&chain, q, j, uniform(&rng, 0.0, 1.0), R, pos);
        arm_chain_body_jacobian(&chain, q, j, 1.0, J);
        arm_chain_tip_jacobian(&chain, q, Jp);
        for (int g = 0; g < GUARD; g++) {
            CHECK(a1[nq + g] == 12345.0 && J[6 * nq + g] == 12345.0 && Jp[3 * nq + g] == 12345.0,
                  "write past an output");
        }
        for (int k = 0; k < 6 * nq; k++) CHECK(isfinite(J[k]), "J not finite");
        arm_shape shape = arm_chain_shape(&chain, q, j);
        CHECK(shape.phi >= 0.0 && isfinite(shape.theta), "shape");
    }
}

/* Several threads share one const chain: their results equal a serial run's, bit for bit. */
enum { THREADS = 4, THREAD_STATES = 60 };

typedef struct {
    const arm_chain *chain;
    double qddot[THREAD_STATES][NQ];
} thread_job;

static void *thread_run(void *arg)
{
    thread_job *job = arg;
    const int nq = 3 * job->chain->n;
    double tau[NQ], F[3] = {1.0, -2.0, 0.5};
    for (int k = 0; k < nq; k++) tau[k] = 10.0 + k;
    for (int s = 0; s < THREAD_STATES; s++) {
        double q[NQ], qdot[NQ];
        for (int k = 0; k < nq; k++) {
            q[k] = 0.02 * sin(1.0 + 0.37 * s + 1.3 * k);
            qdot[k] = cos(0.11 * s + k);
        }
        arm_chain_qddot(job->chain, q, qdot, tau, F, job->qddot[s]);
    }
    return NULL;
}

static void check_threads(void)
{
    arm_params p[3];
    defaults(p, 3);
    for (int j = 0; j < 3; j++) p[j].in_water = 1;
    arm_chain chain;
    arm_chain_init(&chain, 3, p, NULL, 0);
    static thread_job serial, jobs[THREADS];
    serial.chain = &chain;
    thread_run(&serial);
    pthread_t threads[THREADS];
    for (int t = 0; t < THREADS; t++) {
        jobs[t].chain = &chain;
        CHECK(pthread_create(&threads[t], NULL, thread_run, &jobs[t]) == 0, "pthread_create");
    }
    for (int t = 0; t < THREADS; t++) {
        pthread_join(threads[t], NULL);
        CHECK(memcmp(jobs[t].qddot, serial.qddot, sizeof serial.qddot) == 0, "thread %d differs",
              t);
    }
}

/* For n = 1 the chain is the one-section model, bit for bit. */
static void check_one_section(void)
{
    arm_params p;
    arm_params_default(&p);
    p.in_water = 1;
    arm_chain chain;
    arm_model model;
    arm_chain_init(&chain, 1, &p, NULL, 0);
    arm_model_init(&model, &p, NULL, 0);
    const double q[3] = {0.01, 0.03, 0.0}, qdot[3] = {0.2, -0.1, 0.4}, tau[3] = {25, 0, 3};
    double a[3], b[3];
    arm_chain_qddot(&chain, q, qdot, tau, NULL, a);
    arm_qddot(&model, q, qdot, tau, b);
    CHECK(memcmp(a, b, sizeof a) == 0, "n = 1 differs from arm_qddot");
}

int main(void)
{
    check_validation();
    check_one_section();
    check_threads();
    for (int n = 1; n <= ARM_MAX_SECTIONS; n++) {
        check_states(n, ARM_KINEMATICS_EXACT, n % 2, 10 + (unsigned long long)n);
        check_states(n, ARM_KINEMATICS_MSF, (n + 1) % 2, 20 + (unsigned long long)n);
    }
    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    printf("arm chain C tests: all checks passed\n");
    return 0;
}
