"""Benchmark of the dynamics core: ns per qddot evaluation, C against the numpy twin.

    python -m contarm bench core [--evals N]

The C side is timed inside C (build/bin/arm_core_bench, best of 25 runs over
64 cycling states) so that no ctypes overhead is counted; the twin is timed
in the same run, on the same configurations, with time.perf_counter, best of 7
runs. Best-of is the estimator that other jobs on a shared machine disturb
least, and both sides use it.
"""
from __future__ import annotations

import subprocess
import time

import numpy as np

from ..analysis.results import command_line, command_parser, write_results
from .. import paths
from ..model import twin
from ..model.params import KINEMATICS_EXACT, KINEMATICS_MSF, ArmParams

CONFIGS = {
    "exact-air": ArmParams(kinematics=KINEMATICS_EXACT),
    "exact-water": ArmParams(kinematics=KINEMATICS_EXACT, in_water=True),
    "msf-air": ArmParams(kinematics=KINEMATICS_MSF),
    "msf-water": ArmParams(kinematics=KINEMATICS_MSF, in_water=True),
}


def c_ns_per_eval(evals: int) -> dict[str, float]:
    bench = paths.bench_binary("arm_core_bench")
    out = subprocess.run([str(bench), str(evals)], check=True, capture_output=True, text=True).stdout
    return {name: float(ns) for name, ns in (line.split() for line in out.splitlines())}


def twin_ns_per_eval(p: ArmParams, evals: int) -> float:
    rng = np.random.default_rng(12345)
    states = [(rng.uniform(0, 0.044, 3), rng.uniform(-0.5, 0.5, 3)) for _ in range(16)]
    tau = np.array([25.0, 0.0, 0.0])
    twin.qddot(p, *states[0], tau)  # warm caches (quadrature, msf coefficients)
    times = []
    for _ in range(7):
        t0 = time.perf_counter()
        for k in range(evals):
            q, qdot = states[k % len(states)]
            twin.qddot(p, q, qdot, tau)
        times.append((time.perf_counter() - t0) / evals * 1e9)
    return float(min(times))


def main(argv: list[str] | None = None) -> int:
    parser = command_parser("bench core", __doc__, measures=True)
    parser.add_argument("--evals", type=int, default=5000, help="C evaluations per repetition")
    parser.add_argument("--twin-evals", type=int, default=200,
                        help="twin evaluations per repetition")
    args = parser.parse_args(argv)
    c = c_ns_per_eval(args.evals)
    print(f"qddot evaluation, n_quad = {ArmParams().n_quad} (best of repetitions)")
    print(f"{'configuration':<14} {'C [ns]':>10} {'numpy twin [ns]':>16} {'twin / C':>9}")
    rows = ["| configuration | C [ns] | numpy twin [ns] | twin / C |", "|---|---|---|---|"]
    for name, p in CONFIGS.items():
        t = twin_ns_per_eval(p, args.twin_evals)
        print(f"{name:<14} {c[name]:>10.0f} {t:>16.0f} {t / c[name]:>8.0f}x", flush=True)
        rows.append(f"| {name} | {c[name]:.0f} | {t:.0f} | {t / c[name]:.0f}x |")
    body = (f"One `qddot` evaluation (n_quad = {ArmParams().n_quad}): the C core timed inside C "
            f"(build/bin/arm_core_bench, best of 25 runs of {args.evals} evaluations over 64 "
            f"cycling states), the numpy twin with time.perf_counter (best of 7 runs of "
            f"{args.twin_evals}).\n\n" + "\n".join(rows))
    path = write_results("bench_core", "Speed of the dynamics core", body,
                         command_line("bench core", argv), args.results)
    print(f"written: {path}")
    return 0
