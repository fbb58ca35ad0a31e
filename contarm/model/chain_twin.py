"""Numpy twin of the N-section arm (docs/model.md section 10), the test oracle for the C core.

The arm is a sequence of per-section ``ArmParams`` (section 1 at the base). The per-section
fields ``L0 r l_min l_max m0 r_h k1 k2 K_b d`` may differ; every other field is global, taken
from section 1, and must be equal in the others (else ValueError).

Computed as literally as practical from section 10, independently of any recursive algorithm:

- each section's local pose T_j(xi) and its derivatives in q_j come from the one-section twin
  (``twin``: closed form with analytic SO(3) Jacobian, or the msf polynomial);
- the world pose is the matrix product T_w,j(xi) = T_w,j-1(1) T_j(xi), differentiated by the
  product rule in all 3N coordinates;
- the body twist is its definition, v = R_w^T dp_w/dq, omega = vee(R_w^T dR_w/dq), with the
  transpose (not the inverse) also in msf mode, where R_w is not exactly orthogonal;
- M = sum_j m_j(q_j) integral J^T diag(1, 1, 1, r_j^2/4, r_j^2/4, r_j^2/2) J (+ added mass),
  dM/dq by complex step of M(q) (holomorphic in q), Coriolis terms from the Christoffel symbols.

Conventions: q, qdot, tau_e have 3N entries, section-major (actuator i of section j is entry
3*(j-1) + i - 1 here, 0-based); sections are numbered j = 1..N in the public functions, as in
the spec. SI units.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from . import twin
from .params import KINEMATICS_MSF, ArmParams

FloatArray = NDArray[np.float64]
AnyArray = NDArray[Any]
TauFn = Callable[[float], ArrayLike]
Arm = Sequence[ArmParams]

_H_CS = 1e-30   # complex-step size

#: fields that each section has on its own (docs/model.md section 10)
PER_SECTION = ("L0", "r", "l_min", "l_max", "m0", "r_h", "k1", "k2", "K_b", "d")
#: fields of the whole arm, taken from section 1 and required equal in the others
GLOBAL = ("g_vec", "in_water", "rho_w", "C_n", "C_f", "C_top", "added_mass", "C_a", "kinematics",
          "msf_order", "limit_law", "n_quad")

__all__ = [
    "PER_SECTION", "GLOBAL", "check_arm", "section_shapes", "chain_pose", "body_jacobian",
    "tip_position", "tip_jacobian", "tip_force", "mass_matrix", "mass_matrix_derivative",
    "coriolis_matrix", "coriolis", "G", "fluid_force", "generalized_force", "qddot", "terms",
    "energy", "rhs", "simulate",
]


# ---------------------------------------------------------------- parameters and coordinates

def check_arm(ps: Arm) -> tuple[ArmParams, ...]:
    """The sections as a tuple; ValueError if empty or a global field differs from section 1."""
    arm = tuple(ps)
    if not arm:
        raise ValueError("an arm needs at least one section")
    for j, p in enumerate(arm[1:], start=2):
        for name in GLOBAL:
            mine, first = getattr(p, name), getattr(arm[0], name)
            if mine != first:
                raise ValueError(f"section {j}: {name} = {mine!r} differs from section 1 "
                                 f"({first!r}); only {', '.join(PER_SECTION)} may differ")
    return arm


def _coords(arm: tuple[ArmParams, ...], q: ArrayLike, name: str = "q") -> AnyArray:
    """q as an array of 3N entries (complex kept, for the complex step)."""
    v = np.asarray(q)
    v = v if np.iscomplexobj(v) else v.astype(float)
    if v.shape != (3 * len(arm),):
        raise ValueError(f"{name} has shape {v.shape}: expected ({3 * len(arm)},) for "
                         f"{len(arm)} sections")
    return v


def _cols(j: int) -> slice:
    """Entries of section j (0-based) in q."""
    return slice(3 * j, 3 * j + 3)


def section_shapes(ps: Arm, q: ArrayLike) -> list[tuple[float, float, float]]:
    """(s_j, phi_j, theta_j) of every section (docs/model.md section 1 with q_j, r_j, L0_j)."""
    arm = check_arm(ps)
    qv = _coords(arm, q)
    return [twin.shape(p, qv[_cols(j)]) for j, p in enumerate(arm)]


# ---------------------------------------------------------------- local pose of one section

@dataclass(frozen=True)
class _Local:
    """Pose of a section in its own base frame and its derivatives in q_j, at nodes:
    R (..., n, 3, 3), pos (..., n, 3), dR (..., n, k, 3, 3), dpos (..., n, k, 3)."""
    R: AnyArray
    pos: AnyArray
    dR: AnyArray
    dpos: AnyArray


def _local_msf(p: ArmParams, q: AnyArray, xi: FloatArray) -> _Local:
    """The section's own msf polynomial T_Phi (docs/model.md section 2) and its exact
    derivatives through the monomial basis, with dR kept (the chain needs it: R_Phi^T dR_Phi
    is not skew, so dR cannot be rebuilt from omega)."""
    B = twin._basis(p.msf_order)
    Rm, Pm = twin._msf_coefficients(p.msf_order, float(p.L0), tuple(float(v) for v in xi))
    A = twin.curve_matrix(p)
    mv, dmv_u = twin._monomials(B, q @ A.T)
    dmv = np.swapaxes(dmv_u @ A, -1, -2)                              # (..., k, nmon)
    lead, n = mv.shape[:-1], xi.size
    R = twin._dot(mv, Rm).reshape(*lead, n, 3, 3)
    pos = twin._dot(mv, Pm).reshape(*lead, n, 3)
    dR = np.swapaxes(twin._dot(dmv, Rm).reshape(*lead, 3, n, 3, 3), -4, -3)
    dpos = np.swapaxes(twin._dot(dmv, Pm).reshape(*lead, 3, n, 3), -3, -2)
    return _Local(R, pos, dR, dpos)


def _local(p: ArmParams, q: AnyArray, xi: FloatArray) -> _Local:
    """T_j(xi) of docs/model.md section 2 with the section's q_j, L0_j, r_j."""
    if p.kinematics == KINEMATICS_MSF and 1 <= p.msf_order <= 16:
        return _local_msf(p, q, xi)
    k = twin._kin(p, q, xi)       # exact mode (raises on a bad kinematics / msf_order)
    # R in SO(3): dR/dq_k = R [omega_k]x with omega_k the analytic body angular column
    omega = np.swapaxes(k.J[..., 3:, :], -1, -2)                       # (..., n, k, 3)
    dR = k.R[..., None, :, :] @ twin._hat(omega)
    return _Local(k.R, k.pos, dR, np.swapaxes(k.dpos, -1, -2))


