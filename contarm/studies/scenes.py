"""The paper's scenes: run scene files and write what each produces.

For each scene, ``run_one`` writes into ``OUT/<scene>/``: ``<scene>.csv`` (time and the
recorded variables, units in the header), ``<scene>.png`` and ``.svg`` (the figure),
``metrics.json``. A variant (parameters changed with ``--set``) goes to its own folder,
``OUT/<scene>+<unit.param>=<value>.../``, titled by what changed and without the notes written
for the scene file's run, so that it never overwrites the baseline or passes for it.

``run_all`` runs a directory of scene files and also writes ``OUT/summary.md`` (our numbers
beside the paper's) and ``OUT/fig5.png`` (air and water overlaid). Nothing outside OUT is
written unless asked: ``update_docs`` (``run-all --update-docs``) writes the summary as a
measured table, docs/results/summary.md, and copies the figures that the documentation shows
into docs/figures/ (``results_dir`` alone writes only the table there).
"""
from __future__ import annotations

import dataclasses
import json
import shutil
import sys
from pathlib import Path
from typing import Any

from ..analysis.metrics import energy_drift, scene_metrics, summary_markdown
from .. import paths
from ..analysis.results import write_results
from ..atomic import write_text_atomic
from ..cosim.master import print_progress, run_scene
from ..cosim.scene import SceneError, load_scene, with_parameters, with_python_pid
from ..viz.record import with_shape_record, write_arm_json


# the figures of out/ that the documentation shows (docs/figures/), PNG and SVG each
DOC_FIGURES = ("fig5.png", "fig7/fig7.png", "fig8/fig8.png", "fig9/fig9.png",
               "arm3_scurve/arm3_scurve.png", "arm3_closed_loop/arm3_closed_loop.png")


def _value(v: float | int | bool) -> str:
    return str(v).lower() if isinstance(v, bool) else f"{v:g}"


def variant_name(name: str, sets: dict[str, float | int | bool]) -> str:
    """'fig5_air', {'arm.in_water': True} -> 'fig5_air+arm.in_water=true': the folder and the
    name of a variant run."""
    return "+".join([name, *(f"{k}={_value(v)}" for k, v in sets.items())])


def variant(scene: Any, sets: dict[str, float | int | bool]) -> Any:
    """The scene with the parameters changed, renamed and retitled by the change (a water run
    of fig5_air is not "in air"), its notes dropped (they explain the scene file's run)."""
    changed = with_parameters(scene, sets)
    what = ", ".join(f"{k} = {_value(v)}" for k, v in sets.items())
    title = f"{scene.name} with {what} (variant of the scene file)"
    metrics = (None if scene.metrics is None
               else dataclasses.replace(scene.metrics, notes={}))
    return dataclasses.replace(changed, name=variant_name(scene.name, sets), title=title,
                               metrics=metrics)


def run_one(scene_path: Path, out: Path, quiet: bool = False, python_pid: bool = False,
            sets: dict[str, float | int | bool] | None = None,
            keep: dict[str, Any] | None = None, plot: bool = True) -> dict[str, Any]:
    """Run a scene and write its CSV, figure (PNG and SVG; unless not ``plot``: then no
    matplotlib), arm.json (the arm's parameters for pictures of its shape: contarm/viz) and
    metrics JSON; returns the metrics record (and stores (scene, result) in ``keep`` under
    the scene's name when given)."""
    scene = with_shape_record(load_scene(scene_path))
    if python_pid:
        scene = with_python_pid(scene)
    if sets:
        scene = variant(scene, sets)
    if not quiet:
        print(f"[{scene.name}] {scene.title} (step {scene.step:g} s, stop {scene.stop_time:g} s, "
              f"{scene.algorithm})", file=sys.stderr)
    result = run_scene(scene, progress=None if quiet else print_progress(scene.name))
    if keep is not None:
        keep[scene.name] = (scene, result)
    d = out / scene.name
    result.write_csv(d / f"{scene.name}.csv")
    write_arm_json(scene, d)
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
        record["paper_plot"] = scene.metrics.paper_plot
        record["notes"] = scene.metrics.notes
    if scene.plots and plot:  # the paper's stated numbers marked on the scene file's run only
        from ..analysis.plots import plot_scene
        plot_scene(scene, result, d / f"{scene.name}.png",
                   None if sets else record["metrics"])
    if sets:
        record["parameters_set"] = sets
    write_text_atomic(d / "metrics.json", json.dumps(record, indent=2) + "\n")
    if not quiet:
        print(f"[{scene.name}] {result.steps} steps in {result.wall_time:.1f} s -> {d}",
              file=sys.stderr)
    return record


def run_all(scenarios: Path, out: Path, quiet: bool = False, python_pid: bool = False,
            results_dir: Path | None = None, update_docs: bool = False,
            figures_dir: Path | None = None) -> Path:
    """Every scene file of ``scenarios``; writes out/summary.md (our numbers beside the
    paper's). With ``update_docs``, also docs/results/summary.md (or ``results_dir``) and the
    documentation's figures into docs/figures/ (or ``figures_dir``); with ``results_dir``
    alone, only the table there."""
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
    if update_docs or results_dir is not None:
        title, _, body = text.partition("\n")
        doc = write_results("summary", title.lstrip("# "), body, "python -m contarm run-all "
                            "--update-docs", results_dir)
        if not quiet:
            print(f"summary: {doc}", file=sys.stderr)
    if update_docs:
        copy_doc_figures(out, paths.figures_dir(figures_dir), quiet)
    if not quiet:
        print(f"summary: {path}", file=sys.stderr)
    return path


def copy_doc_figures(out: Path, figures: Path, quiet: bool = True) -> list[Path]:
    """Copy DOC_FIGURES (PNG and SVG) that this run wrote from out/ into ``figures``."""
    figures.mkdir(parents=True, exist_ok=True)
    copied = []
    for rel in DOC_FIGURES:
        for src in (out / rel, (out / rel).with_suffix(".svg")):
            if src.is_file():
                copied.append(Path(shutil.copy2(src, figures / src.name)))
    if not quiet:
        print(f"figures: {len(copied)} files into {figures}", file=sys.stderr)
    return copied
