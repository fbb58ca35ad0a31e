"""The command line against a hostile user (docs/scenes.md, the limits and interrupts): one clear line and a non-zero exit,
never a traceback; outputs written whole or not at all; scene values checked when the scene
is loaded; sweeps that resume with NaN in their design.
"""
from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from contarm import paths
from contarm.atomic import atomic_path, write_text_atomic
from contarm.cli import INTERRUPTED, main
from contarm.cosim.scene import MAX_ROWS, MAX_STEPS, SceneError, load_scene, with_stop

ROOT = paths.checkout_root()
HAVE = paths.have_fmus()
needs_fmus = pytest.mark.skipif(not HAVE, reason="build the FMUs first: bash scripts/build.sh")


def scene_file(tmp_path: Path, name: str = "fig5_water", **changes: Any) -> Path:
    """A copy of a scene of scenarios/ with top-level keys changed, its FMU paths absolute."""
    text = paths.scene_file(name).read_text().replace('"../build/', f'"{paths.build_dir()}/')
    lines = []
    for ln in text.splitlines():
        key = ln.split("=", 1)[0].strip()
        if key in changes and not ln.startswith((" ", "\t")):
            ln = f"{key} = {changes.pop(key)}"
        lines.append(ln)
    head = [f"{k} = {v}" for k, v in changes.items()]
    p = tmp_path / f"{name}.toml"
    p.write_text("\n".join(head + lines) + "\n")
    return p


def one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err and len(err.splitlines()) == 1, err
    return err


# ---- atomic outputs ---------------------------------------------------------------------

def test_atomic_path_leaves_the_old_file_on_an_interrupt(tmp_path: Path) -> None:
    target = tmp_path / "a" / "out.csv"
    write_text_atomic(target, "old\n")
    with pytest.raises(KeyboardInterrupt):
        with atomic_path(target) as tmp:
            tmp.write_text("half of the new")
            raise KeyboardInterrupt
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in target.parent.iterdir()) == ["out.csv"]   # no temp left
    with atomic_path(target) as tmp:
        tmp.write_text("new\n")
    assert target.read_text() == "new\n"


