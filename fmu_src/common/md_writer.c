/* md_writer.c -- modelDescription.xml and the documentation's variable table
   from an FMU's variable table (md_writer.h). */
#include "md_writer.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* The project's version and its release date (ISO 8601, UTC), given by the
   build from pyproject.toml (cmake/fmu.cmake, fmu_generated). */
#if !defined(CONTARM_VERSION) || !defined(CONTARM_RELEASE_DATE)
#error "md_writer.c: build with -DCONTARM_VERSION=... -DCONTARM_RELEASE_DATE=..."
#endif
#define CONTARM_AUTHOR "The contarm developers"

/* The units any of our variables may use, as SI base-unit exponents. */
typedef struct {
    const char *name;
    int kg, m, s, rad;
} unit_def;

static const unit_def units[] = {
    {"m", 0, 1, 0, 0},      {"m/s", 0, 1, -1, 0},     {"m/s2", 0, 1, -2, 0},
    {"s", 0, 0, 1, 0},      {"rad", 0, 0, 0, 1},      {"kg", 1, 0, 0, 0},
    {"kg/m3", 1, -3, 0, 0}, {"N", 1, 1, -2, 0},       {"N/m", 1, 0, -2, 0},
    {"N.s/m", 1, 0, -1, 0}, {"N/(m.s)", 1, 0, -3, 0}, {"N.m/rad", 1, 2, -2, -1},
    {"J", 1, 2, -2, 0},     {"Hz", 0, 0, -1, 0},      {"m.s", 0, 1, 1, 0},
};
enum { N_UNITS = sizeof units / sizeof units[0] };

/* The display units tools offer (display value = factor * value): lengths in
   mm, angles in degrees. */
typedef struct {
    const char *unit, *name, *factor;
} display_unit;

static const display_unit display_units[] = {{"m", "mm", "1000"},
                                             {"rad", "deg", "57.295779513082323"}};
enum { N_DISPLAY_UNITS = sizeof display_units / sizeof display_units[0] };

/* The type of a Real with a quantity: Modelica's (Modelica.Units.SI). */
#define SI_TYPE_PREFIX "Modelica.Units.SI."

/* s with the XML special characters written as entities. */
static void escaped(FILE *f, const char *s)
{
    static const char special[] = "&<>\"";
    static const char *const entity[] = {"&amp;", "&lt;", "&gt;", "&quot;"};
    for (; *s; s++) {
        const char *hit = strchr(special, *s);
        if (hit != NULL)
            fputs(entity[hit - special], f);
        else
            fputc(*s, f);
    }
}

static const char *causality_name(fmu_causality c)
{
    return c == FMU_INPUT    ? "input"
           : c == FMU_OUTPUT ? "output"
           : c == FMU_LOCAL  ? "local"
                             : "parameter";
}

static const char *variability_name(fmu_variability v)
{
    return v == FMU_CONTINUOUS ? "continuous" : v == FMU_DISCRETE ? "discrete" : "fixed";
}

static void value_str(const fmu_var *x, double v, char *buf, size_t size)
{
    switch (fmu_var_type(x)) {
    case FMU_REAL:
        prow_format_real(v, buf, size);
        break;
    case FMU_INTEGER:
        snprintf(buf, size, "%d", (int)v);
        break;
    case FMU_BOOLEAN:
        snprintf(buf, size, "%s", v != 0 ? "true" : "false");
        break;
    }
}

int fmu_md_index(const fmu_md *md, fmi2ValueReference vr)
{
    return (int)(vr - md->vars->vars[0].vr) + 1;
}

void fmu_md_add_dep(const fmu_md *md, char *buf, size_t size, fmi2ValueReference vr)
{
    const size_t used = strlen(buf);
    if (used < size)
        snprintf(buf + used, size - used, "%s%d", used > 0 ? " " : "", fmu_md_index(md, vr));
}

void fmu_md_add_deps(const fmu_md *md, char *buf, size_t size, fmi2ValueReference vr, int count)
{
    int k;
    for (k = 0; k < count; k++) fmu_md_add_dep(md, buf, size, vr + (fmi2ValueReference)k);
}

/* The state whose derivative vr is (its value reference in *state), or 0. */
static int derivative_of(const fmu_md *md, fmi2ValueReference vr, fmi2ValueReference *state)
{
    int k;
    for (k = 0; k < md->n_state_rows; k++) {
        const fmu_md_states *r = &md->states[k];
        if (vr >= r->der && vr - r->der < (fmi2ValueReference)r->count) {
            *state = r->state + (vr - r->der);
            return 1;
        }
    }
    return 0;
}

