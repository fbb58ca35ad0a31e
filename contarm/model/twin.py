"""Numpy twin of the continuum-arm model: an independent implementation of docs/model.md.

It serves two purposes: the test oracle for the C core (fmu_src/arm), and the baseline that a
researcher would write (numpy + scipy ``solve_ivp``). Its derivatives are obtained differently
from the C core:

- exact kinematics: the body Jacobian is analytic (angular part from the SO(3) right Jacobian,
  linear part from a hand-derived dp/dq), with the scalar shape functions evaluated by series
  below ``SERIES_Y`` (in x^2) and in closed form above;
- msf kinematics: ``T_Phi`` is built by truncated multivariate polynomial arithmetic in
  ``u = (s - L0, a, b)`` per quadrature node, and differentiated exactly through the monomial basis;
- dM/dq (Coriolis terms) by complex-step differentiation of M(q), which is holomorphic in q here.

Conventions: q, qdot, tau_e are length-3 arrays (l1, l2, l3) [m], SI units, angles in rad.
Every function takes ``p: ArmParams`` first.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Callable, Sequence

import numpy as np
import scipy.sparse
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from .params import KINEMATICS_EXACT, KINEMATICS_MSF, LIMIT_CONTINUOUS, LIMIT_PAPER, ArmParams

FloatArray = NDArray[np.float64]
AnyArray = NDArray[Any]  # real or complex (complex step)
TauFn = Callable[[float], ArrayLike]

SERIES_Y = 1.0        # x^2 below which f1, f2, f3 and their y-derivatives use the series
_N_SERIES = 18        # series terms (truncation below 1e-40 at x^2 = 1)
_H_CS = 1e-30         # complex-step size

__all__ = [
    "SERIES_Y", "curve_matrix", "shape", "bend_offsets", "shape_functions", "pose",
    "body_jacobian", "mass_matrix", "mass_matrix_derivative", "coriolis_matrix", "coriolis",
    "gravity_potential_force", "bending_force", "elastic_force", "elastic_energy", "G",
    "fluid_force", "qddot", "energy", "rhs", "simulate", "simulate_piecewise", "constant_input",
    "PiecewiseSolution",
]


# ---------------------------------------------------------------- section 1: curve parameters

def curve_matrix(p: ArmParams) -> FloatArray:
    """The linear map u = (s - L0, a, b) = A q of docs/model.md section 1."""
    r = p.r
    return np.array([
        [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0],
        [-2.0 / (3.0 * r), 1.0 / (3.0 * r), 1.0 / (3.0 * r)],
        [0.0, -1.0 / (math.sqrt(3.0) * r), 1.0 / (math.sqrt(3.0) * r)],
    ])


def shape(p: ArmParams, q: ArrayLike) -> tuple[float, float, float]:
    """(s, phi, theta) of docs/model.md section 1; theta = 0 when phi == 0."""
    l1, l2, l3 = (float(v) for v in np.asarray(q, dtype=float))
    s = p.L0 + (l1 + l2 + l3) / 3.0
    a = (l2 + l3 - 2.0 * l1) / (3.0 * p.r)
    b = (l3 - l2) / (math.sqrt(3.0) * p.r)
    phi = math.hypot(a, b)
    theta = math.atan2(b, a) if phi != 0.0 else 0.0
    return s, phi, theta


def bend_offsets(p: ArmParams, phi: float, theta: float) -> FloatArray:
    """Joint offsets q with zero mean that give bending angle phi in plane theta: the
    inverse of ``shape`` (a = phi cos theta, b = phi sin theta, l1 + l2 + l3 = 0)."""
    a, b = phi * np.cos(theta), phi * np.sin(theta)
    l1 = -a * p.r
    l2 = p.r * (a / 2 - np.sqrt(3) * b / 2)
    l3 = p.r * (a / 2 + np.sqrt(3) * b / 2)
    return np.array([l1, l2, l3])


# ---------------------------------------------------------------- section 2: shape functions

def _series_coefficients() -> tuple[FloatArray, FloatArray, FloatArray]:
    n = np.arange(_N_SERIES)
    sign = (-1.0) ** n
    c1 = sign / np.array([math.factorial(2 * k + 1) for k in n], dtype=float)
    c2 = sign / np.array([math.factorial(2 * k + 2) for k in n], dtype=float)
    c3 = sign / np.array([math.factorial(2 * k + 3) for k in n], dtype=float)
    return c1, c2, c3


_C1, _C2, _C3 = _series_coefficients()
_DN = np.arange(1, _N_SERIES)
# columns: f1, f2, f3, df1/dy, df2/dy as power series in y
_SERIES = np.stack([_C1, _C2, _C3, np.append(_DN * _C1[1:], 0.0), np.append(_DN * _C2[1:], 0.0)],
                   axis=1)


def _powers(y: AnyArray) -> AnyArray:
    """y^0 .. y^(_N_SERIES-1) along a new last axis."""
    out = np.empty(y.shape + (_N_SERIES,), dtype=y.dtype)
    out[..., 0] = 1.0
    for k in range(1, _N_SERIES):
        out[..., k] = out[..., k - 1] * y
    return out


def shape_functions(y: ArrayLike) -> tuple[AnyArray, AnyArray, AnyArray, AnyArray, AnyArray]:
    """f1, f2, f3 and df1/dy, df2/dy as functions of y = x^2 (docs/model.md section 2).

    f1 = sin(x)/x, f2 = (1 - cos x)/x^2, f3 = (1 - f1)/x^2 = (x - sin x)/x^3. Series for
    Re(y) < SERIES_Y, closed form above; holomorphic in y (complex input allowed).
    """
    y = np.asarray(y)
    dtype = np.result_type(y.dtype, np.float64)
    y = y.astype(dtype)
    small = y.real < SERIES_Y
    s1, s2, s3, s1d, s2d = np.moveaxis(_powers(np.where(small, y, 0.0)) @ _SERIES, -1, 0)
    # closed form, evaluated on a safe argument where the series is used
    ys = np.where(small, SERIES_Y + 1.0, y)
    x = np.sqrt(ys)
    sx, cx, sh = np.sin(x), np.cos(x), np.sin(0.5 * x)
    k1 = sx / x
    k2 = 2.0 * (sh / x) ** 2
    k3 = (x - sx) / (x * ys)
    k1d = (x * cx - sx) / (2.0 * x * ys)
    k2d = (x * sx - 4.0 * sh * sh) / (2.0 * ys * ys)

    def pick(series: AnyArray, closed: AnyArray) -> AnyArray:
        return np.where(small, series, closed)

    return pick(s1, k1), pick(s2, k2), pick(s3, k3), pick(s1d, k1d), pick(s2d, k2d)


# ---------------------------------------------------------------- section 2: kinematics

def _hat(w: AnyArray) -> AnyArray:
    """[w]x for w of shape (..., 3)."""
    z = np.zeros_like(w[..., 0])
    return np.stack([
        np.stack([z, -w[..., 2], w[..., 1]], axis=-1),
        np.stack([w[..., 2], z, -w[..., 0]], axis=-1),
        np.stack([-w[..., 1], w[..., 0], z], axis=-1),
    ], axis=-2)


def _vee_skew(a: AnyArray) -> AnyArray:
    """vee of the skew part of a (..., 3, 3) matrix (docs/model.md section 3)."""
    return 0.5 * np.stack([
        a[..., 2, 1] - a[..., 1, 2],
        a[..., 0, 2] - a[..., 2, 0],
        a[..., 1, 0] - a[..., 0, 1],
    ], axis=-1)


@dataclass(frozen=True)
class _Kin:
    """Kinematics at nodes: shapes (..., n, 3, 3), (..., n, 3), (..., n, 3, 3), (..., n, 6, 3)."""
    R: AnyArray
    pos: AnyArray
    dpos: AnyArray   # dpos[..., i, k] = d p_i / d q_k
    J: AnyArray      # body Jacobian rows (v, omega)


def _kin_exact(p: ArmParams, q: AnyArray, xi: FloatArray) -> _Kin:
    """Closed-form kinematics (section 2) and analytic body Jacobian (section 3).

    omega = J_r(w) dw/dq with the SO(3) right Jacobian J_r = I - f2 [w]x + f3 [w]x^2;
    v = R^T dp/dq with dp/dq differentiated by hand (chain rule through y = x^2).
    """
    A = curve_matrix(p)
    u = q @ A.T                                   # (..., 3)
    s = (p.L0 + u[..., 0])[..., None]             # (..., 1)
    a = u[..., 1][..., None]
    b = u[..., 2][..., None]
    y = xi**2 * (a * a + b * b)                   # (..., n)
    f1, f2, f3, f1d, f2d = shape_functions(y)
    zero = np.zeros_like(y)
    w = np.stack([-xi * b + zero, xi * a + zero, zero], axis=-1)   # (..., n, 3)
    W = _hat(w)
    W2 = W @ W
    eye = np.eye(3)
    R = eye + f1[..., None, None] * W + f2[..., None, None] * W2
    pos = np.stack([s * xi**2 * f2 * a, s * xi**2 * f2 * b, s * xi * f1], axis=-1)
    # derivatives with respect to q_k (last axis k)
    ds, da, db = A[0], A[1], A[2]                 # (3,)
    dy = 2.0 * xi[:, None] ** 2 * (a[..., None] * da + b[..., None] * db)   # (..., n, 3)
    X2 = (xi**2)[:, None]
    px = (ds * X2 * (f2 * a)[..., None]
          + (s * xi**2)[..., None] * (f2d[..., None] * dy * a[..., None] + f2[..., None] * da))
    py = (ds * X2 * (f2 * b)[..., None]
          + (s * xi**2)[..., None] * (f2d[..., None] * dy * b[..., None] + f2[..., None] * db))
    pz = ds * xi[:, None] * f1[..., None] + (s * xi)[..., None] * f1d[..., None] * dy
    dpos = np.stack([px, py, pz], axis=-2)        # (..., n, 3, 3)
    dw = np.stack([-np.outer(xi, db), np.outer(xi, da), np.zeros((xi.size, 3))], axis=-2)  # (n,3,3)
    Jr = eye - f2[..., None, None] * W + f3[..., None, None] * W2
    omega = Jr @ dw
    v = np.swapaxes(R, -1, -2) @ dpos
    return _Kin(R, pos, dpos, np.concatenate([v, omega], axis=-2))


# ---- msf: truncated multivariate polynomials in u = (s - L0, a, b)

@dataclass(frozen=True)
class _Basis:
    """Monomials u^e, |e| <= order, and the truncated product table."""
    exps: NDArray[np.int64]          # (nmon, 3)
    i1: NDArray[np.int64]            # pair tables for the product
    i2: NDArray[np.int64]
    scatter: Any                     # sparse (nmon, npairs)

    @property
    def nmon(self) -> int:
        return int(self.exps.shape[0])

    def index(self, e: tuple[int, int, int]) -> int:
        hits = np.nonzero((self.exps == np.array(e)).all(axis=1))[0]
        return int(hits[0])


@lru_cache(maxsize=None)
def _basis(order: int) -> _Basis:
    exps = [(i, j, k) for d in range(order + 1) for i in range(d, -1, -1)
            for j in range(d - i, -1, -1) for k in [d - i - j]]
    e = np.array(exps, dtype=np.int64)
    index = {t: m for m, t in enumerate(exps)}
    deg = e.sum(axis=1)
    i1, i2, tgt = [], [], []
    for m1 in range(len(exps)):
        for m2 in np.nonzero(deg <= order - deg[m1])[0]:
            i1.append(m1)
            i2.append(int(m2))
            k1, k2, k3 = (int(v) for v in e[m1] + e[m2])
            tgt.append(index[(k1, k2, k3)])
    n_pairs = len(i1)
    scatter = scipy.sparse.csr_matrix(
        (np.ones(n_pairs), (np.array(tgt), np.arange(n_pairs))), shape=(len(exps), n_pairs))
    return _Basis(e, np.array(i1), np.array(i2), scatter)


def _pmul(B: _Basis, x: FloatArray, y: FloatArray) -> FloatArray:
    """Product of polynomials (coefficient arrays (..., nmon)), truncated to total degree."""
    lead = x.shape[:-1]
    prod = (x[..., B.i1] * y[..., B.i2]).reshape(-1, B.i1.size)
    return np.asarray(B.scatter @ prod.T).T.reshape(*lead, B.nmon)


@lru_cache(maxsize=64)
def _msf_coefficients(order: int, L0: float, xi: tuple[float, ...]) -> tuple[FloatArray, FloatArray]:
    """Coefficients of T_Phi in u = (s - L0, a, b): R as (nmon, n*9), p as (nmon, n*3).

    T_Phi is the Taylor polynomial of T(xi, q) of total degree <= order (docs/model.md section 2),
    composed by truncated polynomial arithmetic from the series of f1, f2.
    """
    B = _basis(order)
    xs = np.asarray(xi, dtype=float)[:, None]
    n = xs.shape[0]

    def const(val: float) -> FloatArray:
        c = np.zeros((n, B.nmon))
        c[:, 0] = val
        return c

    def var(v: int) -> FloatArray:
        c = np.zeros((n, B.nmon))
        unit = [0, 0, 0]
        unit[v] = 1
        c[:, B.index((unit[0], unit[1], unit[2]))] = 1.0
        return c

    def mul(x: FloatArray, y: FloatArray) -> FloatArray:
        return _pmul(B, x, y)

    sig, a, b = var(0), var(1), var(2)
    zero = const(0.0)
    y = xs**2 * (mul(a, a) + mul(b, b))
    f1, f2 = zero.copy(), zero.copy()
    ypow = const(1.0)
    for k in range(order // 2 + 1):
        f1 = f1 + _C1[k] * ypow
        f2 = f2 + _C2[k] * ypow
        ypow = mul(ypow, y)
    w = [-xs * b, xs * a, zero]
    W = [[zero, -w[2], w[1]], [w[2], zero, -w[0]], [-w[1], w[0], zero]]
    W2 = [[mul(W[i][0], W[0][j]) + mul(W[i][1], W[1][j]) + mul(W[i][2], W[2][j]) for j in range(3)]
          for i in range(3)]
    R = [[(const(1.0) if i == j else zero) + mul(f1, W[i][j]) + mul(f2, W2[i][j])
          for j in range(3)] for i in range(3)]
    s = const(L0) + sig
    pos = [mul(s, xs**2 * mul(f2, a)), mul(s, xs**2 * mul(f2, b)), mul(s, xs * f1)]
    Rc = np.stack([np.stack(row, axis=1) for row in R], axis=1)   # (n, 3, 3, nmon)
    Pc = np.stack(pos, axis=1)                                     # (n, 3, nmon)
    # as matrices (nmon, 9 n) and (nmon, 3 n) for evaluation by matrix products
    return np.ascontiguousarray(Rc.reshape(n * 9, -1).T), np.ascontiguousarray(Pc.reshape(n * 3, -1).T)


def _monomials(B: _Basis, u: AnyArray) -> tuple[AnyArray, AnyArray]:
    """u^e (..., nmon) and d(u^e)/du_v (..., nmon, 3)."""
    e = B.exps
    powers = [u[..., v][..., None] ** e[:, v] for v in range(3)]
    mv = powers[0] * powers[1] * powers[2]
    dcols = []
    for v in range(3):
        dv = e[:, v] * u[..., v][..., None] ** np.maximum(e[:, v] - 1, 0)
        others = [powers[t] for t in range(3) if t != v]
        dcols.append(dv * others[0] * others[1])
    return mv, np.stack(dcols, axis=-1)


def _dot(x: AnyArray, m: FloatArray) -> AnyArray:
    """x @ m for real m, with complex x split so that BLAS does the work."""
    if np.iscomplexobj(x):
        return (x.real @ m) + 1j * (x.imag @ m)
    return x @ m


def _kin_msf(p: ArmParams, q: AnyArray, xi: FloatArray) -> _Kin:
    """Modal (msf) kinematics: the truncated Taylor polynomial T_Phi, exact derivatives."""
    B = _basis(p.msf_order)
    Rm, Pm = _msf_coefficients(p.msf_order, float(p.L0), tuple(float(v) for v in xi))
    A = curve_matrix(p)
    mv, dmv_u = _monomials(B, q @ A.T)
    dmv = dmv_u @ A                                                 # (..., nmon, 3) d/dq_k
    n = xi.size
    lead = mv.shape[:-1]
    R = _dot(mv, Rm).reshape(*lead, n, 3, 3)
    pos = _dot(mv, Pm).reshape(*lead, n, 3)
    dmv_k = np.swapaxes(dmv, -1, -2)                                # (..., 3, nmon)
    dR = np.moveaxis(_dot(dmv_k, Rm).reshape(*lead, 3, n, 3, 3), -4, -3)   # (..., n, k, 3, 3)
    dpos = np.moveaxis(_dot(dmv_k, Pm).reshape(*lead, 3, n, 3), -3, -1)    # (..., n, 3, k)
    Rt = np.swapaxes(R, -1, -2)
    v = Rt @ dpos
    omega = np.swapaxes(_vee_skew(Rt[..., None, :, :] @ dR), -1, -2)   # (..., n, 3, k)
    return _Kin(R, pos, dpos, np.concatenate([v, omega], axis=-2))


def _kin(p: ArmParams, q: AnyArray, xi: FloatArray) -> _Kin:
    if p.kinematics == KINEMATICS_EXACT:
        return _kin_exact(p, q, xi)
    if p.kinematics == KINEMATICS_MSF:
        if not 1 <= p.msf_order <= 16:
            raise ValueError(f"msf_order = {p.msf_order}: must be in 1..16")
        return _kin_msf(p, q, xi)
    raise ValueError(f"kinematics = {p.kinematics}: must be 0 (exact) or 1 (msf)")


def pose(p: ArmParams, q: ArrayLike, xi: float) -> tuple[FloatArray, FloatArray]:
    """(R 3x3, p 3) of the slice at xi (docs/model.md section 2, in the chosen kinematics mode)."""
    k = _kin(p, np.asarray(q, dtype=float), np.array([float(xi)]))
    return k.R[0], k.pos[0]


def body_jacobian(p: ArmParams, q: ArrayLike, xi: float) -> FloatArray:
    """J (6x3), column k = (R^T dp/dq_k, vee(R^T dR/dq_k)) (docs/model.md section 3)."""
    return _kin(p, np.asarray(q, dtype=float), np.array([float(xi)])).J[0]


# ---------------------------------------------------------------- section 3: mass

@lru_cache(maxsize=None)
def _quadrature(n: int) -> tuple[FloatArray, FloatArray]:
    """Gauss-Legendre nodes and weights on [0, 1]."""
    if not 1 <= n <= 64:
        raise ValueError(f"n_quad = {n}: must be in 1..64")
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


def _mass(p: ArmParams, q: AnyArray) -> AnyArray:
    """m(q) = m0 + rho_w pi r_h^2 (3 L0 + l1 + l2 + l3)."""
    return p.m0 + p.rho_w * math.pi * p.r_h**2 * (3.0 * p.L0 + q[..., 0] + q[..., 1] + q[..., 2])


def _mass_from_kin(p: ArmParams, q: AnyArray, J: AnyArray, wq: FloatArray) -> AnyArray:
    """M of section 3 (+ added mass of section 5) from J at the quadrature nodes."""
    diag = np.array([1.0, 1.0, 1.0, p.r**2 / 4.0, p.r**2 / 4.0, p.r**2 / 2.0])
    Jt = np.swapaxes(J, -1, -2)
    M = _mass(p, q)[..., None, None] * np.einsum("n,...nij,...njk->...ik", wq, Jt * diag, J)
    if p.added_mass and p.in_water:
        s = p.L0 + (q[..., 0] + q[..., 1] + q[..., 2]) / 3.0
        Jxy = J[..., :2, :]
        Ma = np.einsum("n,...nji,...njk->...ik", wq, Jxy, Jxy)
        M = M + (p.rho_w * math.pi * p.r**2 * p.C_a * s)[..., None, None] * Ma
    return M


def _mass_and_derivative(p: ArmParams, q: FloatArray) -> tuple[FloatArray, FloatArray, _Kin]:
    """M, dM (dM[k] = dM/dq_k, by complex step) and the real kinematics at nodes + tip."""
    xq, wq = _quadrature(p.n_quad)
    xi = np.append(xq, 1.0)
    qc = q.astype(complex) + 1j * _H_CS * np.eye(3)               # (3, 3): batch of 3 steps
    kin = _kin(p, qc, xi)
    Mc = _mass_from_kin(p, qc, kin.J[:, :-1], wq)
    M = Mc[0].real
    dM = Mc.imag / _H_CS
    real = _Kin(kin.R[0].real, kin.pos[0].real, kin.dpos[0].real, kin.J[0].real)
    return M, dM, real


def mass_matrix(p: ArmParams, q: ArrayLike) -> FloatArray:
    """M(q) (section 3); includes the added mass if p.added_mass and p.in_water."""
    q = np.asarray(q, dtype=float)
    xq, wq = _quadrature(p.n_quad)
    return _mass_from_kin(p, q, _kin(p, q, xq).J, wq)


def mass_matrix_derivative(p: ArmParams, q: ArrayLike) -> FloatArray:
    """dM (3, 3, 3) with dM[k] = dM/dq_k, by complex-step differentiation of M(q)."""
    return _mass_and_derivative(p, np.asarray(q, dtype=float))[1]


# ---------------------------------------------------------------- section 6: Coriolis

def _christoffel(dM: FloatArray, qdot: FloatArray) -> FloatArray:
    """C_ij = sum_k Gamma_ijk qdot_k, Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)/2."""
    # dM[k, i, j] = dM_ij / dq_k
    t1 = np.einsum("kij,k->ij", dM, qdot)
    t2 = np.einsum("jik,k->ij", dM, qdot)
    t3 = np.einsum("ijk,k->ij", dM, qdot)
    return 0.5 * (t1 + t2 - t3)


def coriolis_matrix(p: ArmParams, q: ArrayLike, qdot: ArrayLike) -> FloatArray:
    """C(q, qdot) of section 6 (Christoffel form)."""
    return _christoffel(mass_matrix_derivative(p, q), np.asarray(qdot, dtype=float))


def coriolis(p: ArmParams, q: ArrayLike, qdot: ArrayLike) -> FloatArray:
    """C(q, qdot) qdot."""
    qdot = np.asarray(qdot, dtype=float)
    return coriolis_matrix(p, q, qdot) @ qdot


# ---------------------------------------------------------------- section 4: potential

def _rho_env(p: ArmParams) -> float:
    return p.rho_w if p.in_water else 0.0


def _gravity_from_kin(p: ArmParams, q: FloatArray, kin: _Kin, wq: FloatArray) -> tuple[float, FloatArray]:
    """P_gb and dP_gb/dq from the kinematics at the quadrature nodes."""
    g = np.asarray(p.g_vec, dtype=float)
    s = p.L0 + q.sum() / 3.0
    m_eff = float(_mass(p, q)) - _rho_env(p) * math.pi * p.r**2 * s
    dm_eff = p.rho_w * math.pi * p.r_h**2 - _rho_env(p) * math.pi * p.r**2 / 3.0   # per q_k
    height = float(wq @ (-(kin.pos @ g)))
    dheight = -np.einsum("n,nik,i->k", wq, kin.dpos, g)
    return m_eff * height, dm_eff * height + m_eff * dheight


def gravity_potential_force(p: ArmParams, q: ArrayLike) -> FloatArray:
    """dP_gb/dq (section 4, gravity and buoyancy)."""
    q = np.asarray(q, dtype=float)
    xq, wq = _quadrature(p.n_quad)
    return _gravity_from_kin(p, q, _kin(p, q, xq), wq)[1]


def bending_force(p: ArmParams, q: ArrayLike) -> FloatArray:
    """dP_b/dq with P_b = K_b (a^2 + b^2)/8 (section 4, eq. 14)."""
    A = curve_matrix(p)
    u = A @ np.asarray(q, dtype=float)
    return p.K_b / 4.0 * (u[1] * A[1] + u[2] * A[2])


def elastic_force(p: ArmParams, q: ArrayLike) -> FloatArray:
    """F_i(l_i) of section 4 for the chosen limit law (eq. 12-13)."""
    l = np.asarray(q, dtype=float)
    if p.limit_law == LIMIT_CONTINUOUS:
        return p.k1 * l + (p.k2 - p.k1) * (np.maximum(0.0, l - p.l_max) + np.minimum(0.0, l - p.l_min))
    if p.limit_law == LIMIT_PAPER:
        return np.where((l >= p.l_min) & (l <= p.l_max), p.k1, p.k2) * l
    raise ValueError(f"limit_law = {p.limit_law}: must be 0 (continuous) or 1 (paper)")


def elastic_energy(p: ArmParams, q: ArrayLike) -> float:
    """P_e = sum_i integral_0^{l_i} F_i (section 9)."""
    l = np.asarray(q, dtype=float)
    hi, lo = p.l_max, p.l_min
    if p.limit_law == LIMIT_CONTINUOUS:
        extra = (np.maximum(0.0, l - hi) ** 2 - max(0.0, -hi) ** 2
                 + np.minimum(0.0, l - lo) ** 2 - min(0.0, -lo) ** 2) / 2.0
    elif p.limit_law == LIMIT_PAPER:
        # integral_0^l u 1[u > hi] du + integral_0^l u 1[u < lo] du
        up = lambda x: (np.maximum(x, hi) ** 2 - hi**2) / 2.0    # noqa: E731
        dn = lambda x: (np.minimum(x, lo) ** 2 - lo**2) / 2.0    # noqa: E731
        extra = up(l) - up(0.0) + dn(l) - dn(0.0)
    else:
        raise ValueError(f"limit_law = {p.limit_law}: must be 0 (continuous) or 1 (paper)")
    return float(np.sum(p.k1 * l**2 / 2.0 + (p.k2 - p.k1) * extra))


def G(p: ArmParams, q: ArrayLike) -> FloatArray:
    """G = dP_gb/dq + dP_b/dq + F (section 6)."""
    return gravity_potential_force(p, q) + bending_force(p, q) + elastic_force(p, q)


# ---------------------------------------------------------------- section 5: fluid

def _fluid_from_kin(p: ArmParams, q: FloatArray, qdot: FloatArray, J: FloatArray,
                    J_tip: FloatArray, wq: FloatArray) -> FloatArray:
    """tau_D of eq. 19-21: drag (eq. 17) and lift (eq. 18) in their literal form, top plate."""
    if not p.in_water:
        return np.zeros(3)
    s = p.L0 + q.sum() / 3.0
    v = J[:, :3, :] @ qdot                              # (n, 3) body linear velocity
    vx, vy, vz = v[:, 0], v[:, 1], v[:, 2]
    U = np.sqrt(vx**2 + vy**2 + vz**2)
    vn = np.hypot(vx, vy)
    ok = (U > 0.0) & (vn > 0.0)
    Us = np.where(ok, U, 1.0)
    vns = np.where(ok, vn, 1.0)
    sin_a, cos_a = vn / Us, vz / Us
    CD = p.C_f + p.C_n * sin_a**3
    CL = p.C_n * sin_a**2 * cos_a
    ez = np.array([0.0, 0.0, 1.0])
    v_perp = (vz[:, None] * v - (U**2)[:, None] * ez) / vns[:, None]
    k = -p.rho_w / 2.0 * math.pi * p.r * s
    dF = k * (CD[:, None] * U[:, None] * v + CL[:, None] * U[:, None] * v_perp)
    # where vn = 0 (or U = 0) only the skin-friction drag remains (the limit of the law)
    dF = np.where(ok[:, None], dF, k * p.C_f * U[:, None] * v)
    tau = np.einsum("n,nik,ni->k", wq, J[:, :3, :], dF)
    vz_tip = float(J_tip[2] @ qdot)
    F_top = -p.rho_w / 2.0 * math.pi * p.r**2 * p.C_top * abs(vz_tip) * vz_tip
    return tau + J_tip[2] * F_top


def fluid_force(p: ArmParams, q: ArrayLike, qdot: ArrayLike) -> FloatArray:
    """tau_D (section 5); the zero vector in air."""
    q = np.asarray(q, dtype=float)
    qdot = np.asarray(qdot, dtype=float)
    if not p.in_water:
        return np.zeros(3)
    xq, wq = _quadrature(p.n_quad)
    kin = _kin(p, q, np.append(xq, 1.0))
    return _fluid_from_kin(p, q, qdot, kin.J[:-1], kin.J[-1], wq)


# ---------------------------------------------------------------- section 6: equation of motion

def qddot(p: ArmParams, q: ArrayLike, qdot: ArrayLike, tau_e: ArrayLike) -> FloatArray:
    """Solves M qddot = tau_e + tau_D - C qdot - D_F qdot - G (section 6)."""
    q = np.asarray(q, dtype=float)
    qdot = np.asarray(qdot, dtype=float)
    M, dM, kin = _mass_and_derivative(p, q)
    xq, wq = _quadrature(p.n_quad)
    body = _Kin(kin.R[:-1], kin.pos[:-1], kin.dpos[:-1], kin.J[:-1])
    Gq = _gravity_from_kin(p, q, body, wq)[1] + bending_force(p, q) + elastic_force(p, q)
    tau_D = _fluid_from_kin(p, q, qdot, body.J, kin.J[-1], wq)
    Cqd = _christoffel(dM, qdot) @ qdot
    rhs_ = np.asarray(tau_e, dtype=float) + tau_D - Cqd - p.d * qdot - Gq
    return np.linalg.solve(M, rhs_)


def energy(p: ArmParams, q: ArrayLike, qdot: ArrayLike) -> tuple[float, float]:
    """(E_kin, E_pot), E_pot = P_gb + P_b + P_e (sections 4 and 9)."""
    q = np.asarray(q, dtype=float)
    qdot = np.asarray(qdot, dtype=float)
    xq, wq = _quadrature(p.n_quad)
    kin = _kin(p, q, xq)
    E_kin = 0.5 * float(qdot @ _mass_from_kin(p, q, kin.J, wq) @ qdot)
    u = curve_matrix(p) @ q
    P_b = p.K_b * (u[1] ** 2 + u[2] ** 2) / 8.0
    P_gb = _gravity_from_kin(p, q, kin, wq)[0]
    return E_kin, P_gb + P_b + elastic_energy(p, q)


# ---------------------------------------------------------------- simulation (scipy)

def constant_input(tau: ArrayLike) -> TauFn:
    """tau_e_fn returning a constant vector."""
    value = np.asarray(tau, dtype=float).copy()
    return lambda t: value


def rhs(p: ArmParams, tau_e_fn: TauFn) -> Callable[[float, FloatArray], FloatArray]:
    """f(t, y) with y = (q, qdot), for scipy solve_ivp."""
    def f(t: float, y: FloatArray) -> FloatArray:
        return np.concatenate([y[3:], qddot(p, y[:3], y[3:], tau_e_fn(t))])
    return f


def simulate(p: ArmParams, t_eval: ArrayLike, y0: ArrayLike, tau_e_fn: TauFn,
             method: str = "Radau", rtol: float = 1e-10, atol: float = 1e-12,
             first_step: float | None = None, max_step: float = np.inf,
             dense: bool = False) -> tuple[FloatArray, FloatArray, dict[str, Any]]:
    """Integrates from t_eval[0] to t_eval[-1] with solve_ivp; Y has shape (len(t), 6).

    info: nfev, njev, nlu, wall [s], status, message, and 'sol' (dense output) if dense.
    """
    t_eval = np.asarray(t_eval, dtype=float)
    kw: dict[str, Any] = dict(method=method, rtol=rtol, atol=atol, max_step=max_step,
                              dense_output=dense, t_eval=t_eval)
    if first_step is not None:
        kw["first_step"] = first_step
    start = time.perf_counter()
    res = solve_ivp(rhs(p, tau_e_fn), (float(t_eval[0]), float(t_eval[-1])),
                    np.asarray(y0, dtype=float), **kw)
    wall = time.perf_counter() - start
    info: dict[str, Any] = {"nfev": int(res.nfev), "njev": int(res.njev), "nlu": int(res.nlu),
                            "wall": wall, "status": int(res.status), "message": res.message,
                            "nsteps": int(res.t.size)}
    if dense:
        info["sol"] = res.sol
    if res.status != 0:
        raise RuntimeError(f"solve_ivp failed: {res.message}")
    return res.t, res.y.T, info


class PiecewiseSolution:
    """Dense output over consecutive segments: sol(t) -> (6,) or (6, len(t))."""

    def __init__(self, edges: Sequence[float], sols: Sequence[Any]) -> None:
        self.edges = np.asarray(edges, dtype=float)
        self.sols = list(sols)

    def __call__(self, t: ArrayLike) -> FloatArray:
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        seg = np.clip(np.searchsorted(self.edges, tt, side="right") - 1, 0, len(self.sols) - 1)
        out = np.empty((6, tt.size))
        for i, sol in enumerate(self.sols):
            sel = seg == i
            if sel.any():
                out[:, sel] = sol(tt[sel])
        return out[:, 0] if np.ndim(t) == 0 else out


def simulate_piecewise(p: ArmParams, t_eval: ArrayLike, y0: ArrayLike,
                       switch_times: Sequence[float], tau_values: ArrayLike,
                       method: str = "Radau", rtol: float = 1e-10, atol: float = 1e-12,
                       first_step: float | None = None, max_step: float = np.inf,
                       dense: bool = False) -> tuple[FloatArray, FloatArray, dict[str, Any]]:
    """Piecewise-constant input: tau_values[0] before switch_times[0], tau_values[i] after
    switch_times[i-1]. solve_ivp restarts at every switch. Step of (25,0,0) N at 0.2 s:
    ``simulate_piecewise(p, t, y0, [0.2], [[0, 0, 0], [25, 0, 0]])``.

    Output at a switch time is the state at the switch (continuous). info sums the counters
    of the segments; info['sol'] is a PiecewiseSolution if dense.
    """
    t_eval = np.asarray(t_eval, dtype=float)
    taus = np.atleast_2d(np.asarray(tau_values, dtype=float))
    t0, t1 = float(t_eval[0]), float(t_eval[-1])
    if taus.shape != (len(switch_times) + 1, 3):
        raise ValueError("tau_values must have len(switch_times) + 1 rows of 3")
    edges = [t0] + [float(ts) for ts in switch_times if t0 < ts < t1] + [t1]
    first = sum(1 for ts in switch_times if ts <= t0)
    y = np.asarray(y0, dtype=float)
    ts_out: list[FloatArray] = []
    ys_out: list[FloatArray] = []
    info: dict[str, Any] = {"nfev": 0, "njev": 0, "nlu": 0, "wall": 0.0, "nsteps": 0}
    sols = []
    for i in range(len(edges) - 1):
        a, b = edges[i], edges[i + 1]
        last = i == len(edges) - 2
        pts = t_eval[(t_eval >= a) & ((t_eval < b) | last)]
        seg_t = np.unique(np.concatenate([[a], pts, [b]]))
        _, Y, inf = simulate(p, seg_t, y, constant_input(taus[first + i]), method=method,
                             rtol=rtol, atol=atol, first_step=first_step, max_step=max_step,
                             dense=dense)
        for key in ("nfev", "njev", "nlu", "wall", "nsteps"):
            info[key] += inf[key]
        ts_out.append(pts)
        ys_out.append(Y[np.searchsorted(seg_t, pts)])
        y = Y[-1]
        if dense:
            sols.append(inf["sol"])
    if dense:
        info["sol"] = PiecewiseSolution(edges[:-1], sols)
    return np.concatenate(ts_out), np.concatenate(ys_out), info
