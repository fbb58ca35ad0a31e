"""The arm's shape for pictures (contarm/viz/shape.py): the C core's poses
through the binding agree with the numpy twin to 1e-12 m in exact and msf kinematics, for one
and three sections; the actuator lines have the actuators' lengths L0 + l_i; the end plates
and the tip are the FMUs' p_end and p_tip to round-off."""
from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from contarm.model import chain_twin
from contarm.model.params import KINEMATICS_MSF, ArmParams
from contarm.viz.shape import ALPHA, arm_shape, bending_plane
from support import build
from support.build import ROOT

ARM3_FMU = build.fmu("ContinuumArm3")
ARM1_FMU = build.fmu("ContinuumArm")


def _samples(n: int, k: int, seed: int, p: ArmParams = ArmParams()) -> np.ndarray:
    """k joint vectors of an n-section arm inside the limits, plus a straight one."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(p.l_min, p.l_max, size=(k, 3 * n))
    return np.vstack([q, np.full((1, 3 * n), 0.01)])


ARMS = {
    "1 exact": [ArmParams()],
    "1 msf": [ArmParams(kinematics=KINEMATICS_MSF)],
    "3 exact": [ArmParams(), ArmParams(L0=0.15, r=0.011), ArmParams(L0=0.12, r=0.009)],
    "3 msf": [ArmParams(kinematics=KINEMATICS_MSF)] * 3,
}


@pytest.mark.parametrize("name", ARMS)
def test_shape_matches_the_numpy_twin(core, name: str) -> None:
    ps = ARMS[name]
    n = len(ps)
    q = _samples(n, 6, seed=n + len(name))
    sh = arm_shape(ps, q, n_points=7)
    worst = 0.0
    for k in range(len(q)):
        for j in range(n):
            for m, xi in enumerate(sh.xi):
                R, p = chain_twin.chain_pose(ps, q[k], j + 1, float(xi))
                worst = max(worst, np.abs(sh.backbone[k, j, m] - p).max(),
                            np.abs(sh.frames[k, j, m] - R).max() * ps[j].r)
                for i, a in enumerate(ALPHA):
                    act = p + ps[j].r * R @ np.array([math.cos(a), math.sin(a), 0.0])
                    worst = max(worst, np.abs(sh.actuators[k, j, i, m] - act).max())
        tip = chain_twin.tip_position(ps, q[k])
        assert np.abs(sh.tip[k] - tip).max() < 1e-12
    assert worst < 1e-12, worst
    # the plates: the base at the origin, each end plate the slice at xi = 1
    assert np.all(sh.plate_centres[:, 0] == 0.0)
    assert np.array_equal(sh.plate_centres[:, 1:], sh.backbone[:, :, -1])


@pytest.mark.parametrize("n", [1, 3])
def test_actuator_lines_have_the_actuator_lengths(core, n: int) -> None:
    """Exact kinematics: the line of actuator i is a circular arc of length L0 + l_i (the
    joint coordinate); the polyline of 2001 points is shorter by its chord error only."""
    ps = [ArmParams()] * n
    q = _samples(n, 3, seed=5)
    sh = arm_shape(ps, q, n_points=2001)
    for k in range(len(q)):
        for j in range(n):
            for i in range(3):
                seg = np.diff(sh.actuators[k, j, i], axis=0)
                length = np.linalg.norm(seg, axis=1).sum()
                assert length == pytest.approx(ps[j].L0 + q[k, 3 * j + i], abs=2e-8)
            arc = np.linalg.norm(np.diff(sh.backbone[k, j], axis=0), axis=1).sum()
            s, _, _ = chain_twin.section_shapes(ps, q[k])[j]
            assert arc == pytest.approx(s, abs=2e-8)
            # the rim of every plate passes through the actuators' ends
            rim = sh.plate_rims[k, j + 1]
            for i in range(3):
                d = np.linalg.norm(rim - sh.actuators[k, j, i, -1], axis=1).min()
                assert d < 2 * math.pi * ps[j].r / (rim.shape[0] - 1)


def _fmu_run(fmu, n: int, kind: str):
    tau = {f"tau_e[{k}]": 14.0 for k in range(1, 3 * n + 1)}
    tau["tau_e[1]"] = 22.0
    if n == 3:
        tau["tau_e[4]"] = 6.0
    start = {**tau, "in_water": True}
    if n == 3:
        start.update({f"l_start[{k}]": 0.02 for k in range(1, 10)})
    outs = [f"l[{k}]" for k in range(1, 3 * n + 1)] + \
        [f"p_end[{k}]" for k in range(1, 3 * n + 1)] + ["p_tip[1]", "p_tip[2]", "p_tip[3]"]
    return simulate_fmu(str(fmu), stop_time=0.3, output_interval=0.01, fmi_type=kind,
                        start_values=start, output=outs)


@pytest.mark.parametrize("kind", ["CoSimulation", "ModelExchange"])
@pytest.mark.parametrize("n", [1, 3])
def test_p_end_of_the_fmus_is_the_shape_of_the_recorded_l(core, n: int, kind: str) -> None:
    fmu = ARM1_FMU if n == 1 else ARM3_FMU
    if not fmu.exists():
        pytest.fail(f"{fmu} missing: bash scripts/build.sh")
    res = _fmu_run(fmu, n, kind)
    q = np.column_stack([res[f"l[{k}]"] for k in range(1, 3 * n + 1)])
    p_end = np.column_stack([res[f"p_end[{k}]"] for k in range(1, 3 * n + 1)])
    p_tip = np.column_stack([res[f"p_tip[{k}]"] for k in (1, 2, 3)])
    assert np.ptp(q[:, 0]) > 1e-3                     # the arm moved
    ps = [ArmParams(in_water=True)] * n
    sh = arm_shape(ps, q, n_points=3)
    scale = 1e-15 * 4
    assert np.abs(sh.ends - p_end).max() <= scale
    assert np.abs(sh.tip - p_tip).max() <= scale
    assert np.array_equal(p_end[:, -3:], p_tip)      # p_end of section N is p_tip
    if n == 3:                                        # the sections' ends differ
        assert np.linalg.norm(p_end[:, 0:3] - p_end[:, 3:6], axis=1).min() > 0.15


def test_bending_plane() -> None:
    ps = [ArmParams()] * 3
    sh = arm_shape(ps, np.array([[0.03, 0.0, 0.0, 0.0, 0.03, 0.03, 0.03, 0.0, 0.0]]), 9)
    u = bending_plane(sh.backbone)
    assert u is not None and np.allclose(u, [1.0, 0.0, 0.0])   # bends in the x-z plane
    sh = arm_shape(ps, np.array([[0.03, 0.0, 0.0, 0.0, 0.03, 0.0, 0.0, 0.0, 0.03]]), 9)
    assert bending_plane(sh.backbone) is None                   # a 3D shape
    assert np.allclose(bending_plane(np.zeros((4, 3))), [1.0, 0.0, 0.0])   # straight


def test_shape_rejects_wrong_sizes(core) -> None:
    with pytest.raises(ValueError, match="3N = 9"):
        arm_shape([ArmParams()] * 3, np.zeros(3))
    with pytest.raises(ValueError, match="at least 2"):
        arm_shape([ArmParams()], np.zeros(3), n_points=1)


def test_p_end_in_the_ssp_and_modelica_layers() -> None:
    """The SSP package lists the arm's outputs from its modelDescription.xml: p_end[1..9] of
    ContinuumArm3 among them; the Modelica Section outputs p_end[3], its tip."""
    import re
    import xml.etree.ElementTree as ET

    from contarm import paths
    from contarm.cosim.scene import load_scene
    from contarm.cosim.ssp import ssd_text

    root = ET.fromstring(ssd_text(load_scene(paths.scene_file("arm3_closed_loop"))))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    arm = [c for c in root.iter(f"{{{ns['ssd']}}}Component") if c.get("name") == "arm"][0]
    kinds = {c.get("name"): c.get("kind") for c in arm.iter(f"{{{ns['ssd']}}}Connector")}
    assert all(kinds[f"p_end[{k}]"] == "output" for k in range(1, 10))
    assert "p_end[10]" not in kinds
    mo = (ROOT / "modelica" / "ContinuumArm" / "Components" / "Section.mo").read_text()
    assert re.search(r"Interfaces\.LengthOutput p_end\[3\]", mo)
    assert re.search(r"^\s*p_end = p_tip;", mo, re.M)
