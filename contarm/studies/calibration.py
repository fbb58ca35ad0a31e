"""The bore radius and the fluid coefficients calibrated to the paper:
``python -m contarm calibration``.

The paper gives neither the actuators' bore radius ``r_h`` (which sets the water they carry,
so the mass) nor its fluid coefficients. docs/model.md fixes r_h = 5 mm, C_n = 1.2,
C_f = 0.02, C_top = 1.17. This study fits them again, r_h among the free parameters, with the
bounds of the ContinuumArm parameter table, to two sets of numbers of the paper's Fig. 5 (the
air and the water scene together):

(a) the numbers its text states: the overshoots of l1 (25.66 % air, 6.9 % water) and of phi
    (21.34 %, 4.34 %). Fit A moves r_h, C_n, C_f, C_top to all four, A2 r_h and C_n to the two
    of l1, A3 to the two of phi. A grid over r_h, C_n and C_top measures the ratio of phi's
    overshoot to l1's, and the report derives why it stays above 1 in this model, while the
    text's ratio is below 1 in both media: the four numbers cannot be met together;
(b) the numbers read off its plotted curves, which carry no such contradiction: the steady
    states of l1 (about 0.0316 m in air, 0.0310 m in water) and the plotted overshoots (l1
    about 26 % and 5 %, phi about 34 % and 7 %), each with the error of reading a plot. Fit B
    moves r_h and C_n to all of them, B2 r_h alone to the two steady states.

Then it runs Fig. 7 (the closed loop) at the defaults and at fits A and B against the paper's
zero overshoot, 0.06 s rise and 0.1 s settling, and checks the fit itself on synthetic data: a
series of the model at known parameters plus Gaussian noise is fitted back, and the 95 %
intervals' coverage is counted over ``--seeds`` noise draws.

Writes docs/results/calibration.md and docs/figures/calibration.png (and .svg; ``--figures``);
the intermediate files go to out/calibration/.
"""
from __future__ import annotations

import dataclasses
import sys
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .. import paths
from ..analysis.plots import PAPER_STYLE, axis_label, plt, save_figure
from ..analysis.results import command_line, command_parser, write_results
from ..cosim.scene import Scene, load_scene
from ..distributed.cluster import Executor, open_executor
from ..distributed.design import grid
from ..distributed.fit import FitResult, Problem, fit, parse_target, synthetic
from ..distributed.fit_report import fit_markdown
from ..distributed.sweep import read_results, sweep

AIR, WATER = "fig5_air", "fig5_water"
COEFFS = ("arm.r_h", "arm.C_n", "arm.C_f", "arm.C_top", "arm.d")
DEFAULTS = (0.005, 1.2, 0.02, 1.17, 15.0)
# (a) the paper's text (section IV-D); sigma 0.1 %-points: stated to two decimals
TEXT = {AIR: {"arm.l[1].overshoot": 25.66, "arm.phi.overshoot": 21.34},
        WATER: {"arm.l[1].overshoot": 6.9, "arm.phi.overshoot": 4.34}}
TEXT_SIGMA = 0.1
# (b) read off the paper's plotted Fig. 5 (docs/model.md section 8): value, reading error
PLOT = {AIR: {"arm.l[1].final": (0.0316, 5e-4), "arm.l[1].overshoot": (26.0, 2.0),
              "arm.phi.overshoot": (34.0, 3.0)},
        WATER: {"arm.l[1].final": (0.0310, 5e-4), "arm.l[1].overshoot": (5.0, 1.0),
                "arm.phi.overshoot": (7.0, 1.5)}}


def _text(scene: str, key: str) -> str:
    return f"{scene}:{key}={TEXT[scene][key]}±{TEXT_SIGMA}"


def _plot(scene: str, key: str) -> str:
    v, s = PLOT[scene][key]
    return f"{scene}:{key}={v}±{s}"


