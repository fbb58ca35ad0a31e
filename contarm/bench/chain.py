"""Benchmark of the N-section core: ns per qddot for N = 1..8 sections in water.

    python -m contarm bench chain [--evals N]

Timed inside C (build/bin/arm_core_bench EVALS chain: best of 15 runs over 64 cycling
states, fewer evaluations for the slower configurations): exact kinematics through the
recursive evaluation (the default), msf through the general one (the default in msf), and
exact through the general one for comparison. Writes docs/results/bench_chain.md (the table,
the cost per added section and the growth exponent, the slope of log t over log N for
N = 2..8) and the log-log figure docs/figures/bench_chain.png.
"""
from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np

from .. import paths
from ..analysis.plots import plt, save_figure
from ..analysis.results import command_line, command_parser, write_results

SERIES = {
    "exact": "exact kinematics (recursive evaluation)",
    "msf": "msf kinematics (general evaluation)",
    "exact-general": "exact kinematics through the general evaluation",
}
MAX_SECTIONS = 8


def c_ns_per_eval(evals: int) -> dict[str, list[float]]:
    """{series: [ns for N = 1..8]} from the C benchmark's chain lines."""
    bench = paths.bench_binary("arm_core_bench")
    out = subprocess.run([str(bench), str(evals), "chain"], check=True, capture_output=True,
                         text=True).stdout
    times: dict[str, list[float]] = {name: [0.0] * MAX_SECTIONS for name in SERIES}
    for line in out.splitlines():
        label, ns = line.split()
        series, n = label.removeprefix("chain-").rsplit("-", 1)
        times[series][int(n) - 1] = float(ns)
    return times


def growth_exponent(times: list[float]) -> float:
    """Least-squares slope of log t against log N over N = 2..8."""
    n = np.arange(2, len(times) + 1)
    return float(np.polyfit(np.log(n), np.log(times[1:]), 1)[0])


def table(times: dict[str, list[float]]) -> str:
    head = "| N | " + " | ".join(f"{name} [ns]" for name in SERIES) + " |"
    rows = [head, "|---" * (len(SERIES) + 1) + "|"]
    for n in range(1, MAX_SECTIONS + 1):
        rows.append(f"| {n} | " + " | ".join(f"{times[s][n - 1]:.0f}" for s in SERIES) + " |")
    rows.append("| growth exponent (N = 2..8) | "
                + " | ".join(f"{growth_exponent(times[s]):.2f}" for s in SERIES) + " |")
    per_section = np.diff(times["exact"])
    return ("\n".join(rows) + f"\n\nExact kinematics costs {np.mean(per_section):.0f} ns per "
            f"added section on average (from {per_section.min():.0f} to "
            f"{per_section.max():.0f} ns).")


def figure(times: dict[str, list[float]], path: Path) -> Path:
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    n = np.arange(1, MAX_SECTIONS + 1)
    for (name, label), marker in zip(SERIES.items(), "osd"):
        ax.loglog(n, np.array(times[name]) * 1e-3, marker=marker, label=label)
    ref = times["exact"][1] * 1e-3
    ax.loglog(n[1:], ref * (n[1:] / 2.0), "k:", label="slope 1 (linear in N)")
    ax.loglog(n[1:], ref * (n[1:] / 2.0) ** 2, "k--", label="slope 2 (quadratic in N)")
    ax.set_xlabel("number of sections N")
    ax.set_ylabel("one qddot evaluation [us]")
    ax.set_xticks(n, [str(k) for k in n])
    ax.set_title("N-section arm in water, C core")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return save_figure(fig, path)


def main(argv: list[str] | None = None) -> int:
    parser = command_parser("bench chain", __doc__, measures=True)
    parser.add_argument("--evals", type=int, default=5000,
                        help="C evaluations per repetition for N = 1 (fewer for larger N)")
    parser.add_argument("--figure", default=None,
                        help="the figure's path (default: docs/figures/bench_chain.png)")
    args = parser.parse_args(argv)
    times = c_ns_per_eval(args.evals)
    body = ("One `qddot` evaluation of an arm of N Table I sections in water (n_quad = 12), "
            "timed inside C (build/bin/arm_core_bench, best of 15 runs over 64 cycling "
            f"states, {args.evals} evaluations for N = 1 and fewer for larger N). Figure: "
            "[bench_chain.png](../figures/bench_chain.png).\n\n" + table(times))
    print(body)
    path = write_results("bench_chain", "Speed of the N-section core", body,
                         command_line("bench chain", argv), args.results)
    fig = figure(times, Path(args.figure) if args.figure else
                 paths.figures_dir() / "bench_chain.png")
    print(f"written: {path}, {fig}")
    return 0
