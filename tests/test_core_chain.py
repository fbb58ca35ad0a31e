"""Physics of the C core's N-section arm (fmu_src/arm/chain.h, docs/model.md section 10) on
its own: N = 1 is the one-section core; the recursive and the general evaluation agree; the
properties of section 6 for N = 2, 3, 5; Jacobians and F_tip against finite differences; a
very stiff base section leaves the others as an arm mounted on its tip."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from contarm.model.params import KINEMATICS_MSF, LIMIT_PAPER, ArmParams
from support.states import SIDEWAYS, bend, chain_states, random_states, rk4, sections

WATER = ArmParams(in_water=True)
def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(np.asarray(a) - b).max() / (np.abs(b).max() + 1e-300))


MODES = {
    "exact-water": WATER,
    "exact-air-sideways-paper": ArmParams(g_vec=SIDEWAYS, limit_law=LIMIT_PAPER),
    "water-added-mass-sideways": WATER.with_(added_mass=True, g_vec=SIDEWAYS),
    "msf-water": WATER.with_(kinematics=KINEMATICS_MSF),
}
EXACT_MODES = {k: v for k, v in MODES.items() if not k.startswith("msf")}


# ---------------------------------------------------------------- set-up

def test_layout_of_the_binding(core):
    assert core.chain_layout_mismatches() == []


def test_invalid_sections_are_named(core):
    ps = sections(3)
    with pytest.raises(core.ParameterError) as err:
        core.Chain([ps[0], ps[1].with_(L0=-0.1, n_quad=3), ps[2].with_(in_water=True)])
    msg = str(err.value)
    assert "section 2: L0 = -0.1" in msg and "section 2: n_quad = 3" in msg
    assert "section 2: n_quad differs from section 1" in msg
    assert "section 3: in_water differs from section 1" in msg
    for n in (0, 9):
        with pytest.raises(core.ParameterError, match=f"n = {n}: the number of sections"):
            core.Chain(sections(max(n, 1))[:n] if n else [])


def test_methods_that_do_not_apply_are_refused(core):
    ch = core.Chain(sections(2, WATER.with_(kinematics=KINEMATICS_MSF)))
    q, qd = np.zeros(6), np.zeros(6)
    with pytest.raises(ValueError):
        ch.qddot(q, qd, np.zeros(6), method="recursive")
    with pytest.raises(ValueError):
        ch.qddot(q, qd, np.zeros(6), method="one_section")
    with pytest.raises(ValueError):
        ch.terms(q, qd, method="recursive")


# ---------------------------------------------------------------- N = 1 is one section

@pytest.mark.parametrize("p", list(MODES.values()), ids=list(MODES))
def test_one_section_chain_is_the_one_section_core(core, p):
    """At 1000 states: the chain's default evaluation is the one-section code (bit for bit
    without F_tip), and its recursive (exact) and general evaluations equal it to round-off."""
    arm, ch = core.Arm(p), core.Chain([p])
    rng = np.random.default_rng(17)
    worst = {"recursive": 0.0, "general": 0.0, "terms": 0.0, "energy": 0.0}
    for q, qdot in random_states(1000, seed=31, p=p):
        tau = rng.uniform(0.0, 40.0, 3)
        expected = arm.qddot(q, qdot, tau)
        assert np.array_equal(ch.qddot(q, qdot, tau), expected)
        for method in ("recursive", "general"):
            if method == "recursive" and p.kinematics == KINEMATICS_MSF:
                continue
            worst[method] = max(worst[method], rel(ch.qddot(q, qdot, tau, method=method), expected))
        t1, t0 = ch.terms(q, qdot, method="general"), arm.terms(q, qdot)
        for key in ("M", "Cqdot", "G", "tau_D"):
            worst["terms"] = max(worst["terms"], rel(t1[key], t0[key]) if np.any(t0[key]) else
                                 float(np.abs(t1[key]).max()))
        e0, e1 = arm.energy(q, qdot), ch.energy(q, qdot, method="general")
        worst["energy"] = max(worst["energy"], abs(e1["E_kin"] - e0["E_kin"]) / (e0["E_kin"] + 1e-300),
                              abs(e1["E_pot"] - e0["E_pot"]) / abs(e0["E_pot"]))
    assert max(worst.values()) <= 1e-12, worst


@pytest.mark.parametrize("p", [WATER, WATER.with_(kinematics=KINEMATICS_MSF)], ids=["exact", "msf"])
def test_one_section_tip_force_is_joint_force(core, p):
    """For N = 1, F_tip enters as tau_e + J_p^T F_tip."""
    arm, ch = core.Arm(p), core.Chain([p])
    for q, qdot in random_states(30, seed=5):
        F = np.array([3.0, -2.0, 5.0])
        tau = np.array([20.0, 0.0, 4.0])
        Jp = ch.tip_jacobian(q)
        assert rel(ch.qddot(q, qdot, tau, F), arm.qddot(q, qdot, tau + Jp.T @ F)) <= 1e-14
        assert rel(ch.terms(q, qdot, F)["tau_tip"], Jp.T @ F) <= 1e-14


# ---------------------------------------------------------------- two evaluations agree

@pytest.mark.parametrize("n", [2, 3, 5])
@pytest.mark.parametrize("p", list(EXACT_MODES.values()), ids=list(EXACT_MODES))
def test_recursive_equals_general(core, n, p):
    """The O(N)-per-slice recursion (twists, forces, composite inertias in each section's
    plane) against every slice's full Jacobian from the definitions: qddot and energy."""
    ps = sections(n, p)
    ch = core.Chain(ps)
    rng = np.random.default_rng(n)
    for q, qdot in chain_states(ps, 60, seed=n):
        tau, F = rng.uniform(0.0, 40.0, 3 * n), rng.normal(scale=5.0, size=3)
        a = ch.qddot(q, qdot, tau, F, method="recursive")
        assert rel(a, ch.qddot(q, qdot, tau, F, method="general")) <= 1e-11
        e1, e2 = ch.energy(q, qdot, method="recursive"), ch.energy(q, qdot, method="general")
        assert abs(e1["E_kin"] - e2["E_kin"]) <= 1e-12 * e2["E_kin"]
        assert abs(e1["P_gb"] - e2["P_gb"]) <= 1e-12 * abs(e2["P_gb"])


