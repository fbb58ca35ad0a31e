"""Sweeps (contarm.distributed): designs, runs on a real LocalCluster of worker processes
against the same runs done serially, failures as rows, interruption and restart."""
from __future__ import annotations

import dataclasses
import os
import shutil
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import pytest

from contarm import paths
from contarm.analysis.metrics import scene_metrics
from contarm.cli import main
from contarm.cosim.master import run_scene
from contarm.cosim.scene import Scene, load_scene, with_parameters
from contarm.distributed import design as dz
from contarm.distributed.cluster import Executor
from contarm.distributed.runner import METRIC_FIELDS, Pool, run_row
from contarm.distributed.sweep import SweepError, parts_dir, read_results, sweep

HAVE = paths.have_fmus()
needs_fmus = pytest.mark.skipif(not HAVE, reason="build the FMUs first: bash scripts/build.sh")


def short(name: str, stop: float) -> Scene:
    return dataclasses.replace(load_scene(paths.scene_file(name)), stop_time=stop)


def serial(scene: Scene, sets: dict[str, Any]) -> tuple[Any, dict[str, Any]]:
    """The run done the plain way, in this process: run_scene on fresh instances."""
    res = run_scene(with_parameters(scene, sets))
    assert scene.metrics is not None
    m = scene_metrics(res.time, {v: res.column(v) for v in scene.metrics.variables},
                      scene.metrics.step_time)
    return res, m


# ---- designs (no cluster) ------------------------------------------------------------------

def test_grid_is_every_combination_last_axis_fastest() -> None:
    d = dz.grid(["arm.C_n=0.4:1.6:4", "arm.C_top=0,1.17", "arm.in_water=true"])
    assert d.names == ("arm.C_n", "arm.C_top", "arm.in_water") and d.kind == "grid"
    assert len(d.rows) == 8
    assert [r["arm.C_top"] for r in d.rows[:4]] == [0, 1.17, 0, 1.17]
    assert [r["arm.C_n"] for r in d.rows[::2]] == [0.4, 0.8, 1.2, 1.6]  # 1.2, not 1.2000000000000002
    assert all(r["arm.in_water"] is True for r in d.rows)


def test_latin_hypercube_puts_one_sample_in_each_stratum() -> None:
    n = 50
    d = dz.samples(n, ["arm.C_n=uniform(0.4,1.6)", "arm.k1=normal(700,35)"], "lhs", seed=3)
    from scipy.stats import norm
    u_cn = (np.array([r["arm.C_n"] for r in d.rows]) - 0.4) / 1.2
    u_k1 = norm.cdf(np.array([r["arm.k1"] for r in d.rows]), 700, 35)
    for u in (u_cn, u_k1):
        assert sorted(np.floor(u * n).astype(int)) == list(range(n))
    again = dz.samples(n, ["arm.C_n=uniform(0.4,1.6)", "arm.k1=normal(700,35)"], "lhs", seed=3)
    assert again.rows == d.rows
    rnd = dz.samples(2000, ["arm.k1=normal(700,35)"], "random", seed=1)
    k1 = np.array([r["arm.k1"] for r in rnd.rows])
    assert abs(k1.mean() - 700) < 3 * 35 / np.sqrt(2000) and abs(k1.std() / 35 - 1) < 0.05


def test_csv_design(tmp_path: Path) -> None:
    f = tmp_path / "runs.csv"
    f.write_text("arm.C_n,arm.in_water\n0.5,true\n1,false\n")
    d = dz.from_csv(f)
    assert d.rows == ({"arm.C_n": 0.5, "arm.in_water": True},
                      {"arm.C_n": 1, "arm.in_water": False})
    f.write_text("arm.C_n\n0.5,1\n")
    with pytest.raises(dz.DesignError, match="line 2: 2 values for 1 parameters"):
        dz.from_csv(f)


@pytest.mark.parametrize("bad, match", [
    (["C_n=1,2"], "not a parameter name"),
    (["arm.C_n=1:2"], "a range is lo:hi:n"),
    (["arm.C_n=1:2:0"], "must be an integer >= 1"),
    (["arm.C_n=1,x"], "'x' is not a number"),
    (["arm.C_n=1", "arm.C_n=2"], "given more than once"),
])
def test_bad_grid_is_a_clear_error(bad: list[str], match: str) -> None:
    with pytest.raises(dz.DesignError, match=match):
        dz.grid(bad)


def test_bad_distribution_is_a_clear_error() -> None:
    with pytest.raises(dz.DesignError, match="normal takes 2 finite numbers"):
        dz.samples(3, ["arm.k1=normal(700)"])
    with pytest.raises(dz.DesignError, match="sigma must be > 0"):
        dz.samples(3, ["arm.k1=normal(700,-1)"])
    with pytest.raises(dz.DesignError, match="KIND one of normal"):
        dz.samples(3, ["arm.k1=gauss(700,1)"])


# ---- reuse of instances (this process) ------------------------------------------------------

