"""States of the arm for the tests of the core and the twins: random states inside and beyond
the limits with the special configurations, the same per section of an N-section chain, and an
elementwise RK4."""
from __future__ import annotations

import numpy as np

from contarm.model.params import ArmParams
from contarm.model.twin import bend_offsets as bend


def random_states(n: int, seed: int = 1, p: ArmParams = ArmParams()) -> list[tuple[np.ndarray, np.ndarray]]:
    """(q, qdot) inside and beyond the limits, plus the configurations where the core
    switches formulas or loses accuracy: exactly straight, near-straight (phi ~ 1e-9, 1e-5)
    and maximum bending (phi >= 3.2)."""
    rng = np.random.default_rng(seed)
    span = p.l_max - p.l_min
    states = []
    for i in range(n):
        kind = i % 6
        qdot = rng.normal(scale=0.3, size=3)
        if kind == 0:      # inside the limits
            q = rng.uniform(p.l_min, p.l_max, size=3)
        elif kind == 1:    # beyond them
            q = rng.uniform(p.l_min - 0.3 * span, p.l_max + 0.3 * span, size=3)
        elif kind == 2:    # exactly straight
            q = np.full(3, rng.uniform(p.l_min, p.l_max))
        elif kind == 3:    # near-straight, phi ~ 1e-9 or 1e-5
            phi = 1e-9 if i % 12 == 3 else 1e-5
            q = np.full(3, rng.uniform(p.l_min, p.l_max)) + bend(p, phi, rng.uniform(-np.pi, np.pi))
        elif kind == 4:    # maximum bending: one actuator at l_max or beyond
            q = np.zeros(3)
            q[rng.integers(3)] = p.l_max * rng.uniform(1.0, 1.05)
        else:              # strongly bent, phi >= 3.2, any plane
            q = np.full(3, 0.015) + bend(p, rng.uniform(3.2, 3.5), rng.uniform(-np.pi, np.pi))
        states.append((q, qdot))
    return states


SIDEWAYS = (3.0, -1.5, -9.0)   # gravity with a component across the base axis


def sections(n: int, p: ArmParams = ArmParams()) -> list[ArmParams]:
    """n sections that differ in every per-section field, tapering towards the tip."""
    return [p.with_(L0=0.15 - 0.015 * j, r=0.009 - 0.0008 * j, m0=0.05 - 0.006 * j,
                    r_h=0.0025 - 0.0002 * j, k1=700.0 + 60 * j, k2=1e6 * (1 + 0.1 * j),
                    K_b=0.1 + 0.02 * j, d=15.0 - j, l_max=0.044 - 0.002 * j)
            for j in range(n)]


def chain_states(ps: list[ArmParams], count: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per section the special states of random_states (inside and beyond the
    limits, straight, near-straight, phi >= 3.2), mixed across sections."""
    per = [random_states(count, seed=seed + 7 * j, p=p) for j, p in enumerate(ps)]
    return [(np.concatenate([s[(i + 2 * j) % count][0] for j, s in enumerate(per)]),
             np.concatenate([s[(i + 2 * j) % count][1] for j, s in enumerate(per)]))
            for i in range(count)]


def rk4(f, q, qdot, h, steps, each):
    """Integrates qddot = f(q, qdot) with an elementwise RK4, calling each(q) after every step
    (scipy's solvers combine stages through BLAS, whose kernels may round
    the components differently and break a symmetry by an ulp on their own)."""
    for _ in range(steps):
        k1q, k1v = qdot, f(q, qdot)
        k2q, k2v = qdot + 0.5 * h * k1v, f(q + 0.5 * h * k1q, qdot + 0.5 * h * k1v)
        k3q, k3v = qdot + 0.5 * h * k2v, f(q + 0.5 * h * k2q, qdot + 0.5 * h * k2v)
        k4q, k4v = qdot + h * k3v, f(q + h * k3q, qdot + h * k3v)
        q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        qdot = qdot + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        each(q)
    return q, qdot
