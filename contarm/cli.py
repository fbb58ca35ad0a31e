"""Command line: ``python -m contarm run SCENE.toml`` and ``python -m contarm run-all``.

For each scene, writes into ``OUT/<scene>/``: ``<scene>.csv`` (time and the recorded variables,
units in the header), ``<scene>.png`` (the figure), ``metrics.json``; ``run-all`` also
writes ``OUT/summary.md`` (our numbers beside the paper's).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from . import paths
from .cosim.master import MasterError, print_progress, run_scene
from .analysis.metrics import energy_drift, scene_metrics, summary_markdown
from .analysis.plots import plot_overlay, plot_scene
from .cosim.scene import (Scene, SceneError, load_scene, with_parameters, with_python_pid,
                    with_step)



def parse_sets(items: list[str]) -> dict[str, float | int | bool]:
    """["arm.C_n=0.6", "arm.in_water=false"] -> {"arm.C_n": 0.6, "arm.in_water": False}."""
    out: dict[str, float | int | bool] = {}
    for item in items:
        key, sep, val = item.partition("=")
        if not sep or "." not in key:
            raise SceneError(f"--set {item!r}: expected unit.parameter=value")
        low = val.strip().lower()
        if low in ("true", "false"):
            out[key] = low == "true"
        else:
            try:
                out[key] = int(val) if val.strip().lstrip("-").isdigit() else float(val)
            except ValueError:
                raise SceneError(f"--set {item!r}: value is not a number or a boolean") from None
    return out


def run_one(scene_path: Path, out: Path, quiet: bool = False, python_pid: bool = False,
            sets: dict[str, float | int | bool] | None = None,
            keep: dict[str, Any] | None = None) -> dict[str, Any]:
    """Run a scene and write its CSV, PNG and metrics JSON; returns the metrics record
    (and stores (scene, result) in ``keep`` under the scene's name when given)."""
    scene = load_scene(scene_path)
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
    if scene.plots:
        plot_scene(scene, result, d / f"{scene.name}.png")
    record: dict[str, Any] = {"scene": scene.name, "title": scene.title, "step": scene.step,
                              "stop_time": scene.stop_time, "algorithm": scene.algorithm,
                              "wall_time_s": result.wall_time, "steps": result.steps,
                              "halvings": result.halvings, "metrics": {}, "paper": {}}
    record["energy"] = energy_drift(result.time, {n: result.column(n) for n in result.names})
    record["extremes"] = {n: [float(result.column(n).min()), float(result.column(n).max())]
                          for n in result.names}
    if scene.metrics is not None:
        cols = {v: result.column(v) for v in scene.metrics.variables}
        record["step_time"] = scene.metrics.step_time
        record["metrics"] = scene_metrics(result.time, cols, scene.metrics.step_time)
        record["paper"] = scene.metrics.paper
        record["notes"] = scene.metrics.notes
    if sets:
        record["parameters_set"] = sets
    (d / "metrics.json").write_text(json.dumps(record, indent=2) + "\n")
    if not quiet:
        print(f"[{scene.name}] {result.steps} steps in {result.wall_time:.1f} s -> {d}",
              file=sys.stderr)
    return record


def run_all(scenarios: Path, out: Path, quiet: bool = False, python_pid: bool = False) -> Path:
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
        plot_overlay({"air": kept["fig5_air"], "water": kept["fig5_water"]},
                     [["arm.l[1]", "arm.l[2]", "arm.l[3]"], ["arm.phi"]],
                     ["length change [m]", "bending angle phi [rad]"],
                     "Fig. 5: open-loop step, in air (solid) and in water (dashed)",
                     out / "fig5.png")
    path = out / "summary.md"
    path.write_text(summary_markdown(results))
    if not quiet:
        print(f"summary: {path}", file=sys.stderr)
    return path


def step_sweep(scene: Scene, steps: list[float], stop: float | None = None,
               record_step: float = 1e-3, quiet: bool = False) -> str:
    """Runs a scene at each communication step (the smallest is the reference) and returns a
    Markdown table: wall time, bounded, the total variation of the first recorded force over
    the last 70 % of the run against the reference's (a limit cycle against the clamp shows as
    a large ratio), and the largest differences of l[1..3] and phi from the reference on the
    common record grid."""
    import dataclasses

    import numpy as np

    from .cosim.master import MasterError

    steps = sorted(steps)
    stop = stop if stop is not None else scene.stop_time
    grid = max(record_step, max(steps))
    for h in steps:
        if abs(grid / h - round(grid / h)) > 1e-6:
            raise MasterError(f"step {h:g} does not divide the record grid {grid:g}")
    runs: dict[float, Any] = {}
    for h in steps:
        n = int(round(stop / grid))
        sc = dataclasses.replace(with_step(scene, h, grid), stop_time=n * grid)
        if not quiet:
            print(f"  step {h:g} s ...", file=sys.stderr, flush=True)
        try:
            runs[h] = run_scene(sc)
        except MasterError as exc:
            runs[h] = exc
    ref = runs[steps[0]]
    if isinstance(ref, Exception):
        raise MasterError(f"the reference step {steps[0]} failed: {ref}")
    lcols = [n for n in ref.names if n.startswith("arm.l[")]
    ucol = next((n for n in ref.names if n.startswith("pid.u[") or n.startswith("arm.tau_e[")),
                None)
    late = ref.time > 0.3 * ref.time[-1]

    def tv(res: Any) -> float:
        if ucol is None:
            return float("nan")
        return float(np.abs(np.diff(res.column(ucol)[late])).sum())

    tv_ref = tv(ref)
    lines = [f"Scene `{scene.name}`, {ref.time[-1]:g} s, reference step {steps[0]:g} s, "
             f"compared on a {grid:g} s grid.", "",
             f"| step [s] | wall [s] | max abs l [m] | TV of `{ucol}` late / reference | "
             "max diff l [m] | max diff phi [rad] |", "|---|---|---|---|---|---|"]
    for h in steps:
        res = runs[h]
        if isinstance(res, Exception):
            lines.append(f"| {h:g} | | failed: {str(res)[:80]} | | | |")
            continue
        lmax = float(np.abs(np.column_stack([res.column(c) for c in lcols])).max())
        dl = max(float(np.abs(res.column(c) - ref.column(c)).max()) for c in lcols)
        dphi = float(np.abs(res.column("arm.phi") - ref.column("arm.phi")).max())
        ratio = tv(res) / tv_ref if tv_ref > 0 else float("nan")
        lines.append(f"| {h:g} | {res.wall_time:.1f} | {lmax:.4g} | {ratio:.3g} | {dl:.2e} | "
                     f"{dphi:.2e} |")
    return "\n".join(lines) + "\n"


def ssp_check(scene: Scene, out: Path, quiet: bool = False) -> str:
    """Writes the scene as out/<scene>/<scene>.ssp, runs it with fmpy's SSP simulator and
    compares with the master under the same schedule (delayed Jacobi) and under its own."""
    import dataclasses

    import numpy as np

    from .cosim.ssp import run_ssp, write_ssp

    path = write_ssp(scene, out / scene.name / f"{scene.name}.ssp")
    if not quiet:
        print(f"  {path}: running with fmpy's SSP simulator ...", file=sys.stderr, flush=True)
    ssp = run_ssp(scene, path)
    same = run_scene(dataclasses.replace(scene, algorithm="delayed-jacobi", rollback=False,
                                         record_every=1))
    own = run_scene(dataclasses.replace(scene, record_every=1))
    lines = [f"SSP `{path.name}` ({len(ssp['time'])} steps of {scene.step:g} s) against the "
             "master:", "", "| variable | max diff, master delayed-jacobi | "
             f"max diff, master {scene.algorithm} |", "|---|---|---|"]
    for v in scene.record:
        if v in ssp and v not in scene.inputs and v not in scene.connections:  # outputs only
            a = ssp[v]
            lines.append(f"| `{v}` | {np.abs(a - same.column(v)[1:]).max():.3g} | "
                         f"{np.abs(a - own.column(v)[1:]).max():.3g} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m contarm",
                                 description="Run the paper's scenes: FMUs coupled by an fmpy "
                                 "master; CSV, PNG and metrics per scene.")
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run one scene file")
    r.add_argument("scene", type=Path, help="a scene file, e.g. scenarios/fig7.toml")
    r.add_argument("--out", type=Path, default=None, help="output directory (out/)")
    r.add_argument("--quiet", action="store_true", help="no progress output")
    a = sub.add_parser("run-all", help="run every scene of a directory and write summary.md")
    a.add_argument("--scenarios", type=Path, default=None,
                   help="directory of scene files (scenarios/)")
    a.add_argument("--out", type=Path, default=None, help="output directory (out/)")
    a.add_argument("--quiet", action="store_true", help="no progress output")
    for p in (r, a):
        p.add_argument("--python-pid", action="store_true",
                       help="replace the JointPID FMU by the Python controller (same law)")
    r.add_argument("--set", action="append", default=[], metavar="UNIT.PARAM=VALUE",
                   help="change a unit parameter, e.g. --set arm.C_n=0.6 (repeatable)")
    st = sub.add_parser("steps", help="run a scene at several communication steps and "
                        "compare with the smallest (stability and accuracy)")
    st.add_argument("scene", type=Path)
    st.add_argument("--steps", type=float, nargs="+", required=True)
    st.add_argument("--stop", type=float, default=None, help="stop time (default: the scene's)")
    st.add_argument("--grid", type=float, default=1e-3, help="comparison grid [s] (1e-3); "
                    "every step must divide it")
    st.add_argument("--python-pid", action="store_true")
    st.add_argument("--out", type=Path, default=None)
    sp = sub.add_parser("ssp", help="write a closed-loop scene as an SSP package, run it with "
                        "fmpy's SSP simulator and compare with the master")
    sp.add_argument("scene", type=Path)
    sp.add_argument("--stop", type=float, default=None, help="stop time (default: the scene's)")
    sp.add_argument("--out", type=Path, default=None)
    args = ap.parse_args(argv)
    args.out = paths.out_dir(args.out)
    try:
        if args.cmd == "run":
            run_one(args.scene, args.out, args.quiet, args.python_pid, parse_sets(args.set))
        elif args.cmd == "run-all":
            run_all(paths.scenarios_dir(args.scenarios), args.out, args.quiet, args.python_pid)
        elif args.cmd == "ssp":
            import dataclasses
            scene = load_scene(args.scene)
            if args.stop is not None:
                scene = dataclasses.replace(scene, stop_time=args.stop)
            table = ssp_check(scene, args.out)
            (args.out / scene.name / "ssp.md").write_text(table)
            print(table)
        else:
            scene = load_scene(args.scene)
            if args.python_pid:
                scene = with_python_pid(scene)
            table = step_sweep(scene, args.steps, args.stop, args.grid)
            d = args.out / scene.name
            d.mkdir(parents=True, exist_ok=True)
            (d / "steps.md").write_text(table)
            print(table)
    except (SceneError, MasterError, paths.MissingFileError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0
