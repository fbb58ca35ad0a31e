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
    assert (d / "fig5_water.svg").read_text().lstrip().startswith("<?xml")   # and a vector copy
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


def _scene_dir(tmp_path: Path, names: tuple[str, ...]) -> Path:
    """The named scene files, copied with their FMU paths made absolute."""
    scen = tmp_path / "scenarios"
    scen.mkdir(exist_ok=True)
    for name in names:
        text = paths.scene_file(name).read_text()
        (scen / f"{name}.toml").write_text(text.replace('"../build/', f'"{paths.build_dir()}/'))
    return scen


def _git_state() -> tuple[str, dict[str, int]]:
    """`git status --porcelain` of the checkout and the mtimes of docs/results and
    docs/figures (a file rewritten with the same bytes would not show in git status)."""
    status = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain"],
                            capture_output=True, text=True, check=True).stdout
    docs = {str(f): f.stat().st_mtime_ns for d in ("docs/results", "docs/figures")
            for f in sorted((ROOT / d).iterdir())}
    return status, docs


@pytest.mark.skipif(not HAVE or ROOT is None or not (ROOT / ".git").exists(),
                    reason="needs the built FMUs and a git checkout")
def test_run_all_leaves_the_checkout_as_it_was(tmp_path: Path) -> None:
    """The main job's command (run-all, no --update-docs) writes under its output folder
    only: no tracked file changes, nothing in docs/results or docs/figures is rewritten."""
    scen = _scene_dir(tmp_path, ("fig5_air", "fig5_water"))
    before = _git_state()
    r = subprocess.run([sys.executable, "-m", "contarm", "run-all", "--scenarios", str(scen),
                        "--out", str(tmp_path / "out"), "--quiet"], cwd=ROOT,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert _git_state() == before
    assert (tmp_path / "out" / "summary.md").is_file()


@pytest.mark.skipif(not HAVE, reason="build the FMUs first: bash scripts/build.sh")
def test_update_docs_writes_the_table_and_the_figures(tmp_path: Path) -> None:
    scen = _scene_dir(tmp_path, ("fig5_air", "fig5_water"))
    out, res, figs = tmp_path / "out", tmp_path / "results", tmp_path / "figures"
    assert main(["run-all", "--scenarios", str(scen), "--out", str(out), "--quiet",
                 "--update-docs", "--results", str(res), "--figures", str(figs)]) == 0
    assert (res / "summary.md").read_text().startswith("# Our numbers beside the paper's")
    assert sorted(f.name for f in figs.iterdir()) == ["fig5.png", "fig5.svg"]


@pytest.mark.skipif(not HAVE, reason="build the FMUs first: bash scripts/build.sh")
def test_a_variant_has_its_own_folder_title_and_no_notes(tmp_path: Path) -> None:
    """A water run of fig5_air goes to out/fig5_air+arm.in_water=true/, is not titled "in
    air" and does not carry the notes written for the air run."""
    scen = _scene_dir(tmp_path, ("fig5_air",))
    out = tmp_path / "out"
    assert main(["run", str(scen / "fig5_air.toml"), "--set", "arm.in_water=true",
                 "--out", str(out), "--quiet"]) == 0
    assert not (out / "fig5_air").exists()                   # the baseline is not touched
    d = out / "fig5_air+arm.in_water=true"
    m = json.loads((d / "metrics.json").read_text())
    assert "in air" not in m["title"] and "arm.in_water = true" in m["title"]
    assert m["notes"] == {} and m["parameters_set"] == {"arm.in_water": True}
    assert (d / "fig5_air+arm.in_water=true.png").is_file()
    # the water run settles lower than the air run's about 0.0316 m (buoyancy)
    assert m["metrics"]["arm.l[1]"]["final"] < 0.0313
