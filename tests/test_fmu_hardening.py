"""The ContinuumArm FMU against degenerate steps and bad states (the defects D<n> and F<n> of
tests/fuzz_model.py's DEFECTS).

- D2: a first CVODE step that underflows (h = 0) must not pass for a completed step;
- D3: no getter returns a non-finite value with fmi2OK, also after a failed initialisation;
- D5: a restored FMU state is checked like the setters and the initialisation check their
  values (finite, physical ranges, a valid FMI state, a consistent time); a bad one gives
  fmi2Error and leaves the instance as it was;
- D8: a large start time does not degrade the integration (CVODE integrates in the time
  since the start), and a step too small to advance the time is a Discard, not an Error.
- F1 (found by the fuzzer): forces that crush an actuator to zero length (L0 + l <= 0) end
  the step in a Discard at the last physical state, never in an OK step past it.

This file also runs against the AddressSanitizer build (the last test starts it so).
"""
from __future__ import annotations

import ctypes
import math
from typing import Any

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2LastSuccessfulTime

from contarm.cosim.fmu import FMU, Status
from fmu_host import ROOT, run_pytest_under_asan
from support.fmu_helpers import FMU_PATH, OUTPUTS, STATE, UNDER_ASAN, Arm
from support.fmu_state import all_values as _all_values, patched as _patched

DISCARD, ERROR = Status.DISCARD, Status.ERROR
status_of = FMU.call  # the status of one FMU2Slave call


@pytest.fixture
def arm():
    a = Arm(logging_on=True)
    yield a
    a.free()


def _steps(arm: Arm, t: float, h: float, n: int, force: float = 25.0) -> float:
    """n steps of h from t with tau_e[1] = force, the host adding t += h; the time reached."""
    arm.set(tau_e_1=force)
    for _ in range(n):
        arm.fmu.doStep(t, h)
        t += h
    return t


# ------------------------------------------------------------ D2: underflowing first step

@pytest.mark.parametrize("solver", [{"solver": 0}, {"solver": 1}, {"overstep": True}],
                         ids=["bdf", "adams", "overstep"])
@pytest.mark.parametrize("setting", [{"tau_e_1": 1e300}, {"g_vec_2": 1e300}, {"h_max": 5e-324}],
                         ids=["tau_e", "g_vec", "h_max"])
def test_underflowing_first_step_is_a_discard_not_a_completed_step(arm, solver, setting):
    """CVODE's first step size underflows to 0: CVode then returned CV_SUCCESS with an
    interpolation that failed (CVodeGetDky), and doStep said fmi2OK with l still 0."""
    inputs = {k: v for k, v in setting.items() if k.startswith("tau_e")}
    arm.init(**solver, **{k: v for k, v in setting.items() if k not in inputs})
    arm.set(**inputs)
    assert status_of(arm.fmu.doStep, 0.0, 1e-3) == DISCARD
    assert arm.fmu.getRealStatus(fmi2LastSuccessfulTime) == 0.0  # no progress at all
    assert arm.reals(STATE) == [0.0] * 6                          # the start state, finite
    assert "did not reach" in arm.log.text()


# ------------------------------------------------------------ D3: non-finite outputs

def _real_vrs(arm: Arm) -> list[int]:
    return [int(v.valueReference) for v in arm.md.modelVariables if v.type == "Real"]


def test_failed_initialisation_leaves_no_non_finite_value_behind_ok(arm):
    """l_start[1] = 1e300 gives non-finite outputs: exitInitializationMode fails (naming
    the parameter: the model cannot be evaluated at that start state), and
    a getter then must not hand out NaN with fmi2OK."""
    arm.fmu.setupExperiment(startTime=0.0)
    arm.set(l_start_1=1e300)
    arm.fmu.enterInitializationMode()
    assert status_of(arm.fmu.exitInitializationMode) == ERROR
    vrs = _real_vrs(arm)
    non_finite = 0
    for vr in vrs:
        try:
            value = arm.fmu.getReal([vr])[0]
        except FMICallException as e:
            assert e.status == ERROR
            non_finite += 1
            continue
        assert math.isfinite(value), arm.md.modelVariables[vr].name
    assert non_finite > 0  # phi, p_tip, E_kin, ... are not finite: those calls fail
    assert status_of(arm.fmu.getReal, vrs) == ERROR  # all at once as well
    assert "invalid parameter: l_start[1] = 1e+300: the model cannot be evaluated" in \
        arm.log.text()


# ------------------------------------------------------------ D5: restored states