# ---------------------------------------------------------------- the chain (section 10)

@dataclass(frozen=True)
class _Section:
    """World pose of the slices of one section at nodes (the last node is xi = 1):
    R (..., n, 3, 3), pos (..., n, 3), dpos (..., n, K, 3) = dp_w/dq, J (..., n, 6, K)."""
    R: AnyArray
    pos: AnyArray
    dpos: AnyArray
    J: AnyArray

    def real(self) -> "_Section":
        """The real part of batch entry 0 (the unperturbed point of a complex step)."""
        return _Section(self.R[0].real, self.pos[0].real, self.dpos[0].real, self.J[0].real)


def _left(A: AnyArray, X: AnyArray) -> AnyArray:
    """A @ X[..., k, :, :] for every k, as one matmul per matrix A (3x3 times 3 x 3k)."""
    k = X.shape[-3]
    Xc = np.swapaxes(X, -3, -2).reshape(*X.shape[:-3], 3, 3 * k)
    Y = A @ Xc
    return np.swapaxes(Y.reshape(*Y.shape[:-2], 3, k, 3), -3, -2)


def _chain(arm: tuple[ArmParams, ...], q: AnyArray, xi: FloatArray) -> list[_Section]:
    """World kinematics of every section at the nodes xi and at xi = 1 (appended last).

    T_w,j(xi) = T_w,j-1(1) T_j(xi), T_w,0(1) = I; q may carry leading batch axes.
    """
    nodes = np.append(np.asarray(xi, dtype=float), 1.0)
    K = 3 * len(arm)
    lead = q.shape[:-1]
    RB: AnyArray = np.broadcast_to(np.eye(3, dtype=q.dtype), lead + (3, 3))
    pB: AnyArray = np.zeros(lead + (3,), dtype=q.dtype)
    dRB: AnyArray = np.zeros(lead + (K, 3, 3), dtype=q.dtype)
    dpB: AnyArray = np.zeros(lead + (K, 3), dtype=q.dtype)
    out = []
    for j, p in enumerate(arm):
        c = _cols(j)
        loc = _local(p, q[..., c], nodes)
        n = nodes.size
        RBn = RB[..., None, :, :]                            # broadcast over the nodes
        R = RBn @ loc.R
        pos = pB[..., None, :] + (RBn @ loc.pos[..., None])[..., 0]
        # product rule: the base frame depends on q_1..q_j-1, the local pose on q_j
        rows = dRB.reshape(*lead, 1, 3 * K, 3)               # dR_B/dq_k stacked by rows
        dR = (rows @ loc.R).reshape(*lead, n, K, 3, 3)
        dp = dpB[..., None, :, :] + (rows @ loc.pos[..., None]).reshape(*lead, n, K, 3)
        dR[..., c, :, :] = _left(RBn, loc.dR)
        dp[..., c, :] = np.swapaxes(RBn @ np.swapaxes(loc.dpos, -1, -2), -1, -2)
        # body twist by definition (docs/model.md sections 3 and 10): R_w^T, not R_w^-1
        Rt = np.swapaxes(R, -1, -2)
        v = Rt @ np.swapaxes(dp, -1, -2)
        omega = np.swapaxes(twin._vee_skew(_left(Rt, dR)), -1, -2)
        out.append(_Section(R, pos, dp, np.concatenate([v, omega], axis=-2)))
        RB, pB = R[..., -1, :, :], pos[..., -1, :]                 # the next section's base
        dRB, dpB = dR[..., -1, :, :, :], dp[..., -1, :, :]
    return out