@needs_fmus
def test_ctrl_c_while_run_writes_its_csv(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    """Ctrl-C in the middle of the CSV left a cut-short CSV that ended on a complete line
    (127,802 of 1,000,001 rows), with a KeyboardInterrupt traceback."""
    scene = scene_file(tmp_path, stop_time=0.3)
    real = np.savetxt

    def interrupted(fname: Any, X: Any, *a: Any, **k: Any) -> None:
        real(fname, X[: len(X) // 3], *a, **k)          # a third of the rows, then Ctrl-C
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savetxt", interrupted)
    out = tmp_path / "out"
    assert main(["run", str(scene), "--out", str(out), "--quiet"]) == INTERRUPTED
    assert one_line_error(capsys).startswith("interrupted:")
    d = out / "fig5_water"
    assert not (d / "fig5_water.csv").exists()
    assert not d.exists() or not any(p.suffix == ".tmp" for p in d.iterdir())
    monkeypatch.setattr(np, "savetxt", real)
    assert main(["run", str(scene), "--out", str(out), "--quiet"]) == 0
    assert len((d / "fig5_water.csv").read_text().splitlines()) == 1 + 301
    assert json.loads((d / "metrics.json").read_text())["stop_time"] == 0.3
    names = {p.name for p in d.iterdir()}
    assert {"fig5_water.csv", "fig5_water.png", "metrics.json"} <= names
    assert not any(n.endswith(".tmp") for n in names)


@needs_fmus
def test_sigint_in_run_is_one_line(tmp_path: Path) -> None:
    """A real Ctrl-C (SIGINT) during a long run: exit 130, one line, no file cut short."""
    scene = scene_file(tmp_path, stop_time=3000.0)
    out = tmp_path / "out"
    p = subprocess.Popen([sys.executable, "-m", "contarm", "run", str(scene), "--out",
                          str(out), "--quiet"], cwd=ROOT, stderr=subprocess.PIPE, text=True,
                         env={**os.environ, "PYTHONPATH": str(ROOT)})
    time.sleep(6.0)                                     # imports done, running
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == INTERRUPTED, err
    assert "Traceback" not in err and err.strip().splitlines()[-1].startswith("interrupted:")
    d = out / "fig5_water"
    assert not d.exists() or not any(p.suffix == ".tmp" for p in d.iterdir())
    if (d / "fig5_water.csv").exists():          # the signal came after it was complete
        assert len((d / "fig5_water.csv").read_text().splitlines()) == 1 + 3000001


# ---- scene values checked at load -------------------------------------------------------

@needs_fmus
@pytest.mark.parametrize("name", ["fig5_water", "fig7_monolithic"])
def test_huge_stop_time_is_refused_at_load(tmp_path: Path, name: str,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    """stop_time = 1e300 was accepted: the monolithic master died of MemoryError building its
    output grid, the co-simulation master ran without end."""
    scene = scene_file(tmp_path, name, stop_time="1e300")
    with pytest.raises(SceneError, match="at most 1e\\+09 communication steps"):
        load_scene(scene)
    t0 = time.perf_counter()
    assert main(["run", str(scene), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert time.perf_counter() - t0 < 30
    assert "key 'stop_time'" in one_line_error(capsys)


@needs_fmus
def test_row_and_step_limits(tmp_path: Path) -> None:
    ok = load_scene(scene_file(tmp_path, step="1e-3", stop_time=(MAX_ROWS - 2) * 1e-3))
    assert ok.stop_time == pytest.approx(9999.998)
    with pytest.raises(SceneError, match="at most 1e\\+07 recorded rows"):
        load_scene(scene_file(tmp_path, step="1e-3", stop_time=(MAX_ROWS + 10) * 1e-3))
    # record_every thins the rows, not the steps
    every = load_scene(scene_file(tmp_path, step="1e-3", record_every=10,
                                  stop_time=(MAX_ROWS + 10) * 1e-3))
    assert every.record_every == 10
    with pytest.raises(SceneError, match="communication steps"):
        load_scene(scene_file(tmp_path, step="1e-6", record_every=1000000,
                              stop_time=(MAX_STEPS + 10) * 1e-6))
    with pytest.raises(SceneError, match="key '--stop'"):
        with_stop(ok, math.inf)
    with pytest.raises(SceneError, match="key '--stop'"):
        with_stop(ok, 1e300)


@needs_fmus
def test_sweep_stop_is_checked(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sweep", str(paths.scene_file("fig5_water")), "--out",
                 str(tmp_path / "s.parquet"), "--grid", "arm.C_n=1", "--stop", "1e300",
                 "--workers", "0", "--quiet"]) == 2
    assert "key '--stop'" in one_line_error(capsys)


@needs_fmus
def test_fmu_that_is_not_a_zip_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                    ) -> None:
    fake = tmp_path / "Fake.fmu"
    fake.write_text("not a zip archive\n")
    scene = tmp_path / "s.toml"
    scene.write_text(scene_file(tmp_path).read_text().replace(
        f'"{paths.build_dir()}/ContinuumArm.fmu"', f'"{fake}"'))
    assert main(["run", str(scene), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = one_line_error(capsys)
    assert f"{fake}: not an FMU that can be read (BadZipFile" in err


def test_scene_file_that_is_not_utf8(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                     ) -> None:
    scene = tmp_path / "latin1.toml"
    scene.write_bytes('title = "Fig. 5 à l\'eau"\nstop_time = 1.0\n'.encode("latin-1"))
    assert main(["run", str(scene), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert "not a text file in UTF-8" in one_line_error(capsys)
    assert main(["run", str(tmp_path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert "a directory" in one_line_error(capsys)


@needs_fmus
def test_integer_parameter_with_a_fraction(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                           ) -> None:
    """--set arm.n_quad=12.9 ran with 12 and recorded 12.9 in metrics.json."""
    out = tmp_path / "out"
    assert main(["run", str(scene_file(tmp_path, stop_time=0.3)), "--out", str(out), "--quiet",
                 "--set", "arm.n_quad=12.9"]) == 2
    err = one_line_error(capsys)
    assert "n_quad" in err and "an integral number" in err and "12.9" in err
    assert not (out / "fig5_water" / "metrics.json").exists()
    assert main(["run", str(scene_file(tmp_path, stop_time=0.3)), "--out", str(out), "--quiet",
                 "--set", "arm.n_quad=12"]) == 0


# ---- sweeps -----------------------------------------------------------------------------

@needs_fmus
def test_resumed_sweep_with_nan_in_its_design(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    """A resumed sweep was refused when a design value was NaN ("holds another sweep (run 0:
    arm.C_n = nan there)"): NaN never equals NaN."""
    out = tmp_path / "n.parquet"
    csv = tmp_path / "runs.csv"
    csv.write_text("arm.C_n\nnan\n0.6\n")
    argv = ["sweep", str(paths.scene_file("fig5_water")), "--out", str(out), "--csv", str(csv),
            "--stop", "0.25", "--workers", "0", "--quiet", "--no-plots"]
    assert main(argv) == 0
    first = capsys.readouterr().out
    assert "2 runs" in first and "0 were done before" in first
    assert main(argv) == 0, capsys.readouterr().err
    assert "2 were done before" in capsys.readouterr().out


@needs_fmus
def test_sweep_that_stops_before_the_metrics_step_warns(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A --stop before the scene's metric step time gave rows with status ok and every
    metric NaN, without a warning."""
    assert main(["sweep", str(paths.scene_file("fig5_water")), "--out",
                 str(tmp_path / "w.parquet"), "--grid", "arm.C_n=1", "--stop", "0.1",
                 "--workers", "0", "--quiet", "--no-plots"]) == 0
    err = capsys.readouterr().err
    assert "warning: the stop time 0.1 s is not after the metrics' step time 0.2 s" in err


@needs_fmus
def test_ctrl_c_in_sweep_is_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    import contarm.distributed.sweep as sw

    def interrupted(*a: Any, **k: Any) -> Any:
        raise KeyboardInterrupt

    monkeypatch.setattr(sw, "sweep", interrupted)
    assert main(["sweep", str(paths.scene_file("fig5_water")), "--out",
                 str(tmp_path / "i.parquet"), "--grid", "arm.C_n=1", "--workers", "0",
                 "--quiet"]) == INTERRUPTED
    assert "the same command runs the rest" in one_line_error(capsys)
