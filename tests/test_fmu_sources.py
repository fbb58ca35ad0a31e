"""Every FMU rebuilds from its archive alone, the FMI 2.0 way (docs/fmu.md, "Rebuilding"): the
binaries are removed, fmpy's own builder (`fmpy compile`, which reads <SourceFiles> of
modelDescription.xml and puts only sources/ and the FMI headers on the include path)
compiles a new one, and the rebuilt FMUs give bit-identical results on the Fig. 5 and
Fig. 7 scenes. sources/ is flat, lists no file twice and holds CVODE with its licence."""
from __future__ import annotations

import dataclasses
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

from contarm import paths
from contarm.cosim.master import run_scene
from contarm.cosim.scene import load_scene
from support import build

ROOT = Path(__file__).resolve().parents[1]
BUILD = build.BUILD
# the FMUs of the build; ContinuumArm3 joins when it is built
NAMES = [n for n in ("ContinuumArm", "JointPID", "ContinuumArm3")
         if n != "ContinuumArm3" or (BUILD / f"{n}.fmu").is_file()]
ARMS = [n for n in NAMES if n.startswith("ContinuumArm")]

pytestmark = pytest.mark.skipif(not paths.have_fmus(),
                                reason="build the FMUs first: bash scripts/build.sh")


def _names(fmu: Path) -> list[str]:
    with zipfile.ZipFile(fmu) as z:
        return z.namelist()


def _source_files(fmu: Path) -> list[str]:
    """The <File> names of every interface element (they must agree)."""
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    lists = [[f.get("name") for f in el.findall("SourceFiles/File")]
             for el in root if el.tag in ("CoSimulation", "ModelExchange")]
    assert lists and all(x == lists[0] for x in lists)
    return lists[0]


@pytest.fixture(scope="module")
def rebuilt(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """NAME -> the FMU rebuilt by `fmpy compile` from a copy of the archive without binaries/."""
    out = {}
    for name in NAMES:
        fmu = tmp_path_factory.mktemp(name) / f"{name}.fmu"
        with zipfile.ZipFile(BUILD / f"{name}.fmu") as zi, zipfile.ZipFile(fmu, "w") as zo:
            for item in zi.infolist():
                if not item.filename.startswith("binaries/"):
                    zo.writestr(item, zi.read(item))
        # (fmpy runs `cmake --build`, which reads the parallel level from the environment)
        r = subprocess.run([sys.executable, "-m", "fmpy.cli", "compile", str(fmu)],
                           capture_output=True, text=True,
                           env=dict(os.environ, CMAKE_BUILD_PARALLEL_LEVEL="2"))
        assert r.returncode == 0, f"fmpy compile {name}:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
        out[name] = fmu
    return out


@pytest.mark.parametrize("name", NAMES)
def test_sources_are_flat_and_listed(name: str) -> None:
    """Every .c file of sources/ is at its top and in <SourceFiles>, and every listed
    file is there; no FMI 3.0 buildDescription.xml (there is no FMI 3.0 interface)."""
    fmu = BUILD / f"{name}.fmu"
    names = _names(fmu)
    listed = _source_files(fmu)
    shipped = [n[len("sources/"):] for n in names if n.startswith("sources/") and n.endswith(".c")]
    assert "/" not in "".join(shipped)
    assert sorted(listed) == sorted(shipped) and len(set(listed)) == len(listed)
    assert "sources/buildDescription.xml" not in names
    assert f"binaries/linux64/{name}.so" in names


@pytest.mark.parametrize("name", NAMES)
def test_own_files_include_flat(name: str) -> None:
    """Our files in sources/ (those of fmu_src/) include each other by bare name, all
    shipped: one include directory suffices (the rebuild below compiles SUNDIALS' too).
    The FMI headers are the importer's, as FMI 2.0 has it."""
    fmu = BUILD / f"{name}.fmu"
    names = set(_names(fmu))
    ours = {p.name for p in (ROOT / "fmu_src").rglob("*.[ch]")}
    checked = 0
    with zipfile.ZipFile(fmu) as z:
        for n in sorted(names):
            if not n.startswith("sources/") or Path(n).name not in ours:
                continue
            checked += 1
            for inc in re.findall(r'^\s*#\s*include\s*"([^"]+)"', z.read(n).decode(), re.M):
                if not inc.startswith("fmi2"):
                    assert f"sources/{inc}" in names, f"{n} includes {inc}"
    assert checked > 10


def test_cvode_and_its_licence_are_in_the_arm_fmu() -> None:
    for name in ARMS:
        names = set(_names(BUILD / f"{name}.fmu"))
        for need in ["cvode.c", "nvector_serial.c", "sunmatrix_dense.c", "sunlinsol_dense.c",
                     "sunnonlinsol_newton.c", "sundials_context.c", "cvode/cvode.h",
                     "sundials/sundials_config.h", "sundials/sundials_export.h",
                     "SUNDIALS-LICENSE.txt"]:
            assert f"sources/{need}" in names, need
        with zipfile.ZipFile(BUILD / f"{name}.fmu") as z:
            lic = z.read("sources/SUNDIALS-LICENSE.txt").decode()
            config = z.read("sources/sundials/sundials_config.h").decode()
        assert "BSD" in lic and "Redistribution and use in source and binary forms" in lic
        version = re.search(r'#define SUNDIALS_VERSION "([\d.]+)"', config)
        assert version and version.group(1).startswith("6.")


def test_no_sundials_file_is_committed() -> None:
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                           check=True).stdout.split()
    pattern = re.compile(r"(^|/)(cvode\w*|sundials_\w+|nvector_\w+|sun(matrix|linsol|nonlinsol)_\w+)"
                         r"\.[ch]$")
    assert files and not [f for f in files if pattern.search(f)]


