"""Shape snapshots: the arm at several instants (evenly spaced along its motion), fading from
early (light) to late (dark), equal axis scales; in its bending plane when the motion stays in
one vertical plane, else in 3D. ``draw_snapshots`` draws into an axes; ``add_shape_panel`` adds such a panel beside the
time series of a scene figure (the one hook in contarm/analysis/plots.py).
"""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from numpy.typing import NDArray

from ..model.params import ArmParams
from .shape import ArmShape, arm_shape, bending_plane

FloatArray = NDArray[np.float64]
N_SNAPSHOTS = 6
CMAP = "viridis"


def snapshot_indices(time: FloatArray, l: FloatArray, n: int = N_SNAPSHOTS) -> NDArray[np.intp]:
    """``n`` recorded samples from the first to the last, evenly spaced along the motion (the
    path length of ``l`` in joint space), so that a fast step shows its transient; evenly
    spaced in time where the arm does not move."""
    travel = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(l, axis=0), axis=1))])
    axis = time if travel[-1] <= 1e-12 else travel
    targets = np.linspace(float(axis[0]), float(axis[-1]), n)
    idx = np.abs(axis[None, :] - targets[:, None]).argmin(axis=1)
    idx[0], idx[-1] = 0, len(time) - 1
    return idx


def colors(n: int) -> list[Any]:
    import matplotlib

    cmap = matplotlib.colormaps[CMAP]
    return [cmap(0.85 - 0.85 * k / max(n - 1, 1)) for k in range(n)]


def alphas(n: int) -> list[float]:
    return [0.35 + 0.65 * k / max(n - 1, 1) for k in range(n)]


def project(points: FloatArray, u: FloatArray | None) -> FloatArray:
    """(..., 3) -> (..., 2): (distance along u, z) in the bending plane (u None: unchanged)."""
    if u is None:
        return points
    return np.stack([points[..., :3] @ u, points[..., 2]], axis=-1)


def plane_of(shape: ArmShape) -> FloatArray | None:
    return bending_plane(shape.backbone)


def _equal_3d(ax: Any, lo: FloatArray, hi: FloatArray) -> None:
    c, h = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-3) * 1.05
    ax.set_xlim(c[0] - h, c[0] + h)
    ax.set_ylim(c[1] - h, c[1] + h)
    ax.set_zlim(c[2] - h, c[2] + h)
    ax.set_box_aspect((1, 1, 1))


def draw_shape(ax: Any, shape: ArmShape, k: int, u: FloatArray | None, color: Any,
               alpha: float, label: str | None = None, lw: float = 2.2,
               ls: str = "-") -> list[Any]:
    """Sample k of ``shape``: backbone (thick), actuators (thin), plates; returns the
    artists."""
    out = []
    n = shape.n_sections
    for j in range(n):
        bb = project(shape.backbone[k, j], u)
        out += ax.plot(*bb.T, color=color, alpha=alpha, lw=lw, ls=ls,
                       label=label if j == 0 else None)
        for i in range(3):
            a = project(shape.actuators[k, j, i], u)
            out += ax.plot(*a.T, color=color, alpha=alpha * 0.6, lw=0.7, ls=ls)
    for m in range(n + 1):
        rim = project(shape.plate_rims[k, m], u)
        out += ax.plot(*rim.T, color=color, alpha=alpha, lw=1.2, ls=ls)
    return out


def draw_snapshots(ax: Any, sections: Sequence[ArmParams], times: FloatArray,
                   l: FloatArray, tip_path: FloatArray | None = None,
                   u: FloatArray | None | str = "auto", n_points: int = 21) -> FloatArray | None:
    """The arm at each row of ``l`` (one per instant of ``times``), fading early to late, the
    tip's path over the whole run (``tip_path``, (T, 3)) thin and grey. ``u`` the bending
    plane ("auto": found from the shapes; None: 3D, ``ax`` must be a 3D axes). Returns u."""
    shape = arm_shape(sections, l, n_points)
    if isinstance(u, str):
        u = plane_of(shape)
    cs, al = colors(len(times)), alphas(len(times))
    for k, t in enumerate(times):
        draw_shape(ax, shape, k, u, cs[k], al[k], label=f"t = {t:.3g} s")
    if tip_path is not None:
        ax.plot(*project(np.asarray(tip_path), u).T, color="0.4", lw=0.8, ls=":",
                label="tip path")
    lo, hi = shape.bounds()
    if tip_path is not None:
        lo, hi = np.minimum(lo, tip_path.min(axis=0)), np.maximum(hi, tip_path.max(axis=0))
    if u is None:
        _equal_3d(ax, lo, hi)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
    else:
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(_axis_name(u) + " [m]")
        ax.set_ylabel("z [m]")
        ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    return u


def _axis_name(u: FloatArray) -> str:
    if abs(u[0]) > 1 - 1e-9:
        return "x"
    if abs(u[1]) > 1 - 1e-9:
        return "y"
    return f"along ({u[0]:.2f}, {u[1]:.2f}, 0)"


def add_shape_panel(fig: Any, scene: Any, result: Any, n: int = N_SNAPSHOTS) -> Any | None:
    """A column of shape snapshots to the right of ``fig``'s panels (they move to the left
    column); nothing when the scene has no arm or the run lacks some l. Returns the axes."""
    from .record import arm_unit, length_columns, sections

    found = arm_unit(scene)
    if found is None:
        return None
    unit, n_sec = found
    names = length_columns(unit.name, n_sec)
    if any(c not in result.names for c in names):
        return None
    ps = sections(unit, n_sec)
    time = np.asarray(result.time)
    l_all = np.column_stack([result.column(c) for c in names])
    idx = snapshot_indices(time, l_all, n)
    tip_names = [f"{unit.name}.p_tip[{k}]" for k in (1, 2, 3)]
    tip = (np.column_stack([result.column(c) for c in tip_names])
           if all(c in result.names for c in tip_names) else None)
    shape = arm_shape(ps, l_all[::max(1, len(time) // 400)], 5)
    u = plane_of(shape) if tip is None or bending_plane(tip) is not None else None
    axes = [a for a in fig.axes]
    rows = len(axes)
    w, h = fig.get_size_inches()
    fig.set_size_inches(w + 4.8, max(h, 4.6))
    gs = fig.add_gridspec(rows, 2, width_ratios=[w, 4.8])
    for k, a in enumerate(axes):
        a.set_subplotspec(gs[k, 0])
    ax = fig.add_subplot(gs[:, 1], **({} if u is not None else {"projection": "3d"}))
    draw_snapshots(ax, ps, time[idx], l_all[idx], tip, u)
    ax.set_title("shape (C core kinematics of the recorded l)", fontsize=10)
    return ax
