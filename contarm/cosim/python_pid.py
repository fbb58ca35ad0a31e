"""The Python twin of the JointPID FMU behind the ``Unit`` interface (``PythonPIDUnit``), and
its variable table ``PID_VARIABLES`` (value references as the FMU's).
"""
from __future__ import annotations

from typing import Any, Sequence

from ..control.pid import N_CHANNELS, JointPID, PIDParams
from .units import MasterError, VarInfo

PID_VARIABLES: dict[str, VarInfo] = {}
for _i in range(N_CHANNELS):
    PID_VARIABLES[f"r[{_i + 1}]"] = VarInfo(f"r[{_i + 1}]", 1 + _i, "Real", "input", "m")
    PID_VARIABLES[f"y[{_i + 1}]"] = VarInfo(f"y[{_i + 1}]", 4 + _i, "Real", "input", "m")
    PID_VARIABLES[f"u[{_i + 1}]"] = VarInfo(f"u[{_i + 1}]", 7 + _i, "Real", "output", "N", True)
    # the measured rate: an input of the FMU for its continuous law, unused by the sampled one
    PID_VARIABLES[f"ydot[{_i + 1}]"] = VarInfo(f"ydot[{_i + 1}]", 17 + _i, "Real", "input", "m/s")


class PythonPIDUnit:
    """contarm.control.pid.JointPID behind the Unit interface (value references 1..9 as the FMU)."""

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
            if 1 <= vr <= 3:
                r[vr - 1] = v
            elif 4 <= vr <= 6:
                y[vr - 4] = v
            elif 17 <= vr <= 19:
                pass                    # ydot: the sampled law does not read it
            else:
                raise MasterError(f"{self.name}: value reference {vr} is not an input")
        self.pid.set_inputs(r, y)

    def get_real(self, vrs: Sequence[int]) -> list[float]:
        u = self.pid.outputs()
        vals = {**{1 + i: self.pid.r[i] for i in range(3)}, **{17 + i: 0.0 for i in range(3)},
                **{4 + i: self.pid.y[i] for i in range(3)}, **{7 + i: u[i] for i in range(3)}}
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
