"""Behaviour of the ContinuumArm FMU through fmpy (docs/fmu.md, "ContinuumArm").

This file also runs against the AddressSanitizer build of the FMU
(tests/test_fmu_asan.py starts it with CONTARM_FMU=build/asan/ContinuumArm.fmu).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Discard, fmi2Error, fmi2LastSuccessfulTime, fmi2Terminated

from support.build import ROOT, TEST_CACHE
from support.fmu_helpers import OUTPUTS, STATE, UNDER_ASAN, Arm, model, water_scene

ERROR = fmi2Error
DISCARD = fmi2Discard


@pytest.fixture
def arm():
    a = Arm()
    yield a
    a.free()


def fails(status: int, fn, *args):
    with pytest.raises(FMICallException) as e:
        fn(*args)
    assert e.value.status == status
    return e.value


# ---------------------------------------------------------------- accuracy

def _twin_water(t: np.ndarray) -> np.ndarray:
    """The numpy twin on the Fig. 5 water scene, scipy Radau at rtol 1e-10 (cached)."""
    import hashlib
    key = hashlib.sha1(b"".join((ROOT / "contarm" / "model" / f).read_bytes()
                                for f in ("twin.py", "params.py", "arm_params_table.py"))).hexdigest()[:12]
    cache = TEST_CACHE / f"twin_water_radau_1e-10_{key}.npy"
    if cache.exists():
        Y = np.load(cache)
        if Y.shape == (len(t), 6):
            return Y
    from contarm.model import twin
    from contarm.model.params import ArmParams
    _, Y, _ = twin.simulate_piecewise(ArmParams(in_water=True), t, np.zeros(6), [0.2],
                                      [[0, 0, 0], [25, 0, 0]], method="Radau", rtol=1e-10,
                                      atol=1e-12)
    cache.parent.mkdir(parents=True, exist_ok=True)
    np.save(cache, Y)
    return Y


@pytest.mark.slow
@pytest.mark.skipif(UNDER_ASAN, reason="physics accuracy is checked on the release build")
def test_water_scene_matches_numpy_twin(arm):
    arm.init(tolerance=1e-10, in_water=True, atol=1e-12)
    fmu = water_scene(arm, names=STATE)
    Y = _twin_water(fmu[:, 0])
    err = np.abs(fmu[:, 1:4] - Y[:, :3]).max()
    print(f"Fig. 5 water scene, FMU (CVODE BDF, rtol 1e-10) vs numpy twin (Radau, rtol 1e-10): "
          f"max |l_fmu - l_twin| = {err:.2e} m")
    assert err < 1e-7, f"max |l_fmu - l_twin| = {err:.3e} m"
    assert np.abs(fmu[:, 4:7] - Y[:, 3:]).max() < 1e-5
    assert fmu[-1, 1] > 0.02  # the step really moved the arm


def test_outputs_follow_from_the_state(arm):
    arm.init(l_start_1=0.02, l_start_2=0.005, ldot_start_3=0.1)
    out = dict(zip(OUTPUTS, arm.reals(OUTPUTS)))
    assert out["l[1]"] == 0.02 and out["l[2]"] == 0.005 and out["ldot[3]"] == 0.1
    r, L0 = 0.009, 0.15
    l1, l2, l3 = 0.02, 0.005, 0.0
    a = (l2 + l3 - 2 * l1) / (3 * r)
    b = (l3 - l2) / (math.sqrt(3) * r)
    assert out["s"] == pytest.approx(L0 + (l1 + l2 + l3) / 3, rel=1e-14)
    assert out["phi"] == pytest.approx(math.hypot(a, b), rel=1e-12)
    assert out["theta"] == pytest.approx(math.atan2(b, a), rel=1e-12)
    assert out["E_kin"] > 0
    from contarm.model import twin
    from contarm.model.params import ArmParams
    _, tip = twin.pose(ArmParams(), [l1, l2, l3], 1.0)
    assert np.allclose([out["p_tip[1]"], out["p_tip[2]"], out["p_tip[3]"]], tip,
                       rtol=0, atol=1e-12)


def test_equal_forces_keep_the_arm_straight(arm):
    arm.init()
    arm.set(tau_e_1=10.0, tau_e_2=10.0, tau_e_3=10.0)
    for _ in range(100):
        arm.step(1e-3)
    assert arm.get("phi") < 1e-12
    assert arm.get("l[1]") > 0.01


# ---------------------------------------------------------------- repeatability

def test_reset_then_rerun_is_identical(arm):
    arm.init(in_water=True)
    first = water_scene(arm, t_end=0.4)
    arm.fmu.reset()
    arm.init(in_water=True)
    second = water_scene(arm, t_end=0.4)
    assert np.array_equal(first, second)


def test_two_instances_stepped_in_turn_equal_each_alone():
    pa, pb = dict(in_water=True), dict(k1=900.0, d=10.0)
    alone = []
    for p in (pa, pb):
        x = Arm("alone").init(**p)
        alone.append(water_scene(x, t_end=0.4))
        x.free()
    a, b = Arm("a").init(**pa), Arm("b").init(**pb)
    rows_a, rows_b = [[0.0] + a.reals(OUTPUTS)], [[0.0] + b.reals(OUTPUTS)]
    h = 1e-3
    for k in range(400):
        t = k * h
        for x, rows in ((a, rows_a), (b, rows_b)):
            x.set(tau_e_1=25.0 if t >= 0.2 - 1e-12 else 0.0)
            x.fmu.doStep(t, h)
            rows.append([(k + 1) * h] + x.reals(OUTPUTS))
    a.free()
    b.free()
    assert np.array_equal(np.array(rows_a), alone[0])
    assert np.array_equal(np.array(rows_b), alone[1])
    assert not np.allclose(alone[0], alone[1])


# ---------------------------------------------------------------- FMU states

def _run(arm: Arm, t0: float, t1: float, h: float = 1e-3) -> np.ndarray:
    rows = []
    n0, n1 = int(round(t0 / h)), int(round(t1 / h))
    for k in range(n0, n1):
        t = k * h
        arm.set(tau_e_1=25.0 if t >= 0.2 - 1e-12 else 0.0)
        arm.fmu.doStep(t, h)
        rows.append(arm.reals(OUTPUTS))
    return np.array(rows)


def test_rollback_continues_bit_identically(arm):
    arm.init(in_water=True)
    _run(arm, 0.0, 0.25)
    state = arm.fmu.getFMUstate()
    ahead = _run(arm, 0.25, 0.5)
    arm.fmu.setFMUstate(state)
    assert arm.reals(STATE) != list(ahead[-1, :6])
    again = _run(arm, 0.25, 0.5)
    assert np.array_equal(ahead, again)
    # a run that never saved a state differs (CVODE kept its history) only within tolerance
    ref = Arm("ref").init(in_water=True)
    plain = _run(ref, 0.0, 0.5)[-250:]
    ref.free()
    assert np.abs(plain[:, :3] - ahead[:, :3]).max() < 1e-6
    arm.fmu.freeFMUstate(state)


def test_serialised_state_restores_in_a_new_instance(arm):
    arm.init(in_water=True, n_quad=16)
    _run(arm, 0.0, 0.3)
    state = arm.fmu.getFMUstate()
    data = arm.fmu.serializeFMUstate(state)
    arm.fmu.freeFMUstate(state)
    ahead = _run(arm, 0.3, 0.45)
    other = Arm("other")  # only instantiated: parameters come with the state
    restored = other.fmu.deSerializeFMUstate(data)
    other.fmu.setFMUstate(restored)
    other.fmu.freeFMUstate(restored)
    assert other.get("n_quad") == 16 and other.get("in_water")
    again = _run(other, 0.3, 0.45)
    other.free()
    assert np.array_equal(ahead, again)


def test_serialised_state_is_checked(arm):
    arm.init()
    state = arm.fmu.getFMUstate()
    data = bytes(arm.fmu.serializeFMUstate(state))
    arm.fmu.freeFMUstate(state)
    assert data[:4] == b"CARM"
    size_err = fails(ERROR, arm.fmu.deSerializeFMUstate, data[:-8])
    assert size_err is not None and "bytes" in arm.log.text()
    bad_magic = b"XXXX" + data[4:]
    fails(ERROR, arm.fmu.deSerializeFMUstate, bad_magic)
    assert "bad magic" in arm.log.text()
    bad_version = data[:4] + (99).to_bytes(4, "little") + data[8:]
    fails(ERROR, arm.fmu.deSerializeFMUstate, bad_version)
    assert "layout version 99" in arm.log.text()


def test_state_saved_before_initialisation(arm):
    state = arm.fmu.getFMUstate()
    arm.init(in_water=True)
    _run(arm, 0.0, 0.05)
    arm.fmu.setFMUstate(state)
    arm.fmu.freeFMUstate(state)
    arm.init(k1=800.0)  # instantiated again: set up and initialise anew
    _run(arm, 0.0, 0.05)
    assert not arm.get("in_water")


# ---------------------------------------------------------------- solvers

def _scene(**params) -> np.ndarray:
    a = Arm("s").init(**params)
    try:
        return water_scene(a, t_end=0.5)
    finally:
        a.free()


def test_solvers_agree():
    bdf = _scene(in_water=True, rtol=1e-9, atol=1e-12)
    adams = _scene(in_water=True, solver=1, rtol=1e-9, atol=1e-12)
    rk4 = _scene(in_water=True, solver=2, rk4_substeps=20)
    assert np.abs(adams[:, 1:4] - bdf[:, 1:4]).max() < 1e-7
    assert np.abs(rk4[:, 1:4] - bdf[:, 1:4]).max() < 1e-7


def test_setup_experiment_tolerance_sets_rtol():
    steps = []
    # overstep off: stopping at each point, the work grows with the tolerance; with overstep
    # (the default) rtol 1e-4 takes more steps than 1e-8 here (error-test failures of the
    # long steps past the points, docs/fmu.md)
    for tol in (1e-4, 1e-8):
        a = Arm().init(tolerance=tol, rtol=0.5, overstep=False)  # rtol is overridden
        water_scene(a, t_end=0.4)
        steps.append(a.get("n_steps"))
        assert a.get("n_rhs_evals") > a.get("n_steps") > 0
        assert a.get("n_jac_evals") > 0
        a.free()
    assert steps[1] > steps[0]


def test_rk4_statistics(arm):
    arm.init(solver=2, rk4_substeps=7)
    for _ in range(10):
        arm.step(1e-3)
    assert arm.get("n_steps") == 70 and arm.get("n_rhs_evals") == 280


def test_limit_events_restart_the_solver():
    out = {}
    for ev in (True, False):
        a = Arm(logging_on=True).init(limit_events=ev, rtol=1e-9)
        a.set(tau_e_1=45.0)  # beyond k1 * l_max = 30.8 N: l[1] passes l_max
        for _ in range(300):
            a.step(1e-3)
        out[ev] = (a.get("l[1]"), a.get("n_limit_events"), a.log.text())
        a.free()
    assert out[True][1] >= 1 and out[False][1] == 0
    assert "l[1] rises through l_max" in out[True][2]
    assert out[True][0] > 0.044
    assert out[True][0] == pytest.approx(out[False][0], abs=1e-7)


def test_input_derivatives_make_the_input_linear():
    def ramp(h: float, use_derivative: bool) -> float:
        a = Arm().init(rtol=1e-10, atol=1e-12)
        n = int(round(0.2 / h))
        for k in range(n):
            t = k * h
            a.set(tau_e_1=100.0 * t if use_derivative else 100.0 * (t + h / 2))
            if use_derivative:
                a.fmu.setRealInputDerivatives([a.vr("tau_e[1]")], [1], [100.0])
            a.fmu.doStep(t, h)
        l1 = a.get("l[1]")
        a.free()
        return l1

    fine = ramp(1e-4, True)
    coarse = ramp(2e-2, True)
    stairs = ramp(2e-2, False)
    assert abs(coarse - fine) < 1e-8
    assert abs(stairs - fine) > 10 * abs(coarse - fine)


def test_variable_communication_step_size(arm):
    arm.init(in_water=True, rtol=1e-10, atol=1e-12)
    arm.set(tau_e_1=25.0)
    t = 0.0
    for h in [1e-3, 5e-3, 2e-4, 0.05, 0.1, 0.0438]:
        arm.fmu.doStep(t, h)
        t += h
    ref = Arm("ref").init(in_water=True, rtol=1e-10, atol=1e-12)
    ref.set(tau_e_1=25.0)
    ref.fmu.doStep(0.0, t)
    assert arm.get("l[1]") == pytest.approx(ref.get("l[1]"), abs=1e-9)
    ref.free()


# ---------------------------------------------------------------- logging

def test_debug_logging_categories(arm):
    arm.fmu.setDebugLogging(True, ["logCalls"])
    arm.init()
    arm.step(1e-3)
    assert "fmi2DoStep -> fmi2OK" in arm.log.text()
    n = len(arm.log.records)
    arm.fmu.setDebugLogging(False, ["logCalls"])
    arm.step(1e-3)
    assert len(arm.log.records) == n
    arm.fmu.setDebugLogging(True, ["logSolver"])
    arm.fmu.terminate()
    assert "statistics at t = 0.002: " in arm.log.text()
    fails(ERROR, arm.fmu.setDebugLogging, True, ["noSuchCategory"])
    assert "unknown log category 'noSuchCategory'" in arm.log.text()


def test_log_messages_are_formatted_before_the_host_sees_them(arm):
    arm.set(L0=-1.0)
    arm.fmu.setupExperiment(startTime=0.0)
    arm.fmu.enterInitializationMode()
    fails(ERROR, arm.fmu.exitInitializationMode)
    assert all("%" not in m for _, _, m in arm.log.records)


# ---------------------------------------------------------------- bad input

@pytest.mark.parametrize("name,value,text", [
    ("L0", -1.0, "L0 = -1"),
    ("r", 0.0, "r = 0"),
    ("n_quad", 2, "n_quad = 2"),
    ("msf_order", 40, "msf_order = 40"),
    ("kinematics", 3, "kinematics = 3"),
    ("solver", 7, "solver = 7"),
    ("rk4_substeps", 0, "rk4_substeps = 0"),
    ("atol", -1e-6, "atol = -1e-06"),
    ("h_max", -1.0, "h_max = -1"),
    ("l_max", -0.01, "l_max"),
])
def test_invalid_parameter_is_an_error_at_initialisation(arm, name, value, text):
    arm.set(**{name: value})
    arm.fmu.setupExperiment(startTime=0.0)
    arm.fmu.enterInitializationMode()
    fails(ERROR, arm.fmu.exitInitializationMode)
    assert text in arm.log.text(), arm.log.text()
    assert any(s == ERROR for s, _, _ in arm.log.records)


def test_invalid_tolerance_of_setup_experiment(arm):
    fails(ERROR, arm.fmu.setupExperiment, 2.0, 0.0)
    assert "tolerance = 2" in arm.log.text()


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_input_is_an_error(arm, value):
    arm.init()
    fails(ERROR, arm.fmu.setReal, [arm.vr("tau_e[2]")], [value])
    assert "tau_e[2] =" in arm.log.text() and "not a finite number" in arm.log.text()
    # the instance is in the error state: it can be reset and used again
    arm.fmu.reset()
    arm.init()
    arm.step(1e-3)


def test_non_finite_parameter_is_an_error(arm):
    fails(ERROR, arm.fmu.setReal, [arm.vr("k1")], [math.nan])
    assert "k1 = nan" in arm.log.text()


def test_non_finite_input_derivative_is_an_error(arm):
    arm.init()
    fails(ERROR, arm.fmu.setRealInputDerivatives, [arm.vr("tau_e[1]")], [1], [math.nan])
    arm.fmu.reset()
    arm.init()
    fails(ERROR, arm.fmu.setRealInputDerivatives, [arm.vr("tau_e[1]")], [2], [1.0])
    assert "only order 1" in arm.log.text()
    arm.fmu.reset()
    arm.init()
    fails(ERROR, arm.fmu.setRealInputDerivatives, [arm.vr("l[1]")], [1], [1.0])


def test_step_before_initialisation_is_an_error(arm):
    fails(ERROR, arm.fmu.doStep, 0.0, 1e-3)
    assert "fmi2DoStep: illegal call sequence (state instantiated)" in arm.log.text()
    arm.fmu.reset()  # the illegal call put the instance into the error state (FMI 2.0, 2.1.3)
    arm.fmu.setupExperiment(startTime=0.0)
    arm.fmu.enterInitializationMode()
    fails(ERROR, arm.fmu.doStep, 0.0, 1e-3)
    assert "state initializationMode" in arm.log.text()


def test_step_after_terminate_is_an_error(arm):
    arm.init()
    arm.set(tau_e_1=25.0)
    arm.step(1e-3)
    state = arm.reals(STATE)
    assert state[0] > 0.0   # the step moved the arm
    arm.fmu.terminate()
    fails(ERROR, arm.fmu.doStep, 1e-3, 1e-3)
    assert "fmi2DoStep: illegal call sequence (state terminated)" in arm.log.text()
    assert arm.reals(STATE) == state   # the getters still work, on the state at termination


@pytest.mark.parametrize("t", [0.0, 2e-3, -1.0, math.nan])
def test_wrong_communication_point_is_an_error(arm, t):
    arm.init()
    arm.step(1e-3)
    fails(ERROR, arm.fmu.doStep, t, 1e-3)
    assert "currentCommunicationPoint" in arm.log.text()


@pytest.mark.parametrize("h", [0.0, -1e-3, math.inf, math.nan])
def test_bad_step_size_is_an_error(arm, h):
    arm.init()
    fails(ERROR, arm.fmu.doStep, 0.0, h)
    assert "communicationStepSize" in arm.log.text()


def test_unknown_value_references_are_errors(arm):
    arm.init()
    fails(ERROR, arm.fmu.getReal, [100000])
    assert "unknown value reference 100000 of type Real" in arm.log.text()
    arm.fmu.reset()
    arm.init()
    fails(ERROR, arm.fmu.getReal, [arm.vr("n_quad")])  # an Integer
    arm.fmu.reset()
    fails(ERROR, arm.fmu.setInteger, [arm.vr("L0")], [1])
    arm.fmu.reset()
    fails(ERROR, arm.fmu.setBoolean, [100000], [True])
    arm.fmu.reset()
    fails(ERROR, arm.fmu.getString, [0])


def test_outputs_and_fixed_parameters_cannot_be_set(arm):
    fails(ERROR, arm.fmu.setReal, [arm.vr("phi")], [1.0])
    assert "phi is an output" in arm.log.text()
    arm.fmu.reset()
    arm.init()
    fails(ERROR, arm.fmu.setReal, [arm.vr("k1")], [800.0])
    assert "k1 is a fixed parameter" in arm.log.text()


def test_solver_failure_is_a_discard_with_last_successful_time(arm):
    # 1e-9 s steps cannot cross 1 ms within CVODE's step limit
    arm.init(in_water=True, h_max=1e-9)
    arm.set(tau_e_1=25.0)
    fails(DISCARD, arm.fmu.doStep, 0.0, 1e-3)
    text = arm.log.text()
    assert "CVODE" in text and "mxstep" in text, text
    t_last = arm.fmu.getRealStatus(fmi2LastSuccessfulTime)
    assert 0.0 < t_last < 1e-3
    l = arm.reals(STATE)
    assert all(math.isfinite(x) for x in l)
    # the model does not ask to stop: the master may go on from a restored state
    assert arm.fmu.getBooleanStatus(fmi2Terminated) is False
    arm.fmu.terminate()


def test_wrong_guid_gives_no_instance():
    from fmpy.fmi2 import FMU2Slave
    md, unzip_dir = model()
    bad = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzip_dir,
                    modelIdentifier="ContinuumArm", instanceName="bad")
    with pytest.raises(Exception):
        bad.instantiate()
    bad.freeLibrary()


def test_directional_derivatives_and_output_derivatives_are_not_provided(arm):
    cs = arm.md.coSimulation
    assert not cs.providesDirectionalDerivative and cs.maxOutputDerivativeOrder == 0
    arm.init()
    fails(ERROR, arm.fmu.getDirectionalDerivative, [arm.vr("l[1]")], [arm.vr("tau_e[1]")], [1.0])
    assert "not provided (providesDirectionalDerivative is false)" in arm.log.text()
    arm.fmu.reset()
    arm.init()
    fails(ERROR, arm.fmu.getRealOutputDerivatives, [arm.vr("l[1]")], [1])
    assert "not provided (maxOutputDerivativeOrder is 0)" in arm.log.text()


def test_overstep_interpolates_and_takes_fewer_steps():
    runs = {}
    for over in (False, True):
        a = Arm().init(in_water=True, overstep=over, rtol=1e-8, atol=1e-12)
        runs[over] = (water_scene(a, t_end=1.0), a.get("n_steps"))
        a.free()
    (stop, n_stop), (over, n_over) = runs[False], runs[True]
    assert np.abs(stop[:, 1:4] - over[:, 1:4]).max() < 1e-7
    assert n_over < 0.8 * n_stop


def test_overstep_never_passes_the_stop_time(arm):
    arm.fmu.setupExperiment(startTime=0.0, stopTime=0.0105)
    arm.set(overstep=True, in_water=True)
    arm.fmu.enterInitializationMode()
    arm.fmu.exitInitializationMode()
    arm.set(tau_e_1=25.0)
    t = 0.0
    for _ in range(10):
        arm.fmu.doStep(t, 1e-3)
        t += 1e-3
    arm.fmu.doStep(t, 0.0005)
    fails(ERROR, arm.fmu.doStep, t + 0.0005, 1e-3)
    assert "passes the stop time" in arm.log.text()


def test_paper_limit_law_chatters_into_a_discard_not_a_crash():
    """limit_law 1 (eq. 12-13 read literally): the force jumps from 31 N to 44 kN at l_max,
    so a 45 N push makes l[1] chatter at the limit; CVODE runs out of steps and the FMU
    reports fmi2Discard with a finite state instead of hanging or crashing. With limit events
    off (the bound on events per step is tests/test_fmu_chatter.py)."""
    a = Arm().init(limit_law=1, limit_events=False)
    a.set(tau_e_1=45.0)
    with pytest.raises(FMICallException) as e:
        for _ in range(300):
            a.step(1e-3)
    assert e.value.status == DISCARD
    assert "mxstep" in a.log.text()
    assert all(math.isfinite(x) for x in a.reals(STATE))
    assert a.get("l[1]") == pytest.approx(0.044, abs=1e-4)
    a.free()


def test_null_arrays_are_errors_not_crashes(arm):
    arm.init()
    with pytest.raises(FMICallException):
        arm.fmu.fmi2GetReal(arm.fmu.component, None, 1, None)
    assert "NULL vr with nvr = 1" in arm.log.text()


def test_an_unknown_interface_is_refused():
    """fmuType must be fmi2ModelExchange (0) or fmi2CoSimulation (1)."""
    from ctypes import byref
    a = Arm("me")  # loads the library and keeps a logger alive
    inst = a.fmu.fmi2Instantiate(b"me", 7, a.md.guid.encode(), b"", byref(a._cb), 0, 0)
    assert not inst
    assert "fmuType 7: only fmi2CoSimulation and fmi2ModelExchange" in a.log.text()
    a.free()


def test_rk4_unstable_step_is_a_discard():
    """RK4 with one sub-step per 1 ms is beyond its stability limit for the lighter arm of a
    2.5 mm bore (its fast elongation mode, (m/9)/d = 0.44 ms): the state grows until it is
    not finite, and the FMU says so with fmi2Discard. (With the default 5 mm bore that mode's
    0.63 ms lies just inside RK4's limit at 1 ms.)"""
    a = Arm().init(in_water=True, solver=2, rk4_substeps=1, r_h=0.0025)
    with pytest.raises(FMICallException) as e:
        water_scene(a, t_end=1.0)
    assert e.value.status == DISCARD
    assert "increase rk4_substeps" in a.log.text()
    t_last = a.fmu.getRealStatus(fmi2LastSuccessfulTime)
    assert 0.2 < t_last < 1.0
    a.free()
