"""Property-based fuzzing of the FMUs through the FMI 2.0 Co-Simulation API (docs/fmu.md).

Hypothesis generates call sequences over every fmi2 function (tests/fuzz_strategies.py):
instantiate with good and bad arguments, setup, initialisation, Set/Get of every type with
valid and invalid value references and extreme values, steps with good and bad
communication points and step sizes, Get/Set/Free/Serialize/DeSerialize of FMU states
with random corruption, Reset, Terminate, FreeInstance, SetDebugLogging, the status and
derivative functions, and the Model Exchange functions on a Co-Simulation instance; and
Model Exchange sequences (fuzz_strategies.MeOps: an importer's solver, event iterations,
model-exchange calls in every state, wrong lengths, states the model cannot evaluate),
checked against FMI 2.0's model-exchange table (fuzz_model.STATE_TABLES). Each
sequence runs in a worker process (tests/fuzz_worker.py, reused, restarted when it dies),
so that a crash or a hang is a failure that Hypothesis shrinks to a minimal sequence.
The recorded calls must satisfy the invariants of tests/fuzz_model.py: the FMI 2.0
state machine, no NaN/Inf with OK, every Error/Discard logged, u within its bounds and
equal to the law's twin, L0 + l > 0, and more.

Budgets: the Hypothesis profile (tests/conftest.py) sets them. "ci" (the default) takes
about a minute for both FMUs and their AddressSanitizer builds, deterministic;
"long" (scripts/fuzz.sh, or --hypothesis-profile=long) is random and much longer, and
scripts/fuzz.sh writes its summary to docs/results/fuzz.md.

Known defects: fuzz_model.OPEN lists the defects of fuzz_model.DEFECTS not fixed yet.
The fuzz tests tolerate them (and count them); test_known_defect reproduces each one
deterministically and is xfail(strict) while it is open. When a fix lands, remove its id
from OPEN: its test then must pass, and the fuzzer stops tolerating it.
"""
from __future__ import annotations

import collections
import functools
import json
import math
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzz_model import DEFECTS, OPEN, Violation, check, untolerated
from fuzz_runner import FMU, Stats, Worker, fmu_path, load_fmu
from fuzz_strategies import MeOps, Ops

PID, ARM, ARM3 = "JointPID", "ContinuumArm", "ContinuumArm3"
HANG_BOUND = 20.0          # seconds per sequence (x4 under AddressSanitizer)
MAX_OPS = 30
BUDGET = settings().max_examples        # of the active profile
WORKDIR = Path(tempfile.gettempdir()) / f"contarm-fuzz-{os.getpid()}"   # the extracted binaries
WORKERS: dict[tuple[str, bool], Worker] = {}
TOLERATED: dict[str, collections.Counter[str]] = collections.defaultdict(collections.Counter)
FAILURES: list[str] = []


class KnownDefect(Exception):
    """A targeted sequence showed the defect it was written for (and nothing else)."""


def fmu(name: str, asan: bool = False) -> FMU:
    return _fmu(name, asan)


@functools.cache
def _fmu(name: str, asan: bool) -> FMU:
    path = fmu_path(name, asan)
    if not path.is_file():
        pytest.fail(f"{path} is missing: run scripts/build.sh")
    return load_fmu(path, WORKDIR)


def worker(name: str, asan: bool = False) -> Worker:
    if (name, asan) not in WORKERS:
        WORKERS[(name, asan)] = Worker(fmu(name, asan), asan=asan)
    return WORKERS[(name, asan)]


@pytest.fixture(scope="module", autouse=True)
def _workers() -> Any:
    yield
    for w in WORKERS.values():
        w.close()
    if os.environ.get("CONTARM_FUZZ_STATS"):
        write_stats(Path(os.environ["CONTARM_FUZZ_STATS"]))
    shutil.rmtree(WORKDIR, ignore_errors=True)


