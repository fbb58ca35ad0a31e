"""contarm: simulation of a variable-length continuum arm of one or more sections (Godage 2011).

The library, in layers (each imports only from the ones above it):

- ``contarm.paths``: where the built FMUs, the core library, scenes and outputs are;
- ``contarm.model``: ``params`` (the parameter record), ``twin`` (numpy reference
  implementation of the model), ``core`` (ctypes binding of the C dynamics core);
- ``contarm.control``: ``pid``, the sampled PID law (the JointPID FMU's, in Python);
- ``contarm.cosim``: ``fmu`` (the one FMU wrapper), ``scene``, ``signals``, ``master``,
  ``openloop``, ``ssp``, ``libcosim``;
- ``contarm.analysis``: ``metrics``, ``plots``, ``results`` (the measured tables);

then ``contarm.distributed`` (sweeps and fits on Dask; imported only when used), and, on top,
``contarm.studies`` (the paper's scenes, the report and its stages, the calibration) and
``contarm.bench``; ``python -m contarm --help`` lists the commands.

The names below are re-exported here and imported on first use, so that ``import contarm``
stays cheap.
"""
from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_EXPORTS = {
    "ArmParams": "contarm.model.params",
    "KINEMATICS_EXACT": "contarm.model.params",
    "KINEMATICS_MSF": "contarm.model.params",
    "PIDParams": "contarm.control.pid",
    "JointPID": "contarm.control.pid",
    "FMU": "contarm.cosim.fmu",
    "Status": "contarm.cosim.fmu",
    "Scene": "contarm.cosim.scene",
    "SceneError": "contarm.cosim.scene",
    "load_scene": "contarm.cosim.scene",
    "with_parameters": "contarm.cosim.scene",
    "with_python_pid": "contarm.cosim.scene",
    "with_step": "contarm.cosim.scene",
    "MasterError": "contarm.cosim.master",
    "Result": "contarm.cosim.master",
    "run_scene": "contarm.cosim.master",
    "run_open_loop": "contarm.cosim.openloop",
    "step_metrics": "contarm.analysis.metrics",
    "write_results": "contarm.analysis.results",
    "MissingFileError": "contarm.paths",
}
__all__ = sorted(_EXPORTS)

if TYPE_CHECKING:
    from .analysis.metrics import step_metrics
    from .analysis.results import write_results
    from .control.pid import JointPID, PIDParams
    from .cosim.fmu import FMU, Status
    from .cosim.master import MasterError, Result, run_scene
    from .cosim.openloop import run_open_loop
    from .cosim.scene import (Scene, SceneError, load_scene, with_parameters, with_python_pid,
                              with_step)
    from .model.params import KINEMATICS_EXACT, KINEMATICS_MSF, ArmParams
    from .paths import MissingFileError


def __getattr__(name: str) -> Any:
    """The re-exported names, imported from their module on first use (PEP 562)."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'contarm' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
