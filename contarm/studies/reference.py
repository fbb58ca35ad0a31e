"""Reference solutions of the Fig. 5 water scene and the Fig. 7 closed loop
(docs/report.md, "Reference solutions").

Each reference is computed two independent ways and the two are compared on the 1 ms grid.

Fig. 5 water (open loop, in water, d = 15 N s/m, tau_e = (25, 0, 0) N from t = 0.2 s, 1 s):

- ``fmu``: the ContinuumArm FMU (CVODE BDF inside) at rtol 1e-12, atol 1e-14, communication
  step 1e-4 s;
- ``twin``: the numpy twin (contarm/model/twin.py, an independent implementation of docs/model.md) with
  scipy's Radau at rtol 1e-12, atol 1e-14, restarted at the input jump (simulate_piecewise).

Fig. 7 closed loop (PID Kp 2e4, Ki 4e4, Kd 1e2, u in [0, 50] N, r1 steps to 0.031 m at 0.2 s):

- ``cosim``: arm FMU at rtol 1e-12 + JointPID FMU, coupled by contarm.cosim.master
  (Gauss-Seidel, controller first, as scenarios/fig7.toml), communication step h = 1e-5 s;
- ``sampled``: one program, no FMI: the C core's right-hand side (contarm.model.core)
  integrated by scipy DOP853 (rtol 1e-12) over each sampling interval, with the sampled PID
  law of fmu_src/pid/pid_law.c (its Python form, contarm.control.pid.JointPID) applied at
  every sample t_k = k h: u_k from r(t_k), l(t_k), held over [t_k, t_k + h). This is the
  *same discrete system* as the co-simulation, so the two must agree to round-off times the
  integrators' tolerance; it is the reference for the co-simulation's own integration error.
- ``continuous``: the continuous-time limit h -> 0 of that sampled law, integrated in one ODE
  with the arm (state q, qdot, integral I [, filter state x]) by scipy Radau at rtol 1e-12 with
  the C core's right-hand side:
  ``u = clip(Kp e + Ki I + Kd de/dt, u_min, u_max)``, ``e = r - l``, ``de/dt = -ldot``
  (r is piecewise constant; the impulse of the step's derivative acts, in the sampled law,
  during one sample only and is clipped at u_max, so it vanishes in the limit),
  ``dI/dt = e`` except while saturated outward (u_raw > u_max and Ki e > 0, or u_raw < u_min
  and Ki e < 0); with a filter T_f > 0: ``D = Kd/T_f (v - x)``, ``dx/dt = (v - x)/T_f``.
  This is the reference against which the co-simulation's *coupling* error is measured; the
  distance sampled(h) - continuous is that error at h, of first order in h.
  A second, independent way for it: the same ODE with the numpy twin's right-hand side
  (``continuous_twin``, slow: minutes).

``python -m contarm reference`` computes all of them into out/report/ref/ and prints the
agreement table (also written to out/report/ref/agreement.json).
"""
from __future__ import annotations

import dataclasses
import json
import math
import sys
import time
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
from scipy.integrate import DOP853, solve_ivp

from .. import paths
from ..analysis.results import command_parser
from ..control.pid import JointPID, PIDParams
from ..model.params import ArmParams

OUT = paths.report_dir()
REF_DIR = OUT / "ref"

T_STEP = 0.2            # [s] input / reference step time
STOP = 1.0              # [s]
GRID = np.round(np.linspace(0.0, STOP, 1001), 12)   # the 1 ms grid of the error measures
TAU_STEP = (25.0, 0.0, 0.0)    # [N] Fig. 5
R_STEP = (0.031, 0.0, 0.0)     # [m] Fig. 7 reference after the step
WATER = ArmParams(in_water=True, d=15.0)
FMU_WATER: dict[str, Any] = {"in_water": True, "d": 15.0}


def phi_of(p: ArmParams, L: np.ndarray) -> np.ndarray:
    """Bending angle of docs/model.md section 1 for rows of l (n, 3)."""
    L = np.atleast_2d(L)
    l1, l2, l3 = L[:, 0], L[:, 1], L[:, 2]
    a = (l2 + l3 - 2 * l1) / (3 * p.r)
    b = (l3 - l2) / (math.sqrt(3) * p.r)
    return np.hypot(a, b)


def _save(name: str, t: np.ndarray, L: np.ndarray, phi: np.ndarray, **meta: Any) -> Path:
    REF_DIR.mkdir(parents=True, exist_ok=True)
    path = REF_DIR / f"{name}.npz"
    np.savez(path, t=t, l=L, phi=phi, meta=json.dumps(meta))
    return path