@needs_fmus
@pytest.mark.parametrize("reuse", ["reset", "state", "fresh"])
def test_reused_instances_give_the_numbers_of_fresh_ones(reuse: str) -> None:
    """A closed loop (arm and PID FMUs, rollback on) run three times on one pool, with a
    failing run in between: every ok run equals run_scene's bit for bit (2.5 ms around the
    step of r1 at 0.2 s: 1250 steps of 10 us)."""
    scene = dataclasses.replace(short("fig7", 0.2025), start_time=0.19)
    pool = Pool(reuse)
    sets = [{"pid.Kp": 1e4}, {"arm.C_n": -1.0}, {"pid.Kp": 3e4, "arm.C_n": 0.6}, {}]
    rows = [run_row(pool, scene, i, s, series=True) for i, s in enumerate(sets)]
    pool.close()
    assert [r["status"] for r in rows] == ["ok", "invalid", "ok", "ok"]
    assert [r["instance_run"] for r in rows] == \
        ([1, 0, 1, 2] if reuse != "fresh" else [1, 0, 1, 1])   # a failed instance is replaced
    for r, s in zip(rows, sets):
        if r["status"] == "ok":
            res, _ = serial(scene, s)
            for v in scene.record:
                assert np.array_equal(r[f"series.{v}"], res.column(v)), (reuse, s, v)


@needs_fmus
def test_each_instance_keeps_its_own_messages_and_freeing_one_is_safe() -> None:
    """A pool keeps several instances alive: a message must reach its own instance's log.
    fmpy's logger proxy kept one global logger (the last instance's): messages went to the
    wrong log, and after that instance was freed fmpy's own default callbacks called freed
    memory. In a subprocess, so that a crash cannot take the test session with it."""
    code = """
import gc
from contarm import paths
from contarm.cosim.fmu import FMU, extracted
from fmpy.fmi2 import FMU2Slave
a, b = FMU(paths.arm_fmu(), "a"), FMU(paths.arm_fmu(), "b")
assert a.setup({"C_n": -1.0}).failed
assert "C_n = -1" in " ".join(a.log) and b.log == [], (a.log, b.log)
a.close(); b.close(); del a, b; gc.collect()
md, d = extracted(paths.arm_fmu())
for _ in range(20):          # fmpy's default callbacks log a wrong GUID
    bad = FMU2Slave(guid="{0}", unzipDirectory=d, modelIdentifier="ContinuumArm",
                    instanceName="bad")
    try:
        bad.instantiate()
    except Exception:
        pass
    bad.freeLibrary()
    junk = [object() for _ in range(1000)]
print("survived")
"""
    import subprocess
    import sys
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       cwd=paths.checkout_root(), timeout=120)
    assert r.returncode == 0 and "survived" in r.stdout, (r.returncode, r.stderr[-2000:])


# ---- on the cluster ------------------------------------------------------------------------

@needs_fmus
def test_grid_on_the_cluster_equals_the_same_runs_done_serially(
        dask_executor: Executor, tmp_path: Path) -> None:
    scene = short("fig5_water", 0.35)
    d = dz.grid(["arm.C_n=0.6,1.2", "arm.C_top=0,1.17", "arm.d=10,15"])
    res = sweep(scene, d, tmp_path / "g.parquet", dask_executor, series=True, batch=2,
                progress=False)
    assert res.runs == 8 and res.counts == {"ok": 8} and res.skipped == 0
    assert [p.name for p in res.plots] == ["g_l1.png", "g_phi.png"]
    table = read_results(tmp_path / "g.parquet")
    rows = table.to_pylist()
    assert [r["run"] for r in rows] == list(range(8))
    for r in rows:
        sets = d.rows[r["run"]]
        assert {n: r[n] for n in d.names} == sets
        ref, m = serial(scene, sets)
        for v in scene.record:
            assert np.array_equal(np.array(r[f"series.{v}"]), ref.column(v)), (sets, v)
        for var, mv in m.items():
            assert mv is not None
            for k in METRIC_FIELDS:
                assert r[f"{var}.{k}"] == mv[k], (sets, var, k)
    # processes, not threads: two worker processes, neither of them this one
    pids = {r["worker"].split(":")[1] for r in rows}
    assert len(pids) == 2 and str(os.getpid()) not in pids
    # batches of 2 on kept instances: the second run of a batch reuses the first's instance
    assert sorted(r["instance_run"] for r in rows)[-1] >= 2


