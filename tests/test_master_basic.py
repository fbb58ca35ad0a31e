"""The master's schedule, rollback, extrapolation and connection checks, on Python units
(a three-channel mass-spring-damper 'plant' and contarm's Python PID): no FMU needed."""
from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest

from contarm.cosim.master import run_scene
from contarm.cosim.plan import check_scene
from contarm.cosim.python_pid import PythonPIDUnit
from contarm.cosim.units import DiscardError, MasterError, VarInfo
from contarm.control.pid import JointPID, PIDParams
from contarm.cosim.scene import parse_scene


class Plant:
    """m x'' = u - c x' - k x per channel; RK4 with 1e-5 s substeps; l = x (no feedthrough).
    Returns fmi2Discard (DiscardError) for steps longer than ``h_ok``."""

    can_interpolate_inputs = True
    can_get_set_state = True

    def __init__(self, name: str = "arm", h_ok: float = math.inf) -> None:
        self.name = name
        self.h_ok = h_ok
        self.variables = {}
        for i in range(3):
            self.variables[f"tau_e[{i + 1}]"] = VarInfo(f"tau_e[{i + 1}]", 1 + i, "Real",
                                                        "input", "N")
            self.variables[f"l[{i + 1}]"] = VarInfo(f"l[{i + 1}]", 11 + i, "Real", "output",
                                                    "m")
        self.variables["k"] = VarInfo("k", 20, "Real", "parameter", "N/m")
        self.m, self.c, self.k = 0.01, 5.0, 700.0
        self.x = np.zeros(3)
        self.v = np.zeros(3)
        self.u = np.zeros(3)
        self.du = np.zeros(3)
        self.t = 0.0
        self.derivative_log: list[list[float]] = []

    def setup(self, start, stop, parameters):  # noqa: ANN001
        self.t = start
        self.k = float(parameters.get("k", self.k))

    def exit_init(self) -> None:
        pass

    def set_real(self, vrs, values):  # noqa: ANN001
        for vr, val in zip(vrs, values):
            self.u[vr - 1] = val
            self.du[vr - 1] = 0.0          # a new value resets its derivative

    def get_real(self, vrs):  # noqa: ANN001
        return [float(self.x[vr - 11]) for vr in vrs]

    def set_input_derivatives(self, vrs, values):  # noqa: ANN001
        self.derivative_log.append(list(values))
        for vr, val in zip(vrs, values):
            self.du[vr - 1] = val

    def do_step(self, t: float, h: float) -> None:
        assert abs(t - self.t) < 1e-12
        if h > self.h_ok:
            raise DiscardError(f"{self.name}: step {h} too long")
        n = max(1, math.ceil(h / 1e-5 - 1e-9))
        dt = h / n
        x, v = self.x.copy(), self.v.copy()

        def f(s: float, x: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            u = self.u + self.du * s
            return v, (u - self.c * v - self.k * x) / self.m

        for j in range(n):
            s = j * dt
            k1 = f(s, x, v)
            k2 = f(s + dt / 2, x + dt / 2 * k1[0], v + dt / 2 * k1[1])
            k3 = f(s + dt / 2, x + dt / 2 * k2[0], v + dt / 2 * k2[1])
            k4 = f(s + dt, x + dt * k3[0], v + dt * k3[1])
            x = x + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            v = v + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        self.x, self.v = x, v
        self.u = self.u + self.du * h
        self.t = t + h

    def save_state(self) -> None:
        self._saved = (self.x.copy(), self.v.copy(), self.u.copy(), self.du.copy(), self.t)

    def restore_state(self) -> None:
        x, v, u, du, t = self._saved
        self.x, self.v, self.u, self.du, self.t = x.copy(), v.copy(), u.copy(), du.copy(), t

    def close(self) -> None:
        pass


def loop_scene(tmp_path: Path, **top: object) -> object:
    fake = tmp_path / "plant.fmu"
    fake.write_bytes(b"")
    doc = {"stop_time": 0.1, "step": 1e-4, **top,
           "units": {"pid": {"python": "JointPID"}, "arm": {"fmu": str(fake)}},
           "inputs": {"pid.r[1]": {"type": "step", "t0": 0.02, "after": 0.031},
                      "pid.r[2]": 0.0, "pid.r[3]": 0.0,
                      **{f"pid.ydot[{i}]": 0.0 for i in (1, 2, 3)}},   # unused: sampled law
           "connections": {**{f"pid.y[{i}]": f"arm.l[{i}]" for i in (1, 2, 3)},
                           **{f"arm.tau_e[{i}]": f"pid.u[{i}]" for i in (1, 2, 3)}},
           "record": {"variables": ["arm.l[1]", "pid.u[1]", "pid.r[1]"]}}
    return parse_scene(doc, tmp_path / "loop.toml")


def hand_loop(n: int, h: float) -> tuple[list[float], list[float]]:
    """The schedule written out by hand: u_k = PID(r_k, l_k), then both step."""
    pid, plant = JointPID(PIDParams()), Plant()
    ls, us = [], []
    for k in range(n + 1):
        t = k * h
        r = 0.031 if t >= 0.02 else 0.0
        pid.set_inputs([r, 0.0, 0.0], plant.get_real([11, 12, 13]))
        u = pid.outputs()
        plant.set_real([1, 2, 3], u)
        ls.append(plant.get_real([11])[0])
        us.append(u[0])
        if k < n:
            plant.do_step(t, h)
            pid.do_step(h)
    return ls, us


def test_gauss_seidel_equals_hand_written_schedule(tmp_path: Path) -> None:
    scene = loop_scene(tmp_path)
    res = run_scene(scene, units=[PythonPIDUnit("pid"), Plant()])
    ls, us = hand_loop(1000, 1e-4)
    assert res.time.shape == (1001,)
    assert np.max(np.abs(res.column("arm.l[1]") - ls)) == 0.0
    assert np.max(np.abs(res.column("pid.u[1]") - us)) == 0.0
    # the loop tracks the step: l1 within 1e-3 m of 0.031 at the end, force saturated at first
    assert abs(res.column("arm.l[1]")[-1] - 0.031) < 1e-3
    assert res.column("pid.u[1]").max() == 50.0


def test_jacobi_equals_gauss_seidel_when_the_controller_goes_first(tmp_path: Path) -> None:
    a = run_scene(loop_scene(tmp_path), units=[PythonPIDUnit("pid"), Plant()])
    b = run_scene(loop_scene(tmp_path, algorithm="jacobi"), units=[PythonPIDUnit("pid"),
                                                                  Plant()])
    assert np.array_equal(a.values, b.values)


def test_gauss_seidel_arm_first_feeds_the_new_length(tmp_path: Path) -> None:
    """Arm stepped first: the PID then steps with l(t_k+1) (and, as documented, its backward
    difference sees the same sample twice, so D vanishes): a different trajectory."""
    fake = tmp_path / "plant.fmu"
    fake.write_bytes(b"")
    scene = loop_scene(tmp_path)
    units = [Plant(), PythonPIDUnit("pid")]
    res = run_scene(scene, units=units)
    ref = run_scene(scene, units=[PythonPIDUnit("pid"), Plant()])
    diff = np.max(np.abs(res.column("arm.l[1]") - ref.column("arm.l[1]")))
    assert 1e-6 < diff < 5e-2


def test_discard_rolls_back_and_halves(tmp_path: Path) -> None:
    """A plant that refuses steps longer than 3e-5 s: each 1e-4 s step is done as 4 quarters,
    which is exactly a run at 2.5e-5 s recorded every 4th point."""
    scene = loop_scene(tmp_path, stop_time=0.05)
    res = run_scene(scene, units=[PythonPIDUnit("pid"), Plant(h_ok=3e-5)])
    assert res.halvings == 500 * 3          # per macro step: 1 + 2 halvings
    fine = run_scene(loop_scene(tmp_path, stop_time=0.05, step=2.5e-5, record_every=4),
                     units=[PythonPIDUnit("pid"), Plant()])
    assert res.values.shape == fine.values.shape
    assert np.max(np.abs(res.values - fine.values)) <= 1e-15


def test_discard_without_rollback_is_an_error(tmp_path: Path) -> None:
    scene = loop_scene(tmp_path, rollback=False)
    with pytest.raises(MasterError, match="arm: step 0.0001 too long; no rollback possible"):
        run_scene(scene, units=[PythonPIDUnit("pid"), Plant(h_ok=3e-5)])


def test_input_extrapolation_sets_first_order_derivatives(tmp_path: Path) -> None:
    plant = Plant()
    scene = loop_scene(tmp_path, extrapolate_inputs=True, stop_time=0.03)
    res = run_scene(scene, units=[PythonPIDUnit("pid"), plant])
    u = res.column("pid.u[1]")
    log = np.array(plant.derivative_log)
    assert log.shape == (300, 3)
    assert np.all(log[0] == 0.0)                          # no history at the first step
    np.testing.assert_allclose(log[1:, 0], np.diff(u)[:-1] / 1e-4, rtol=1e-12, atol=1e-9)
    assert np.abs(log[:, 0]).max() > 1e3                  # the force does move
    plain = run_scene(loop_scene(tmp_path, stop_time=0.03), units=[PythonPIDUnit("pid"),
                                                                   Plant()])
    assert not np.array_equal(res.values, plain.values)


def _tables() -> dict[str, dict[str, VarInfo]]:
    return {"pid": PythonPIDUnit("pid").variables, "arm": Plant().variables}


def test_unconnected_input_is_named(tmp_path: Path) -> None:
    scene = loop_scene(tmp_path)
    conns = dict(scene.connections)
    del conns["arm.tau_e[2]"]
    bad = copy.replace(scene, connections=conns) if hasattr(copy, "replace") else \
        __import__("dataclasses").replace(scene, connections=conns)
    with pytest.raises(MasterError, match=r"unconnected input 'arm.tau_e\[2\]'"):
        check_scene(bad, _tables())


def test_unknown_variable_is_named(tmp_path: Path) -> None:
    import dataclasses
    scene = loop_scene(tmp_path)
    conns = dict(scene.connections)
    conns["arm.tau_e[2]"] = "pid.w[2]"
    with pytest.raises(MasterError, match=r"unit 'pid' has no variable 'w\[2\]'"):
        check_scene(dataclasses.replace(scene, connections=conns), _tables())
    with pytest.raises(MasterError, match=r"recorded variable 'arm.phi'.*no variable 'phi'"):
        check_scene(dataclasses.replace(scene, record=("arm.phi",)), _tables())


def test_causality_mismatch_is_named(tmp_path: Path) -> None:
    import dataclasses
    scene = loop_scene(tmp_path)
    conns = dict(scene.connections)
    conns["arm.tau_e[2]"] = "pid.r[2]"          # an input as a source
    with pytest.raises(MasterError, match=r"causality mismatch: 'pid.r\[2\]' is input, "
                                          "expected an output"):
        check_scene(dataclasses.replace(scene, connections=conns), _tables())
    inputs = dict(scene.inputs)
    inputs["arm.l[1]"] = inputs.pop("pid.r[3]")   # a signal driving an output
    with pytest.raises(MasterError, match=r"input signal 'arm.l\[1\]': causality mismatch"):
        check_scene(dataclasses.replace(scene, inputs=inputs), _tables())
