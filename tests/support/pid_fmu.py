"""The JointPID FMU through fmpy, for the tests of the law, the FMU and its hardening."""
from __future__ import annotations

import os
from pathlib import Path

from support import build


def build_pid_fmu() -> Path:
    """build/JointPID.fmu (built with the others by scripts/build.sh), or $CONTARM_PID_FMU
    (e.g. the sanitizer build)."""
    if os.environ.get("CONTARM_PID_FMU"):
        return Path(os.environ["CONTARM_PID_FMU"])
    fmu = build.fmu("JointPID")
    assert fmu.is_file(), f"{fmu} is missing: run scripts/build.sh"
    return fmu


class PIDFMU:
    """A thin fmpy wrapper that collects the FMU's log messages."""

    def __init__(self, path: Path, params: dict[str, float | bool] | None = None,
                 start: float = 0.0) -> None:
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE,
                               fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE)
        from fmpy import calloc, free

        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.dir = extract(str(path))
        self.messages: list[tuple[int, str]] = []

        def logger(env, name, status, category, message):  # noqa: ANN001
            self.messages.append((status, message.decode()))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._cb = cb
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName="pid")
        self.fmu.instantiate(callbacks=cb)
        self.fmu.setupExperiment(startTime=start)
        for k, v in (params or {}).items():
            if isinstance(v, bool):
                self.fmu.setBoolean([self.vr[k]], [v])
            else:
                self.fmu.setReal([self.vr[k]], [float(v)])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.t = start

    def set_inputs(self, r, y) -> None:  # noqa: ANN001
        self.fmu.setReal([self.vr[f"r[{i}]"] for i in (1, 2, 3)] +
                         [self.vr[f"y[{i}]"] for i in (1, 2, 3)], list(r) + list(y))

    def outputs(self) -> list[float]:
        return self.fmu.getReal([self.vr[f"u[{i}]"] for i in (1, 2, 3)])

    def do_step(self, h: float) -> None:
        self.fmu.doStep(self.t, h)
        self.t += h

    def close(self) -> None:
        import shutil
        try:
            self.fmu.terminate()
        except Exception:
            pass
        self.fmu.freeInstance()
        self.fmu.freeLibrary()
        shutil.rmtree(self.dir, ignore_errors=True)


def drive(f: PIDFMU, n: int, k0: int = 0) -> list[list[float]]:
    """n steps of 1e-4 s from step k0 with inputs that vary with k; the outputs u before each."""
    out = []
    for k in range(k0, k0 + n):
        f.set_inputs([0.031, 0.01, 0.0], [0.03 - 1e-3 * (k % 7), 0.009 + 1e-4 * k, 0.0])
        out.append(f.outputs())
        f.do_step(1e-4)
    return out