@needs_fmus
def test_a_failing_run_is_a_row_not_a_dead_sweep(dask_executor: Executor,
                                                 tmp_path: Path) -> None:
    scene = short("fig5_water", 0.3)
    d = dz.grid(["arm.C_n=-1,0.6", "arm.h_max=0,1e-9"])
    res = sweep(scene, d, tmp_path / "f.parquet", dask_executor, batch=4, progress=False)
    assert res.counts == {"ok": 1, "discard": 1, "invalid": 2}
    rows = read_results(res.path).to_pylist()
    by = {(r["arm.C_n"], r["arm.h_max"]): r for r in rows}
    for h in (0.0, 1e-9):
        bad = by[(-1.0, h)]
        assert bad["status"] == "invalid" and "C_n = -1: must be >= 0" in bad["message"]
        assert np.isnan(bad["arm.l[1].overshoot"])
    disc = by[(0.6, 1e-9)]
    assert disc["status"] == "discard" and "fmi2Discard" in disc["message"]
    assert "mxstep" in disc["message"]                    # the FMU's own words
    ok = by[(0.6, 0.0)]
    _, m = serial(scene, {"arm.C_n": 0.6, "arm.h_max": 0.0})
    assert ok["status"] == "ok" and ok["message"] == ""
    assert ok["arm.l[1].overshoot"] == m["arm.l[1]"]["overshoot"]  # after failures, same


@needs_fmus
def test_an_unknown_parameter_stops_the_sweep_before_any_run(dask_executor: Executor,
                                                             tmp_path: Path) -> None:
    from contarm.cosim.master import MasterError
    with pytest.raises(MasterError, match="has no variable 'C_x'"):
        sweep(short("fig5_water", 0.3), dz.grid(["arm.C_x=1,2"]), tmp_path / "x.parquet",
              dask_executor, progress=False)
    assert not (tmp_path / "x.parquet").exists() or read_results(tmp_path / "x.parquet"
                                                                 ).num_rows == 0


class Interrupted(Executor):
    """The cluster's executor, interrupted (Ctrl-C) after ``after`` batches."""

    def __init__(self, inner: Executor, after: int) -> None:
        self.__dict__.update(inner.__dict__)
        self.after = after

    def map(self, jobs: Any) -> Iterator[list[dict[str, Any]]]:
        for k, rows in enumerate(super().map(jobs)):
            if k == self.after:
                raise KeyboardInterrupt
            yield rows


@needs_fmus
def test_restart_resumes_where_the_sweep_stopped(dask_executor: Executor,
                                                 tmp_path: Path) -> None:
    scene = short("fig5_water", 0.3)
    d = dz.grid(["arm.C_n=0.4:1.6:6"])
    out = tmp_path / "r.parquet"
    with pytest.raises(KeyboardInterrupt):
        sweep(scene, d, out, Interrupted(dask_executor, 2), batch=1, progress=False)
    first = read_results(out)
    assert first.num_rows == 2 and not parts_dir(out).exists()   # merged on the way out
    # a hard kill leaves parts and no merged file: those count as done too
    parts_dir(out).mkdir()
    shutil.move(out, parts_dir(out) / "part-00000000-killed.parquet")
    res = sweep(scene, d, out, dask_executor, batch=1, progress=False)
    assert res.skipped == 2 and res.runs == 6 and res.counts == {"ok": 6}
    done = read_results(out).to_pylist()
    assert [r["run"] for r in done] == list(range(6))
    kept = {r["run"]: r for r in first.to_pylist()}
    for r in done:
        if r["run"] in kept:                        # the first rows were not run again
            assert r["worker"] == kept[r["run"]]["worker"]
            assert r["wall_time"] == kept[r["run"]]["wall_time"]
        _, m = serial(scene, d.rows[r["run"]])
        assert r["arm.phi.overshoot"] == m["arm.phi"]["overshoot"]
    again = sweep(scene, d, out, dask_executor, progress=False)
    assert again.skipped == 6 and again.runs == 6
    with pytest.raises(SweepError, match="holds another sweep"):
        sweep(scene, dz.grid(["arm.C_n=0.4:1.6:5"]), out, dask_executor, progress=False)
    with pytest.raises(SweepError, match="holds another sweep"):
        sweep(short("fig5_water", 0.4), d, out, dask_executor, progress=False)


# ---- the command line ----------------------------------------------------------------------

@needs_fmus
def test_sweep_command_without_a_cluster(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                         ) -> None:
    out = tmp_path / "c.parquet"
    csv = tmp_path / "runs.csv"
    csv.write_text("arm.C_n\n0.6\n1.2\n")
    assert main(["sweep", str(paths.scene_file("fig5_water")), "--out", str(out), "--csv",
                 str(csv), "--stop", "0.3", "--set", "arm.d=12", "--workers", "0",
                 "--quiet"]) == 0
    rows = read_results(out).to_pylist()
    scene = with_parameters(short("fig5_water", 0.3), {"arm.d": 12})
    for r, c_n in zip(rows, (0.6, 1.2)):
        _, m = serial(scene, {"arm.C_n": c_n})
        assert r["arm.l[1].final"] == m["arm.l[1]"]["final"]
    assert "2 runs (2 ok)" in capsys.readouterr().out
    assert main(["sweep", str(paths.scene_file("fig5_water")), "--out", str(out),
                 "--grid", "arm.C_n=1", "--samples", "3", "--workers", "0"]) == 2
    assert "exactly one of --grid" in capsys.readouterr().err