def _section_index(arm: tuple[ArmParams, ...], j: int) -> int:
    if not 1 <= j <= len(arm):
        raise ValueError(f"section j = {j}: must be in 1..{len(arm)}")
    return j - 1


def chain_pose(ps: Arm, q: ArrayLike, j: int, xi: float) -> tuple[FloatArray, FloatArray]:
    """World (R 3x3, p 3) of the slice at xi of section j (1-based), docs/model.md section 10."""
    arm = check_arm(ps)
    sec = _chain(arm, _coords(arm, q), np.array([float(xi)]))[_section_index(arm, j)]
    return sec.R[0], sec.pos[0]


def body_jacobian(ps: Arm, q: ArrayLike, j: int, xi: float) -> FloatArray:
    """J (6 x 3N) of the slice at xi of section j: body twist (v, omega) = J qdot."""
    arm = check_arm(ps)
    return _chain(arm, _coords(arm, q), np.array([float(xi)]))[_section_index(arm, j)].J[0]


def tip_position(ps: Arm, q: ArrayLike) -> FloatArray:
    """p_tip: the tip point of section N in OXYZ."""
    arm = check_arm(ps)
    return _chain(arm, _coords(arm, q), np.zeros(0))[-1].pos[-1]


def tip_jacobian(ps: Arm, q: ArrayLike) -> FloatArray:
    """d p_tip / d q (3 x 3N), p_tip in OXYZ."""
    arm = check_arm(ps)
    return _chain(arm, _coords(arm, q), np.zeros(0))[-1].dpos[-1].T


def tip_force(ps: Arm, q: ArrayLike, F_tip: ArrayLike) -> FloatArray:
    """tau_tip = (d p_tip / d q)^T F_tip, F_tip [N] in OXYZ at the tip of section N."""
    return np.asarray(F_tip, dtype=float) @ tip_jacobian(ps, q)


# ---------------------------------------------------------------- mass and Coriolis

def _mass_from_chain(arm: tuple[ArmParams, ...], q: AnyArray, chain: list[_Section],
                     wq: FloatArray) -> AnyArray:
    """sum_j of section j's kinetic-energy matrix, with its own m_j(q_j), r_j, s_j (and added
    mass), over its slices' chain Jacobians (docs/model.md sections 3, 5 and 10)."""
    per_section = [twin._mass_from_kin(p, q[..., _cols(j)], sec.J[..., :-1, :, :], wq)
                   for j, (p, sec) in enumerate(zip(arm, chain))]
    return np.sum(per_section, axis=0)