def load(name: str) -> dict[str, Any]:
    """A stored reference: t (1 ms grid), l (n, 3) [m], phi (n,) [rad], meta (dict)."""
    path = REF_DIR / f"{name}.npz"
    if not path.exists():
        raise FileNotFoundError(f"{path} missing: run `python -m contarm reference` first")
    z = np.load(path)
    return {"t": z["t"], "l": z["l"], "phi": z["phi"], "meta": json.loads(str(z["meta"]))}


def errors(t: np.ndarray, L: np.ndarray, phi: np.ndarray, ref: dict[str, Any]
           ) -> tuple[float, float]:
    """(max |l - l_ref| over all actuators [m], max |phi - phi_ref| [rad]) on the 1 ms grid.

    ``t`` must contain the grid points (it may be finer: the grid points are picked)."""
    idx = np.searchsorted(t, ref["t"] - 1e-12)
    if len(t) == 0 or idx.max() >= len(t) or np.abs(t[idx] - ref["t"]).max() > 1e-9:
        return math.inf, math.inf
    dl = np.abs(L[idx] - ref["l"])
    dp = np.abs(phi[idx] - ref["phi"])
    if not (np.all(np.isfinite(dl)) and np.all(np.isfinite(dp))):
        return math.inf, math.inf
    return float(dl.max()), float(dp.max())


# ------------------------------------------------------------------------- Fig. 5 water

def fig5_fmu(rtol: float = 1e-12, atol: float = 1e-14, step: float = 1e-4,
             extra: dict[str, Any] | None = None) -> dict[str, Any]:
    from ..cosim.openloop import run_open_loop

    params = {**FMU_WATER, "rtol": rtol, "atol": atol, **(extra or {})}
    every = int(round(1e-3 / step))
    run = run_open_loop(params, [T_STEP], [[0.0, 0.0, 0.0], list(TAU_STEP)], STOP, step,
                        out_every=every)
    if run.failed:
        raise RuntimeError(f"FMU run failed: {run.message}; {run.log[-3:]}")
    return {"t": run.t, "l": run.l, "phi": run.phi, "wall": run.wall, "stats": run.stats}


def fig5_twin(rtol: float = 1e-12, atol: float = 1e-14) -> dict[str, Any]:
    from ..model import twin

    t, Y, info = twin.simulate_piecewise(WATER, GRID, np.zeros(6), [T_STEP],
                                         [[0.0, 0.0, 0.0], list(TAU_STEP)], method="Radau",
                                         rtol=rtol, atol=atol)
    L = Y[:, :3]
    return {"t": t, "l": L, "phi": phi_of(WATER, L), "wall": info["wall"],
            "stats": {"nfev": info["nfev"]}}


# ------------------------------------------------------------------------- Fig. 7 closed loop

def r_of(t: float) -> np.ndarray:
    """The reference of Fig. 7 (right-continuous step at 0.2 s, as contarm.cosim.signals.Step)."""
    return np.array(R_STEP) if t >= T_STEP else np.zeros(3)


def _core_arm(p: ArmParams) -> Any:
    from ..model import core
    return core.Arm(p)


