"""Figures laid out like the paper's: one panel per ``[[plots]]`` entry, stacked, time on the
shared x axis; reference signals dashed. Every figure is written twice, as PNG (200 dpi) and as
SVG beside it, so that it can go into a paper as a raster or a vector.

Made to be read in print: curves that coincide (l2 = l3 under one input) are drawn solid and
dashed in two colours with one legend entry "l2 = l3"; a panel whose values are all zero to
round-off (phi under equal inputs) gets a fixed axis around 0 and says so, instead of showing
1e-15 noise at full scale; the numbers the paper's text states (overshoot, rise and settling
time, steady state) are thin grey lines labelled "paper (text)".
"""
from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.legend_handler import HandlerTuple  # noqa: E402

from ..atomic import atomic_path  # noqa: E402
from ..cosim.result import Result  # noqa: E402
from ..cosim.scene import Scene  # noqa: E402

DPI = 200
VECTOR = ".svg"
# a panel whose largest value is below this is zero to round-off (its units: rad or m)
ROUND_OFF = 1e-9
# the half-height of the axis of such a panel, in its units
ZERO_AXIS = 0.1
# curves within this fraction of the panel's range of each other coincide
COINCIDE = 1e-6
PAPER_STYLE = dict(color="0.35", lw=0.8, ls=":")


def save_figure(fig: Any, path: Path, dpi: int = DPI) -> Path:
    """Lay out, write (creating the folder) and close a figure: the end of every plot. Writes
    ``path`` (PNG at ``dpi``) and the same figure as SVG beside it; returns ``path``."""
    fig.tight_layout()
    try:
        for target in (path, path.with_suffix(VECTOR)):   # PNG at dpi, then the vector copy
            with atomic_path(target) as tmp:    # the format from the real name's suffix
                fig.savefig(tmp, dpi=dpi, format=target.suffix.lstrip(".") or "png")
    finally:
        plt.close(fig)
    return path


def _label(var: str) -> str:
    """'arm.l[1]' -> 'l1', 'arm.phi' -> 'phi', 'pid.r[1]' -> 'r1'."""
    name = var.split(".", 1)[1]
    name = name.replace("[", "").replace("]", "")
    greek = {"phi": r"$\phi$", "theta": r"$\theta$"}
    if name in greek:
        return greek[name]
    base = name.rstrip("0123456789")
    if base in greek:                                  # 'phi2' (a section's) -> phi_2
        return greek[base][:-1] + "_{" + name[len(base):] + "}$"
    if name.startswith("tau_e"):
        return r"$\tau_{e," + name[5:] + "}$"
    digits = name[len(name.rstrip("0123456789")):]
    if digits and len(name) > len(digits):
        base = name[:-len(digits)]
        head, _, sub = base.partition("_")           # 'p_tip2' -> p_{tip,2}
        return f"${head}_{{{sub + ',' if sub else ''}{digits}}}$"
    return name


def _distinct_labels(variables: tuple[str, ...] | list[str]) -> list[str]:
    """_label of each variable, with its unit's name where two units' variables would read
    the same ('pid1.u[1]', 'pid2.u[1]' -> 'u_1 (pid1)', 'u_1 (pid2)')."""
    labels = [_label(v) for v in variables]
    return [f"{lab} ({v.split('.', 1)[0]})" if labels.count(lab) > 1 else lab
            for v, lab in zip(variables, labels)]


def coinciding_groups(columns: list[np.ndarray]) -> list[list[int]]:
    """Indices of the columns grouped by coincidence: two columns are one group when they
    differ nowhere by more than COINCIDE times the panel's range (l2 and l3 under one input
    agree to round-off). Groups keep the columns' order."""
    values = np.concatenate([np.ravel(c) for c in columns]) if columns else np.zeros(1)
    scale = float(np.ptp(values)) or float(np.max(np.abs(values))) or 1.0
    groups: list[list[int]] = []
    for j, col in enumerate(columns):
        for g in groups:
            if np.max(np.abs(col - columns[g[0]])) <= COINCIDE * scale:
                g.append(j)
                break
        else:
            groups.append([j])
    return groups


