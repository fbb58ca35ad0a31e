"""A scene's input signals as instances of the Signal FMU (``fmu_src/signal/``: the forms of
``signals.py`` in C, the same operations): for co-simulation tools that take an input only from
another unit (the SSP packages of ``ssp.py``), and for the master to run the same system.

``fmu_parameters(signal)`` gives the Signal FMU's parameter values that make it that signal;
``as_signal_units(scene, fmu)`` turns every input signal of a scene into a Signal unit whose
output ``y`` is connected to that input.
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

from . import signals as sig
from .units import MasterError
from .scene import Scene, UnitSpec
from .signal_params_table import SIGNAL_PARAM_ROWS

_COUNT = {row.name: row.count for row in SIGNAL_PARAM_ROWS}
# the values of the Signal FMU's `kind` (signal_law.h)
KIND = {"constant": 0, "step": 1, "ramp": 2, "table": 3, "sines": 4}

Value = float | int | bool


def _array(name: str, values: tuple[float, ...]) -> dict[str, Value]:
    if len(values) > _COUNT[name]:
        raise MasterError(f"a signal with {len(values)} {name}: the Signal FMU takes at most "
                          f"{_COUNT[name]}")
    return {f"{name}[{k}]": float(v) for k, v in enumerate(values, 1)}


def fmu_parameters(s: sig.Signal) -> dict[str, Value]:
    """The Signal FMU's parameters (FMI names) for the signal s."""
    if isinstance(s, sig.Constant):
        return {"kind": KIND["constant"], "level": float(s.level)}
    if isinstance(s, sig.Step):
        return {"kind": KIND["step"], "t0": float(s.t0), "before": float(s.before),
                "after": float(s.after)}
    if isinstance(s, sig.Ramp):
        out: dict[str, Value] = {"kind": KIND["ramp"], "slope": float(s.slope),
                                 "t0": float(s.t0), "offset": float(s.offset),
                                 "t1_given": math.isfinite(s.t1),
                                 "after_given": s.after is not None}
        if math.isfinite(s.t1):
            out["t1"] = float(s.t1)
        if s.after is not None:
            out["after"] = float(s.after)
        return out
    if isinstance(s, sig.Table):
        return {"kind": KIND["table"], "n_points": len(s.times), **_array("times", s.times),
                **_array("values", s.values)}
    if isinstance(s, sig.Sines):
        phases = s.phases or (0.0,) * len(s.amplitudes)
        return {"kind": KIND["sines"], "n_sines": len(s.amplitudes), "offset": float(s.offset),
                **_array("amplitudes", s.amplitudes), **_array("frequencies", s.frequencies),
                **_array("phases", phases)}
    raise MasterError(f"no Signal FMU form for {s!r}")


def unit_name(var: str) -> str:
    """'pid.r[1]' -> 'ref_pid_r1': the Signal unit that drives the input var."""
    return "ref_" + var.replace(".", "_").replace("[", "").replace("]", "")


def as_signal_units(scene: Scene, fmu: Path) -> Scene:
    """The scene with each input signal made a Signal unit (first in stepping order) connected
    to its input; the scene then has no input signals."""
    refs = tuple(UnitSpec(unit_name(var), fmu, None, fmu_parameters(s))
                 for var, s in scene.inputs.items())
    taken = {u.name for u in scene.units} & {u.name for u in refs}
    if taken:
        raise MasterError(f"{scene.path}: unit names {sorted(taken)} clash with the Signal units")
    wires = {var: f"{unit_name(var)}.y" for var in scene.inputs}
    return dataclasses.replace(scene, units=refs + scene.units, inputs={},
                               connections={**wires, **scene.connections})