/* 1 if vr is a continuous state or a state derivative of model exchange. */
static int state_or_derivative(const fmu_md *md, fmi2ValueReference vr)
{
    fmi2ValueReference state;
    int k;
    for (k = 0; k < md->n_state_rows; k++) {
        const fmu_md_states *r = &md->states[k];
        if (vr >= r->state && vr - r->state < (fmi2ValueReference)r->count) return 1;
    }
    return derivative_of(md, vr, &state);
}

static int unit_used(const fmu_md *md, const char *name)
{
    int k;
    for (k = 0; k < md->vars->n_vars; k++)
        if (strcmp(md->vars->vars[k].p.unit, name) == 0) return 1;
    return 0;
}

int fmu_md_check(const fmu_md *md)
{
    const fmu_var_table *t = md->vars;
    char msg[256];
    int k, u;
    for (k = 0; k < t->n_vars; k++) {
        const fmu_var *x = &t->vars[k];
        int found = x->p.unit[0] == '\0';
        for (u = 0; u < N_UNITS; u++)
            if (strcmp(units[u].name, x->p.unit) == 0) found = 1;
        if (!found) {
            fprintf(stderr, "unit '%s' of %s is not defined\n", x->p.unit, x->p.name);
            return -1;
        }
        if (prow_row_error(&x->p, msg, sizeof msg) != 0) {
            fprintf(stderr, "%s\n", msg);
            return -1;
        }
        if (k > 0 && x->vr != t->vars[k - 1].vr + (fmi2ValueReference)t->vars[k - 1].p.count) {
            fprintf(stderr, "%s: value references are not consecutive\n", x->p.name);
            return -1;
        }
    }
    return 0;
}

/* <SourceFiles> of an interface element: what an FMI 2.0 importer compiles, from
   sources/, to rebuild the binary (the list comes from the build: md_writer.h). */
static void write_source_files(FILE *f)
{
    const char *const *s = fmu_md_source_files;
    if (*s == NULL) return;
    fputs("    <SourceFiles>\n", f);
    for (; *s != NULL; s++) {
        fputs("      <File name=\"", f);
        escaped(f, *s);
        fputs("\"/>\n", f);
    }
    fputs("    </SourceFiles>\n", f);
}

/* generationDateAndTime: SOURCE_DATE_EPOCH (seconds since 1970, UTC) when
   the environment gives it, as reproducible builds ask; else the release date
   of the version, so that the same sources give the same file (the
   committed copy at the top of the repository is compared with fresh
   output). 0, or -1 with a message if SOURCE_DATE_EPOCH is not a time. */
static int generation_date(char *buf, size_t size)
{
    const char *epoch = getenv("SOURCE_DATE_EPOCH");
    char *end;
    long long secs;
    time_t t;
    struct tm *tm;
    if (epoch == NULL || epoch[0] == '\0') {
        snprintf(buf, size, "%s", CONTARM_RELEASE_DATE);
        return 0;
    }
    errno = 0;
    secs = strtoll(epoch, &end, 10);
    t = (time_t)secs;
    tm = errno == 0 && *end == '\0' && secs >= 0 && (long long)t == secs ? gmtime(&t) : NULL;
    if (tm == NULL || strftime(buf, size, "%Y-%m-%dT%H:%M:%SZ", tm) == 0) {
        fprintf(stderr, "SOURCE_DATE_EPOCH = '%s' is not a time in seconds since 1970\n", epoch);
        return -1;
    }
    return 0;
}

static int row_is_enum(const fmu_var *x)
{
    return x->p.type == PROW_ENUM;
}

/* The declared type of an Enumeration row: "<model>.<Field in CamelCase>"
   (limit_law -> ContinuumArm.LimitLaw). */
static void enum_type_name(const fmu_md *md, const fmu_var *x, char *buf, size_t size)
{
    const char *c;
    size_t used = (size_t)snprintf(buf, size, "%s.", md->model_name);
    int upper = 1;
    for (c = x->p.name; *c != '\0' && used + 1 < size; c++) {
        if (*c == '_') {
            upper = 1;
            continue;
        }
        buf[used++] = upper && *c >= 'a' && *c <= 'z' ? (char)(*c - 'a' + 'A') : *c;
        upper = 0;
    }
    if (used < size) buf[used] = '\0';
}