def write_stats(path: Path) -> None:
    """The counts of every worker, for scripts/fuzz.sh's summary."""
    out: dict[str, Any] = {"examples": BUDGET, "failures": FAILURES, "fmus": {}}
    for (name, asan), w in WORKERS.items():
        s: Stats = w.stats
        out["fmus"][name + (" (ASan)" if asan else "")] = {
            "sequences": s.sequences, "calls": s.calls, "crashes": s.crashes,
            "hangs": s.hangs, "seconds": round(s.seconds, 1), "restarts": w.restarts,
            "statuses": {fn: dict(c) for fn, c in sorted(s.statuses.items())},
            "tolerated": dict(TOLERATED[name + (" (ASan)" if asan else "")])}
    path.write_text(json.dumps(out, indent=1))


def describe(ops: list[list[Any]], calls: list[dict[str, Any]], bad: list[Violation]) -> str:
    """The violations, and the calls up to the first one."""
    upto = bad[0].call
    lines = [str(v) for v in bad] + ["calls:"]
    for i, c in enumerate(calls[:upto + 1]):
        extra = {k: c[k] for k in ("t", "h", "vrs", "vals", "out", "slot") if k in c}
        lines.append(f"  {i} {c['fn']} -> {c['st']} {extra} {c['log'][:3]}")
    return "\n".join(lines)


def run(name: str, ops: list[list[Any]], asan: bool = False,
        tolerate: frozenset[str] = OPEN) -> list[Violation]:
    """Runs ops; fails on a crash or hang; returns the untolerated violations."""
    w = worker(name, asan)
    out = w.run(ops, HANG_BOUND * (4 if asan else 1))
    label = name + (" (ASan)" if asan else "")
    if out.crashed or out.hung:
        FAILURES.append(f"{label}: {'hang' if out.hung else 'crash'}: {json.dumps(ops)}")
        pytest.fail(f"{'hang' if out.hung else 'crash'} of {label}: {out.detail}")
    assert out.calls is not None
    violations = check(w.fmu, ops, out.calls, tolerate)
    for v in violations:
        if v.defect in tolerate:
            TOLERATED[label][v.defect] += 1
    bad = untolerated(violations, tolerate)
    if bad:
        FAILURES.append(f"{label}: {bad[0]}: {json.dumps(ops)}")
    assert not bad, describe(ops, out.calls, bad)
    return violations


def budget(fraction: float) -> settings:
    return settings(max_examples=max(1, int(BUDGET * fraction)), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.filter_too_much])


def sequences(name: str, asan: bool = False) -> st.SearchStrategy[list[list[Any]]]:
    return st.deferred(lambda: Ops(fmu(name, asan)).sequences(MAX_OPS))


def me_sequences(name: str, asan: bool = False) -> st.SearchStrategy[list[list[Any]]]:
    return st.deferred(lambda: MeOps(fmu(name, asan)).sequences(MAX_OPS))


# ---- the fuzzers ----

@budget(0.8)
@given(sequences(PID))
def test_fuzz_jointpid(ops: list[list[Any]]) -> None:
    run(PID, ops)


@budget(0.8)
@given(sequences(ARM))
def test_fuzz_continuum_arm(ops: list[list[Any]]) -> None:
    run(ARM, ops)


@budget(0.25)
@given(sequences(ARM3))
def test_fuzz_continuum_arm3(ops: list[list[Any]]) -> None:
    run(ARM3, ops)


@budget(0.4)
@given(sequences(PID, asan=True))
def test_fuzz_jointpid_asan(ops: list[list[Any]]) -> None:
    run(PID, ops, asan=True)


@budget(0.4)
@given(sequences(ARM, asan=True))
def test_fuzz_continuum_arm_asan(ops: list[list[Any]]) -> None:
    run(ARM, ops, asan=True)


# Model Exchange: the FMI 2.0 table of section 3.2.3 (fuzz_model.ALLOWED_ME), a fifth of
# each FMU's budget (the co-simulation fuzzers above gave it up)