def _continue(arm: Arm, t: float, n: int = 20) -> np.ndarray:
    rows = []
    arm.set(tau_e_1=25.0)
    for k in range(n):
        arm.fmu.doStep(t + k * 1e-3, 1e-3)
        rows.append(arm.reals(OUTPUTS))
    return np.array(rows)


BAD_STATES = [  # field, value, index, what the log names
    ("time", math.nan, 0, "time"),
    ("time", -1.0, 0, "start time"),
    ("time", 7.0, 0, "time"),
    ("start_time", math.nan, 0, "startTime"),
    ("t", math.nan, 0, "time"),
    ("t", 5.0, 0, "time"),
    ("t_tau", math.inf, 0, "time"),
    ("v", math.nan, "tau_e[1]", "tau_e[1]"),
    ("v", math.inf, "l[2]", "l[2]"),
    ("v", math.nan, "K_b", "K_b"),
    ("v", 2.0, "n_quad", "n_quad"),
    ("v", 1.5, "solver", "solver"),
    ("v", 0.5, "in_water", "in_water"),
    ("dtau_next", math.inf, 0, "der(tau_e[1])"),
    ("tau", math.nan, 0, "tau_e[1]"),
    ("dtau", math.nan, 2, "der(tau_e[3])"),
    ("y", -1.0, 0, "L0"),          # l[1] = -1 m: L0 + l[1] < 0
    ("y", math.nan, 1, "l[2]"),
    ("y", math.inf, 5, "ldot[3]"),
    ("tolerance", 2.0, 0, "tolerance"),
]


def _corrupted(arm: Arm, good: bytes, bad: bytes) -> Any:
    """An FMU state that holds the bytes ``bad``, for fmi2SetFMUstate's own checks:
    fmi2DeSerializeFMUstate refuses such bytes too (it checks what
    fmi2SetFMUstate would, tests/test_fmu_me_states.py), so they are written into a
    deserialised good state, as a host's corrupted memory would hold them."""
    s = arm.fmu.deSerializeFMUstate(good)
    data = ctypes.cast(s, ctypes.c_void_p).value + ctypes.sizeof(ctypes.c_size_t)
    ctypes.memmove(data, bad, len(bad))
    return s


@pytest.mark.parametrize("field,value,index,named", BAD_STATES,
                         ids=[f"{f}[{i}]={v}" for f, v, i, _ in BAD_STATES])
def test_bad_restored_state_is_an_error_and_changes_nothing(arm, field, value, index, named):
    arm.init(in_water=True, tolerance=1e-6 if field == "tolerance" else None)
    _continue(arm, 0.0, 100)
    good = arm.fmu.getFMUstate()
    data = bytes(arm.fmu.serializeFMUstate(good))
    if field == "tolerance":  # only a defined tolerance is used
        data = _patched(data, arm, "tolerance_defined", 1)
    bad = _corrupted(arm, data, _patched(data, arm, field, value, index))
    ahead = _continue(arm, 0.1)
    before = _all_values(arm)
    n_log = len(arm.log.records)
    assert status_of(arm.fmu.setFMUstate, bad) == ERROR
    assert _all_values(arm) == before  # the instance is as it was
    text = "\n".join(m for _, _, m in arm.log.records[n_log:])
    assert "fmi2SetFMUstate" in text and named in text, text
    # a good state still restores, and the run continues from it as before
    arm.fmu.setFMUstate(good)
    assert np.array_equal(_continue(arm, 0.1), ahead)
    arm.fmu.freeFMUstate(bad)
    arm.fmu.freeFMUstate(good)


@pytest.mark.parametrize("field,value,index,named", BAD_STATES,
                         ids=[f"{f}[{i}]={v}" for f, v, i, _ in BAD_STATES])
def test_bad_state_is_refused_by_deserialize_too(arm, field, value, index, named):
    """fmi2DeSerializeFMUstate takes what fmi2SetFMUstate would restore, nothing else (it
    used to check only the layout: a state whose model cannot be evaluated got through)."""
    arm.init(in_water=True, tolerance=1e-6 if field == "tolerance" else None)
    _continue(arm, 0.0, 20)
    good = arm.fmu.getFMUstate()
    data = bytes(arm.fmu.serializeFMUstate(good))
    if field == "tolerance":
        data = _patched(data, arm, "tolerance_defined", 1)
    n_log = len(arm.log.records)
    assert status_of(arm.fmu.deSerializeFMUstate, _patched(data, arm, field, value, index)) \
        == ERROR
    text = "\n".join(m for _, _, m in arm.log.records[n_log:])
    assert "fmi2DeSerializeFMUstate" in text and named in text, text
    arm.fmu.setFMUstate(good)                  # the way back from the error state
    arm.fmu.freeFMUstate(good)


