"""The JointPID law: hand-computed values (Python and the FMU), and FMU == pid.py to round-off."""
from __future__ import annotations

import math
import random
from pathlib import Path

import pytest

from contarm.control.pid import JointPID, PIDParams
from support.pid_fmu import PIDFMU, build_pid_fmu

@pytest.fixture(scope="module")
def pid_fmu_path() -> Path:
    return build_pid_fmu()


GAINS = dict(Kp=2.0, Ki=3.0, Kd=0.5, u_min=-100.0, u_max=100.0)


def _both(pid_fmu_path: Path, **kw: float | bool):
    py = JointPID(PIDParams(**kw))  # type: ignore[arg-type]
    fmu = PIDFMU(pid_fmu_path, kw)
    return py, fmu


@pytest.mark.parametrize("impl", ["python", "fmu"])
def test_backward_difference_hand_values(impl: str, pid_fmu_path: Path) -> None:
    py, fmu = _both(pid_fmu_path, **GAINS)
    c = py if impl == "python" else fmu
    try:
        c.set_inputs([1.0, 0.0, -1.0], [0.0, 0.0, 0.0])
        # t0: no derivative before the first step: u = Kp*e
        assert c.outputs() == pytest.approx([2.0, 0.0, -2.0], abs=1e-15)
        c.do_step(0.1)                       # I = 0.1*e
        c.set_inputs([1.0, 0.0, -1.0], [0.2, 0.0, -0.2])
        # e = 0.8: 2*0.8 + 3*0.1 + 0.5*(0.8 - 1)/0.1 = 1.6 + 0.3 - 1.0
        assert c.outputs() == pytest.approx([0.9, 0.0, -0.9], abs=1e-14)
        c.do_step(0.05)                      # I = 0.1 + 0.05*0.8 = 0.14
        c.set_inputs([1.0, 0.0, -1.0], [0.5, 0.0, -0.5])
        # e = 0.5: 1.0 + 3*0.14 + 0.5*(0.5 - 0.8)/0.05 = 1.0 + 0.42 - 3.0
        assert c.outputs() == pytest.approx([-1.58, 0.0, 1.58], abs=1e-14)
    finally:
        fmu.close()