@budget(0.2)
@given(me_sequences(PID))
def test_fuzz_jointpid_me(ops: list[list[Any]]) -> None:
    run(PID, ops)


@budget(0.2)
@given(me_sequences(ARM))
def test_fuzz_continuum_arm_me(ops: list[list[Any]]) -> None:
    run(ARM, ops)


@budget(0.05)
@given(me_sequences(ARM3))
def test_fuzz_continuum_arm3_me(ops: list[list[Any]]) -> None:
    run(ARM3, ops)


@budget(0.1)
@given(me_sequences(PID, asan=True))
def test_fuzz_jointpid_me_asan(ops: list[list[Any]]) -> None:
    run(PID, ops, asan=True)


@budget(0.1)
@given(me_sequences(ARM, asan=True))
def test_fuzz_continuum_arm_me_asan(ops: list[list[Any]]) -> None:
    run(ARM, ops, asan=True)


# ---- each known defect, deterministically ----

INIT: list[list[Any]] = [["setup", False, 0.0, 0.0, False, 0.0], ["enter"], ["exit"]]
STEP: list[Any] = ["step", "cur", 0.0, 1e-3, False]
NAN, INF = math.nan, math.inf

# Byte offsets of fields in the serialised FMU states (fmu_src/common/fmu_state.h's header
# of 20 bytes, then the FMI state word, the time and the value of every variable indexed by
# value reference; fmu_src/pid/pid_state.c, fmu_src/arm_fmu/state.c). test_state_layouts
# checks them against real states.
HEADER = 20
# ContinuumArm: l[1] of the integrator's saved state (after v[VR_COUNT]: 648 bytes before the
# three p_end outputs were appended to the variables)
INTEGRATOR_L1 = {ARM: 648 + 8 * 3}


def offset(name: str, field: str) -> int:
    if field == "state":
        return HEADER
    if field == "time":
        return HEADER + 4
    if field == "integrator l[1]":
        return INTEGRATOR_L1[name]
    return HEADER + 12 + 8 * fmu(name).var(field).vr


def restored(field: str, value: float | int, *after: list[Any]) -> list[list[Any]]:
    """Initialised, one step, the state saved, serialised, corrupted (field = value),
    restored; then after."""
    return [["instantiate", "cs", False], *INIT, STEP, ["getstate", 0, False],
            ["serialize", 0, 0, 0], ["deserialize", 0, 1, [["field", field, value]], 0, False],
            ["setstate", 1], *after]


def logged(*ops: list[Any]) -> list[list[Any]]:
    return [["instantiate", "cs", True], *ops]