/* 1 if an earlier Real row has the quantity of row k: each SimpleType once. */
static int quantity_seen_before(const fmu_md *md, int k)
{
    const fmu_var *x = &md->vars->vars[k];
    int j;
    for (j = 0; j < k; j++) {
        const fmu_var *y = &md->vars->vars[j];
        if (y->p.type == PROW_REAL && strcmp(y->p.quantity, x->p.quantity) == 0) return 1;
    }
    return 0;
}

/* The display unit of a unit, NULL if it has none. */
static const display_unit *display_unit_of(const char *unit)
{
    int d;
    for (d = 0; d < N_DISPLAY_UNITS; d++)
        if (strcmp(display_units[d].unit, unit) == 0) return &display_units[d];
    return NULL;
}

/* <UnitDefinitions>: the units the variables use, in SI base units, with
   their display units. */
static void write_units(FILE *f, const fmu_md *md)
{
    int u;
    fputs("  <UnitDefinitions>\n", f);
    for (u = 0; u < N_UNITS; u++) {
        const display_unit *d = display_unit_of(units[u].name);
        if (!unit_used(md, units[u].name)) continue;
        fputs("    <Unit name=\"", f);
        escaped(f, units[u].name);
        fputs("\"><BaseUnit", f);
        if (units[u].kg) fprintf(f, " kg=\"%d\"", units[u].kg);
        if (units[u].m) fprintf(f, " m=\"%d\"", units[u].m);
        if (units[u].s) fprintf(f, " s=\"%d\"", units[u].s);
        if (units[u].rad) fprintf(f, " rad=\"%d\"", units[u].rad);
        fputs("/>", f);
        if (d != NULL) fprintf(f, "<DisplayUnit name=\"%s\" factor=\"%s\"/>", d->name, d->factor);
        fputs("</Unit>\n", f);
    }
    fputs("  </UnitDefinitions>\n", f);
}

/* Whether c may stand at position i of an identifier. */
static int ident_char(char c, size_t i)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9' && i > 0) ||
           c == '_';
}

/* "CVODE BDF" -> "CVODE_BDF": an enumeration item's name is an identifier
   (Modelica tools make literals of them); a label that is none becomes the
   item's description. */
static void write_item(FILE *f, int value, const char *label, size_t len)
{
    size_t i;
    int same = 1;
    fputs("        <Item name=\"", f);
    for (i = 0; i < len; i++) {
        same &= ident_char(label[i], i);
        fputc(ident_char(label[i], i) ? label[i] : '_', f);
    }
    fprintf(f, "\" value=\"%d\"", value);
    if (!same) {
        char text[128];
        snprintf(text, sizeof text, "%.*s", (int)len, label);
        fputs(" description=\"", f);
        escaped(f, text);
        fputc('"', f);
    }
    fputs("/>\n", f);
}

/* <TypeDefinitions>: one Real type per quantity, named as Modelica names it,
   with its SI unit and display unit; one Enumeration type per selector. */
static void write_types(FILE *f, const fmu_md *md)
{
    const fmu_var_table *t = md->vars;
    char name[128];
    int k, item;
    fputs("  <TypeDefinitions>\n", f);
    for (k = 0; k < t->n_vars; k++) {
        const fmu_var *x = &t->vars[k];
        if (x->p.type != PROW_REAL || x->p.quantity[0] == '\0' || quantity_seen_before(md, k))
            continue;
        fprintf(f, "    <SimpleType name=\"" SI_TYPE_PREFIX "%s\"><Real quantity=\"%s\"",
                x->p.quantity, x->p.quantity);
        if (x->p.unit[0] != '\0') {
            const display_unit *d = display_unit_of(x->p.unit);
            fprintf(f, " unit=\"%s\"", x->p.unit);
            if (d != NULL) fprintf(f, " displayUnit=\"%s\"", d->name);
        }
        fputs("/></SimpleType>\n", f);
    }
    for (k = 0; k < t->n_vars; k++) {
        const fmu_var *x = &t->vars[k];
        const char *s = x->p.items;
        if (!row_is_enum(x)) continue;
        enum_type_name(md, x, name, sizeof name);
        fprintf(f, "    <SimpleType name=\"%s\" description=\"", name);
        escaped(f, x->p.description);
        fputs("\">\n      <Enumeration>\n", f);
        for (item = 0; item < prow_enum_count(&x->p); item++) {
            const size_t len = strcspn(s, "|");
            write_item(f, (int)x->p.lo.value + item, s, len);
            s += len + (s[len] == '|');
        }
        fputs("      </Enumeration>\n    </SimpleType>\n", f);
    }
    fputs("  </TypeDefinitions>\n", f);
}

