"""Stability of the coupled Fig. 7 loop (docs/report.md, "Stability").

1. Largest stable communication step per master variant, by bisection on h (h = 1/N s, N
   whole, so that 1 s is a whole number of steps) with a divergence criterion on the nonlinear
   co-simulation: the loop *diverged* when the controller output u1 still swings by more than
   ``SWING`` = 5 N over t in [0.7, 1] s (the settled loop swings by about 0.1 N; a sampled PID
   that has lost stability ends in a saturated 0 <-> 50 N limit cycle, since u is clipped), or
   when l1 is still more than ``OFF`` = 2 mm away from r1 there (the loop can also stick in
   saturation). The search first scans 13 steps from 3e-5 to 1e-2 s (log-spaced), then
   bisects between the largest stable step below the first diverged one and that one, so a
   non-monotonic stability region is not jumped over.
2. The linearised explanation: the spectral radius of the macro-step map z_{k+1} = Phi(h) z_k
   at the loop's final equilibrium. The arm's part comes from the ContinuumArm FMU itself, by
   central finite differences of its doStep map: columns for the state from instances started
   at perturbed l_start / ldot_start, columns for the input tau_e and for its derivative (the
   extrapolation) from one instance at the equilibrium, with fmi2GetFMUstate/SetFMUstate
   around each perturbed step. The controller part is the exact linear form of the sampled
   law (fmu_src/pid/pid_law.c) in the order the master calls it; a channel that is saturated
   at the equilibrium (u2 = u3 = 0 in Fig. 7: r2 = r3 = 0 but l2, l3 > 0) has zero gain.
3. A documented way to run the loop accurately at practical steps: the PID FMU's derivative
   filter ``T_f``; its cost in accuracy is measured against the continuous-time loop of the
   paper's (unfiltered) law and against the continuous loop with the same filter.

``python -m contarm stability`` writes out/report/stability.md, stability.json and
stability.png.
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

from . import reference as R
from ..analysis.results import command_parser
from ..control.pid import PIDParams
from ..cosim.fmu import FMU, Status

OUT = R.OUT
SWING = 5.0          # [N]
OFF = 2e-3           # [m]
SCAN = [float(x) for x in np.geomspace(3e-5, 1e-2, 13)]

VARIANTS: dict[str, dict[str, Any]] = {
    "GS, PID FMU": {},
    "GS, PID FMU, extrap.": {"extrapolate": True},
    "GS, Python PID": {"python_pid": True},
    "Jacobi, PID FMU": {"algorithm": "jacobi"},
    "Jacobi, PID FMU, extrap.": {"algorithm": "jacobi", "extrapolate": True},
    "GS arm first, PID FMU": {"arm_first": True},
    "GS arm first, PID FMU, extrap.": {"arm_first": True, "extrapolate": True},
}


# ------------------------------------------------------------------------- nonlinear probe

def probe(h: float, variant: dict[str, Any], pid: dict[str, Any] | None = None,
          arm_rtol: float = 1e-8) -> dict[str, Any]:
    """One Fig. 7 co-simulation at step h; 'diverged' by the swing criterion."""
    from ..cosim.master import MasterError, run_scene

    kw = dict(variant)
    arm_first = kw.pop("arm_first", False)
    sc = R.fig7_scene(h, {"rtol": arm_rtol, "atol": 1e-3 * arm_rtol}, pid, **kw)
    sc = dataclasses.replace(sc, record=("arm.l[1]", "arm.l[2]", "arm.l[3]", "pid.u[1]"))
    if arm_first:
        sc = dataclasses.replace(sc, units=tuple(reversed(sc.units)))
    try:
        res = run_scene(sc)
    except MasterError as exc:
        return {"h": h, "diverged": True, "swing": math.inf, "note": str(exc)[:160],
                "wall": math.nan}
    t, u1 = res.time, res.column("pid.u[1]")
    late = t >= 0.7 - 1e-12
    swing = float(u1[late].max() - u1[late].min())
    off = float(np.max(np.abs(res.column("arm.l[1]")[late] - R.R_STEP[0])))
    diverged = swing > SWING or off > OFF or not np.all(np.isfinite(res.values))
    return {"h": h, "diverged": bool(diverged), "swing": swing, "off": off,
            "wall": res.wall_time, "t": t, "l": res.values[:, :3]}


def _h_of(n: int) -> float:
    return 1.0 / n


def largest_stable_step(variant: dict[str, Any], pid: dict[str, Any] | None = None,
                        iters: int = 7, log: Any = None,
                        probe_fn: Callable[..., dict[str, Any]] | None = None
                        ) -> dict[str, Any]:
    """Scan SCAN, then bisection on log h (h = 1/N) around the first diverged step.
    ``probe_fn(h, variant, pid)`` runs one probe (default: probe, the Fig. 7 loop)."""
    probes = []
    probe_fn = probe_fn or probe

    def run(n: int) -> bool:
        p = probe_fn(_h_of(n), variant, pid)
        probes.append({k: p.get(k, math.nan) for k in ("h", "diverged", "swing", "off", "wall")})
        if log:
            log(f"    h = {_h_of(n):.4g} s: {'diverged' if p['diverged'] else 'stable'} "
                f"(swing {p['swing']:.3g} N, |l - r| up to {p.get('off', math.nan):.2g} m)")
        return p["diverged"]

    first_bad = None
    last_good = None
    for h in SCAN:
        n = int(round(1 / h))
        if run(n):
            first_bad = n
            break
        last_good = n
    if first_bad is None:
        return {"h_stable": SCAN[-1], "h_unstable": math.nan, "probes": probes,
                "note": f"stable at every step scanned up to {SCAN[-1]:g} s"}
    if last_good is None:
        return {"h_stable": math.nan, "h_unstable": _h_of(first_bad), "probes": probes,
                "note": f"unstable already at {SCAN[0]:g} s"}
    n_lo, n_hi = first_bad, last_good
    # invariant: n_lo diverges (large h), n_hi is stable (small h)
    for _ in range(iters):
        if n_hi - n_lo <= 1:
            break
        n_mid = int(round(math.sqrt(n_lo * n_hi)))
        n_mid = min(max(n_mid, n_lo + 1), n_hi - 1)
        if run(n_mid):
            n_lo = n_mid
        else:
            n_hi = n_mid
    return {"h_stable": _h_of(n_hi), "h_unstable": _h_of(n_lo), "probes": probes, "note": ""}


# ------------------------------------------------------------------------- linearisation

def equilibrium(l1: float = R.R_STEP[0], p: Any = R.WATER) -> tuple[np.ndarray, np.ndarray]:
    """(q_eq, u_eq) of Fig. 7's final state: l1 = r1, u2 = u3 = 0, G(q) = u."""
    from scipy.optimize import fsolve

    from ..model import core

    arm = core.Arm(p)

    def res(z: np.ndarray) -> np.ndarray:
        q = np.array([l1, z[1], z[2]])
        return arm.qddot(q, np.zeros(3), np.array([z[0], 0.0, 0.0]))

    z = fsolve(res, np.array([25.0, 0.009, 0.009]), xtol=1e-14)
    return np.array([l1, z[1], z[2]]), np.array([z[0], 0.0, 0.0])


