"""The command line, ``python -m contarm <verb>`` (also installed as ``contarm``).

Verbs:

- ``run SCENE.toml``: one scene: CSV, PNG and metrics.json into out/<scene>/;
- ``run-all``: every scene of scenarios/, plus out/summary.md and docs/results/summary.md;
- ``steps SCENE --steps ...``: a scene at several communication steps (stability, accuracy);
- ``ssp SCENE``: the scene as an SSP package, run by fmpy's SSP simulator, against the master;
- ``report``: the accuracy and stability report (all stages, or ``--only ...``);
- ``reference``, ``extreme``, ``workprecision``, ``stability``, ``msf``: one stage of it;
- ``bench core``, ``bench chain``, ``bench fmu``: the benchmarks (docs/results/bench_*.md).

Every verb has ``--help``. The built FMUs and programs are found through contarm.paths
(``CONTARM_BUILD_DIR``); a missing one is a one-line error naming it and how to build it.
"""
from __future__ import annotations

import argparse
import dataclasses
import importlib
import sys
from pathlib import Path
from typing import Callable, Sequence

from . import paths
from .cosim.master import MasterError
from .cosim.scene import SceneError, load_scene, with_python_pid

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
}
BENCHES: dict[str, tuple[str, str]] = {
    "core": ("contarm.bench.core", "ns per qddot evaluation, C core against the numpy twin"),
    "chain": ("contarm.bench.chain", "ns per qddot evaluation of the N-section C core, N = 1..8"),
    "fmu": ("contarm.bench.fmu", "real-time factor, memory and solver work of the arm FMU"),
}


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


def _run(args: argparse.Namespace) -> int:
    from .studies.scenes import run_one

    run_one(args.scene, paths.out_dir(args.out), args.quiet, args.python_pid,
            parse_sets(args.set))
    return 0


def _run_all(args: argparse.Namespace) -> int:
    from .studies.scenes import run_all

    run_all(paths.scenarios_dir(args.scenarios), paths.out_dir(args.out), args.quiet,
            args.python_pid, args.results)
    return 0


def _steps(args: argparse.Namespace) -> int:
    from .studies.steps import step_sweep

    scene = load_scene(args.scene)
    if args.python_pid:
        scene = with_python_pid(scene)
    table = step_sweep(scene, args.steps, args.stop, args.grid)
    d = paths.out_dir(args.out) / scene.name
    d.mkdir(parents=True, exist_ok=True)
    (d / "steps.md").write_text(table)
    print(table)
    return 0


def _ssp(args: argparse.Namespace) -> int:
    from .cosim.ssp import compare_with_master

    scene = load_scene(args.scene)
    if args.stop is not None:
        scene = dataclasses.replace(scene, stop_time=args.stop)
    out = paths.out_dir(args.out)
    table = compare_with_master(scene, out)
    (out / scene.name / "ssp.md").write_text(table)
    print(table)
    return 0


def _delegate(module: str) -> Callable[[argparse.Namespace], int]:
    """A verb whose options are parsed by ``module.main(argv)`` (its --help, too)."""
    def run(args: argparse.Namespace) -> int:
        main: Callable[[Sequence[str]], int | None] = importlib.import_module(module).main
        return main(args.rest) or 0
    return run


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m contarm", description="FMI simulation units "
                                 "of a continuum arm section: the paper's scenes, the "
                                 "accuracy and stability report, the benchmarks.",
                                 epilog="`python -m contarm VERB --help` tells each verb's "
                                 "options.")
    sub = ap.add_subparsers(dest="cmd", required=True, metavar="VERB")
    r = sub.add_parser("run", help="run one scene file: CSV, PNG, metrics.json")
    r.add_argument("scene", type=Path, help="a scene file, e.g. scenarios/fig7.toml")
    r.add_argument("--set", action="append", default=[], metavar="UNIT.PARAM=VALUE",
                   help="change a unit parameter, e.g. --set arm.C_n=0.6 (repeatable)")
    r.set_defaults(func=_run)
    a = sub.add_parser("run-all", help="run every scene of a directory; summary.md")
    a.add_argument("--scenarios", type=Path, default=None,
                   help="directory of scene files (scenarios/)")
    a.add_argument("--results", type=Path, default=None,
                   help="directory of the measured tables (docs/results/)")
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
                        "fmpy's SSP simulator and compare with the master")
    sp.add_argument("scene", type=Path)
    sp.add_argument("--stop", type=float, default=None, help="stop time (default: the scene's)")
    sp.add_argument("--out", type=Path, default=None, help="output directory (out/)")
    sp.set_defaults(func=_ssp)
    for verb, (module, text) in DELEGATED.items():
        d = sub.add_parser(verb, help=text, add_help=False)
        d.set_defaults(func=_delegate(module), delegated=True)
    b = sub.add_parser("bench", help="benchmarks: bench core, bench chain, bench fmu")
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