def test_restored_time_past_the_stop_time_is_an_error(arm):
    arm.fmu.setupExperiment(startTime=0.0, stopTime=1.0)
    arm.fmu.enterInitializationMode()
    arm.fmu.exitInitializationMode()
    _continue(arm, 0.0, 10)
    s = arm.fmu.getFMUstate()
    data = bytes(arm.fmu.serializeFMUstate(s))
    bad = _corrupted(arm, data, _patched(data, arm, "stop_time", 0.005))
    assert status_of(arm.fmu.setFMUstate, bad) == ERROR
    assert "stop" in arm.log.text()
    arm.fmu.freeFMUstate(bad)
    arm.fmu.freeFMUstate(s)


def test_bad_state_saved_before_initialisation_is_an_error(arm):
    s = arm.fmu.getFMUstate()  # instantiated: no integrator yet
    data = bytes(arm.fmu.serializeFMUstate(s))
    for field, value, index in [("time", math.nan, 0), ("v", math.nan, "L0")]:
        bad = _corrupted(arm, data, _patched(data, arm, field, value, index))
        assert status_of(arm.fmu.setFMUstate, bad) == ERROR
        arm.fmu.freeFMUstate(bad)
    arm.fmu.setFMUstate(s)  # the good one restores, and the instance initialises from it
    arm.init(in_water=True)
    arm.fmu.freeFMUstate(s)


def test_start_values_outside_the_physical_range_are_an_error(arm):
    """The rule a restored l must meet (L0 + l_i > 0) holds for the start values too."""
    arm.fmu.setupExperiment(startTime=0.0)
    arm.set(l_start_2=-0.2)  # L0 = 0.15 m
    arm.fmu.enterInitializationMode()
    assert status_of(arm.fmu.exitInitializationMode) == ERROR
    assert "l_start[2] = -0.2" in arm.log.text() and "L0" in arm.log.text()


# ------------------------------------------------------------ D8: large start times

SOLVERS = [{}, {"solver": 1}, {"solver": 2}, {"overstep": True}]
SOLVER_IDS = ["bdf", "adams", "rk4", "overstep"]


def _l_after(t0: float, h: float, n: int, host_adds: bool = True, **params: Any) -> float:
    """l[1] after n steps of h from t0 at 25 N; the host's points t0 + k h, or t += h."""
    arm = Arm()
    try:
        arm.init(start=t0, **params)
        arm.set(tau_e_1=25.0)
        t = t0
        for k in range(n):
            if not host_adds:
                t = t0 + k * h
            arm.fmu.doStep(t, h)
            t += h
        return float(arm.get("l[1]"))
    finally:
        arm.free()


@pytest.mark.parametrize("params", SOLVERS, ids=SOLVER_IDS)
@pytest.mark.parametrize("t0", [1e9, 1e10, 1e12])
@pytest.mark.parametrize("h,n,host_adds", [(5e-3, 1, True), (1e-3, 5, True), (1e-3, 5, False)],
                         ids=["one_5ms_step", "5x1ms_t_plus_h", "5x1ms_t0_plus_kh"])
def test_large_start_time_gives_the_motion_of_start_zero(params, t0, h, n, host_adds):
    """l after 5 ms at 25 N was 2.6495e-3 m from t0 = 0, 2.6408e-3 m from 1e9 and 2.1e-7 m
    from 1e12 (CVODE integrated in absolute time, whose resolution at 1e12 is 1.2e-4 s)."""
    ref = _l_after(0.0, h, n, host_adds, **params)
    got = _l_after(t0, h, n, host_adds, **params)
    assert ref > 2e-3
    assert abs(got - ref) <= 1e-12 * ref, (got, ref)


@pytest.mark.parametrize("params", SOLVERS, ids=SOLVER_IDS)
@pytest.mark.parametrize("t0,h", [(1e10, 1e-7), (1e10, 1e-6), (1e12, 1e-5), (1e12, 1e-4)])
def test_small_steps_at_a_large_start_time_integrate(params, t0, h):
    """Steps below the resolution of the absolute time: their first steps gave fmi2Error
    (CVODE: tstop behind t) or fmi2Discard (tout too close to t0)."""
    ref = _l_after(0.0, h, 3, **params)
    got = _l_after(t0, h, 3, **params)
    assert ref > 0
    assert abs(got - ref) <= 1e-12 * ref, (got, ref)


