"""What a fit writes: ``fit.json`` (every number of the FitResult), ``fit.md`` (the tables of
``fit_markdown``) and ``fit.png`` (each scene's fitted variables before and after, with the
measured series and the target values).
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ..analysis.plots import axis_label, plt, save_figure
from ..atomic import write_text_atomic
from .cluster import Executor
from .fit import FitResult, Problem
from .runner import OK


def _num(v: float) -> str:
    return "inf" if np.isinf(v) else f"{v:.5g}"


def fit_markdown(res: FitResult, problem: Problem) -> str:
    """The parameters (start, fitted, standard error, 95 % interval, bounds and their source)
    and the target residuals before and after."""
    lines = ["| parameter | start | fitted | standard error | 95 % interval | bounds (from) |",
             "|---|---|---|---|---|---|"]
    for j, n in enumerate(res.names):
        ci = (f"{_num(res.ci_low[j])} .. {_num(res.ci_high[j])}" if res.identified[j]
              else "not identified")
        near = 1e-2 * max(abs(res.x0[j]), 1e-3)      # within 1 % of the start's size
        bound = (" (at its lower bound)" if res.x[j] - res.lower[j] <= near else
                 " (at its upper bound)" if res.upper[j] - res.x[j] <= near else "")
        lines.append(f"| `{n}` | {res.x0[j]:.5g} | {res.x[j]:.5g}{bound} | "
                     f"{_num(res.stderr[j])} | "
                     f"{ci} | [{_num(res.lower[j])}, {_num(res.upper[j])}] "
                     f"({res.bound_source[j]}) |")
    if problem.targets:
        lines += ["", "| target | paper / wanted | sigma | before | after |", "|---|---|---|---|---|"]
        for k, t in enumerate(problem.targets):
            before = t.value + res.residuals0[k] * t.sigma
            after = t.value + res.residuals[k] * t.sigma
            lines.append(f"| `{t.label}` | {t.value:.4g} | {t.sigma:.3g} | {before:.4g} | "
                         f"{after:.4g} |")
    k0 = len(problem.targets)
    for ms in problem.measured:
        for c in ms.columns:
            size = len(ms.time)
            rb = res.residuals0[k0:k0 + size] * ms.sigma[c]
            ra = res.residuals[k0:k0 + size] * ms.sigma[c]
            lines.append(f"\n`{ms.scene}:{c}`: RMS misfit {np.sqrt(np.mean(rb ** 2)):.3g} "
                         f"before, {np.sqrt(np.mean(ra ** 2)):.3g} after ({size} samples).")
            k0 += size
    lines += ["", f"Cost (half the sum of squared residuals) {res.cost0:.4g} before, "
              f"{res.cost:.4g} after; {len(res.residuals)} residuals, {len(res.names)} "
              f"parameters, s^2 = {res.s2:.3g}; singular values of J: "
              + ", ".join(f"{s:.3g}" for s in res.singular_values)
              + f"; {res.runs} runs in {res.wall_time:.1f} s; least_squares: {res.message}"]
    return "\n".join(lines)


def _series(executor: Executor, problem: Problem, points: list[np.ndarray]
            ) -> list[dict[str, dict[str, Any]]]:
    """Each scene's recorded series at each point: [{scene: row}]."""
    specs = {n: executor.spec(s, True) for n, s in problem.scenes.items()}
    jobs = [(specs[n], problem.overrides(x)) for x in points for n in problem.scenes]
    rows = executor.run(jobs)
    out = []
    for i in range(len(points)):
        out.append({n: rows[i * len(problem.scenes) + k]
                    for k, n in enumerate(problem.scenes)})
    return out


def plot_fit(res: FitResult, problem: Problem, executor: Executor, path: Path,
             title: str = "") -> Path:
    """Before (dashed) and after (solid), per scene one panel per fitted variable."""
    before, after = _series(executor, problem, [res.x0, res.x])
    panels: list[tuple[str, str]] = []
    for t in problem.targets:
        if (t.scene, t.variable) not in panels:
            panels.append((t.scene, t.variable))
    for ms in problem.measured:
        panels += [(ms.scene, c) for c in ms.columns if (ms.scene, c) not in panels]
    fig, axes = plt.subplots(len(panels), 1, figsize=(6.4, 2.3 * len(panels) + 0.8),
                             squeeze=False)
    for ax, (scene, var) in zip(axes[:, 0], panels):
        for row, style, label in ((before[scene], "--", "before"), (after[scene], "-", "after")):
            if row["status"] == OK:
                ax.plot(row["series.time"], row[f"series.{var}"], ls=style, lw=1.3,
                        label=label)
        for ms in problem.measured:
            if ms.scene == scene and var in ms.columns:
                ax.plot(ms.time, ms.columns[var], ".", ms=2, color="k", alpha=0.5,
                        label="measured")
        wanted = [f"{t.metric} {t.value:g}" for t in problem.targets
                  if t.scene == scene and t.variable == var]
        ax.set_title(f"{scene}: {var}" + (f" (target {', '.join(wanted)})" if wanted else ""),
                     fontsize=9)
        ax.set_ylabel(axis_label(var))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel("time [s]")
    fit_text = ", ".join(f"{n.split('.', 1)[1]} {a:.3g} -> {b:.3g}"
                         for n, a, b in zip(res.names, res.x0, res.x))
    fig.suptitle((title + "\n" if title else "") + fit_text, fontsize=9)
    return save_figure(fig, path)


def write_fit(res: FitResult, problem: Problem, executor: Executor, out: Path,
              title: str = "Fit") -> list[Path]:
    """fit.json, fit.md and fit.png in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    j = out / "fit.json"
    write_text_atomic(j, json.dumps(res.as_dict(), indent=2) + "\n")
    md = out / "fit.md"
    write_text_atomic(md, f"# {title}\n\n{fit_markdown(res, problem)}\n")
    png = plot_fit(res, problem, executor, out / "fit.png", title)
    return [j, md, png]
