"""The three-section scenes as model-level problems (docs/model.md section 10): the sections,
start state, input and its steps read from a scene file of ContinuumArm3
(scenarios/arm3_scurve.toml), a Radau reference of it with the numpy twin's or the C core's
right-hand side, and the scene through the master with the arm's parameters changed. Used by
``python -m contarm arm3`` (contarm/studies/arm3.py), ``bench arm3`` and the tests.
"""
from __future__ import annotations

import dataclasses
import time
from typing import Any, Callable, Sequence

import numpy as np
from scipy.integrate import solve_ivp

from .. import paths
from ..cosim import signals as sig
from ..cosim.scene import Scene, load_scene, with_parameters
from ..model.params import ArmParams

SCURVE, CLOSED = "arm3_scurve", "arm3_closed_loop"
N_SEC = 3
NQ = 3 * N_SEC
L = tuple(f"arm.l[{k}]" for k in range(1, NQ + 1))
LDOT = tuple(f"arm.ldot[{k}]" for k in range(1, NQ + 1))
SHAPE = tuple(f"arm.{v}[{j}]" for v in ("phi", "s") for j in range(1, N_SEC + 1))
TIP = ("arm.p_tip[1]", "arm.p_tip[2]", "arm.p_tip[3]")
GRID = 1e-3          # [s] comparison grid: the scene's communication step


# ------------------------------------------------------------------------- scene (a)

def scene(name: str = SCURVE, stop: float | None = None) -> Scene:
    sc = load_scene(paths.scene_file(name))
    return sc if stop is None else dataclasses.replace(sc, stop_time=stop)


def sections(sc: Scene) -> list[ArmParams]:
    """The arm's per-section parameters from the unit's FMU parameters ('k1[2]' is section
    2's, 'in_water' every section's; start values and solver settings are not the model's)."""
    fields = {f.name for f in dataclasses.fields(ArmParams)}
    per: list[dict[str, Any]] = [{} for _ in range(N_SEC)]
    for key, value in sc.unit("arm").parameters.items():
        base, _, idx = key.partition("[")
        if base not in fields:
            continue
        if base == "g_vec":         # one vector for the arm: element idx of every section's
            k = int(idx[:-1]) - 1 if idx else None
            for d in per:
                g = list(d.get("g_vec", ArmParams().g_vec))
                if k is None:
                    g = [float(x) for x in value]  # type: ignore[union-attr]
                else:
                    g[k] = float(value)
                d["g_vec"] = tuple(g)
        elif idx:
            per[int(idx[:-1]) - 1][base] = value
        else:
            for d in per:
                d[base] = value
    return [ArmParams(**d) for d in per]


def start_state(sc: Scene) -> np.ndarray:
    p = sc.unit("arm").parameters
    return np.array([float(p.get(f"l_start[{k}]", 0.0)) for k in range(1, NQ + 1)] +
                    [float(p.get(f"ldot_start[{k}]", 0.0)) for k in range(1, NQ + 1)])


def tau_e(sc: Scene, t: float) -> np.ndarray:
    return np.array([sc.inputs[f"arm.tau_e[{k}]"].value(t) for k in range(1, NQ + 1)])


def breaks(sc: Scene) -> list[float]:
    """The instants where an input steps (the reference is integrated piece by piece)."""
    ts = {s.t0 for s in sc.inputs.values() if isinstance(s, sig.Step)}
    return sorted(t for t in ts if 0.0 < t < sc.stop_time)


def rhs_of(ps: list[ArmParams], which: str) -> Callable[[np.ndarray, np.ndarray, np.ndarray],
                                                         np.ndarray]:
    """qddot(q, qdot, tau): the numpy twin's or the C core's (ctypes)."""
    if which == "twin":
        from ..model import chain_twin
        return lambda q, qd, tau: chain_twin.qddot(ps, q, qd, tau)
    from ..model.core import Chain
    chain = Chain(ps)
    return lambda q, qd, tau: chain.qddot(q, qd, tau)


def reference(sc: Scene, which: str = "core", rtol: float = 1e-12, atol: float = 1e-14
              ) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    """Radau on the scene's grid up to its stop time, piecewise between input steps:
    (t, Y with columns l[1..NQ], ldot[1..NQ], info)."""
    qddot = rhs_of(sections(sc), which)
    t = np.round(np.arange(0.0, sc.stop_time + GRID / 2, GRID), 12)
    edges = [0.0, *breaks(sc), sc.stop_time]
    y = start_state(sc)
    rows, nfev, start = [y], 0, time.perf_counter()
    for a, b in zip(edges, edges[1:]):
        tau = tau_e(sc, a)
        pts = t[(t > a + 1e-12) & (t <= b + 1e-12)]
        res = solve_ivp(lambda _, z: np.concatenate([z[NQ:], qddot(z[:NQ], z[NQ:], tau)]),
                        (a, b), y, method="Radau", t_eval=pts, rtol=rtol, atol=atol)
        if res.status != 0:
            raise RuntimeError(f"Radau failed on [{a}, {b}]: {res.message}")
        rows += list(res.y.T)
        y, nfev = res.y[:, -1], nfev + int(res.nfev)
    return t, np.array(rows), {"nfev": nfev, "wall": time.perf_counter() - start}


def fmu_run(sc: Scene, record: Sequence[str] = L + LDOT, **params: Any
            ) -> tuple[np.ndarray, np.ndarray, float]:
    """The scene through the master with arm parameters changed: (t, values, wall)."""
    from ..cosim.master import run_scene
    run = with_parameters(sc, {f"arm.{k}": v for k, v in params.items()})
    run = dataclasses.replace(run, record=tuple(record), plots=(), metrics=None)
    res = run_scene(run)
    return res.time, res.values, res.wall_time