def fig7_sampled(h: float = 1e-5, rtol: float = 1e-12, atol: float = 1e-15,
                 pid: dict[str, Any] | None = None, p: ArmParams = WATER,
                 stop: float = STOP, progress: bool = False) -> dict[str, Any]:
    """The sampled closed loop as one program (see the module docstring)."""
    arm = _core_arm(p)
    law = JointPID(PIDParams(**(pid or {})))
    n = int(round(stop / h))
    every = max(1, int(round(1e-3 / h)))
    y = np.zeros(6)
    ts, ls = [], []
    nfev = 0
    tau = np.zeros(3)

    def f(t: float, yy: np.ndarray) -> np.ndarray:
        return np.concatenate([yy[3:], arm.qddot(yy[:3], yy[3:], tau)])

    wall0 = time.perf_counter()
    for k in range(n + 1):
        t = 0.0 + k * h
        r = r_of(t)
        if k % every == 0 or k == n:
            ts.append(t)
            ls.append(y[:3].copy())
        if k == n:
            break
        law.set_inputs(r, y[:3])
        tau = np.array(law.outputs())
        law.do_step(h)
        t1 = 0.0 + (k + 1) * h
        sol = DOP853(f, t, y, t1, rtol=rtol, atol=atol, first_step=t1 - t)
        while sol.status == "running":
            sol.step()
        if sol.status != "finished":
            raise RuntimeError(f"DOP853 failed at t = {t}")
        nfev += sol.nfev
        y = sol.y.copy()
        if progress and k % (n // 20) == 0:
            sys.stderr.write(f"\r  sampled: {100 * k / n:5.1f} %")
    if progress:
        sys.stderr.write("\n")
    L = np.array(ls)
    return {"t": np.round(np.array(ts), 12), "l": L, "phi": phi_of(p, L),
            "wall": time.perf_counter() - wall0, "stats": {"nfev": nfev}}


def closed_loop_rhs(qddot: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray],
                    r: np.ndarray, pid: dict[str, Any]) -> Callable[[float, np.ndarray], np.ndarray]:
    """RHS of the continuous-time closed loop; y = (q, qdot, I[, x])."""
    Kp, Ki, Kd = pid["Kp"], pid["Ki"], pid["Kd"]
    u_min, u_max, T_f = pid["u_min"], pid["u_max"], pid["T_f"]
    dom = pid["derivative_on_measurement"]

    def f(t: float, y: np.ndarray) -> np.ndarray:
        q, qd, I = y[:3], y[3:6], y[6:9]
        e = r - q
        if T_f > 0.0:
            v = -q if dom else e
            x = y[9:12]
            D = Kd / T_f * (v - x)
            dx = (v - x) / T_f
        else:
            D = -Kd * qd          # d(r - l)/dt and d(-l)/dt are both -ldot for constant r
            dx = None
        raw = Kp * e + Ki * I + D
        u = np.clip(raw, u_min, u_max)
        windup = ((raw > u_max) & (Ki * e > 0)) | ((raw < u_min) & (Ki * e < 0))
        dI = np.where(windup, 0.0, e)
        parts = [qd, qddot(q, qd, u), dI]
        if dx is not None:
            parts.append(dx)
        return np.concatenate(parts)

    return f


def fig7_continuous(rtol: float = 1e-12, atol: float = 1e-14, pid: dict[str, Any] | None = None,
                    p: ArmParams = WATER, use_twin: bool = False, method: str = "Radau",
                    stop: float = STOP) -> dict[str, Any]:
    """The continuous-time limit of the closed loop, one ODE (see the module docstring)."""
    pid = PIDParams(**(pid or {})).as_dict()
    if use_twin:
        from ..model import twin

        def qddot(q: np.ndarray, qd: np.ndarray, u: np.ndarray) -> np.ndarray:
            return twin.qddot(p, q, qd, u)
    else:
        arm = _core_arm(p)
        qddot = arm.qddot
    nst = 12 if pid["T_f"] > 0 else 9
    y = np.zeros(nst)
    grid = GRID[GRID <= stop + 1e-12]
    ts, ls = [], []
    nfev = 0
    wall0 = time.perf_counter()
    edges = [0.0, T_STEP, stop] if stop > T_STEP else [0.0, stop]
    for i in range(len(edges) - 1):
        a, b = edges[i], edges[i + 1]
        last = i == len(edges) - 2
        pts = grid[(grid >= a - 1e-12) & ((grid < b - 1e-12) | last)]
        r = r_of(a)
        sol = solve_ivp(closed_loop_rhs(qddot, r, pid), (a, b), y, method=method, rtol=rtol,
                        atol=atol, t_eval=np.unique(np.concatenate([[a], pts, [b]])))
        if sol.status != 0:
            raise RuntimeError(sol.message)
        nfev += sol.nfev
        sel = np.isin(np.round(sol.t, 12), np.round(pts, 12))
        ts.append(sol.t[sel])
        ls.append(sol.y[:3, sel].T)
        y = sol.y[:, -1].copy()
    L = np.concatenate(ls)
    return {"t": np.round(np.concatenate(ts), 12), "l": L, "phi": phi_of(p, L),
            "wall": time.perf_counter() - wall0, "stats": {"nfev": nfev}}


