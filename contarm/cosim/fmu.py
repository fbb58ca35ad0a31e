"""The one wrapper of an FMI 2.0 co-simulation FMU in the package, on fmpy's FMU2Slave.

Every FMU instance of the package (the master's units, the open-loop driver of the studies,
the stability linearisation, the benchmarks) is an ``FMU``. It

- returns the fmi2Status of each call as a ``Status`` (fmpy raises an exception from
  fmi2Discard on; the wrapper turns it back into the status, so callers that must see the
  raw status, the reports, see it, and the master raises its own errors on it);
- captures the FMU's log messages in ``log`` (and, with ``echo``, prints them as fmpy's
  default logger does);
- saves and restores the FMU state (fmi2GetFMUstate / fmi2SetFMUstate) for rollback and for
  finite-difference linearisation.

An FMU file is extracted once per process (``extracted``); the directories are removed at
exit.
"""
from __future__ import annotations

import atexit
import ctypes
import shutil
import tempfile
from enum import IntEnum
from pathlib import Path
from typing import Any, Callable, Sequence

from fmpy.fmi1 import FMICallException

from .. import paths


class Status(IntEnum):
    """fmi2Status (FMI 2.0, section 2.1.3), by name."""

    OK = 0
    WARNING = 1
    DISCARD = 2
    ERROR = 3
    FATAL = 4
    PENDING = 5

    @property
    def label(self) -> str:
        """'OK', 'Warning', 'Discard', ...: the name without the fmi2 prefix."""
        return self.name.capitalize() if self is not Status.OK else "OK"

    @property
    def fmi_name(self) -> str:
        """'fmi2OK', 'fmi2Discard', ...: the name in the standard."""
        return f"fmi2{self.label}"

    @property
    def failed(self) -> bool:
        """fmi2Discard or worse: the call did not do its job."""
        return self >= Status.DISCARD


def status_label(status: int) -> str:
    """The label of an fmi2Status value, or the number itself when it is none."""
    return Status(status).label if 0 <= status <= Status.PENDING else str(status)


_EXTRACTED: dict[str, tuple[Any, str]] = {}


def extracted(path: Path) -> tuple[Any, str]:
    """(fmpy model description, unzip directory) of an FMU file, extracted once per process."""
    from fmpy import extract, read_model_description

    key = str(Path(path).resolve())
    if key not in _EXTRACTED:
        paths.require(Path(key), "an FMU")
        md = read_model_description(key)
        d = extract(key, unzipdir=tempfile.mkdtemp(prefix="contarm_fmu_"))
        _EXTRACTED[key] = (md, d)
    return _EXTRACTED[key]


@atexit.register
def cleanup() -> None:
    """Remove the extracted FMU directories of this process."""
    for _, d in _EXTRACTED.values():
        shutil.rmtree(d, ignore_errors=True)
    _EXTRACTED.clear()


