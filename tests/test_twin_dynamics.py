"""Dynamics of the numpy twin (docs/model.md sections 3-6) and its scipy simulation helpers."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from contarm.model import twin
from contarm.model.params import KINEMATICS_MSF, LIMIT_PAPER, ArmParams

AIR = ArmParams()
WATER = ArmParams(in_water=True)
WATER_AM = ArmParams(in_water=True, added_mass=True)
MSF_WATER_AM = ArmParams(in_water=True, added_mass=True, kinematics=KINEMATICS_MSF)
ALL = [AIR, WATER, WATER_AM, MSF_WATER_AM, ArmParams(kinematics=KINEMATICS_MSF, msf_order=3),
       ArmParams(g_vec=(3.0, -4.0, 8.0), in_water=True, n_quad=5)]
IDS = ["air", "water", "water_am", "msf_water_am", "msf3", "gvec_nquad5"]

rng = np.random.default_rng(2026)
STATES = [(rng.uniform(-0.01, 0.055, 3), rng.normal(scale=0.3, size=3)) for _ in range(5)]
STATES.append((np.array([0.044, 0.0, 0.0]), np.array([0.2, -0.1, 0.05])))   # phi ~ 3.26
STATES.append((np.array([0.01, 0.01, 0.01]), np.array([0.1, 0.1, 0.1])))    # straight, axial motion


def _power_identity_terms(p: ArmParams, q: np.ndarray, qd: np.ndarray, tau: np.ndarray,
                          h0: float = 1e-3) -> tuple[float, float]:
    """(dE/dt along the flow, qdot^T (tau_e - D_F qdot + tau_D)).

    dE/dt = d(E - P_e)/dt by Richardson-extrapolated central differences (E - P_e is smooth)
    + F(q) . qdot (P_e is piecewise quadratic with kinks at the limits; its integral of F is
    checked in test_elastic_laws).
    """
    y = np.concatenate([q, qd])
    f = np.concatenate([qd, twin.qddot(p, q, qd, tau)])
    smooth = lambda z: sum(twin.energy(p, z[:3], z[3:])) - twin.elastic_energy(p, z[:3])   # noqa: E731
    h = h0 / max(1.0, float(np.abs(f).max()) / 10.0)
    D = lambda h: (smooth(y + h * f) - smooth(y - h * f)) / (2 * h)   # noqa: E731
    dEdt = (4 * D(h / 2) - D(h)) / 3 + float(twin.elastic_force(p, q) @ qd)
    power = float(qd @ (tau - p.d * qd + twin.fluid_force(p, q, qd)))
    return dEdt, power


@pytest.mark.parametrize("p", ALL, ids=IDS)
def test_mass_matrix_symmetric_positive_definite(p: ArmParams) -> None:
    for q, _ in STATES:
        M = twin.mass_matrix(p, q)
        assert np.abs(M - M.T).max() <= 1e-15 * np.abs(M).max()
        eig = np.linalg.eigvalsh(M)
        assert eig.min() > 1e-3 * eig.max() and eig.min() > 1e-4


@pytest.mark.parametrize("p", ALL, ids=IDS)
def test_complex_step_dM_matches_finite_differences(p: ArmParams) -> None:
    h = 1e-6
    for q, _ in STATES[:3] + STATES[5:]:
        dM = twin.mass_matrix_derivative(p, q)
        for k in range(3):
            e = np.zeros(3)
            e[k] = h
            fd = (twin.mass_matrix(p, q + e) - twin.mass_matrix(p, q - e)) / (2 * h)
            assert np.abs(fd - dM[k]).max() < 1e-7 * np.abs(dM).max()
        np.testing.assert_allclose(dM[0] + dM[1] + dM[2],
                                   (twin.mass_matrix(p, q + h) - twin.mass_matrix(p, q - h)) / (2 * h),
                                   atol=1e-7 * np.abs(dM).max())


@pytest.mark.parametrize("p", ALL, ids=IDS)
def test_mdot_minus_2c_skew(p: ArmParams) -> None:
    for q, qd in STATES:
        dM = twin.mass_matrix_derivative(p, q)
        Mdot = np.einsum("kij,k->ij", dM, qd)
        C = twin.coriolis_matrix(p, q, qd)
        N = Mdot - 2 * C
        assert np.abs(N + N.T).max() < 1e-13 * np.abs(Mdot).max()
        # C qdot = Mdot qdot - grad(qdot^T M qdot)/2
        grad = np.array([qd @ dM[k] @ qd for k in range(3)])
        np.testing.assert_allclose(twin.coriolis(p, q, qd), Mdot @ qd - grad / 2,
                                   atol=1e-13 * np.abs(Mdot @ qd).max())


@pytest.mark.parametrize("p", ALL + [AIR.with_(limit_law=LIMIT_PAPER)], ids=IDS + ["paper_law"])
def test_G_is_gradient_of_potential(p: ArmParams) -> None:
    h = 1e-7
    for q, _ in STATES:
        if np.any(np.abs(q - p.l_max) < 2 * h) or np.any(np.abs(q - p.l_min) < 2 * h):
            continue   # a finite difference across a limit kink (or jump) is not a gradient
        g = np.array([(twin.energy(p, q + h * e, np.zeros(3))[1] - twin.energy(p, q - h * e, np.zeros(3))[1])
                      / (2 * h) for e in np.eye(3)])
        np.testing.assert_allclose(twin.G(p, q), g, rtol=1e-6, atol=1e-6 * np.abs(g).max())
    q = np.array([0.02, 0.01, 0.005])
    total = twin.gravity_potential_force(p, q) + twin.bending_force(p, q) + twin.elastic_force(p, q)
    np.testing.assert_array_equal(twin.G(p, q), total)


def test_elastic_laws() -> None:
    p = AIR
    np.testing.assert_allclose(twin.elastic_force(p, [0.01, 0.05, -0.002]),
                               [700 * 0.01, 700 * 0.044 + 1e6 * 0.006, 1e6 * -0.002])
    pp = p.with_(limit_law=LIMIT_PAPER)
    below = twin.elastic_force(pp, [0.044, 0.0, -0.001])
    above = twin.elastic_force(pp, [np.nextafter(0.044, 1.0), 0.0, 0.001])
    assert below[0] == pytest.approx(30.8) and above[0] == pytest.approx(44000.0)
    assert below[2] == pytest.approx(-1000.0) and above[2] == pytest.approx(0.7)
    # P_e integrates F from 0, both laws, also with a nonzero l_min
    for law in (0, LIMIT_PAPER):
        pl = p.with_(limit_law=law, l_min=-0.003)
        for l in (-0.01, -0.001, 0.02, 0.06):
            ref, _ = quad(lambda x: float(twin.elastic_force(pl, [x, 0.0, 0.0])[0]), 0.0, l,
                          points=[pl.l_min, pl.l_max] if l < 0 or l > pl.l_max else None,
                          epsabs=1e-13, epsrel=1e-12, limit=200)
            assert twin.elastic_energy(pl, [l, 0.0, 0.0]) == pytest.approx(ref, rel=1e-10, abs=1e-14)
    assert twin.elastic_energy(p, [0.01, 0.02, 0.03]) == pytest.approx(700 * (1e-4 + 4e-4 + 9e-4) / 2)


@pytest.mark.parametrize("p", ALL + [WATER_AM.with_(limit_law=LIMIT_PAPER)], ids=IDS + ["paper_law"])
def test_power_balance(p: ArmParams) -> None:
    """dE/dt = qdot^T (tau_e - D_F qdot + tau_D) at every state (section 6)."""
    tau = np.array([10.0, -3.0, 25.0])
    for q, qd in STATES:
        dEdt, power = _power_identity_terms(p, q, qd, tau)
        inside = bool(np.all((q > p.l_min) & (q < p.l_max)))
        rel = 1e-9 if inside else 1e-5   # beyond a limit, P_e ~ 1e3 J: rounding of E - P_e
        assert dEdt == pytest.approx(power, rel=rel, abs=rel * float(np.abs(qd) @ np.abs(tau)))


@pytest.mark.parametrize("p", [WATER, WATER_AM, MSF_WATER_AM], ids=["water", "water_am", "msf"])
def test_fluid_dissipative(p: ArmParams) -> None:
    for q, _ in STATES:
        for qd in list(rng.normal(scale=0.5, size=(20, 3))) + [np.zeros(3), np.full(3, 0.3)]:
            tau_D = twin.fluid_force(p, q, qd)
            assert float(qd @ tau_D) <= 0.0
            if np.any(qd):
                assert float(qd @ tau_D) < 0.0
    np.testing.assert_array_equal(twin.fluid_force(AIR, STATES[0][0], STATES[0][1]), np.zeros(3))


def test_fluid_literal_equals_crossflow_form() -> None:
    """Drag + lift (eq. 17-18) equals -rho/2 dA (C_n vn (vx, vy, 0) + C_f U v), plus top plate."""
    p = WATER
    xq, wq = twin._quadrature(p.n_quad)
    for q, qd in STATES:
        s = twin.shape(p, q)[0]
        tau = np.zeros(3)
        for x, w in zip(xq, wq):
            Jv = twin.body_jacobian(p, q, x)[:3]
            v = Jv @ qd
            U, vn = np.linalg.norm(v), math.hypot(v[0], v[1])
            dF = -p.rho_w / 2 * math.pi * p.r * s * (p.C_n * vn * np.array([v[0], v[1], 0.0]) + p.C_f * U * v)
            tau += w * Jv.T @ dF
        Jv1 = twin.body_jacobian(p, q, 1.0)[:3]
        vz = (Jv1 @ qd)[2]
        tau += Jv1.T @ np.array([0.0, 0.0, -p.rho_w / 2 * math.pi * p.r**2 * p.C_top * abs(vz) * vz])
        np.testing.assert_allclose(twin.fluid_force(p, q, qd), tau, rtol=1e-12, atol=1e-14)
    # continuity as the normal velocity vanishes (straight arm, nearly equal rates)
    q0 = np.full(3, 0.01)
    a = twin.fluid_force(p, q0, np.full(3, 0.2))
    b = twin.fluid_force(p, q0, np.full(3, 0.2) + np.array([1e-9, -5e-10, -5e-10]))
    assert np.abs(a - b).max() < 1e-6 * np.abs(a).max()


def test_relabelling_is_a_symmetry_of_the_dynamics() -> None:
    for p in (WATER_AM, MSF_WATER_AM):
        for q, qd in STATES[:3]:
            tau = np.array([5.0, 12.0, -1.0])
            perm = lambda v: np.array([v[2], v[0], v[1]])   # noqa: E731
            np.testing.assert_allclose(twin.qddot(p, perm(q), perm(qd), perm(tau)),
                                       perm(twin.qddot(p, q, qd, tau)), rtol=1e-10, atol=1e-9)
            _, phi, theta = twin.shape(p, q)
            _, phir, thetar = twin.shape(p, perm(q))
            assert phir == pytest.approx(phi, rel=1e-13)
            assert math.remainder(thetar - theta - 2 * math.pi / 3, 2 * math.pi) == pytest.approx(0, abs=1e-12)


def test_equal_forces_keep_phi_zero() -> None:
    y0 = np.array([0.01, 0.01, 0.01, 0.1, 0.1, 0.1])
    t = np.linspace(0.0, 0.3, 31)
    _, Y, _ = twin.simulate(WATER_AM, t, y0, twin.constant_input([20.0, 20.0, 20.0]), rtol=1e-8, atol=1e-10)
    phis = [twin.shape(WATER_AM, y[:3])[1] for y in Y]
    assert max(phis) < 1e-12
    assert Y[-1, 0] > 0.015   # it did move (20 N against 700 N/m)


@pytest.mark.parametrize("p,t_end", [(AIR, 1.0), (AIR.with_(kinematics=KINEMATICS_MSF), 0.3)], ids=["exact", "msf"])
def test_energy_conserved_without_dissipation(p: ArmParams, t_end: float) -> None:
    p = p.with_(d=0.0, l_min=-0.2, l_max=0.2)    # no damping, no fluid, no input, no limit contact
    y0 = np.array([0.02, 0.005, 0.012, 0.0, 0.1, -0.05])
    t = np.linspace(0.0, t_end, 21)
    _, Y, _ = twin.simulate(p, t, y0, twin.constant_input(np.zeros(3)), method="DOP853", rtol=1e-11, atol=1e-13)
    E = np.array([sum(twin.energy(p, y[:3], y[3:])) for y in Y])
    Ek = np.array([twin.energy(p, y[:3], y[3:])[0] for y in Y])
    assert Ek.max() > 0.01 * abs(E[0])        # the energy really moves between K and P
    assert np.abs(E - E[0]).max() < 1e-9 * abs(E[0])


def test_simulate_piecewise_step() -> None:
    p = AIR
    t = np.linspace(0.0, 0.3, 31)
    y0 = np.zeros(6)
    kw = dict(method="BDF", rtol=1e-7, atol=1e-10)
    T, Y, info = twin.simulate_piecewise(p, t, y0, [0.2], [[0.0, 0.0, 0.0], [25.0, 0.0, 0.0]],
                                         dense=True, **kw)
    np.testing.assert_array_equal(T, t)
    assert info["nfev"] > 0
    # the same as two plain runs, restarted at the switch
    t1 = t[t <= 0.2]
    _, Y1, _ = twin.simulate(p, t1, y0, twin.constant_input(np.zeros(3)), **kw)
    t2 = t[t >= 0.2]
    _, Y2, _ = twin.simulate(p, t2, Y1[-1], twin.constant_input([25.0, 0, 0]), **kw)
    np.testing.assert_allclose(Y, np.concatenate([Y1[:-1], Y2]), rtol=0, atol=1e-14)
    # dense output agrees with the sampled one, and the input matters only after 0.2 s
    np.testing.assert_allclose(info["sol"](t).T, Y, atol=1e-9)
    assert Y[20, 0] == pytest.approx(Y[20, 1], abs=1e-12) and Y[-1, 0] - Y[-1, 1] > 0.005
