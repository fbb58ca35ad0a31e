"""Command line: ``python -m contarm run SCENE.toml`` and ``python -m contarm run-all``.

For each scene, writes into ``OUT/<scene>/``: ``<scene>.csv`` (time and the recorded variables,
units in the header), ``<scene>.png`` (the figure), ``<scene>_metrics.json``; ``run-all`` also
writes ``OUT/summary.md`` (our numbers beside the paper's).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from .master import MasterError, print_progress, run_scene
from .metrics import scene_metrics, summary_markdown
from .plots import plot_scene
from .scene import SceneError, load_scene

ROOT = Path(__file__).resolve().parents[1]


def run_one(scene_path: Path, out: Path, quiet: bool = False) -> dict[str, Any]:
    """Run a scene and write its CSV, PNG and metrics JSON; returns the metrics record."""
    scene = load_scene(scene_path)
    if not quiet:
        print(f"[{scene.name}] {scene.title} (step {scene.step:g} s, stop {scene.stop_time:g} s, "
              f"{scene.algorithm})", file=sys.stderr)
    result = run_scene(scene, progress=None if quiet else print_progress(scene.name))
    d = out / scene.name
    result.write_csv(d / f"{scene.name}.csv")
    if scene.plots:
        plot_scene(scene, result, d / f"{scene.name}.png")
    record: dict[str, Any] = {"scene": scene.name, "title": scene.title, "step": scene.step,
                              "stop_time": scene.stop_time, "algorithm": scene.algorithm,
                              "wall_time_s": result.wall_time, "steps": result.steps,
                              "halvings": result.halvings, "metrics": {}, "paper": {}}
    if scene.metrics is not None:
        cols = {v: result.column(v) for v in scene.metrics.variables}
        record["step_time"] = scene.metrics.step_time
        record["metrics"] = scene_metrics(result.time, cols, scene.metrics.step_time)
        record["paper"] = scene.metrics.paper
    (d / f"{scene.name}_metrics.json").write_text(json.dumps(record, indent=2) + "\n")
    if not quiet:
        print(f"[{scene.name}] {result.steps} steps in {result.wall_time:.1f} s -> {d}",
              file=sys.stderr)
    return record


def run_all(scenarios: Path, out: Path, quiet: bool = False) -> Path:
    files = sorted(scenarios.glob("*.toml"))
    if not files:
        raise SceneError(f"{scenarios}: no scene files (*.toml)")
    results: dict[str, dict[str, Any]] = {}
    for j, f in enumerate(files):
        if not quiet:
            print(f"== scene {j + 1}/{len(files)}: {f.name}", file=sys.stderr)
        rec = run_one(f, out, quiet)
        results[rec["scene"]] = rec
    out.mkdir(parents=True, exist_ok=True)
    path = out / "summary.md"
    path.write_text(summary_markdown(results))
    if not quiet:
        print(f"summary: {path}", file=sys.stderr)
    return path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m contarm",
                                 description="Run the paper's scenes: FMUs coupled by an fmpy "
                                 "master; CSV, PNG and metrics per scene.")
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run one scene file")
    r.add_argument("scene", type=Path, help="a scene file, e.g. scenarios/fig7.toml")
    r.add_argument("--out", type=Path, default=ROOT / "out", help="output directory (out/)")
    r.add_argument("--quiet", action="store_true", help="no progress output")
    a = sub.add_parser("run-all", help="run every scene of a directory and write summary.md")
    a.add_argument("--scenarios", type=Path, default=ROOT / "scenarios",
                   help="directory of scene files (scenarios/)")
    a.add_argument("--out", type=Path, default=ROOT / "out", help="output directory (out/)")
    a.add_argument("--quiet", action="store_true", help="no progress output")
    args = ap.parse_args(argv)
    try:
        if args.cmd == "run":
            run_one(args.scene, args.out, args.quiet)
        else:
            run_all(args.scenarios, args.out, args.quiet)
    except (SceneError, MasterError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0
