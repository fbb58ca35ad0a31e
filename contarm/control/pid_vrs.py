"""The JointPID FMU's value references, laid out from its variable table.

``fmu_src/pid/pid_variables.h`` numbers the FMU's variables consecutively from 1 in table
order: the inputs and outputs ``r``, ``y``, ``u`` (three elements each), then one per element
of the law's parameter rows (``PID_PARAM_ROWS``, generated from the C table), then model
exchange's variables. The Python twin of the FMU (contarm.cosim.master.PythonPIDUnit) takes
its value references from here, so that a new parameter moves them as it moves the FMU's (a
test compares this layout with the built FMU's modelDescription.xml).
"""
from __future__ import annotations

from .pid_params_table import PID_PARAM_ROWS

__all__ = ["N_CHANNELS", "PID_IO", "PID_ME_VARS", "pid_value_references"]

N_CHANNELS = 3

# (name, causality, unit) of the rows before and after the parameters, in the C table's order
PID_IO: tuple[tuple[str, str, str], ...] = (
    ("r", "input", "m"), ("y", "input", "m"), ("u", "output", "N"))
PID_ME_VARS: tuple[tuple[str, str, str], ...] = (
    ("ydot", "input", "m/s"), ("integral", "local", "m.s"), ("x_filt", "local", "m"),
    ("integral_rate", "local", "m"), ("x_filt_rate", "local", "m/s"))


def pid_value_references() -> dict[str, int]:
    """{variable name: value reference} of every JointPID variable ('r[1]', 'Kp', ...)."""
    rows: list[tuple[str, int]] = [(name, N_CHANNELS) for name, _, _ in PID_IO]
    rows += [(row.name, row.count) for row in PID_PARAM_ROWS]
    rows += [(name, N_CHANNELS) for name, _, _ in PID_ME_VARS]
    out: dict[str, int] = {}
    vr = 1
    for name, count in rows:
        for i in range(count):
            out[f"{name}[{i + 1}]" if count > 1 else name] = vr
            vr += 1
    return out
