"""Helpers of the ContinuumArm FMU tests (no tests here): load, step and inspect the FMU with fmpy.

CONTARM_FMU selects the FMU file (default build/ContinuumArm.fmu); the sanitizer
run of tests/test_fmu_behaviour.py points it at build/asan/ContinuumArm.fmu.
"""
from __future__ import annotations

import os
import tempfile
from ctypes import c_void_p
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy import calloc, free
from support import build

FMU_PATH = Path(os.environ.get("CONTARM_FMU", build.fmu("ContinuumArm")))
# the three-section FMU (tests/test_fmu_arm3.py; its sanitizer run points it at build/asan/)
FMU3_PATH = Path(os.environ.get("CONTARM_FMU3", build.fmu("ContinuumArm3")))
UNDER_ASAN = os.environ.get("CONTARM_ASAN", "") == "1"

_unzipped: dict[str, tuple[Any, str]] = {}


def model(path: Path | None = None) -> tuple[Any, str]:
    """(model description, unzip directory) of an FMU (FMU_PATH), extracted once per process."""
    path = FMU_PATH if path is None else path
    key = str(path)
    if key not in _unzipped:
        if not path.exists():
            raise FileNotFoundError(f"{path} is missing: run scripts/build.sh")
        tmp = tempfile.mkdtemp(prefix="contarm_fmu_")
        _unzipped[key] = (read_model_description(str(path)), extract(str(path), tmp))
    return _unzipped[key]


@dataclass
class Log:
    """Messages that the FMU passed to its logger: (status, category, message)."""
    records: list[tuple[int, str, str]] = field(default_factory=list)

    def text(self) -> str:
        return "\n".join(m for _, _, m in self.records)


class Arm:
    """One instance of an arm FMU (FMU_PATH: ContinuumArm), addressed by variable names."""

    def __init__(self, name: str = "arm", logging_on: bool = False,
                 path: Path | None = None) -> None:
        md, unzip_dir = model(path)
        self.md = md
        self.vars = {v.name: v for v in md.modelVariables}
        self.log = Log()

        def logger(env: Any, inst: bytes, status: int, category: bytes, message: bytes) -> None:
            self.log.records.append((status, category.decode(), message.decode()))

        self._cb = fmi2CallbackFunctions()
        self._cb.logger = fmi2CallbackLoggerTYPE(logger)
        self._cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._cb.componentEnvironment = c_void_p(None)
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip_dir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(callbacks=self._cb, loggingOn=logging_on)
        self.time = 0.0

    def vr(self, name: str) -> int:
        return int(self.vars[name].valueReference)

    def set(self, **values: Any) -> None:
        for key, value in values.items():
            name = key
            if name not in self.vars:  # tau_e_1 -> tau_e[1]
                base, _, idx = key.rpartition("_")
                name = f"{base}[{idx}]"
            var = self.vars[name]
            if var.type == "Real":
                self.fmu.setReal([var.valueReference], [float(value)])
            elif var.type in ("Integer", "Enumeration"):
                self.fmu.setInteger([var.valueReference], [int(value)])
            else:
                self.fmu.setBoolean([var.valueReference], [bool(value)])

    def get(self, name: str) -> Any:
        var = self.vars[name]
        if var.type == "Real":
            return self.fmu.getReal([var.valueReference])[0]
        if var.type in ("Integer", "Enumeration"):
            return self.fmu.getInteger([var.valueReference])[0]
        return self.fmu.getBoolean([var.valueReference])[0]

    def reals(self, names: Sequence[str]) -> list[float]:
        return list(self.fmu.getReal([self.vr(n) for n in names]))

    def init(self, tolerance: float | None = None, start: float = 0.0, **params: Any) -> "Arm":
        self.fmu.setupExperiment(tolerance=tolerance, startTime=start)
        self.set(**params)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.time = start
        return self

    def step(self, h: float) -> None:
        self.fmu.doStep(self.time, h)
        self.time += h

    def free(self) -> None:
        self.fmu.freeInstance()


STATE = ["l[1]", "l[2]", "l[3]", "ldot[1]", "ldot[2]", "ldot[3]"]
OUTPUTS = STATE + ["phi", "theta", "s", "p_tip[1]", "p_tip[2]", "p_tip[3]", "E_kin", "E_pot"]


def water_scene(arm: Arm, t_end: float = 1.0, h: float = 1e-3, t_step: float = 0.2,
                force: float = 25.0, names: Sequence[str] = OUTPUTS) -> np.ndarray:
    """The Fig. 5 water scene on an initialised instance: rows (t, outputs...)."""
    n = int(round(t_end / h))
    rows = [[arm.time] + arm.reals(names)]
    for k in range(n):
        t = k * h
        arm.set(tau_e_1=force if t >= t_step - 1e-12 else 0.0)
        arm.fmu.doStep(t, h)
        arm.time = (k + 1) * h
        rows.append([arm.time] + arm.reals(names))
    return np.array(rows)
