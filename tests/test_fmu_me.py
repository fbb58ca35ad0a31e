"""Model Exchange of the FMUs (docs/fmu.md): the arm's derivatives are the core's, fmpy's own
model-exchange simulation of the arm agrees with its co-simulation, the limit crossings are
event indicators that a solver locates, the PID's continuous law is the reference's, and the
FMI 2.0 state machine of model exchange holds (illegal calls and bad input: fmi2Error and a
logged message, never a crash).

This file also runs against the AddressSanitizer builds (tests/test_fmu_asan.py starts it with
CONTARM_FMU and CONTARM_PID_FMU set to build/asan/*.fmu).
"""
from __future__ import annotations

import ctypes
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Discard, fmi2Error, fmi2EventInfo

from contarm.cosim.fmu import FMU
from support import build

ROOT = Path(__file__).resolve().parents[1]
ARM_FMU = Path(os.environ.get("CONTARM_FMU", build.fmu("ContinuumArm")))
PID_FMU = Path(os.environ.get("CONTARM_PID_FMU", build.fmu("JointPID")))
ARM3_FMU = Path(os.environ.get("CONTARM_FMU3", build.fmu("ContinuumArm3")))
UNDER_ASAN = os.environ.get("CONTARM_ASAN") == "1"
WATER = {"in_water": True, "d": 15.0}


class ME:
    """One model-exchange instance: arrays by length, raw statuses, the captured log."""

    def __init__(self, path: Path, name: str = "me") -> None:
        self.f = FMU(path, name, model_exchange=True)
        self.m = self.f.slave
        self.c = self.m.component
        self.md = self.f.md
        self.nx = self.md.numberOfContinuousStates
        self.nz = self.md.numberOfEventIndicators

    def init(self, params: dict[str, Any] | None = None, t0: float = 0.0,
             inputs: dict[str, float] | None = None) -> "ME":
        self.f.setup_experiment(t0)
        assert not self.f.set(params or {}).failed
        assert not self.f.enter_initialization().failed
        assert not self.f.set(inputs or {}).failed
        assert not self.f.exit_initialization().failed
        return self

    def to_ct(self) -> "ME":
        info = fmi2EventInfo()
        self.m.fmi2NewDiscreteStates(self.c, ctypes.byref(info))
        assert not info.newDiscreteStatesNeeded and not info.valuesOfContinuousStatesChanged
        self.m.enterContinuousTimeMode()
        return self

    def vec(self, fn: Any, n: int, values: Any = None) -> np.ndarray:
        a = (ctypes.c_double * n)(*(values if values is not None else [0.0] * n))
        fn(self.c, a, n)
        return np.array(a[:])

    def states(self) -> np.ndarray:
        return self.vec(self.m.fmi2GetContinuousStates, self.nx)

    def set_states(self, x: Any) -> None:
        self.vec(self.m.fmi2SetContinuousStates, self.nx, list(x))

    def derivatives(self) -> np.ndarray:
        return self.vec(self.m.fmi2GetDerivatives, self.nx)

    def indicators(self) -> np.ndarray:
        return self.vec(self.m.fmi2GetEventIndicators, self.nz)

    def set(self, values: dict[str, float]) -> None:
        assert not self.f.set(values).failed, self.f.log[-1:]

    def get(self, names: list[str]) -> list[float]:
        return self.m.getReal([self.f.vr[n] for n in names])  # type: ignore[no-any-return]

    def log(self) -> str:
        return "\n".join(self.f.log)

    def close(self) -> None:
        self.f.close()


@pytest.fixture
def arm():
    a = ME(ARM_FMU)
    yield a
    a.close()


@pytest.fixture
def pid():
    p = ME(PID_FMU, "pid")
    yield p
    p.close()


def fails(status: int, fn: Any, *args: Any) -> None:
    with pytest.raises(FMICallException) as e:
        fn(*args)
    assert e.value.status == status


# ---------------------------------------------------------------- the model description