@pytest.mark.parametrize("n", [2, 3, 5])
@pytest.mark.parametrize("p", list(MODES.values()), ids=list(MODES))
def test_qddot_solves_the_equation_of_motion(core, n, p):
    ps = sections(n, p)
    ch = core.Chain(ps)
    rng = np.random.default_rng(n + 10)
    for q, qdot in chain_states(ps, 30, seed=2 * n):
        tau, F = rng.uniform(0.0, 40.0, 3 * n), rng.normal(scale=5.0, size=3)
        t = ch.terms(q, qdot, F)
        a = ch.qddot(q, qdot, tau, F)
        forces = [tau, t["tau_D"], t["tau_tip"], -t["Cqdot"], -t["D_qdot"], -t["G"], -t["M"] @ a]
        scale = max(np.abs(f).max() for f in forces)
        assert np.abs(sum(forces)).max() <= 2e-11 * scale


# ---------------------------------------------------------------- section 6 properties

@pytest.mark.parametrize("n", [2, 3, 5])
@pytest.mark.parametrize("p", list(MODES.values()), ids=list(MODES))
def test_mass_matrix_spd_and_Mdot_minus_2C_skew(core, n, p):
    ps = sections(n, p)
    ch = core.Chain(ps)
    for q, qdot in chain_states(ps, 12, seed=3 * n):
        t = ch.terms(q, qdot, with_dM=True)
        M = t["M"]
        assert np.array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0
        Mdot = np.einsum("kij,k->ij", t["dM"], qdot)
        N = Mdot - 2 * t["C"]
        assert np.abs(N + N.T).max() <= 1e-12 * np.abs(Mdot).max()
        assert rel(t["C"] @ qdot, t["Cqdot"]) <= 1e-12


