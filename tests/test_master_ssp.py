"""The Fig. 7 closed loop as an SSP package: it runs with fmpy's SSP simulator and equals the
master under the same (delayed Jacobi) schedule."""
from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from contarm import paths
from contarm.cosim.master import run_scene
from contarm.cosim.scene import load_scene, with_step
from contarm.cosim.ssp import run_ssp, write_ssp

pytestmark = pytest.mark.skipif(not paths.have_fmus(), reason="build the FMUs first: bash scripts/build.sh")

SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"


@pytest.fixture(scope="module")
def scene_and_ssp(tmp_path_factory: pytest.TempPathFactory):
    sc = load_scene(paths.scene_file("fig7"))
    sc = dataclasses.replace(with_step(sc, 2e-5, 2e-5), stop_time=0.24)
    return sc, write_ssp(sc, tmp_path_factory.mktemp("ssp") / "fig7.ssp")


def test_package_connects_every_input(scene_and_ssp) -> None:
    sc, path = scene_and_ssp
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    assert names == {"SystemStructure.ssd", "resources/ContinuumArm.fmu",
                     "resources/JointPID.fmu"}
    system = root.find(f"{SSD}System")
    ends = {(c.get("endElement"), c.get("endConnector"))
            for c in system.find(f"{SSD}Connections")}
    inputs = {(comp.get("name"), c.get("name"))
              for comp in system.find(f"{SSD}Elements")
              for c in comp.find(f"{SSD}Connectors") if c.get("kind") == "input"}
    assert inputs == {("pid", f"{v}[{i}]") for v in ("r", "y", "ydot") for i in (1, 2, 3)} | \
        {("arm", f"{v}[{i}]") for v in ("tau_e", "F_tip") for i in (1, 2, 3)}
    assert inputs <= ends


def test_fmpy_ssp_equals_the_master_under_its_schedule(scene_and_ssp) -> None:
    sc, path = scene_and_ssp
    ssp = run_ssp(sc, path)
    assert len(ssp["time"]) == 12000
    same = run_scene(dataclasses.replace(sc, algorithm="delayed-jacobi", rollback=False))
    # bit for bit, but for the last step: fmpy's SSP simulator gives the FMUs no stop time,
    # so the arm (overstep on, the default) steps past the end and interpolates there, where
    # the master's arm, told the stop time, stops on it (a difference at the solver's error)
    for v in ("arm.l[1]", "arm.l[2]", "arm.phi", "pid.u[1]"):
        assert np.array_equal(ssp[v][:-1], same.column(v)[1:-1]), v
        assert ssp[v][-1] == pytest.approx(same.column(v)[-1], rel=1e-8, abs=1e-10), v
    # the parameters reached the FMUs: in water, with the PID's clamp
    assert ssp["pid.u[1]"].max() == 50.0
    assert 0.025 < ssp["arm.l[1]"][-1] < 0.032
    # fmpy's schedule reads the PID after its step (no derivative term, one step late):
    # a different loop from the master's own schedule, by about a millimetre here
    own = run_scene(sc)
    d = np.abs(ssp["arm.l[1]"] - own.column("arm.l[1]")[1:]).max()
    assert 1e-5 < d < 5e-3