/* The categories every FMU logs the same way (fmu_common.c); an FMU
   describes the others (events, solver). */
static const char *const common_category_descriptions[FMU_LOG_N] = {
    [FMU_LOG_WARNING] = "messages of status fmi2Warning",
    [FMU_LOG_DISCARD] = "messages of status fmi2Discard (always passed on)",
    [FMU_LOG_ERROR] = "messages of status fmi2Error (always passed on)",
    [FMU_LOG_FATAL] = "messages of status fmi2Fatal (always passed on)",
    [FMU_LOG_CALLS] = "every FMI function call and its status",
};

static void write_header(FILE *f, const fmu_md *md)
{
    char step[32], stop[32], tol[32];
    int k;
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", f);
    fprintf(f, "<!-- Generated by %s. -->\n", md->generated_by);
    fprintf(f,
            "<fmiModelDescription\n  fmiVersion=\"2.0\"\n  modelName=\"%s\"\n  guid=\"%s\"\n"
            "  description=\"",
            md->model_name, md->guid);
    escaped(f, md->description);
    fprintf(f,
            "\"\n  author=\"" CONTARM_AUTHOR "\"\n  version=\"" CONTARM_VERSION "\"\n"
            "  copyright=\"Copyright (c) %.4s " CONTARM_AUTHOR "\"\n  license=\"",
            CONTARM_RELEASE_DATE);
    escaped(f, md->license);
    fprintf(f,
            "\"\n  generationTool=\"%s\"\n  generationDateAndTime=\"%s\"\n"
            "  variableNamingConvention=\"structured\"\n  numberOfEventIndicators=\"%d\">\n",
            md->generation_tool, md->generation_date,
            md->n_state_rows > 0 ? md->n_event_indicators : 0);
    if (md->n_state_rows > 0) {
        fprintf(f,
                "  <ModelExchange\n"
                "    modelIdentifier=\"%s\"\n"
                "    needsExecutionTool=\"false\"\n"
                "    completedIntegratorStepNotNeeded=\"true\"\n"
                "    canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
                "    canNotUseMemoryManagementFunctions=\"false\"\n"
                "    canGetAndSetFMUstate=\"false\"\n"
                "    canSerializeFMUstate=\"false\"\n"
                "    providesDirectionalDerivative=\"false\">\n",
                md->model_name);
        write_source_files(f); /* the same binary: the same sources */
        fputs("  </ModelExchange>\n", f);
    }
    fprintf(f,
            "  <CoSimulation\n"
            "    modelIdentifier=\"%s\"\n"
            "    needsExecutionTool=\"false\"\n"
            "    canHandleVariableCommunicationStepSize=\"true\"\n"
            "    canInterpolateInputs=\"%s\"\n"
            "    maxOutputDerivativeOrder=\"0\"\n"
            "    canRunAsynchronuously=\"false\"\n"
            "    canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
            "    canNotUseMemoryManagementFunctions=\"false\"\n"
            "    canGetAndSetFMUstate=\"true\"\n"
            "    canSerializeFMUstate=\"true\"\n"
            "    providesDirectionalDerivative=\"false\">\n",
            md->model_name, md->can_interpolate_inputs ? "true" : "false");
    write_source_files(f);
    fputs("  </CoSimulation>\n", f);
    write_units(f, md);
    write_types(f, md);
    fputs("  <LogCategories>\n", f);
    for (k = 0; k < FMU_LOG_N; k++) {
        fprintf(f, "    <Category name=\"%s\"", fmu_log_category_name((fmu_log_category)k));
        const char *d = md->category_descriptions != NULL ? md->category_descriptions[k] : NULL;
        if (d == NULL) d = common_category_descriptions[k];
        if (d != NULL) {
            fputs(" description=\"", f);
            escaped(f, d);
            fputc('"', f);
        }
        fputs("/>\n", f);
    }
    fputs("  </LogCategories>\n", f);
    prow_format_real(md->stop_time, stop, sizeof stop);
    prow_format_real(md->step_size, step, sizeof step);
    fprintf(f, "  <DefaultExperiment startTime=\"0\" stopTime=\"%s\"", stop);
    if (md->tolerance > 0) {
        prow_format_real(md->tolerance, tol, sizeof tol);
        fprintf(f, " tolerance=\"%s\"", tol);
    }
    fprintf(f, " stepSize=\"%s\"/>\n", step);
}