@pytest.mark.parametrize("n", [2, 3])
def test_mass_derivative_matches_finite_differences(core, n):
    ps = sections(n, WATER.with_(added_mass=True))
    ch = core.Chain(ps)
    h = 1e-6
    zero = np.zeros(3 * n)
    for q, _ in chain_states(ps, 4, seed=8):
        dM = ch.terms(q, zero, with_dM=True)["dM"]
        for k in range(3 * n):
            e = np.eye(3 * n)[k] * h
            fd = (ch.terms(q + e, zero)["M"] - ch.terms(q - e, zero)["M"]) / (2 * h)
            assert np.abs(dM[k] - fd).max() <= 1e-6 * np.abs(dM).max()


@pytest.mark.parametrize("n", [2, 3, 5])
@pytest.mark.parametrize("p", list(MODES.values()), ids=list(MODES))
def test_G_is_the_gradient_of_the_potential(core, n, p):
    """Away from the kinks of the limit laws, G = grad E_pot."""
    ps = [s.with_(l_min=-0.05, l_max=0.1) for s in sections(n, p)]
    ch = core.Chain(ps)
    h = 1e-7
    zero = np.zeros(3 * n)
    for q, _ in chain_states(ps, 6, seed=4 * n):
        G = ch.terms(q, zero)["G"]
        fd = np.array([(ch.energy(q + h * e, zero)["E_pot"] - ch.energy(q - h * e, zero)["E_pot"])
                       / (2 * h) for e in np.eye(3 * n)])
        assert np.abs(G - fd).max() <= 1e-6 * np.abs(G).max()


@pytest.mark.parametrize("n", [2, 3])
def test_fluid_forces_dissipate(core, n):
    ps = sections(n, WATER.with_(added_mass=True))
    ch = core.Chain(ps)
    for q, qdot in chain_states(ps, 100, seed=6):
        assert qdot @ ch.terms(q, qdot)["tau_D"] <= 0.0
    assert np.all(core.Chain(sections(n)).terms(np.full(3 * n, 0.01), np.ones(3 * n))["tau_D"] == 0)


def simulate(ch, q0, qdot0, tau_e, t_end, F_tip=None, rtol=1e-12, with_work=False):
    """Integrate the C chain with scipy; optionally the work of inputs and dissipation."""
    nq = ch.nq

    def f(t, y):
        q, qdot = y[:nq], y[nq:2 * nq]
        tau = np.asarray(tau_e(t) if callable(tau_e) else tau_e, dtype=float)
        out = [qdot, ch.qddot(q, qdot, tau, F_tip)]
        if with_work:
            terms = ch.terms(q, qdot, F_tip)
            out.append([qdot @ (tau + terms["tau_tip"] - terms["D_qdot"] + terms["tau_D"])])
        return np.concatenate(out)
    y0 = np.concatenate([q0, qdot0, [0.0] if with_work else []])
    return solve_ivp(f, (0.0, t_end), y0, method="DOP853", rtol=rtol, atol=1e-14)


def total_energy(ch, y):
    e = ch.energy(y[:ch.nq], y[ch.nq:2 * ch.nq])
    return e["E_kin"] + e["E_pot"]


