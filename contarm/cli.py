"""The command line, ``python -m contarm <verb>`` (also installed as ``contarm``).

Verbs:

- ``run SCENE.toml``: one scene: CSV, PNG and SVG, metrics.json into out/<scene>/ (a variant
  with ``--set`` into out/<scene>+<unit.param>=<value>/);
- ``run-all``: every scene of scenarios/, plus out/summary.md; only out/ is written unless
  ``--update-docs`` (docs/results/summary.md and docs/figures/);
- ``steps SCENE --steps ...``: a scene at several communication steps (stability, accuracy);
- ``ssp SCENE``: the scene as an SSP package, run by fmpy's SSP simulator and by ecos, against
  the master;
- ``sweep SCENE --out RESULTS.parquet``: many runs with varied parameters (a grid, samples or
  CSV rows) on a Dask cluster, one Parquet row each, plus summary plots;
- ``fit SCENE --out DIR``: least-squares calibration of parameters to target metrics or a
  measured series, the Jacobian's columns run in parallel;
- ``calibration``: the fit of the bore radius and the fluid coefficients to the paper's Fig. 5
  numbers, its text's and its plots' (docs/results/calibration.md);
- ``interfaces``: cost and error of each interface and master (co-simulation with the sampled
  PID, model exchange with the monolithic master) on Fig. 7 and Fig. 5 water
  (docs/results/interfaces.md);
- ``report``: the accuracy and stability report (all stages, or ``--only ...``);
- ``reference``, ``extreme``, ``workprecision``, ``stability``, ``msf``: one stage of it;
- ``arm3``: accuracy and stability of the three-section arm (docs/results/arm3_accuracy.md);
- ``animate OUT_DIR``, ``view OUT_DIR``: an MP4 and GIF, or one self-contained HTML 3D viewer,
  of a run's arm; ``gallery``: one picture per scene (docs/gallery.md);
- ``bench core``, ``bench chain``, ``bench fmu``, ``bench arm3``, ``bench sweep``, ``bench viz``: the
  benchmarks
  (docs/results/bench_*.md).

Every verb has ``--help``. The built FMUs and programs are found through contarm.paths
(``CONTARM_BUILD_DIR``); a missing one is a one-line error naming it and how to build it.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path
from typing import Any, Callable, Sequence

from . import paths
from .atomic import write_text_atomic
from .cosim.master import MasterError
from .cosim.scene import (SceneError, load_scene, with_parameters, with_python_pid,
                          with_stop)

# verbs whose options belong to a module's own main(argv): verb -> (module, help)
DELEGATED: dict[str, tuple[str, str]] = {
    "report": ("contarm.studies.report", "the accuracy and stability report (out/report/, "
               "docs/results/report.md)"),
    "reference": ("contarm.studies.reference", "report stage: the reference solutions"),
    "extreme": ("contarm.studies.extreme", "report stage: the stiff and extreme suite"),
    "workprecision": ("contarm.studies.workprecision", "report stage: work-precision"),
    "stability": ("contarm.studies.stability", "report stage: stability of the coupled loop"),
    "msf": ("contarm.studies.msf", "convergence of the msf kinematics "
            "(docs/results/msf_convergence.md)"),
    "interfaces": ("contarm.studies.interfaces", "cost and error of each interface and master "
                   "on Fig. 7 and Fig. 5 water (docs/results/interfaces.md)"),
    "calibration": ("contarm.studies.calibration", "the bore radius and the fluid "
                    "coefficients fitted to the paper's Fig. 5 (docs/results/calibration.md)"),
    "arm3": ("contarm.studies.arm3", "accuracy and stability of the three-section arm "
             "(docs/results/arm3_accuracy.md)"),
    "animate": ("contarm.viz.animate", "an MP4 and a GIF of the arm from a run's directory"),
    "view": ("contarm.viz.viewer", "one self-contained HTML file: the arm in 3D with a time "
             "slider, beside the time series"),
    "gallery": ("contarm.viz.gallery", "one picture per scene and the README's GIF "
                "(docs/gallery.md with --update-docs)"),
}
BENCHES: dict[str, tuple[str, str]] = {
    "core": ("contarm.bench.core", "ns per qddot evaluation, C core against the numpy twin"),
    "chain": ("contarm.bench.chain", "ns per qddot evaluation of the N-section C core, N = 1..8"),
    "fmu": ("contarm.bench.fmu", "real-time factor, memory and solver work of the arm FMU"),
    "arm3": ("contarm.bench.arm3", "real-time factor, memory and solver work of the "
             "three-section FMU, beside the numpy twin"),
    "sweep": ("contarm.bench.sweep", "throughput of a Fig. 5 water sweep on 1, 2 and all "
              "workers, overhead per run"),
    "viz": ("contarm.bench.viz", "render times of the shape figure, the animation and the "
            "viewer on 1 s scenes (docs/results/viz.md)"),
}


INTERRUPTED = 130       # the exit status of a command ended by Ctrl-C (128 + SIGINT)


def parse_sets(items: list[str]) -> dict[str, float | int | bool]:
    """["arm.C_n=0.6", "arm.in_water=false"] -> {"arm.C_n": 0.6, "arm.in_water": False}."""
    from .distributed.design import DesignError, parse_value

    out: dict[str, float | int | bool] = {}
    for item in items:
        key, sep, val = item.partition("=")
        if not sep or "." not in key:
            raise SceneError(f"--set {item!r}: expected unit.parameter=value")
        try:
            out[key] = parse_value(val, f"--set {item!r}")
        except DesignError:
            raise SceneError(f"--set {item!r}: value is not a number or a boolean") from None
    return out


def _run(args: argparse.Namespace) -> int:
    from .studies.scenes import run_one

    out = paths.out_dir(args.out)
    record = run_one(args.scene, out, args.quiet, args.python_pid, parse_sets(args.set),
                     plot=not args.no_plot)
    if args.animate:
        from .viz.animate import main as animate
        return animate([str(out / record["scene"]), "--speed", str(args.speed)])
    return 0


def _run_all(args: argparse.Namespace) -> int:
    from .studies.scenes import run_all

    run_all(paths.scenarios_dir(args.scenarios), paths.out_dir(args.out), args.quiet,
            args.python_pid, args.results, args.update_docs, args.figures)
    return 0


def _steps(args: argparse.Namespace) -> int:
    from .studies.steps import step_sweep

    scene = load_scene(args.scene)
    if args.python_pid:
        scene = with_python_pid(scene)
    with_stop(scene, args.stop)                 # checked as the scene's own stop time
    table = step_sweep(scene, args.steps, args.stop, args.grid)
    d = paths.out_dir(args.out) / scene.name
    d.mkdir(parents=True, exist_ok=True)
    write_text_atomic(d / "steps.md", table)
    print(table)
    return 0


def _ssp(args: argparse.Namespace) -> int:
    from .cosim.ssp import compare_with_master

    scene = with_stop(load_scene(args.scene), args.stop)
    out = paths.out_dir(args.out)
    table = compare_with_master(scene, out)
    write_text_atomic(out / scene.name / "ssp.md", table)
    print(table)
    return 0


def _scene_for_many(args: argparse.Namespace) -> tuple[Any, dict[str, float | int | bool]]:
    """The scene of ``sweep`` and ``fit``, with --set and --stop applied."""
    scene = load_scene(args.scene)
    sets = parse_sets(args.set)
    if sets:
        scene = with_parameters(scene, sets)
    scene = with_stop(scene, args.stop)
    warn_metrics_after_stop(scene)
    return scene, sets


def warn_metrics_after_stop(scene: Any) -> None:
    """A warning when the run ends before the step its metrics measure: each metric would
    be NaN in every row, with status ok."""
    m = scene.metrics
    if m is not None and not scene.stop_time > m.step_time:
        print(f"warning: the stop time {scene.stop_time:g} s is not after the metrics' step "
              f"time {m.step_time:g} s ({scene.path}): every metric will be NaN",
              file=sys.stderr)


def _sweep(args: argparse.Namespace) -> int:
    from .distributed import design as dz
    from .distributed.cluster import ClusterError, open_executor
    from .distributed.sweep import SweepError, sweep

    try:
        chosen = [bool(args.grid), args.samples is not None, args.csv is not None]
        if sum(chosen) != 1:
            raise dz.DesignError("give exactly one of --grid, --samples (with --dist) or --csv")
        if args.grid:
            design = dz.grid(args.grid)
        elif args.samples is not None:
            design = dz.samples(args.samples, args.dist, args.method, args.seed)
        else:
            design = dz.from_csv(args.csv)
        scene, sets = _scene_for_many(args)
        if not args.quiet:
            print(f"[{scene.name}] {design.describe()}", file=sys.stderr)
        with open_executor(args.workers, args.scheduler, args.threads, args.reuse) as ex:
            if not args.quiet:
                print(f"[{scene.name}] on {ex.description}", file=sys.stderr)
            res = sweep(scene, design, args.out, ex, series=args.series, batch=args.batch,
                        sets=sets, progress=not args.quiet, plots=not args.no_plots)
    except (dz.DesignError, SweepError, ClusterError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"interrupted: the finished runs are in {args.out}; the same command runs the "
              "rest", file=sys.stderr)
        return INTERRUPTED
    counts = ", ".join(f"{n} {s}" for s, n in res.counts.items())
    print(f"{res.path}: {res.runs} runs ({counts}); {res.runs - res.skipped} run now in "
          f"{res.wall_time:.1f} s, {res.skipped} were done before")
    for p in res.plots:
        print(f"plot: {p}")
    return 0


def _fit(args: argparse.Namespace) -> int:
    from .distributed import fit as fz
    from .distributed.cluster import ClusterError, open_executor
    from .distributed.fit_report import fit_markdown, write_fit

    try:
        scene, sets = _scene_for_many(args)
        scenes = {scene.name: scene}
        for extra in args.with_scene:
            other = load_scene(extra)
            if sets:
                other = with_parameters(other, sets)
            scenes[other.name] = other
        targets = [fz.parse_target(t, scene.name) for t in args.target]
        for t in targets:          # a target may name a scene of scenarios/ by its name
            if t.scene not in scenes:
                other = load_scene(paths.scene_file(t.scene))
                scenes[t.scene] = with_parameters(other, sets) if sets else other
        sigma = {fz.column_name(k): fz.number(v, f"--sigma {k}={v}") for k, _, v in
                 (s.partition("=") for s in args.sigma)}
        measured = [fz.read_measured(args.data, scene.name, sigma)] if args.data else []
        names, start = [], {}
        for item in (p for group in args.param for p in group.split(",") if p):
            name, eq, value = item.partition("=")
            names.append(name.strip())
            if eq:
                start[name.strip()] = fz.number(value, f"--param {item}")
        problem = fz.Problem.build(names, scenes, targets, measured, start)
        log = None if args.quiet else (lambda m: print(m, file=sys.stderr))
        with open_executor(args.workers, args.scheduler, reuse=args.reuse) as ex:
            res = fz.fit(problem, ex, args.diff_step, args.tol, args.max_evals, log)
            files = write_fit(res, problem, ex, args.out, f"Fit of {', '.join(names)} "
                              f"({scene.name})")
    except (fz.FitError, ClusterError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(fit_markdown(res, problem))
    for f in files:
        print(f"written: {f}")
    return 0


def _cluster_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--workers", type=int, default=None, help="worker processes of a local "
                   "cluster (default: one per core; 0: no cluster, run in this process)")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="use the Dask cluster of this scheduler instead of a local one")
    p.add_argument("--reuse", choices=("reset", "state", "fresh"), default="reset",
                   help="how a worker's FMU instance is taken back between runs: fmi2Reset "
                   "(default), fmi2SetFMUstate to a state saved after instantiation, or a "
                   "new instance per run")
    p.add_argument("--set", action="append", default=[], metavar="UNIT.PARAM=VALUE",
                   help="a fixed parameter of every run (repeatable)")
    p.add_argument("--stop", type=float, default=None, help="stop time (default: the scene's)")
    p.add_argument("--quiet", action="store_true", help="no progress output")


def _many_parsers(sub: Any) -> None:
    """The parsers of ``sweep`` and ``fit``."""
    w = sub.add_parser("sweep", help="many runs of a scene with varied parameters on a Dask "
                       "cluster: one Parquet row per run, summary plots")
    w.add_argument("scene", type=Path)
    w.add_argument("--out", type=Path, required=True, metavar="RESULTS.parquet",
                   help="the results; a sweep started again with the same file runs only "
                   "the rows it lacks")
    w.add_argument("--grid", nargs="+", default=[], metavar="UNIT.PARAM=LO:HI:N|V1,V2,...",
                   help="every combination of these axes")
    w.add_argument("--samples", type=int, default=None, metavar="N",
                   help="N samples of the --dist distributions")
    w.add_argument("--dist", action="append", default=[], metavar="UNIT.PARAM=KIND(A,B)",
                   help="normal(mean,sd), uniform(lo,hi), lognormal(mu,sigma) or "
                   "triangular(lo,mode,hi) (repeatable)")
    w.add_argument("--method", choices=("lhs", "random"), default="lhs",
                   help="Latin-hypercube (default) or plain random sampling")
    w.add_argument("--seed", type=int, default=0, help="of the sampling (0)")
    w.add_argument("--csv", type=Path, default=None, help="a CSV file: a header of parameter "
                   "names, one row per run")
    w.add_argument("--series", action="store_true", help="also store the recorded series")
    w.add_argument("--batch", type=int, default=None, help="runs per task (default: about "
                   "eight tasks per worker, at most 50 runs each)")
    w.add_argument("--threads", action="store_true", help="a local cluster of one process "
                   "with --workers threads (for comparison; processes scale, threads do not)")
    w.add_argument("--no-plots", action="store_true", help="no summary plots")
    _cluster_options(w)
    w.set_defaults(func=_sweep)
    f = sub.add_parser("fit", help="least-squares calibration of parameters to target "
                       "metrics or a measured series")
    f.add_argument("scene", type=Path)
    f.add_argument("--out", type=Path, required=True, metavar="DIR",
                   help="fit.json, fit.md and fit.png go here")
    f.add_argument("--param", action="append", default=[], required=True,
                   metavar="UNIT.PARAM[=START]", help="a parameter to fit (repeatable, or "
                   "comma-separated); bounds from the FMU's variable table")
    f.add_argument("--target", action="append", default=[],
                   metavar="[SCENE:]VAR.METRIC=VALUE[±SIGMA]",
                   help="e.g. fig5_water:arm.l[1].overshoot=6.9%% (repeatable)")
    f.add_argument("--data", type=Path, default=None, help="a measured series: CSV of time, "
                   "l[1..3] and optionally phi")
    f.add_argument("--sigma", action="append", default=[], metavar="COLUMN=SIGMA",
                   help="the uncertainty of a --data column (default: its range)")
    f.add_argument("--with-scene", action="append", default=[], type=Path, metavar="SCENE",
                   help="another scene file that targets may name")
    f.add_argument("--diff-step", type=float, default=1e-2,
                   help="finite-difference step, relative to the parameter (1e-2)")
    f.add_argument("--tol", type=float, default=1e-6, help="ftol, xtol and gtol (1e-6)")
    f.add_argument("--max-evals", type=int, default=60,
                   help="at most this many residual evaluations (60)")
    _cluster_options(f)
    f.set_defaults(func=_fit)


def _delegate(module: str) -> Callable[[argparse.Namespace], int]:
    """A verb whose options are parsed by ``module.main(argv)`` (its --help, too)."""
    def run(args: argparse.Namespace) -> int:
        main: Callable[[Sequence[str]], int | None] = importlib.import_module(module).main
        return main(args.rest) or 0
    return run


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m contarm", description="FMI simulation units "
                                 "of a continuum arm of one or more sections: the paper's "
                                 "scenes, the accuracy and stability report, the benchmarks.",
                                 epilog="`python -m contarm VERB --help` tells each verb's "
                                 "options.")
    sub = ap.add_subparsers(dest="cmd", required=True, metavar="VERB")
    r = sub.add_parser("run", help="run one scene file: CSV, PNG, metrics.json")
    r.add_argument("scene", type=Path, help="a scene file, e.g. scenarios/fig7.toml")
    r.add_argument("--set", action="append", default=[], metavar="UNIT.PARAM=VALUE",
                   help="change a unit parameter, e.g. --set arm.C_n=0.6 (repeatable)")
    r.add_argument("--no-plot", action="store_true", help="no figure (matplotlib not loaded)")
    r.add_argument("--animate", action="store_true", help="also an MP4 and a GIF of the arm "
                   "(python -m contarm animate OUT_DIR)")
    r.add_argument("--speed", type=float, default=1.0, help="with --animate: simulated "
                   "seconds per second of video (1: real time)")
    r.set_defaults(func=_run)
    a = sub.add_parser("run-all", help="run every scene of a directory; summary.md")
    a.add_argument("--scenarios", type=Path, default=None,
                   help="directory of scene files (scenarios/)")
    a.add_argument("--update-docs", action="store_true",
                   help="also write docs/results/summary.md and copy the documentation's "
                   "figures into docs/figures/ (without it, only out/ is written)")
    a.add_argument("--results", type=Path, default=None,
                   help="write the summary table here (with --update-docs: instead of "
                   "docs/results/)")
    a.add_argument("--figures", type=Path, default=None,
                   help="with --update-docs: where the figures go (docs/figures/)")
    a.set_defaults(func=_run_all)
    for p in (r, a):
        p.add_argument("--out", type=Path, default=None, help="output directory (out/)")
        p.add_argument("--quiet", action="store_true", help="no progress output")
        p.add_argument("--python-pid", action="store_true",
                       help="replace the JointPID FMU by the Python controller (same law)")
    st = sub.add_parser("steps", help="run a scene at several communication steps and "
                        "compare with the smallest (stability and accuracy)")
    st.add_argument("scene", type=Path)
    st.add_argument("--steps", type=float, nargs="+", required=True)
    st.add_argument("--stop", type=float, default=None, help="stop time (default: the scene's)")
    st.add_argument("--grid", type=float, default=1e-3, help="comparison grid [s] (1e-3); "
                    "every step must divide it")
    st.add_argument("--python-pid", action="store_true")
    st.add_argument("--out", type=Path, default=None, help="output directory (out/)")
    st.set_defaults(func=_steps)
    sp = sub.add_parser("ssp", help="write a closed-loop scene as an SSP package, run it with "
                        "fmpy's SSP simulator and ecos and compare with the master")
    sp.add_argument("scene", type=Path)
    sp.add_argument("--stop", type=float, default=None, help="stop time (default: the scene's)")
    sp.add_argument("--out", type=Path, default=None, help="output directory (out/)")
    sp.set_defaults(func=_ssp)
    _many_parsers(sub)
    for verb, (module, text) in DELEGATED.items():
        d = sub.add_parser(verb, help=text, add_help=False)
        d.set_defaults(func=_delegate(module), delegated=True)
    b = sub.add_parser("bench", help="benchmarks: " + ", ".join(f"bench {n}" for n in BENCHES))
    bsub = b.add_subparsers(dest="bench", required=True, metavar="BENCH")
    for name, (module, text) in BENCHES.items():
        d = bsub.add_parser(name, help=text, add_help=False)
        d.set_defaults(func=_delegate(module), delegated=True)
    return ap


def main(argv: list[str] | None = None) -> int:
    ap = parser()
    args, rest = ap.parse_known_args(argv)
    if getattr(args, "delegated", False):
        args.rest = rest            # everything after the verb goes to the module's parser
    elif rest:
        ap.error(f"unrecognized arguments: {' '.join(rest)}")
    try:
        return int(args.func(args))
    except (SceneError, MasterError, paths.MissingFileError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        # outputs are written whole or not at all (contarm.atomic): nothing cut short is left
        print("interrupted: no output file was left half-written", file=sys.stderr)
        return INTERRUPTED
