"""Physics of the C core on its own: docs/model.md section 6's properties, exact
derivatives against finite differences, limits of the parameter space."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contarm.model.params import KINEMATICS_MSF, ArmParams
from support.states import bend, random_states, rk4

WATER = ArmParams(in_water=True)
MODES = [ArmParams(), ArmParams(kinematics=KINEMATICS_MSF), WATER.with_(added_mass=True)]
MODE_IDS = ["exact", "msf8", "water-added-mass"]


def vee(W: np.ndarray) -> np.ndarray:
    return 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])


def test_defaults_are_table_I(core):
    p = core.default_params()
    assert p == ArmParams()
    assert (p.L0, p.r, p.l_min, p.l_max, p.m0, p.k1, p.k2, p.K_b, p.d, p.rho_w) == (
        0.15, 0.009, 0.0, 0.044, 0.05, 700.0, 1e6, 0.1, 15.0, 1000.0)
    assert p.g_vec == (0.0, 0.0, -9.81)


INVALID = [
    ("L0", dict(L0=0.0)), ("L0", dict(L0=-0.1)), ("r", dict(r=-0.009)), ("r", dict(r=0.0)),
    ("m0", dict(m0=0.0)), ("r_h", dict(r_h=-1e-3)), ("l_min", dict(l_min=0.05)),
    ("l_min", dict(l_min=0.044)), ("l_min", dict(l_min=-0.2)), ("k1", dict(k1=-1.0)),
    ("k2", dict(k2=-1.0)), ("K_b", dict(K_b=-0.1)), ("d", dict(d=-15.0)),
    ("rho_w", dict(rho_w=-1.0)), ("C_n", dict(C_n=-1.0)), ("C_top", dict(C_top=-1.0)),
    ("msf_order", dict(msf_order=0)), ("msf_order", dict(msf_order=17)),
    ("n_quad", dict(n_quad=3)), ("n_quad", dict(n_quad=65)),
    ("kinematics", dict(kinematics=2)), ("limit_law", dict(limit_law=-1)),
    ("g_vec[2]", dict(g_vec=(0.0, math.nan, -9.81))), ("L0", dict(L0=math.inf)),
    ("k2", dict(k2=math.nan)), ("l_max", dict(l_max=math.nan)),
]


@pytest.mark.parametrize("name,change", INVALID, ids=[f"{n}={list(c.values())[0]}" for n, c in INVALID])
def test_invalid_parameter_is_named(core, name, change):
    with pytest.raises(core.ParameterError) as err:
        core.Arm(ArmParams().with_(**change))
    assert f"{name} = " in str(err.value)


def test_every_problem_is_reported(core):
    count, msg = core.validate(ArmParams(L0=-1.0, r=-1.0, n_quad=0))
    assert count == 3 and all(f"{n} = " in msg for n in ("L0", "r", "n_quad"))


@pytest.mark.parametrize("n", [4, 8, 12, 16, 24, 32, 64])
def test_quadrature_node_counts_accepted(core, n):
    core.Arm(ArmParams(n_quad=n))


def test_quadrature_converged_at_default(core):
    """n_quad = 12 integrates M, G and tau_D to 1e-12 relative even at phi > 3.2."""
    fine = core.Arm(WATER.with_(n_quad=48))
    default = core.Arm(WATER)
    for q, qdot in random_states(60, seed=7):
        a, b = default.terms(q, qdot), fine.terms(q, qdot)
        for key in ("M", "Cqdot", "G", "tau_D"):
            scale = np.abs(b[key]).max() + 1e-300
            assert np.abs(a[key] - b[key]).max() <= 1e-12 * scale, (key, q)


@pytest.mark.parametrize("p", MODES, ids=MODE_IDS)
def test_jacobian_and_mass_derivative_match_finite_differences(core, p):
    arm = core.Arm(p)
    h = 1e-6
    for q, _ in random_states(18, seed=3):
        for xi in (0.3, 1.0):
            J = arm.body_jacobian(q, xi)
            R, _ = arm.pose(q, xi)
            J_fd = np.zeros((6, 3))
            for k in range(3):
                e = np.eye(3)[k] * h
                Rp, pp = arm.pose(q + e, xi)
                Rm, pm = arm.pose(q - e, xi)
                J_fd[:3, k] = R.T @ (pp - pm) / (2 * h)
                J_fd[3:, k] = vee(R.T @ (Rp - Rm) / (2 * h))
            assert np.abs(J - J_fd).max() <= 1e-6 * np.abs(J).max()
        dM = arm.terms(q, np.zeros(3), with_dM=True)["dM"]
        for k in range(3):
            e = np.eye(3)[k] * h
            fd = (arm.terms(q + e, np.zeros(3))["M"] - arm.terms(q - e, np.zeros(3))["M"]) / (2 * h)
            assert np.abs(dM[k] - fd).max() <= 1e-6 * np.abs(dM).max()


@pytest.mark.parametrize("p", MODES, ids=MODE_IDS)
def test_G_is_the_gradient_of_the_potential(core, p):
    """Away from the kinks of the limit law, G = grad E_pot."""
    p = p.with_(l_min=-0.1, l_max=0.1)
    arm = core.Arm(p)
    h = 1e-7
    for q, _ in random_states(18, seed=4):
        G = arm.terms(q, np.zeros(3))["G"]
        fd = np.array([(arm.energy(q + h * e, np.zeros(3))["E_pot"]
                        - arm.energy(q - h * e, np.zeros(3))["E_pot"]) / (2 * h) for e in np.eye(3)])
        assert np.abs(G - fd).max() <= 1e-6 * np.abs(G).max()


@pytest.mark.parametrize("p", MODES, ids=MODE_IDS)
def test_mass_matrix_spd_and_Mdot_minus_2C_skew(core, p):
    arm = core.Arm(p)
    for q, qdot in random_states(120, seed=5):
        t = arm.terms(q, qdot, with_dM=True)
        M = t["M"]
        assert np.allclose(M, M.T, rtol=0, atol=1e-15 * np.abs(M).max())
        assert np.linalg.eigvalsh(M).min() > 0
        Mdot = np.einsum("kij,k->ij", t["dM"], qdot)
        N = Mdot - 2 * t["C"]
        assert np.abs(N + N.T).max() <= 1e-12 * np.abs(Mdot).max() + 1e-300
        assert np.allclose(t["Cqdot"], t["C"] @ qdot, rtol=1e-13, atol=1e-15)


def test_mass_eigenvalues_of_the_straight_arm(core):
    """Straight arm: the elongation mode (1,1,1)/sqrt(3) has v_z = xi sdot, so its
    eigenvalue is m/9 exactly (6.5e-3 kg; docs/model.md section 7 says "about 3e-3",
    half of it -- see docs/choices.md, B1); the two bending modes are equal, about 0.55 kg."""
    p = ArmParams()
    M = core.Arm(p).terms(np.zeros(3), np.zeros(3))["M"]
    ev, vec = np.linalg.eigh(M)
    m = p.m0 + p.rho_w * math.pi * p.r_h**2 * 3 * p.L0
    assert ev[0] == pytest.approx(m / 9, rel=1e-12)
    assert abs(abs(vec[:, 0] @ np.ones(3)) / math.sqrt(3) - 1) < 1e-12
    assert ev[1] == pytest.approx(ev[2], rel=1e-12) and 0.3 < ev[1] < 0.7


@pytest.mark.parametrize("p", MODES, ids=MODE_IDS)
def test_fast_qddot_solves_the_full_equation_of_motion(core, p):
    """arm_qddot (generated planar kernel, turned by theta) against the terms of
    arm_eval_terms (jets with full Hessians, no turning): two computations."""
    arm = core.Arm(p)
    for q, qdot in random_states(200, seed=9):
        tau = np.array([25.0, 0.0, 7.0])
        t = arm.terms(q, qdot)
        qdd = arm.qddot(q, qdot, tau)
        forces = [tau, t["tau_D"], -t["Cqdot"], -t["D_qdot"], -t["G"], -t["M"] @ qdd]
        scale = max(np.abs(f).max() for f in forces)
        assert np.abs(sum(forces)).max() <= 1e-12 * scale


def test_fluid_forces_dissipate(core):
    arm = core.Arm(WATER.with_(added_mass=True))
    for q, qdot in random_states(300, seed=6):
        tau = arm.terms(q, qdot)["tau_D"]
        assert qdot @ tau <= 0.0
    assert np.all(core.Arm(ArmParams()).terms(np.full(3, 0.01), np.ones(3))["tau_D"] == 0.0)


def simulate(arm, q0, qdot0, tau_e, t_end, rtol=1e-12, with_work=False):
    """Integrate the C core with scipy; optionally the input and dissipated work."""
    def f(t, y):
        q, qdot = y[:3], y[3:6]
        tau = np.asarray(tau_e(t) if callable(tau_e) else tau_e, dtype=float)
        qdd = arm.qddot(q, qdot, tau)
        out = [qdot, qdd]
        if with_work:
            terms = arm.terms(q, qdot)
            out.append([qdot @ (tau - terms["D_qdot"] + terms["tau_D"])])
        return np.concatenate(out)
    y0 = np.concatenate([q0, qdot0, [0.0] if with_work else []])
    return solve_ivp(f, (0.0, t_end), y0, method="DOP853", rtol=rtol, atol=1e-14, dense_output=True)


def test_energy_conserved_without_dissipation(core):
    """No damping, fluid, input or limit contact: E constant to 1e-9 over 2 s."""
    p = ArmParams(d=0.0, l_min=-0.1, l_max=0.1)
    arm = core.Arm(p)
    q0, qdot0 = np.array([0.02, -0.01, 0.005]), np.array([0.05, 0.0, -0.08])
    sol = simulate(arm, q0, qdot0, np.zeros(3), 2.0)
    assert sol.success
    E = np.array([sum(arm.energy(y[:3], y[3:])[k] for k in ("E_kin", "E_pot")) for y in sol.y.T])
    kin = np.array([arm.energy(y[:3], y[3:])["E_kin"] for y in sol.y.T])
    assert kin.max() > 1e-3                      # it really moves
    assert np.ptp(E) <= 1e-9 * abs(E[0])
    assert np.all(np.abs(sol.y[:3]) < 0.1)       # no limit contact


def test_energy_balance_with_damping_fluid_and_input(core):
    """dE/dt = qdot^T (tau_e - D_F qdot + tau_D), integrated along a trajectory."""
    p = WATER.with_(added_mass=True, l_min=-0.1, l_max=0.1)
    arm = core.Arm(p)
    tau = lambda t: np.array([25.0, 5.0 * math.sin(20 * t), 0.0])
    sol = simulate(arm, np.zeros(3), np.zeros(3), tau, 0.5, rtol=1e-11, with_work=True)
    assert sol.success
    E = np.array([sum(arm.energy(y[:3], y[3:6])[k] for k in ("E_kin", "E_pot")) for y in sol.y.T])
    work = sol.y[6]
    assert np.abs(E - E[0] - work).max() <= 1e-8 * np.abs(work).max()
    assert np.abs(work).max() > 1e-2


def test_equal_forces_keep_the_arm_straight(core):
    """phi stays exactly 0. Integrated with an elementwise RK4: scipy's solvers
    combine stages through BLAS, whose kernels may round the three components
    differently and so break the symmetry by an ulp on their own."""
    arm = core.Arm(WATER)
    tau = np.array([20.0, 20.0, 20.0])
    phi_max, l_max = 0.0, 0.0

    def each(q):
        nonlocal phi_max, l_max
        phi_max = max(phi_max, arm.shape(q)[1])
        l_max = max(l_max, q[0])
    rk4(lambda q_, v_: arm.qddot(q_, v_, tau), np.zeros(3), np.zeros(3), 5e-5, 4000, each)
    assert l_max > 0.02
    assert phi_max == 0.0


@pytest.mark.parametrize("p", [WATER, WATER.with_(kinematics=KINEMATICS_MSF)], ids=["exact", "msf"])
def test_relabelling_actuators_rotates_theta(core, p):
    """Actuator i moved to slot i+1: theta + 2 pi/3, and the dynamics permutes alike."""
    arm = core.Arm(p)
    perm = [2, 0, 1]  # q'_i = q_{i-1}
    for q, qdot in random_states(30, seed=8):
        tau = np.array([25.0, 3.0, 0.0])
        s, phi, theta = arm.shape(q)
        s2, phi2, theta2 = arm.shape(q[perm])
        if phi < 1e-6:
            continue
        assert s2 == pytest.approx(s, rel=1e-14) and phi2 == pytest.approx(phi, rel=1e-12)
        dtheta = (theta2 - theta - 2 * np.pi / 3 + np.pi) % (2 * np.pi) - np.pi
        assert abs(dtheta) < 1e-12 + 1e-15 / phi  # theta carries round-off / phi
        a1 = arm.qddot(q, qdot, tau)[perm]
        a2 = arm.qddot(q[perm], qdot[perm], tau[perm])
        assert np.abs(a1 - a2).max() <= 1e-9 * np.abs(a1).max()


def test_bending_direction_convention(core):
    """docs/model.md section 1: extending actuator 1 alone bends the arm away from it."""
    arm = core.Arm(ArmParams())
    _, phi, theta = arm.shape([0.02, 0, 0])
    assert theta == pytest.approx(np.pi) and phi > 0
    _, p_tip = arm.pose([0.02, 0, 0], 1.0)
    assert p_tip[0] < 0 and abs(p_tip[1]) < 1e-15


def test_series_and_closed_form_meet_continuously(core):
    """The exact mode switches from series to closed form at (xi phi)^2 = 1.
    The second difference over phi0 - h, phi0, phi0 + h is O(h^2) for a smooth
    function; straddling the switch it must stay as small as just beside it
    (a jump of J or of the Hessian inside dM would stand out by orders)."""
    p = ArmParams()
    arm = core.Arm(p)
    xi_last = (np.polynomial.legendre.leggauss(p.n_quad)[0][-1] + 1) / 2
    qdot = np.array([0.1, -0.2, 0.3])
    h = 1e-7

    def second_differences(phi0: float, theta: float, xi: float | None) -> dict[str, float]:
        qs = [bend(p, phi0 + k * h, theta) + 0.01 for k in (-1, 0, 1)]
        if xi is not None:
            vals = {"R": [arm.pose(q, xi)[0] for q in qs], "J": [arm.body_jacobian(q, xi) for q in qs]}
        else:
            ts = [arm.terms(q, qdot, with_dM=True) for q in qs]
            vals = {k: [t[k] for t in ts] for k in ("M", "dM", "Cqdot", "G")}
        return {k: float(np.abs(v[0] - 2 * v[1] + v[2]).max() / np.abs(v[1]).max()) for k, v in vals.items()}

    for theta in (0.3, 2.0):
        for phi0, xi in ((1.0, 1.0), (1.0 / xi_last, None)):
            at_switch = second_differences(phi0, theta, xi)
            beside = second_differences(phi0 * 1.05, theta, xi)
            for key, value in at_switch.items():
                assert value <= 10 * beside[key] + 1e-13, (key, value, beside[key])


def test_straight_and_near_straight_are_regular(core):
    """No singularity at phi = 0: terms are continuous through the straight arm."""
    arm = core.Arm(WATER)
    base = np.full(3, 0.02)
    qdot = np.array([0.1, -0.05, 0.02])
    t0 = arm.terms(base, qdot, with_dM=True)
    for phi in (1e-12, 1e-9, 1e-6):
        t = arm.terms(base + bend(ArmParams(), phi, 1.0), qdot, with_dM=True)
        for key in ("M", "Cqdot", "G", "dM"):
            assert np.all(np.isfinite(t[key]))
            assert np.abs(t[key] - t0[key]).max() <= 1e2 * phi * np.abs(t0[key]).max() + 1e-13


def test_msf_converges_to_exact(core):
    """Tip-position error of the order-N modal form against exact kinematics (the table of
    `python -m contarm msf`)."""
    from contarm.studies import msf

    table = msf.tip_errors()
    assert list(table) == [0.5, 1.0, 2.0, 3.26] and msf.ORDERS == tuple(range(2, 17, 2))
    for phi, errs in table.items():
        # converges: monotone past the first terms, down to the round-off floor
        assert all(b < a for a, b in zip(errs[2:], errs[3:]) if a > 1e-14), (phi, errs)
    assert table[0.5][-1] < 1e-15 and table[1.0][-1] < 1e-13 and table[3.26][-1] < 1e-5
    rows = [ln for ln in msf.markdown(table).splitlines() if ln.startswith("| ")]
    assert len(rows) == 1 + len(msf.ORDERS) and rows[-1].startswith("| 16 | ")