@pytest.mark.parametrize("n,t_end", [(2, 1.0), (3, 1.0), (5, 0.5)])
def test_energy_conserved_without_dissipation(core, n, t_end):
    """No damping, fluid, input or limit contact: E constant to 1e-9 relative."""
    ps = [s.with_(d=0.0, l_min=-0.05, l_max=0.1) for s in sections(n)]
    ch = core.Chain(ps)
    rng = np.random.default_rng(n)
    q0, qdot0 = rng.uniform(-0.01, 0.02, 3 * n), rng.normal(scale=0.05, size=3 * n)
    sol = simulate(ch, q0, qdot0, np.zeros(3 * n), t_end)
    assert sol.success
    E = np.array([total_energy(ch, y) for y in sol.y.T])
    kin = np.array([ch.energy(y[:3 * n], y[3 * n:])["E_kin"] for y in sol.y.T])
    assert kin.max() > 1e-4                     # it really moves
    assert np.ptp(E) <= 1e-9 * np.abs(E).max()
    assert np.all((sol.y[:3 * n] > -0.05) & (sol.y[:3 * n] < 0.1))  # no limit contact


@pytest.mark.parametrize("n,t_end", [(2, 0.15), (3, 0.15), (5, 0.08)])
def test_energy_balance_in_water(core, n, t_end):
    """dE/dt = qdot^T (tau_e + tau_tip - D_F qdot + tau_D), integrated along a driven
    trajectory in water with added mass, sideways gravity and a tip load."""
    ps = [s.with_(l_min=-0.05, l_max=0.1) for s in sections(n, WATER.with_(added_mass=True,
                                                                             g_vec=SIDEWAYS))]
    ch = core.Chain(ps)
    tau = lambda t: np.array([25.0, 5.0 * math.sin(20 * t), 0.0] * n)
    sol = simulate(ch, np.zeros(3 * n), np.zeros(3 * n), tau, t_end, F_tip=[0.5, -0.3, 0.2],
                   rtol=1e-11, with_work=True)
    assert sol.success
    E = np.array([total_energy(ch, y) for y in sol.y.T])
    work = sol.y[-1]
    assert np.abs(work).max() > 1e-3
    assert np.abs(E - E[0] - work).max() <= 1e-8 * np.abs(work).max()


@pytest.mark.parametrize("n", [2, 3, 5])
def test_equal_forces_keep_every_section_straight(core, n):
    """Equal forces within each section (different between sections), gravity along z:
    every phi_j stays exactly 0."""
    ch = core.Chain(sections(n, WATER))
    tau = np.repeat(np.linspace(20.0, 8.0, n), 3)
    phi_max, l_max = 0.0, 0.0

    def each(q):
        nonlocal phi_max, l_max
        phi_max = max(phi_max, max(ch.shape(q, j)[1] for j in range(1, n + 1)))
        l_max = max(l_max, float(q.max()))
    rk4(lambda q, v: ch.qddot(q, v, tau), np.zeros(3 * n), np.zeros(3 * n), 5e-5, 600, each)
    assert l_max > 1e-3
    assert phi_max == 0.0


@pytest.mark.parametrize("n", [2, 3, 5])
@pytest.mark.parametrize("p", [WATER, WATER.with_(kinematics=KINEMATICS_MSF)], ids=["exact", "msf"])
def test_relabelling_actuators_rotates_every_theta(core, n, p):
    """Actuator i moved to slot i+1 in every section: each theta_j turns by 2 pi/3 and the
    dynamics permutes alike (the whole arm turns about the base z axis)."""
    ps = sections(n, p)
    ch = core.Chain(ps)
    perm = np.concatenate([3 * j + np.array([2, 0, 1]) for j in range(n)])  # q'_i = q_{i-1}
    rng = np.random.default_rng(n)
    for q, qdot in chain_states(ps, 18, seed=9):
        tau = rng.uniform(0.0, 30.0, 3 * n)
        for j in range(1, n + 1):
            s, phi, theta = ch.shape(q, j)
            s2, phi2, theta2 = ch.shape(q[perm], j)
            assert s2 == pytest.approx(s, rel=1e-14) and phi2 == pytest.approx(phi, rel=1e-12)
            if phi > 1e-6:
                dtheta = (theta2 - theta - 2 * np.pi / 3 + np.pi) % (2 * np.pi) - np.pi
                assert abs(dtheta) < 1e-12 + 1e-15 / phi
        a1 = ch.qddot(q, qdot, tau)[perm]
        a2 = ch.qddot(q[perm], qdot[perm], tau[perm])
        assert rel(a2, a1) <= 1e-9


