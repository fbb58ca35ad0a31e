"""The arm FMUs under AddressSanitizer (build/asan/ContinuumArm.fmu, ContinuumArm3.fmu).

- 1000 instantiate / initialise / step / get-set-state / free cycles from a small C
  host built with -fsanitize=address, with LeakSanitizer on: no error, no leak (both FMUs);
- the whole behaviour test file (tests/test_fmu_behaviour.py) and the three-section one
  (tests/test_fmu_arm3.py) in a subprocess with libasan preloaded into Python, against the
  sanitizer builds.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from fmu_host import ROOT, run_asan_host, run_pytest_under_asan
from support import build

ASAN_FMU = build.fmu("ContinuumArm", asan=True)
ASAN_FMU3 = build.fmu("ContinuumArm3", asan=True)

HOST_MAIN = r"""
static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env; (void)name; (void)category;
    if (status >= fmi2Error) fprintf(stderr, "log: %s\n", message);
}

int main(int argc, char **argv) {
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    const char *guid = argv[2];
    int cycles = atoi(argv[3]), i, k;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    if (argc < 4 || !lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 2; }
    LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance) LOAD(fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationMode) LOAD(fmi2ExitInitializationMode) LOAD(fmi2DoStep)
    LOAD(fmi2SetReal) LOAD(fmi2GetReal) LOAD(fmi2GetFMUstate) LOAD(fmi2SetFMUstate)
    LOAD(fmi2FreeFMUstate) LOAD(fmi2SerializedFMUstateSize) LOAD(fmi2SerializeFMUstate)
    LOAD(fmi2DeSerializeFMUstate) LOAD(fmi2Reset) LOAD(fmi2Terminate) LOAD(fmi2SetInteger)
    for (i = 0; i < cycles; i++) {
        fmi2Component c = fmi2Instantiate("cycle", fmi2CoSimulation, guid, "", &cb, 0, 0);
        fmi2ValueReference tau = 0, l1 = (fmi2ValueReference)atoi(argv[5]), solver = 0;
        fmi2Real f = 25.0, l = 0.0;
        fmi2FMUstate s = NULL, s2 = NULL;
        size_t n = 0;
        char *buf;
        fmi2Integer kind = i % 3;
        if (!c) { fprintf(stderr, "instantiate failed at %d\n", i); return 1; }
        if (i % 7 == 0) { fmi2FreeInstance(c); continue; } /* free right away */
        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        solver = (fmi2ValueReference)atoi(argv[4]);
        fmi2SetInteger(c, &solver, 1, &kind);
        fmi2EnterInitializationMode(c);
        if (fmi2ExitInitializationMode(c) != fmi2OK) return 1;
        fmi2SetReal(c, &tau, 1, &f);
        for (k = 0; k < 3; k++)
            if (fmi2DoStep(c, k * 1e-3, 1e-3, 1) != fmi2OK) return 1;
        fmi2GetFMUstate(c, &s);
        fmi2SerializedFMUstateSize(c, s, &n);
        buf = (char *)malloc(n);
        fmi2SerializeFMUstate(c, s, (fmi2Byte *)buf, n);
        fmi2DeSerializeFMUstate(c, (const fmi2Byte *)buf, n, &s2);
        free(buf);
        fmi2DoStep(c, 3e-3, 1e-3, 0);
        fmi2SetFMUstate(c, s2);
        fmi2DoStep(c, 3e-3, 1e-3, 0);
        fmi2FreeFMUstate(c, &s);
        fmi2FreeFMUstate(c, &s2);
        fmi2GetReal(c, &l1, 1, &l);
        if (i % 5 == 0) {
            fmi2Reset(c);
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
            fmi2EnterInitializationMode(c);
            fmi2ExitInitializationMode(c);
            fmi2DoStep(c, 0.0, 1e-3, 0);
        }
        fmi2Terminate(c);
        fmi2FreeInstance(c);
    }
    dlclose(lib);
    printf("cycles done\n");
    return 0;
}
"""


@pytest.fixture(scope="module", params=[ASAN_FMU, ASAN_FMU3], ids=lambda p: p.stem)
def asan_fmu(request) -> Path:
    path: Path = request.param
    if not path.exists():
        pytest.fail(f"{path} is missing: run scripts/build.sh (FMU_ASAN_VARIANTS=ON)")
    return path


def test_1000_instantiate_free_cycles_under_asan(asan_fmu, tmp_path):
    from fmpy import read_model_description
    md = read_model_description(str(asan_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    r = run_asan_host(asan_fmu, HOST_MAIN, tmp_path, "1000", str(vr["solver"]), str(vr["l[1]"]))
    assert r.returncode == 0, r.stderr[-4000:]
    assert "cycles done" in r.stdout
    assert "AddressSanitizer" not in r.stderr and "LeakSanitizer" not in r.stderr


@pytest.mark.slow
def test_behaviour_tests_pass_against_the_asan_build():
    r = run_pytest_under_asan({"CONTARM_FMU": str(ASAN_FMU), "CONTARM_ASAN": "1"},
                              str(ROOT / "tests" / "test_fmu_behaviour.py"))
    assert r.returncode == 0, (r.stdout[-4000:] + r.stderr[-4000:])
    assert "AddressSanitizer" not in r.stderr
    assert " passed" in r.stdout


@pytest.mark.slow
def test_three_section_tests_pass_against_the_asan_builds():
    r = run_pytest_under_asan({"CONTARM_FMU": str(ASAN_FMU), "CONTARM_FMU3": str(ASAN_FMU3),
                               "CONTARM_ASAN": "1"}, str(ROOT / "tests" / "test_fmu_arm3.py"))
    assert r.returncode == 0, (r.stdout[-4000:] + r.stderr[-4000:])
    assert "AddressSanitizer" not in r.stderr
    assert " passed" in r.stdout


@pytest.mark.slow
def test_model_exchange_tests_pass_against_the_asan_builds():
    """tests/test_fmu_me.py (the FMUs' model exchange: state machine, bad states and
    lengths, derivatives, events) and tests/test_fmu_me_states.py (FMI 2.0's table, states
    and parameters the model cannot evaluate, restored states that hold them) against the
    sanitizer builds of all three FMUs."""
    r = run_pytest_under_asan({"CONTARM_FMU": str(ASAN_FMU), "CONTARM_FMU3": str(ASAN_FMU3),
                               "CONTARM_PID_FMU": str(build.fmu("JointPID", asan=True)),
                               "CONTARM_ASAN": "1"},
                              str(ROOT / "tests" / "test_fmu_me.py"),
                              str(ROOT / "tests" / "test_fmu_me_states.py"))
    assert r.returncode == 0, (r.stdout[-4000:] + r.stderr[-4000:])
    assert "AddressSanitizer" not in r.stderr
    assert " passed" in r.stdout and " failed" not in r.stdout
