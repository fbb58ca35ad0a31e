"""Work-precision report (docs/report.md): error against wall time, per scene.

Error: the max over the 1 ms grid of |l - l_ref| (all three actuators) [m] and of
|phi - phi_ref| [rad]; for communication steps above 1 ms, over the grid points that the run
has (its own communication points, all on the 1 ms grid). Wall time: the median of
``repeats`` runs (default 5), measured around the stepping loop only (instantiation excluded).

References (contarm/studies/reference.py, `python -m contarm reference`):

- Fig. 5 water: the numpy twin with scipy Radau at rtol 1e-12 (``fig5_twin``).
- Fig. 7: the continuous-time closed loop (``fig7_continuous``): the co-simulation error is
  then the whole error of the sampled, coupled loop, integration and coupling.

Series, Fig. 5 water (the arm FMU alone, communication step 1 ms unless said; atol = 1e-3 rtol):
CVODE BDF and Adams at rtol 1e-3 ... 1e-10; fixed-step RK4 at 1 ... 200 substeps per 1 ms;
communication step 1e-5 ... 1e-2 s at BDF rtol 1e-8; msf kinematics of order 4, 6, 8, 10 at
BDF rtol 1e-10 (the error then is the model error of msf against exact kinematics, drawn as a
horizontal line).

Series, Fig. 7 (arm FMU at BDF rtol 1e-8, communication step 1e-5 ... 1e-2 s): the master's
variants, each with and without first-order input extrapolation (the arm FMU interpolates its
input; the PID FMU does not): Gauss-Seidel with the controller first (the scene's order), with
the Python controller instead of the PID FMU, Jacobi, and Gauss-Seidel with the arm first.
And the monolithic master (scenarios/fig7_monolithic.toml: both FMUs through model exchange,
the continuous PID, one CVODE) at rtol = atol = 1e-6 ... 1e-10: no coupling error, only the
integration's.

``python -m contarm workprecision [--repeats 5] [--scene fig5|fig7]`` writes
out/report/wp_fig5_water.png, wp_fig7.png, workprecision.md and workprecision.json.
"""
from __future__ import annotations

import dataclasses
import json
import math
import statistics
import sys
import time
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from .. import paths
from . import reference as R
from ..analysis.results import command_parser
from ..cosim.openloop import run_open_loop

OUT = R.OUT

RTOLS = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
RK4_SUBSTEPS = [1, 2, 5, 10, 20, 50, 100, 200]
MSF_ORDERS = [4, 6, 8, 10]
STEPS = [1e-5, 2e-5, 4e-5, 1e-4, 1e-3, 1e-2]
FIG5_STEPS = [1e-5, 1e-4, 1e-3, 1e-2]

# Fig. 7 master variants: label -> keyword arguments of reference.fig7_cosim
VARIANTS: dict[str, dict[str, Any]] = {
    "GS, PID FMU": {},
    "GS, PID FMU, extrap.": {"extrapolate": True},
    "GS, Python PID": {"python_pid": True},
    "GS, Python PID, extrap.": {"python_pid": True, "extrapolate": True},
    "Jacobi, PID FMU": {"algorithm": "jacobi"},
    "Jacobi, PID FMU, extrap.": {"algorithm": "jacobi", "extrapolate": True},
    "GS arm first, PID FMU": {"arm_first": True},
    "GS arm first, PID FMU, extrap.": {"arm_first": True, "extrapolate": True},
}


@dataclasses.dataclass
class Point:
    scene: str
    series: str
    setting: str
    x: float                    # the swept value (rtol, substeps, step, order)
    err_l: float                # [m]
    err_phi: float              # [rad]
    wall: float                 # [s] median
    walls: list[float]
    steps: float = math.nan     # solver steps (FMU statistics) or macro steps
    rhs: float = math.nan
    note: str = ""


def _median_runs(fn: Callable[[], dict[str, Any]], repeats: int) -> tuple[dict[str, Any], list[float]]:
    first = fn()
    walls = [first["wall"]]
    for _ in range(repeats - 1):
        walls.append(fn()["wall"])
    return first, walls


# ------------------------------------------------------------------------- Fig. 5