/* min and max: the bounds validation enforces (the row's lo and hi). FMI's
   min and max are inclusive: an exclusive bound GT(x) of a Real is written
   as min = x, and the strict check stays in the validation (an Integer's
   GT(x) is min = x + 1, exact). An enumeration's range is its items.
   nominal: where the FMU gives one (md->nominal). */
static void write_bounds(FILE *f, const fmu_md *md, const fmu_var *x, int elem)
{
    char buf[32];
    double nominal;
    if (x->p.type == PROW_BOOL || row_is_enum(x)) return;
    if (x->p.lo.kind != PROW_UNBOUNDED) {
        const double lo =
            x->p.lo.value + (x->p.type == PROW_INT && x->p.lo.kind == PROW_EXCLUSIVE ? 1.0 : 0.0);
        value_str(x, lo, buf, sizeof buf);
        fprintf(f, " min=\"%s\"", buf);
    }
    if (x->p.hi.kind != PROW_UNBOUNDED) {
        const double hi =
            x->p.hi.value - (x->p.type == PROW_INT && x->p.hi.kind == PROW_EXCLUSIVE ? 1.0 : 0.0);
        value_str(x, hi, buf, sizeof buf);
        fprintf(f, " max=\"%s\"", buf);
    }
    nominal = md->nominal != NULL && x->p.type == PROW_REAL ? md->nominal(md, x, elem) : 0.0;
    if (nominal > 0) /* a magnitude: six digits say all of it */
        fprintf(f, " nominal=\"%.6g\"", nominal);
}

static void write_variable(FILE *f, const fmu_md *md, const fmu_var *x, int elem)
{
    const fmi2ValueReference vr = x->vr + (fmi2ValueReference)elem;
    char name[64], start[64], type[128];
    fmu_var_name(x, elem, name, sizeof name);
    fprintf(f, "    <!-- %d -->\n", fmu_md_index(md, vr));
    fputs("    <ScalarVariable name=\"", f);
    escaped(f, name);
    fprintf(f, "\" valueReference=\"%u\" description=\"", (unsigned)vr);
    escaped(f, x->p.description);
    fprintf(f, "\"\n      causality=\"%s\" variability=\"%s\"", causality_name(x->causality),
            variability_name(x->variability));
    if (x->initial == FMU_INITIAL_EXACT) fputs(" initial=\"exact\"", f);
    if (x->initial == FMU_INITIAL_CALCULATED) fputs(" initial=\"calculated\"", f);
    if (row_is_enum(x)) {
        enum_type_name(md, x, type, sizeof type);
        fprintf(f, ">\n      <Enumeration declaredType=\"%s\"", type);
    } else {
        fmi2ValueReference state;
        fprintf(f, ">\n      <%s", fmu_type_name(fmu_var_type(x)));
        if (x->p.type == PROW_REAL && x->p.quantity[0] != '\0')
            fprintf(f, " declaredType=\"" SI_TYPE_PREFIX "%s\"", x->p.quantity);
        if (derivative_of(md, vr, &state))
            fprintf(f, " derivative=\"%d\"", fmu_md_index(md, state));
    }
    if (x->p.unit[0] != '\0') {
        fputs(" unit=\"", f);
        escaped(f, x->p.unit);
        fputc('"', f);
    }
    write_bounds(f, md, x, elem);
    if (x->initial != FMU_INITIAL_CALCULATED) {
        value_str(x, md->start[vr], start, sizeof start);
        fprintf(f, " start=\"%s\"", start);
    }
    fputs("/>\n    </ScalarVariable>\n", f);
}

static void write_unknowns(FILE *f, const fmu_md *md, int initial)
{
    const fmu_var_table *t = md->vars;
    char deps[1024];
    int k, i;
    for (k = 0; k < t->n_vars; k++) {
        const fmu_var *x = &t->vars[k];
        if (x->causality != FMU_OUTPUT && !(initial && x->causality == FMU_LOCAL)) continue;
        for (i = 0; i < x->p.count; i++) {
            const int index = fmu_md_index(md, x->vr + (fmi2ValueReference)i);
            /* InitialUnknowns: of the calculated locals only the model-exchange
               states and derivatives (FMI 2.0 section 2.2.8), not the statistics */
            if (x->causality == FMU_LOCAL &&
                !state_or_derivative(md, x->vr + (fmi2ValueReference)i))
                continue;
            deps[0] = '\0';
            if (md->deps(md, x, i, initial, deps, sizeof deps))
                fprintf(f, "      <Unknown index=\"%d\" dependencies=\"%s\"/>\n", index, deps);
            else
                fprintf(f, "      <Unknown index=\"%d\"/>\n", index);
        }
    }
}

