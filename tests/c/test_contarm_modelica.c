/*
 * test_contarm_modelica.c -- the Modelica entry points (contarm_modelica.h)
 * called as a Modelica tool calls them: the packed parameter vector and
 * Integer sizes as int, inputs as const double *, outputs in arrays of
 * exactly the declared size (on the heap, so that AddressSanitizer sees a
 * write past them). Their results must equal the core's own functions bit
 * for bit, their failures must be the documented status with NaN outputs.
 * Exit status 0 means all passed.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "arm.h"
#include "contarm_modelica.h"

static int failures = 0;

#include "check.h"

/* p as the generated ArmParameters packs it: every element of every row in
   table order, as a double. */
static double *pack(const arm_params *p)
{
    double *v = malloc(CONTARM_MO_NP * sizeof *v);
    int k, i, n = 0;
    for (k = 0; k < ARM_PARAMS_NROWS; k++)
        for (i = 0; i < arm_params_rows[k].count; i++) v[n++] = prow_get(p, &arm_params_rows[k], i);
    CHECK(n == CONTARM_MO_NP, "the table has %d elements, the header says %d", n, CONTARM_MO_NP);
    return v;
}

static double *out(int n)
{
    double *y = malloc((size_t)n * sizeof *y);
    for (int i = 0; i < n; i++) y[i] = 12345.0; /* so that a missing write is seen */
    return y;
}

static int same(const double *a, const double *b, int n)
{
    return memcmp(a, b, (size_t)n * sizeof *a) == 0;
}

static int all_nan(const double *y, int n)
{
    for (int i = 0; i < n; i++)
        if (!isnan(y[i])) return 0;
    return 1;
}

/* The positions the Modelica side relies on (its packed vector is
   generated from the same rows, a Python test reads it). */
static void check_layout(void)
{
    arm_params p;
    arm_params_default(&p);
    p.g_vec[0] = 1.5;
    p.n_quad = 20;
    p.in_water = 1;
    double *v = pack(&p);
    CHECK(v[0] == p.L0, "packed[1] is not L0");
    CHECK(v[11] == 1.5 && v[13] == -9.81, "g_vec is not packed[12..14]");
    CHECK(v[14] == 1.0, "in_water is not packed[15]");
    CHECK(v[CONTARM_MO_NP - 1] == 20.0, "n_quad is not the last element");
    free(v);
}

static void check_against_core(const arm_params *params, unsigned long long seed)
{
    arm_model model;
    char msg[512];
    double *p = pack(params);
    CHECK(arm_model_init(&model, params, msg, sizeof msg) == 0, "init: %s", msg);
    CHECK(contarm_mo_check(p, CONTARM_MO_NP) == 0, "valid parameters refused");
    unsigned long long rng = seed;
    for (int n = 0; n < 200; n++) {
        double q[3], qdot[3], tau[3], want[3], R[9], tip[3];
        for (int i = 0; i < 3; i++) {
            q[i] = uniform(&rng, params->l_min - 0.02, params->l_max + 0.02);
            qdot[i] = uniform(&rng, -1.0, 1.0);
            tau[i] = uniform(&rng, -10.0, 50.0);
        }
        if (n % 10 == 0) q[1] = q[2] = q[0]; /* exactly straight: theta = 0 */
        double *a = out(3), *shape = out(3), *ptip = out(3), *energy = out(2);

        CHECK(contarm_mo_qddot(p, CONTARM_MO_NP, q, qdot, tau, a) == 0, "qddot status");
        CHECK(arm_qddot(&model, q, qdot, tau, want) == 0, "core qddot");
        CHECK(same(a, want, 3), "qddot differs from arm_qddot: %.17g vs %.17g", a[0], want[0]);

        CHECK(contarm_mo_shape(p, CONTARM_MO_NP, q, shape) == 0, "shape status");
        const arm_shape s = arm_shape_of(&model, q);
        CHECK(same(shape, (const double[]){s.s, s.phi, s.theta}, 3), "shape differs");

        CHECK(contarm_mo_tip(p, CONTARM_MO_NP, q, ptip) == 0, "tip status");
        arm_pose(&model, q, 1.0, R, tip);
        CHECK(same(ptip, tip, 3), "p_tip differs");

        CHECK(contarm_mo_energy(p, CONTARM_MO_NP, q, qdot, energy) == 0, "energy status");
        const arm_energy e = arm_energy_of(&model, q, qdot);
        CHECK(same(energy, (const double[]){e.E_kin, e.E_pot}, 2), "energy differs");

        /* a second call gives the same: nothing is remembered between calls */
        double again[3];
        contarm_mo_qddot(p, CONTARM_MO_NP, q, qdot, tau, again);
        CHECK(same(a, again, 3), "qddot not reproducible");
        free(a);
        free(shape);
        free(ptip);
        free(energy);
    }
    free(p);
}

/* What a failure reaches: a parameter or size problem every function, a bad
   q every function of q, a bad qdot those of qdot, a bad tau qddot alone. */
