/* pid_gen_md.c -- writes the JointPID modelDescription.xml from the variable
   table in pid_variables.h (run at build time: pid_gen_md OUTPUT.xml). */
#include <stdio.h>
#include <string.h>

#include "fmu_common.h"
#include "pid_variables.h"

#define STR_(x) #x
#define STR(x) STR_(x)

typedef struct {
    const char *name, *type, *causality, *variability, *initial, *start, *unit, *description;
    int vr;
} row;

#define PID_ROW(n, vr, ty, ca, va, in, st, un, de) {n, STR(ty), STR(ca), STR(va), in, st, un, de, vr},
static const row rows[] = {PID_VARIABLES(PID_ROW)};
#define N_ROWS ((int)(sizeof rows / sizeof rows[0]))

/* SI base-unit exponents of the units used: kg m s */
static const struct { const char *name; int kg, m, s; } units[] = {
    {"m", 0, 1, 0}, {"N", 1, 1, -2}, {"s", 0, 0, 1},
    {"N/m", 1, 0, -2}, {"N/(m.s)", 1, 0, -3}, {"N.s/m", 1, 0, -1},
};

static int index_of(const char *name) {
    int i;
    for (i = 0; i < N_ROWS; i++)
        if (strcmp(rows[i].name, name) == 0) return i + 1;
    return -1;
}

/* The <Unknown> of output u[k]: it depends on r[k] and y[k] (and, as an
   initial unknown, on every parameter). */
static void write_unknown(FILE *f, int k, int with_parameters) {
    char u[64], r[64], y[64];
    int i;
    snprintf(u, sizeof u, "u[%d]", k);
    snprintf(r, sizeof r, "r[%d]", k);
    snprintf(y, sizeof y, "y[%d]", k);
    fprintf(f, "      <Unknown index=\"%d\" dependencies=\"%d %d", index_of(u), index_of(r),
            index_of(y));
    if (with_parameters)
        for (i = 0; i < N_ROWS; i++)
            if (strcmp(rows[i].causality, "parameter") == 0) fprintf(f, " %d", i + 1);
    fprintf(f, "\"/>\n");
}

int main(int argc, char **argv) {
    FILE *f;
    int i, k;
    if (argc != 2) {
        fprintf(stderr, "usage: pid_gen_md OUTPUT.xml\n");
        return 2;
    }
    f = fopen(argv[1], "w");
    if (f == NULL) {
        perror(argv[1]);
        return 1;
    }
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    fprintf(f, "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"%s\" guid=\"%s\"\n",
            PID_MODEL_NAME, PID_GUID);
    fprintf(f, "  description=\"Three-channel sampled joint-space PID (MODEL.md sections 7 and 9)\"\n");
    fprintf(f, "  generationTool=\"contarm pid_gen_md\" variableNamingConvention=\"structured\"\n");
    fprintf(f, "  numberOfEventIndicators=\"0\">\n");
    fprintf(f, "  <CoSimulation modelIdentifier=\"%s\" canHandleVariableCommunicationStepSize=\"true\"\n"
               "    canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" canInterpolateInputs=\"false\"\n"
               "    canNotUseMemoryManagementFunctions=\"false\" providesDirectionalDerivative=\"false\"/>\n",
            PID_MODEL_NAME);
    fprintf(f, "  <UnitDefinitions>\n");
    for (i = 0; i < (int)(sizeof units / sizeof units[0]); i++) {
        fprintf(f, "    <Unit name=\"%s\"><BaseUnit", units[i].name);
        if (units[i].kg) fprintf(f, " kg=\"%d\"", units[i].kg);
        if (units[i].m) fprintf(f, " m=\"%d\"", units[i].m);
        if (units[i].s) fprintf(f, " s=\"%d\"", units[i].s);
        fprintf(f, "/></Unit>\n");
    }
    fprintf(f, "  </UnitDefinitions>\n");
    fprintf(f, "  <LogCategories>\n");
    for (k = 0; k < FMU_LOG_N; k++)
        fprintf(f, "    <Category name=\"%s\"/>\n", fmu_log_category_name((fmu_log_category)k));
    fprintf(f, "  </LogCategories>\n");
    fprintf(f, "  <DefaultExperiment startTime=\"0\" stopTime=\"1\" stepSize=\"1e-05\"/>\n");
    fprintf(f, "  <ModelVariables>\n");
    for (i = 0; i < N_ROWS; i++) {
        const row *r = &rows[i];
        fprintf(f, "    <!-- index %d -->\n", i + 1);
        fprintf(f, "    <ScalarVariable name=\"%s\" valueReference=\"%d\" causality=\"%s\" "
                   "variability=\"%s\"", r->name, r->vr, r->causality, r->variability);
        if (r->initial[0] != '\0') fprintf(f, " initial=\"%s\"", r->initial);
        fprintf(f, "\n      description=\"%s\">\n", r->description);
        fprintf(f, "      <%s", r->type);
        if (r->unit[0] != '\0') fprintf(f, " unit=\"%s\"", r->unit);
        if (r->start[0] != '\0') fprintf(f, " start=\"%s\"", r->start);
        fprintf(f, "/>\n    </ScalarVariable>\n");
    }
    fprintf(f, "  </ModelVariables>\n");
    fprintf(f, "  <ModelStructure>\n    <Outputs>\n");
    for (k = 1; k <= 3; k++) write_unknown(f, k, 0);
    fprintf(f, "    </Outputs>\n    <InitialUnknowns>\n");
    for (k = 1; k <= 3; k++) write_unknown(f, k, 1);
    fprintf(f, "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    if (fclose(f) != 0) {
        perror(argv[1]);
        return 1;
    }
    return 0;
}
