"""The Python twin of the JointPID FMU behind the ``Unit`` interface (``PythonPIDUnit``), and
its variable table ``PID_VARIABLES`` (value references as the FMU's: laid out from the
generated parameter table by contarm.control.pid_vrs, so that a new parameter moves them as it
moves the FMU's).
"""
from __future__ import annotations

from typing import Any, Sequence

from ..control.pid import N_CHANNELS, JointPID, PIDParams
from ..control.pid_vrs import PID_IO, PID_ME_VARS, pid_value_references
from .units import MasterError, VarInfo

PID_VRS = pid_value_references()          # the FMU's layout, from the generated table
PID_VARIABLES: dict[str, VarInfo] = {}
for _name, _causality, _unit in (*PID_IO, PID_ME_VARS[0]):
    # ydot, the measured rate: an input of the FMU for its continuous law, unused by the
    # sampled one
    for _i in range(N_CHANNELS):
        _n = f"{_name}[{_i + 1}]"
        PID_VARIABLES[_n] = VarInfo(_n, PID_VRS[_n], "Real", _causality, _unit,
                                    _causality == "output")
_R, _Y, _U, _YDOT = ([PID_VRS[f"{n}[{i + 1}]"] for i in range(N_CHANNELS)]
                     for n in ("r", "y", "u", "ydot"))


class PythonPIDUnit:
    """contarm.control.pid.JointPID behind the Unit interface (the FMU's value references)."""

    can_interpolate_inputs = False
    can_get_set_state = True

    def __init__(self, name: str) -> None:
        self.name = name
        self.variables = dict(PID_VARIABLES)
        self.pid = JointPID()
        self._saved: tuple[Any, ...] | None = None
        self._t = 0.0

    def setup(self, start: float, stop: float | None, parameters: dict[str, float | int | bool]
              ) -> None:
        self.pid = JointPID(PIDParams(**parameters))  # type: ignore[arg-type]
        self._t = start

    def exit_init(self) -> None:
        pass

    def set_real(self, vrs: Sequence[int], values: Sequence[float]) -> None:
        r, y = list(self.pid.r), list(self.pid.y)
        for vr, v in zip(vrs, values):
            if vr in _R:
                r[_R.index(vr)] = v
            elif vr in _Y:
                y[_Y.index(vr)] = v
            elif vr in _YDOT:
                pass                    # ydot: the sampled law does not read it
            else:
                raise MasterError(f"{self.name}: value reference {vr} is not an input")
        self.pid.set_inputs(r, y)

    def get_real(self, vrs: Sequence[int]) -> list[float]:
        u = self.pid.outputs()
        vals = {**dict(zip(_R, self.pid.r)), **dict.fromkeys(_YDOT, 0.0),
                **dict(zip(_Y, self.pid.y)), **dict(zip(_U, u))}
        return [vals[vr] for vr in vrs]

    def set_input_derivatives(self, vrs: Sequence[int], values: Sequence[float]) -> None:
        raise MasterError(f"{self.name}: cannot interpolate inputs")

    def do_step(self, t: float, h: float) -> None:
        if abs(t - self._t) > 1e-9 * max(1.0, abs(t)):
            raise MasterError(f"{self.name}: step at t={t}, but the unit is at {self._t}")
        self.pid.do_step(h)
        self._t = t + h

    def save_state(self) -> None:
        p = self.pid
        self._saved = (list(p.r), list(p.y), list(p.integral), list(p.v_prev), list(p.x_filt),
                       p.h_prev, p.started, p.time, self._t)

    def restore_state(self) -> None:
        assert self._saved is not None
        p = self.pid
        r, y, i, v, x, p.h_prev, p.started, p.time, self._t = self._saved
        p.r, p.y, p.integral, p.v_prev, p.x_filt = list(r), list(y), list(i), list(v), list(x)

    def close(self) -> None:
        pass


def pid_unit_table() -> dict[str, VarInfo]:
    """The variables of a Python PID unit: its inputs and outputs, and its parameters (the
    fields of PIDParams; no value reference: they are passed to the constructor)."""
    table = dict(PID_VARIABLES)
    for k, default in PIDParams().__dict__.items():
        table[k] = VarInfo(k, -1, "Boolean" if isinstance(default, bool) else "Real",
                           "parameter", "")
    return table