def _fig5_point(series: str, setting: str, x: float, params: dict[str, Any], step: float,
                ref: dict[str, Any], repeats: int) -> Point:
    def go() -> dict[str, Any]:
        run = run_open_loop({**R.FMU_WATER, **params}, [R.T_STEP],
                            [[0.0, 0.0, 0.0], list(R.TAU_STEP)], R.STOP, step,
                            out_every=max(1, int(round(1e-3 / step))))
        return {"run": run, "wall": run.wall}

    first, walls = _median_runs(go, repeats)
    run = first["run"]
    note = ""
    if run.failed:
        el = ep = math.inf
        note = f"{run.message.split(' at ')[0]} at t = {run.t_end:.4g} s (unstable)"
    else:
        el, ep = R.errors(run.t, run.l, run.phi, _subgrid(ref, run.t))
    return Point("fig5_water", series, setting, x, el, ep, statistics.median(walls), walls,
                 run.stats.get("n_steps", math.nan), run.stats.get("n_rhs_evals", math.nan),
                 note)


def _subgrid(ref: dict[str, Any], t: np.ndarray) -> dict[str, Any]:
    """The reference restricted to the grid points that a coarse run has."""
    if len(t) >= len(ref["t"]):
        return ref
    sel = np.isin(np.round(ref["t"], 9), np.round(t, 9))
    return {"t": ref["t"][sel], "l": ref["l"][sel], "phi": ref["phi"][sel]}


def fig5_points(repeats: int = 5, log: Callable[[str], None] = print) -> list[Point]:
    ref = R.load("fig5_twin")
    pts: list[Point] = []
    for solver, name in ((0, "CVODE BDF"), (1, "CVODE Adams")):
        for rt in RTOLS:
            pts.append(_fig5_point(name, f"rtol {rt:g}", rt, {"solver": solver, "rtol": rt,
                                                              "atol": 1e-3 * rt}, 1e-3, ref,
                                   repeats))
            log(_line(pts[-1]))
    for n in RK4_SUBSTEPS:
        pts.append(_fig5_point("RK4", f"{n} substeps / 1 ms", n, {"solver": 2,
                                                                  "rk4_substeps": n},
                               1e-3, ref, repeats))
        log(_line(pts[-1]))
    for h in FIG5_STEPS:
        pts.append(_fig5_point("BDF rtol 1e-8, comm. step", f"step {h:g} s", h,
                               {"rtol": 1e-8, "atol": 1e-11}, h, ref, repeats))
        log(_line(pts[-1]))
    for order in MSF_ORDERS:
        pts.append(_fig5_point("msf kinematics", f"order {order}", order,
                               {"kinematics": 1, "msf_order": order, "rtol": 1e-10,
                                "atol": 1e-13}, 1e-3, ref, repeats))
        log(_line(pts[-1]))
    return pts


# ------------------------------------------------------------------------- Fig. 7

def fig7_point(label: str, kw: dict[str, Any], step: float, ref: dict[str, Any],
               repeats: int, arm_rtol: float = 1e-8, pid: dict[str, Any] | None = None,
               series: str | None = None) -> Point:
    kw = dict(kw)
    arm_first = kw.pop("arm_first", False)

    def go() -> dict[str, Any]:
        return cosim(step, arm_rtol, arm_first=arm_first, pid_params=pid, **kw)

    first, walls = _median_runs(go, repeats)
    el, ep = R.errors(first["t"], first["l"], first["phi"], _subgrid(ref, first["t"]))
    return Point("fig7", series or label, f"step {step:g} s", step, el, ep,
                 statistics.median(walls), walls, first["stats"]["steps"], math.nan,
                 first.get("note", ""))


def cosim(step: float, arm_rtol: float = 1e-8, arm_first: bool = False,
          pid_params: dict[str, Any] | None = None, stop: float | None = None,
          **kw: Any) -> dict[str, Any]:
    """One Fig. 7 co-simulation through contarm.cosim.master; errors of the master become a note."""
    from ..cosim.master import MasterError, run_scene

    sc = R.fig7_scene(step, {"rtol": arm_rtol, "atol": 1e-3 * arm_rtol}, pid_params,
                      stop=stop, **kw)
    if arm_first:
        sc = dataclasses.replace(sc, units=tuple(reversed(sc.units)))
    try:
        res = run_scene(sc)
    except MasterError as exc:
        return {"t": np.zeros(0), "l": np.zeros((0, 3)), "phi": np.zeros(0), "wall": math.nan,
                "stats": {"steps": math.nan}, "note": str(exc)[:200]}
    L = res.values[:, :3]
    return {"t": np.round(res.time, 12), "l": L, "phi": R.phi_of(R.WATER, L),
            "wall": res.wall_time, "stats": {"steps": res.steps, "halvings": res.halvings}}