@pytest.mark.parametrize("path, nx, nz", [(ARM_FMU, 6, 6), (PID_FMU, 6, 9), (ARM3_FMU, 18, 18)])
def test_both_interfaces_are_declared(path: Path, nx: int, nz: int) -> None:
    from fmpy import read_model_description
    md = read_model_description(str(path))
    assert md.coSimulation is not None and md.modelExchange is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier  # one binary
    assert md.numberOfContinuousStates == nx and md.numberOfEventIndicators == nz
    assert not md.modelExchange.providesDirectionalDerivative
    assert not md.modelExchange.canGetAndSetFMUstate


def test_arm_states_and_derivatives_are_the_variables() -> None:
    from fmpy import read_model_description
    md = read_model_description(str(ARM_FMU))
    pairs = [(d.variable.name, d.variable.derivative.name) for d in md.derivatives]
    assert pairs == [(f"ldot[{i}]", f"l[{i}]") for i in (1, 2, 3)] + \
        [(f"lddot[{i}]", f"ldot[{i}]") for i in (1, 2, 3)]
    # der(l) = ldot depends on ldot alone; der(ldot) on every state and input (F_tip too)
    deps = {d.variable.name: {v.name for v in d.dependencies} for d in md.derivatives}
    assert deps["ldot[2]"] == {"ldot[2]"}
    assert deps["lddot[1]"] == {f"{v}[{i}]" for v in ("tau_e", "l", "ldot", "F_tip")
                                for i in (1, 2, 3)}


@pytest.mark.parametrize("path", [ARM_FMU, PID_FMU, ARM3_FMU])
def test_fmpy_validates_both_interfaces(path: Path) -> None:
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(path)) == []


# ---------------------------------------------------------------- the arm's model

def test_arm_derivatives_are_the_cores_qddot(arm: ME) -> None:
    """fmi2GetDerivatives = (ldot, qddot of the C core), bit for bit, at random states and
    inputs; lddot (the derivative's variable) too."""
    from contarm.model import core
    from contarm.model.params import ArmParams

    arm.init(WATER).to_ct()
    ref = core.Arm(ArmParams(in_water=True, d=15.0))
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(-0.01, 0.04, 3)
        qd = rng.uniform(-0.5, 0.5, 3)
        tau = rng.uniform(0, 50, 3)
        arm.set({f"tau_e[{i + 1}]": tau[i] for i in range(3)})
        arm.set_states(np.concatenate([q, qd]))
        dx = arm.derivatives()
        assert np.array_equal(dx[:3], qd)
        assert np.array_equal(dx[3:], ref.qddot(q, qd, tau))
        assert np.array_equal(arm.get([f"lddot[{i}]" for i in (1, 2, 3)]), dx[3:])
        assert np.array_equal(arm.get(["l[1]", "l[2]", "l[3]"]), q)   # outputs follow the states


def test_three_sections_derivatives_are_the_chains_qddot() -> None:
    """ContinuumArm3 in model exchange: 18 states (l, ldot of 9 actuators), the derivatives
    the C chain's qddot with tau_e and the tip force F_tip, bit for bit; 18 indicators
    against each section's own limits."""
    from contarm.model import core
    from contarm.model.params import ArmParams

    a = ME(ARM3_FMU, "arm3")
    try:
        a.init({"in_water": True, "l_max[2]": 0.03}).to_ct()
        chain = core.Chain([ArmParams(in_water=True), ArmParams(in_water=True, l_max=0.03),
                            ArmParams(in_water=True)])
        rng = np.random.default_rng(5)
        for _ in range(10):
            q, qd = rng.uniform(-0.005, 0.03, 9), rng.uniform(-0.3, 0.3, 9)
            tau, F = rng.uniform(0, 40, 9), rng.uniform(-2, 2, 3)
            a.set({**{f"tau_e[{i + 1}]": tau[i] for i in range(9)},
                   **{f"F_tip[{i + 1}]": F[i] for i in range(3)}})
            a.set_states(np.concatenate([q, qd]))
            dx = a.derivatives()
            assert np.array_equal(dx[:9], qd)
            assert np.array_equal(dx[9:], chain.qddot(q, qd, tau, F))
            z = a.indicators()
            l_max = np.repeat([0.044, 0.03, 0.044], 3)
            assert np.allclose(z[0::2], q - l_max, rtol=0, atol=1e-15)
    finally:
        a.close()


