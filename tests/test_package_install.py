"""`pip install .` gives a package that works outside the checkout: it imports, says clearly
what is missing when it cannot find the built FMUs, and runs an FMU when told where they are.

The sources (pyproject.toml and contarm/) are copied to a scratch directory first, so that
the build does not write into the checkout, then installed with pip --target (no
dependencies, no build isolation: offline and quick), and used from another directory.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from contarm import paths

ROOT = paths.checkout_root()


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    assert ROOT is not None
    tmp = tmp_path_factory.mktemp("install")
    src = tmp / "src"
    src.mkdir()
    shutil.copy(ROOT / "pyproject.toml", src)
    shutil.copytree(ROOT / "contarm", src / "contarm",
                    ignore=shutil.ignore_patterns("__pycache__"))
    site = tmp / "site"
    r = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps",
                        "--no-build-isolation", "--target", str(site), str(src)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert (site / "contarm" / "cosim" / "fmu.py").is_file()
    return site


def _python(site: Path, cwd: Path, args: list[str], **env: str
            ) -> subprocess.CompletedProcess[str]:
    clean = {k: v for k, v in os.environ.items() if not k.startswith("CONTARM_")}
    clean.update(PYTHONPATH=str(site), **env)
    return subprocess.run([sys.executable, *args], cwd=cwd, env=clean, capture_output=True,
                          text=True, timeout=120)


PROBE = """
import contarm
from contarm import paths
print(contarm.__file__)
print(paths.checkout_root())
try:
    paths.arm_fmu()
except contarm.MissingFileError as exc:
    print("ERROR", exc)
"""


def test_imports_outside_the_checkout_and_names_what_is_missing(installed: Path,
                                                                tmp_path: Path) -> None:
    r = _python(installed, tmp_path, ["-c", PROBE])
    assert r.returncode == 0, r.stderr
    where, root, error = r.stdout.splitlines()
    assert Path(where).is_relative_to(installed)       # the installed copy, not the checkout
    assert root == "None"
    assert error.startswith("ERROR ") and "outside a source checkout" in error
    assert "CONTARM_BUILD_DIR" in error


def test_a_missing_fmu_names_the_file_and_how_to_build_it(installed: Path,
                                                          tmp_path: Path) -> None:
    r = _python(installed, tmp_path, ["-c", PROBE], CONTARM_BUILD_DIR=str(tmp_path))
    error = r.stdout.splitlines()[-1]
    assert error == (f"ERROR {tmp_path / 'ContinuumArm.fmu'} not found (the ContinuumArm FMU): "
                     "build it in a checkout with `bash scripts/build.sh`, or set "
                     "CONTARM_BUILD_DIR to a build directory that holds it")


def test_commands_fail_cleanly_without_a_build(installed: Path, tmp_path: Path) -> None:
    """A one-line error and exit code 2, no traceback."""
    for verb in (["bench", "core"], ["run-all"], ["extreme"]):
        r = _python(installed, tmp_path, ["-m", "contarm", *verb])
        assert r.returncode == 2, (verb, r.stdout, r.stderr)
        assert r.stderr.startswith("error: ") and "Traceback" not in r.stderr, r.stderr
        assert "CONTARM_" in r.stderr


@pytest.mark.skipif(not paths.have_fmus(), reason="build the FMUs first: bash scripts/build.sh")
def test_runs_the_fmu_when_told_where_the_build_is(installed: Path, tmp_path: Path) -> None:
    code = ("from contarm import FMU, Status\n"
            "f = FMU()\n"
            "assert f.setup({'in_water': True}) == Status.OK\n"
            "vr = f.vrs(['tau_e[1]', 'l[1]'])\n"
            "f.set_real(vr[:1], [25.0])\n"
            "assert all(f.do_step(1e-3) == Status.OK for _ in range(100))\n"
            "print(f.path, f.t, f.get_real(vr[1:])[0])\n"
            "f.close()\n")
    r = _python(installed, tmp_path, ["-c", code], CONTARM_BUILD_DIR=str(paths.build_dir()))
    assert r.returncode == 0, r.stderr
    fmu, t, l1 = r.stdout.split()
    assert Path(fmu) == paths.arm_fmu() and abs(float(t) - 0.1) < 1e-12
    assert float(l1) > 1e-4                  # 25 N for 0.1 s elongates actuator 1
