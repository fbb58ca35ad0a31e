"""The Fig. 7 closed loop as an SSP package that other tools run (docs/scenes.md): fmpy's SSP
simulator and ecos (ecospy) load it and give the same result, bit for bit, and both equal the
master on the same system (Signal units for the reference inputs) under the same schedule
(delayed Jacobi); the Boolean parameter reaches the FMUs in both."""
from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

from contarm import paths
from contarm.cosim.master import run_scene
from contarm.cosim.scene import Scene, load_scene, with_parameters, with_step
from contarm.cosim.ssp import PARAMETER_SET, master_as_ssp, run_ecos, run_fmpy, write_ssp

pytestmark = pytest.mark.skipif(not paths.have_fmus(), reason="build the FMUs first: bash scripts/build.sh")

SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"
ARM_OUT = ["arm.l[1]", "arm.l[2]", "arm.l[3]", "arm.phi"]


def _fig7(stop: float) -> Scene:
    sc = load_scene(paths.scene_file("fig7"))
    return dataclasses.replace(with_step(sc, 2e-5, 2e-5), stop_time=stop)


@pytest.fixture(scope="module")
def scene_and_ssp(tmp_path_factory: pytest.TempPathFactory) -> tuple[Scene, Path]:
    sc = _fig7(0.24)
    return sc, write_ssp(sc, tmp_path_factory.mktemp("ssp") / "fig7.ssp")


@pytest.fixture(scope="module")
def fmpy_result(scene_and_ssp: tuple[Scene, Path]) -> dict[str, np.ndarray]:
    return run_fmpy(*scene_and_ssp)


def test_package_connects_every_input_from_a_component(scene_and_ssp) -> None:
    sc, path = scene_and_ssp
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    assert names == {"SystemStructure.ssd", "resources/ContinuumArm.fmu",
                     "resources/JointPID.fmu", "resources/Signal.fmu"}
    system = root.find(f"{SSD}System")
    assert system.find(f"{SSD}Connectors") is None      # no system-level connectors (ecos)
    comps = {c.get("name"): c for c in system.find(f"{SSD}Elements")}
    assert set(comps) == {"pid", "arm", "ref_pid_r1", "ref_pid_r2", "ref_pid_r3"}
    conns = list(system.find(f"{SSD}Connections"))
    assert all(c.get("startElement") in comps and c.get("endElement") in comps for c in conns)
    ends = {(c.get("endElement"), c.get("endConnector")) for c in conns}
    inputs = {(name, c.get("name")) for name, comp in comps.items()
              for c in comp.find(f"{SSD}Connectors") if c.get("kind") == "input"}
    assert inputs == {("pid", f"{v}[{i}]") for v in ("r", "y", "ydot") for i in (1, 2, 3)} | \
        {("arm", f"tau_e[{i}]") for i in (1, 2, 3)}    # F_tip, loose, has no connector
    assert inputs <= ends
    # the parameters inside each component, one named set; the Boolean as an ssv:Boolean
    arm_set = comps["arm"].find(f"{SSD}ParameterBindings/{SSD}ParameterBinding/"
                                f"{SSD}ParameterValues/{SSV}ParameterSet")
    assert arm_set.get("name") == PARAMETER_SET
    params = {p.get("name"): p[0] for p in arm_set.find(f"{SSV}Parameters")}
    assert params["in_water"].tag == f"{SSV}Boolean" and params["in_water"].get("value") == "true"
    ref = comps["ref_pid_r1"].find(f".//{SSV}Parameters")
    values = {p.get("name"): p[0].get("value") for p in ref}
    assert values == {"kind": "1", "t0": "0.2", "before": "0.0", "after": "0.031"}


def test_fmpy_ssp_equals_the_master_on_the_same_system(scene_and_ssp, fmpy_result) -> None:
    sc, _ = scene_and_ssp
    res = fmpy_result
    assert len(res["time"]) == 12000
    same = master_as_ssp(sc)
    for v in ARM_OUT + ["pid.u[1]"]:
        assert np.array_equal(res[v], same.column(v)[1:]), v
    # the reference step reached the PID at 0.2 s; the parameters reached the FMUs: in water,
    # with the PID's clamp
    r1 = res["pid.r[1]"]
    assert r1[9998] == 0.0 and r1[10000] == 0.031
    assert res["pid.u[1]"].max() == 50.0
    assert 0.025 < res["arm.l[1]"][-1] < 0.032
    # the tools' schedule reads the PID after its step (no derivative term, one step late):
    # a different loop from the master's own schedule, by about a millimetre here
    own = run_scene(sc)
    d = np.abs(res["arm.l[1]"] - own.column("arm.l[1]")[1:]).max()
    assert 1e-5 < d < 5e-3


def test_ecos_equals_fmpy_bit_for_bit(scene_and_ssp, fmpy_result) -> None:
    sc, path = scene_and_ssp
    ecos = run_ecos(sc, path, ARM_OUT + ["pid.u[1]", "pid.r[1]"])
    assert len(ecos["time"]) == len(fmpy_result["time"])
    assert np.allclose(ecos["time"], fmpy_result["time"] + sc.step, rtol=0, atol=1e-12)
    for v in ARM_OUT + ["pid.u[1]", "pid.r[1]"]:
        assert np.array_equal(ecos[v], fmpy_result[v]), v


def test_the_boolean_parameter_reaches_the_fmus_in_both_tools(tmp_path: Path) -> None:
    """in_water = false (in air) is honoured by fmpy and ecos alike: both equal the master in
    air, and differ from the same loop in water."""
    air = with_parameters(_fig7(0.21), {"arm.in_water": False})
    water = _fig7(0.21)
    path = write_ssp(air, tmp_path / "fig7_air.ssp")
    with zipfile.ZipFile(path) as z:
        assert b'<ssv:Boolean value="false"/>' in z.read("SystemStructure.ssd")
    f = run_fmpy(air, path)
    e = run_ecos(air, path, ARM_OUT)
    m_air, m_water = master_as_ssp(air), master_as_ssp(water)
    for v in ARM_OUT:
        assert np.array_equal(f[v], m_air.column(v)[1:]), v
        assert np.array_equal(e[v], m_air.column(v)[1:]), v
    d = np.abs(m_air.column("arm.l[1]") - m_water.column("arm.l[1]")).max()
    assert d > 1e-4   # buoyancy and drag: a different motion in water