def test_arm_initial_states_nominals_and_indicators(arm: ME) -> None:
    arm.init({**WATER, "l_start[2]": 0.01, "ldot_start[3]": -0.2})
    assert np.array_equal(arm.states(), [0, 0.01, 0, 0, 0, -0.2])
    nominal = arm.vec(arm.m.fmi2GetNominalsOfContinuousStates, 6)
    assert np.all(nominal > 0) and nominal[0] == pytest.approx(0.044)   # the stroke l_max
    arm.to_ct()
    arm.set_states([0.05, 0.0, -0.02, 0, 0, 0])   # beyond l_max = 0.044, at 0, below l_min
    z = arm.indicators()
    l_max, l_min = 0.044, arm.get(["l_min"])[0] if "l_min" in arm.f.vr else 0.0
    assert z[0] == pytest.approx(0.05 - l_max) and z[1] == pytest.approx(0.05 - l_min)
    assert z[2] == pytest.approx(-l_max) and z[3] == pytest.approx(-l_min)
    assert z[4] < 0 and z[5] == pytest.approx(-0.02 - l_min)


@pytest.mark.parametrize("fmu", [ARM_FMU, ARM3_FMU], ids=lambda p: p.stem)
def test_declared_nominals_are_the_runtime_ones(fmu: Path) -> None:
    """modelDescription.xml's nominal of each state (for the default parameters) is what
    fmi2GetNominalsOfContinuousStates gives at those parameters, in the state order of
    <Derivatives>; with a section's l_max changed the runtime one follows it."""
    import fmpy
    md = fmpy.read_model_description(str(fmu))
    states = [d.variable.derivative for d in md.derivatives]
    declared = np.array([float(v.nominal) for v in states])
    a = ME(fmu, "nominals")
    try:
        a.init({})
        got = a.vec(a.m.fmi2GetNominalsOfContinuousStates, len(states))
        assert np.allclose(got, declared, rtol=1e-6, atol=0)
        assert declared[0] == pytest.approx(0.044) and declared[-1] == pytest.approx(0.44)
    finally:
        a.close()
    b = ME(fmu, "nominals2")
    try:
        key = "l_max" if fmu == ARM_FMU else "l_max[1]"
        b.init({key: 0.03})
        got = b.vec(b.m.fmi2GetNominalsOfContinuousStates, len(states))
        assert got[0] == pytest.approx(0.03) and got[len(states) // 2] == pytest.approx(0.3)
    finally:
        b.close()


def _on_grid(res: Any, grid: np.ndarray, name: str) -> np.ndarray:
    """A column at the grid times (after an event row, the value after it)."""
    t = res["time"]
    # of duplicated times (events), the last row
    idx = np.array([np.searchsorted(t, g + 1e-12, side="right") - 1 for g in grid])
    assert np.allclose(t[idx], grid, atol=1e-12)
    return np.asarray(res[name][idx])


@pytest.mark.skipif(UNDER_ASAN, reason="physics accuracy is checked on the release build")
@pytest.mark.parametrize("water", [False, True])
def test_fmpy_model_exchange_agrees_with_co_simulation(water: bool) -> None:
    """fmpy's own ME simulation (its CVODE, the input step at 0.2 s as a time event) and the
    co-simulation interface (the arm's CVODE at rtol 1e-12) on the Fig. 5 scenes: the same
    solution. Up to the input step at 0.2 s they agree to 1e-11 m. From fmpy's time event at
    the step on, its ME driver leaves a deviation of ~1e-8 m that does not shrink with its
    tolerance (the same at rtol 1e-10 and 1e-12; the monolithic master,
    test_monolithic_open_loop_converges_to_co_simulation, converges to 1e-12 m on the same
    FMU), so the bound after the step is 2e-8 m against l ~ 0.03 m."""
    import fmpy
    sig = np.array([(0.0, 0.0), (0.2, 0.0), (0.2, 25.0), (1.0, 25.0)],
                   dtype=[("time", float), ("tau_e[1]", float)])
    common = {"in_water": water, "d": 15.0}
    out = [f"l[{i}]" for i in (1, 2, 3)]
    me = fmpy.simulate_fmu(str(ARM_FMU), fmi_type="ModelExchange", stop_time=1.0, input=sig,
                           start_values=common, relative_tolerance=1e-10,
                           output_interval=1e-3, output=out)
    cs = fmpy.simulate_fmu(str(ARM_FMU), fmi_type="CoSimulation", stop_time=1.0, input=sig,
                           start_values={**common, "rtol": 1e-12, "atol": 1e-14},
                           output_interval=1e-3, output=out)
    grid = np.round(np.arange(0, 1001) * 1e-3, 12)
    before = grid <= 0.2
    for name in out:
        a, b = _on_grid(me, grid, name), _on_grid(cs, grid, name)
        assert np.max(np.abs(a - b)[before]) < 1e-11, name
        assert np.max(np.abs(a - b)) < 2e-8, name
    assert np.max(np.abs(_on_grid(cs, grid, "l[1]"))) > 0.02     # it moved


def test_limit_crossing_is_located_by_a_solver(arm: ME) -> None:
    """fmpy's ME simulation of the arm pushed past l_max: it stops at the event indicator's
    zero, l1 = l_max (an event row in the result, to the root finder's tolerance)."""
    import fmpy
    sig = np.array([(0.0, 50.0), (1.0, 50.0)], dtype=[("time", float), ("tau_e[1]", float)])
    res = fmpy.simulate_fmu(str(ARM_FMU), fmi_type="ModelExchange", stop_time=0.5, input=sig,
                            start_values=WATER, relative_tolerance=1e-8, output_interval=1e-3,
                            output=["l[1]"])
    t, l1 = res["time"], res["l[1]"]
    events = [k for k in range(1, len(t)) if t[k] == t[k - 1]]
    assert l1.max() > 0.044                          # it does pass the limit
    hits = [abs(l1[k] - 0.044) for k in events]
    assert hits and min(hits) < 1e-9


# ---------------------------------------------------------------- the PID's continuous law

def _reference_law(p: dict[str, Any], r: np.ndarray, y: np.ndarray, ydot: np.ndarray,
                   I: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """u, dI/dt, dx/dt of the report's continuous closed loop (contarm.studies.reference),
    through its right-hand side with a plant whose qddot returns u."""
    from contarm.studies.reference import closed_loop_rhs
    f = closed_loop_rhs(lambda q, qd, u: np.asarray(u, dtype=float), r, p)
    yy = np.concatenate([y, ydot, I] + ([x] if p["T_f"] > 0 else []))
    out = f(0.0, yy)
    dx = out[9:12] if p["T_f"] > 0 else np.zeros(3)
    return out[3:6], out[6:9], dx


@pytest.mark.parametrize("T_f, dom", [(0.0, False), (0.0, True), (2e-3, False), (2e-3, True)])
def test_pid_continuous_law_is_the_reports(pid: ME, T_f: float, dom: bool) -> None:
    """u, der(integral) and der(x_filt) of the FMU equal the reference's continuous law at
    random inputs and states (saturated and not, windup and not)."""
    from contarm.control.pid import PIDParams
    p = PIDParams(T_f=T_f, derivative_on_measurement=dom).as_dict()
    pid.init({"T_f": T_f, "derivative_on_measurement": dom}).to_ct()
    rng = np.random.default_rng(7)
    for _ in range(40):
        r, y = rng.uniform(0, 0.04, 3), rng.uniform(0, 0.04, 3)
        ydot, I, x = rng.uniform(-1, 1, 3), rng.uniform(-2e-3, 2e-3, 3), rng.uniform(-0.04, 0.04, 3)
        pid.set({**{f"r[{i + 1}]": r[i] for i in range(3)}, **{f"y[{i + 1}]": y[i] for i in range(3)},
                 **{f"ydot[{i + 1}]": ydot[i] for i in range(3)}})
        pid.set_states(np.concatenate([I, x]))
        u_ref, dI_ref, dx_ref = _reference_law(p, r, y, ydot, I, x)
        dx = pid.derivatives()
        assert np.allclose(pid.get([f"u[{i}]" for i in (1, 2, 3)]), u_ref, rtol=1e-13, atol=1e-12)
        assert np.allclose(dx[:3], dI_ref, rtol=1e-13, atol=1e-15)
        assert np.allclose(dx[3:], dx_ref, rtol=1e-13, atol=1e-12)
        # event indicators: u_raw - u_max, u_raw - u_min, e per channel
        z = pid.indicators().reshape(3, 3)
        assert np.allclose(z[:, 2], r - y, rtol=0, atol=1e-15)
        assert np.allclose(z[:, 0] - z[:, 1], -50.0)
        sat = np.clip(z[:, 1], 0, 50) == np.asarray(u_ref)
        assert sat.all()


def test_pid_initial_states_follow_the_inputs(pid: ME) -> None:
    """integral 0; the filter starts settled at v = -y (on measurement), as the sampled law."""
    pid.init({"T_f": 1e-3, "derivative_on_measurement": True}, inputs={"y[2]": 0.01})
    assert np.array_equal(pid.states(), [0, 0, 0, 0, -0.01, 0])
    pid.to_ct()
    assert np.array_equal(pid.derivatives(), np.zeros(6))


def test_pid_windup_stops_the_integral(pid: ME) -> None:
    pid.init().to_ct()
    pid.set({"r[1]": 0.03})                    # raw = Kp e = 600 N > u_max, e > 0
    pid.set_states(np.zeros(6))
    assert pid.derivatives()[0] == 0.0 and pid.get(["u[1]"]) == [50.0]
    pid.set({"r[1]": 1e-4})                    # raw = 2 N, inside: the integral runs
    assert pid.derivatives()[0] == pytest.approx(1e-4)


# ---------------------------------------------------------------- the state machine

def test_a_full_legal_sequence(arm: ME) -> None:
    m, c = arm.m, arm.c
    arm.init(WATER)
    info = fmi2EventInfo()
    m.fmi2NewDiscreteStates(c, ctypes.byref(info))
    m.enterContinuousTimeMode()
    for t in (0.001, 0.002):
        m.setTime(t)
        arm.set_states(arm.states() + 1e-4)
        arm.derivatives()
        arm.indicators()
        enter, term = m.completedIntegratorStep()
        assert not enter and not term
    m.enterEventMode()
    m.fmi2NewDiscreteStates(c, ctypes.byref(info))
    m.enterContinuousTimeMode()
    m.terminate()
    assert "fmi2Error" not in arm.log() and "[Error]" not in arm.log()


@pytest.mark.parametrize("call", ["set_states", "completed", "enter_ct_twice", "do_step",
                                  "set_time_before_init", "derivatives_instantiated"])
def test_calls_in_the_wrong_state_are_errors(arm: ME, call: str) -> None:
    m, c = arm.m, arm.c
    if call != "set_time_before_init" and call != "derivatives_instantiated":
        arm.init(WATER)                        # event mode
    if call == "set_states":                   # only in continuous-time mode
        fails(fmi2Error, arm.set_states, np.zeros(6))
    elif call == "completed":
        fails(fmi2Error, m.completedIntegratorStep)
    elif call == "enter_ct_twice":
        arm.to_ct()
        fails(fmi2Error, m.enterContinuousTimeMode)
    elif call == "do_step":                    # a co-simulation function
        fails(fmi2Error, m.fmi2DoStep, c, 0.0, 1e-3, 1) if hasattr(m, "fmi2DoStep") else \
            _raw_do_step(arm)
    elif call == "set_time_before_init":
        fails(fmi2Error, m.setTime, 0.0)
    else:
        fails(fmi2Error, arm.derivatives)
    assert "illegal call sequence" in arm.log()
    # the error state: only getters, reset and free (and the log stays)
    fails(fmi2Error, m.enterEventMode)
    m.reset()
    arm.init(WATER).to_ct()                    # a reset instance runs again
    arm.derivatives()


def _raw_do_step(arm: ME) -> None:
    f = arm.m.dll.fmi2DoStep
    f.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    assert f(arm.c, 0.0, 1e-3, 1) == fmi2Error


@pytest.mark.parametrize("bad", ["nan", "inf", "nx", "null"])
def test_bad_states_are_errors(arm: ME, bad: str) -> None:
    m, c = arm.m, arm.c
    arm.init(WATER).to_ct()
    f = arm.m.dll.fmi2SetContinuousStates
    f.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t]
    x = (ctypes.c_double * 6)(0, 0, 0, 0, 0, 0)
    if bad == "nan":
        x[3] = math.nan
        assert f(c, x, 6) == fmi2Error
        assert "x[3] = nan: not finite" in arm.log()
    elif bad == "inf":
        x[0] = math.inf
        assert f(c, x, 6) == fmi2Error
        assert "x[0] = inf: not finite" in arm.log()
    elif bad == "nx":
        assert f(c, x, 5) == fmi2Error
        assert "nx = 5: the FMU has 6" in arm.log()
    else:
        assert f(c, None, 6) == fmi2Error
        assert "NULL array with nx = 6" in arm.log()


@pytest.mark.parametrize("fn, n", [("fmi2GetDerivatives", 7), ("fmi2GetEventIndicators", 5),
                                   ("fmi2GetContinuousStates", 0)])
def test_wrong_lengths_are_errors(arm: ME, fn: str, n: int) -> None:
    arm.init(WATER).to_ct()
    f = getattr(arm.m.dll, fn)
    f.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t]
    buf = (ctypes.c_double * 8)()
    assert f(arm.c, buf, n) == fmi2Error
    assert f"= {n}: the FMU has" in arm.log()


