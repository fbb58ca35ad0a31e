"""The command line: --help, run (CSV with units, PNG, metrics.json) and run-all (summary)."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from contarm.cli import main

ROOT = Path(__file__).resolve().parents[1]
HAVE = (ROOT / "build" / "ContinuumArm.fmu").is_file() and \
    (ROOT / "build" / "JointPID.fmu").is_file()


def test_help() -> None:
    r = subprocess.run([sys.executable, "-m", "contarm", "--help"], capture_output=True,
                       text=True, cwd=ROOT)
    assert r.returncode == 0
    for word in ("run", "run-all", "steps", "ssp"):
        assert word in r.stdout


def test_bad_scene_is_a_clean_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("stop_time = 1.0\nstep = 1e-3\nunits = 3\n")
    assert main(["run", str(bad), "--out", str(tmp_path), "--quiet"]) == 2
    assert f"error: {bad}: key 'units': expected a table, got 3 (int)" in capsys.readouterr().err


@pytest.mark.skipif(not HAVE, reason="build the FMUs first: bash scripts/build.sh")
def test_run_and_run_all_write_their_files(tmp_path: Path) -> None:
    scen = tmp_path / "scenarios"
    scen.mkdir()
    for name in ("fig5_air", "fig5_water"):
        text = (ROOT / "scenarios" / f"{name}.toml").read_text()
        (scen / f"{name}.toml").write_text(text.replace('"../build/', f'"{ROOT}/build/'))
    out = tmp_path / "out"
    assert main(["run-all", "--scenarios", str(scen), "--out", str(out), "--quiet"]) == 0
    d = out / "fig5_water"
    head = (d / "fig5_water.csv").read_text().splitlines()[0]
    assert head.startswith("time [s],arm.l[1] [m],arm.l[2] [m],arm.l[3] [m],arm.phi [rad]")
    assert "arm.tau_e[1] [N]" in head
    rows = (d / "fig5_water.csv").read_text().splitlines()
    assert len(rows) == 1 + 1001
    assert (d / "fig5_water.png").stat().st_size > 20000
    m = json.loads((d / "metrics.json").read_text())
    assert m["paper"]["arm.l[1]"]["overshoot"] == 6.9
    assert 0.0 < m["metrics"]["arm.l[1]"]["overshoot"] < 20.0
    assert (out / "fig5.png").stat().st_size > 20000      # air and water overlaid
    summary = (out / "summary.md").read_text()
    assert "| fig5_air | `arm.l[1]` | overshoot |" in summary and "25.66 %" in summary
    assert "| fig5_water | `arm.phi` | overshoot |" in summary and "4.34 %" in summary
    shutil.rmtree(out)
