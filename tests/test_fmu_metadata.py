"""What users and tools read from the FMUs besides the variables (docs/tools.md): author,
version (pyproject.toml's, the one source), copyright and licence (the repository's LICENSE,
shipped in every FMU), a reproducible generationDateAndTime, display units, the solver
statistics as local variables, described log categories."""
from __future__ import annotations

import os
import re
import subprocess
import tomllib
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

from support import build
from support.build import ROOT

FMUS = {"ContinuumArm": build.fmu("ContinuumArm"), "JointPID": build.fmu("JointPID")}
GENERATORS = {"ContinuumArm": build.BIN / "gen_model_description",
              "JointPID": build.BIN / "pid_gen_md"}
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
LICENSE = (ROOT / "LICENSE").read_bytes()


def _root(fmu: Path) -> ET.Element:
    with zipfile.ZipFile(fmu) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


def _generate(name: str, tmp_path: Path, epoch: str | None) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k != "SOURCE_DATE_EPOCH"}
    if epoch is not None:
        env["SOURCE_DATE_EPOCH"] = epoch
    return subprocess.run([str(GENERATORS[name]), "xml", str(tmp_path / "md.xml")], env=env,
                          capture_output=True, text=True)


@pytest.mark.parametrize("name", FMUS)
def test_version_date_author_copyright_licence(name: str) -> None:
    a = _root(FMUS[name]).attrib
    assert a["version"] == PYPROJECT["project"]["version"]
    assert a["generationDateAndTime"] == PYPROJECT["tool"]["contarm"]["release-date"]
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", a["generationDateAndTime"])
    assert a["author"] == "The contarm developers"
    year = a["generationDateAndTime"][:4]
    assert a["copyright"] == f"Copyright (c) {year} The contarm developers"
    assert f"Copyright (c) {year}, The contarm developers".encode() in LICENSE
    assert b"BSD 3-Clause License" in LICENSE and a["license"].startswith("BSD-3-Clause")
    with zipfile.ZipFile(FMUS[name]) as z:
        assert z.read("documentation/licenses/contarm-LICENSE.txt") == LICENSE
        for path in re.findall(r"documentation/licenses/[\w.-]+", a["license"]):
            assert path in z.namelist(), path


@pytest.mark.parametrize("name", FMUS)
def test_source_date_epoch_sets_the_generation_date(name: str, tmp_path: Path) -> None:
    """Reproducible builds: SOURCE_DATE_EPOCH, when set, is the date; without it the release
    date of the version (so the committed copy stays current); a bad value fails the build."""
    assert _generate(name, tmp_path, "1765843200").returncode == 0
    text = (tmp_path / "md.xml").read_text()
    assert 'generationDateAndTime="2025-12-16T00:00:00Z"' in text
    assert _generate(name, tmp_path, None).returncode == 0
    assert (tmp_path / "md.xml").read_bytes() == \
        zipfile.ZipFile(FMUS[name]).read("modelDescription.xml")
    bad = _generate(name, tmp_path, "yesterday")
    assert bad.returncode == 1 and "SOURCE_DATE_EPOCH = 'yesterday'" in bad.stderr


def test_display_units_mm_and_deg() -> None:
    root = _root(FMUS["ContinuumArm"])
    units = {u.get("name"): u for u in root.find("UnitDefinitions")}
    mm = units["m"].find("DisplayUnit")
    deg = units["rad"].find("DisplayUnit")
    assert mm.get("name") == "mm" and float(mm.get("factor")) == 1000.0
    assert deg.get("name") == "deg" and float(deg.get("factor")) == 180.0 / 3.141592653589793
    types = {t.get("name"): t[0] for t in root.find("TypeDefinitions")}
    assert types["Modelica.Units.SI.Length"].get("displayUnit") == "mm"
    assert types["Modelica.Units.SI.Angle"].get("displayUnit") == "deg"
    svs = {sv.get("name"): sv for sv in root.find("ModelVariables")}
    assert svs["phi"][0].get("declaredType") == "Modelica.Units.SI.Angle"
    assert svs["l[1]"][0].get("declaredType") == "Modelica.Units.SI.Length"
    # physics: phi >= 0, s > 0, E_kin >= 0; l scaled by the actuator stroke l_max - l_min
    assert svs["phi"][0].get("min") == "0" and svs["E_kin"][0].get("min") == "0"
    assert svs["s"][0].get("min") == "0"
    assert float(svs["l[2]"][0].get("nominal")) == pytest.approx(0.044, abs=0)


def test_solver_statistics_are_local() -> None:
    root = _root(FMUS["ContinuumArm"])
    svs = list(root.find("ModelVariables"))
    names = ["n_steps", "n_rhs_evals", "n_jac_evals", "n_err_test_fails", "n_restarts",
             "n_limit_events"]
    stats = [(i + 1, sv) for i, sv in enumerate(svs) if sv.get("name") in names]
    assert len(stats) == len(names)
    listed = {int(u.get("index")) for part in root.find("ModelStructure") for u in part}
    for index, sv in stats:
        assert (sv.get("causality"), sv.get("variability"), sv.get("initial")) == \
            ("local", "discrete", "calculated")
        assert sv[0].tag == "Integer" and sv[0].get("min") == "0"
        assert index not in listed
    assert all(sv.get("causality") != "output" or sv[0].tag == "Real" for sv in svs)


@pytest.mark.parametrize("name", FMUS)
def test_every_log_category_is_described(name: str) -> None:
    cats = list(_root(FMUS[name]).find("LogCategories"))
    assert cats and all(c.get("description") for c in cats)


@pytest.mark.parametrize("name", FMUS)
def test_reference_result_of_the_default_experiment(name: str) -> None:
    """documentation/reference.csv is what the FMU gives over its default experiment, bit for
    bit (made at build time by running the built FMU); the SVG plots it."""
    from contarm.cosim.fmu_reference import csv_text, run_default_experiment

    with zipfile.ZipFile(FMUS[name]) as z:
        csv = z.read("documentation/reference.csv").decode()
        svg = z.read("documentation/reference.svg").decode()
    names, rows = run_default_experiment(FMUS[name])
    assert csv == csv_text(names, rows)
    de = _root(FMUS[name]).find("DefaultExperiment")
    assert rows[0, 0] == float(de.get("startTime")) and rows[-1, 0] == float(de.get("stopTime"))
    outputs = [sv.get("name") for sv in _root(FMUS[name]).find("ModelVariables")
               if sv.get("causality") == "output" and sv[0].tag == "Real"]
    assert csv.splitlines()[0] == ",".join(["time"] + outputs)
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    assert all(f">{n}<" in svg or n in svg for n in outputs)
    if name == "ContinuumArm":   # in air, no force: the arm sags under its weight, stays straight
        l1 = rows[:, names.index("l[1]")]
        assert l1[-1] < 0 and np.allclose(rows[:, names.index("phi")], 0, atol=1e-12)
