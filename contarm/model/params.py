"""The arm's parameter record, shared by the numpy twin and the C-core binding.

The fields, their types and defaults are not written here: they are the rows of the C core's
table (``fmu_src/arm/arm_params_table.h``: names and units of docs/model.md, Table I), through the
generated ``arm_params_table`` module. ``ARM_PARAM_ROWS`` also gives each field's unit, range
and description.
"""
from __future__ import annotations

from dataclasses import replace

from .arm_params_table import ARM_FMU_SETTING_ROWS, ARM_PARAM_ROWS, ArmParamsFields
from ..param_rows import ParamRow

__all__ = ["ARM_FMU_SETTING_ROWS", "ARM_PARAM_ROWS", "ArmParams", "ParamRow",
           "KINEMATICS_EXACT", "KINEMATICS_MSF", "LIMIT_CONTINUOUS", "LIMIT_PAPER"]

_ROW = {row.name: row for row in ARM_PARAM_ROWS}

# the enumeration values, by the labels of the table
KINEMATICS_EXACT = _ROW["kinematics"].items.index("exact")
KINEMATICS_MSF = _ROW["kinematics"].items.index("msf")
LIMIT_CONTINUOUS = _ROW["limit_law"].items.index("continuous")
LIMIT_PAPER = _ROW["limit_law"].items.index("paper")


class ArmParams(ArmParamsFields):
    """Frozen record of arm_params: one field per table row, with the C defaults."""

    def with_(self, **changes: object) -> "ArmParams":
        """A copy with some fields changed (raises TypeError on an unknown name)."""
        return replace(self, **changes)  # type: ignore[arg-type]