def is_round_off(columns: list[np.ndarray]) -> bool:
    """Every value of every column is zero to round-off (below ROUND_OFF)."""
    return bool(columns) and all(float(np.max(np.abs(c))) < ROUND_OFF for c in columns)


def _join_labels(labels: list[str]) -> str:
    """['$l_{2}$', '$l_{3}$'] -> '$l_{2} = l_{3}$' (one math run reads better than two)."""
    if all(lab.startswith("$") and lab.endswith("$") for lab in labels):
        return "$" + " = ".join(lab.strip("$") for lab in labels) + "$"
    return " = ".join(labels)


def _draw_curves(ax: Any, xs: np.ndarray, cols: list[np.ndarray], labels: list[str]
                 ) -> tuple[list[Any], list[str]]:
    """The curves of one panel; coinciding ones solid under dashed, one legend entry."""
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    handles: list[Any] = []
    names: list[str] = []
    for group in coinciding_groups(cols):
        lines = []
        for k, j in enumerate(group):
            lines.append(ax.plot(xs, cols[j], color=colors[j % len(colors)],
                                 lw=1.6 if k == 0 else 1.2,
                                 ls="-" if k == 0 else (0, (4, 3 + 2 * k)))[0])
        handles.append(tuple(lines) if len(lines) > 1 else lines[0])
        names.append(_join_labels([labels[j] for j in group]))
    return handles, names


def _paper_marks(ax: Any, scene: Scene, result: Result, metrics: dict[str, Any] | None,
                 variables: tuple[str, ...]) -> tuple[list[Any], list[str]]:
    """Thin lines at the numbers the paper's text states for this panel's variables: the peak
    an overshoot implies (on our initial and final values), a steady state, and the times a
    rise or settling time implies after the step. ``metrics``: the run's own."""
    if scene.metrics is None or not metrics:
        return [], []
    handles: list[Any] = []
    names: list[str] = []
    t0 = scene.metrics.step_time
    for var in variables:
        paper = scene.metrics.paper.get(var, {})
        ours = metrics.get(var)
        if not paper or not ours:
            continue
        what = []
        for key, value in paper.items():
            amp = ours["final"] - ours["initial"]
            if key == "overshoot":
                h = ax.axhline(ours["final"] + value / 100.0 * amp, **PAPER_STYLE)
                what.append(f"overshoot {value:g} %")
            elif key in ("final", "peak"):
                h = ax.axhline(value, **PAPER_STYLE)
                what.append(f"{key} {value:g}")
            elif key in ("rise_time", "settling_time"):
                h = ax.axvline(t0 + value, **PAPER_STYLE)
                what.append(f"{key.replace('_', ' ')} {value:g} s")
            else:
                continue
        if what:
            handles.append(h)
            names.append(f"paper (text), {_label(var)}: " + ", ".join(what))
    return handles, names


