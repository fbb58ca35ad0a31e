"""The C core's N-section arm (fmu_src/arm/chain.h) against the numpy chain twin
(contarm/model/chain_twin.py), two independent implementations of docs/model.md section 10:
every term and the acceleration to 1e-10 relative at 1000 random states for N = 2 and 3, in
both kinematics and both limit laws, inside and beyond the limits, with sideways gravity,
added mass and a tip load."""
from __future__ import annotations

import numpy as np
import pytest

from contarm.model import chain_twin
from contarm.model.params import KINEMATICS_MSF, LIMIT_PAPER, ArmParams
from support.states import SIDEWAYS, chain_states, sections

WATER = ArmParams(in_water=True)
# each N gets 1000 states, spread over these parameter sets
CONFIGS = [
    WATER,
    ArmParams(g_vec=SIDEWAYS, limit_law=LIMIT_PAPER),
    WATER.with_(kinematics=KINEMATICS_MSF, added_mass=True, g_vec=SIDEWAYS),
    ArmParams(kinematics=KINEMATICS_MSF, limit_law=LIMIT_PAPER),
]
# (a low msf order at phi >= 3.2 makes M so ill-conditioned, cond ~ 1e8, that the two
# accelerations differ by cond * round-off while every term still agrees to 1e-14: the
# residual test below is the one that holds there)
STATES_PER_CONFIG = 250
KEYS = ("M", "Cqdot", "G", "tau_D", "tau_tip")


def relative(c: np.ndarray, t: np.ndarray) -> float:
    """|c - t| over the largest entry of t (0 when both vanish, as tau_D in air)."""
    scale = float(np.abs(t).max())
    diff = float(np.abs(c - t).max())
    return diff / scale if scale > 0 else diff


@pytest.mark.parametrize("n", [2, 3])
def test_chain_agrees_with_the_twin(core, n):
    worst: dict[str, float] = {}
    rng = np.random.default_rng(100 + n)
    beyond = 0
    for k, p in enumerate(CONFIGS):
        ps = sections(n, p)
        ch = core.Chain(ps)
        for q, qdot in chain_states(ps, STATES_PER_CONFIG, seed=10 * n + k):
            tau = rng.uniform(0.0, 40.0, 3 * n)
            F = rng.normal(scale=5.0, size=3)
            tw = chain_twin.terms(ps, q, qdot, tau, F)
            c = ch.terms(q, qdot, F)
            errs = {key: relative(c[key], tw[key]) for key in KEYS}
            a = ch.qddot(q, qdot, tau, F)
            errs["qddot"] = relative(a, tw["qddot"])
            b = tw["M"] @ tw["qddot"]
            errs["residual"] = relative(tw["M"] @ a, b)  # the twin's equation at the C qddot
            e = ch.energy(q, qdot)
            errs["E_kin"] = abs(e["E_kin"] - tw["E_kin"]) / tw["E_kin"]
            errs["E_pot"] = abs(e["E_pot"] - tw["E_pot"]) / abs(tw["E_pot"])
            errs["p_tip"] = relative(ch.tip_pose(q)[1], tw["p_tip"])
            for key, v in errs.items():
                worst[key] = max(worst.get(key, 0.0), v)
            limits = np.repeat([[s.l_min, s.l_max] for s in ps], 3, axis=0)
            beyond += bool(np.any((q < limits[:, 0]) | (q > limits[:, 1])))
    assert beyond > 100   # limit contact is among the states
    assert max(worst.values()) <= 1e-10, worst


def test_ill_conditioned_msf_chain_still_solves_the_twin_equation(core):
    """msf order 5 at phi >= 3.2: the C acceleration satisfies the twin's equation to 1e-10."""
    ps = sections(3, ArmParams(kinematics=KINEMATICS_MSF, msf_order=5, limit_law=LIMIT_PAPER))
    ch = core.Chain(ps)
    rng = np.random.default_rng(7)
    conds = []
    for q, qdot in chain_states(ps, 120, seed=33):
        tau, F = rng.uniform(0.0, 40.0, 9), rng.normal(scale=5.0, size=3)
        tw = chain_twin.terms(ps, q, qdot, tau, F)
        conds.append(np.linalg.cond(tw["M"]))
        b = tw["M"] @ tw["qddot"]
        assert relative(tw["M"] @ ch.qddot(q, qdot, tau, F), b) <= 1e-10
    assert max(conds) > 1e7   # the set really is ill-conditioned
