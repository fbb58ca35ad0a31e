"""The Signal FMU through fmpy, for tests/test_signal_fmu.py (and the child process it starts)."""
from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Any

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from contarm import paths

# $CONTARM_SIGNAL_FMU: the FMU under test (the sanitizer build, from the last test there)
FMU = Path(os.environ.get("CONTARM_SIGNAL_FMU") or paths.signal_fmu(check=False))


class SignalFMU:
    def __init__(self, params: dict[str, Any], start: float = 0.0, logging: bool = False) -> None:
        self.md = read_model_description(str(FMU))
        self.vr = {v.name: v for v in self.md.modelVariables}
        self.dir = extract(str(FMU))
        self.messages: list[str] = []
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier="Signal", instanceName="sig")
        self.fmu.instantiate(loggingOn=logging)
        self.fmu.setupExperiment(startTime=start)
        for name, value in params.items():
            v = self.vr[name]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(value)])
            else:
                self.fmu.setInteger([v.valueReference], [int(value)])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def y(self) -> float:
        return float(self.fmu.getReal([self.vr["y"].valueReference])[0])

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)