MONO_SERIES = "monolithic, ME, continuous PID"
MONO_TOLS = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10]


def fig7_monolithic_point(tol: float, ref: dict[str, Any], repeats: int) -> Point:
    """scenarios/fig7_monolithic.toml at rtol = atol = tol: both FMUs through model exchange
    in one CVODE (contarm/cosim/monolithic.py)."""
    from ..cosim.master import run_scene
    from ..cosim.scene import load_scene

    sc = load_scene(paths.scene_file("fig7_monolithic"))
    sc = dataclasses.replace(sc, rtol=tol, atol=tol, record=("arm.l[1]", "arm.l[2]", "arm.l[3]"))

    def go() -> dict[str, Any]:
        res = run_scene(sc)
        L = res.values[:, :3]
        return {"t": np.round(res.time, 12), "l": L, "phi": R.phi_of(R.WATER, L),
                "wall": res.wall_time, "stats": {"steps": res.steps, "rhs": res.rhs_evals}}

    first, walls = _median_runs(go, repeats)
    el, ep = R.errors(first["t"], first["l"], first["phi"], _subgrid(ref, first["t"]))
    return Point("fig7", MONO_SERIES, f"rtol {tol:g}", tol, el, ep, statistics.median(walls),
                 walls, first["stats"]["steps"], first["stats"]["rhs"])


def fig7_points(repeats: int = 5, variants: Sequence[str] | None = None,
                steps: Sequence[float] = STEPS, log: Callable[[str], None] = print
                ) -> list[Point]:
    ref = R.load("fig7_continuous")
    pts: list[Point] = []
    if not variants or MONO_SERIES in variants:
        for tol in MONO_TOLS:
            pts.append(fig7_monolithic_point(tol, ref, repeats))
            log(_line(pts[-1]))
    for label, kw in VARIANTS.items():
        if variants and label not in variants:
            continue
        for h in steps:
            pts.append(fig7_point(label, kw, h, ref, repeats))
            log(_line(pts[-1]))
    return pts


# ------------------------------------------------------------------------- output

def _line(p: Point) -> str:
    return (f"  {p.scene:10s} {p.series:32s} {p.setting:22s} err_l {p.err_l:9.3e} m  "
            f"err_phi {p.err_phi:9.3e} rad  wall {p.wall:8.4f} s {p.note}")


def _finite(v: float) -> float:
    return v if math.isfinite(v) else math.nan


