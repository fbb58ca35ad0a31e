"""One row of a C parameter table (``fmu_src/rows/param_rows.h``), as the generated modules
``contarm/model/arm_params_table.py`` and ``contarm/control/pid_params_table.py`` list them.
Imports nothing of the package (like ``paths``): every layer may use it.

The C tables are the one declaration of every parameter; the build writes these modules from
them, and the records (``ArmParams``, ``PIDParams``), the ctypes mirror of ``arm_params`` and
the tests are made from the rows.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Union

Default = Union[float, int, bool, tuple[float, ...], tuple[int, ...], tuple[bool, ...]]


@dataclass(frozen=True)
class ParamRow:
    name: str               # C field and FMI name; elements "name[k]", k from 1
    ctype: str              # "double" or "int": the field's C element type
    count: int              # elements (1: a scalar)
    kind: str               # "real", "integer", "boolean" or "enumeration"
    default: Default        # a tuple when count > 1
    lo: float | None        # lower bound (None: none); every real is also finite
    lo_inclusive: bool
    hi: float | None        # upper bound (None: none)
    hi_inclusive: bool
    items: tuple[str, ...]  # enumeration: the labels of lo, lo + 1, ...
    unit: str               # "" dimensionless
    quantity: str           # Modelica-style quantity name, "" none
    description: str

    def element_names(self) -> list[str]:
        """The FMI names of the elements: ``name`` or ``name[1]``, ``name[2]``, ..."""
        if self.count == 1:
            return [self.name]
        return [f"{self.name}[{k}]" for k in range(1, self.count + 1)]

    def defaults(self) -> list[float]:
        """The default of each element."""
        d = self.default
        return [float(x) for x in d] if isinstance(d, tuple) else [float(d)]

    @property
    def fmi_type(self) -> str:
        """The FMI 2.0 type of its variable: Real, Integer, Enumeration or Boolean (an
        Enumeration is set and got as an Integer)."""
        return {"real": "Real", "boolean": "Boolean", "enumeration": "Enumeration"}.get(
            self.kind, "Integer")

    def range_text(self) -> str:
        """What the row allows, as the C tables say it (param_rows.c, prow_range_text):
        "> 0", "in 1..16", "in (0, 1)", "0 or 1", "0 (exact) or 1 (msf)"; "" if any value."""
        if self.kind == "boolean":
            return "0 or 1"
        if self.kind == "enumeration":
            first = self.lo or 0.0
            parts = [f"{_shortest(first + k)} ({label})" for k, label in enumerate(self.items)]
            return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " or " + parts[-1]
        lo, hi = self.lo, self.hi
        if lo is not None and hi is not None:
            if self.kind != "real" and self.lo_inclusive and self.hi_inclusive:
                return f"in {_shortest(lo)}..{_shortest(hi)}"
            return (f"in {'[' if self.lo_inclusive else '('}{_shortest(lo)}, "
                    f"{_shortest(hi)}{']' if self.hi_inclusive else ')'}")
        if lo is not None:
            return f"{'>=' if self.lo_inclusive else '>'} {_shortest(lo)}"
        if hi is not None:
            return f"{'<=' if self.hi_inclusive else '<'} {_shortest(hi)}"
        return ""

    def problem(self, value: float) -> str | None:
        """Why the C check (param_rows.c, prow_check) rejects value, or None if it accepts it."""
        if self.kind == "real":
            if not math.isfinite(value):
                return "must be a finite number"
        elif self.kind == "boolean":
            return None if value in (0, 1) else "must be 0 or 1"
        elif not math.isfinite(value) or value != math.floor(value):
            return "must be an integer" if self.kind == "integer" else f"must be {self.range_text()}"
        below = self.lo is not None and not (value >= self.lo if self.lo_inclusive
                                             else value > self.lo)
        above = self.hi is not None and not (value <= self.hi if self.hi_inclusive
                                             else value < self.hi)
        return f"must be {self.range_text()}" if below or above else None


def _shortest(x: float) -> str:
    """The shortest "%g" that reads back as x (param_rows.c, prow_format_real)."""
    for precision in range(1, 18):
        text = f"{x:.{precision}g}"
        if float(text) == x:
            return text
    return repr(x)
