"""Benchmark of sweeps: a Fig. 5 water sweep of ``--runs`` runs (1000), Latin-hypercube
samples of C_n, C_f and C_top, on 1, 2 and all workers.

    python -m contarm bench sweep [--runs 1000] [--rewinds 300] [--repeat 2]

Measures
  (a) taking an FMU instance back for the next run: fmi2Reset, fmi2SetFMUstate to a state
      saved after instantiation, and a new instance (fmi2Instantiate + fmi2FreeInstance),
      each followed by the set-up of a run (setupExperiment, parameters, initialisation);
      and whole runs in this process with each of the three (``--reuse``; 100 runs, best of
      3);
  (b) the bare FMU run: the same scene driven by a minimal loop on the FMU wrapper (one
      instance, fmi2Reset, 1000 doStep, the recorded outputs read at every step), the floor
      of any master;
  (c) the sweep in this process (no Dask), then on LocalClusters of 1, 2 and all worker
      processes (single-threaded), with batches as the sweep makes them and, for contrast,
      one run per task; and on a threads-only cluster (one process, 2 threads). Wall time
      from the first task to the merged Parquet file (cluster start-up reported apart; best
      of ``--repeat`` rounds, the configurations taking turns, since other jobs on a shared
      machine disturb the best least), runs per second, and the overhead per run:
      wall x workers / runs - the bare FMU run.
"""
from __future__ import annotations

import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from .. import paths
from ..analysis.results import command_line, command_parser, write_results
from ..cosim.fmu import FMU
from ..cosim.scene import load_scene
from ..distributed.cluster import open_executor
from ..distributed.design import samples
from ..distributed.runner import REUSE, Pool, run_row
from ..distributed.sweep import sweep

DISTS = ["arm.C_n=uniform(0.4,1.6)", "arm.C_f=uniform(0,0.1)", "arm.C_top=uniform(0,1.17)"]
PARAMS = {"d": 15.0, "in_water": True}


def rewind_cost(n: int) -> dict[str, float]:
    """(a) microseconds to take an instance back and set up the next run, per mode."""
    fmu = paths.arm_fmu()
    out: dict[str, float] = {}
    f = FMU(fmu, "rewind")
    saved = f.slave.getFMUstate()
    for mode in REUSE:
        times = []
        for k in range(n):
            params = {**PARAMS, "C_n": 0.6 + k * 1e-4}
            t0 = time.perf_counter()
            if mode == "reset":
                f.reset()
            elif mode == "state":
                f.call(f.slave.setFMUstate, saved)
            else:
                f.close()
                f = FMU(fmu, "rewind")
            st = f.setup(params)
            times.append(time.perf_counter() - t0)
            assert not st.failed, f.log
        out[mode] = statistics.median(times) * 1e6
        f.reset()
    f.call(f.slave.freeFMUstate, saved)
    f.close()
    return out


def bare_run(n: int) -> float:
    """(b) seconds per run of the bare loop (median of n runs)."""
    scene = load_scene(paths.scene_file("fig5_water"))
    rec = [v.split(".", 1)[1] for v in scene.record]
    f = FMU(paths.arm_fmu(), "bare")
    vr_rec = f.vrs(rec)
    vr_tau = f.vrs(["tau_e[1]", "tau_e[2]", "tau_e[3]"])
    h = scene.step
    steps = int(round(scene.stop_time / h))
    times = []
    for k in range(n):
        t0 = time.perf_counter()
        f.reset()
        f.setup({**PARAMS, "C_n": 0.6 + k * 1e-4}, 0.0, scene.stop_time)
        for i in range(steps):
            t = i * h
            f.set_real(vr_tau, [25.0 if t >= 0.2 else 0.0, 0.0, 0.0])
            f.get_real(vr_rec)
            f.do_step(h, t)
        f.get_real(vr_rec)
        times.append(time.perf_counter() - t0)
    f.close()
    return statistics.median(times)


def in_process(scene: Any, rows: list[dict[str, Any]], reuse: str) -> float:
    """Seconds per run of the sweep's own run function in this process."""
    pool = Pool(reuse)
    t0 = time.perf_counter()
    for i, r in enumerate(rows):
        row = run_row(pool, scene, i, r)
        assert row["status"] == "ok", row["message"]
    pool.close()
    return (time.perf_counter() - t0) / len(rows)


def in_this_process(scene: Any, design: Any) -> dict[str, float]:
    """The sweep without Dask (a fresh results file)."""
    d = Path(tempfile.mkdtemp(prefix="contarm_bench_sweep_"))
    try:
        t0 = time.perf_counter()
        with open_executor(0) as ex:
            res = sweep(scene, design, d / "bench.parquet", ex, progress=False, plots=False)
        assert res.counts.get("ok") == len(design.rows), res.counts
        return {"startup": 0.0, "wall": time.perf_counter() - t0}
    finally:
        shutil.rmtree(d, ignore_errors=True)


def on_cluster(scene: Any, design: Any, workers: int, threads: bool = False,
               batch: int | None = None) -> dict[str, float]:
    """Start-up and sweep wall time of one configuration (a fresh results file)."""
    d = Path(tempfile.mkdtemp(prefix="contarm_bench_sweep_"))
    try:
        t0 = time.perf_counter()
        with open_executor(workers, threads=threads) as ex:
            up = time.perf_counter() - t0
            res = sweep(scene, design, d / "bench.parquet", ex, batch=batch, progress=False,
                        plots=False)
        assert res.counts.get("ok") == len(design.rows), res.counts
        return {"startup": up, "wall": res.wall_time}
    finally:
        shutil.rmtree(d, ignore_errors=True)