# (defect, FMU, label, ops); value references may be given by name
CASES: list[tuple[str, str, str, list[list[Any]]]] = [
    ("D1", PID, "state-word-0", restored("state", 0, ["reset"])),
    ("D1", PID, "state-word-64", restored("state", 64, ["reset"])),
    ("D1", PID, "state-word-min", restored("state", -2**31, ["reset"])),
    ("D1", PID, "state-word-all-bits", restored("state", -1, STEP, INIT[0])),
    ("D1", PID, "u_max-minus-inf", restored("u_max", -INF, ["get", "r", ["u[1]"]])),
    ("D2", ARM, "tau_e-1e300", logged(*INIT, ["set", "r", ["tau_e[1]"], [1e300]], STEP, STEP)),
    ("D2", ARM, "g_vec-1e300", logged(["set", "r", ["g_vec[2]"], [1e300]], *INIT, STEP, STEP)),
    ("D2", ARM, "h_max-subnormal", logged(["set", "r", ["h_max"], [5e-324]], *INIT, STEP, STEP)),
    ("D3", ARM, "l_start-1e300", [["instantiate", "cs", False],
                                  ["set", "r", ["l_start[1]"], [1e300]], *INIT,
                                  ["get", "r", ["l[1]", "p_tip[3]"]]]),
    ("D4", PID, "T_f-subnormal", [["instantiate", "cs", False], ["set", "r", ["T_f"], [1e-310]],
                                  *INIT, STEP, STEP, ["get", "r", ["u[1]"]]]),
    ("D4", PID, "integral-latched", [["instantiate", "cs", False], *INIT,
                                     ["set", "r", ["r[1]", "y[1]"], [1e308, -1e308]], STEP, STEP,
                                     ["set", "r", ["r[1]", "y[1]"], [0.01, 0.0]], STEP,
                                     ["get", "r", ["u[1]"]]]),
    ("D5", ARM, "time-nan", restored("time", NAN, ["status", "real", 2])),
    ("D5", ARM, "tau_e-nan", restored("tau_e[1]", NAN, ["get", "r", ["tau_e[1]"]])),
    ("D5", ARM, "l-minus-1", restored("integrator l[1]", -1.0, ["get", "r", ["L0", "l[1]"]])),
    ("D6", PID, "step-after-illegal-call", [["instantiate", "cs", False], *INIT, ["enter"],
                                            STEP]),
    ("D6", ARM, "step-after-illegal-call", [["instantiate", "cs", False], *INIT, ["enter"],
                                            STEP]),
    ("D6", PID, "set-after-illegal-call", [["instantiate", "cs", False], ["exit"],
                                           ["set", "r", ["Kp"], [1.0]]]),
    ("D7", ARM, "l_start-below-L0", [["instantiate", "cs", False],
                                     ["set", "r", ["l_start[1]"], [-0.2]], *INIT, STEP]),
    ("F1", ARM, "L0-subnormal", [["instantiate", "cs", False], ["set", "r", ["L0"], [5e-324]],
                                 *INIT, STEP, ["get", "r", ["l[1]"]]]),
    # 300 kN compressing each actuator: the steps return OK at l = -0.3 m, L0 = 0.15 m
    ("F1", ARM, "crushed-by-tau_e", [["instantiate", "cs", False], *INIT,
                                     ["set", "r", ["tau_e[1]", "tau_e[2]", "tau_e[3]"],
                                      [-3e5, -3e5, -3e5]], ["step", "cur", 0.0, 0.01, False],
                                     ["get", "r", ["l[1]"]]]),
]


