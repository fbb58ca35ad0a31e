"""Runs of a scene with parameter overrides on FMU instances that are kept between runs: what
a sweep or a fit does on each worker (or in this process).

A ``Pool`` belongs to one thread. It reads each FMU's model description once and keeps one
instance per (unit, FMU); before the next run it takes the instance back to the instantiated
state, by its ``reuse`` mode:

- ``"reset"``: fmi2Reset;
- ``"state"``: fmi2SetFMUstate to a state saved right after instantiation;
- ``"fresh"``: a new instance for every run (what ``run_scene`` does on its own).

The numbers do not depend on the mode (tests/test_sweep.py); ``python -m contarm bench
sweep`` measures which is faster. An instance whose run failed is freed and the next run
gets a new one, so that no error state leaks into it.

``run_row`` makes one run into one row: its overrides, ``status`` (``STATUSES``), a message,
the wall time, every step metric of the scene (``<variable>.<metric>``) and, if asked, the
recorded series (``series.time``, ``series.<variable>``). A failing run is a row with its
status and the FMU's message, never an exception.
"""
from __future__ import annotations

import dataclasses
import math
import os
import socket
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..analysis.metrics import StepMetrics, scene_metrics
from ..cosim.master import run_scene
from ..cosim.plan import check_scene, unit_tables
from ..cosim.python_pid import PythonPIDUnit
from ..cosim.result import Result
from ..cosim.units import FMUUnit, MasterError, VarInfo, describe_fmu
from ..cosim.scene import Scene, SceneError, with_parameters

Value = float | int | bool
REUSE = ("reset", "state", "fresh")
OK, DISCARD, ERROR, INVALID, CRASHED = "ok", "discard", "error", "invalid", "crashed"
STATUSES = (OK, DISCARD, ERROR, INVALID, CRASHED)
METRIC_FIELDS = tuple(f.name for f in dataclasses.fields(StepMetrics))


def metric_columns(scene: Scene) -> list[str]:
    """'arm.l[1].overshoot', ...: one column per metric variable and step metric."""
    if scene.metrics is None:
        return []
    return [f"{v}.{m}" for v in scene.metrics.variables for m in METRIC_FIELDS]


def series_columns(scene: Scene) -> list[str]:
    return ["series.time"] + [f"series.{v}" for v in scene.record]


class RunError(Exception):
    """A run failed: its status (``DISCARD``, ``ERROR``, ``INVALID``) and message."""

    def __init__(self, status: str, message: str) -> None:
        super().__init__(message)
        self.status = status
        self.message = message


def classify(exc: BaseException, started: bool, said: Sequence[str] = ()) -> RunError:
    """The RunError of a run that raised ``exc``: a discard is a discard; anything else
    before the first communication step had been completed (bad names, values the FMU
    rejected at its set-up) is ``invalid``, afterwards ``error``. ``said``: the FMUs' last
    log lines, added to the message."""
    text = str(exc) if isinstance(exc, (SceneError, MasterError)) else \
        f"{type(exc).__name__}: {exc}"
    extra = [s for s in said if s not in text]
    if extra:
        text += f" ({'; '.join(extra)})"
    if isinstance(exc, SceneError) or (not started and "fmi2Discard" not in text):
        return RunError(INVALID, text)
    return RunError(DISCARD if "fmi2Discard" in text else ERROR, text)


@dataclass
class _Slot:
    unit: FMUUnit
    runs: int = 0
    state: Any = None          # the fmi2FMUstate saved after instantiation ("state")