def main(argv: list[str] | None = None) -> int:
    ap = command_parser("bench sweep", __doc__.splitlines()[0], measures=True)
    ap.add_argument("--runs", type=int, default=1000, help="runs of each sweep (1000)")
    ap.add_argument("--rewinds", type=int, default=300, help="repetitions of (a) (300)")
    ap.add_argument("--repeat", type=int, default=2, help="rounds of (c); the best counts (2)")
    args = ap.parse_args(argv)
    t_start = time.perf_counter()
    load0 = os.getloadavg()[0]
    scene = load_scene(paths.scene_file("fig5_water"))
    design = samples(args.runs, DISTS, "lhs", seed=1)
    cores = os.cpu_count() or 1
    say = lambda m: print(m, file=sys.stderr, flush=True)  # noqa: E731

    rew = rewind_cost(args.rewinds)
    say("(a) rewind + set-up [us]: " + ", ".join(f"{k} {v:.0f}" for k, v in rew.items()))
    probe = list(design.rows[:min(100, args.runs)])
    rounds: dict[str, list[float]] = {m: [] for m in REUSE}
    for _ in range(3):                                  # the modes take turns
        for m in REUSE:
            rounds[m].append(in_process(scene, probe, m))
    per_mode = {m: min(v) for m, v in rounds.items()}
    say("(a) whole runs in this process [ms]: " +
        ", ".join(f"{k} {v * 1e3:.2f}" for k, v in per_mode.items()))
    bare = bare_run(min(200, args.runs))
    say(f"(b) bare FMU run: {bare * 1e3:.2f} ms")

    configs: list[tuple[str, int, bool, int | None]] = [("this process (no Dask)", 0, False,
                                                         None)]
    for n in sorted({1, 2, cores}):
        configs.append((f"LocalCluster, {n} worker process{'es' if n > 1 else ''}", n, False,
                        None))
    configs.append(("LocalCluster, 2 worker processes, 1 run per task", 2, False, 1))
    configs.append(("LocalCluster, 1 process with 2 threads", 2, True, None))
    best: dict[str, dict[str, float]] = {}
    for _ in range(args.repeat):
        for label, n, threads, batch in configs:
            got = in_this_process(scene, design) if n == 0 else \
                on_cluster(scene, design, n, threads, batch)
            if label not in best or got["wall"] < best[label]["wall"]:
                best[label] = got
            say(f"(c) {label}: start {got['startup']:.1f} s, {got['wall']:.1f} s")
    rows = []
    base = best[configs[1][0]]["wall"]                     # 1 worker process
    for label, n, threads, batch in configs:
        got, used = best[label], max(1, n)
        per = got["wall"] * used / args.runs
        rows.append((label, used, got["startup"], got["wall"], args.runs / got["wall"], per,
                     per - bare))
    total = time.perf_counter() - t_start

    body = [f"Fig. 5 water scene (1 s, communication step 1 ms, rtol 1e-6), {args.runs} runs: "
            f"Latin-hypercube samples of {', '.join(d.split('=')[0] for d in DISTS)}. "
            f"{cores} cores on this machine, so 'all workers' is {cores}. The whole "
            f"benchmark took {total / 60:.1f} min; the load average (other jobs included) "
            f"was {load0:.1f} at its start and {os.getloadavg()[0]:.1f} at its end: with "
            f"more runnable processes than cores, workers wait for a core, and the "
            f"speed-ups and overheads below are worse than on an idle machine.", "",
            "(a) Taking one instance back for the next run, then setting the run up "
            f"(setupExperiment, parameters, initialisation); median of {args.rewinds}:", "",
            "| reuse | rewind + set-up [us] | whole run in this process [ms] |",
            "|---|---|---|"]
    names = {"reset": "fmi2Reset", "state": "fmi2SetFMUstate (saved after instantiation)",
             "fresh": "new instance (fmi2Instantiate, fmi2FreeInstance)"}
    for m in REUSE:
        body.append(f"| {names[m]} | {rew[m]:.0f} | {per_mode[m] * 1e3:.2f} |")
    body += ["", f"(b) Bare FMU run (the wrapper alone: fmi2Reset, set-up, 1000 doStep, the "
             f"recorded outputs read at each step): {bare * 1e3:.2f} ms.", "",
             f"(c) The sweep (wall time from the first task to the merged Parquet file, best "
             f"of {args.repeat} rounds; the cluster's start-up apart):", "",
             "| where | workers | start-up [s] | wall [s] | runs/s | wall x workers / run "
             "[ms] | overhead per run vs (b) [ms] | speed-up vs 1 worker |",
             "|---|---|---|---|---|---|---|---|"]
    for label, used, up, wall, rate, per, over in rows:
        sp = f"{base / wall:.2f}"
        body.append(f"| {label} | {used} | {up:.1f} | {wall:.1f} | {rate:.1f} | "
                    f"{per * 1e3:.2f} | {over * 1e3:.2f} | {sp} |")
    path = write_results("bench_sweep", "Throughput of parameter sweeps", "\n".join(body),
                         command_line("bench sweep", argv), args.results)
    print("\n".join(body))
    print(f"written: {path}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main(sys.argv[1:]))