static void write_derivatives(FILE *f, const fmu_md *md)
{
    char deps[1024];
    int k, i;
    fputs("    <Derivatives>\n", f);
    for (k = 0; k < md->n_state_rows; k++) {
        const fmu_md_states *r = &md->states[k];
        for (i = 0; i < r->count; i++) {
            const int index = fmu_md_index(md, r->der + (fmi2ValueReference)i);
            deps[0] = '\0';
            if (md->der_deps != NULL && md->der_deps(md, r, i, deps, sizeof deps))
                fprintf(f, "      <Unknown index=\"%d\" dependencies=\"%s\"/>\n", index, deps);
            else
                fprintf(f, "      <Unknown index=\"%d\"/>\n", index);
        }
    }
    fputs("    </Derivatives>\n", f);
}

void fmu_md_write_xml(FILE *f, const fmu_md *md)
{
    const fmu_var_table *t = md->vars;
    int k, i;
    write_header(f, md);
    fputs("  <ModelVariables>\n", f);
    for (k = 0; k < t->n_vars; k++)
        for (i = 0; i < t->vars[k].p.count; i++) write_variable(f, md, &t->vars[k], i);
    fputs("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n", f);
    write_unknowns(f, md, 0);
    fputs("    </Outputs>\n", f);
    if (md->n_state_rows > 0) write_derivatives(f, md);
    fputs("    <InitialUnknowns>\n", f);
    write_unknowns(f, md, 1);
    fputs("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n", f);
}

static void write_html_table(FILE *f, const fmu_md *md)
{
    const fmu_var_table *t = md->vars;
    char name[64], start[64], range[256];
    int k, i;
    fputs("<table>\n<tr><th>name</th><th>causality</th><th>type</th><th>unit</th>"
          "<th>start</th><th>range</th><th>meaning</th></tr>\n",
          f);
    for (k = 0; k < t->n_vars; k++) {
        const fmu_var *x = &t->vars[k];
        prow_range_text(&x->p, range, sizeof range);
        if (x->causality == FMU_OUTPUT) range[0] = '\0';
        for (i = 0; i < x->p.count; i++) {
            fmu_var_name(x, i, name, sizeof name);
            if (x->initial == FMU_INITIAL_CALCULATED)
                snprintf(start, sizeof start, "-");
            else
                value_str(x, md->start[x->vr + (fmi2ValueReference)i], start, sizeof start);
            fputs("<tr><td><code>", f);
            escaped(f, name);
            fprintf(f, "</code></td><td>%s</td><td>%s</td><td>", causality_name(x->causality),
                    fmu_type_name(fmu_var_type(x)));
            escaped(f, x->p.unit[0] ? x->p.unit : "1");
            fprintf(f, "</td><td>%s</td><td>", start);
            escaped(f, range);
            fputs("</td><td>", f);
            escaped(f, x->p.description);
            fputs("</td></tr>\n", f);
        }
    }
    fputs("</table>\n", f);
}

int fmu_md_write_html(FILE *out, const char *template_path, const fmu_md *md)
{
    char line[4096];
    FILE *in = fopen(template_path, "r");
    if (in == NULL) {
        perror(template_path);
        return -1;
    }
    while (fgets(line, sizeof line, in) != NULL) {
        if (strstr(line, "<!-- VARIABLES -->") != NULL)
            write_html_table(out, md);
        else
            fputs(line, out);
    }
    fclose(in);
    return 0;
}

int fmu_md_main(const fmu_md *md, int argc, char **argv)
{
    FILE *out;
    int rc = 0;
    if (argc == 3 && strcmp(argv[1], "xml") == 0) {
        char date[32];
        fmu_md dated = *md;
        if (fmu_md_check(md) != 0 || generation_date(date, sizeof date) != 0) return 1;
        dated.generation_date = date;
        out = fopen(argv[2], "w");
        if (out == NULL) {
            perror(argv[2]);
            return 1;
        }
        fmu_md_write_xml(out, &dated);
    } else if (argc == 4 && strcmp(argv[1], "html") == 0) {
        if (fmu_md_check(md) != 0) return 1;
        out = fopen(argv[3], "w");
        if (out == NULL) {
            perror(argv[3]);
            return 1;
        }
        rc = fmu_md_write_html(out, argv[2], md);
    } else {
        return 2;
    }
    if (fclose(out) != 0) rc = -1;
    return rc == 0 ? 0 : 1;
}
