/*
 * fmu_host.c -- a minimal FMI 2.0 Co-Simulation master for Windows: loads an
 * FMU's binaries/win64 DLL with LoadLibrary and runs one scene the way
 * contarm.cosim.master does for a single unit (tests/test_fmu_win64.py builds
 * it with MinGW-w64 and runs it under Wine):
 *
 *   fmu_host.exe DLL GUID STOP STEP ITEM...
 *     p:r:VR:VALUE     a Real parameter      (set before initialisation)
 *     p:i:VR:VALUE     an Integer parameter
 *     p:b:VR:0|1       a Boolean parameter
 *     u:VR:T0:BEFORE:AFTER
 *                      a Real input: BEFORE for t < T0, AFTER from T0 on (a
 *                      constant: BEFORE = AFTER); set at each communication
 *                      point t_k = k STEP when its value changes
 *     y:VR             a Real output, printed at every communication point
 *
 * Prints "t y..." per communication point (%.17g), exit status 0, or a
 * message and 1 when a call fails (the FMU's log goes to stderr).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <windows.h>

#include "fmi2Functions.h"

enum { MAX_ITEMS = 64 };

typedef struct {
    char kind, type; /* 'p' (type r, i, b), 'u' or 'y' */
    fmi2ValueReference vr;
    double value, t0, before, after;
} item;

