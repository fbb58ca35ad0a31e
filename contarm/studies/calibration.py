"""The fluid coefficients calibrated to the paper: ``python -m contarm calibration``.

The paper does not list its fluid coefficients; docs/model.md fixes C_n = 1.2, C_f = 0.02 and
C_top = 1.17, and our Fig. 5 water overshoot of l1 is then 2.8 % against the paper's 6.9 %.
This study

1. fits the coefficients to the paper's Fig. 5 water numbers (``contarm.distributed.fit``):
   (A) C_n, C_f, C_top to both overshoots (l1 6.9 %, phi 4.34 %, each +-0.1), (B) the same and
   the damping d, (C) C_n alone to l1's overshoot, (D) C_n alone to phi's; and compares the
   other numbers the paper quotes (rise 0.12 s, settling 0.4 s) and the steady states;
2. sweeps C_n, C_top and d (and runs the air scene) for the ratio of phi's overshoot to
   l1's, which decides whether both overshoots can be met at once;
3. runs Fig. 7 (the closed loop) with the coefficients of (A) and (C), against the paper's
   zero overshoot, 0.06 s rise and 0.1 s settling;
4. checks the fit itself on synthetic data: a series of the model at known C_n and d (or
   C_n, C_f and C_top) plus Gaussian noise is fitted back, and the 95 % intervals' coverage
   is counted over ``--seeds`` noise draws.

Writes docs/results/calibration.md and docs/figures/calibration.png (``--figures``); the
intermediate files go to out/calibration/.
"""
from __future__ import annotations

import dataclasses
import sys
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .. import paths
from ..analysis.plots import plt, save_figure
from ..analysis.results import command_line, command_parser, write_results
from ..cosim.scene import Scene, load_scene
from ..distributed.cluster import Executor, open_executor
from ..distributed.design import grid
from ..distributed.fit import FitResult, Problem, fit, parse_target, synthetic
from ..distributed.fit_report import fit_markdown
from ..distributed.sweep import read_results, sweep

COEFFS = ("arm.C_n", "arm.C_f", "arm.C_top", "arm.d")
L1_OS, PHI_OS = "arm.l[1].overshoot=6.9±0.1", "arm.phi.overshoot=4.34±0.1"
FITS: tuple[tuple[str, str, tuple[str, ...], tuple[str, ...]], ...] = (
    ("A", "C_n, C_f, C_top to both overshoots", COEFFS[:3], (L1_OS, PHI_OS)),
    ("B", "C_n, C_f, C_top, d to both overshoots", COEFFS, (L1_OS, PHI_OS)),
    ("C", "C_n to l1's overshoot", COEFFS[:1], (L1_OS,)),
    ("D", "C_n to phi's overshoot", COEFFS[:1], (PHI_OS,)),
)
PAPER_FIG5 = {"arm.l[1].overshoot": 6.9, "arm.phi.overshoot": 4.34, "arm.l[1].rise_time": 0.12,
              "arm.l[1].settling_time": 0.4}
PAPER_FIG7 = {"arm.l[1].overshoot": 0.0, "arm.l[1].rise_time": 0.06,
              "arm.l[1].settling_time": 0.1}
NOISE = {"arm.l[1]": 2e-4, "arm.l[2]": 2e-4, "arm.l[3]": 2e-4, "arm.phi": 5e-3}
RECOVER = ({"arm.C_n": 0.8, "arm.d": 12.0}, {"arm.C_n": 0.8, "arm.C_f": 0.05, "arm.C_top": 0.5})