def mass_matrix(ps: Arm, q: ArrayLike) -> AnyArray:
    """M(q) (3N x 3N), dense; complex q is allowed (complex step, M is holomorphic in q)."""
    arm = check_arm(ps)
    qv = _coords(arm, q)
    xq, wq = twin._quadrature(arm[0].n_quad)
    return _mass_from_chain(arm, qv, _chain(arm, qv, xq), wq)


def _mass_and_derivative(arm: tuple[ArmParams, ...], q: FloatArray
                         ) -> tuple[FloatArray, FloatArray, list[_Section]]:
    """M, dM (dM[k] = dM/dq_k, complex step in each of the 3N directions) and the real chain."""
    xq, wq = twin._quadrature(arm[0].n_quad)
    K = q.size
    qc = q.astype(complex) + 1j * _H_CS * np.eye(K)
    chain = _chain(arm, qc, xq)
    Mc = _mass_from_chain(arm, qc, chain, wq)
    return Mc[0].real, Mc.imag / _H_CS, [sec.real() for sec in chain]


def mass_matrix_derivative(ps: Arm, q: ArrayLike) -> FloatArray:
    """dM (3N, 3N, 3N) with dM[k] = dM/dq_k, by complex step."""
    arm = check_arm(ps)
    return _mass_and_derivative(arm, _coords(arm, q).real)[1]


def coriolis_matrix(ps: Arm, q: ArrayLike, qdot: ArrayLike) -> FloatArray:
    """C(q, qdot) in the Christoffel form of docs/model.md section 6."""
    arm = check_arm(ps)
    return twin._christoffel(mass_matrix_derivative(arm, q), _coords(arm, qdot, "qdot").real)


def coriolis(ps: Arm, q: ArrayLike, qdot: ArrayLike) -> FloatArray:
    """C(q, qdot) qdot."""
    arm = check_arm(ps)
    qd = _coords(arm, qdot, "qdot").real
    return coriolis_matrix(arm, q, qd) @ qd


# ---------------------------------------------------------------- potential (sections 4, 10)

def _gravity(arm: tuple[ArmParams, ...], q: FloatArray, chain: list[_Section],
             wq: FloatArray) -> tuple[float, FloatArray]:
    """sum_j P_gb,j = (m_j - rho_env pi r_j^2 s_j) integral (-g . p_w,j) dxi, and its gradient."""
    g = np.asarray(arm[0].g_vec, dtype=float)
    rho_env = arm[0].rho_w if arm[0].in_water else 0.0
    P, grad = 0.0, np.zeros(q.size)
    for j, (p, sec) in enumerate(zip(arm, chain)):
        qj = q[_cols(j)]
        s = p.L0 + qj.sum() / 3.0
        m_eff = float(twin._mass(p, qj)) - rho_env * math.pi * p.r**2 * s
        dm_eff = p.rho_w * math.pi * p.r_h**2 - rho_env * math.pi * p.r**2 / 3.0   # per l_ji
        height = float(wq @ (-(sec.pos[:-1] @ g)))
        dheight = -np.einsum("n,nka,a->k", wq, sec.dpos[:-1], g)
        P += m_eff * height
        grad += m_eff * dheight
        grad[_cols(j)] += dm_eff * height
    return P, grad


def _per_section(arm: tuple[ArmParams, ...], q: FloatArray,
                 force: Callable[[ArmParams, FloatArray], FloatArray]) -> FloatArray:
    return np.concatenate([force(p, q[_cols(j)]) for j, p in enumerate(arm)])


def _bending_energy(p: ArmParams, qj: FloatArray) -> float:
    """P_b = K_b (a^2 + b^2)/8 (docs/model.md section 4)."""
    u = twin.curve_matrix(p) @ qj
    return p.K_b * float(u[1] ** 2 + u[2] ** 2) / 8.0


