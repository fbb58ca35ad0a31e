"""The ContinuumArm FMU alone on a grid, for the accuracy and stability reports.

The scene master (``contarm.cosim.master``) is the general tool; this driver exists so that
the reports can (a) time only the doStep loop, (b) see the raw fmi2Status of every call
without an exception in the way, (c) read the FMU's log messages, with the least Python
overhead per step.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from .fmu import FMU, Status

OUT_NAMES = ["l[1]", "l[2]", "l[3]", "ldot[1]", "ldot[2]", "ldot[3]", "phi", "E_kin", "E_pot"]
STAT_NAMES = ["n_steps", "n_rhs_evals", "n_jac_evals", "n_err_test_fails", "n_restarts",
              "n_limit_events"]
TIMEOUT = -1          # Run.status of a run cut by its wall-time limit (not an fmi2Status)


@dataclass
class Run:
    """An open-loop FMU run on a grid: Y columns are OUT_NAMES."""

    t: np.ndarray
    Y: np.ndarray
    status: int = Status.OK               # worst fmi2Status seen, or TIMEOUT
    t_end: float = 0.0                    # time reached
    wall: float = 0.0                     # [s] inside the doStep loop (incl. getReal on grid)
    stats: dict[str, float] = field(default_factory=dict)
    log: list[str] = field(default_factory=list)
    message: str = ""

    @property
    def failed(self) -> bool:
        """Stopped early: fmi2Discard or worse, or the timeout."""
        return self.status >= Status.DISCARD or self.status == TIMEOUT

    @property
    def l(self) -> np.ndarray:
        return self.Y[:, 0:3]

    @property
    def phi(self) -> np.ndarray:
        return self.Y[:, 6]


def run_open_loop(params: dict[str, float | int | bool], switch_times: Sequence[float],
                  taus: Sequence[Sequence[float]], stop: float, step: float,
                  out_every: int = 1, path: Path | None = None, logging: bool = False,
                  timeout: float | None = None) -> Run:
    """The arm FMU alone with a piecewise-constant input (taus[0] before switch_times[0], ...,
    right-continuous), fixed communication step ``step``, outputs every ``out_every`` steps.

    Stops at the first status >= fmi2Discard (recorded in ``status``/``message``).
    ``timeout`` [s of wall time] stops the run as a failure (status TIMEOUT).
    """
    fmu = FMU(path, logging=logging)
    try:
        st = fmu.setup(params, 0.0, stop)
        n = int(round(stop / step))
        vin = fmu.vrs(["tau_e[1]", "tau_e[2]", "tau_e[3]"])
        vout = fmu.vrs(OUT_NAMES)
        vstat = fmu.vrs(STAT_NAMES)
        sw = list(switch_times)
        ts: list[float] = []
        ys: list[list[float]] = []
        if st.failed:
            return Run(np.zeros(0), np.zeros((0, len(OUT_NAMES))), st, 0.0, 0.0, {}, fmu.log,
                       "initialisation failed")
        worst: int = st
        cur: list[float] | None = None
        msg = ""
        t0 = time.perf_counter()
        k = 0
        for k in range(n + 1):
            t = k * step
            j = sum(1 for s in sw if s <= t + 1e-12 * max(1.0, t))
            tau = [float(x) for x in taus[j]]
            if tau != cur:
                worst = max(worst, fmu.set_real(vin, tau))
                cur = tau
            if k % out_every == 0 or k == n:
                ts.append(t)
                ys.append(fmu.get_real(vout))
            if k == n:
                break
            s = fmu.do_step(step)
            worst = max(worst, s)
            if s.failed:
                msg = f"{s.fmi_name} at t = {t:.9g}"
                break
            if timeout is not None and time.perf_counter() - t0 > timeout:
                worst = TIMEOUT
                msg = f"timeout after {timeout} s at t = {t:.9g}"
                break
        wall = time.perf_counter() - t0
        stats: dict[str, float] = {}
        try:
            stats = dict(zip(STAT_NAMES, (float(x) for x in fmu.get_integer(vstat))))
        except Exception:
            pass
        return Run(np.array(ts), np.array(ys, dtype=float).reshape(-1, len(OUT_NAMES)), worst,
                   fmu.t, wall, stats, list(fmu.log), msg)
    finally:
        fmu.close()
