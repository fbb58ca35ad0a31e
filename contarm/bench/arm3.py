"""Benchmark of the three-section FMU ContinuumArm3 (docs/fmu.md, "Benchmark").

    python -m contarm bench arm3 [--repeat 5] [--no-twin]

Scene: three sections in water, open loop, the S-curve drive of scenarios/arm3_scurve.toml
(every actuator at its 14 N bias from the start, l_start = 0.02 m; at 0.2 s actuator 1 of
sections 1 and 3 up to 18 N, of section 2 down to 6 N), 1 s, communication step 1 ms, rtol
1e-6. Prints, as ``bench fmu`` does for one section,
  (a) the real-time factor timed around the doStep calls by the C host of bench fmu
      (clock_gettime), with overstep off and on; CVODE's steps, right-hand sides (those of the
      difference-quotient Jacobian among them) and Jacobians;
  (c) the numpy twin (contarm/model/chain_twin.py) with scipy's Radau at matched accuracy: the
      largest rtol whose max error in l is no worse than the FMU's, both against the FMU at
      rtol 1e-12;
  (d) heap bytes per instance and allocations inside doStep.
The target for the three-section FMU is 300 times real time (50 times the 6-8x of the T-RO
2019 model).
"""
from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from .. import paths
from ..analysis.results import command_line, command_parser, write_results
from ..analysis import sections as scene_a
from .fmu import H, T_END, T_STEP, _started, c_host, memory_table

RTOL = 1e-6
NQ = scene_a.NQ


def scene_inputs() -> tuple[dict[str, tuple[float, float]], dict[str, float]]:
    """The drive of scene (a) as (input: (before, after) the step at T_STEP), and the start
    values; T_STEP of bench fmu is the scene's step time (checked)."""
    sc = scene_a.scene(stop=T_END)
    assert scene_a.breaks(sc) == [T_STEP], scene_a.breaks(sc)
    before, after = scene_a.tau_e(sc, 0.0), scene_a.tau_e(sc, T_STEP)
    inputs = {f"tau_e[{k + 1}]": (float(before[k]), float(after[k])) for k in range(NQ)}
    starts = {f"l_start[{k + 1}]": float(x) for k, x in enumerate(scene_a.start_state(sc)[:NQ])}
    return inputs, starts


def fmu_trajectory(rtol: float, overstep: bool = False) -> tuple[np.ndarray, dict[str, int]]:
    """l on the 1 ms grid and CVODE's statistics at the end."""
    inputs, starts = scene_inputs()
    f = _started(paths.arm3_fmu(), "traj", rtol, {"in_water": True, "overstep": overstep,
                                                   "atol": rtol * 1e-2, **starts})
    try:
        tau_vr = [f.vr[k] for k in inputs]
        l_vr = [f.vr[f"l[{k}]"] for k in range(1, NQ + 1)]
        rows = [f.get_real(l_vr)]
        for k in range(int(round(T_END / H))):
            t = k * H
            f.set_real(tau_vr, [b if t >= T_STEP - 1e-12 else a for a, b in inputs.values()])
            f.slave.doStep(t, H)
            rows.append(f.get_real(l_vr))
        names = ("n_steps", "n_rhs_evals", "n_jac_evals")
        stats = dict(zip(names, f.get_integer([f.vr[n] for n in names])))
    finally:
        f.close()
    return np.array(rows), stats


def twin_matched(target_err: float, ref: np.ndarray, log: Any = print) -> dict[str, float]:
    """The numpy twin with Radau: the largest rtol in 1e-4..1e-9 whose error is <= the FMU's."""
    from ..model import chain_twin
    sc = scene_a.scene(stop=T_END)
    ps, y0 = scene_a.sections(sc), scene_a.start_state(sc)
    tau0, tau1 = scene_a.tau_e(sc, 0.0), scene_a.tau_e(sc, T_STEP)
    t = np.linspace(0.0, T_END, int(round(T_END / H)) + 1)
    err = float("nan")
    for k in range(4, 10):
        rtol = 10.0 ** -k
        t0 = time.perf_counter()
        _, Y, info = chain_twin.simulate(ps, t[t <= T_STEP + 1e-12], y0, lambda _: tau0,
                                         rtol=rtol, atol=rtol * 1e-2)
        _, Y2, info2 = chain_twin.simulate(ps, t[t >= T_STEP - 1e-12], Y[-1], lambda _: tau1,
                                           rtol=rtol, atol=rtol * 1e-2)
        wall = time.perf_counter() - t0
        err = float(np.abs(np.vstack([Y[:-1], Y2])[:, :NQ] - ref).max())
        log(f"    twin Radau rtol {rtol:.0e}: {wall:.1f} s, error {err:.2e} m")
        if err <= target_err:
            return {"rtol": rtol, "wall": wall, "err": err,
                    "nfev": info["nfev"] + info2["nfev"]}
    return {"rtol": float("nan"), "wall": float("nan"), "err": err, "nfev": 0}


