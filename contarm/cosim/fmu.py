"""A small direct fmpy driver of the ContinuumArm FMU, for the accuracy and stability reports.

The scene master (``contarm.cosim.master``) is the general tool; this driver exists so that the
reports can (a) time only the doStep loop, (b) see the raw fmi2Status of every call without an
exception in the way, (c) read the FMU's log messages, and (d) get/set the FMU state for
finite-difference linearisation, with the least Python overhead per step.
"""
from __future__ import annotations

import ctypes
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from .. import paths


STATUS_NAMES = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]

_EXTRACTED: dict[str, tuple[Any, str]] = {}


def _extracted(path: Path) -> tuple[Any, str]:
    """(model description, unzip dir) of an FMU, extracted once per process."""
    from fmpy import extract, read_model_description

    key = str(Path(path).resolve())
    if key not in _EXTRACTED:
        md = read_model_description(key)
        d = extract(key, unzipdir=tempfile.mkdtemp(prefix="contarm_report_"))
        _EXTRACTED[key] = (md, d)
    return _EXTRACTED[key]


def cleanup() -> None:
    """Remove the extracted FMU directories of this process."""
    for _, d in _EXTRACTED.values():
        shutil.rmtree(d, ignore_errors=True)
    _EXTRACTED.clear()


class FMU:
    """One instance of a co-simulation FMU with raw status codes and captured log lines."""

    def __init__(self, path: Path | None = None, name: str = "arm", logging: bool = False
                 ) -> None:
        from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE,
                               fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                               fmi2CallbackLoggerTYPE)
        from fmpy import calloc, free  # type: ignore[attr-defined]

        md, d = _extracted(path or paths.arm_fmu())
        self.md = md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.types = {v.name: v.type for v in md.modelVariables}
        self.log: list[str] = []

        def logger(env: Any, inst: bytes, status: int, cat: bytes, msg: bytes) -> None:
            self.log.append(f"[{STATUS_NAMES[status] if 0 <= status < 6 else status}] "
                            f"{msg.decode('utf-8', 'replace')}")

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        try:
            from fmpy.logging import addLoggerProxy
            addLoggerProxy(ctypes.byref(cb))
        except Exception:  # pragma: no cover - fmpy without the proxy: raw messages
            pass
        self._cb = cb
        self._logger = logger
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=d,
                             modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate(callbacks=cb, loggingOn=logging)
        self.t = 0.0
        self._state: Any = None

    # ------------------------------------------------------------------ raw calls
    def _call(self, fn: Callable[..., Any], *args: Any) -> int:
        from fmpy.fmi1 import FMICallException

        try:
            fn(*args)
            return 0
        except FMICallException as exc:
            return int(exc.status)

    def set(self, values: dict[str, float | int | bool]) -> int:
        worst = 0
        for k, v in values.items():
            ty = self.types[k]
            if ty == "Real":
                st = self._call(self.fmu.setReal, [self.vr[k]], [float(v)])
            elif ty == "Integer":
                st = self._call(self.fmu.setInteger, [self.vr[k]], [int(v)])
            else:
                st = self._call(self.fmu.setBoolean, [self.vr[k]], [bool(v)])
            worst = max(worst, st)
        return worst

    def setup(self, params: dict[str, float | int | bool], start: float = 0.0,
              stop: float | None = None) -> int:
        """setupExperiment, parameters, initialisation; the worst status of those calls."""
        st = self._call(self.fmu.setupExperiment, None, start, stop)
        if st > 1:
            return st
        st = max(st, self.set(params))
        if st > 1:
            return st
        st = max(st, self._call(self.fmu.enterInitializationMode))
        if st > 1:
            return st
        st = max(st, self._call(self.fmu.exitInitializationMode))
        self.t = start
        return st

    def vrs(self, names: Sequence[str]) -> list[int]:
        return [self.vr[n] for n in names]

    def get_real(self, vrs: Sequence[int]) -> list[float]:
        return list(self.fmu.getReal(list(vrs)))

    def set_real(self, vrs: Sequence[int], values: Sequence[float] | np.ndarray) -> int:
        return self._call(self.fmu.setReal, list(vrs), [float(v) for v in values])

    def set_input_derivatives(self, vrs: Sequence[int], values: Sequence[float] | np.ndarray) -> int:
        return self._call(self.fmu.setRealInputDerivatives, list(vrs), [1] * len(vrs),
                          [float(v) for v in values])

    def do_step(self, h: float) -> int:
        st = self._call(self.fmu.doStep, self.t, h)
        if st <= 1:
            self.t += h
        return st

    def last_successful_time(self) -> float:
        from fmpy.fmi2 import fmi2LastSuccessfulTime, fmi2Real

        v = fmi2Real()
        try:
            self.fmu.fmi2GetRealStatus(self.fmu.component, fmi2LastSuccessfulTime,
                                       ctypes.byref(v))
        except Exception:
            return float("nan")
        return float(v.value)

    # ------------------------------------------------------------------ state
    def save(self) -> None:
        from fmpy.fmi2 import fmi2FMUstate

        if self._state is None:
            self._state = fmi2FMUstate()
        self.fmu.fmi2GetFMUstate(self.fmu.component, ctypes.byref(self._state))
        self._saved_t = self.t

    def restore(self) -> None:
        self.fmu.setFMUstate(self._state)
        self.t = self._saved_t

    def close(self) -> None:
        try:
            if self._state is not None:
                self.fmu.freeFMUstate(self._state)
                self._state = None
            self._call(self.fmu.terminate)
        finally:
            self.fmu.freeInstance()
            self.fmu.freeLibrary()