# ---------------------------------------------------------------- kinematics and F_tip

def vee(W: np.ndarray) -> np.ndarray:
    return 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])


@pytest.mark.parametrize("n", [2, 3])
@pytest.mark.parametrize("p", [ArmParams(), ArmParams(kinematics=KINEMATICS_MSF)], ids=["exact", "msf"])
def test_jacobians_match_finite_differences(core, n, p):
    """The body Jacobian of slices in every section and d p_tip/dq, by central differences
    of the poses (the msf body twist with R^T, as docs/model.md section 10 defines it)."""
    ps = sections(n, p)
    ch = core.Chain(ps)
    h = 1e-6
    for q, _ in chain_states(ps, 6, seed=12):
        for j, xi in ((1, 0.4), (n, 0.7), (n, 1.0)):
            R, _ = ch.pose(q, j, xi)
            J = ch.body_jacobian(q, j, xi)
            fd = np.zeros_like(J)
            for k in range(3 * n):
                e = np.eye(3 * n)[k] * h
                (Rp, pp), (Rm, pm) = ch.pose(q + e, j, xi), ch.pose(q - e, j, xi)
                fd[:3, k] = R.T @ (pp - pm) / (2 * h)
                fd[3:, k] = vee(R.T @ (Rp - Rm) / (2 * h))
            assert np.abs(J - fd).max() <= 1e-6 * np.abs(J).max()
            assert np.all(J[:, 3 * j:] == 0.0)
        Jp = ch.tip_jacobian(q)
        fd = np.array([(ch.tip_pose(q + h * e)[1] - ch.tip_pose(q - h * e)[1]) / (2 * h)
                       for e in np.eye(3 * n)]).T
        assert np.abs(Jp - fd).max() <= 1e-7 * np.abs(Jp).max()
        assert np.array_equal(ch.tip_pose(q)[1], ch.pose(q, n, 1.0)[1])


@pytest.mark.parametrize("n", [2, 3])
def test_tip_force_does_virtual_work_at_the_tip(core, n):
    """tau_tip . dq = F_tip . dp_tip for small dq (finite differences of the tip point), and
    F_tip moves the arm as the joint forces tau_tip would."""
    ps = sections(n, WATER)
    ch = core.Chain(ps)
    rng = np.random.default_rng(3)
    h = 1e-6
    for q, qdot in chain_states(ps, 8, seed=13):
        F = rng.normal(scale=4.0, size=3)
        tau_tip = ch.terms(q, qdot, F)["tau_tip"]
        dq = rng.normal(size=3 * n)
        dp = (ch.tip_pose(q + h * dq)[1] - ch.tip_pose(q - h * dq)[1]) / (2 * h)
        assert tau_tip @ dq == pytest.approx(F @ dp, rel=1e-7, abs=1e-12)
        tau = rng.uniform(0.0, 30.0, 3 * n)
        assert rel(ch.qddot(q, qdot, tau, F), ch.qddot(q, qdot, tau + tau_tip)) <= 1e-12
    assert np.array_equal(ch.qddot(q, qdot, tau, [0.0, 0.0, 0.0]), ch.qddot(q, qdot, tau))


def test_chain_tip_is_the_product_of_section_tips(core):
    """Two straight sections of lengths L0_1 + l, L0_2 + l end at their summed length; bent
    ones at the first tip plus its rotation applied to the second's tip (docs/model.md
    section 10's T_w,j = T_w,j-1(1) T_j)."""
    ps = sections(2)
    ch = core.Chain(ps)
    _, p = ch.tip_pose(np.full(6, 0.01))
    assert p == pytest.approx([0, 0, ps[0].L0 + ps[1].L0 + 0.02], abs=1e-15)
    q1, q2 = 0.02 + bend(ps[0], 0.8, 0.4), 0.01 + bend(ps[1], 1.3, -2.0)
    R1, p1 = core.Arm(ps[0]).pose(q1, 1.0)
    R2, p2 = core.Arm(ps[1]).pose(q2, 1.0)
    R, p = ch.tip_pose(np.concatenate([q1, q2]))
    assert np.abs(R - R1 @ R2).max() <= 1e-15 and np.abs(p - (p1 + R1 @ p2)).max() <= 1e-15


