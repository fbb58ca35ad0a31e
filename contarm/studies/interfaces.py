"""Which interface and master for which job (docs/interfaces.md): cost and error of each on the
paper's scenes, measured.

    python -m contarm interfaces [--repeat 3]     -> docs/results/interfaces.md

- Fig. 7, the closed loop, against the continuous-time reference of the report (C core + the
  PID law as one ODE, scipy Radau at rtol 1e-12, contarm.studies.reference.fig7_continuous):
  the monolithic master (both FMUs through model exchange, the continuous PID, one CVODE) at
  three tolerances; the co-simulation master with the sampled PID FMU at three communication
  steps, also against the sampled system at the same step (reference.fig7_sampled: the error
  of the co-simulation itself, when the controller really samples at that rate).
- Fig. 5 water, the open loop: the co-simulation interface at the scene's settings (overstep
  on, the default) and the monolithic master on the arm alone, against the FMU at rtol 1e-12.

Cost: the stepping loop only (Result.wall_time; the monolithic master also reports the
loop's thread CPU time), best of ``--repeat`` runs; x real time = simulated / wall time.
"""
from __future__ import annotations

import dataclasses
import sys
from typing import Any, Sequence

import numpy as np

from .. import paths
from ..analysis.results import command_line, command_parser, write_results
from . import reference as R

MONO_TOLS = (1e-6, 1e-8, 1e-10)
CS_STEPS = (1e-5, 1e-4, 1e-3)


def _best(run: Any, repeat: int) -> tuple[Any, float, float]:
    """(first result, best wall time, best CPU time (nan if not measured)) of repeat runs."""
    results = [run() for _ in range(repeat)]
    cpu = [r.cpu_time for r in results if getattr(r, "cpu_time", 0.0) > 0]
    return results[0], min(r.wall_time for r in results), min(cpu) if cpu else float("nan")


def _err(res: Any, ref: dict[str, Any]) -> tuple[float, float]:
    L = np.column_stack([res.column(f"arm.l[{i}]") for i in (1, 2, 3)])
    return R.errors(np.round(res.time, 12), L, R.phi_of(R.WATER, L), ref)


def fig7_rows(repeat: int, log: Any = print) -> list[str]:
    from ..cosim.master import run_scene
    from ..cosim.scene import load_scene

    ref = R.fig7_continuous()
    rows = []
    mono = load_scene(paths.scene_file("fig7_monolithic"))
    mono = dataclasses.replace(mono, record=("arm.l[1]", "arm.l[2]", "arm.l[3]"))
    for tol in MONO_TOLS:
        sc = dataclasses.replace(mono, rtol=tol, atol=tol)
        res, wall, cpu = _best(lambda: run_scene(sc), repeat)
        el, ep = _err(res, ref)
        rows.append(f"| continuous PID: model exchange, monolithic master | rtol = atol = {tol:g} "
                    f"| {el:.2e} | {ep:.2e} | - | {wall * 1e3:.1f} ({cpu * 1e3:.1f} CPU) | "
                    f"{1.0 / wall:.0f}x ({1.0 / cpu:.0f}x CPU) | {res.steps} solver steps, "
                    f"{res.rhs_evals} RHS, {res.events} events |")
        log(rows[-1])
    for h in CS_STEPS:
        sc = R.fig7_scene(h)
        res, wall, _ = _best(lambda: run_scene(sc), repeat)
        el, ep = _err(res, ref)
        es, _ = _err(res, R.fig7_sampled(h=h))
        rows.append(f"| sampled PID FMU: co-simulation, Gauss-Seidel | step {h:g} s | {el:.2e} | "
                    f"{ep:.2e} | {es:.2e} | {wall * 1e3:.1f} | {1.0 / wall:.1f}x | "
                    f"{res.steps} communication steps |")
        log(rows[-1])
    return rows


def fig5_rows(repeat: int, log: Any = print) -> list[str]:
    from ..cosim.master import run_scene
    from ..cosim.scene import load_scene

    ref = R.fig5_fmu()
    ref = {"t": np.round(ref["t"], 12), "l": ref["l"], "phi": ref["phi"]}
    sc = load_scene(paths.scene_file("fig5_water"))
    sc = dataclasses.replace(sc, record=("arm.l[1]", "arm.l[2]", "arm.l[3]"))
    rows = []
    res, wall, _ = _best(lambda: run_scene(sc), repeat)
    el, ep = _err(res, ref)
    rows.append(f"| open loop: co-simulation (the scene: step 1 ms, rtol 1e-6, overstep on) | "
                f"{el:.2e} | {ep:.2e} | {wall * 1e3:.1f} | {1.0 / wall:.0f}x |")
    log(rows[-1])
    mono = dataclasses.replace(sc, algorithm="monolithic", rtol=1e-6, atol=1e-6)
    res, wall, cpu = _best(lambda: run_scene(mono), repeat)
    el, ep = _err(res, ref)
    rows.append(f"| open loop: model exchange, monolithic master (rtol = atol = 1e-6) | "
                f"{el:.2e} | {ep:.2e} | {wall * 1e3:.1f} ({cpu * 1e3:.1f} CPU) | "
                f"{1.0 / wall:.0f}x |")
    log(rows[-1])
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    ap = command_parser("interfaces", "Cost and error of each interface and master on Fig. 7 "
                        "and Fig. 5 water (docs/results/interfaces.md).", measures=True)
    ap.add_argument("--repeat", type=int, default=3, help="runs per point (best is kept)")
    a = ap.parse_args(argv)

    def log(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    f7 = fig7_rows(a.repeat, log)
    f5 = fig5_rows(a.repeat, log)
    body = "\n".join([
        "## Fig. 7: closed loop, 1 s, against the continuous-time reference", "",
        "Errors: max over the 1 ms grid and the three actuators of |l - l_ref| (and of the "
        "bending angle) against the continuous closed loop (C core + PID law, one ODE, Radau "
        "rtol 1e-12); for the co-simulation also against the sampled system at its step "
        "(the controller really sampling at that rate). Cost: the stepping loop, best of "
        f"{a.repeat} runs.", "",
        "| interface and master | setting | max err l [m] | max err phi [rad] | "
        "err l vs. sampled at its step [m] | loop [ms] | x real time | work |",
        "|---|---|---|---|---|---|---|---|", *f7, "",
        "## Fig. 5 water: open loop, 1 s, against the FMU at rtol 1e-12", "",
        "| interface and master | max err l [m] | max err phi [rad] | loop [ms] | "
        "x real time |", "|---|---|---|---|---|", *f5])
    path = write_results("interfaces", "Interfaces and masters: cost and error", body,
                         command_line("interfaces", argv), a.results)
    print(f"written: {path}", file=sys.stderr)
    return 0