@pytest.mark.parametrize("name", NAMES)
def test_rebuilt_binary_is_a_new_one(rebuilt: dict[str, Path], name: str) -> None:
    """The rebuilt FMU carries a binary fmpy compiled (the build's own differs: LTO, flags)."""
    so = f"binaries/linux64/{name}.so"
    with zipfile.ZipFile(rebuilt[name]) as a, zipfile.ZipFile(BUILD / f"{name}.fmu") as b:
        assert a.read(so) != b.read(so)


@pytest.mark.slow
@pytest.mark.parametrize("scene", ["fig5_water", "fig5_air", "fig7"])
def test_rebuilt_fmus_give_bit_identical_scenes(rebuilt: dict[str, Path], scene: str) -> None:
    sc = load_scene(paths.scene_file(scene))
    swap = {"ContinuumArm.fmu": rebuilt["ContinuumArm"], "JointPID.fmu": rebuilt["JointPID"]}
    units = tuple(dataclasses.replace(u, fmu=swap[u.fmu.name]) if u.fmu else u for u in sc.units)
    a = run_scene(sc)
    b = run_scene(dataclasses.replace(sc, units=units))
    assert a.values.shape == b.values.shape and np.ptp(a.column("arm.l[1]")) > 0.01
    assert np.array_equal(a.values, b.values)


@pytest.mark.parametrize("name", ARMS)
def test_rebuilt_arm_gives_the_same_default_experiment(rebuilt: dict[str, Path], name: str) -> None:
    """Every arm FMU (ContinuumArm3 too, which no scene above uses) over its default experiment."""
    from fmpy import simulate_fmu
    a = simulate_fmu(str(BUILD / f"{name}.fmu"))
    b = simulate_fmu(str(rebuilt[name]))
    assert a.dtype == b.dtype and len(a) == len(b) > 100
    assert max(np.ptp(a[n]) for n in a.dtype.names[1:]) > 0   # something moves
    assert all(np.array_equal(a[n], b[n]) for n in a.dtype.names)