def equilibrium_elongation(l: float = 0.022, p: Any = R.WATER) -> tuple[np.ndarray, np.ndarray]:
    """A pure-elongation equilibrium (all three at l, Fig. 8-like): u = G(q)."""
    from ..model import core

    arm = core.Arm(p)
    q = np.full(3, l)
    return q, np.array(arm.terms(q, np.zeros(3))["G"])


def _fmu_params(q: np.ndarray, qd: np.ndarray, rtol: float) -> dict[str, Any]:
    d = {**R.FMU_WATER, "rtol": rtol, "atol": 1e-16}
    for i in range(3):
        d[f"l_start[{i + 1}]"] = float(q[i])
        d[f"ldot_start[{i + 1}]"] = float(qd[i])
    return d


_OUTS = ["l[1]", "l[2]", "l[3]", "ldot[1]", "ldot[2]", "ldot[3]"]


def _ok(status: Status, f: FMU) -> None:
    """A failing FMU call in the linearisation stops it (its result would be garbage)."""
    if status.failed:
        raise RuntimeError(f"{status.fmi_name} in the linearisation: {f.log[-1:]}")


def _step_from(q: np.ndarray, qd: np.ndarray, u: np.ndarray, h: float, rtol: float
               ) -> np.ndarray:
    f = FMU()
    try:
        _ok(f.setup(_fmu_params(q, qd, rtol), 0.0, None), f)
        _ok(f.set_real(f.vrs(["tau_e[1]", "tau_e[2]", "tau_e[3]"]), u), f)
        _ok(f.do_step(h), f)
        return np.array(f.get_real(f.vrs(_OUTS)))
    finally:
        f.close()