typedef struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2SetupExperimentTYPE *setup_experiment;
    fmi2EnterInitializationModeTYPE *enter_init;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2SetRealTYPE *set_real;
    fmi2SetIntegerTYPE *set_integer;
    fmi2SetBooleanTYPE *set_boolean;
    fmi2GetRealTYPE *get_real;
    fmi2DoStepTYPE *do_step;
    fmi2TerminateTYPE *terminate;
    fmi2FreeInstanceTYPE *free_instance;
} api;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    va_list ap;
    (void)env;
    fprintf(stderr, "[%s %d %s] ", name, (int)status, category);
    va_start(ap, message);
    vfprintf(stderr, message, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* GetProcAddress returns a generic function pointer; each is cast to its FMI type. */
static FARPROC symbol(HMODULE dll, const char *name)
{
    FARPROC f = GetProcAddress(dll, name);
    if (f == NULL) {
        fprintf(stderr, "fmu_host: %s is not exported\n", name);
        exit(1);
    }
    return f;
}

static void load(HMODULE dll, api *a)
{
    a->instantiate = (fmi2InstantiateTYPE *)(void (*)(void))symbol(dll, "fmi2Instantiate");
    a->setup_experiment =
        (fmi2SetupExperimentTYPE *)(void (*)(void))symbol(dll, "fmi2SetupExperiment");
    a->enter_init = (fmi2EnterInitializationModeTYPE *)(void (*)(void))symbol(
        dll, "fmi2EnterInitializationMode");
    a->exit_init =
        (fmi2ExitInitializationModeTYPE *)(void (*)(void))symbol(dll, "fmi2ExitInitializationMode");
    a->set_real = (fmi2SetRealTYPE *)(void (*)(void))symbol(dll, "fmi2SetReal");
    a->set_integer = (fmi2SetIntegerTYPE *)(void (*)(void))symbol(dll, "fmi2SetInteger");
    a->set_boolean = (fmi2SetBooleanTYPE *)(void (*)(void))symbol(dll, "fmi2SetBoolean");
    a->get_real = (fmi2GetRealTYPE *)(void (*)(void))symbol(dll, "fmi2GetReal");
    a->do_step = (fmi2DoStepTYPE *)(void (*)(void))symbol(dll, "fmi2DoStep");
    a->terminate = (fmi2TerminateTYPE *)(void (*)(void))symbol(dll, "fmi2Terminate");
    a->free_instance = (fmi2FreeInstanceTYPE *)(void (*)(void))symbol(dll, "fmi2FreeInstance");
}

static int parse_item(const char *s, item *it)
{
    unsigned vr;
    memset(it, 0, sizeof *it);
    it->kind = s[0];
    if (sscanf(s, "p:%c:%u:%lf", &it->type, &vr, &it->value) == 3 ||
        sscanf(s, "u:%u:%lf:%lf:%lf", &vr, &it->t0, &it->before, &it->after) == 4 ||
        sscanf(s, "y:%u", &vr) == 1) {
        it->vr = (fmi2ValueReference)vr;
        return 0;
    }
    fprintf(stderr, "fmu_host: cannot read the item '%s'\n", s);
    return -1;
}

static void check(fmi2Status st, const char *what)
{
    if (st > fmi2Warning) {
        fprintf(stderr, "fmu_host: %s returned status %d\n", what, (int)st);
        exit(1);
    }
}

static void set_parameters(const api *a, fmi2Component c, const item *items, int n)
{
    int k;
    for (k = 0; k < n; k++) {
        const item *it = &items[k];
        if (it->kind != 'p') continue;
        if (it->type == 'r') {
            check(a->set_real(c, &it->vr, 1, &it->value), "fmi2SetReal");
        } else if (it->type == 'i') {
            const fmi2Integer v = (fmi2Integer)it->value;
            check(a->set_integer(c, &it->vr, 1, &v), "fmi2SetInteger");
        } else {
            const fmi2Boolean v = it->value != 0.0 ? fmi2True : fmi2False;
            check(a->set_boolean(c, &it->vr, 1, &v), "fmi2SetBoolean");
        }
    }
}

/* Sets each input whose value at t differs from the one set last (as the master does). */
static void set_inputs(const api *a, fmi2Component c, item *items, int n, double t, int first)
{
    int k;
    for (k = 0; k < n; k++) {
        item *it = &items[k];
        double v;
        if (it->kind != 'u') continue;
        v = t >= it->t0 ? it->after : it->before;
        if (first || v != it->value) {
            it->value = v;
            check(a->set_real(c, &it->vr, 1, &v), "fmi2SetReal (input)");
        }
    }
}

static void print_outputs(const api *a, fmi2Component c, const item *items, int n, double t)
{
    int k;
    printf("%.17g", t);
    for (k = 0; k < n; k++) {
        fmi2Real v;
        if (items[k].kind != 'y') continue;
        check(a->get_real(c, &items[k].vr, 1, &v), "fmi2GetReal");
        printf(" %.17g", v);
    }
    putchar('\n');
}

int main(int argc, char **argv)
{
    const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    item items[MAX_ITEMS];
    int n = 0, k, steps;
    double stop, step;
    HMODULE dll;
    api a;
    fmi2Component c;
    if (argc < 5 || argc - 5 > MAX_ITEMS) {
        fprintf(stderr, "usage: fmu_host DLL GUID STOP STEP ITEM... (see fmu_host.c)\n");
        return 1;
    }
    stop = atof(argv[3]);
    step = atof(argv[4]);
    for (k = 5; k < argc; k++)
        if (parse_item(argv[k], &items[n++]) != 0) return 1;
    dll = LoadLibraryA(argv[1]);
    if (dll == NULL) {
        fprintf(stderr, "fmu_host: LoadLibrary(%s) failed: error %lu\n", argv[1],
                (unsigned long)GetLastError());
        return 1;
    }
    load(dll, &a);
    c = a.instantiate("host", fmi2CoSimulation, argv[2], NULL, &cb, fmi2False, fmi2False);
    if (c == NULL) {
        fprintf(stderr, "fmu_host: fmi2Instantiate failed\n");
        return 1;
    }
    check(a.setup_experiment(c, fmi2False, 0.0, 0.0, fmi2True, stop), "fmi2SetupExperiment");
    set_parameters(&a, c, items, n);
    check(a.enter_init(c), "fmi2EnterInitializationMode");
    set_inputs(&a, c, items, n, 0.0, 1);
    check(a.exit_init(c), "fmi2ExitInitializationMode");
    steps = (int)floor(stop / step + 0.5);
    for (k = 0; k < steps; k++) {
        const double t = k * step;
        set_inputs(&a, c, items, n, t, 0);
        print_outputs(&a, c, items, n, t);
        check(a.do_step(c, t, step, fmi2True), "fmi2DoStep");
    }
    set_inputs(&a, c, items, n, steps * step, 0);
    print_outputs(&a, c, items, n, steps * step);
    check(a.terminate(c), "fmi2Terminate");
    a.free_instance(c);
    FreeLibrary(dll);
    return 0;
}
