"""The command line: --help, run (CSV with units, PNG, metrics.json) and run-all (summary)."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from contarm import paths
from contarm.cli import BENCHES, DELEGATED, main

ROOT = paths.checkout_root()
HAVE = paths.have_fmus()
VERBS = ["run", "run-all", "steps", "ssp", "sweep", "fit", *DELEGATED, "bench"]


def test_help() -> None:
    r = subprocess.run([sys.executable, "-m", "contarm", "--help"], capture_output=True,
                       text=True, cwd=ROOT)
    assert r.returncode == 0
    listed = [ln.split()[0] for ln in r.stdout.splitlines()
              if ln.startswith("    ") and ln[4] != " "]
    assert listed == VERBS
    assert set(DELEGATED) >= {"report", "reference", "extreme", "workprecision", "stability",
                              "msf", "calibration", "arm3"}
    assert set(BENCHES) == {"core", "chain", "fmu", "arm3", "sweep", "viz"}


@pytest.mark.parametrize("verb", VERBS[:-1] + [f"bench {b}" for b in BENCHES])
def test_every_verb_has_help(verb: str) -> None:
    """`python -m contarm VERB --help`: the verb's own usage line, exit 0."""
    r = subprocess.run([sys.executable, "-m", "contarm", *verb.split(), "--help"],
                       capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(f"usage: python -m contarm {verb} ")


def test_unknown_option_is_an_error() -> None:
    r = subprocess.run([sys.executable, "-m", "contarm", "run", "x.toml", "--bogus"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "unrecognized arguments: --bogus" in r.stderr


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
        text = paths.scene_file(name).read_text()
        build = paths.build_dir()
        (scen / f"{name}.toml").write_text(text.replace('"../build/', f'"{build}/'))
    out = tmp_path / "out"
    results = tmp_path / "results"
    assert main(["run-all", "--scenarios", str(scen), "--out", str(out), "--quiet",
                 "--results", str(results)]) == 0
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
    # the same table as a measured table, with its provenance line
    doc = (results / "summary.md").read_text().splitlines()
    assert doc[0] == "# Our numbers beside the paper's" and doc[2].startswith("Measured ")
    assert "\n".join(doc[4:]).strip() == summary.split("\n", 1)[1].strip()
    shutil.rmtree(out)