def _G(arm: tuple[ArmParams, ...], q: FloatArray, chain: list[_Section],
       wq: FloatArray) -> FloatArray:
    return (_gravity(arm, q, chain, wq)[1] + _per_section(arm, q, twin.bending_force)
            + _per_section(arm, q, twin.elastic_force))


def G(ps: Arm, q: ArrayLike) -> FloatArray:
    """G = grad(P_gb) + grad(P_b) + F over all sections (docs/model.md sections 6, 10)."""
    arm = check_arm(ps)
    qv = _coords(arm, q).real
    xq, wq = twin._quadrature(arm[0].n_quad)
    return _G(arm, qv, _chain(arm, qv, xq), wq)


def _potential(arm: tuple[ArmParams, ...], q: FloatArray, chain: list[_Section],
               wq: FloatArray) -> float:
    """sum_j (P_gb,j + P_b,j + P_e,j)."""
    P_be = sum(_bending_energy(p, q[_cols(j)]) + twin.elastic_energy(p, q[_cols(j)])
               for j, p in enumerate(arm))
    return _gravity(arm, q, chain, wq)[0] + P_be


def energy(ps: Arm, q: ArrayLike, qdot: ArrayLike) -> tuple[float, float]:
    """(E_kin, E_pot), E_pot = sum_j (P_gb,j + P_b,j + P_e,j) (docs/model.md sections 9, 10).

    E_pot has no term for F_tip: the tip load is an input, like tau_e.
    """
    arm = check_arm(ps)
    qv = _coords(arm, q).real
    qd = _coords(arm, qdot, "qdot").real
    xq, wq = twin._quadrature(arm[0].n_quad)
    chain = _chain(arm, qv, xq)
    E_kin = 0.5 * float(qd @ _mass_from_chain(arm, qv, chain, wq) @ qd)
    return E_kin, _potential(arm, qv, chain, wq)


# ---------------------------------------------------------------- fluid (sections 5, 10)

def _fluid(arm: tuple[ArmParams, ...], q: FloatArray, qdot: FloatArray, chain: list[_Section],
           wq: FloatArray) -> FloatArray:
    """tau_D: drag and lift on every slice of every section with its chain body velocity;
    top-plate drag only at the tip of section N (a zero tip Jacobian gives no plate force)."""
    tau = np.zeros(q.size)
    if not arm[0].in_water:
        return tau
    for j, (p, sec) in enumerate(zip(arm, chain)):
        J_tip = sec.J[-1] if j == len(arm) - 1 else np.zeros_like(sec.J[-1])
        tau += twin._fluid_from_kin(p, q[_cols(j)], qdot, sec.J[:-1], J_tip, wq)
    return tau


def fluid_force(ps: Arm, q: ArrayLike, qdot: ArrayLike) -> FloatArray:
    """tau_D (3N); the zero vector in air."""
    arm = check_arm(ps)
    qv = _coords(arm, q).real
    xq, wq = twin._quadrature(arm[0].n_quad)
    return _fluid(arm, qv, _coords(arm, qdot, "qdot").real, _chain(arm, qv, xq), wq)


# ---------------------------------------------------------------- equation of motion

def _damping(arm: tuple[ArmParams, ...]) -> FloatArray:
    """The diagonal of D_F = diag(d_1, d_1, d_1, ..., d_N, d_N, d_N)."""
    return np.repeat([p.d for p in arm], 3)


@dataclass(frozen=True)
class _State:
    """The terms of the equation of motion at one state, from one (complex-step) chain."""
    M: FloatArray
    b: FloatArray                    # right-hand side of M qddot = b
    parts: dict[str, FloatArray]     # Cqdot, G, tau_D, tau_tip
    chain: list[_Section]
    wq: FloatArray


