/*
 * modelica_link_host.c -- what a Modelica tool's generated code does with the
 * library's binary: include only Resources/Include/contarm_modelica.h, link
 * -lcontarm_modelica from Resources/Library/<platform> with the plain C
 * compiler (no link-time optimisation), call the entry points. tests/
 * test_modelica.py builds and runs it.
 *
 *   modelica_link_host p_1 .. p_NP q1 q2 q3 qdot1 qdot2 qdot3 tau1 tau2 tau3
 *
 * prints one line per entry point: its status, then its outputs (%.17g).
 */
#include <stdio.h>
#include <stdlib.h>

#include "contarm_modelica.h"

static void print(const char *name, int status, const double *y, int n)
{
    printf("%s %d", name, status);
    for (int i = 0; i < n; i++) printf(" %.17g", y[i]);
    putchar('\n');
}

int main(int argc, char **argv)
{
    double p[CONTARM_MO_NP], x[9], y[3];
    if (argc != 1 + CONTARM_MO_NP + 9) {
        fprintf(stderr, "usage: %s <%d packed parameters> q[3] qdot[3] tau[3]\n", argv[0],
                CONTARM_MO_NP);
        return 2;
    }
    for (int i = 0; i < CONTARM_MO_NP; i++) p[i] = strtod(argv[1 + i], NULL);
    for (int i = 0; i < 9; i++) x[i] = strtod(argv[1 + CONTARM_MO_NP + i], NULL);
    print("check", contarm_mo_check(p, CONTARM_MO_NP), y, 0);
    print("qddot", contarm_mo_qddot(p, CONTARM_MO_NP, x, x + 3, x + 6, y), y, 3);
    print("shape", contarm_mo_shape(p, CONTARM_MO_NP, x, y), y, 3);
    print("tip", contarm_mo_tip(p, CONTARM_MO_NP, x, y), y, 3);
    print("energy", contarm_mo_energy(p, CONTARM_MO_NP, x, x + 3, y), y, 2);
    return 0;
}
