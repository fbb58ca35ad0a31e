"""What the masters drive: a unit is anything with the ``Unit`` interface (an FMU
co-simulation slave, or the Python PID), described by a table of ``VarInfo`` rows read from its
model description.

Offers ``MasterError`` and ``DiscardError`` (what a failing run raises), ``VarInfo``, the
``Unit`` protocol, ``describe_fmu`` (model description and variable table of an FMU file),
``FMUUnit`` and ``OPTIONAL_INPUTS``.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, Sequence

from .fmu import FMU, Status

#: inputs that may stay unconnected: they keep their start value (the arm FMUs' external tip
#: load F_tip[1..3], zero unless a scene drives it)
OPTIONAL_INPUTS = ("F_tip",)


class MasterError(RuntimeError):
    """A scene cannot run: bad connection, unknown variable, failing FMU."""


class DiscardError(Exception):
    """A unit returned fmi2Discard for a step."""


@dataclass(frozen=True)
class VarInfo:
    name: str
    vr: int
    type: str                 # "Real", "Integer", "Boolean"
    causality: str            # "input", "output", "parameter", "local", ...
    unit: str                 # SI unit or ""
    feedthrough: bool = False  # an output that depends directly on an input


class Unit(Protocol):
    name: str
    variables: dict[str, VarInfo]
    can_interpolate_inputs: bool
    can_get_set_state: bool

    def setup(self, start: float, stop: float | None, parameters: dict[str, float | int | bool]
              ) -> None: ...
    def exit_init(self) -> None: ...
    def set_real(self, vrs: Sequence[int], values: Sequence[float]) -> None: ...
    def get_real(self, vrs: Sequence[int]) -> list[float]: ...
    def set_input_derivatives(self, vrs: Sequence[int], values: Sequence[float]) -> None: ...
    def do_step(self, t: float, h: float) -> None: ...       # raises DiscardError
    def save_state(self) -> None: ...
    def restore_state(self) -> None: ...
    def close(self) -> None: ...


# --------------------------------------------------------------------------------------------
# FMU units


def describe_fmu(path: Path) -> tuple[Any, dict[str, VarInfo]]:
    """fmpy's model description and our variable table of an FMU file."""
    from fmpy import read_model_description

    try:
        md = read_model_description(str(path))
    except Exception as exc:        # fmpy's: not a zip (BadZipFile), no XML (KeyError), ...
        why = str(exc) or type(exc).__name__
        raise MasterError(f"{path}: not an FMU that can be read ({type(exc).__name__}: "
                          f"{why})") from None
    if md.coSimulation is None:
        raise MasterError(f"{path}: the FMU has no co-simulation interface")
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    ft: set[str] = set()
    for u in md.outputs:
        deps = u.dependencies
        if deps is None:
            if inputs:
                ft.add(u.variable.name)
        elif any(d.name in inputs for d in deps):
            ft.add(u.variable.name)
    table: dict[str, VarInfo] = {}
    for v in md.modelVariables:
        unit = v.unit or (v.declaredType.unit if v.declaredType is not None else None) or ""
        table[v.name] = VarInfo(v.name, v.valueReference, v.type, v.causality, unit,
                                v.name in ft)
    return md, table


class FMUUnit:
    """An FMU co-simulation slave (contarm.cosim.fmu.FMU) behind the Unit interface: a
    failing call raises MasterError, an fmi2Discard of doStep raises DiscardError."""

    def __init__(self, name: str, path: Path, md: Any, variables: dict[str, VarInfo],
                 echo: bool = True) -> None:
        self.name = name
        self.path = path
        self.md = md
        self.variables = variables
        # echo: the FMU's messages go to stdout as with fmpy's default logger (a sweep keeps
        # them in fmu.log only, and reports the last one of a failed run)
        self.fmu = FMU(path, name, echo=echo)
        self.can_interpolate_inputs = self.fmu.can_interpolate_inputs
        self.can_get_set_state = self.fmu.can_get_set_state

    def _check(self, status: Status, what: str) -> None:
        if status and status.failed:          # Status.OK is 0: one test on the hot path
            last = f": {self.fmu.log[-1]}" if self.fmu.log else ""
            raise MasterError(f"{self.name}: {what} returned {status.fmi_name}{last}")

    def setup(self, start: float, stop: float | None, parameters: dict[str, float | int | bool]
              ) -> None:
        self._check(self.fmu.setup_experiment(start, stop), "fmi2SetupExperiment")
        self._check(self.fmu.set(parameters), "setting the parameters")
        self._check(self.fmu.enter_initialization(), "fmi2EnterInitializationMode")

    def exit_init(self) -> None:
        self._check(self.fmu.exit_initialization(), "fmi2ExitInitializationMode")

    def set_real(self, vrs: Sequence[int], values: Sequence[float]) -> None:
        self._check(self.fmu.set_real(vrs, values), "fmi2SetReal")

    def get_real(self, vrs: Sequence[int]) -> list[float]:
        return self.fmu.get_real(vrs)

    def set_input_derivatives(self, vrs: Sequence[int], values: Sequence[float]) -> None:
        self._check(self.fmu.set_input_derivatives(vrs, values),
                    "fmi2SetRealInputDerivatives")

    def do_step(self, t: float, h: float) -> None:
        st = self.fmu.do_step(h, t)
        if st:
            if st == Status.DISCARD:
                raise DiscardError(f"{self.name}: fmi2DoStep(t={t}, h={h}) returned "
                                   "fmi2Discard")
            self._check(st, f"fmi2DoStep(t={t}, h={h})")

    def save_state(self) -> None:
        self._check(self.fmu.save(), "fmi2GetFMUstate")

    def restore_state(self) -> None:
        self._check(self.fmu.restore(), "fmi2SetFMUstate")

    def reset(self) -> None:
        """fmi2Reset, so that the instance can run the next scene (its log cleared)."""
        self._check(self.fmu.reset(), "fmi2Reset")

    def close(self) -> None:
        self.fmu.close()