def resolve(f: FMU, ops: list[list[Any]]) -> list[list[Any]]:
    """ops with variable names in get/set replaced by value references, and field edits
    of deserialize by the i32 or f64 edit at the field's offset."""
    def vr(x: Any) -> Any:
        return f.var(x).vr if isinstance(x, str) else x

    def edit(e: list[Any]) -> list[Any]:
        if e[0] != "field":
            return e
        return ["i32" if e[1] == "state" else "f64", offset(f.name, e[1]) // 4, e[2]]
    out = []
    for op in ops:
        if op[0] in ("get", "set"):
            op = [op[0], op[1], [vr(x) for x in op[2]], *op[3:]]
        elif op[0] == "deserialize":
            op = [*op[:3], [edit(e) for e in op[3]], *op[4:]]
        out.append(op)
    return out


def case(defect: str, name: str, label: str, ops: list[list[Any]]) -> Any:
    marks = [pytest.mark.xfail(raises=KnownDefect, strict=True,
                               reason=f"{defect}: {DEFECTS[defect]}")] if defect in OPEN else []
    return pytest.param(defect, name, ops, id=f"{defect}-{name}-{label}", marks=marks)


@pytest.mark.parametrize("defect,name,ops", [case(*c) for c in CASES])
def test_known_defect(defect: str, name: str, ops: list[list[Any]]) -> None:
    """The sequence satisfies every invariant; while the defect is open it must violate
    them, and only as that defect (then KnownDefect, the expected failure)."""
    ops = resolve(fmu(name), ops)
    out = worker(name).run(ops, HANG_BOUND)
    assert out.calls is not None, out.detail
    tolerate = OPEN - {defect}
    bad = untolerated(check(fmu(name), ops, out.calls, tolerate), tolerate)
    if defect in OPEN and bad and all(v.defect == defect for v in bad):
        raise KnownDefect(describe(ops, out.calls, bad))
    assert not bad, describe(ops, out.calls, bad)


@pytest.mark.parametrize("name", [PID, ARM])
def test_state_layouts(name: str) -> None:
    """offset() finds the fields it names in a real state (so that the D1 and D5 cases
    corrupt what they say)."""
    import struct
    f = fmu(name)
    mark = {PID: "u_max", ARM: "l_start[2]"}[name]      # a fixed parameter, set to 0.0123
    ops = resolve(f, [["instantiate", "cs", False], ["set", "r", [mark], [0.0123]],
                      ["setup", False, 0.0, 0.25, False, 0.0], ["enter"], ["exit"], STEP,
                      ["get", "r", ["l[1]"] if name == ARM else []],
                      ["getstate", 0, False], ["serialize", 0, 0, 0], ["peek", 0]])
    calls = worker(name).run(ops, HANG_BOUND).calls
    assert calls is not None
    blob = bytes.fromhex(calls[[c["fn"] for c in calls].index("peek")]["out"][0])

    def f64(field: str) -> float:
        return struct.unpack_from("<d", blob, offset(name, field))[0]
    assert struct.unpack_from("<i", blob, offset(name, "state"))[0] == 4     # stepComplete
    assert f64("time") == 0.25 + 1e-3
    assert f64(mark) == 0.0123
    if name == ARM:
        got_l = next(c for c in calls if c["fn"] == "fmi2GetReal" and c["vrs"])["out"][0]
        assert f64("integrator l[1]") == got_l and got_l != 0.0


# ---- the harness itself ----

def test_worker_reports_crash_and_hang_and_restarts() -> None:
    w = worker(PID)
    crashed = w.run([["__abort__"]], HANG_BOUND)
    assert crashed.crashed and not crashed.hung and "exit code -6" in crashed.detail
    hung = w.run([["__sleep__", 30]], 0.5)
    assert hung.hung and not hung.crashed
    again = w.run([["platform"]], HANG_BOUND)
    assert again.calls is not None and [c["out"] for c in again.calls] == [["default"], ["2.0"]]


@pytest.mark.parametrize("name", [PID, ARM])
def test_clean_simulation_has_no_violation(name: str) -> None:
    """A careful host's run (inputs, steps, outputs, a state round trip) satisfies every
    invariant, none tolerated; for the PID the twin comparison is exercised with u
    strictly inside its bounds."""
    f = fmu(name)
    inputs = {PID: (["r[1]", "y[1]", "r[2]"], [0.001, 0.0002, 0.0005]),
              ARM: (["tau_e[1]", "tau_e[2]"], [12.0, 3.0])}[name]
    outs = [v.name for v in f.variables if v.causality == "output" and v.type == "r"]
    ops = resolve(f, [["instantiate", "cs", True], *INIT, ["set", "r", *inputs],
                      *[STEP] * 5, ["get", "r", outs], ["getstate", 0, False],
                      ["serialize", 0, 0, 0], ["deserialize", 0, 1, [], 0, False],
                      *[STEP] * 3, ["get", "r", outs], ["setstate", 1], *[STEP] * 3,
                      ["get", "r", outs], ["status", "real", 2], ["terminate"],
                      ["get", "r", outs], ["reset"], *INIT, STEP])
    out = worker(name).run(ops, HANG_BOUND)
    assert out.calls is not None
    assert check(f, ops, out.calls, frozenset()) == []
    assert all(c["st"] in (0, None) for c in out.calls), [c for c in out.calls if c["st"]]
    if name == PID:
        u = [c["out"][outs.index("u[1]")] for c in out.calls if c["fn"] == "fmi2GetReal"]
        assert all(0.0 < x < 50.0 for x in u[:3]), u
        # the restored run repeats the three steps after the save exactly
        assert u[1] == u[2]


def record(fn: str, st: int | None, log: list[Any] | None = None, **info: Any) -> dict[str, Any]:
    return {"op": 0, "fn": fn, "st": st, "log": log or [], **info}


INSTANCE = record("fmi2Instantiate", None, variant="cs", null=False)
ERR_LOG = [[3, "logStatusError", "fmi2X: why"]]


@pytest.mark.parametrize("kind,calls", [
    ("forbidden-ok", [INSTANCE, record("fmi2DoStep", 0, t=0.0, h=1e-3)]),
    ("unlogged", [INSTANCE, record("fmi2SetupExperiment", 3)]),
    ("log-exceeds-status", [INSTANCE, record("fmi2SetupExperiment", 0, ERR_LOG)]),
    ("log-category", [INSTANCE, record("fmi2SetupExperiment", 0, [[0, "logWhatever", "m"]])]),
    ("reset-failed", [INSTANCE, record("fmi2Reset", 3, ERR_LOG)]),
    ("instantiate-failed", [record("fmi2Instantiate", None, ERR_LOG, variant="cs", null=True)]),
    ("bad-arg-ok", [INSTANCE, record("fmi2SetReal", 0, vrs=[10], typ="r", vals=[NAN])]),
    ("nonfinite-ok", [INSTANCE, record("fmi2EnterInitializationMode", 0),
                      record("fmi2GetReal", 0, vrs=[7], typ="r", out=[INF])]),
    ("readback", [INSTANCE, record("fmi2SetReal", 0, vrs=[10], typ="r", vals=[3.0]),
                  record("fmi2EnterInitializationMode", 0),
                  record("fmi2GetReal", 0, vrs=[10], typ="r", out=[3.5])]),
    ("u-bounds", [INSTANCE, record("fmi2EnterInitializationMode", 0),
                  record("fmi2GetReal", 0, vrs=[7], typ="r", out=[51.0])]),
    ("u-twin", [INSTANCE, record("fmi2SetReal", 0, vrs=[1], typ="r", vals=[1e-3]),
                record("fmi2EnterInitializationMode", 0),
                record("fmi2GetReal", 0, vrs=[7], typ="r", out=[20.5])]),
    ("status-time", [INSTANCE, record("fmi2SetupExperiment", 0),
                     record("fmi2EnterInitializationMode", 0),
                     record("fmi2ExitInitializationMode", 0),
                     record("fmi2GetRealStatus", 0, out=[1.0])]),
])
def test_model_reports_each_invariant(kind: str, calls: list[dict[str, Any]]) -> None:
    """Hand-made JointPID call records that break one invariant are reported as it
    (u-bounds: the value is not the law's either)."""
    f = fmu(PID)
    ops = [["setup", False, 0.0, 0.0, False, 0.0] if c["fn"] == "fmi2SetupExperiment"
           else ["status", "real", 2] if c["fn"] == "fmi2GetRealStatus" else ["x"]
           for c in calls]
    for i, c in enumerate(calls):
        c["op"] = i
    found = check(f, ops, calls, frozenset())
    assert [v.kind for v in found] == [kind] + (["u-twin"] if kind == "u-bounds" else []), found


ME_INSTANCE = record("fmi2Instantiate", None, variant="me", null=False)
ME_INIT = [record("fmi2SetupExperiment", 0), record("fmi2EnterInitializationMode", 0)]
ME_RUN = [*ME_INIT, record("fmi2ExitInitializationMode", 0),
          record("fmi2EnterContinuousTimeMode", 0)]


@pytest.mark.parametrize("kind,calls", [
    # FMI 2.0's model-exchange table: no derivatives in initialisation mode ...
    ("forbidden-ok", [ME_INSTANCE, *ME_INIT, record("fmi2GetDerivatives", 0, n=6, out=[0.0] * 6)]),
    # ... but the nominals right after instantiation
    ("refused", [ME_INSTANCE, record("fmi2GetNominalsOfContinuousStates", 3, ERR_LOG, n=6,
                                     out=[0.0] * 6)]),
    ("forbidden-ok", [ME_INSTANCE, *ME_RUN, record("fmi2NewDiscreteStates", 0, out=[0] * 5)]),
    ("forbidden-ok", [ME_INSTANCE, *ME_INIT, record("fmi2SetRealInputDerivatives", 0)]),
    ("bad-arg-ok", [ME_INSTANCE, *ME_RUN,
                    record("fmi2SetContinuousStates", 0, n=6, vals=[NAN] + [0.0] * 5)]),
    ("bad-arg-ok", [ME_INSTANCE, *ME_RUN, record("fmi2GetDerivatives", 0, n=5, out=[0.0] * 5)]),
    ("nonfinite-ok", [ME_INSTANCE, *ME_RUN, record("fmi2GetDerivatives", 0, n=6,
                                                   out=[INF] + [0.0] * 5)]),
    ("nonfinite-ok", [ME_INSTANCE, record("fmi2GetNominalsOfContinuousStates", 0, n=6,
                                          out=[0.0] + [1.0] * 5)]),
    ("readback", [ME_INSTANCE, *ME_RUN,
                  record("fmi2SetContinuousStates", 0, n=6, vals=[1e-3] + [0.0] * 5),
                  record("fmi2GetContinuousStates", 0, n=6, out=[0.0] * 6)]),
    ("discard-undefined", [ME_INSTANCE, *ME_RUN,
                           record("fmi2CompletedIntegratorStep", 2,
                                  [[2, "logStatusDiscard", "fmi2X: why"]], out=[0, 0])]),
])
def test_model_reports_each_me_invariant(kind: str, calls: list[dict[str, Any]]) -> None:
    """Hand-made JointPID model-exchange call records that break one invariant of the
    model-exchange table are reported as it."""
    f = fmu(PID)
    ops = [["setup", False, 0.0, 0.0, False, 0.0] if c["fn"] == "fmi2SetupExperiment"
           else ["inder", [], [], []] if c["fn"] == "fmi2SetRealInputDerivatives"
           else ["x"] for c in calls]
    for i, c in enumerate(calls):
        c["op"] = i
    assert [v.kind for v in check(f, ops, calls, frozenset())] == [kind]


def test_me_table_is_fmi2s() -> None:
    """The states of each model-exchange function as FMI 2.0.4 section 3.2.3 gives them,
    for the functions the FMUs once differed on (the nominals, the derivatives), and no co-simulation function
    in it."""
    from fuzz_model import ALLOWED, STATE_TABLES
    me = STATE_TABLES["fmi2"]["me"]
    assert me["fmi2GetNominalsOfContinuousStates"] == {"instantiated", "eventMode",
                                                       "continuousTimeMode", "terminated",
                                                       "error"}
    assert me["fmi2GetDerivatives"] == {"eventMode", "continuousTimeMode", "terminated",
                                        "error"}
    assert "initializationMode" in me["fmi2GetContinuousStates"]
    assert "continuousTimeMode" not in me["fmi2SetBoolean"]
    assert not {f for f in ALLOWED if "Step" in f or "Status" in f or "Derivatives" in f
                and "Real" in f} & set(me)


# ---- the model-exchange table against the FMUs, function by function ----

ME_REACH: dict[str, list[list[Any]]] = {     # a short way into each state
    "instantiated": [["instantiate", "me", True]],
    "initializationMode": [["instantiate", "me", True], INIT[0], INIT[1]],
    "eventMode": [["instantiate", "me", True], *INIT],
    "continuousTimeMode": [["instantiate", "me", True], *INIT,
                           ["mex", "fmi2NewDiscreteStates", 0, []],
                           ["mex", "fmi2EnterContinuousTimeMode", 0, []]],
    "terminated": [["instantiate", "me", True], *INIT, ["terminate"]],
    "error": [["instantiate", "me", True], ["exit"]],      # an illegal call
}


def me_call(f: FMU, fn: str) -> list[Any]:
    """An op that calls fn with arguments valid in any state (empty value lists)."""
    vectors = {"fmi2GetContinuousStates": f.n_states, "fmi2GetDerivatives": f.n_states,
               "fmi2GetNominalsOfContinuousStates": f.n_states,
               "fmi2SetContinuousStates": f.n_states,
               "fmi2GetEventIndicators": f.n_indicators}
    if fn in vectors:
        return ["mex", fn, vectors[fn], []]
    if fn in ("fmi2SetTime", "fmi2EnterEventMode", "fmi2NewDiscreteStates",
              "fmi2EnterContinuousTimeMode", "fmi2CompletedIntegratorStep"):
        return ["mex", fn, 0, [0.0]]
    kind = {"Real": "r", "Integer": "i", "Boolean": "b", "String": "s"}
    if fn[4:7] in ("Get", "Set") and fn[7:] in kind:
        return ["get", kind[fn[7:]], []] if fn[4:7] == "Get" else ["set", kind[fn[7:]], [], []]
    return {"fmi2SetDebugLogging": ["debug", True, None], "fmi2Reset": ["reset"],
            "fmi2SetupExperiment": INIT[0], "fmi2EnterInitializationMode": ["enter"],
            "fmi2ExitInitializationMode": ["exit"], "fmi2Terminate": ["terminate"],
            "fmi2GetDirectionalDerivative": ["dirder", [], []],
            "fmi2DoStep": STEP, "fmi2CancelStep": ["cancel"],
            "fmi2SetRealInputDerivatives": ["inder", [], [], []],
            "fmi2GetRealOutputDerivatives": ["outder", [], []],
            "fmi2GetRealStatus": ["status", "real", 2],
            "fmi2GetBooleanStatus": ["status", "boolean", 3]}[fn]


@pytest.mark.parametrize("name", [PID, ARM, ARM3])
def test_me_table_matches_the_fmus(name: str) -> None:
    """Every model-exchange and co-simulation function called in every state of a
    model-exchange instance: refused as an illegal call sequence exactly where FMI 2.0's
    table (fuzz_model.STATE_TABLES["fmi2"]["me"]) does not allow it (the FMUs
    once refused the nominals after instantiation and answered the derivatives and nominals
    in initialisation mode)."""
    from fuzz_model import STATE_TABLES
    table = STATE_TABLES["fmi2"]["me"]
    f = fmu(name)
    fns = sorted({*table} - {"fmi2Instantiate", "fmi2FreeInstance", "fmi2GetFMUstate",
                             "fmi2SetFMUstate", "fmi2FreeFMUstate",
                             "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                             "fmi2DeSerializeFMUstate"}
                 | {"fmi2DoStep", "fmi2CancelStep", "fmi2SetRealInputDerivatives",
                    "fmi2GetRealOutputDerivatives", "fmi2GetRealStatus",
                    "fmi2GetBooleanStatus"})
    wrong = []
    for state, reach in ME_REACH.items():
        for fn in fns:
            out = worker(name).run([*reach, me_call(f, fn)], HANG_BOUND)
            assert out.calls is not None
            last = [c for c in out.calls if c["op"] == len(reach) and c["fn"] == fn][0]
            refused = any("illegal call sequence" in m for _, _, m in last["log"])
            if refused == (state in table.get(fn, frozenset())):
                wrong.append(f"{fn} in {state}: {'refused' if refused else 'accepted'}")
    assert not wrong, "\n".join(wrong)
