"""Kinematics of the numpy twin (docs/model.md sections 1-3)."""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from contarm.model import twin
from contarm.model.params import KINEMATICS_MSF, ArmParams

P = ArmParams()
RNG_STATES = np.random.default_rng(7).uniform(-0.01, 0.055, size=(6, 3))


def _rz(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _ry(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _fd_jacobian(p: ArmParams, q: np.ndarray, xi: float, h: float = 1e-7) -> np.ndarray:
    R0, _ = twin.pose(p, q, xi)
    J = np.zeros((6, 3))
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        Rp, pp = twin.pose(p, q + e, xi)
        Rm, pm = twin.pose(p, q - e, xi)
        J[:3, k] = R0.T @ (pp - pm) / (2 * h)
        A = R0.T @ (Rp - Rm) / (2 * h)
        J[3:, k] = 0.5 * np.array([A[2, 1] - A[1, 2], A[0, 2] - A[2, 0], A[1, 0] - A[0, 1]])
    return J


def test_shape_actuator_one_bends_away() -> None:
    s, phi, theta = twin.shape(P, [0.02, 0.0, 0.0])
    assert s == pytest.approx(P.L0 + 0.02 / 3)
    assert phi == pytest.approx(2 * 0.02 / (3 * P.r))
    assert theta == pytest.approx(math.pi)
    assert twin.shape(P, [0.01, 0.01, 0.01])[1:] == (0.0, 0.0)
    _, phi2, _ = twin.shape(P, [0.01, 0.03, -0.005])
    l1, l2, l3 = 0.01, 0.03, -0.005
    assert phi2**2 == pytest.approx(4 * (l1**2 + l2**2 + l3**2 - l1 * l2 - l1 * l3 - l2 * l3) / (9 * P.r**2))


@pytest.mark.parametrize("q", list(RNG_STATES))
def test_pose_equals_paper_product_form(q: np.ndarray) -> None:
    """R, p equal Rz(theta) Px(lambda) Ry(xi phi) Px(-lambda) Rz(theta)^T of eq. (1)."""
    s, phi, theta = twin.shape(P, q)
    lam = s / phi
    for xi in (0.0, 0.3, 1.0):
        T = np.eye(4)
        Rz = np.eye(4)
        Rz[:3, :3] = _rz(theta)
        Px = np.eye(4)
        Px[0, 3] = lam
        Ry = np.eye(4)
        Ry[:3, :3] = _ry(xi * phi)
        Pmx = np.eye(4)
        Pmx[0, 3] = -lam
        T = Rz @ Px @ Ry @ Pmx @ Rz.T
        R, pos = twin.pose(P, q, xi)
        np.testing.assert_allclose(R, T[:3, :3], atol=1e-13)
        np.testing.assert_allclose(pos, T[:3, 3], atol=1e-13)


@pytest.mark.parametrize("q", [[0.044, 0, 0], [0.044, 0.044, 0], [0.0, 0.07, -0.02], [0.01, 0.01, 0.01]])
def test_exact_rotation_orthogonal(q: list[float]) -> None:
    for xi in np.linspace(0, 1, 7):
        R, _ = twin.pose(P, q, xi)
        assert np.abs(R.T @ R - np.eye(3)).max() < 1e-14
        assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-14)


@pytest.mark.parametrize("order", [None, 1, 2, 5, 8, 16])
def test_body_jacobian_vs_finite_differences(order: int | None) -> None:
    p = P if order is None else P.with_(kinematics=KINEMATICS_MSF, msf_order=order)
    for q in list(RNG_STATES[:3]) + [np.array([0.044, 0.0, 0.0])]:
        for xi in (0.25, 1.0):
            J = twin.body_jacobian(p, q, xi)
            Jfd = _fd_jacobian(p, q, xi)
            assert np.abs(J - Jfd).max() < 1e-7 * np.abs(J).max()


def test_exact_jacobian_near_straight() -> None:
    """J is smooth through phi = 0 (series branch): phi = 0, 1e-9, 1e-5."""
    base = np.array([0.01, 0.01, 0.01])
    J0 = twin.body_jacobian(P, base, 1.0)
    assert np.all(np.isfinite(J0))
    np.testing.assert_allclose(J0, _fd_jacobian(P, base, 1.0), atol=1e-7 * np.abs(J0).max())
    for phi in (1e-9, 1e-5):
        q = base + np.array([-1.0, 0.5, 0.5]) * phi * P.r   # a = phi, b = 0
        assert twin.shape(P, q)[1] == pytest.approx(phi, rel=1e-5)
        J = twin.body_jacobian(P, q, 1.0)
        assert np.abs(J - J0).max() < 10 * phi * np.abs(J0).max()
        np.testing.assert_allclose(J, _fd_jacobian(P, q, 1.0), atol=1e-7 * np.abs(J).max())


def test_series_closed_form_switch_continuous(monkeypatch: pytest.MonkeyPatch) -> None:
    y0 = twin.SERIES_Y
    below = np.nextafter(y0, 0.0)
    lo = np.array(twin.shape_functions(np.array([below])))[:, 0]
    hi = np.array(twin.shape_functions(np.array([y0])))[:, 0]
    assert np.abs(lo - hi).max() < 4e-16 * np.abs(hi).max() + 1e-17
    # both branches agree over a band around the switch
    y = np.linspace(0.5 * y0, 2.0 * y0, 41)
    monkeypatch.setattr(twin, "SERIES_Y", 1e9)
    series = np.array(twin.shape_functions(y))
    monkeypatch.setattr(twin, "SERIES_Y", -1.0)
    closed = np.array(twin.shape_functions(y))
    rel = np.abs(series - closed) / np.abs(series)
    assert rel.max() < 1e-13
    # J across the switch: phi with x^2 = y0 at the tip
    monkeypatch.setattr(twin, "SERIES_Y", y0)
    d = np.array([-1.0, 0.5, 0.5]) * P.r * math.sqrt(y0)
    assert twin.shape(P, d)[1] ** 2 == pytest.approx(y0, rel=1e-14)
    Ja = twin.body_jacobian(P, d * (1 - 1e-15), 1.0)
    Jb = twin.body_jacobian(P, d * (1 + 1e-15), 1.0)
    assert np.abs(Ja - Jb).max() < 1e-13 * np.abs(Ja).max()


def test_msf_order16_close_to_exact_and_convergence() -> None:
    """msf converges to exact; prints the tip-position error against order."""
    print("\nmsf tip-position error |p_msf - p_exact| [m] against order")
    print("order " + " ".join(f"phi={v:<9}" for v in (0.5, 1.0, 2.0, 3.26)))
    rows = {}
    for order in (2, 4, 6, 8, 10, 12, 14, 16):
        pm = P.with_(kinematics=KINEMATICS_MSF, msf_order=order)
        errs = []
        for phi in (0.5, 1.0, 2.0, 3.26):
            q = np.array([1.5 * phi * P.r, 0.0, 0.0])
            errs.append(float(np.linalg.norm(twin.pose(pm, q, 1.0)[1] - twin.pose(P, q, 1.0)[1])))
        rows[order] = errs
        print(f"{order:5d} " + " ".join(f"{e:<13.3e}" for e in errs))
    assert rows[16][0] < 1e-15 and rows[16][1] < 1e-13 and rows[16][3] < 1e-7
    for col in range(4):   # monotone convergence
        errs = [rows[o][col] for o in sorted(rows)]
        assert all(b < a for a, b in zip(errs, errs[1:]) if a > 1e-15)
    q = np.array([0.03, 0.01, 0.02])
    R16, _ = twin.pose(P.with_(kinematics=KINEMATICS_MSF, msf_order=16), q, 0.8)
    assert np.abs(R16 - twin.pose(P, q, 0.8)[0]).max() < 1e-12


def test_msf_is_taylor_polynomial() -> None:
    """The msf error at q scaled by t behaves like t^(order+1) (total degree <= order)."""
    direction = np.array([0.012, -0.004, 0.007])
    for order in (3, 8):
        pm = P.with_(kinematics=KINEMATICS_MSF, msf_order=order)
        err = []
        for t in (0.5, 0.25):
            R, pos = twin.pose(pm, t * direction, 1.0)
            Re, pe = twin.pose(P, t * direction, 1.0)
            err.append(np.abs(np.concatenate([(R - Re).ravel(), (pos - pe) / P.L0])).max())
        assert err[0] / err[1] == pytest.approx(2.0 ** (order + 1), rel=0.15)


def test_model_md_claim_at_lmax() -> None:
    """docs/model.md section 2: the order-8 msf at l1 = l_max alone; each number the page gives
    is the computed one rounded to the digits the page shows."""
    text = " ".join((Path(__file__).resolve().parents[1] / "docs" / "model.md").read_text().split())
    claim = re.search(r"\\approx ([\d.]+)\$ rad\) the order-8 polynomial misses the tip's rotation by "
                      r"about ([\d.]+) in the entries of \$R\$ and its position by about ([\d.]+) mm, "
                      r"and \$\\Phi_R\^T\\Phi_R\$ differs from \$I\$ by about ([\d.]+)", text)
    assert claim, "the sentence of docs/model.md section 2 changed: update this test with it"
    q = np.array([P.l_max, 0.0, 0.0])
    Re, pe = twin.pose(P, q, 1.0)
    Rm, pm = twin.pose(P.with_(kinematics=KINEMATICS_MSF, msf_order=8), q, 1.0)
    computed = (twin.shape(P, q)[1], np.abs(Rm - Re).max(), 1e3 * float(np.linalg.norm(pm - pe)),
                np.abs(Rm.T @ Rm - np.eye(3)).max())
    for said, value in zip(claim.groups(), computed):
        digits = len(said.partition(".")[2])
        assert f"{value:.{digits}f}" == said, (said, value)


def test_relabelling_rotates_pose() -> None:
    q = np.array([0.03, 0.005, 0.012])
    qr = np.array([q[2], q[0], q[1]])   # actuator 1 -> 2 -> 3
    _, phi, theta = twin.shape(P, q)
    _, phir, thetar = twin.shape(P, qr)
    assert phir == pytest.approx(phi, rel=1e-14)
    assert math.remainder(thetar - theta - 2 * math.pi / 3, 2 * math.pi) == pytest.approx(0.0, abs=1e-13)
    Rz = _rz(2 * math.pi / 3)
    for p in (P, P.with_(kinematics=KINEMATICS_MSF)):
        R, pos = twin.pose(p, q, 0.6)
        Rr, posr = twin.pose(p, qr, 0.6)
        np.testing.assert_allclose(Rr, Rz @ R @ Rz.T, atol=1e-13)
        np.testing.assert_allclose(posr, Rz @ pos, atol=1e-15)