@pytest.mark.parametrize("impl", ["python", "fmu"])
def test_filtered_derivative_hand_values(impl: str, pid_fmu_path: Path) -> None:
    py, fmu = _both(pid_fmu_path, T_f=0.05, **GAINS)
    c = py if impl == "python" else fmu
    try:
        c.set_inputs([1.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        assert c.outputs()[0] == pytest.approx(2.0, abs=1e-15)
        c.do_step(0.1)                       # x = 1 (primed with v0), I = 0.1
        c.set_inputs([1.0, 0.0, 0.0], [0.2, 0.0, 0.0])
        # D = Kd/T_f*(0.8 - 1) = -2: u = 1.6 + 0.3 - 2
        assert c.outputs()[0] == pytest.approx(-0.1, abs=1e-14)
        c.do_step(0.1)                       # x = 0.8 + 0.2*exp(-2), I = 0.18
        x = 0.8 + 0.2 * math.exp(-2.0)
        assert c.outputs()[0] == pytest.approx(1.6 + 0.54 + 10.0 * (0.8 - x), abs=1e-14)
    finally:
        fmu.close()


@pytest.mark.parametrize("impl", ["python", "fmu"])
def test_derivative_on_measurement_has_no_setpoint_kick(impl: str, pid_fmu_path: Path) -> None:
    py, fmu = _both(pid_fmu_path, derivative_on_measurement=True, **GAINS)
    c = py if impl == "python" else fmu
    try:
        c.set_inputs([0.0] * 3, [0.0] * 3)
        c.do_step(0.1)
        c.set_inputs([1.0, 0.0, 0.0], [0.0, 0.0, 0.0])   # reference step, y unchanged
        assert c.outputs()[0] == pytest.approx(2.0, abs=1e-15)   # P only, no D kick
        c.do_step(0.1)
        c.set_inputs([1.0, 0.0, 0.0], [0.1, 0.0, 0.0])
        # 2*0.9 + 3*0.1 + 0.5*(-0.1 - 0)/0.1
        assert c.outputs()[0] == pytest.approx(1.8 + 0.3 - 0.5, abs=1e-14)
    finally:
        fmu.close()


@pytest.mark.parametrize("impl", ["python", "fmu"])
def test_clamp_and_anti_windup(impl: str, pid_fmu_path: Path) -> None:
    py, fmu = _both(pid_fmu_path)          # paper's gains, u in [0, 50]
    c = py if impl == "python" else fmu
    try:
        c.set_inputs([0.031, 0.0, 0.0], [0.0, 0.0, 0.0])
        assert c.outputs() == [50.0, 0.0, 0.0]         # 2e4*0.031 = 620 clamped to 50
        for _ in range(100):
            c.do_step(1e-3)                            # saturated outward: no integration
        c.set_inputs([0.031, 0.0, 0.0], [0.031 - 1e-3, 0.0, 0.0])
        # had it integrated, Ki*I = 4e4*0.1*0.031 = 124 N; without: 2e4*1e-3 + D
        # D = 100*(1e-3 - 0.031)/1e-3 = -3000 -> clamped to 0
        assert c.outputs()[0] == 0.0
        c.do_step(1e-3)   # u_raw < u_min but e > 0: integration goes on (unwinds inward)
        c.set_inputs([0.031, 0.0, 0.0], [0.031 - 1e-3, 0.0, 0.0])
        # 20 + 4e4*(1e-3*1e-3) + 0 = 20.04
        assert c.outputs()[0] == pytest.approx(20.04, abs=1e-11)
        # channel 2: e < 0 with u at u_min: no integration below
        c.set_inputs([0.031, 0.0, 0.0], [0.031 - 1e-3, 0.01, 0.0])
        c.do_step(1e-3)
        c.set_inputs([0.031, 0.0, 0.0], [0.031 - 1e-3, 0.0, 0.0])
        # had it integrated, Ki*I = -0.4; D = 100*(0 - (-0.01))/1e-3 = 1000 -> 50
        assert c.outputs()[1] == 50.0
        c.do_step(1e-3)
        c.set_inputs([0.031, 0.0, 0.0], [0.031 - 1e-3, 0.0, 0.0])
        assert c.outputs()[1] == 0.0                   # I stayed 0, e = 0, D = 0
    finally:
        fmu.close()


@pytest.mark.parametrize("opts", [{}, {"T_f": 2e-4}, {"derivative_on_measurement": True},
                                  {"T_f": 1e-3, "derivative_on_measurement": True,
                                   "u_min": -20.0}])
def test_fmu_equals_python_step_by_step(opts: dict, pid_fmu_path: Path) -> None:
    """Random inputs and variable steps: the C law and pid.py agree to round-off."""
    py, fmu = _both(pid_fmu_path, **opts)
    rng = random.Random(4)
    worst = 0.0
    saturated = unsaturated = 0
    try:
        for k in range(3000):
            r = [0.031 * (k > 200), 0.02 * math.sin(k / 300), 0.0]
            y = [r[i] - 0.003 * math.sin(k / 400 + 2 * i) + rng.uniform(-1e-7, 1e-7)
                 for i in range(3)]
            py.set_inputs(r, y)
            fmu.set_inputs(r, y)
            a, b = py.outputs(), fmu.outputs()
            worst = max(worst, *(abs(p - q) for p, q in zip(a, b)))
            saturated += sum(1 for v in a if v in (py.params.u_min, py.params.u_max))
            unsaturated += sum(1 for v in a if py.params.u_min < v < py.params.u_max)
            h = rng.choice([1e-5, 2e-5, 5e-5])
            py.do_step(h)
            fmu.do_step(h)
        assert saturated > 100 and unsaturated > 100     # both regimes exercised
        print("max |u_fmu - u_py| =", worst)
        assert worst <= 1e-12, worst
    finally:
        fmu.close()


def test_python_rejects_invalid_parameters() -> None:
    with pytest.raises(ValueError, match="T_f = -1.0: must be >= 0"):
        JointPID(PIDParams(T_f=-1.0))
    with pytest.raises(ValueError, match="u_min = 60.0: must be <= u_max = 50.0"):
        JointPID(PIDParams(u_min=60.0))
    with pytest.raises(ValueError, match="Kp = nan: must be a finite number"):
        JointPID(PIDParams(Kp=float("nan")))