enum { QDDOT = 1, ENERGY = 2, SHAPE = 4, CHECK_FN = 8, ALL = 15 };

/* The entry points in `which` give status want and NaN outputs with p. */
static void check_failure(const double *p, int np, const double q[3], const double qdot[3],
                          const double tau[3], int want, int which, const char *what)
{
    double *a = out(3), *shape = out(3), *ptip = out(3), *energy = out(2);
    int rc;
    if (which & QDDOT)
        CHECK((rc = contarm_mo_qddot(p, np, q, qdot, tau, a)) == want && all_nan(a, 3),
              "%s: qddot status %d, want %d", what, rc, want);
    if (which & ENERGY)
        CHECK((rc = contarm_mo_energy(p, np, q, qdot, energy)) == want && all_nan(energy, 2),
              "%s: energy status %d, want %d", what, rc, want);
    if (which & SHAPE) {
        CHECK((rc = contarm_mo_shape(p, np, q, shape)) == want && all_nan(shape, 3),
              "%s: shape status %d, want %d", what, rc, want);
        CHECK((rc = contarm_mo_tip(p, np, q, ptip)) == want && all_nan(ptip, 3),
              "%s: tip status %d, want %d", what, rc, want);
    }
    if (which & CHECK_FN)
        CHECK((rc = contarm_mo_check(p, np)) == want, "%s: check status %d, want %d", what, rc,
              want);
    free(a);
    free(shape);
    free(ptip);
    free(energy);
}

static void check_failures(void)
{
    arm_params params;
    const double q[3] = {0.01, 0.02, 0.0}, qdot[3] = {0.1, 0.0, -0.1}, tau[3] = {5, 0, 0};
    arm_params_default(&params);
    double *p = pack(&params);

    check_failure(p, CONTARM_MO_NP - 1, q, qdot, tau, CONTARM_MO_BAD_SIZE, ALL, "np too small");
    check_failure(p, CONTARM_MO_NP + 1, q, qdot, tau, CONTARM_MO_BAD_SIZE, ALL, "np too large");

    /* one bad value per row kind: each counts once */
    const struct {
        int index;
        double value;
        const char *what;
    } bad[] = {
        {0, -1.0, "L0 < 0"},
        {1, NAN, "r NaN"},
        {9, -15.0, "d < 0"},
        {14, 0.5, "in_water 0.5"},
        {20, 2.0, "kinematics 2"},
        {21, 8.5, "msf_order 8.5"},
        {21, 1e300, "msf_order 1e300"},
        {23, 3.0, "n_quad 3"},
        {23, -1e300, "n_quad -1e300"},
        {2, 0.05, "l_min > l_max"},
        {2, -0.2, "L0 + l_min < 0"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        double *v = pack(&params);
        v[bad[k].index] = bad[k].value;
        check_failure(v, CONTARM_MO_NP, q, qdot, tau, 1, ALL, bad[k].what);
        free(v);
    }
    double *two = pack(&params);
    two[0] = -1.0;
    two[1] = -1.0;
    check_failure(two, CONTARM_MO_NP, q, qdot, tau, 2, ALL, "L0 and r < 0");
    free(two);

    /* states where the model ends, and a force that is not a number */
    const double crushed[3] = {-0.15, 0.0, 0.0}, nan_q[3] = {NAN, 0.0, 0.0};
    const double inf_qdot[3] = {0.0, INFINITY, 0.0}, nan_tau[3] = {NAN, 0.0, 0.0};
    check_failure(p, CONTARM_MO_NP, crushed, qdot, tau, CONTARM_MO_UNPHYSICAL,
                  QDDOT | ENERGY | SHAPE, "L0 + l = 0");
    check_failure(p, CONTARM_MO_NP, nan_q, qdot, tau, CONTARM_MO_UNPHYSICAL, QDDOT | ENERGY | SHAPE,
                  "q NaN");
    check_failure(p, CONTARM_MO_NP, q, inf_qdot, tau, CONTARM_MO_UNPHYSICAL, QDDOT | ENERGY,
                  "qdot inf");
    check_failure(p, CONTARM_MO_NP, q, qdot, nan_tau, CONTARM_MO_NO_RESULT, QDDOT, "tau NaN");
    free(p);
}

int main(void)
{
    arm_params p;
    check_layout();

    arm_params_default(&p);
    check_against_core(&p, 1);

    p.d = 15.0; /* the Fig. 5 and Fig. 7 scenes */
    p.in_water = 1;
    check_against_core(&p, 2);

    p.added_mass = 1;
    p.kinematics = ARM_KINEMATICS_MSF;
    p.msf_order = 6;
    p.limit_law = ARM_LIMIT_PAPER;
    p.n_quad = 7;
    p.g_vec[0] = 3.0;
    check_against_core(&p, 3);

    check_failures();
    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    puts("all checks passed");
    return 0;
}
