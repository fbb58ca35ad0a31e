"""The C core against the independent numpy twin of docs/model.md (contarm.twin):
M, C qdot, G, tau_D, qddot and the energies agree to 1e-10 relative at 1000
states inside and beyond the limits, straight, near-straight and at maximum
bending, in both kinematics modes."""
from __future__ import annotations

import numpy as np
import pytest

from contarm.model import twin
from contarm.model.params import KINEMATICS_MSF, LIMIT_PAPER, ArmParams
from support.states import random_states

TOL = 1e-10

CONFIGS = {
    "exact-water": ArmParams(in_water=True),
    "msf8-water": ArmParams(in_water=True, kinematics=KINEMATICS_MSF),
    "exact-air-paper-law": ArmParams(limit_law=LIMIT_PAPER),
    "msf5-air-sideways-gravity": ArmParams(kinematics=KINEMATICS_MSF, msf_order=5,
                                           g_vec=(3.0, -4.0, -8.0)),
    "exact-water-added-mass": ArmParams(in_water=True, added_mass=True, l_min=-0.02),
}


def rel_err(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / (np.abs(b).max() + 1e-300))


@pytest.mark.parametrize("name", CONFIGS)
def test_terms_agree(core, name):
    p = CONFIGS[name]
    arm = core.Arm(p)
    n = 400 if name in ("exact-water", "msf8-water") else 100  # 1000 states in all
    worst: dict[str, float] = {}
    for q, qdot in random_states(n, seed=11, p=p):
        tau = np.array([25.0, 10.0, 0.0])
        c = arm.terms(q, qdot)
        ref = {
            "M": twin.mass_matrix(p, q), "Cqdot": twin.coriolis(p, q, qdot), "G": twin.G(p, q),
            "tau_D": twin.fluid_force(p, q, qdot),
        }
        for key, value in ref.items():
            if key == "tau_D" and not p.in_water:
                assert np.all(c[key] == 0.0)
                continue
            worst[key] = max(worst.get(key, 0.0), rel_err(c[key], value))
        worst["qddot"] = max(worst.get("qddot", 0.0),
                             rel_err(arm.qddot(q, qdot, tau), twin.qddot(p, q, qdot, tau)))
        e = arm.energy(q, qdot)
        E_kin, E_pot = twin.energy(p, q, qdot)
        worst["E_kin"] = max(worst.get("E_kin", 0.0), abs(e["E_kin"] - E_kin) / (abs(E_kin) + 1e-300))
        worst["E_pot"] = max(worst.get("E_pot", 0.0), abs(e["E_pot"] - E_pot) / (abs(E_pot) + 1e-300))
    assert all(v <= TOL for v in worst.values()), worst


@pytest.mark.parametrize("name", ["exact-water", "msf8-water"])
def test_pose_and_jacobian_agree(core, name):
    p = CONFIGS[name]
    arm = core.Arm(p)
    for q, _ in random_states(60, seed=12, p=p):
        for xi in (0.0, 0.25, 1.0):
            R, pos = arm.pose(q, xi)
            R_ref, pos_ref = twin.pose(p, q, xi)
            assert np.abs(R - R_ref).max() <= 1e-13
            assert np.abs(pos - pos_ref).max() <= 1e-15 + 1e-13 * np.abs(pos_ref).max()
            if xi > 0:
                assert rel_err(arm.body_jacobian(q, xi), twin.body_jacobian(p, q, xi)) <= TOL
        assert arm.shape(q)[:2] == pytest.approx(twin.shape(p, q)[:2], rel=1e-13, abs=1e-15)


def test_mass_matrix_derivative_agrees(core):
    p = CONFIGS["exact-water-added-mass"]
    arm = core.Arm(p)
    for q, _ in random_states(60, seed=13, p=p):
        assert rel_err(arm.terms(q, np.zeros(3), with_dM=True)["dM"],
                       twin.mass_matrix_derivative(p, q)) <= TOL


@pytest.mark.parametrize("order", [1, 2, 3, 8, 13, 16])
def test_msf_orders_agree(core, order):
    p = ArmParams(in_water=True, kinematics=KINEMATICS_MSF, msf_order=order)
    arm = core.Arm(p)
    for q, qdot in random_states(24, seed=14, p=p):
        tau = np.array([25.0, 0.0, 5.0])
        assert rel_err(arm.qddot(q, qdot, tau), twin.qddot(p, q, qdot, tau)) <= TOL
        R, pos = arm.pose(q, 1.0)
        R_ref, pos_ref = twin.pose(p, q, 1.0)
        assert np.abs(R - R_ref).max() <= 1e-12 and np.abs(pos - pos_ref).max() <= 1e-14