@pytest.mark.parametrize("params", SOLVERS, ids=SOLVER_IDS)
def test_step_that_vanishes_against_the_time_is_a_discard(arm, params):
    arm.init(**params)
    t = _steps(arm, 0.0, 2.0 ** -10, 128)  # t = 0.125, exactly
    before = arm.reals(STATE)
    assert status_of(arm.fmu.doStep, t, 1e-18) == DISCARD  # t + h == t
    assert arm.fmu.getRealStatus(fmi2LastSuccessfulTime) == t
    assert arm.reals(STATE) == before
    assert "below the resolution" in arm.log.text()


def _round_trip(t0: float) -> tuple[list[float], list[float]]:
    """(l, ldot) 3 ms after a state saved at t0 + 2 ms: in the saving instance, and in a
    new one that restored the serialised state."""
    a, b = Arm("a"), Arm("b")
    try:
        a.init(start=t0)
        t = _steps(a, t0, 1e-3, 2)
        s = a.fmu.getFMUstate()
        data = bytes(a.fmu.serializeFMUstate(s))
        a.fmu.freeFMUstate(s)
        _steps(a, t, 1e-3, 3)
        s = b.fmu.deSerializeFMUstate(data)
        b.fmu.setFMUstate(s)
        b.fmu.freeFMUstate(s)
        _steps(b, t, 1e-3, 3)
        return a.reals(STATE), b.reals(STATE)
    finally:
        a.free()
        b.free()


def test_large_start_time_survives_a_state_round_trip():
    """The integrator's time in a saved state is relative to the start time: a state saved
    at 1e12 + 2 ms continues in a new instance as in the saving one, and as from t0 = 0."""
    ahead, restored = _round_trip(1e12)
    assert restored == ahead
    ref, _ = _round_trip(0.0)
    assert np.allclose(ahead, ref, rtol=1e-12, atol=0)


# ------------------------------------------------------------ the sanitizer build

@pytest.mark.slow
@pytest.mark.skipif(UNDER_ASAN, reason="this is the run under the sanitizer")
def test_hardening_tests_pass_against_the_asan_build(build_dir):
    asan_fmu = build_dir / "asan" / "ContinuumArm.fmu"
    assert asan_fmu.exists() and FMU_PATH != asan_fmu
    r = run_pytest_under_asan({"CONTARM_FMU": str(asan_fmu), "CONTARM_ASAN": "1"},
                              str(ROOT / "tests" / "test_fmu_hardening.py"))
    assert r.returncode == 0, (r.stdout[-4000:] + r.stderr[-4000:])
    assert "AddressSanitizer" not in r.stderr
    assert " passed" in r.stdout


# ------------------------------------------------------------ F1: crushed through zero length

@pytest.mark.parametrize("solver", [{"solver": 0}, {"solver": 1}, {"solver": 2},
                                    {"overstep": True}],
                         ids=["bdf", "adams", "rk4", "overstep"])
def test_forces_that_crush_an_actuator_through_zero_length_give_a_discard(arm, solver):
    """Found by the fuzzer (F1): 300 kN compressing every actuator drove l to -0.3 m with
    L0 = 0.15 m, every step fmi2OK. An actuator of length L0 + l <= 0 is outside the model:
    the step ends in fmi2Discard at the last state where every L0 + l_i > 0."""
    arm.init(**solver)
    arm.set(tau_e_1=-3e5, tau_e_2=-3e5, tau_e_3=-3e5)
    t, status = 0.0, Status.OK
    while t < 0.05 and status == Status.OK:
        status = status_of(arm.fmu.doStep, t, 1e-3)
        t += 1e-3
    assert status == DISCARD
    reached = arm.fmu.getRealStatus(fmi2LastSuccessfulTime)
    assert reached < t
    l = arm.reals(STATE)[:3]
    assert all(0.15 + li > 0 for li in l), l
    assert "zero length" in arm.log.text()


def test_subnormal_L0_gives_a_discard_not_an_ok_step(arm):
    """Found by the fuzzer (F1): L0 = 5e-324 passes 'L0 > 0', and gravity then pushes the
    actuators below zero length at once; the step must not say fmi2OK."""
    arm.init(L0=5e-324)
    status = status_of(arm.fmu.doStep, 0.0, 1e-3)
    assert status in (DISCARD, ERROR)
    if status == DISCARD:
        l = arm.reals(STATE)[:3]
        assert all(5e-324 + li > 0 for li in l), l
