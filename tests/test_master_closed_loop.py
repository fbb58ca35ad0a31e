"""The master on the real FMUs: the closed loop of Fig. 7 with the JointPID FMU equals the
Python controller to round-off; an open-loop scene instantiates only the arm; Jacobi runs."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from contarm import paths
from contarm.cosim.master import run_scene
from contarm.cosim.scene import load_scene, with_python_pid, with_step


pytestmark = pytest.mark.skipif(not paths.have_fmus(),
                                reason="build the FMUs first: bash scripts/build.sh")


def short_fig7(stop: float = 0.26, step: float = 2e-5):
    sc = load_scene(paths.scene_file("fig7"))
    return dataclasses.replace(with_step(sc, step, 1e-3), stop_time=stop)


def test_pid_fmu_and_python_pid_give_the_same_closed_loop() -> None:
    sc = short_fig7()
    a = run_scene(sc)
    b = run_scene(with_python_pid(sc))
    assert a.values.shape == b.values.shape == (261, len(sc.record))
    l1 = a.column("arm.l[1]")
    assert l1[-1] > 0.028                       # the step happened and is tracked
    assert a.column("pid.u[1]").max() == 50.0    # the force saturates at first (paper)
    scale = np.abs(a.values).max(axis=0) + 1e-300
    assert np.max(np.abs(a.values - b.values) / scale) <= 1e-12


def test_jacobi_equals_gauss_seidel_with_the_controller_first() -> None:
    sc = short_fig7(stop=0.22)
    a = run_scene(with_python_pid(sc))
    b = run_scene(with_python_pid(dataclasses.replace(sc, algorithm="jacobi")))
    assert np.array_equal(a.values, b.values)


def test_open_loop_scene_runs_the_arm_alone() -> None:
    sc = load_scene(paths.scene_file("fig5_water"))
    assert [u.name for u in sc.units] == ["arm"]
    sc = dataclasses.replace(sc, stop_time=0.3)
    res = run_scene(sc)
    assert res.steps == 300
    l1 = res.column("arm.l[1]")
    assert abs(l1[200]) < 1e-4 and l1[-1] > 0.02        # rises after the step at 0.2 s
    assert np.all(res.column("arm.tau_e[1]")[res.time >= 0.2] == 25.0)


def test_input_extrapolation_on_the_arm_changes_little() -> None:
    """First-order extrapolation of the PID force into the arm (canInterpolateInputs):
    runs, and stays within 2e-5 m of the plain scheme at this step."""
    sc = with_python_pid(short_fig7(stop=0.24))
    a = run_scene(sc)
    b = run_scene(dataclasses.replace(sc, extrapolate_inputs=True))
    d = np.abs(a.column("arm.l[1]") - b.column("arm.l[1]")).max()
    assert 0.0 < d < 2e-5