def test_an_actuator_at_zero_length_is_a_discard(arm: ME) -> None:
    """Outside the model (L0 + l <= 0): fmi2Discard with the reason, so that the
    importer's solver can retry a smaller step; the instance stays usable."""
    arm.init(WATER).to_ct()
    L0 = arm.get(["L0"])[0]
    arm.set_states([-L0, 0, 0, 0, 0, 0])
    fails(fmi2Discard, arm.derivatives)
    assert "outside the model" in arm.log() and "l[1]" in arm.log()
    arm.set_states(np.zeros(6))
    assert np.all(np.isfinite(arm.derivatives()))


def test_me_functions_on_a_co_simulation_instance_are_errors() -> None:
    """In initialisation mode (where the state machines of both interfaces overlap) the
    reason is the interface; after it, the co-simulation state."""
    f = FMU(ARM_FMU, "cs")
    try:
        f.setup_experiment(0.0)
        assert not f.enter_initialization().failed
        g = f.slave.dll.fmi2GetEventIndicators
        g.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t]
        buf = (ctypes.c_double * 6)()
        assert g(f.slave.component, buf, 6) == fmi2Error
        assert any("instance is for co-simulation" in m for m in f.log)
        f.reset()
        assert not f.setup(WATER).failed
        assert g(f.slave.component, buf, 6) == fmi2Error
        assert "illegal call sequence (state stepComplete)" in f.log[-1]
    finally:
        f.close()


@pytest.mark.parametrize("path", [ARM_FMU, PID_FMU])
def test_fmu_states_are_refused_in_model_exchange(path: Path) -> None:
    from fmpy.fmi2 import fmi2FMUstate
    u = ME(path)
    try:
        u.init()
        s = fmi2FMUstate()
        fails(fmi2Error, u.m.fmi2GetFMUstate, u.c, ctypes.byref(s))
        assert "canGetAndSetFMUstate is false" in u.log()
    finally:
        u.close()


def test_parameters_are_fixed_after_initialisation(pid: ME) -> None:
    pid.init().to_ct()
    assert pid.f.set({"Kp": 1.0}).failed
    assert "fixed parameter" in pid.log()
