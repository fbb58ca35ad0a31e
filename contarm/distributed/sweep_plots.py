"""The summary figures of a sweep, next to its Parquet file: for each metric variable of the
scene, ``<out stem>_<variable>.png`` with one panel per step metric (overshoot, rise time,
settling time, steady state):

- one varied parameter: the metric against it;
- two parameters on a full grid: a heat map over the grid;
- otherwise: the metric against each parameter (a column of panels per parameter).

Failed runs are left out (their metrics are NaN); a figure says how many.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pyarrow as pa

from ..analysis.plots import plt, save_figure, unit_of
from ..cosim.scene import Scene
from .design import Design

SHOWN = (("overshoot", "overshoot [%]"), ("rise_time", "rise time 10-90 % [s]"),
         ("settling_time", "settling time (2 %) [s]"), ("final", "steady state"))


def _shown(var: str) -> tuple[tuple[str, str], ...]:
    """SHOWN with the steady state's unit, that of the variable ('steady state [m]')."""
    unit = unit_of(var)
    return tuple((m, f"{label} [{unit}]" if m == "final" and unit else label)
                 for m, label in SHOWN)


def _param_label(name: str) -> str:
    """'arm.C_n' -> 'arm.C_n', 'arm.d' -> 'arm.d [N.s/m]': a parameter with its table unit."""
    from ..control.pid import PID_PARAM_ROWS
    from ..model.params import ARM_FMU_SETTING_ROWS, ARM_PARAM_ROWS
    param = name.split(".", 1)[-1].split("[", 1)[0]
    rows = {r.name: r for r in (*ARM_PARAM_ROWS, *ARM_FMU_SETTING_ROWS, *PID_PARAM_ROWS)}
    unit = rows[param].unit if param in rows else ""
    return f"{name} [{unit}]" if unit else f"{name} [1]"


def _slug(var: str) -> str:
    """'arm.l[1]' -> 'l1'."""
    return re.sub(r"[^A-Za-z0-9_]", "", var.split(".", 1)[-1])


def _column(table: pa.Table, name: str) -> np.ndarray:
    return np.asarray(table.column(name).to_numpy(zero_copy_only=False), dtype=float)


def summary_plots(table: pa.Table, design: Design, scene: Scene, out: Path) -> list[Path]:
    """Write the figures; returns their paths (none for a scene without metrics)."""
    if scene.metrics is None:
        return []
    ok = np.array([s == "ok" for s in table.column("status").to_pylist()])
    failed = int((~ok).sum())
    params = {n: _column(table, n) for n in design.names}
    heat = design.kind == "grid" and len(design.names) == 2 and table.num_rows == len(
        design.rows)
    paths = []
    for var in scene.metrics.variables:
        if heat:
            fig = _heat_maps(table, design, var)
        else:
            fig = _against(table, params, ok, var)
        note = f" ({failed} failed runs left out)" if failed else ""
        fig.suptitle(f"{scene.name}: {var} over {design.describe()}{note}", fontsize=9)
        paths.append(save_figure(fig, out.with_name(f"{out.stem}_{_slug(var)}.png")))
    return paths


def _against(table: pa.Table, params: dict[str, np.ndarray], ok: np.ndarray, var: str
             ) -> plt.Figure:
    names = list(params)
    fig, axes = plt.subplots(len(SHOWN), len(names), squeeze=False, sharex="col",
                             figsize=(3.2 * len(names) + 1.0, 2.0 * len(SHOWN) + 0.8))
    shown = _shown(var)
    for i, (metric, label) in enumerate(shown):
        y = _column(table, f"{var}.{metric}")
        for j, name in enumerate(names):
            ax = axes[i, j]
            x = params[name]
            order = np.argsort(x[ok], kind="stable")
            style = "o-" if len(names) == 1 else "o"
            ax.plot(x[ok][order], y[ok][order], style, ms=3, lw=1.0)
            ax.grid(True, alpha=0.3)
            if j == 0:
                ax.set_ylabel(label, fontsize=8)
            if i == len(shown) - 1:
                ax.set_xlabel(_param_label(name))
    return fig


def _heat_maps(table: pa.Table, design: Design, var: str) -> plt.Figure:
    (nx, ny), (ax_x, ax_y) = design.names, design.axes
    runs = table.column("run").to_numpy()
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 7.0), squeeze=False)
    for ax, (metric, label) in zip(axes.ravel(), _shown(var)):
        z = np.full(len(design.rows), np.nan)
        z[runs] = _column(table, f"{var}.{metric}")        # NaN where a run failed
        grid = z.reshape(len(ax_x), len(ax_y))      # the last axis varies fastest
        xs, ys = np.asarray(ax_x, float), np.asarray(ax_y, float)
        mesh = ax.pcolormesh(np.arange(len(ys) + 1), np.arange(len(xs) + 1), grid,
                             shading="flat", cmap="viridis")
        ax.set_xticks(np.arange(len(ys)) + 0.5, [f"{v:g}" for v in ys], fontsize=7)
        ax.set_yticks(np.arange(len(xs)) + 0.5, [f"{v:g}" for v in xs], fontsize=7)
        ax.set_xlabel(_param_label(ny))
        ax.set_ylabel(_param_label(nx))
        ax.set_title(label, fontsize=9)
        fig.colorbar(mesh, ax=ax)
    return fig