def _state(ps: Arm, q: ArrayLike, qdot: ArrayLike, tau_e: ArrayLike,
           F_tip: ArrayLike | None) -> _State:
    """M and b = tau_e + tau_D + tau_tip - C qdot - D_F qdot - G (sections 6, 10)."""
    arm = check_arm(ps)
    qv = _coords(arm, q).real
    qd = _coords(arm, qdot, "qdot").real
    tau = _coords(arm, tau_e, "tau_e").real
    M, dM, chain = _mass_and_derivative(arm, qv)
    _, wq = twin._quadrature(arm[0].n_quad)
    parts = {
        "Cqdot": twin._christoffel(dM, qd) @ qd,
        "G": _G(arm, qv, chain, wq),
        "tau_D": _fluid(arm, qv, qd, chain, wq),
        "tau_tip": (np.zeros(qv.size) if F_tip is None
                    else np.asarray(F_tip, dtype=float) @ chain[-1].dpos[-1].T),
    }
    b = (tau + parts["tau_D"] + parts["tau_tip"] - parts["Cqdot"] - _damping(arm) * qd
         - parts["G"])
    return _State(M, b, parts, chain, wq)


def generalized_force(ps: Arm, q: ArrayLike, qdot: ArrayLike, tau_e: ArrayLike,
                      F_tip: ArrayLike | None = None) -> FloatArray:
    """tau_e + tau_D + tau_tip - C qdot - D_F qdot - G, the right-hand side of M qddot."""
    return _state(ps, q, qdot, tau_e, F_tip).b


def qddot(ps: Arm, q: ArrayLike, qdot: ArrayLike, tau_e: ArrayLike,
          F_tip: ArrayLike | None = None) -> FloatArray:
    """Solves M qddot = tau_e + tau_D + tau_tip - C qdot - D_F qdot - G (sections 6, 10)."""
    st = _state(ps, q, qdot, tau_e, F_tip)
    return np.asarray(np.linalg.solve(st.M, st.b), dtype=float)


def terms(ps: Arm, q: ArrayLike, qdot: ArrayLike, tau_e: ArrayLike,
          F_tip: ArrayLike | None = None) -> dict[str, Any]:
    """Every term at one state from one chain evaluation, for comparing another
    implementation: M, Cqdot, G, tau_D, tau_tip, qddot, E_kin, E_pot, p_tip."""
    arm = check_arm(ps)
    st = _state(arm, q, qdot, tau_e, F_tip)
    qv, qd = _coords(arm, q).real, _coords(arm, qdot, "qdot").real
    out: dict[str, Any] = {"M": st.M, **st.parts,
                           "qddot": np.asarray(np.linalg.solve(st.M, st.b), dtype=float),
                           "E_kin": 0.5 * float(qd @ st.M @ qd),
                           "E_pot": _potential(arm, qv, st.chain, st.wq),
                           "p_tip": st.chain[-1].pos[-1]}
    return out


# ---------------------------------------------------------------- simulation (scipy)

def rhs(ps: Arm, tau_e_fn: TauFn, F_tip_fn: TauFn | None = None
        ) -> Callable[[float, FloatArray], FloatArray]:
    """f(t, y) with y = (q, qdot) of 6N entries, for scipy solve_ivp."""
    arm = check_arm(ps)
    K = 3 * len(arm)

    def f(t: float, y: FloatArray) -> FloatArray:
        F = None if F_tip_fn is None else F_tip_fn(t)
        return np.concatenate([y[K:], qddot(arm, y[:K], y[K:], tau_e_fn(t), F)])
    return f


def simulate(ps: Arm, t_eval: ArrayLike, y0: ArrayLike, tau_e_fn: TauFn,
             F_tip_fn: TauFn | None = None, method: str = "Radau", rtol: float = 1e-10,
             atol: float = 1e-12, max_step: float = np.inf
             ) -> tuple[FloatArray, FloatArray, dict[str, Any]]:
    """Integrates with solve_ivp (Radau by default, for reference accuracy); Y is (len(t), 6N).

    info: nfev, njev, nlu, wall [s]. RuntimeError if the solver fails.
    """
    t = np.asarray(t_eval, dtype=float)
    start = time.perf_counter()
    res = solve_ivp(rhs(ps, tau_e_fn, F_tip_fn), (float(t[0]), float(t[-1])),
                    np.asarray(y0, dtype=float), method=method, t_eval=t, rtol=rtol, atol=atol,
                    max_step=max_step)
    if res.status != 0:
        raise RuntimeError(f"solve_ivp failed: {res.message}")
    info: dict[str, Any] = {"nfev": int(res.nfev), "njev": int(res.njev), "nlu": int(res.nlu),
                            "wall": time.perf_counter() - start}
    return res.t, res.y.T, info