# ---------------------------------------------------------------------- open-loop runs

OUT_NAMES = ["l[1]", "l[2]", "l[3]", "ldot[1]", "ldot[2]", "ldot[3]", "phi", "E_kin", "E_pot"]
STAT_NAMES = ["n_steps", "n_rhs_evals", "n_jac_evals", "n_err_test_fails", "n_restarts",
              "n_limit_events"]


@dataclass
class Run:
    """An open-loop FMU run on a grid: Y columns are OUT_NAMES."""

    t: np.ndarray
    Y: np.ndarray
    status: int = 0                       # worst fmi2Status seen
    t_end: float = 0.0                    # time reached
    wall: float = 0.0                     # [s] inside the doStep loop (incl. getReal on grid)
    stats: dict[str, float] = field(default_factory=dict)
    log: list[str] = field(default_factory=list)
    message: str = ""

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
    ``timeout`` [s of wall time] stops the run as a failure (status -1).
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
        if st > 1:
            return Run(np.zeros(0), np.zeros((0, len(OUT_NAMES))), st, 0.0, 0.0, {}, fmu.log,
                       "initialisation failed")
        worst = st
        cur: list[float] | None = None
        msg = ""
        t0 = time.perf_counter()
        k = 0
        for k in range(n + 1):
            t = k * step
            j = sum(1 for s in sw if s <= t + 1e-12 * max(1.0, t))
            tau = list(taus[j])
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
            if s > 1:
                msg = f"fmi2{STATUS_NAMES[s]} at t = {t:.9g}"
                break
            if timeout is not None and time.perf_counter() - t0 > timeout:
                worst = -1
                msg = f"timeout after {timeout} s at t = {t:.9g}"
                break
        wall = time.perf_counter() - t0
        stats: dict[str, float] = {}
        try:
            stats = dict(zip(STAT_NAMES, (float(x) for x in fmu.fmu.getInteger(vstat))))
        except Exception:
            pass
        return Run(np.array(ts), np.array(ys, dtype=float).reshape(-1, len(OUT_NAMES)), worst,
                   fmu.t, wall, stats, list(fmu.log), msg)
    finally:
        fmu.close()