def _say(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def paper_fits(scene: Scene, ex: Executor) -> dict[str, tuple[FitResult, Problem]]:
    out = {}
    for key, what, names, targets in FITS:
        problem = Problem.build(list(names), {scene.name: scene},
                                [parse_target(t, scene.name) for t in targets], [])
        res = fit(problem, ex)
        _say(f"fit {key} ({what}): " + ", ".join(f"{n} = {v:.4g}"
                                               for n, v in zip(names, res.x)))
        out[key] = (res, problem)
    return out


def coefficients(fits: dict[str, tuple[FitResult, Problem]], scene: Scene
                 ) -> dict[str, dict[str, float]]:
    """'default' and each fit: the values of all four coefficients."""
    arm = scene.unit("arm").parameters
    default = {n: float(arm.get(n.split(".")[1], v)) for n, v in
               zip(COEFFS, (1.2, 0.02, 1.17, 15.0))}
    sets = {"default": default}
    for key, (res, _) in fits.items():
        sets[key] = {**default, **{n: float(v) for n, v in zip(res.names, res.x)}}
    return sets


def runs_at(ex: Executor, scene: Scene, sets: dict[str, dict[str, float]],
            series: bool = False) -> dict[str, dict[str, Any]]:
    spec = ex.spec(scene, series)
    rows = ex.run([(spec, s) for s in sets.values()])
    return dict(zip(sets, rows))


def ratio_sweep(scene: Scene, air: Scene, ex: Executor, out: Path) -> tuple[float, float, float]:
    """(smallest, largest) phi/l1 overshoot ratio in water over the grid, and in air."""
    design = grid(["arm.C_n=0:2:5", "arm.C_top=0,1.17", "arm.d=5,15"])
    (out / "ratio.parquet").unlink(missing_ok=True)      # measure afresh, never resume
    res = sweep(scene, design, out / "ratio.parquet", ex, progress=False, plots=True)
    t = read_results(res.path)
    l1 = np.asarray(t.column("arm.l[1].overshoot").to_numpy(), dtype=float)
    phi = np.asarray(t.column("arm.phi.overshoot").to_numpy(), dtype=float)
    ratio = phi / l1
    air_row = ex.run([(ex.spec(air), {})])[0]
    return float(np.nanmin(ratio)), float(np.nanmax(ratio)), \
        air_row["arm.phi.overshoot"] / air_row["arm.l[1].overshoot"]


def recovery(scene: Scene, ex: Executor, truth: dict[str, float], seed: int
             ) -> tuple[FitResult, Problem]:
    times = np.arange(0.0, scene.stop_time + 1e-9, 4e-3)
    ms = synthetic(scene, truth, times, NOISE, seed)
    problem = Problem.build(list(truth), {scene.name: scene}, [], [ms])
    return fit(problem, ex), problem


def _metric_table(rows: dict[str, dict[str, Any]], sets: dict[str, dict[str, float]],
                  paper: dict[str, float], extra: Sequence[str]) -> list[str]:
    cols = list(paper) + [c for c in extra if c not in paper]
    head = "| coefficients | " + " | ".join(n.split(".")[1] for n in COEFFS) + " | " + \
        " | ".join(f"{c.replace('arm.', '')}" + (f" (paper {paper[c]:g})" if c in paper else "")
                   for c in cols) + " |"
    lines = [head, "|---|" + "---|" * (len(COEFFS) + len(cols))]
    for key, row in rows.items():
        vals = " | ".join(f"{sets[key][n]:.4g}" for n in COEFFS)
        ms = " | ".join(f"{row.get(c, float('nan')):.4g}" for c in cols)
        lines.append(f"| {key} | {vals} | {ms} |")
    return lines


def plot(fig5: dict[str, dict[str, Any]], fig7: dict[str, dict[str, Any]], path: Path) -> Path:
    fig, axes = plt.subplots(4, 1, figsize=(6.4, 10.4))
    panels = ((fig5, "arm.l[1]", "Fig. 5 water: l1 [m]", 6.9),
              (fig5, "arm.phi", "Fig. 5 water: phi [rad]", 4.34),
              (fig7, "arm.l[1]", "Fig. 7 (closed loop): l1 [m]", None),
              (fig7, "arm.phi", "Fig. 7 (closed loop): phi [rad]", None))
    for ax, (rows, var, title, paper_os) in zip(axes, panels):
        for k, (key, row) in enumerate(rows.items()):
            ax.plot(row["series.time"], row[f"series.{var}"], lw=1.2, ls="-" if k else "--",
                    label=key if key == "default" else f"fit {key}")
        if paper_os is not None:
            row = rows["default"]
            a, b = row[f"{var}.initial"], row[f"{var}.final"]
            ax.axhline(a + (b - a) * (1 + paper_os / 100), color="k", ls=":", lw=0.9,
                       label=f"paper's peak ({paper_os:g} % over the final value)")
        elif var == "arm.l[1]":
            ref = rows["default"].get("series.pid.r[1]")
            if ref is not None:
                ax.plot(rows["default"]["series.time"], ref, color="k", ls=":", lw=0.9,
                        label="reference r1")
        ax.set_title(title, fontsize=9)
        ax.set_xlim(0.15, 1.0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle("Fluid coefficients fitted to the paper's Fig. 5 water overshoots", fontsize=10)
    return save_figure(fig, path)


def main(argv: Sequence[str] | None = None) -> int:
    ap = command_parser("calibration", __doc__.split("\n\n")[0], measures=True)
    ap.add_argument("--figures", default=None, help="where calibration.png goes "
                    "(default: docs/figures/, or $CONTARM_FIGURES_DIR)")
    ap.add_argument("--out", default=None, help="intermediate files (default: out/calibration)")
    ap.add_argument("--workers", type=int, default=None, help="local worker processes "
                    "(default: one per core; 0: no cluster)")
    ap.add_argument("--scheduler", default=None, help="an existing Dask scheduler")
    ap.add_argument("--seeds", type=int, default=20, help="noise draws for the coverage (20)")
    a = ap.parse_args(argv)
    out = paths.out_dir(a.out) if a.out else paths.out_dir() / "calibration"
    scene = load_scene(paths.scene_file("fig5_water"))
    air = load_scene(paths.scene_file("fig5_air"))
    fig7 = load_scene(paths.scene_file("fig7"))
    with open_executor(a.workers, a.scheduler) as ex:
        _say(f"calibration on {ex.description}")
        fits = paper_fits(scene, ex)
        sets = coefficients(fits, scene)
        fig5_rows = runs_at(ex, scene, sets, series=True)
        lo, hi, air_ratio = ratio_sweep(scene, air, ex, out)
        shown = {k: sets[k] for k in ("default", "A", "C")}
        fig7_rows = runs_at(ex, fig7, shown, series=True)
        _say("fig7 done")
        rec = [recovery(scene, ex, truth, seed=0) for truth in RECOVER]
        inside = np.zeros(len(RECOVER[0]), dtype=int)
        for seed in range(a.seeds):
            r, _ = recovery(dataclasses.replace(scene, stop_time=0.5), ex, RECOVER[0],
                            seed=100 + seed)
            truth = np.array(list(RECOVER[0].values()))
            inside += (r.ci_low <= truth) & (truth <= r.ci_high)
        _say("recovery done")
        png = plot({k: fig5_rows[k] for k in shown}, fig7_rows, paths.figures_dir(a.figures)
                   / "calibration.png")
    body = report(fits, sets, fig5_rows, fig7_rows, (lo, hi, air_ratio), rec, inside, a.seeds,
                  png)
    path = write_results("calibration", "The fluid coefficients fitted to the paper", body,
                         command_line("calibration", argv), a.results)
    print(body)
    print(f"written: {path}, {png}")
    return 0


def report(fits: dict[str, tuple[FitResult, Problem]], sets: dict[str, dict[str, float]],
           fig5: dict[str, dict[str, Any]], fig7: dict[str, dict[str, Any]],
           ratios: tuple[float, float, float], rec: list[tuple[FitResult, Problem]],
           inside: np.ndarray, seeds: int, png: Path) -> str:
    lo, hi, air_ratio = ratios
    a_res = fits["A"][0]
    both = all(abs(r) <= 2.0 for r in a_res.residuals)
    source = ", ".join(sorted(set(fits["B"][0].bound_source)))
    lines = ["The paper does not list its fluid coefficients; docs/model.md fixes C_n = 1.2, "
             "C_f = 0.02, C_top = 1.17. The fits below (`contarm.distributed.fit`, "
             "scipy's least_squares, finite-difference Jacobian columns run in parallel; "
             f"bounds of C_n, C_f, C_top and d from {source}) move them to the paper's "
             "Fig. 5 water numbers, each target with an uncertainty of 0.1 %-points.", "",
             "## Fits to Fig. 5 in water", "",
             "| fit | what | result |", "|---|---|---|"]
    for key, what, _, _ in FITS:
        res, _ = fits[key]
        ok = all(abs(r) <= 2.0 for r in res.residuals)
        lines.append(f"| {key} | {what} | " + ", ".join(
            f"{n.split('.')[1]} = {v:.4g}" for n, v in zip(res.names, res.x))
            + f"; {'met' if ok else 'not met'} (residuals "
            + ", ".join(f"{r:+.2g} sigma" for r in res.residuals) + ") |")
    lines += ["", "Each fit's numbers (the runs at its coefficients):", ""]
    lines += _metric_table(fig5, sets, PAPER_FIG5, ["arm.l[1].final", "arm.phi.final"])
    lines += ["", "Fit A in detail:", "", fit_markdown(*fits["A"]), ""]
    sv = a_res.singular_values
    same_finals = all(len({f"{row[k]:.4g}" for row in fig5.values()}) == 1
                      for k in ("arm.l[1].final", "arm.phi.final"))
    further = all(abs(fig5["C"][k] - p) > abs(fig5["default"][k] - p)
                  for k, p in (("arm.l[1].rise_time", 0.12), ("arm.l[1].settling_time", 0.4)))
    lines += ["## Whether both overshoots can be met", "",
              f"Over a grid of C_n (0 to 2), C_top (0, 1.17) and d (5, 15 N s/m) in water, "
              f"phi overshoots {lo:.2f} to {hi:.2f} times as much as l1; in air (no fluid) "
              f"{air_ratio:.2f} times. The paper's ratio is {4.34 / 6.9:.2f} in water "
              f"(4.34 / 6.9) and {21.34 / 25.66:.2f} in air (21.34 / 25.66). "
              + ("Fit A meets both numbers." if both else
                 "The fluid coefficients and the damping scale both overshoots together, so "
                 "no choice of them meets both of the paper's numbers: fit A is the "
                 "least-squares compromise (l1 too low, phi too high). Its Jacobian's "
                 "singular values are " + ", ".join(f"{v:.3g}" for v in sv) + ": the "
                 "coefficients act as about one 'amount of drag', and C_n, C_f and C_top "
                 "are not identified separately by two overshoots."), "",
              "What does fit: C_n alone meets either overshoot (fits C and D), but not both. "
              + ("The steady states (l[1].final, phi.final) are the same in every row to "
                 "four digits: once the arm has settled, drag and damping do not act (in "
                 "air they differ, by the buoyancy). " if same_finals else "")
              + ("The paper's open-loop rise (0.12 s) and settling (0.4 s) move further "
                 "off as the drag is lowered to raise l1's overshoot (fit C): less drag, "
                 "faster rise and earlier settling." if further else ""), "",
              "## The same coefficients in Fig. 7", ""]
    lines += _metric_table(fig7, sets, PAPER_FIG7, ["arm.phi.overshoot"])
    c, dflt = fig7["C"], fig7["default"]

    def way(key: str, paper: float) -> str:
        return "towards" if abs(c[key] - paper) < abs(dflt[key] - paper) else "away from"

    lines += ["", f"With the coefficients of fit C (l1's open-loop overshoot as the paper's), "
              f"the closed loop's rise time changes by "
              f"{(c['arm.l[1].rise_time'] - dflt['arm.l[1].rise_time']) * 1e3:+.1f} ms "
              f"({way('arm.l[1].rise_time', 0.06)} the paper's 0.06 s) and its settling time "
              f"by {(c['arm.l[1].settling_time'] - dflt['arm.l[1].settling_time']) * 1e3:+.1f}"
              f" ms ({way('arm.l[1].settling_time', 0.1)} its 0.1 s); l1 still does not "
              "overshoot. The closed loop is dominated by the controller (u1 at its 50 N "
              "bound, then the integral term), so the coefficients move it by a few "
              "milliseconds only."
              + (f" But phi now overshoots ({c['arm.phi.overshoot']:.2f} %), as in the "
                 "paper's Fig. 7, where the default coefficients give no phi overshoot."
                 if c["arm.phi.overshoot"] > 0.1 and dflt["arm.phi.overshoot"] <= 0.1
                 else ""), "", f"![calibration](../figures/{png.name})", "",
              "## Recovery of known parameters", "",
              "Synthetic data: the Fig. 5 water scene run with known parameters, l[1..3] and "
              f"phi sampled every 4 ms with Gaussian noise (l: {NOISE['arm.l[1]']:g} m, phi: "
              f"{NOISE['arm.phi']:g} rad, given as the sigmas), fitted from the defaults.", ""]
    for truth, (res, prob) in zip(RECOVER, rec):
        t = np.array(list(truth.values()))
        inside_all = bool(np.all((res.ci_low <= t) & (t <= res.ci_high)))
        lines += [f"Truth {', '.join(f'{n} = {v:g}' for n, v in truth.items())}: "
                  f"{'inside' if inside_all else 'NOT inside'} the 95 % intervals.", "",
                  fit_markdown(res, prob), ""]
        if len(truth) == 3:
            rho = res.correlation
            lines += [f"Correlations: C_n/C_f {rho[0, 1]:+.4f}, C_n/C_top {rho[0, 2]:+.4f}, "
                      f"C_f/C_top {rho[1, 2]:+.4f}: even a whole measured series pins the "
                      "three coefficients down only as one combination; fitting them "
                      "separately needs other experiments (e.g. pure elongation, Fig. 8, "
                      "against bending).", ""]
    names = list(RECOVER[0])
    lines += [f"Coverage over {seeds} noise draws (the 0.5 s scene, truth "
              + ", ".join(f"{n} = {v:g}" for n, v in RECOVER[0].items()) + "): the 95 % "
              "interval held the truth " + ", ".join(
                  f"{k}/{seeds} times for {n}" for n, k in zip(names, inside)) + "."]
    return "\n".join(lines)