# ---------------------------------------------------------------- a stiff base section

def test_gravity_sees_the_height_of_a_section(core):
    """A section's gravity-buoyancy mass mu_j(s_j) changes with its length (the water in its
    bores, the displaced volume), so d P_gb / d sigma_j depends on how high the section is:
    mounting an arm on another's tip is not a constant shift of P_gb. With constant masses
    (r_h = 0, in air) or without gravity it is (docs/model.md section 10)."""
    rng = np.random.default_rng(0)
    q2, qd2 = rng.uniform(0.0, 0.03, 6), rng.normal(scale=0.3, size=6)
    q, qd = np.concatenate([np.zeros(3), q2]), np.concatenate([np.zeros(3), qd2])
    for p, same in ((WATER, False), (ArmParams(), False), (ArmParams(r_h=0.0), True),
                    (WATER.with_(g_vec=(0.0, 0.0, 0.0)), True)):
        ps = [s.with_(r_h=p.r_h) for s in sections(3, p)]
        t3, t2 = core.Chain(ps).terms(q, qd), core.Chain(ps[1:]).terms(q2, qd2)
        for key in ("M", "Cqdot", "tau_D"):
            assert np.array_equal(t3[key][3:, 3:] if key == "M" else t3[key][3:], t2[key])
        assert np.array_equal(t3["G"][3:], t2["G"]) == same


STIFF_CASES = {"water-no-gravity": WATER.with_(g_vec=(0.0, 0.0, 0.0)),
               "air-constant-masses": ArmParams(r_h=0.0)}


@pytest.mark.parametrize("p", list(STIFF_CASES.values()), ids=list(STIFF_CASES))
def test_stiff_base_section_leaves_an_arm_mounted_on_its_tip(core, p):
    """With k1, k2 and K_b of section 1 very large, sections 2 and 3 move as a two-section arm
    whose base is section 1's straight tip, and the difference shrinks with the stiffness
    (in the cases where the base's height does not matter: see the test above)."""
    distal = [s.with_(r_h=p.r_h) for s in sections(3, p)[1:]]
    tau = np.array([30.0, 0.0, 5.0, 0.0, 12.0, 0.0])
    F = np.array([0.3, 0.0, -0.2])
    t = np.linspace(0.0, 0.04, 21)

    def run(ch, n_base):
        k = ch.nq
        tau_all = np.concatenate([np.zeros(n_base), tau])
        f = lambda _, y: np.concatenate([y[k:], ch.qddot(y[:k], y[k:], tau_all, F)])
        sol = solve_ivp(f, (0.0, t[-1]), np.zeros(2 * k), method="Radau", rtol=1e-9,
                        atol=1e-12, dense_output=True)
        assert sol.success
        y = sol.sol(t)
        return y[n_base:k], y[:n_base]

    ref, _ = run(core.Chain(distal), 0)
    assert np.abs(ref).max() > 5e-3                # the distal sections really move
    errors = []
    for stiff in (1e5, 1e7):
        base = sections(1, p)[0].with_(r_h=p.r_h, k1=stiff, k2=stiff, K_b=stiff * 1e-4,
                                       l_min=-0.1)
        q_distal, q_base = run(core.Chain([base] + distal), 3)
        errors.append(np.abs(q_distal - ref).max() / np.abs(ref).max())
        assert np.abs(q_base).max() < 0.05 * np.abs(ref).max() * (1e5 / stiff) ** 0.5
    assert errors[1] < 5e-3 and errors[1] < errors[0] / 10, errors   # measured 6e-2, 2e-3