def fig7_scene(step: float = 1e-5, arm_params: dict[str, Any] | None = None,
               pid_params: dict[str, Any] | None = None, algorithm: str = "gauss-seidel",
               extrapolate: bool = False, python_pid: bool = False,
               stop: float | None = None) -> Any:
    """scenarios/fig7.toml with changes: step, parameters, master variant."""
    from ..cosim.scene import load_scene, with_python_pid, with_step

    sc = load_scene(paths.scene_file("fig7"))
    units = []
    for u in sc.units:
        extra = arm_params if u.name == "arm" else pid_params
        units.append(dataclasses.replace(u, parameters={**u.parameters, **(extra or {})}))
    sc = dataclasses.replace(sc, units=tuple(units), algorithm=algorithm,
                             extrapolate_inputs=extrapolate,
                             record=("arm.l[1]", "arm.l[2]", "arm.l[3]"))
    if stop is not None:
        sc = dataclasses.replace(sc, stop_time=stop)
    sc = with_step(sc, step, record_step=1e-3 if step <= 1e-3 else step)
    if python_pid:
        sc = with_python_pid(sc)
    return sc


def fig7_cosim(step: float = 1e-5, rtol: float = 1e-12, atol: float = 1e-14,
               **variant: Any) -> dict[str, Any]:
    from ..cosim.master import run_scene

    sc = fig7_scene(step, {"rtol": rtol, "atol": atol, **variant.pop("arm_params", {})},
                    **variant)
    res = run_scene(sc)
    L = res.values[:, :3]
    return {"t": np.round(res.time, 12), "l": L, "phi": phi_of(WATER, L),
            "wall": res.wall_time, "stats": {"steps": res.steps, "halvings": res.halvings}}


# ------------------------------------------------------------------------- all of it

def _cmp(a: dict[str, Any], b: dict[str, Any]) -> dict[str, float]:
    el, ep = errors(a["t"], a["l"], a["phi"], b)
    return {"max_dl_m": el, "max_dphi_rad": ep}


def compute_all(with_twin_continuous: bool = False) -> dict[str, Any]:
    out: dict[str, Any] = {}
    jobs: list[tuple[str, Callable[[], dict[str, Any]], str]] = [
        ("fig5_fmu", fig5_fmu, "ContinuumArm FMU, CVODE BDF rtol 1e-12 atol 1e-14, step 1e-4 s"),
        ("fig5_twin", fig5_twin, "numpy twin, scipy Radau rtol 1e-12 atol 1e-14, piecewise"),
        ("fig7_cosim", fig7_cosim, "arm FMU (rtol 1e-12) + JointPID FMU, Gauss-Seidel, h 1e-5 s"),
        ("fig7_sampled", lambda: fig7_sampled(progress=True),
         "C core + scipy DOP853 rtol 1e-12 per sample, sampled PID law, h 1e-5 s"),
        ("fig7_continuous", fig7_continuous,
         "continuous-time closed loop, C core, scipy Radau rtol 1e-12"),
    ]
    if with_twin_continuous:
        jobs.append(("fig7_continuous_twin", lambda: fig7_continuous(use_twin=True),
                     "continuous-time closed loop, numpy twin, scipy Radau rtol 1e-12"))
    res: dict[str, dict[str, Any]] = {}
    for name, fn, what in jobs:
        print(f"reference {name}: {what} ...", file=sys.stderr, flush=True)
        r = fn()
        _save(name, r["t"], r["l"], r["phi"], what=what, wall=r["wall"], stats=r["stats"])
        res[name] = r
        print(f"  done in {r['wall']:.1f} s", file=sys.stderr, flush=True)
    pairs = [("fig5_fmu", "fig5_twin"), ("fig7_cosim", "fig7_sampled"),
             ("fig7_sampled", "fig7_continuous"), ("fig7_cosim", "fig7_continuous")]
    if with_twin_continuous:
        pairs.append(("fig7_continuous", "fig7_continuous_twin"))
    for a, b in pairs:
        out[f"{a} vs {b}"] = _cmp(res[a], load(b))
    out["wall_s"] = {k: v["wall"] for k, v in res.items()}
    (REF_DIR / "agreement.json").write_text(json.dumps(out, indent=2))
    return out


def main(argv: Sequence[str] | None = None) -> int:
    ap = command_parser("reference", "Compute the reference solutions of Fig. 5 (water) and "
                        "Fig. 7 into out/report/ref/.")
    ap.add_argument("--twin-continuous", action="store_true",
                    help="also the continuous closed loop with the numpy twin (minutes)")
    a = ap.parse_args(argv)
    out = compute_all(a.twin_continuous)
    for k, v in out.items():
        if k != "wall_s":
            print(f"{k:45s} max|dl| = {v['max_dl_m']:.3e} m   max|dphi| = "
                  f"{v['max_dphi_rad']:.3e} rad")
    return 0

