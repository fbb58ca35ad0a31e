/*
 * test_arm_core.c -- the core exercised under AddressSanitizer and UBSan:
 * every entry point over many states and parameter sets, with checks that
 * need no oracle (finite results, symmetry, validation messages, energy and
 * no writes outside the caller's buffers). Exit status 0 means all passed.
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "arm.h"

static const double PI = 3.14159265358979323846;

static int failures = 0;

#include "check.h"

static void check_validation(void)
{
    arm_params p;
    char msg[1024];
    arm_params_default(&p);
    CHECK(arm_params_validate(&p, msg, sizeof msg) == 0, "defaults rejected: %s", msg);

    p.r = -1.0;
    p.l_min = 0.1;
    p.n_quad = 2;
    CHECK(arm_params_validate(&p, msg, sizeof msg) == 3, "expected 3 problems: %s", msg);
    CHECK(strstr(msg, "r = -1") != NULL, "r not named: %s", msg);
    CHECK(strstr(msg, "l_min = 0.1") != NULL, "l_min not named: %s", msg);
    CHECK(strstr(msg, "n_quad = 2") != NULL, "n_quad not named: %s", msg);

    /* a tiny buffer truncates but still counts, and never overflows */
    char tiny[8];
    CHECK(arm_params_validate(&p, tiny, sizeof tiny) == 3, "count changed with buffer size");
    CHECK(strlen(tiny) < sizeof tiny, "not terminated");
    CHECK(arm_params_validate(&p, NULL, 0) == 3, "NULL message buffer");

    arm_params_default(&p);
    p.k2 = NAN;
    arm_model model;
    CHECK(arm_model_init(&model, &p, msg, sizeof msg) == 1 && strstr(msg, "k2 = nan"), "%s", msg);
}

static void check_states(const arm_params *p, unsigned long long seed)
{
    arm_model model;
    char msg[512];
    CHECK(arm_model_init(&model, p, msg, sizeof msg) == 0, "init: %s", msg);
    unsigned long long rng = seed;
    for (int n = 0; n < 400; n++) {
        double q[3], qdot[3], tau[3], qddot[3];
        for (int i = 0; i < 3; i++) {
            q[i] = uniform(&rng, p->l_min - 0.02, p->l_max + 0.02);
            qdot[i] = uniform(&rng, -1.0, 1.0);
            tau[i] = uniform(&rng, 0.0, 50.0);
        }
        if (n % 10 == 0) q[1] = q[2] = q[0]; /* exactly straight */
        CHECK(arm_qddot(&model, q, qdot, tau, qddot) == 0, "qddot failed");
        for (int i = 0; i < 3; i++) CHECK(isfinite(qddot[i]), "qddot not finite");

        arm_terms t;
        double dM[3][3][3];
        arm_eval_terms(&model, q, qdot, &t, dM);
        double power = 0.0;
        for (int i = 0; i < 3; i++) {
            power += qdot[i] * t.tau_D[i];
            for (int j = 0; j < 3; j++) {
                CHECK(t.M[i][j] == t.M[j][i], "M not exactly symmetric");
                CHECK(isfinite(t.C[i][j]), "C not finite");
            }
        }
        CHECK(power <= 0.0, "fluid does work on the arm: %g", power);
        CHECK(t.M[0][0] > 0 && t.M[1][1] > 0 && t.M[2][2] > 0, "M diagonal not positive");

        arm_energy e = arm_energy_of(&model, q, qdot);
        CHECK(isfinite(e.E_kin) && e.E_kin >= 0 && isfinite(e.E_pot), "energy");

        double R[9], pos[3], J[18];
        arm_pose(&model, q, uniform(&rng, 0.0, 1.0), R, pos);
        arm_body_jacobian(&model, q, 1.0, J);
        for (int i = 0; i < 18; i++) CHECK(isfinite(J[i]), "J not finite");
        arm_shape shape = arm_shape_of(&model, q);
        CHECK(shape.phi >= 0 && shape.theta >= -PI && shape.theta <= PI, "shape range");
    }
}

/* Several threads share one const model: their results equal a serial run's, bit for bit. */
enum { THREADS = 4, THREAD_STATES = 300 };

typedef struct {
    const arm_model *model;
    double qddot[THREAD_STATES][3];
} thread_job;

static void state_number(int n, double q[3], double qdot[3])
{
    for (int i = 0; i < 3; i++) {
        q[i] = 0.044 * sin(1.0 + n * 0.37 + i * 1.3) * sin(1.0 + n * 0.37 + i * 1.3);
        qdot[i] = cos(n * 0.11 + i);
    }
}

static void *thread_run(void *arg)
{
    thread_job *job = arg;
    const double tau[3] = {25.0, 0.0, 10.0};
    for (int n = 0; n < THREAD_STATES; n++) {
        double q[3], qdot[3];
        state_number(n, q, qdot);
        arm_qddot(job->model, q, qdot, tau, job->qddot[n]);
    }
    return NULL;
}

static void check_threads(void)
{
    arm_params p;
    arm_params_default(&p);
    p.in_water = 1;
    arm_model model;
    arm_model_init(&model, &p, NULL, 0);
    static thread_job serial, jobs[THREADS];
    serial.model = &model;
    thread_run(&serial);
    pthread_t threads[THREADS];
    for (int t = 0; t < THREADS; t++) {
        jobs[t].model = &model;
        CHECK(pthread_create(&threads[t], NULL, thread_run, &jobs[t]) == 0, "pthread_create");
    }
    for (int t = 0; t < THREADS; t++) {
        pthread_join(threads[t], NULL);
        CHECK(memcmp(jobs[t].qddot, serial.qddot, sizeof serial.qddot) == 0, "thread %d differs",
              t);
    }
}

int main(void)
{
    check_threads();
    check_validation();
    arm_params p;
    arm_params_default(&p);
    check_states(&p, 1);
    p.in_water = 1;
    p.added_mass = 1;
    check_states(&p, 2);
    p.kinematics = ARM_KINEMATICS_MSF;
    for (int order = 1; order <= ARM_MAX_MSF_ORDER; order += 5) {
        p.msf_order = order;
        check_states(&p, 3 + (unsigned long long)order);
    }
    arm_params_default(&p);
    p.limit_law = ARM_LIMIT_PAPER;
    p.n_quad = ARM_MAX_QUAD;
    p.l_min = -0.03;
    p.g_vec[0] = 9.81;
    check_states(&p, 99);
    p.n_quad = 4;
    check_states(&p, 100);

    /* models are values: a copy evaluates identically */
    arm_model a, b;
    arm_params_default(&p);
    arm_model_init(&a, &p, NULL, 0);
    memcpy(&b, &a, sizeof a);
    double q[3] = {0.01, 0.02, 0.03}, qdot[3] = {0.1, 0.2, -0.3}, tau[3] = {25, 0, 0};
    double x1[3], x2[3];
    arm_qddot(&a, q, qdot, tau, x1);
    arm_qddot(&b, q, qdot, tau, x2);
    CHECK(memcmp(x1, x2, sizeof x1) == 0, "copy differs");

    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    printf("arm core C tests: all checks passed\n");
    return 0;
}
