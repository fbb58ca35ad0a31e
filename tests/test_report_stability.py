"""Stability study (docs/report.md): the linearised boundary predicts the nonlinear one."""
from __future__ import annotations

import numpy as np
import pytest

from contarm.studies import reference as R
from contarm.studies import stability as S
from contarm import paths

pytestmark = pytest.mark.skipif(not paths.have_fmus(),
                                reason="FMUs not built")


def test_equilibrium_is_static():
    from contarm.model import core

    q, u = S.equilibrium()
    assert q[0] == pytest.approx(0.031)
    assert np.abs(core.Arm(R.WATER).qddot(q, np.zeros(3), u)).max() < 1e-8
    assert 0 < u[0] < 50


def test_macro_step_map_matches_the_cosimulation():
    """A small deviation from the equilibrium, propagated by Phi and by the sampled loop."""
    q, u = S.equilibrium()
    h = 2e-4
    A, B, B2 = S.arm_linearisation(q, u, h)
    # one arm step from the FMU linearisation against the C core integrated by scipy
    from scipy.integrate import solve_ivp
    from contarm.model import core

    arm = core.Arm(R.WATER)
    dx = np.array([1e-6, -2e-7, 3e-7, 1e-4, 0, -1e-4])
    sol = solve_ivp(lambda t, y: np.concatenate([y[3:], arm.qddot(y[:3], y[3:], u)]),
                    (0, h), np.concatenate([q, np.zeros(3)]) + dx, method="Radau",
                    rtol=1e-12, atol=1e-16)
    x1 = sol.y[:, -1] - np.concatenate([q, np.zeros(3)])
    assert np.abs(A @ dx - x1).max() < 1e-3 * np.abs(x1).max()


def test_linear_boundary_brackets_the_nonlinear_one():
    q, u = S.equilibrium()
    h_lin = S.linear_boundary(q, u, [0], S.LIN_VARIANTS["GS (controller first) = Jacobi"])
    assert 5e-4 < h_lin < 2e-3
    stable = S.probe(1.0 / round(1.0 / (0.85 * h_lin)), {})
    unstable = S.probe(1.0 / round(1.0 / (1.2 * h_lin)), {})
    assert not stable["diverged"] and unstable["diverged"]