def plot(points: list[Point], path: Path, title: str) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..analysis.plots import save_figure

    by_step = all(p.scene == "fig7" for p in points)
    fig, axes = plt.subplots(1, 3, figsize=(18, 5.2))
    series = list(dict.fromkeys(p.series for p in points if p.series != "msf kinematics"))
    markers = "osD^v<>ph*x"
    for ax, key, unit in ((axes[0], "err_l", "m"), (axes[1], "err_phi", "rad")):
        for i, s in enumerate(series):
            sp = [p for p in points if p.series == s]
            x = [p.wall for p in sp]
            y = [_finite(getattr(p, key)) for p in sp]
            line, = ax.loglog(x, y, marker=markers[i % len(markers)], ms=4, lw=1,
                              label=s, ls="-" if "extrap" not in s else "--")
            # label the ends of the sweep
            good = [(xx, yy, p) for xx, yy, p in zip(x, y, sp) if math.isfinite(yy) and math.isfinite(xx)]
            if good and not by_step:
                for xx, yy, p in (good[0], good[-1]):
                    ax.annotate(p.setting.replace(" substeps / 1 ms", " sub"), (xx, yy),
                                fontsize=6, color=line.get_color(),
                                xytext=(3, 3), textcoords="offset points")
        for p in points:
            if p.series == "msf kinematics":
                v = _finite(getattr(p, key))
                if math.isfinite(v):
                    ax.axhline(v, color="gray", ls=":", lw=1)
                    ax.text(0.01, v,  f" msf {p.setting} (model error)",
                            fontsize=7, color="gray", va="bottom",
                            transform=ax.get_yaxis_transform())
        bad = [f"{p.series} {p.setting}" for p in points
               if p.series != "msf kinematics" and not math.isfinite(getattr(p, key))]
        if bad:
            ax.text(0.01, 0.01, "not shown (failed/unstable): " + "; ".join(bad)[:300],
                    transform=ax.transAxes, fontsize=6, color="red", wrap=True)
        ax.set_xlabel("wall time [s] (median of runs, stepping loop only)")
        ax.set_ylabel(f"max error over the 1 ms grid [{unit}]")
        ax.set_title(("length l: max |l - l_ref|" if key == "err_l" else
                      "bending angle: max |phi - phi_ref|"), fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    if not by_step:
        ax = axes[2]
        for i, s in enumerate(series):
            sp = [p for p in points if p.series == s]
            ax.loglog([p.rhs for p in sp], [_finite(p.err_l) for p in sp],
                      marker=markers[i % len(markers)], ms=4, lw=1, label=s)
        for p in points:
            if p.series == "msf kinematics" and math.isfinite(p.err_l):
                ax.axhline(p.err_l, color="gray", ls=":", lw=1)
        ax.set_xlabel("right-hand-side evaluations inside the FMU [-]")
        ax.set_ylabel("max error of l over the 1 ms grid [m]")
        ax.set_title("length error against the solver's work", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    if by_step:
        ax = axes[2]
        for i, s in enumerate(series):
            sp = [p for p in points if p.series == s]
            ax.loglog([p.x for p in sp], [_finite(p.err_l) for p in sp],
                      marker=markers[i % len(markers)], ms=4, lw=1, label=s,
                      ls="-" if "extrap" not in s else "--")
        ax.set_xlabel("communication step h [s]")
        ax.set_ylabel("max error of l over the 1 ms grid [m]")
        ax.set_title("length error against the communication step", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    axes[0 if by_step else 2].legend(fontsize=7, loc="lower left" if not by_step else "best")
    fig.suptitle(title, fontsize=11)
    return save_figure(fig, path, dpi=110)


def table(points: list[Point]) -> str:
    out = ["| scene | series | setting | max err l [m] | max err phi [rad] | wall median [s] | "
           "wall min [s] | steps | RHS evals | note |", "|---|---|---|---|---|---|---|---|---|---|"]
    for p in points:
        out.append(f"| {p.scene} | {p.series} | {p.setting} | {p.err_l:.3e} | "
                   f"{p.err_phi:.3e} | {p.wall:.4g} | {min(p.walls):.4g} | "
                   f"{'' if not math.isfinite(p.steps) else f'{p.steps:.0f}'} | "
                   f"{'' if not math.isfinite(p.rhs) else f'{p.rhs:.0f}'} | {p.note} |")
    return "\n".join(out) + "\n"


def write(points: list[Point], name: str) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / f"{name}.json").write_text(json.dumps([dataclasses.asdict(p) for p in points],
                                                 indent=1, default=float))


def load_points(name: str) -> list[Point]:
    return [Point(**d) for d in json.loads((OUT / f"{name}.json").read_text())]


def main(argv: Sequence[str] | None = None) -> int:
    ap = command_parser("workprecision", "Work-precision report: out/report/wp_*.png, "
                        "workprecision.md (needs the references of `python -m contarm "
                        "reference`).")
    ap.add_argument("--repeats", type=int, default=5, help="runs per point (median wall)")
    ap.add_argument("--scene", choices=["fig5", "fig7", "all"], default="all")
    ap.add_argument("--replot", action="store_true", help="only redraw from the JSON files")
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    sweeps: list[tuple[str, str, Callable[[int], list[Point]], str]] = [
        ("fig5", "wp_fig5_water", fig5_points,
         "Fig. 5 water (open loop, 25 N at 0.2 s, 1 s): arm FMU, error against the "
         "twin/Radau rtol 1e-12 reference"),
        ("fig7", "wp_fig7", fig7_points,
         "Fig. 7 closed loop (co-simulation, arm BDF rtol 1e-8; points: communication "
         "steps 1e-5 ... 1e-2 s), error against the continuous-time loop")]
    for scene, name, sweep, title in sweeps:
        if a.scene in (scene, "all"):
            pts = load_points(name) if a.replot else sweep(a.repeats)
            write(pts, name)
            plot(pts, OUT / f"{name}.png", title)
    md = ["# Work-precision report", "",
          f"Median of {a.repeats} runs per point; see contarm/studies/workprecision.py for "
          "the definitions.", ""]
    for name, title in (("wp_fig5_water", "Fig. 5 water"), ("wp_fig7", "Fig. 7")):
        if (OUT / f"{name}.json").exists():
            md += [f"## {title}", "", f"![{title}]({name}.png)", "",
                   table(load_points(name)), ""]
    (OUT / "workprecision.md").write_text("\n".join(md))
    print(f"work-precision written to {OUT} in {time.perf_counter() - t0:.0f} s",
          file=sys.stderr)
    return 0