def main(argv: list[str] | None = None) -> int:
    ap = command_parser("bench arm3", __doc__.splitlines()[0], measures=True)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--live", type=int, default=100, help="instances for the memory figure")
    ap.add_argument("--no-twin", action="store_true", help="skip the scipy comparison")
    args = ap.parse_args(argv)
    try:
        fmu: Path = paths.arm3_fmu()
    except paths.MissingFileError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    inputs, starts = scene_inputs()
    title = (f"Three sections in water, open loop (S-curve drive of scenarios/arm3_scurve.toml"
             f"): {T_END:g} s, communication step {H * 1e3:g} ms, rtol {RTOL:g}; best of "
             f"{args.repeat}")
    print(title)
    md = [title + ".", "", "| (a) doStep timed in a C host | wall [ms] | real-time factor | "
          "thread CPU [ms] | real-time factor (CPU) | per doStep, CPU [us] | CVODE steps | "
          "RHS evaluations | Jacobians (6N = 18 RHS each) |",
          "|---|---|---|---|---|---|---|---|---|"]
    # the host steps `force` from 0; the list of inputs, set after it, gives its real values
    first = next(iter(inputs))
    host: dict[str, Any] = {}
    md_notes: list[str] = []
    for over in (False, True):
        h = c_host(fmu, args.repeat, args.live if not over else 1, overstep=over,
                   force=(first, inputs[first][1]), inputs=inputs, params=starts, rtol=RTOL)
        host = h if not over else host
        _, stats = fmu_trajectory(RTOL, over)
        sec, cpu = h["doStep_seconds"], h["doStep_cpu_seconds"]
        label = "overstep=1 (interpolate)" if over else "overstep=0 (stop at each point)"
        print(f"{label}: {sec * 1e3:.2f} ms wall, real-time factor {T_END / sec:.0f}x; "
              f"{cpu * 1e3:.2f} ms CPU, {T_END / cpu:.0f}x; {stats}")
        md.append(f"| {label} | {sec * 1e3:.2f} | {T_END / sec:.0f}x | {cpu * 1e3:.2f} | "
                  f"{T_END / cpu:.0f}x | {cpu / h['steps'] * 1e6:.2f} | {stats['n_steps']} | "
                  f"{stats['n_rhs_evals']} | {stats['n_jac_evals']} |")
        jac = 18 * stats["n_jac_evals"] / stats["n_rhs_evals"]
        md_notes.append(f"{label}: the difference-quotient Jacobians take {jac:.0%} of the "
                        "right-hand sides.")
    md += ["", "Wall time: around each doStep; it counts the waits of a shared machine. "
           "Thread CPU time (other runs): of the whole stepping loop, doStep and the host's "
           "few calls that set the inputs; it does not count those waits. "
           + " ".join(md_notes), "", *memory_table(host)]
    print(md[-4], md[-1], sep="\n")
    if not args.no_twin:
        ref, _ = fmu_trajectory(1e-12)
        traj, _ = fmu_trajectory(RTOL)
        err_fmu = float(np.abs(traj - ref).max())
        print(f"(c) FMU error at rtol {RTOL:g}: {err_fmu:.2e} m (against the FMU at 1e-12)")
        r = twin_matched(err_fmu, ref)
        md += ["", f"(c) Accuracy of the FMU at rtol {RTOL:g}: max abs(l - l_ref) = "
               f"{err_fmu:.2e} m (reference: the FMU at rtol 1e-12); the numpy twin at the "
               "largest rtol that is as accurate:", "",
               "| numpy twin, solve_ivp | rtol | wall [s] | real-time factor | error [m] | "
               "RHS evaluations |", "|---|---|---|---|---|---|",
               f"| Radau | {r['rtol']:.0e} | {r['wall']:.1f} | {T_END / r['wall']:.3f}x | "
               f"{r['err']:.2e} | {r['nfev']} |"]
        print(md[-1])
    path = write_results("bench_arm3", "Speed and memory of the ContinuumArm3 FMU",
                         "\n".join(md), command_line("bench arm3", argv), args.results)
    print(f"written: {path}")
    return 0
