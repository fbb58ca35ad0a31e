"""Accuracy and stability of the three-section arm (docs/results/arm3_accuracy.md).

    python -m contarm arm3 [--twin-stop 0.5] [--fast]

1. The ContinuumArm3 FMU (CVODE BDF at rtol 1e-12, and at the default 1e-6) against reference
   solutions of the open-loop S-curve scene (scenarios/arm3_scurve.toml, scene (a)): the numpy
   twin (contarm/model/chain_twin.py, an independent implementation of docs/model.md section
   10) integrated by scipy's Radau at rtol 1e-12 over the first ``--twin-stop`` seconds (it
   costs ~15 ms per right-hand side), and the C core's right-hand side under the same Radau
   over the whole scene. The reference is integrated piecewise between the input steps.
2. msf kinematics (order 8) against the exact kinematics on the same scene: the model error
   per section (bending angle, length of the neutral axis, actuator lengths) and at the tip.
3. The largest stable communication step of the closed-loop scene (b)
   (scenarios/arm3_closed_loop.toml), as contarm/studies/stability.py measures it for one
   section: scan and bisection on h = 1/N with a divergence criterion (any controller output
   swinging by more than SWING, or any actuator more than OFF from its reference, over the
   last 0.5 s of the S-curve), with and without the derivative filter.

Writes docs/results/arm3_accuracy.md.
"""
from __future__ import annotations

import dataclasses
import math
import sys
from typing import Any, Sequence

import numpy as np

from .. import paths
from ..analysis.results import command_line, command_parser, write_results
from ..analysis.sections import (CLOSED, L, N_SEC, NQ, SHAPE, TIP, fmu_run, reference,
                                 scene)
from ..cosim.scene import with_parameters
from . import stability

HOLD = (1.5, 2.0)    # [s] the window of the stability criterion in scene (b): S-curve held
SWING = 20.0         # [N] a controller output swinging by more has lost stability (between
#                      its bounds 0 and 50 N); the stable loop still settles by a few N there


def agreement(twin_stop: float, log: Any = print) -> dict[str, Any]:
    """Item 1: the FMU against the twin's and the core's Radau references."""
    out: dict[str, Any] = {"rows": []}
    full = scene()
    refs = {}
    for which, sc in (("twin", scene(stop=twin_stop)), ("core", full)):
        log(f"  reference: {which} right-hand side, Radau rtol 1e-12, 0..{sc.stop_time:g} s")
        t, Y, info = reference(sc, which)
        refs[which] = (sc, t, Y, info)
        log(f"    {info['nfev']} right-hand sides, {info['wall']:.1f} s")
    for rtol in (1e-12, 1e-6):
        for which, (sc, t, Y, info) in refs.items():
            tf, Yf, wall = fmu_run(sc, rtol=rtol, atol=rtol * 1e-2)
            assert np.allclose(tf, t, atol=1e-12)
            err_l = float(np.abs(Yf[:, :NQ] - Y[:, :NQ]).max())
            err_v = float(np.abs(Yf[:, NQ:] - Y[:, NQ:]).max())
            out["rows"].append({"rtol": rtol, "reference": which, "stop": sc.stop_time,
                                "err_l": err_l, "err_ldot": err_v, "nfev": info["nfev"],
                                "ref_wall": info["wall"], "fmu_wall": wall})
            log(f"  FMU rtol {rtol:g} vs {which} (0..{sc.stop_time:g} s): max |l - l_ref| = "
                f"{err_l:.2e} m, max |ldot - ldot_ref| = {err_v:.2e} m/s")
    tw, cr = refs["twin"], refs["core"]
    n = len(tw[1])
    out["twin_vs_core"] = float(np.abs(tw[2][:, :NQ] - cr[2][:n, :NQ]).max())
    return out


def msf_error(log: Any = print) -> dict[str, Any]:
    """Item 2: msf order 8 against exact kinematics, per section, on scene (a)."""
    sc = scene()
    record = L + SHAPE + TIP
    runs = {}
    for name, params in (("exact", {}), ("msf", {"kinematics": 1, "msf_order": 8})):
        t, V, _ = fmu_run(sc, record, rtol=1e-10, atol=1e-12, **params)
        runs[name] = V
    d = np.abs(runs["msf"] - runs["exact"])
    col = {n: i for i, n in enumerate(record)}
    per = []
    for j in range(1, N_SEC + 1):
        dl = d[:, [col[f"arm.l[{3 * (j - 1) + i}]"] for i in (1, 2, 3)]].max()
        per.append({"section": j, "phi": float(d[:, col[f"arm.phi[{j}]"]].max()),
                    "s": float(d[:, col[f"arm.s[{j}]"]].max()), "l": float(dl),
                    "phi_max": float(runs["exact"][:, col[f"arm.phi[{j}]"]].max())})
    tip = float(np.linalg.norm(runs["msf"][:, [col[n] for n in TIP]] -
                               runs["exact"][:, [col[n] for n in TIP]], axis=1).max())
    log(f"  msf 8 vs exact: tip {tip:.2e} m; " +
        "; ".join(f"section {r['section']}: phi {r['phi']:.2e} rad" for r in per))
    return {"sections": per, "tip": tip}


# ------------------------------------------------------------------------- scene (b)