def arm_linearisation(q: np.ndarray, u: np.ndarray, h: float, rtol: float = 1e-12,
                      dq: float = 1e-7, dv: float = 1e-5, du: float = 1e-3
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, B2) of x_{k+1} = A x_k + B u_k + B2 udot_k around (q, 0, u), from the FMU.

    A: central differences over fresh instances started at perturbed l_start/ldot_start.
    B, B2: one instance at the equilibrium; fmi2GetFMUstate before, fmi2SetFMUstate after each
    perturbed doStep (tau_e, and its derivative through fmi2SetRealInputDerivatives)."""
    A = np.zeros((6, 6))
    qd0 = np.zeros(3)
    for j in range(6):
        e = np.zeros(6)
        e[j] = dq if j < 3 else dv
        xp = _step_from(q + e[:3], qd0 + e[3:], u, h, rtol)
        xm = _step_from(q - e[:3], qd0 - e[3:], u, h, rtol)
        A[:, j] = (xp - xm) / (2 * e[j])
    B = np.zeros((6, 3))
    B2 = np.zeros((6, 3))
    f = FMU()
    try:
        _ok(f.setup(_fmu_params(q, qd0, rtol), 0.0, None), f)
        vin = f.vrs(["tau_e[1]", "tau_e[2]", "tau_e[3]"])
        vout = f.vrs(_OUTS)
        _ok(f.set_real(vin, u), f)
        _ok(f.save(), f)
        for j in range(3):
            cols = []
            for sgn in (1, -1):
                uu = u.copy()
                uu[j] += sgn * du
                _ok(f.restore(), f)
                _ok(f.set_real(vin, uu), f)
                _ok(f.do_step(h), f)
                cols.append(np.array(f.get_real(vout)))
            B[:, j] = (cols[0] - cols[1]) / (2 * du)
            cols = []
            for sgn in (1, -1):
                _ok(f.restore(), f)
                _ok(f.set_real(vin, u), f)
                dd = np.zeros(3)
                dd[j] = sgn * du / h
                _ok(f.set_input_derivatives(vin, dd), f)
                _ok(f.do_step(h), f)
                cols.append(np.array(f.get_real(vout)))
            B2[:, j] = (cols[0] - cols[1]) / (2 * du / h)
        _ok(f.restore(), f)
    finally:
        f.close()
    return A, B, B2


def macro_step_map(A: np.ndarray, B: np.ndarray, B2: np.ndarray, h: float,
                   active: Sequence[int], pid: dict[str, Any], arm_first: bool = False,
                   extrapolate: bool = False) -> np.ndarray:
    """Phi of z = (x(6), I(3), w(3), xf(3), u_prev(3)) for the master's calling order.

    w is the PID's stored derivative signal v_{k-1}, xf its filter state (T_f > 0),
    u_prev the previous output (for extrapolation). Deviations from the equilibrium; r fixed.
    """
    Kp, Ki, Kd, T_f = pid["Kp"], pid["Ki"], pid["Kd"], pid["T_f"]
    P = np.diag([1.0 if i in active else 0.0 for i in range(3)])
    n = 18
    C = np.hstack([np.eye(3), np.zeros((3, 3))])          # l = C x
    Ix, II, Iw, If, Iu = slice(0, 6), slice(6, 9), slice(9, 12), slice(12, 15), slice(15, 18)
    Z = np.eye(n)

    def rows(sl: slice) -> np.ndarray:
        return Z[sl]

    # e_k = -C x_k as a row block acting on z
    E = -C @ rows(Ix)
    if T_f > 0:
        D = Kd / T_f * (E - rows(If))
    else:
        D = Kd / h * (E - rows(Iw))
    if arm_first:
        # after the first step w_k == e_k (the PID stored v at y(t_k)): no derivative term
        D = (Kd / T_f * (E - rows(If))) if T_f > 0 else np.zeros((3, n))
    U = P @ (Kp * E + Ki * rows(II) + D)                    # u_k = U z_k
    Xn = A @ rows(Ix) + B @ U                                 # x_{k+1}
    if extrapolate:
        Xn = Xn + B2 @ (U - rows(Iu)) / h
    Phi = np.zeros((n, n))
    Phi[Ix] = Xn
    if arm_first:
        En = -C @ Xn                                          # the PID steps with y(t_{k+1})
        Phi[II] = rows(II) + h * P @ En
        Phi[Iw] = En
        decay = math.exp(-h / T_f) if T_f > 0 else 0.0
        Phi[If] = En + (rows(If) - En) * decay if T_f > 0 else rows(If)
    else:
        Phi[II] = rows(II) + h * P @ E
        Phi[Iw] = E
        if T_f > 0:
            decay = math.exp(-h / T_f)
            Phi[If] = E + (rows(If) - E) * decay
        else:
            Phi[If] = rows(If)
    Phi[Iu] = U
    # remove the states that do not exist in this variant (they would add eigenvalues 1 or 0)
    keep = list(range(6)) + [6 + i for i in active] + [9 + i for i in active]
    if T_f > 0:
        keep += [12 + i for i in active]
    if extrapolate:
        keep += [15 + i for i in active]
    return Phi[np.ix_(keep, keep)]


LIN_VARIANTS = {
    "GS (controller first) = Jacobi": {"arm_first": False, "extrapolate": False},
    "GS = Jacobi, extrap.": {"arm_first": False, "extrapolate": True},
    "GS arm first": {"arm_first": True, "extrapolate": False},
    "GS arm first, extrap.": {"arm_first": True, "extrapolate": True},
}


def spectral_radius_curve(hs: Sequence[float], q: np.ndarray, u: np.ndarray,
                          active: Sequence[int], pid: dict[str, Any] | None = None,
                          log: Any = None) -> dict[str, list[float]]:
    pid = PIDParams(**(pid or {})).as_dict()
    out: dict[str, list[float]] = {k: [] for k in LIN_VARIANTS}
    for h in hs:
        A, B, B2 = arm_linearisation(q, u, h)
        for k, v in LIN_VARIANTS.items():
            Phi = macro_step_map(A, B, B2, h, active, pid, **v)
            out[k].append(float(np.max(np.abs(np.linalg.eigvals(Phi)))))
        if log:
            log(f"    h = {h:.3g} s: " + ", ".join(f"{k}: {v[-1]:.4f}" for k, v in out.items()))
    return out


def linear_boundary(q: np.ndarray, u: np.ndarray, active: Sequence[int], variant: dict[str, Any],
                    pid: dict[str, Any] | None = None, lo: float = 1e-6, hi: float = 1e-1,
                    iters: int = 30) -> float:
    """The smallest h at which the spectral radius reaches 1, by bisection on log h
    (assumes rho < 1 at ``lo``; nan when rho < 1 also at ``hi``)."""
    pid = PIDParams(**(pid or {})).as_dict()

    def rho(h: float) -> float:
        A, B, B2 = arm_linearisation(q, u, h)
        return float(np.max(np.abs(np.linalg.eigvals(
            macro_step_map(A, B, B2, h, active, pid, **variant)))))

    if rho(hi) < 1.0:
        return math.nan
    for _ in range(iters):
        mid = math.sqrt(lo * hi)
        if rho(mid) >= 1.0:
            hi = mid
        else:
            lo = mid
        if hi / lo < 1.002:
            break
    return hi


def crossing(hs: Sequence[float], rho: Sequence[float]) -> float:
    """The smallest h where rho crosses 1 (log-linear interpolation), nan if none."""
    for i in range(1, len(hs)):
        if rho[i - 1] < 1.0 <= rho[i]:
            a, b = math.log(hs[i - 1]), math.log(hs[i])
            fa, fb = math.log(rho[i - 1]), math.log(rho[i])
            return math.exp(a + (0 - fa) * (b - a) / (fb - fa))
    return math.nan


# ------------------------------------------------------------------------- practical steps

def filter_study(steps: Sequence[float] = (1e-4, 5e-4, 1e-3, 2e-3),
                 factors: Sequence[float] = (1.0, 2.0, 5.0), log: Any = None
                 ) -> list[dict[str, Any]]:
    """Fig. 7 at practical steps with the PID FMU's derivative filter T_f = factor * h:
    error against the paper's continuous loop (no filter) and against the continuous loop
    with the same filter (the coupling error alone)."""
    ref0 = R.load("fig7_continuous")
    rows = []
    for h in steps:
        for fac in (0.0, *factors):
            T_f = fac * h
            pid = {"T_f": T_f}
            p = probe(h, {}, pid)
            if T_f > 0:
                refF = R.fig7_continuous(pid=pid)
            else:
                refF = ref0
            if p.get("l") is not None and len(p.get("t", [])):
                L = p["l"]
                phi = R.phi_of(R.WATER, L)
                sub0 = _sub(ref0, p["t"])
                subF = _sub(refF, p["t"])
                e0 = R.errors(p["t"], L, phi, sub0)
                eF = R.errors(p["t"], L, phi, subF)
            else:
                e0 = eF = (math.inf, math.inf)
            rows.append({"h": h, "T_f": T_f, "diverged": p["diverged"], "swing": p["swing"],
                         "err_l_vs_paper": e0[0], "err_phi_vs_paper": e0[1],
                         "err_l_vs_filtered": eF[0], "wall": p["wall"]})
            if log:
                log(f"    h = {h:g}, T_f = {T_f:g}: {'diverged' if p['diverged'] else 'stable'}"
                    f", err l vs paper law {e0[0]:.3e} m, vs filtered law {eF[0]:.3e} m")
    return rows


def _sub(ref: dict[str, Any], t: np.ndarray) -> dict[str, Any]:
    sel = np.isin(np.round(ref["t"], 9), np.round(t, 9))
    return {"t": ref["t"][sel], "l": ref["l"][sel], "phi": ref["phi"][sel]}


# ------------------------------------------------------------------------- report

def plot(lin: dict[str, Any], bis: dict[str, Any], path: Path) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..analysis.plots import save_figure

    fig, ax = plt.subplots(figsize=(8.5, 5))
    hs = lin["hs"]
    for k, rho in lin["fig7"].items():
        ax.loglog(hs, rho, marker="o", ms=3, label=f"Fig. 7 (channel 1 active): {k}")
    for k, rho in lin["elong"].items():
        if "extrap" in k:
            continue
        ax.loglog(hs, rho, ls="--", marker="s", ms=3,
                  label=f"pure elongation (3 channels active): {k}")
    ax.axhline(1.0, color="k", lw=1)
    ymin, ymax = ax.get_ylim()
    seen: dict[float, list[str]] = {}
    for k, b in bis.items():
        hsb = b.get("h_stable")
        if hsb and math.isfinite(hsb):
            seen.setdefault(round(hsb, 7), []).append(k)
    for i, (hsb, names) in enumerate(sorted(seen.items())):
        k = names[0]
        col = ("C3" if "extrap" in k else "C2") if "arm first" in k else \
            ("C1" if "extrap" in k else "C0")
        ax.axvline(hsb, color=col, ls=":", lw=1.2)
        ax.text(hsb, ymax * 0.75 ** (i + 1), " bisection: " + " = ".join(names), fontsize=6,
                color=col)
    ax.set_xlabel("communication step h [s]")
    ax.set_ylabel("spectral radius of the macro-step map [-]")
    ax.set_title("Linearised coupled loop; dotted: largest stable step by bisection "
                 "(nonlinear)", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6)
    return save_figure(fig, path, dpi=110)


def run_all(log: Any = print, fast: bool = False) -> dict[str, Any]:
    OUT.mkdir(parents=True, exist_ok=True)
    res: dict[str, Any] = {}
    log("bisection of the largest stable step:")
    bis = {}
    for k, v in VARIANTS.items():
        if fast and k != "GS, PID FMU":
            continue
        log(f"  {k}")
        bis[k] = largest_stable_step(v, log=log)
    res["bisection"] = bis
    log("linearisation (FMU finite differences) and spectral radius:")
    hs = list(np.geomspace(1e-5, 1e-2, 7 if fast else 19))
    q, u = equilibrium()
    qe, ue = equilibrium_elongation()
    res["equilibrium_fig7"] = {"q": q.tolist(), "u": u.tolist()}
    res["equilibrium_elongation"] = {"q": qe.tolist(), "u": ue.tolist()}
    lin = {"hs": hs, "fig7": spectral_radius_curve(hs, q, u, [0], log=log),
           "elong": spectral_radius_curve(hs, qe, ue, [0, 1, 2], log=log)}
    log("  boundaries rho = 1 by bisection:")
    lin["crossing_fig7"] = {k: linear_boundary(q, u, [0], v) for k, v in LIN_VARIANTS.items()}
    lin["crossing_elong"] = {k: linear_boundary(qe, ue, [0, 1, 2], v)
                             for k, v in LIN_VARIANTS.items()}
    if not fast:
        lin["crossing_fig7_filter"] = {
            f"T_f {T_f:g}, {k}": linear_boundary(q, u, [0], v, {"T_f": T_f})
            for T_f in (5e-4, 1e-3, 2e-3) for k, v in LIN_VARIANTS.items() if "extrap" not in k}
    log(f"    {lin['crossing_fig7']}\n    {lin['crossing_elong']}")
    res["linear"] = lin
    if not fast:
        log("derivative filter at practical steps:")
        res["filter"] = filter_study(log=log)
        res["filter_bisection"] = {}
        for T_f in (5e-4, 1e-3, 2e-3):
            log(f"  largest stable step with T_f = {T_f:g} s")
            res["filter_bisection"][f"T_f {T_f:g}"] = largest_stable_step({}, {"T_f": T_f},
                                                                         log=log)
    (OUT / "stability.json").write_text(json.dumps(res, indent=1, default=float))
    plot(lin, bis, OUT / "stability.png")
    (OUT / "stability.md").write_text(markdown(res))
    return res


def markdown(res: dict[str, Any]) -> str:
    L = ["# Stability of the coupled Fig. 7 loop", "",
         f"Divergence criterion: over t in [0.7, 1] s, u1 swings by more than {SWING:g} N or "
         f"|l1 - r1| exceeds {OFF:g} m. Scan of 13 steps 3e-5 ... 1e-2 s, then bisection; "
         "h = 1/N s.", "", "![spectral radius](stability.png)", "",
         "| master variant | largest stable h [s] | smallest unstable h [s] | probes | note |",
         "|---|---|---|---|---|"]
    for k, b in res["bisection"].items():
        L.append(f"| {k} | {b['h_stable']:.4g} | {b['h_unstable']:.4g} | {len(b['probes'])} "
                 f"| {b['note']} |")
    lin = res["linear"]
    L += ["", "Linearised macro-step map (arm part from FMU finite differences): the step "
          "where the spectral radius crosses 1.", "",
          "| linearised variant | Fig. 7 equilibrium (channel 1 active) [s] | pure elongation "
          "(3 channels) [s] |", "|---|---|---|"]
    for k in lin["crossing_fig7"]:
        L.append(f"| {k} | {lin['crossing_fig7'][k]:.4g} | {lin['crossing_elong'][k]:.4g} |")
    for k, v in lin.get("crossing_fig7_filter", {}).items():
        L.append(f"| {k} | {v:.4g} | |")
    L += ["", f"Fig. 7 equilibrium: q = {np.round(res['equilibrium_fig7']['q'], 6).tolist()} m, "
          f"u = {np.round(res['equilibrium_fig7']['u'], 4).tolist()} N.", ""]
    if "filter" in res:
        L += ["## Derivative filter at practical steps", "",
              "| h [s] | T_f [s] | stable | max err l vs paper law [m] | max err phi vs paper "
              "law [rad] | max err l vs filtered continuous law [m] | wall [s] |",
              "|---|---|---|---|---|---|---|"]
        for r in res["filter"]:
            L.append(f"| {r['h']:g} | {r['T_f']:g} | {'no' if r['diverged'] else 'yes'} | "
                     f"{r['err_l_vs_paper']:.3e} | {r['err_phi_vs_paper']:.3e} | "
                     f"{r['err_l_vs_filtered']:.3e} | {r['wall']:.3g} |")
        L += ["", "| filter | largest stable h [s] | smallest unstable h [s] |", "|---|---|---|"]
        for k, b in res["filter_bisection"].items():
            L.append(f"| {k} | {b['h_stable']:.4g} | {b['h_unstable']:.4g} |")
    return "\n".join(L) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    ap = command_parser("stability", "Stability study of the coupled loop; writes "
                        "out/report/stability.{md,json,png}.")
    ap.add_argument("--fast", action="store_true", help="one variant, coarse h grid")
    ap.add_argument("--replot", action="store_true", help="only redraw from stability.json")
    a = ap.parse_args(argv)
    if a.replot:
        res = json.loads((OUT / "stability.json").read_text())
        plot(res["linear"], res["bisection"], OUT / "stability.png")
        (OUT / "stability.md").write_text(markdown(res))
        return 0
    t0 = time.perf_counter()
    run_all(lambda s: print(s, file=sys.stderr, flush=True), fast=a.fast)
    print((OUT / "stability.md").read_text())
    print(f"stability study in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return 0