class FMU:
    """One instance of a co-simulation FMU: raw status codes and captured log lines.

    ``path`` defaults to the built ContinuumArm FMU (``paths.arm_fmu()``).
    """

    def __init__(self, path: Path | None = None, name: str = "arm", logging: bool = False,
                 echo: bool = False, model_exchange: bool = False) -> None:
        from fmpy import calloc, free  # type: ignore[attr-defined]
        from fmpy.fmi2 import (FMU2Model, FMU2Slave, fmi2CallbackAllocateMemoryTYPE,
                               fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                               fmi2CallbackLoggerTYPE)

        self.path = path if path is not None else paths.arm_fmu()
        md, d = extracted(self.path)
        self.md = md
        self.name = name
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.types = {v.name: v.type for v in md.modelVariables}
        self.log: list[str] = []

        def logger(env: Any, inst: bytes, status: int, cat: bytes, msg: bytes) -> None:
            text = msg.decode("utf-8", "replace")
            self.log.append(f"[{status_label(status)}] {text}")
            if echo:       # the format of fmpy's default logger
                print(f"[{status_label(status).upper()}] {text}")

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        # No fmpy.logging.addLoggerProxy: it keeps the Python logger in one global slot, so
        # with two instances every message went to the later one's log, and once that
        # instance was freed the slot pointed at freed memory (fmpy's own default callbacks
        # log through it too: a crash). Our FMUs pass finished messages (fmu_common.c),
        # so the logger takes them as they are.
        self._cb = cb              # the FMU keeps pointers to these: keep them alive
        self._logger = logger
        # model_exchange: an fmi2ModelExchange instance (fmpy's FMU2Model; ``slave`` is then
        # the model, driven by contarm.cosim.monolithic)
        iface = md.modelExchange if model_exchange else md.coSimulation
        self.can_interpolate_inputs = bool(getattr(iface, "canInterpolateInputs", False))
        self.can_get_set_state = bool(iface.canGetAndSetFMUstate)
        kind = FMU2Model if model_exchange else FMU2Slave
        self.slave = kind(guid=md.guid, unzipDirectory=d, modelIdentifier=iface.modelIdentifier,
                          instanceName=name)
        self.slave.instantiate(callbacks=cb, loggingOn=logging)
        self.t = 0.0
        self._state: Any = None
        self._saved_t = 0.0

    # ------------------------------------------------------------------ raw calls
    @staticmethod
    def call(fn: Callable[..., Any], *args: Any) -> Status:
        """fn(*args) (an FMU2Slave method) -> its status (fmpy raises from Discard on, so a
        Warning reads as OK)."""
        try:
            fn(*args)
        except FMICallException as exc:
            return Status(exc.status)
        return Status.OK

    def set(self, values: dict[str, float | int | bool]) -> Status:
        """Set variables by name, each by its type; the worst status."""
        worst = Status.OK
        for k, v in values.items():
            ty = self.types[k]
            if ty == "Real":
                st = self.call(self.slave.setReal, [self.vr[k]], [float(v)])
            elif ty in ("Integer", "Enumeration"):   # an Enumeration is an fmi2Integer
                st = self.call(self.slave.setInteger, [self.vr[k]], [int(v)])
            else:
                st = self.call(self.slave.setBoolean, [self.vr[k]], [bool(v)])
            worst = max(worst, st)
        return worst

    def setup_experiment(self, start: float = 0.0, stop: float | None = None,
                         tolerance: float | None = None) -> Status:
        self.t = start
        return self.call(self.slave.setupExperiment, tolerance, start, stop)

    def enter_initialization(self) -> Status:
        return self.call(self.slave.enterInitializationMode)

    def exit_initialization(self) -> Status:
        return self.call(self.slave.exitInitializationMode)

    def setup(self, params: dict[str, float | int | bool], start: float = 0.0,
              stop: float | None = None, tolerance: float | None = None) -> Status:
        """setupExperiment, parameters, initialisation; the worst status of those calls
        (stops at the first that fails)."""
        worst = Status.OK
        for step in (lambda: self.setup_experiment(start, stop, tolerance),
                     lambda: self.set(params),
                     self.enter_initialization, self.exit_initialization):
            worst = max(worst, step())
            if worst.failed:
                break
        self.t = start
        return worst

    def reset(self) -> Status:
        """fmi2Reset: back to the instantiated state with the start values, as if new (the
        sweeps reuse one instance for many runs this way); the saved state is kept."""
        self.t = 0.0
        self.log.clear()
        return self.call(self.slave.reset)

    def vrs(self, names: Sequence[str]) -> list[int]:
        return [self.vr[n] for n in names]

    # get_real, set_real and do_step are the master's inner loop: no extra call layer
    def get_real(self, vrs: Sequence[int]) -> list[float]:
        return self.slave.getReal(vrs)  # type: ignore[no-any-return]

    def get_integer(self, vrs: Sequence[int]) -> list[int]:
        return self.slave.getInteger(vrs)  # type: ignore[no-any-return]

    def set_real(self, vrs: Sequence[int], values: Sequence[float] | Any) -> Status:
        try:
            self.slave.setReal(vrs, values)
        except FMICallException as exc:
            return Status(exc.status)
        return Status.OK

    def set_input_derivatives(self, vrs: Sequence[int], values: Sequence[float] | Any
                              ) -> Status:
        """First derivatives of Real inputs (fmi2SetRealInputDerivatives, order 1)."""
        return self.call(self.slave.setRealInputDerivatives, vrs, [1] * len(vrs), values)

    def do_step(self, h: float, t: float | None = None) -> Status:
        """fmi2DoStep from t (default: the instance's time, advanced by h on success)."""
        t0 = self.t if t is None else t
        try:
            self.slave.doStep(t0, h)
        except FMICallException as exc:
            return Status(exc.status)
        self.t = t0 + h
        return Status.OK

    def last_successful_time(self) -> float:
        """fmi2LastSuccessfulTime after a failed step (nan when the FMU cannot tell)."""
        from fmpy.fmi2 import fmi2LastSuccessfulTime, fmi2Real

        v = fmi2Real()
        try:
            self.slave.fmi2GetRealStatus(self.slave.component, fmi2LastSuccessfulTime,
                                         ctypes.byref(v))
        except Exception:
            return float("nan")
        return float(v.value)

    # ------------------------------------------------------------------ state
    def save(self) -> Status:
        """fmi2GetFMUstate into this instance's one saved state."""
        from fmpy.fmi2 import fmi2FMUstate

        if self._state is None:
            self._state = fmi2FMUstate()
        # with a non-NULL state the FMU overwrites it in place (FMI 2.0, 2.1.8)
        st = self.call(self.slave.fmi2GetFMUstate, self.slave.component,
                       ctypes.byref(self._state))
        self._saved_t = self.t
        return st

    def restore(self) -> Status:
        """fmi2SetFMUstate from the saved state (and the time it was saved at)."""
        st = self.call(self.slave.setFMUstate, self._state)
        self.t = self._saved_t
        return st

    def close(self) -> None:
        """Free the state, terminate, free the instance. fmpy's freeInstance also unloads the
        library (one dlclose per load: instances of one extracted FMU share the library)."""
        try:
            if self._state is not None:
                self.call(self.slave.freeFMUstate, self._state)
                self._state = None
            self.call(self.slave.terminate)
        finally:
            self.slave.freeInstance()