def probe_closed_loop(h: float, pid: dict[str, Any] | None = None,
                      arm_rtol: float = 1e-8) -> dict[str, Any]:
    """Scene (b) at step h up to the end of HOLD (the S-curve's last instant: the references
    step back there, so that sample is left out); diverged when over HOLD a controller
    output swings by more than SWING or an actuator is more than stability.OFF from its
    reference, for any channel."""
    from ..cosim.master import MasterError, run_scene
    sc = scene(CLOSED, stop=HOLD[1])
    changes: dict[str, Any] = {"arm.rtol": arm_rtol, "arm.atol": 1e-3 * arm_rtol}
    for j in (1, 2, 3):
        changes.update({f"pid{j}.{k}": v for k, v in (pid or {}).items()})
    sc = with_parameters(sc, changes)
    us = tuple(f"pid{j}.u[{i}]" for j in (1, 2, 3) for i in (1, 2, 3))
    rs = tuple(f"pid{j}.r[{i}]" for j in (1, 2, 3) for i in (1, 2, 3))
    sc = dataclasses.replace(sc, step=h, record_every=1, record=L + us + rs, plots=(),
                             metrics=None)
    try:
        res = run_scene(sc)
    except MasterError as exc:
        return {"h": h, "diverged": True, "swing": math.inf, "off": math.inf,
                "note": str(exc)[:160], "wall": math.nan}
    late = (res.time >= HOLD[0] - 1e-12) & (res.time < HOLD[1] - h / 2)
    V = res.values[late]
    swing = float((V[:, NQ:2 * NQ].max(axis=0) - V[:, NQ:2 * NQ].min(axis=0)).max())
    off = float(np.abs(V[:, :NQ] - V[:, 2 * NQ:]).max())
    diverged = swing > SWING or off > stability.OFF or \
        not np.all(np.isfinite(res.values))
    return {"h": h, "diverged": bool(diverged), "swing": swing, "off": off,
            "wall": res.wall_time}


VARIANTS = {"scene (b): T_f = 0.5 ms": {}, "no derivative filter (T_f = 0)": {"T_f": 0.0}}


def stable_steps(fast: bool, log: Any = print) -> dict[str, Any]:
    out = {}
    for name, pid in VARIANTS.items():
        log(f"  {name}")
        out[name] = stability.largest_stable_step(
            {}, pid, iters=3 if fast else 7, log=log,
            probe_fn=lambda h, _v, p: probe_closed_loop(h, p))
    return out


# ------------------------------------------------------------------------- the table

def markdown(acc: dict[str, Any], msf: dict[str, Any], stab: dict[str, Any]) -> str:
    lines = ["Scene (a): scenarios/arm3_scurve.toml (open loop, in water, 1 ms grid); the "
             "reference integrations are scipy Radau at rtol 1e-12, atol 1e-14, piecewise "
             "between the input steps.", "",
             "## 1. ContinuumArm3 against the references", "",
             "| FMU rtol | reference | horizon [s] | max abs(l - l_ref) [m] | "
             "max abs(ldot - ldot_ref) [m/s] | reference RHS evaluations | reference wall [s] |",
             "|---|---|---|---|---|---|---|"]
    names = {"twin": "numpy twin (chain_twin.py)", "core": "C core's right-hand side"}
    for r in acc["rows"]:
        lines.append(f"| {r['rtol']:g} | {names[r['reference']]} | {r['stop']:g} | "
                     f"{r['err_l']:.2e} | {r['err_ldot']:.2e} | {r['nfev']} | "
                     f"{r['ref_wall']:.1f} |")
    lines += ["", f"The two references agree to {acc['twin_vs_core']:.2e} m in l over the "
              "twin's horizon (the twin costs ~15 ms per right-hand side: the whole scene "
              "by it would take hours).", "",
              "## 2. msf (order 8) against exact kinematics", "",
              "Both through the FMU at rtol 1e-10 over the whole scene; the largest "
              "difference over time.", "",
              "| section | max bending angle (exact) [rad] | phi [rad] | s [m] | "
              "actuator lengths [m] |", "|---|---|---|---|---|"]
    for r in msf["sections"]:
        lines.append(f"| {r['section']} | {r['phi_max']:.3f} | {r['phi']:.2e} | "
                     f"{r['s']:.2e} | {r['l']:.2e} |")
    lines += ["", f"Tip position: max distance {msf['tip']:.2e} m.", "",
              "## 3. Stable communication step of scene (b)", "",
              f"scenarios/arm3_closed_loop.toml up to {HOLD[1]:g} s (Gauss-Seidel, "
              "controllers first): diverged when over "
              f"[{HOLD[0]:g}, {HOLD[1]:g}) s a controller output swings by more than "
              f"{SWING:g} N (a lost loop swings between the bounds 0 and 50 N; the stable one "
              f"still settles by a few N) or an actuator is more than {stability.OFF:g} m from "
              "its reference. Scan, then bisection on h = 1/N.", "",
              "| variant | largest stable h [s] | smallest unstable h [s] | probes | note |",
              "|---|---|---|---|---|"]
    for name, r in stab.items():
        lines.append(f"| {name} | {r['h_stable']:.4g} | {r['h_unstable']:.4g} | "
                     f"{len(r['probes'])} | {r['note']} |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    ap = command_parser("arm3", __doc__.splitlines()[0], measures=True)
    ap.add_argument("--twin-stop", type=float, default=0.5,
                    help="horizon of the numpy-twin reference [s] (0.5)")
    ap.add_argument("--fast", action="store_true", help="fewer bisection steps")
    args = ap.parse_args(argv)
    try:
        paths.arm3_fmu()
    except paths.MissingFileError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print("1. FMU against the references")
    acc = agreement(args.twin_stop)
    print("2. msf against exact kinematics")
    msf = msf_error()
    print("3. stable communication step of scene (b)")
    stab = stable_steps(args.fast)
    path = write_results("arm3_accuracy", "Accuracy and stability of the three-section arm",
                         markdown(acc, msf, stab), command_line("arm3", argv), args.results)
    print(f"written: {path}")
    return 0
