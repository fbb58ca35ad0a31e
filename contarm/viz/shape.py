"""The arm's shape from recorded joint coordinates, with the core's own kinematics.

``arm_shape(sections, l)`` gives, for every sample of ``l`` (3N per sample, section-major),
the backbone of each section at ``n_points`` values of xi in [0, 1], its frames, the three
actuator lines (``p + r_j R (cos alpha_i, sin alpha_i, 0)``, docs/model.md section 11) and the
plates (the base plate and each section's end plate, centre and rim). The poses are the C
core's ``arm_chain_pose`` (``contarm.model.core.Chain``), in the kinematics of the
parameters (exact or msf), so a picture and the simulation cannot disagree.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model.params import ArmParams

FloatArray = NDArray[np.float64]
ALPHA = tuple(2.0 * math.pi * i / 3.0 for i in range(3))     # actuator angles about z


@dataclass(frozen=True)
class ArmShape:
    """Shapes of T samples of an arm of N sections (axes: sample, section, point, xyz)."""
    xi: FloatArray             # (P,) the curve parameters of the points
    backbone: FloatArray       # (T, N, P, 3) p_w,j(xi) [m]
    frames: FloatArray         # (T, N, P, 3, 3) R_w,j(xi)
    actuators: FloatArray      # (T, N, 3, P, 3) actuator i of section j
    plate_centres: FloatArray  # (T, N + 1, 3) base plate, then each section's end plate
    plate_rims: FloatArray     # (T, N + 1, K, 3) a circle of radius r through the actuators

    @property
    def n_sections(self) -> int:
        return int(self.backbone.shape[1])

    @property
    def tip(self) -> FloatArray:
        """(T, 3) the tip of the last section (p_tip)."""
        return self.backbone[:, -1, -1]

    @property
    def ends(self) -> FloatArray:
        """(T, 3N) the end plate centre of every section (the FMU output p_end)."""
        return self.plate_centres[:, 1:].reshape(len(self.backbone), -1)

    def bounds(self) -> tuple[FloatArray, FloatArray]:
        """(low, high) corners of a box holding every point of every sample."""
        pts = np.concatenate([self.actuators.reshape(-1, 3), self.plate_rims.reshape(-1, 3)])
        return pts.min(axis=0), pts.max(axis=0)


def _rim(centre: FloatArray, R: FloatArray, r: float, k: int) -> FloatArray:
    a = np.linspace(0.0, 2.0 * math.pi, k)
    local = np.stack([r * np.cos(a), r * np.sin(a), np.zeros_like(a)], axis=1)
    return centre + local @ R.T


def arm_shape(sections: Sequence[ArmParams], l: ArrayLike, n_points: int = 21,
              rim_points: int = 25) -> ArmShape:
    """The shapes at every row of ``l`` ((T, 3N), or one (3N,) sample) of the arm of these
    sections (section 1 at the base)."""
    from ..model.core import Chain

    if n_points < 2:
        raise ValueError(f"n_points = {n_points}: at least 2 (the ends of each section)")
    n = len(sections)
    q = np.atleast_2d(np.asarray(l, dtype=float))
    if q.shape[1] != 3 * n:
        raise ValueError(f"l has {q.shape[1]} columns: expected 3N = {3 * n}")
    chain = Chain(list(sections))
    xi = np.linspace(0.0, 1.0, n_points)
    t = len(q)
    backbone = np.empty((t, n, n_points, 3))
    frames = np.empty((t, n, n_points, 3, 3))
    for k in range(t):
        for j in range(n):
            frames[k, j], backbone[k, j] = chain.poses(q[k], j + 1, xi)
    radii = np.array([p.r for p in sections])
    unit = np.array([[math.cos(a), math.sin(a), 0.0] for a in ALPHA])     # (3, 3)
    # actuator i: p + r_j R e_i, e_i in the slice's frame
    offs = np.einsum("tjpab,ib->tjipa", frames, unit) * radii[None, :, None, None, None]
    actuators = backbone[:, :, None] + offs
    centres = np.concatenate([np.zeros((t, 1, 3)), backbone[:, :, -1]], axis=1)
    plate_R = np.concatenate([np.broadcast_to(np.eye(3), (t, 1, 3, 3)), frames[:, :, -1]], axis=1)
    plate_r = np.concatenate([radii[:1], radii])
    rims = np.stack([np.stack([_rim(centres[k, m], plate_R[k, m], plate_r[m], rim_points)
                               for m in range(n + 1)]) for k in range(t)])
    return ArmShape(xi, backbone, frames, actuators, centres, rims)


def bending_plane(points: ArrayLike, tol: float = 0.02) -> FloatArray | None:
    """The unit horizontal direction u such that every point lies (to ``tol`` of its spread)
    in the vertical plane spanned by u and z through the base, else None (a 3D shape). A
    straight arm gives x."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)[:, :2]
    spread = np.abs(pts).max() if pts.size else 0.0
    if spread < 1e-9:
        return np.array([1.0, 0.0, 0.0])
    _, sv, vt = np.linalg.svd(pts, full_matrices=False)
    u = vt[0]
    off = np.abs(pts @ np.array([-u[1], u[0]])).max()
    if off > tol * spread:
        return None
    if abs(u[0]) >= abs(u[1]):          # point it along +x (or +y) for a readable picture
        u = u if u[0] >= 0 else -u
    else:
        u = u if u[1] >= 0 else -u
    return np.array([u[0], u[1], 0.0])
