"""The JointPID FMU under AddressSanitizer (build/asan/JointPID.fmu): 1000 instantiate /
initialise / step / state / free cycles from a C host with LeakSanitizer on, and the PID test
files in a subprocess with libasan preloaded, against the sanitizer build."""
from __future__ import annotations

from pathlib import Path

import pytest

from fmu_host import ROOT, run_asan_host, run_pytest_under_asan
from support import build

ASAN_FMU = build.fmu("JointPID", asan=True)
pytestmark = pytest.mark.skipif(not ASAN_FMU.is_file(),
                                reason="build the sanitizer FMUs first: bash scripts/build.sh")

HOST_MAIN = r"""
static int errors = 0;
static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env; (void)name; (void)category; (void)message;
    if (status >= fmi2Error) errors++;
}

int main(int argc, char **argv) {
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    const char *guid = argv[2];
    int cycles = atoi(argv[3]), i, k, expected = 0;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 2; }
    LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance) LOAD(fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationMode) LOAD(fmi2ExitInitializationMode) LOAD(fmi2DoStep)
    LOAD(fmi2SetReal) LOAD(fmi2GetReal) LOAD(fmi2GetFMUstate) LOAD(fmi2SetFMUstate)
    LOAD(fmi2FreeFMUstate) LOAD(fmi2SerializedFMUstateSize) LOAD(fmi2SerializeFMUstate)
    LOAD(fmi2DeSerializeFMUstate) LOAD(fmi2Reset) LOAD(fmi2Terminate)
    for (i = 0; i < cycles; i++) {
        fmi2Component c = fmi2Instantiate("cycle", fmi2CoSimulation, guid, "", &cb, 0, 0);
        fmi2ValueReference in[6] = {1, 2, 3, 4, 5, 6}, out[3] = {7, 8, 9}, tf = 15;
        fmi2Real v[6] = {0.031, 0.0, 0.0, 0.0, 0.0, 0.0}, u[3], t = 0.0, h = 1e-5;
        fmi2Real tfv = (i % 2) ? 1e-3 : 0.0, nan = NAN;
        fmi2FMUstate s = NULL, s2 = NULL;
        size_t n = 0;
        char *buf;
        if (!c) { fprintf(stderr, "instantiate failed at %d\n", i); return 1; }
        if (i % 7 == 0) { fmi2FreeInstance(c); continue; }
        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        fmi2SetReal(c, &tf, 1, &tfv);
        fmi2EnterInitializationMode(c);
        if (fmi2ExitInitializationMode(c) != fmi2OK) { fprintf(stderr, "init\n"); return 1; }
        for (k = 0; k < 50; k++) {
            v[3] = 0.0005 * k;
            fmi2SetReal(c, in, 6, v);
            fmi2GetReal(c, out, 3, u);
            if (k == 20) fmi2GetFMUstate(c, &s);
            if (fmi2DoStep(c, t, h, fmi2True) != fmi2OK) { fprintf(stderr, "step\n"); return 1; }
            t += h;
        }
        fmi2SerializedFMUstateSize(c, s, &n);
        buf = (char *)malloc(n);
        fmi2SerializeFMUstate(c, s, buf, n);
        fmi2DeSerializeFMUstate(c, buf, n, &s2);
        fmi2SetFMUstate(c, s2);
        free(buf);
        fmi2FreeFMUstate(c, &s);
        fmi2FreeFMUstate(c, &s2);
        if (i % 5 == 0) {                       /* a bad input: fmi2Error, logged */
            if (fmi2SetReal(c, in, 1, &nan) != fmi2Error) { fprintf(stderr, "nan\n"); return 1; }
            expected++;
            fmi2Reset(c);
        } else {
            fmi2Terminate(c);
        }
        fmi2FreeInstance(c);
    }
    if (errors != expected) { fprintf(stderr, "errors %d != %d\n", errors, expected); return 1; }
    printf("cycles done\n");
    dlclose(lib);
    return 0;
}
"""


def test_thousand_cycles_without_errors_or_leaks(tmp_path: Path) -> None:
    r = run_asan_host(ASAN_FMU, HOST_MAIN, tmp_path, "1000")
    assert r.returncode == 0, r.stderr[-4000:]
    assert "cycles done" in r.stdout
    assert "AddressSanitizer" not in r.stderr and "LeakSanitizer" not in r.stderr


def test_pid_tests_pass_against_the_asan_build() -> None:
    r = run_pytest_under_asan({"CONTARM_PID_FMU": str(ASAN_FMU)}, "-k", "not exports",
                              str(ROOT / "tests" / "test_pid_law.py"),
                              str(ROOT / "tests" / "test_pid_fmu.py"))
    assert r.returncode == 0, (r.stdout[-4000:] + r.stderr[-4000:])
    assert "AddressSanitizer" not in r.stderr
    assert " passed" in r.stdout