def plot_scene(scene: Scene, result: Result, path: Path,
               metrics: dict[str, Any] | None = None) -> Path:
    """The scene's figure. With the run's step ``metrics`` (scene_metrics' dict), the paper's
    stated numbers are marked (leave them out for a variant: they are the default's)."""
    n = len(scene.plots)
    if n == 0:
        raise ValueError(f"{scene.path}: no [[plots]] to draw")
    paths = any(spec.x for spec in scene.plots)       # a panel against a variable, not time
    fig, axes = plt.subplots(n, 1, figsize=(6.4, 2.4 * n + 0.6), sharex=not paths,
                             squeeze=False)
    for ax, spec in zip(axes[:, 0], scene.plots):
        xs = result.column(spec.x) if spec.x else result.time
        labels = list(spec.labels) if spec.labels else _distinct_labels(spec.variables)
        cols = [result.column(v) for v in spec.variables]
        handles, names = _draw_curves(ax, xs, cols, labels)
        for var, label in zip(spec.references, _distinct_labels(spec.references)):
            handles.append(ax.plot(xs, result.column(var), color="k", ls="--", lw=1.0)[0])
            names.append(label + " (reference)")
        if not spec.x:
            h, nm = _paper_marks(ax, scene, result, metrics, spec.variables)
            handles += h
            names += nm
        if is_round_off(cols):
            biggest = max(float(np.max(np.abs(c))) for c in cols)
            ax.set_ylim(-ZERO_AXIS, ZERO_AXIS)
            ax.text(0.02, 0.9, f"zero to round-off (max |value| = {biggest:.1e})",
                    transform=ax.transAxes, fontsize=8, va="top")
        ax.set_ylabel(spec.ylabel)
        if spec.title:
            ax.set_title(spec.title, fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(handles, names, fontsize=7, loc="best",
                  handler_map={tuple: HandlerTuple(ndivide=None)})
        if spec.x:
            ax.set_xlabel(spec.xlabel or _label(spec.x))
            ax.set_aspect("equal", adjustable="datalim")
        elif paths:
            ax.set_xlabel("time [s]")
            ax.set_xlim(result.time[0], result.time[-1])
    if not paths:
        axes[-1, 0].set_xlabel("time [s]")
        axes[-1, 0].set_xlim(result.time[0], result.time[-1])
    from ..viz.snapshots import add_shape_panel
    add_shape_panel(fig, scene, result)             # the arm's shape beside the series
    # a variant's title names every changed setting: wrapped, so that it fits the figure
    fig.suptitle(textwrap.fill(scene.title or scene.name, 80), fontsize=11)
    return save_figure(fig, path)


def plot_overlay(runs: dict[str, tuple[Scene, Result]], variables: list[list[str]],
                 ylabels: list[str], title: str, path: Path) -> Path:
    """Several scenes in one figure (e.g. Fig. 5: air solid, water dashed), one panel per
    group of variables; the line style tells the scene, the colour the variable. Variables
    that coincide within every run (l2 = l3) share one colour and one legend entry."""
    styles = ["-", "--", ":", "-."]
    fig, axes = plt.subplots(len(variables), 1, figsize=(6.4, 2.6 * len(variables) + 0.6),
                             sharex=True, squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, group, ylabel in zip(axes[:, 0], variables, ylabels):
        same = None
        for _, res in runs.values():
            g = coinciding_groups([res.column(v) for v in group])
            same = g if same is None or g == same else [[j] for j in range(len(group))]
        for k, (name, (_, res)) in enumerate(runs.items()):
            for members in same or []:
                lab = _join_labels([_label(group[j]) for j in members])
                ax.plot(res.time, res.column(group[members[0]]),
                        color=colors[members[0] % len(colors)], ls=styles[k % len(styles)],
                        lw=1.3, label=f"{lab} ({name})")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best", ncol=2)
    axes[-1, 0].set_xlabel("time [s]")
    first = next(iter(runs.values()))[1]
    axes[-1, 0].set_xlim(first.time[0], first.time[-1])
    fig.suptitle(title, fontsize=11)
    return save_figure(fig, path)


# the unit of a recorded variable, by its name without unit and index (docs/model.md section 9)
UNITS = {"l": "m", "ldot": "m/s", "lddot": "m/s^2", "phi": "rad", "theta": "rad", "s": "m",
         "p_tip": "m", "tau_e": "N", "F_tip": "N", "u": "N", "r": "m", "y": "m",
         "ydot": "m/s", "E_kin": "J", "E_pot": "J"}


def unit_of(var: str) -> str:
    """'arm.l[1]' -> 'm', 'arm.phi' -> 'rad'; '' for a name without a known unit."""
    name = var.split(".", 1)[-1].split("[", 1)[0]
    return UNITS.get(name, "")


def axis_label(var: str, what: str = "") -> str:
    """'arm.l[1]' -> 'l1 [m]' (with ``what``: 'l1 steady state [m]'), for an axis."""
    unit = unit_of(var)
    text = _label(var) + (f" {what}" if what else "")
    return f"{text} [{unit}]" if unit else text