L1, PHI, FINAL = "arm.l[1].overshoot", "arm.phi.overshoot", "arm.l[1].final"
FITS: tuple[tuple[str, str, tuple[str, ...], tuple[str, ...]], ...] = (
    ("A", "(a) r_h, C_n, C_f, C_top to the text's four overshoots", COEFFS[:4],
     (_text(AIR, L1), _text(AIR, PHI), _text(WATER, L1), _text(WATER, PHI))),
    ("A2", "(a) r_h, C_n to the text's l1 overshoots", COEFFS[:2],
     (_text(AIR, L1), _text(WATER, L1))),
    ("A3", "(a) r_h, C_n to the text's phi overshoots", COEFFS[:2],
     (_text(AIR, PHI), _text(WATER, PHI))),
    ("B", "(b) r_h, C_n to the plotted steady states and overshoots", COEFFS[:2],
     tuple(_plot(s, k) for s in (AIR, WATER) for k in (FINAL, L1, PHI))),
    ("B2", "(b) r_h to the plotted steady states", COEFFS[:1],
     (_plot(AIR, FINAL), _plot(WATER, FINAL))),
)
PAPER_FIG7 = {"arm.l[1].overshoot": 0.0, "arm.l[1].rise_time": 0.06,
              "arm.l[1].settling_time": 0.1}
SHOWN_METRICS = ("arm.l[1].overshoot", "arm.phi.overshoot", "arm.l[1].final", "arm.phi.final",
                 "arm.l[1].peak", "arm.l[1].rise_time")
NOISE = {"arm.l[1]": 2e-4, "arm.l[2]": 2e-4, "arm.l[3]": 2e-4, "arm.phi": 5e-3}
RECOVER = ({"arm.r_h": 0.004, "arm.C_n": 0.8},
           {"arm.C_n": 0.8, "arm.C_f": 0.05, "arm.C_top": 0.5})


