"""Stability and accuracy against the communication step: one scene at several steps.

``python -m contarm steps SCENE --steps ...`` runs the scene at each step (the smallest is
the reference) and writes the table to out/<scene>/steps.md.
"""
from __future__ import annotations

import dataclasses
import sys
from typing import Any

import numpy as np

from ..cosim.master import MasterError, run_scene
from ..cosim.scene import Scene, with_step


def step_sweep(scene: Scene, steps: list[float], stop: float | None = None,
               record_step: float = 1e-3, quiet: bool = False) -> str:
    """Runs a scene at each communication step (the smallest is the reference) and returns a
    Markdown table: wall time, bounded, the total variation of the first recorded force over
    the last 70 % of the run against the reference's (a limit cycle against the clamp shows as
    a large ratio), and the largest differences of l[1..3] and phi from the reference on the
    common record grid."""
    steps = sorted(steps)
    stop = stop if stop is not None else scene.stop_time
    grid = max(record_step, max(steps))
    for h in steps:
        if abs(grid / h - round(grid / h)) > 1e-6:
            raise MasterError(f"step {h:g} does not divide the record grid {grid:g}")
    runs: dict[float, Any] = {}
    for h in steps:
        n = int(round(stop / grid))
        sc = dataclasses.replace(with_step(scene, h, grid), stop_time=n * grid)
        if not quiet:
            print(f"  step {h:g} s ...", file=sys.stderr, flush=True)
        try:
            runs[h] = run_scene(sc)
        except MasterError as exc:
            runs[h] = exc
    ref = runs[steps[0]]
    if isinstance(ref, Exception):
        raise MasterError(f"the reference step {steps[0]} failed: {ref}")
    lcols = [n for n in ref.names if n.startswith("arm.l[")]
    ucol = next((n for n in ref.names if n.startswith("pid.u[") or n.startswith("arm.tau_e[")),
                None)
    late = ref.time > 0.3 * ref.time[-1]

    def tv(res: Any) -> float:
        if ucol is None:
            return float("nan")
        return float(np.abs(np.diff(res.column(ucol)[late])).sum())

    tv_ref = tv(ref)
    lines = [f"Scene `{scene.name}`, {ref.time[-1]:g} s, reference step {steps[0]:g} s, "
             f"compared on a {grid:g} s grid.", "",
             f"| step [s] | wall [s] | max abs l [m] | TV of `{ucol}` late / reference | "
             "max diff l [m] | max diff phi [rad] |", "|---|---|---|---|---|---|"]
    for h in steps:
        res = runs[h]
        if isinstance(res, Exception):
            lines.append(f"| {h:g} | | failed: {str(res)[:80]} | | | |")
            continue
        lmax = float(np.abs(np.column_stack([res.column(c) for c in lcols])).max())
        dl = max(float(np.abs(res.column(c) - ref.column(c)).max()) for c in lcols)
        dphi = float(np.abs(res.column("arm.phi") - ref.column("arm.phi")).max())
        ratio = tv(res) / tv_ref if tv_ref > 0 else float("nan")
        lines.append(f"| {h:g} | {res.wall_time:.1f} | {lmax:.4g} | {ratio:.3g} | {dl:.2e} | "
                     f"{dphi:.2e} |")
    return "\n".join(lines) + "\n"
