"""The numpy twin of the N-section arm (docs/model.md section 10, contarm.model.chain_twin):
N = 1 is the one-section twin; for N = 2, 3, 5 the physics of sections 6 and 10 holds; the tip
load F_tip does virtual work through dp_tip/dq and balances the potential forces at rest."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from support.states import random_states
from contarm.model import chain_twin as ct
from contarm.model import twin
from contarm.model.params import KINEMATICS_MSF, LIMIT_PAPER, ArmParams

AIR = ArmParams()
WATER = ArmParams(in_water=True)
WATER_AM = ArmParams(in_water=True, added_mass=True)
SIDEWAYS = (3.0, -4.0, -8.0)
ONE_SECTION = {
    "air": AIR,
    "water": WATER,
    "water-added-mass": WATER_AM,
    "msf8-water-added-mass": WATER_AM.with_(kinematics=KINEMATICS_MSF),
    "msf3-air": AIR.with_(kinematics=KINEMATICS_MSF, msf_order=3),
    "sideways-gravity-water-nquad5": WATER.with_(g_vec=SIDEWAYS, n_quad=5),
    "paper-law-air-lmin": AIR.with_(limit_law=LIMIT_PAPER, l_min=-0.003),
    "paper-law-water-msf-sideways": WATER.with_(limit_law=LIMIT_PAPER, kinematics=KINEMATICS_MSF,
                                                g_vec=SIDEWAYS),
}
NS = [2, 3, 5]
N_STATES = {2: 6, 3: 4, 5: 2}   # numpy is slow: few states for N = 5


def sections(n: int, p: ArmParams = WATER_AM, **changes: object) -> list[ArmParams]:
    """n sections, each with its own per-section values (thinner and lighter towards the tip);
    ``changes`` apply to every section and override these."""
    out = []
    for j in range(n):
        own: dict[str, object] = dict(
            L0=0.15 - 0.015 * j, r=0.009 - 0.0007 * j, m0=0.05 - 0.008 * j,
            r_h=0.0025 - 0.0002 * j, k1=700.0 - 80.0 * j, K_b=0.1 - 0.015 * j, d=15.0 - 2.0 * j,
            l_max=0.044 - 0.004 * j, l_min=-0.001 * j)
        out.append(p.with_(**{**own, **changes}))
    return out


def chain_states(ps: list[ArmParams], n: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """n states of the chain; section j takes the j-th of each run of conftest's kinds
    (inside and beyond the limits, straight, near-straight, maximum and strong bending)."""
    per = [random_states(n * len(ps), seed=seed + j, p=p) for j, p in enumerate(ps)]
    return [(np.concatenate([per[j][i * len(ps) + j][0] for j in range(len(ps))]),
             np.concatenate([per[j][i * len(ps) + j][1] for j in range(len(ps))]))
            for i in range(n)]


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / (np.abs(b).max() + 1e-300))


def cyclic(n: int) -> np.ndarray:
    """Index map of relabelling every section's actuators 1 -> 2 -> 3: q'[3j+i] = q[3j+i-1]."""
    return np.concatenate([3 * j + np.array([2, 0, 1]) for j in range(n)])


# ---------------------------------------------------------------- parameters and N = 1

def test_global_parameters_must_agree() -> None:
    ps = sections(3)
    assert ct.check_arm(ps) == tuple(ps)      # per-section fields may differ
    # every field of ArmParams is either per-section or global
    assert set(ct.PER_SECTION) | set(ct.GLOBAL) == {f.name for f in dataclasses.fields(ArmParams)}
    for name in ct.GLOBAL:
        v = getattr(ps[2], name)
        other = (not v) if isinstance(v, bool) else SIDEWAYS if isinstance(v, tuple) else v + 1
        with pytest.raises(ValueError, match=f"section 3: {name} = "):
            ct.check_arm(ps[:2] + [ps[2].with_(**{name: other})])
    with pytest.raises(ValueError, match="at least one section"):
        ct.check_arm([])
    with pytest.raises(ValueError, match=r"expected \(9,\)"):
        ct.G(ps, np.zeros(6))
    with pytest.raises(ValueError, match="section j = 4"):
        ct.chain_pose(ps, np.zeros(9), 4, 0.5)
    with pytest.raises(ValueError, match="msf_order"):
        ct.G([AIR.with_(kinematics=KINEMATICS_MSF, msf_order=0)], np.zeros(3))


@pytest.mark.parametrize("name", ONE_SECTION)
def test_one_section_is_the_one_section_twin(name: str) -> None:
    """N = 1 is exactly the model of sections 1-6 (docs/model.md section 10): every term."""
    p = ONE_SECTION[name]
    tau = np.array([25.0, -4.0, 7.0])
    F = np.array([0.4, -0.7, 1.5])
    worst: dict[str, float] = {}

    def check(key: str, mine: np.ndarray, ref: np.ndarray) -> None:
        worst[key] = max(worst.get(key, 0.0), rel(mine, ref))

    for q, qd in random_states(36, seed=31, p=p):
        check("M", ct.mass_matrix([p], q), twin.mass_matrix(p, q))
        check("dM", ct.mass_matrix_derivative([p], q), twin.mass_matrix_derivative(p, q))
        check("Cqdot", ct.coriolis([p], q, qd), twin.coriolis(p, q, qd))
        check("G", ct.G([p], q), twin.G(p, q))
        check("qddot", ct.qddot([p], q, qd, tau), twin.qddot(p, q, qd, tau))
        check("E", np.array(ct.energy([p], q, qd)), np.array(twin.energy(p, q, qd)))
        check("p_tip", ct.tip_position([p], q), twin.pose(p, q, 1.0)[1])
        check("pose", np.column_stack(ct.chain_pose([p], q, 1, 0.37)),
              np.column_stack(twin.pose(p, q, 0.37)))
        check("J", ct.body_jacobian([p], q, 1, 0.81), twin.body_jacobian(p, q, 0.81))
        # F_tip against the twin: tau_tip = (dp/dq)^T F with the twin's own dp/dq at xi = 1
        dp_tip = twin._kin(p, q, np.array([1.0])).dpos[0]
        check("dp_tip", ct.tip_jacobian([p], q), dp_tip)
        check("qddot_F", ct.qddot([p], q, qd, tau, F), twin.qddot(p, q, qd, tau + dp_tip.T @ F))
        if p.in_water:
            check("tau_D", ct.fluid_force([p], q, qd), twin.fluid_force(p, q, qd))
        else:
            assert np.all(ct.fluid_force([p], q, qd) == 0.0)
    tol = {"qddot": 1e-12, "qddot_F": 1e-12}   # through the solve with M (condition ~ 1e2)
    bad = {k: v for k, v in worst.items() if v > tol.get(k, 1e-13)}
    assert not bad, (bad, worst)


@pytest.mark.parametrize("n", [2, 3])
def test_terms_are_the_separate_functions(n: int) -> None:
    """terms() (one chain evaluation, for comparing the C core) gives what the functions give."""
    ps = sections(n, g_vec=SIDEWAYS)
    tau = np.tile([5.0, -1.0, 2.0], n)
    F = np.array([0.2, 0.1, -0.4])
    for q, qd in chain_states(ps, 3, seed=37):
        t = ct.terms(ps, q, qd, tau, F)
        E_kin, E_pot = ct.energy(ps, q, qd)
        ref = {"M": ct.mass_matrix(ps, q), "Cqdot": ct.coriolis(ps, q, qd), "G": ct.G(ps, q),
               "tau_D": ct.fluid_force(ps, q, qd), "tau_tip": ct.tip_force(ps, q, F),
               "qddot": ct.qddot(ps, q, qd, tau, F), "E_kin": E_kin, "E_pot": E_pot,
               "p_tip": ct.tip_position(ps, q)}
        assert set(t) == set(ref)
        for key, value in ref.items():
            np.testing.assert_allclose(t[key], value, rtol=1e-14, atol=1e-14 * np.abs(value).max(),
                                       err_msg=key)
    assert np.all(ct.terms(ps, q, qd, tau)["tau_tip"] == 0.0)


# ---------------------------------------------------------------- kinematics of the chain

@pytest.mark.parametrize("kin", [0, KINEMATICS_MSF], ids=["exact", "msf"])
def test_chain_is_the_product_of_section_poses(kin: int) -> None:
    """T_w,j(xi) = T_w,j-1(1) T_j(xi), with T_j the section's own pose (twin.pose)."""
    ps = sections(3, kinematics=kin)
    for q, _ in chain_states(ps, 6, seed=41):
        T = np.eye(4)
        for j, p in enumerate(ps, start=1):
            Rj, pj = twin.pose(p, q[3 * j - 3:3 * j], 0.6)
            R, pw = ct.chain_pose(ps, q, j, 0.6)
            np.testing.assert_allclose(R, T[:3, :3] @ Rj, rtol=0, atol=1e-15)
            np.testing.assert_allclose(pw, T[:3, 3] + T[:3, :3] @ pj, rtol=0, atol=1e-15)
            Rj1, pj1 = twin.pose(p, q[3 * j - 3:3 * j], 1.0)
            T = T @ np.block([[Rj1, pj1[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]])
        np.testing.assert_allclose(ct.tip_position(ps, q), T[:3, 3], rtol=0, atol=1e-15)


@pytest.mark.parametrize("kin", [0, KINEMATICS_MSF], ids=["exact", "msf"])
def test_body_and_tip_jacobians_match_finite_differences(kin: int) -> None:
    """J columns = (R_w^T dp_w/dq_k, vee(R_w^T dR_w/dq_k)) and dp_tip/dq, by central differences;
    J is 0 in the columns of the sections beyond the slice's own."""
    ps = sections(3, kinematics=kin)
    h = 1e-7
    for q, _ in chain_states(ps, 3, seed=43)[:3]:
        for j, xi in ((1, 0.3), (2, 0.9), (3, 0.55)):
            R0, _ = ct.chain_pose(ps, q, j, xi)
            fd = np.zeros((6, 9))
            for k in range(9):
                e = np.zeros(9)
                e[k] = h
                Rp, pp = ct.chain_pose(ps, q + e, j, xi)
                Rm, pm = ct.chain_pose(ps, q - e, j, xi)
                A = R0.T @ (Rp - Rm) / (2 * h)
                fd[:3, k] = R0.T @ (pp - pm) / (2 * h)
                fd[3:, k] = 0.5 * np.array([A[2, 1] - A[1, 2], A[0, 2] - A[2, 0],
                                            A[1, 0] - A[0, 1]])
            J = ct.body_jacobian(ps, q, j, xi)
            np.testing.assert_allclose(J, fd, rtol=0, atol=1e-6 * np.abs(J).max())
            assert np.all(J[:, 3 * j:] == 0.0)
        fd_tip = np.column_stack([(ct.tip_position(ps, q + h * e) - ct.tip_position(ps, q - h * e))
                                  / (2 * h) for e in np.eye(9)])
        Jt = ct.tip_jacobian(ps, q)
        np.testing.assert_allclose(Jt, fd_tip, rtol=0, atol=1e-7 * np.abs(Jt).max())
        if kin == KINEMATICS_MSF:
            continue   # R_w is not orthogonal in msf: R_w J_v = R_w R_w^T dp_w/dq, not dp_w/dq
        # the tip's world velocity from the body Jacobian: R_w J_v(1) qdot
        R1, _ = ct.chain_pose(ps, q, 3, 1.0)
        np.testing.assert_allclose(R1 @ ct.body_jacobian(ps, q, 3, 1.0)[:3], Jt, rtol=0,
                                   atol=1e-14 * np.abs(Jt).max())


# ---------------------------------------------------------------- physics for N = 2, 3, 5

@pytest.mark.parametrize("n", NS)
def test_mass_matrix_spd_and_Mdot_minus_2C_skew(n: int) -> None:
    for kin in (0, KINEMATICS_MSF):
        ps = sections(n, kinematics=kin)
        for q, qd in chain_states(ps, N_STATES[n], seed=51):
            M = ct.mass_matrix(ps, q)
            assert np.abs(M - M.T).max() <= 1e-15 * np.abs(M).max()
            assert np.linalg.eigvalsh(M).min() > 1e-4
            # Mdot by complex step along qdot, independent of dM and the Christoffel symbols
            h = 1e-30
            Mdot = ct.mass_matrix(ps, q + 1j * h * qd).imag / h
            dM = ct.mass_matrix_derivative(ps, q)
            np.testing.assert_allclose(np.einsum("kij,k->ij", dM, qd), Mdot, rtol=0,
                                       atol=1e-13 * np.abs(Mdot).max())
            S = Mdot - 2 * ct.coriolis_matrix(ps, q, qd)
            assert np.abs(S + S.T).max() <= 1e-13 * np.abs(Mdot).max()
            grad = np.array([qd @ dM[k] @ qd for k in range(3 * n)])
            np.testing.assert_allclose(ct.coriolis(ps, q, qd), Mdot @ qd - grad / 2, rtol=0,
                                       atol=1e-13 * np.abs(Mdot @ qd).max())


def test_mass_derivative_matches_finite_differences() -> None:
    ps = sections(2)
    h = 1e-6
    for q, _ in chain_states(ps, 3, seed=53):
        dM = ct.mass_matrix_derivative(ps, q)
        fd = np.array([ct.mass_matrix(ps, q + h * e) - ct.mass_matrix(ps, q - h * e)
                       for e in np.eye(6)]) / (2 * h)
        assert np.abs(fd - dM).max() < 1e-7 * np.abs(dM).max()


@pytest.mark.parametrize("n", NS)
def test_G_is_the_gradient_of_the_potential(n: int) -> None:
    h = 1e-7
    for kin, law, g in ((0, 0, SIDEWAYS), (KINEMATICS_MSF, LIMIT_PAPER, (0.0, 0.0, -9.81))):
        ps = sections(n, kinematics=kin, limit_law=law, g_vec=g)
        lo = np.repeat([p.l_min for p in ps], 3)
        hi = np.repeat([p.l_max for p in ps], 3)
        for q, _ in chain_states(ps, N_STATES[n], seed=57):
            if np.any(np.abs(q - lo) < 2 * h) or np.any(np.abs(q - hi) < 2 * h):
                continue   # a difference across a limit kink (or jump) is not a gradient
            fd = np.array([(ct.energy(ps, q + h * e, 0 * q)[1] - ct.energy(ps, q - h * e, 0 * q)[1])
                           / (2 * h) for e in np.eye(3 * n)])
            np.testing.assert_allclose(ct.G(ps, q), fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max())


@pytest.mark.parametrize("n,t_end", [(2, 0.04), (3, 0.03), (5, 0.006)])
def test_energy_conserved_without_dissipation(n: int, t_end: float) -> None:
    """No damping, fluid, input or limit contact: E = K + P constant to 1e-9 relative."""
    ps = sections(n, p=AIR, d=0.0, l_min=-0.2, l_max=0.2)
    rng = np.random.default_rng(61)
    y0 = np.concatenate([rng.uniform(0.0, 0.03, 3 * n), rng.normal(scale=0.1, size=3 * n)])
    _, Y, _ = ct.simulate(ps, np.linspace(0.0, t_end, 11), y0, lambda t: np.zeros(3 * n),
                          method="DOP853", rtol=1e-10, atol=1e-13)
    E = np.array([ct.energy(ps, y[:3 * n], y[3 * n:]) for y in Y])
    assert np.ptp(E[:, 0]) > 0.01 * abs(E[0].sum())     # energy moves between K and P
    assert np.ptp(E.sum(axis=1)) <= 1e-9 * abs(E[0].sum())
    assert np.abs(Y[:, :3 * n]).max() < 0.2            # no limit contact


def _power(ps: list[ArmParams], y: np.ndarray, tau: np.ndarray, F: np.ndarray) -> float:
    """qdot^T (tau_e + tau_tip - D_F qdot + tau_D)."""
    K = y.size // 2
    q, qd = y[:K], y[K:]
    d = np.repeat([p.d for p in ps], 3)
    return float(qd @ (tau + ct.tip_force(ps, q, F) - d * qd + ct.fluid_force(ps, q, qd)))


@pytest.mark.parametrize("n", NS)
def test_power_balance_in_water(n: int) -> None:
    """dE/dt = qdot^T (tau_e + tau_tip - D_F qdot + tau_D) at every state (sections 6, 10),
    both kinematics, the paper's limit law, sideways gravity; and qdot^T tau_D < 0."""
    tau = np.tile([10.0, -3.0, 25.0], n)
    F = np.array([1.0, -2.0, 0.5])
    for kin in (0, KINEMATICS_MSF):
        ps = sections(n, limit_law=LIMIT_PAPER, g_vec=SIDEWAYS, kinematics=kin)
        for q, qd in chain_states(ps, N_STATES[n], seed=63):
            _check_power(ps, q, qd, tau, F)


def _check_power(ps: list[ArmParams], q: np.ndarray, qd: np.ndarray, tau: np.ndarray,
                 F: np.ndarray) -> None:
    """dE/dt by Richardson-extrapolated central differences along the flow against the power;
    E - P_e is smooth (P_e has kinks at the limits), F(q) . qdot is added exactly."""
    n = len(ps)
    y = np.concatenate([q, qd])
    f = np.concatenate([qd, ct.qddot(ps, q, qd, tau, F)])
    h0 = 1e-3 / max(1.0, float(np.abs(f).max()) / 10.0)
    smooth = lambda z: sum(ct.energy(ps, z[:3 * n], z[3 * n:])) - sum(   # noqa: E731
        twin.elastic_energy(p, z[3 * j:3 * j + 3]) for j, p in enumerate(ps))
    D = lambda h: (smooth(y + h * f) - smooth(y - h * f)) / (2 * h)   # noqa: E731
    elastic = sum(float(twin.elastic_force(p, q[3 * j:3 * j + 3]) @ qd[3 * j:3 * j + 3])
                  for j, p in enumerate(ps))
    dEdt = (4 * D(h0 / 2) - D(h0)) / 3 + elastic
    inside = all(np.all((q[3 * j:3 * j + 3] > p.l_min) & (q[3 * j:3 * j + 3] < p.l_max))
                 for j, p in enumerate(ps))
    tol = 1e-8 if inside else 1e-5   # beyond a limit P_e ~ 1e3 J: rounding of E - P_e
    assert dEdt == pytest.approx(_power(ps, y, tau, F), rel=tol,
                                 abs=tol * float(np.abs(qd) @ np.abs(tau)))
    assert float(qd @ ct.fluid_force(ps, q, qd)) < 0.0


def test_fluid_force_on_every_slice_and_the_last_plate() -> None:
    """tau_D = sum_j integral J_v^T dF over section j's slices (cross-flow form of docs/model.md
    section 5 with r_j, s_j and the slice's chain body velocity) + J_v(1)^T F_top of section N
    only, rebuilt from body_jacobian."""
    ps = sections(3)
    xq, wq = twin._quadrature(ps[0].n_quad)
    p = ps[0]
    for q, qd in chain_states(ps, 3, seed=59):
        tau = np.zeros(9)
        for j, (pj, (s, _, _)) in enumerate(zip(ps, ct.section_shapes(ps, q)), start=1):
            for x, w in zip(xq, wq):
                Jv = ct.body_jacobian(ps, q, j, x)[:3]
                v = Jv @ qd
                U, vn = np.linalg.norm(v), math.hypot(v[0], v[1])
                dF = -p.rho_w / 2 * math.pi * pj.r * s * (p.C_n * vn * np.array([v[0], v[1], 0.0])
                                                          + p.C_f * U * v)
                tau += w * Jv.T @ dF
        Jv1 = ct.body_jacobian(ps, q, 3, 1.0)[:3]
        vz = (Jv1 @ qd)[2]
        F_top = -p.rho_w / 2 * math.pi * ps[2].r**2 * p.C_top * abs(vz) * vz
        tau += Jv1.T @ np.array([0.0, 0.0, F_top])
        np.testing.assert_allclose(ct.fluid_force(ps, q, qd), tau, rtol=1e-12, atol=1e-14)


def test_energy_balance_along_a_driven_run_in_water() -> None:
    """E(t) - E(0) = integral of qdot^T (tau_e + tau_tip - D_F qdot + tau_D) dt, N = 2 (limits
    widened: a stiff limit contact would only slow the explicit integrator down)."""
    ps = sections(2, l_min=-0.1, l_max=0.1)
    tau_fn = lambda t: np.array([12.0, 2.0 * math.sin(30 * t), 0.0, 0.0, 5.0, 5.0])   # noqa: E731
    F = np.array([0.3, 0.0, -0.5])
    f = ct.rhs(ps, tau_fn, lambda t: F)

    def g(t: float, z: np.ndarray) -> np.ndarray:
        return np.append(f(t, z[:-1]), _power(ps, z[:-1], np.asarray(tau_fn(t)), F))

    sol = solve_ivp(g, (0.0, 0.02), np.zeros(13), method="DOP853", rtol=1e-9, atol=1e-13,
                    t_eval=np.linspace(0.0, 0.02, 5))
    assert sol.success
    E = np.array([sum(ct.energy(ps, z[:6], z[6:12])) for z in sol.y.T])
    work = sol.y[12]
    assert np.abs(work).max() > 1e-3
    assert np.abs(E - E[0] - work).max() <= 1e-8 * np.abs(work).max()


@pytest.mark.parametrize("n,steps", [(2, 50), (3, 50), (5, 25)])
def test_equal_forces_keep_every_section_straight(n: int, steps: int) -> None:
    """g along z, equal forces within each section: every phi_j stays 0.

    Integrated by an elementwise RK4 (scipy's solvers combine stages through BLAS, which may
    round the three components of a section differently on its own). Still not exactly 0.0:
    the bending entries of M carry the rounding of 1/(3 r) and 1/(sqrt(3) r), and LAPACK's LU
    (condition of M ~ 1e3) mixes the three components, so qddot differs between the actuators
    of a section by ~1e-15 relative. Measured: phi_j <= 4.1e-15; the bound is 2e-14, against
    the phi of order 1e-2 that a wrong coupling gives in one step.
    """
    ps = sections(n, l_min=-0.1, l_max=0.1)
    y0 = np.concatenate([np.repeat(np.linspace(0.01, 0.02, n), 3),
                         np.repeat(np.linspace(0.1, -0.1, n), 3)])
    f = ct.rhs(ps, lambda t: np.repeat(np.linspace(20.0, 5.0, n), 3))
    h, y, phi_max = 2e-4, y0, 0.0
    for _ in range(steps):
        k = [f(0.0, y)]
        for c in (0.5, 0.5, 1.0):
            k.append(f(0.0, y + c * h * k[-1]))
        y = y + h / 6 * (k[0] + 2 * k[1] + 2 * k[2] + k[3])
        phi_max = max([phi_max] + [s[1] for s in ct.section_shapes(ps, y[:3 * n])])
    assert phi_max <= 2e-14
    assert np.abs(y - y0)[3 * n:].max() > 0.1   # it moved


@pytest.mark.parametrize("n", NS)
def test_relabelling_rotates_every_theta(n: int) -> None:
    """Actuator i of every section moved to slot i+1 (g along z): theta_j + 2 pi/3, phi_j and
    s_j kept, and the dynamics permutes alike."""
    perm = cyclic(n)
    for kin in (0, KINEMATICS_MSF):
        ps = sections(n, kinematics=kin)
        tau = np.tile([25.0, 3.0, 0.0], n)
        for q, qd in chain_states(ps, N_STATES[n], seed=67):
            for (s, phi, theta), (s2, phi2, theta2) in zip(ct.section_shapes(ps, q),
                                                            ct.section_shapes(ps, q[perm])):
                assert s2 == pytest.approx(s, rel=1e-14) and phi2 == pytest.approx(phi, rel=1e-12)
                if phi > 1e-6:
                    dtheta = math.remainder(theta2 - theta - 2 * math.pi / 3, 2 * math.pi)
                    assert abs(dtheta) < 1e-12 + 1e-15 / phi   # theta carries round-off / phi
            a1 = ct.qddot(ps, q, qd, tau)[perm]
            a2 = ct.qddot(ps, q[perm], qd[perm], tau[perm])
            assert rel(a2, a1) <= 1e-9


# ---------------------------------------------------------------- a stiff base section

@pytest.mark.parametrize("n", NS)
def test_held_base_leaves_an_arm_mounted_on_its_tip(n: int) -> None:
    """Base section held straight at q_1 = 0, qdot_1 = 0: its tip frame is a translation by
    L0_1 along z, and the distal rows of M qddot = b (with qddot_1 = 0) are the equation of
    motion of the (N-1)-section arm (sideways gravity, water, added mass, tip load)."""
    ps = sections(n, g_vec=SIDEWAYS)
    R, p = ct.chain_pose(ps, np.zeros(3 * n), 1, 1.0)
    assert np.array_equal(R, np.eye(3)) and np.array_equal(p, [0.0, 0.0, ps[0].L0])
    tau = np.tile([4.0, -2.0, 9.0], n)
    F = np.array([0.5, 1.0, -0.3])
    for q, qd in chain_states(ps[1:], N_STATES[n], seed=71):
        full_q, full_qd = np.concatenate([np.zeros(3), q]), np.concatenate([np.zeros(3), qd])
        M = ct.mass_matrix(ps, full_q)[3:, 3:]
        b = ct.generalized_force(ps, full_q, full_qd, tau, F)[3:]
        np.testing.assert_allclose(M, ct.mass_matrix(ps[1:], q), rtol=1e-13, atol=0)
        # the mount lifts the distal sections by o = (0, 0, L0_1): P_gb,j gains
        # m_eff,j(q_j) (-g . o), whose gradient is d m_eff,j/dl (-g . o) in section j's entries
        lift = -float(np.dot(ps[0].g_vec, [0.0, 0.0, ps[0].L0]))
        dm_eff = np.repeat([p.rho_w * math.pi * (p.r_h**2 - p.r**2 / 3) for p in ps[1:]], 3)
        b_ref = ct.generalized_force(ps[1:], q, qd, tau[3:], F) - dm_eff * lift
        assert rel(b, b_ref) <= 1e-12
        # the distal qddot: the free (N-1)-section arm's, plus the lift's force
        a_mounted = ct.qddot(ps[1:], q, qd, tau[3:], F) - np.linalg.solve(M, dm_eff * lift)
        assert rel(np.linalg.solve(M, b), a_mounted) <= 1e-11


def test_very_stiff_base_section_behaves_as_a_fixed_mount() -> None:
    """k1, K_b of the base large (and d_1, so that it is overdamped): the distal section of a
    2-section arm follows the 1-section arm mounted at (0, 0, L0_1), whose lift adds the
    constant force -d m_eff/dl (-g . o) (see the test above); the difference is the base's
    quasi-static deflection, which falls like 1/k1."""
    ps = sections(2, l_min=-0.1, l_max=0.1)
    tip = ps[1]
    lift = -float(np.dot(ps[0].g_vec, [0.0, 0.0, ps[0].L0]))
    dm_eff = tip.rho_w * math.pi * (tip.r_h**2 - tip.r**2 / 3)
    y_ref = np.array([0.02, 0.005, 0.01, 0.1, -0.2, 0.0])
    tau2 = np.array([15.0, 0.0, 5.0])
    t = np.linspace(0.0, 0.005, 3)
    _, Y1, _ = ct.simulate([tip], t, y_ref, lambda s: tau2 - dm_eff * lift, rtol=1e-7, atol=1e-12)
    y0 = np.concatenate([np.zeros(3), y_ref[:3], np.zeros(3), y_ref[3:]])
    errs = []
    for k in (1e9, 1e10):
        base = ps[0].with_(k1=k, k2=k, K_b=k * 1e-4, d=k * 1e-4)
        _, Y2, _ = ct.simulate([base, tip], t, y0, lambda s: np.concatenate([np.zeros(3), tau2]),
                               rtol=1e-7, atol=1e-12)
        errs.append(np.abs(Y2[:, 3:6] - Y1[:, :3]).max() / np.abs(Y1[:, :3]).max())
        assert np.abs(Y2[:, :3]).max() < 10.0 / k              # the base hardly moves
    assert errs[1] < 3e-7                                       # measured 1.0e-7 (1e-6 at 1e9)
    assert 0.05 < errs[1] / errs[0] < 0.2                       # like 1/k1


# ---------------------------------------------------------------- external load at the tip

@pytest.mark.parametrize("n", NS)
def test_tip_load_does_virtual_work(n: int) -> None:
    """tau_tip . dq = F_tip . dp_tip for a small dq (central, O(dq^3)), and qddot adds
    M^-1 tau_tip."""
    ps = sections(n, g_vec=SIDEWAYS)
    rng = np.random.default_rng(73)
    F = np.array([1.5, -0.4, 2.0])
    tau = np.tile([3.0, 0.0, 1.0], n)
    for q, qd in chain_states(ps, N_STATES[n], seed=73):
        dq = 1e-6 * rng.normal(size=3 * n)   # truncation ~ (dq/r)^2 ~ 1e-8, rounding ~ 1e-11
        dp = ct.tip_position(ps, q + dq) - ct.tip_position(ps, q - dq)
        work = float(F @ dp) / 2
        tau_tip = ct.tip_force(ps, q, F)
        scale = float(np.linalg.norm(tau_tip) * np.linalg.norm(dq))
        assert abs(float(tau_tip @ dq) - work) <= 1e-7 * scale
        b0 = ct.generalized_force(ps, q, qd, tau)
        bF = ct.generalized_force(ps, q, qd, tau, F)
        np.testing.assert_allclose(bF - b0, ct.tip_force(ps, q, F), rtol=0,
                                   atol=1e-13 * np.abs(b0).max())
        np.testing.assert_allclose(ct.qddot(ps, q, qd, tau, np.zeros(3)), ct.qddot(ps, q, qd, tau),
                                   rtol=0, atol=0)


def _hanging_extensions(ps: list[ArmParams], F: float) -> np.ndarray:
    """Rest extensions e_k of a straight arm hanging along g = (0, 0, g) with a tip payload F
    [N] along g, from the statics of each section: each actuator of section k carries a third
    of the payload and of the weight below section k's base, plus the water term of its own
    mass: 3 k1_k e_k = F + g (m_k/2 + sum_{j>k} m_j + 3 rho_w pi r_h,k^2 H_k), with
    m_j = m0_j + rho_w pi r_h,j^2 (3 L0_j + 3 e_j) and H_k the height of section k's centre
    (docs/model.md section 4); solved by fixed point."""
    g = ps[0].g_vec[2]
    e = np.zeros(len(ps))
    for _ in range(60):
        m = np.array([p.m0 + p.rho_w * math.pi * p.r_h**2 * 3 * (p.L0 + ek)
                      for p, ek in zip(ps, e)])
        s = np.array([p.L0 for p in ps]) + e
        H = np.concatenate([[0.0], np.cumsum(s)[:-1]]) + s / 2
        e = np.array([(F + g * (m[k] / 2 + m[k + 1:].sum()
                                + 3 * p.rho_w * math.pi * p.r_h**2 * H[k])) / (3 * p.k1)
                      for k, p in enumerate(ps)])
    return np.repeat(e, 3)


@pytest.mark.parametrize("n", NS)
def test_hanging_payload_statics(n: int) -> None:
    """The analytic rest state of a hanging straight arm with a payload: G(q*) = tau_tip(q*)."""
    ps = sections(n, p=AIR, g_vec=(0.0, 0.0, 9.81))
    F = 0.2 * 9.81
    q = _hanging_extensions(ps, F)
    tau_tip = ct.tip_force(ps, q, [0.0, 0.0, F])
    np.testing.assert_allclose(tau_tip, F / 3, rtol=1e-14)
    np.testing.assert_allclose(ct.G(ps, q), tau_tip, rtol=0, atol=1e-12 * F)


def test_hanging_payload_comes_to_rest_at_the_statics() -> None:
    """Damped simulation of the hanging 2-section arm from q = 0 with the payload: at rest it
    is at the analytic extensions, and G(q*) = tau_tip(q*) to 1e-8 (d = 5 N s/m: the slowest
    elongation mode then decays at ~96 1/s; limits widened to keep the start off a kink)."""
    ps = sections(2, p=AIR, g_vec=(0.0, 0.0, 9.81), d=5.0, l_min=-0.1, l_max=0.1)
    F = 0.2 * 9.81
    _, Y, _ = ct.simulate(ps, [0.0, 0.3], np.zeros(12), lambda t: np.zeros(6),
                          lambda t: np.array([0.0, 0.0, F]), method="BDF", rtol=1e-8, atol=1e-13)
    q, qd = Y[-1, :6], Y[-1, 6:]
    assert np.abs(qd).max() < 1e-9
    np.testing.assert_allclose(q, _hanging_extensions(ps, F), rtol=1e-9, atol=0)
    tau_tip = ct.tip_force(ps, q, [0.0, 0.0, F])
    np.testing.assert_allclose(ct.G(ps, q), tau_tip, rtol=0, atol=1e-8 * np.abs(tau_tip).max())
