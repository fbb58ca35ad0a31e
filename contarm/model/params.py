"""The arm's parameter record, shared by the numpy twin and the C-core binding.

Field names, units and defaults are those of MODEL.md (Table I and section 9).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

KINEMATICS_EXACT = 0
KINEMATICS_MSF = 1
LIMIT_CONTINUOUS = 0
LIMIT_PAPER = 1


@dataclass(frozen=True)
class ArmParams:
    L0: float = 0.15          # [m] actuator length at q = 0
    r: float = 0.009          # [m] actuator pitch radius
    l_min: float = 0.0        # [m]
    l_max: float = 0.044      # [m]
    m0: float = 0.05          # [kg]
    r_h: float = 0.0025       # [m] actuator bore radius
    k1: float = 700.0         # [N/m]
    k2: float = 1e6           # [N/m]
    K_b: float = 0.1          # [N m/rad]
    d: float = 15.0           # [N s/m]
    rho_w: float = 1000.0     # [kg/m^3]
    g_vec: tuple[float, float, float] = field(default=(0.0, 0.0, -9.81))  # [m/s^2]
    in_water: bool = False
    C_n: float = 1.2
    C_f: float = 0.02
    C_top: float = 1.17
    added_mass: bool = False
    C_a: float = 1.0
    kinematics: int = KINEMATICS_EXACT
    msf_order: int = 8
    limit_law: int = LIMIT_CONTINUOUS
    n_quad: int = 12

    def with_(self, **changes: object) -> "ArmParams":
        """A copy with some fields changed (raises TypeError on an unknown name)."""
        return replace(self, **changes)  # type: ignore[arg-type]
