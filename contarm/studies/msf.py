"""Convergence of the modal (msf) kinematics to the exact kinematics, in the C core.

For bending angles phi = 0.5, 1, 2, 3.26 rad (plane theta = 0.7 rad, every actuator 2 cm
out) and msf orders 2, 4, ..., 16: the distance |p_tip(msf, order) - p_tip(exact)| [m] of the
tip positions computed by the C core (contarm.model.core). tests/test_core_physics.py
asserts the convergence; ``python -m contarm report --only msf`` writes the table to
docs/results/msf_convergence.md.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from ..analysis.results import command_line, command_parser, write_results
from ..model import core
from ..model.params import KINEMATICS_MSF, ArmParams
from ..model.twin import bend_offsets

PHIS = (0.5, 1.0, 2.0, 3.26)          # [rad]
ORDERS = tuple(range(2, 17, 2))
THETA = 0.7                           # [rad] bending plane
OFFSET = 0.02                         # [m] common elongation of the three actuators


def tip_errors(phis: Sequence[float] = PHIS, orders: Sequence[int] = ORDERS
               ) -> dict[float, list[float]]:
    """{phi: [tip-position error of each order]} [m], msf against exact kinematics."""
    exact = core.Arm(ArmParams())
    table: dict[float, list[float]] = {}
    for phi in phis:
        q = bend_offsets(ArmParams(), phi, THETA) + OFFSET
        _, p_ref = exact.pose(q, 1.0)
        errs = []
        for n in orders:
            _, p = core.Arm(ArmParams(kinematics=KINEMATICS_MSF, msf_order=n)).pose(q, 1.0)
            errs.append(float(np.linalg.norm(p - p_ref)))
        table[phi] = errs
    return table


def markdown(table: dict[float, list[float]], orders: Sequence[int] = ORDERS) -> str:
    phis = list(table)
    lines = ["Tip-position error |p_tip(msf) - p_tip(exact)| [m] of the C core, bending "
             f"plane theta = {THETA:g} rad, every actuator {OFFSET * 100:g} cm out.", "",
             "| msf order | " + " | ".join(f"phi = {phi:g} rad" for phi in phis) + " |",
             "|---|" + "---|" * len(phis)]
    for i, n in enumerate(orders):
        lines.append(f"| {n} | " + " | ".join(f"{table[phi][i]:.3e}" for phi in phis) + " |")
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    ap = command_parser("msf", __doc__.split("\n\n")[0] + " Writes "
                        "docs/results/msf_convergence.md.", measures=True)
    a = ap.parse_args(argv)
    body = markdown(tip_errors())
    print(body)
    path = write_results("msf_convergence", "Convergence of the msf kinematics", body,
                         command_line("msf", argv), a.results)
    print(f"written: {path}")
    return 0