@dataclass
class Pool:
    """The FMU instances and model descriptions of one thread, kept between runs."""

    reuse: str = "reset"
    _descs: dict[Path, tuple[Any, dict[str, VarInfo]]] = field(default_factory=dict)
    _slots: dict[tuple[str, Path], _Slot] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.reuse not in REUSE:
            raise ValueError(f"reuse {self.reuse!r}: expected one of {', '.join(REUSE)}")

    def describe(self, path: Path) -> tuple[Any, dict[str, VarInfo]]:
        if path not in self._descs:
            self._descs[path] = describe_fmu(path)
        return self._descs[path]

    def _drop(self, key: tuple[str, Path]) -> None:
        slot = self._slots.pop(key, None)
        if slot is not None:
            if slot.state is not None:
                slot.unit.fmu.call(slot.unit.fmu.slave.freeFMUstate, slot.state)
            slot.unit.close()

    def _instance(self, name: str, path: Path, desc: tuple[Any, dict[str, VarInfo]]
                  ) -> _Slot:
        key = (name, path)
        slot = self._slots.get(key)
        if slot is not None and slot.runs and self.reuse == "fresh":
            self._drop(key)
            slot = None
        if slot is None:
            slot = _Slot(FMUUnit(name, path, desc[0], desc[1], echo=False))
            self._slots[key] = slot
            if self.reuse == "state":
                slot.state = slot.unit.fmu.slave.getFMUstate()
        elif slot.runs:
            if self.reuse == "reset":
                slot.unit.reset()
            else:
                fmu = slot.unit.fmu
                fmu.log.clear()
                st = fmu.call(fmu.slave.setFMUstate, slot.state)
                if st.failed:
                    raise MasterError(f"{name}: fmi2SetFMUstate returned {st.fmi_name}")
        slot.runs += 1
        return slot

    def run(self, scene: Scene, local: dict[Path, Path] | None = None) -> tuple[Result, int]:
        """Run a scene on the kept instances; ``local`` maps the scene's FMU files to copies
        on this machine. Returns the result and how many runs the busiest instance has
        done (1: new); raises RunError."""
        if local:
            scene = dataclasses.replace(scene, units=tuple(
                dataclasses.replace(u, fmu=local.get(u.fmu, u.fmu)) if u.fmu else u
                for u in scene.units))
        units: list[Any] = []
        keys = [(u.name, u.fmu) for u in scene.units if u.fmu is not None]
        runs = 0
        try:
            descs, tables = unit_tables(scene, self.describe)
            check_scene(scene, tables)
            for spec in scene.units:
                if spec.fmu is None:
                    units.append(PythonPIDUnit(spec.name))
                else:
                    slot = self._instance(spec.name, spec.fmu, descs[spec.name])
                    units.append(slot.unit)
                    runs = max(runs, slot.runs)
            return run_scene(scene, units=units), runs
        except Exception as exc:
            fmus = [u for u in units if isinstance(u, FMUUnit)]
            said = [f"{u.name}: {u.fmu.log[-1]}" for u in fmus if u.fmu.log]
            started = any(u.fmu.t > scene.start_time for u in fmus)
            for key in keys:
                self._drop(key)
            raise classify(exc, started, said) from exc

    def close(self) -> None:
        for key in list(self._slots):
            self._drop(key)


def worker_id() -> str:
    """host:pid:thread id (the thread tells the workers of a threads-only cluster apart)."""
    return f"{socket.gethostname()}:{os.getpid()}:{threading.get_native_id()}"


def run_row(pool: Pool, scene: Scene, run: int, overrides: dict[str, Value],
            series: bool = False, local: dict[Path, Path] | None = None) -> dict[str, Any]:
    """One run of ``scene`` with ``overrides`` as a row (see the module's docstring)."""
    row: dict[str, Any] = {"run": run, **overrides, "status": OK, "message": "",
                           "steps": 0, "halvings": 0, "worker": worker_id(),
                           "instance_run": 0}
    cols = metric_columns(scene)
    row.update({c: math.nan for c in cols})
    if series:
        row.update({c: None for c in series_columns(scene)})
    t0 = time.perf_counter()
    try:
        result, row["instance_run"] = pool.run(with_parameters(scene, overrides), local)
    except (RunError, SceneError) as exc:
        err = exc if isinstance(exc, RunError) else classify(exc, False)
        row["status"], row["message"] = err.status, err.message
        row["wall_time"] = time.perf_counter() - t0
        return row
    row["steps"], row["halvings"] = result.steps, result.halvings
    if scene.metrics is not None:
        got = scene_metrics(result.time, {v: result.column(v) for v in scene.metrics.variables},
                            scene.metrics.step_time)
        for var, m in got.items():
            if m is not None:
                row.update({f"{var}.{k}": float(m[k]) for k in METRIC_FIELDS})
    if series:
        row["series.time"] = np.asarray(result.time, dtype=float)
        for v in scene.record:
            row[f"series.{v}"] = np.asarray(result.column(v), dtype=float)
    row["wall_time"] = time.perf_counter() - t0
    return row
