"""PNG figures laid out like the paper's: one panel per ``[[plots]]`` entry, stacked, time on
the shared x axis; reference signals dashed."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..atomic import atomic_path  # noqa: E402
from ..cosim.result import Result  # noqa: E402
from ..cosim.scene import Scene  # noqa: E402



def save_figure(fig: Any, path: Path, dpi: int = 120) -> Path:
    """Lay out, write (creating the folder) and close a figure: the end of every plot."""
    fig.tight_layout()
    try:
        with atomic_path(path) as tmp:      # the format from the real name's suffix
            fig.savefig(tmp, dpi=dpi, format=path.suffix.lstrip(".") or "png")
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


def plot_scene(scene: Scene, result: Result, path: Path) -> Path:
    n = len(scene.plots)
    if n == 0:
        raise ValueError(f"{scene.path}: no [[plots]] to draw")
    paths = any(spec.x for spec in scene.plots)       # a panel against a variable, not time
    fig, axes = plt.subplots(n, 1, figsize=(6.4, 2.4 * n + 0.6), sharex=not paths,
                             squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, spec in zip(axes[:, 0], scene.plots):
        xs = result.column(spec.x) if spec.x else result.time
        labels = list(spec.labels) if spec.labels else _distinct_labels(spec.variables)
        for j, var in enumerate(spec.variables):
            ax.plot(xs, result.column(var), color=colors[j % len(colors)], lw=1.4,
                    label=labels[j])
        for var, label in zip(spec.references, _distinct_labels(spec.references)):
            ax.plot(xs, result.column(var), color="k", ls="--", lw=1.0,
                    label=label + " (reference)")
        ax.set_ylabel(spec.ylabel)
        if spec.title:
            ax.set_title(spec.title, fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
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
    fig.suptitle(scene.title or scene.name, fontsize=11)
    return save_figure(fig, path)


def plot_overlay(runs: dict[str, tuple[Scene, Result]], variables: list[list[str]],
                 ylabels: list[str], title: str, path: Path) -> Path:
    """Several scenes in one figure (e.g. Fig. 5: air solid, water dashed), one panel per
    group of variables; the line style tells the scene, the colour the variable."""
    styles = ["-", "--", ":", "-."]
    fig, axes = plt.subplots(len(variables), 1, figsize=(6.4, 2.6 * len(variables) + 0.6),
                             sharex=True, squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, group, ylabel in zip(axes[:, 0], variables, ylabels):
        for k, (name, (_, res)) in enumerate(runs.items()):
            for j, var in enumerate(group):
                ax.plot(res.time, res.column(var), color=colors[j % len(colors)],
                        ls=styles[k % len(styles)], lw=1.3, label=f"{_label(var)} ({name})")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best", ncol=2)
    axes[-1, 0].set_xlabel("time [s]")
    first = next(iter(runs.values()))[1]
    axes[-1, 0].set_xlim(first.time[0], first.time[-1])
    fig.suptitle(title, fontsize=11)
    return save_figure(fig, path)