def _say(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def paper_fits(scenes: dict[str, Scene], ex: Executor) -> dict[str, tuple[FitResult, Problem]]:
    out = {}
    for key, what, names, targets in FITS:
        problem = Problem.build(list(names), scenes,
                                [parse_target(t, WATER) for t in targets], [])
        res = fit(problem, ex)
        _say(f"fit {key} ({what}): " + ", ".join(f"{n} = {v:.4g}"
                                               for n, v in zip(names, res.x)))
        out[key] = (res, problem)
    return out


def coefficients(fits: dict[str, tuple[FitResult, Problem]]) -> dict[str, dict[str, float]]:
    """'default' and each fit: the values of every coefficient."""
    default = dict(zip(COEFFS, DEFAULTS))
    sets = {"default": default}
    for key, (res, _) in fits.items():
        sets[key] = {**default, **{n: float(v) for n, v in zip(res.names, res.x)}}
    return sets


def runs_at(ex: Executor, scene: Scene, sets: dict[str, dict[str, float]],
            series: bool = False) -> dict[str, dict[str, Any]]:
    spec = ex.spec(scene, series)
    rows = ex.run([(spec, s) for s in sets.values()])
    return dict(zip(sets, rows))


def ratio_sweep(water: Scene, air: Scene, ex: Executor, out: Path
                ) -> tuple[tuple[float, float], tuple[float, float]]:
    """((smallest, largest) phi/l1 overshoot ratio in water over a grid of r_h, C_n, C_top),
    (the same in air over r_h, where the fluid does not act)."""
    found = []
    for scene, axes in ((water, ["arm.r_h=0.0025:0.0075:3", "arm.C_n=0:2:5",
                                 "arm.C_top=0,1.17"]),
                        (air, ["arm.r_h=0.0025:0.0075:5"])):
        path = out / f"ratio_{scene.name}.parquet"
        path.unlink(missing_ok=True)                     # measure afresh, never resume
        res = sweep(scene, grid(axes), path, ex, progress=False, plots=True)
        t = read_results(res.path)
        l1 = np.asarray(t.column("arm.l[1].overshoot").to_numpy(), dtype=float)
        phi = np.asarray(t.column("arm.phi.overshoot").to_numpy(), dtype=float)
        found.append((float(np.nanmin(phi / l1)), float(np.nanmax(phi / l1))))
    return found[0], found[1]


def recovery(scene: Scene, ex: Executor, truth: dict[str, float], seed: int
             ) -> tuple[FitResult, Problem]:
    times = np.arange(0.0, scene.stop_time + 1e-9, 4e-3)
    ms = synthetic(scene, truth, times, NOISE, seed)
    problem = Problem.build(list(truth), {scene.name: scene}, [], [ms])
    return fit(problem, ex), problem


def _fmt(name: str, v: float) -> str:
    return f"{v * 1e3:.3g} mm" if name == "arm.r_h" else f"{v:.4g}"


def _metric_table(rows: dict[str, dict[str, dict[str, Any]]],
                  sets: dict[str, dict[str, float]], metrics: Sequence[str]) -> list[str]:
    """One row per coefficient set and scene: the coefficients, then the metrics."""
    head = ("| coefficients | scene | " + " | ".join(n.split(".")[1] for n in COEFFS) + " | "
            + " | ".join(m.replace("arm.", "") for m in metrics) + " |")
    lines = [head, "|---|---|" + "---|" * (len(COEFFS) + len(metrics))]
    for key in sets:
        for scene, by_set in rows.items():
            vals = " | ".join(_fmt(n, sets[key][n]) for n in COEFFS)
            ms = " | ".join(f"{by_set[key].get(m, float('nan')):.4g}" for m in metrics)
            lines.append(f"| {key} | {scene} | {vals} | {ms} |")
    return lines


def plot(fig5: dict[str, dict[str, dict[str, Any]]], fig7: dict[str, dict[str, Any]],
         path: Path) -> Path:
    """Fig. 5 air and water (l1, phi) and Fig. 7 at the defaults and at fits A and B, with
    the peaks the paper's text and its plots imply."""
    fig, axes = plt.subplots(3, 2, figsize=(9.6, 8.4), sharex=True)
    panels = [(fig5[AIR], AIR, "arm.l[1]"), (fig5[AIR], AIR, "arm.phi"),
              (fig5[WATER], WATER, "arm.l[1]"), (fig5[WATER], WATER, "arm.phi"),
              (fig7, "fig7", "arm.l[1]"), (fig7, "fig7", "arm.phi")]
    for ax, (rows, scene, var) in zip(axes.ravel(), panels):
        for k, (key, row) in enumerate(rows.items()):
            ax.plot(row["series.time"], row[f"series.{var}"], lw=1.2,
                    ls=("-", "--", "-.")[k % 3],
                    label="default (r_h 5 mm)" if key == "default" else f"fit {key}")
        metric = f"{var}.overshoot"
        row = rows["default"]
        a, b = row[f"{var}.initial"], row[f"{var}.final"]
        if scene in TEXT:
            os_text, (os_plot, _) = TEXT[scene][metric], PLOT[scene][metric]
            ax.axhline(b + (b - a) * os_text / 100, **PAPER_STYLE,
                       label=f"paper (text): overshoot {os_text:g} %")
            ax.axhline(b + (b - a) * os_plot / 100, color="0.55", lw=0.8, ls="--",
                       label=f"paper (plot): overshoot about {os_plot:g} %")
        elif var == "arm.l[1]" and row.get("series.pid.r[1]") is not None:
            ax.plot(row["series.time"], row["series.pid.r[1]"], color="k", ls=":", lw=0.9,
                    label="reference r1")
        ax.set_title(scene, fontsize=9)
        ax.set_ylabel(axis_label(var))
        ax.set_xlim(0.15, 1.0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle("Bore radius and fluid coefficients fitted to the paper's Fig. 5 "
                 "(the paper's text and plots disagree on phi)", fontsize=10)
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
    water = load_scene(paths.scene_file(WATER))
    air = load_scene(paths.scene_file(AIR))
    fig7 = load_scene(paths.scene_file("fig7"))
    scenes = {AIR: air, WATER: water}
    with open_executor(a.workers, a.scheduler) as ex:
        _say(f"calibration on {ex.description}")
        fits = paper_fits(scenes, ex)
        sets = coefficients(fits)
        fig5_rows = {n: runs_at(ex, s, sets, series=True) for n, s in scenes.items()}
        water_ratio, air_ratio = ratio_sweep(water, air, ex, out)
        shown = {k: sets[k] for k in ("default", "A", "B")}
        fig7_rows = runs_at(ex, fig7, shown, series=True)
        _say("fig7 done")
        rec = [recovery(water, ex, truth, seed=0) for truth in RECOVER]
        inside = np.zeros(len(RECOVER[0]), dtype=int)
        for seed in range(a.seeds):
            r, _ = recovery(dataclasses.replace(water, stop_time=0.5), ex, RECOVER[0],
                            seed=100 + seed)
            truth = np.array(list(RECOVER[0].values()))
            inside += (r.ci_low <= truth) & (truth <= r.ci_high)
        _say("recovery done")
        png = plot({n: {k: rows[k] for k in shown} for n, rows in fig5_rows.items()},
                   fig7_rows, paths.figures_dir(a.figures) / "calibration.png")
    body = report(fits, sets, fig5_rows, fig7_rows, (water_ratio, air_ratio), rec, inside,
                  a.seeds, png)
    path = write_results("calibration", "The bore radius and the fluid coefficients fitted "
                         "to the paper", body, command_line("calibration", argv), a.results)
    print(body)
    print(f"written: {path}, {png}")
    return 0


def _elongation_damping_ratio(r_h: float) -> float:
    """d/(2 sqrt(k1 m/9)) of the straight arm's elongation mode (Table I with the bore r_h;
    m = m0 + 3 rho_w pi r_h^2 L0, docs/model.md sections 3 and 7)."""
    from ..model.params import ArmParams
    p = ArmParams(r_h=r_h)
    m = p.m0 + 3 * p.rho_w * np.pi * r_h ** 2 * p.L0
    return float(p.d / (2 * np.sqrt(p.k1 * m / 9)))


def _met(res: FitResult) -> bool:
    return all(abs(r) <= 2.0 for r in res.residuals)


DERIVATION = (
    "Why the text's four overshoots cannot be met together. For a bend away from actuator 1 "
    "the constant-curvature geometry gives l1 = e + r phi exactly, with e = s - L0 the "
    "elongation of the backbone (the mean of l1, l2, l3). After the step, the elongation mode "
    "is overdamped: its mass is m/9 (docs/model.md section 7), its stiffness k1 and its "
    "damping d, a damping ratio d/(2 sqrt(k1 m/9)) = {zeta_lo:.2g} to {zeta_hi:.2g} for r_h "
    "from 7.5 to 2.5 mm (the fluid only adds to it), so e rises to its final value e_f "
    "without passing it, e(t) <= e_f (as far as the modes decouple; the grid below measures "
    "the result). "
    "At l1's peak therefore l1_peak <= e_f + r phi_peak, and with l1_f = e_f + r phi_f,\n\n"
    "    overshoot(l1) = (l1_peak - l1_f)/l1_f <= r (phi_peak - phi_f)/(e_f + r phi_f)\n"
    "                  = overshoot(phi) * r phi_f/(e_f + r phi_f) < overshoot(phi),\n\n"
    "since e_f > 0 (the step lengthens the section). No fluid law that dissipates and no bore "
    "radius in that range changes this: phi overshoots more than l1. The paper's text has "
    "it the other way round in both media (21.34 % < 25.66 % in air, 4.34 % < 6.9 % in "
    "water), its plots the model's way (about 34 % > 26 %, 7 % > 5 %). The grid below "
    "measures the ratio.")


def report(fits: dict[str, tuple[FitResult, Problem]], sets: dict[str, dict[str, float]],
           fig5: dict[str, dict[str, dict[str, Any]]], fig7: dict[str, dict[str, Any]],
           ratios: tuple[tuple[float, float], tuple[float, float]],
           rec: list[tuple[FitResult, Problem]], inside: np.ndarray, seeds: int,
           png: Path) -> str:
    (wlo, whi), (alo, ahi) = ratios
    source = ", ".join(sorted(set(fits["A"][0].bound_source)))
    lines = ["The paper gives neither the bore radius r_h of the actuators nor its fluid "
             "coefficients; docs/model.md fixes r_h = 5 mm, C_n = 1.2, C_f = 0.02, "
             "C_top = 1.17. The fits below (`contarm.distributed.fit`, scipy's least_squares, "
             "finite-difference Jacobian columns run in parallel; bounds from "
             f"{source}) move them to (a) the numbers the paper's text states for Fig. 5 "
             f"(the overshoots, each with an uncertainty of {TEXT_SIGMA:g} %-points) and (b) "
             "the numbers read off its plotted Fig. 5 curves (steady states and overshoots, "
             "each with the error of reading a plot). The paper's text and plots disagree "
             "on phi: the text's phi overshoots are smaller than l1's, the plotted ones "
             "larger (docs/model.md section 8). The peak times of the plots are not "
             "available here as numbers, so no fit uses them. Air and water are fitted "
             "together: r_h acts in both, the fluid coefficients in water only. A target "
             "counts as met within 2 sigma.", "",
             "## The fits", "",
             "| fit | what | result |", "|---|---|---|"]
    for key, what, _, _ in FITS:
        res, _ = fits[key]
        lines.append(f"| {key} | {what} | " + ", ".join(
            f"{n.split('.')[1]} = {_fmt(n, v)}" for n, v in zip(res.names, res.x))
            + f"; {'met' if _met(res) else 'not met'} (residuals "
            + ", ".join(f"{r:+.2g} sigma" for r in res.residuals) + ") |")
    lines += ["", "The runs at each fit's values:", ""]
    lines += _metric_table(fig5, sets, SHOWN_METRICS)
    for key in ("A", "B"):
        lines += ["", f"Fit {key} in detail (standard errors and 95 % intervals from the "
                  "Jacobian at the solution):", "", fit_markdown(*fits[key]), ""]
    moved = {n: (fits["B"][0].x[j], fits["B"][0].ci_low[j], fits["B"][0].ci_high[j])
             for j, n in enumerate(fits["B"][0].names)}
    rh, lo, hi = moved["arm.r_h"]
    inside_default = lo <= 0.005 <= hi
    zeta = [_elongation_damping_ratio(r_h) for r_h in (0.0075, 0.0025)]
    lines += ["## (a) The text's numbers cannot be met together", "",
              DERIVATION.format(zeta_lo=zeta[0], zeta_hi=zeta[1]), "",
              f"Measured: over r_h from 2.5 to 7.5 mm, C_n from 0 to 2 and C_top of 0 and "
              f"1.17 in water, phi overshoots {wlo:.2f} to {whi:.2f} times as much as l1; in "
              f"air (no fluid), over r_h from 2.5 to 7.5 mm, {alo:.2f} to {ahi:.2f} times. "
              f"The text's ratio is {4.34 / 6.9:.2f} in water and {21.34 / 25.66:.2f} in air. "
              + ("So fit A cannot meet all four: it is the least-squares compromise, l1 too "
                 "low where phi is too high. " if not _met(fits["A"][0]) else
                 "Fit A meets all four nonetheless (against the derivation: check it). ")
              + f"Either pair alone is {'met' if _met(fits['A2'][0]) else 'not met'} for "
              f"l1 (A2) and {'met' if _met(fits['A3'][0]) else 'not met'} for phi (A3), at "
              "values of r_h and C_n that then miss the other pair.", "",
              "## (b) The plotted curves", "",
              f"Fit B moves r_h to {rh * 1e3:.3g} mm (95 % interval {lo * 1e3:.3g} .. "
              f"{hi * 1e3:.3g} mm) and C_n to {moved['arm.C_n'][0]:.3g} (interval "
              f"{moved['arm.C_n'][1]:.3g} .. {moved['arm.C_n'][2]:.3g}); the targets are "
              f"{'met' if _met(fits['B'][0]) else 'not all met'}. The default 5 mm is "
              f"{'inside' if inside_default else 'outside'} r_h's interval. Fit B2 (the two "
              f"steady states alone, where the fluid does not act) gives r_h = "
              f"{fits['B2'][0].x[0] * 1e3:.3g} mm: the steady states in air and in water "
              "differ by the buoyancy and by the weight of the water in the actuators, so "
              "they measure the bore directly.", "",
              "## The same values in Fig. 7", ""]
    lines += _metric_table({"fig7": fig7}, {k: sets[k] for k in fig7},
                           list(PAPER_FIG7) + ["arm.phi.overshoot"])
    lines += ["", "The paper's Fig. 7: zero length overshoot, rise time 0.06 s, settling time "
              "0.1 s. The closed loop is dominated by the controller (u1 at its 50 N bound at "
              "first, then the integral term), so the fitted values move it little.",
              "", f"![calibration](../figures/{png.name})", "",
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
