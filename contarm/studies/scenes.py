"""The paper's scenes: run scene files and write what each produces.

For each scene, ``run_one`` writes into ``OUT/<scene>/``: ``<scene>.csv`` (time and the
recorded variables, units in the header), ``<scene>.png`` (the figure), ``metrics.json``;
``run_all`` runs a directory of scene files and also writes ``OUT/summary.md`` (our numbers
beside the paper's), ``OUT/fig5.png`` (air and water overlaid) and the summary as a measured
table, docs/results/summary.md.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from ..analysis.metrics import energy_drift, scene_metrics, summary_markdown
from ..analysis.results import write_results
from ..atomic import write_text_atomic
from ..cosim.master import print_progress, run_scene
from ..cosim.scene import SceneError, load_scene, with_parameters, with_python_pid
from ..viz.record import with_shape_record, write_arm_json


def run_one(scene_path: Path, out: Path, quiet: bool = False, python_pid: bool = False,
            sets: dict[str, float | int | bool] | None = None,
            keep: dict[str, Any] | None = None, plot: bool = True) -> dict[str, Any]:
    """Run a scene and write its CSV, PNG (unless not ``plot``: then no matplotlib),
    arm.json (the arm's parameters for pictures of its shape: contarm/viz) and metrics JSON;
    returns the metrics record (and stores (scene, result) in ``keep`` under the scene's
    name when given)."""
    scene = with_shape_record(load_scene(scene_path))
    if python_pid:
        scene = with_python_pid(scene)
    if sets:
        scene = with_parameters(scene, sets)
    if not quiet:
        print(f"[{scene.name}] {scene.title} (step {scene.step:g} s, stop {scene.stop_time:g} s, "
              f"{scene.algorithm})", file=sys.stderr)
    result = run_scene(scene, progress=None if quiet else print_progress(scene.name))
    if keep is not None:
        keep[scene.name] = (scene, result)
    d = out / scene.name
    result.write_csv(d / f"{scene.name}.csv")
    write_arm_json(scene, d)
    if scene.plots and plot:
        from ..analysis.plots import plot_scene
        plot_scene(scene, result, d / f"{scene.name}.png")
    record: dict[str, Any] = {"scene": scene.name, "title": scene.title, "step": scene.step,
                              "stop_time": scene.stop_time, "algorithm": scene.algorithm,
                              "wall_time_s": result.wall_time, "steps": result.steps,
                              "halvings": result.halvings, "metrics": {}, "paper": {}}
    record["energy"] = energy_drift(result.time, {n: result.column(n) for n in result.names})
    record["extremes"] = {n: [float(result.column(n).min()), float(result.column(n).max())]
                          for n in result.names}
    if scene.metrics is not None:
        end = scene.metrics.end_time
        keep_ = slice(None) if end is None else result.time <= end + 1e-12
        cols = {v: result.column(v)[keep_] for v in scene.metrics.variables}
        record["step_time"] = scene.metrics.step_time
        record["metrics"] = scene_metrics(result.time[keep_], cols, scene.metrics.step_time)
        record["paper"] = scene.metrics.paper
        record["notes"] = scene.metrics.notes
    if sets:
        record["parameters_set"] = sets
    write_text_atomic(d / "metrics.json", json.dumps(record, indent=2) + "\n")
    if not quiet:
        print(f"[{scene.name}] {result.steps} steps in {result.wall_time:.1f} s -> {d}",
              file=sys.stderr)
    return record


def run_all(scenarios: Path, out: Path, quiet: bool = False, python_pid: bool = False,
            results_dir: Path | None = None) -> Path:
    """Every scene file of ``scenarios``; writes out/summary.md (our numbers beside the
    paper's) and the same table as docs/results/summary.md (``results_dir``)."""
    files = sorted(scenarios.glob("*.toml"))
    if not files:
        raise SceneError(f"{scenarios}: no scene files (*.toml)")
    results: dict[str, dict[str, Any]] = {}
    kept: dict[str, Any] = {}
    for j, f in enumerate(files):
        if not quiet:
            print(f"== scene {j + 1}/{len(files)}: {f.name}", file=sys.stderr)
        rec = run_one(f, out, quiet, python_pid, keep=kept)
        results[rec["scene"]] = rec
    out.mkdir(parents=True, exist_ok=True)
    if "fig5_air" in kept and "fig5_water" in kept:     # the paper's Fig. 5 overlays both
        from ..analysis.plots import plot_overlay
        plot_overlay({"air": kept["fig5_air"], "water": kept["fig5_water"]},
                     [["arm.l[1]", "arm.l[2]", "arm.l[3]"], ["arm.phi"]],
                     ["length change [m]", "bending angle phi [rad]"],
                     "Fig. 5: open-loop step, in air (solid) and in water (dashed)",
                     out / "fig5.png")
    path = out / "summary.md"
    text = summary_markdown(results)
    write_text_atomic(path, text)
    title, _, body = text.partition("\n")
    doc = write_results("summary", title.lstrip("# "), body, "python -m contarm run-all",
                        results_dir)
    if not quiet:
        print(f"summary: {path} and {doc}", file=sys.stderr)
    return path
