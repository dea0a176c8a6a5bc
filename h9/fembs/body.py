"""An elastic piece as an Exudyn ObjectGenericODE2 on a link of the kinematic tree (minimal coordinates).

The object's coordinates are the whole tree's (its NodeGenericODE2) followed by the piece's normal-mode
coordinates (a NodeGenericODE2 of its own, if it has modes). Its *frame* is the base link's frame,
turned into blade axes and moved to the piece's inboard node (constant ``frame`` and ``origin_m`` in link
axes). The piece's coordinates z are its tree interface coordinates (:mod:`h9.fembs.pieces`) and its modes.

Equations (Kane's form for the particles of :class:`h9.fembs.pieces.Particles`): with the frame's
twist nu_r = (v, omega) in frame axes, v of the origin, and nu = (nu_r, z'), a particle at r(z) moves
with V = v + omega x r + r' = B nu, B = [I, -[r]x, dr/dz], and accelerates with
a = B nu' + omega x v + omega x (omega x r) + 2 omega x r' + r''_b (r''_b: the second-order part of the
pair points' rotation, theta' x (theta' x d)). The generalized inertia force is sum m B^T a. The
frame's twist is nu_r = J(q) q' along the tree path from the inertial root to the base link; J and
the bias J' q' come from the path's forward kinematics evaluated once at complex coordinates
q + i h q' (complex step, exact to round-off). Hence

    mass matrix     G^T (sum m B^T B) G,                  G = [[J, 0], [selection of z]]
    force (RHS)    -G^T sum m B^T (B (J' q', 0) + c) - [0, (K0 + s Omega^2 KN_exact) z]

with c = omega x v + omega x (omega x r) + 2 omega x r' + r''_b and s = 1 with geometric stiffening:
K0 the elastic and KN_exact the centrifugal-tension stiffness of the piece on its coordinates, the
prestress of the exact rotating equilibrium at the model's rotor speed Omega (the tension of the
blade outboard of each element, which the nominal forces of the reference state stand for). Exudyn
assembles these with the tree and differentiates them numerically with everything else, so every
coupling (hinges, hub, suspension, fuselage) is in h9's linearization.
"""

from __future__ import annotations

from dataclasses import dataclass

import exudyn as exu
import numpy as np

from h9.fembs.pieces import Piece
from h9.mbs.tree import Joint
from h9.rigid_body import skew

COMPLEX_STEP = 1e-20
"""Imaginary step (s) of the complex-step bias J' q': any value far below 1 / |q'| is exact to round-off."""


@dataclass(frozen=True)
class PathJoint:
    """One joint on the way from the tree's root to a link: coordinate, type, axis, constant transforms."""

    coordinate: int
    revolute: bool
    axis: int
    transform: np.ndarray
    """joint frame in parent-link axes"""
    offset: np.ndarray
    """joint position relative to the parent link's origin, parent-link axes (m)"""


def tree_path(joints: list[Joint], link: int) -> list[PathJoint]:
    """The joints from the root to ``link`` (inclusive), with the parent-relative geometry that
    :func:`h9.mbs.tree.build` gives Exudyn."""
    chain = []
    while link >= 0:
        chain.append(link)
        link = joints[link].parent
    out = []
    for i in reversed(chain):
        j = joints[i]
        if j.parent >= 0:
            p = joints[j.parent]
            r_p, x_p = p.frame, p.position
        else:
            r_p, x_p = np.eye(3), np.zeros(3)
        out.append(PathJoint(i, j.kind == "R", "xyz".index(j.axis), r_p.T @ j.frame, r_p.T @ (j.position - x_p)))
    return out


def _rotation(axis: int, angle: complex) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    i, k = (axis + 1) % 3, (axis + 2) % 3
    R = np.eye(3, dtype=complex)
    R[i, i], R[i, k], R[k, i], R[k, k] = c, -s, s, c
    return R


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b for (..., 3) arrays (np.cross is slow on small arrays)."""
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1], a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


class FlexBody:
    """One piece on a tree link: Exudyn user functions for its mass matrix and forces (module docstring).

    ``path``: :func:`tree_path` to the base link; ``frame``, ``origin_m``: the piece's axes and inboard
    node in base-link axes; ``tree_coordinates``: the tree coordinates among the piece's coordinates
    (its outboard interface, in :data:`h9.fembs.pieces.TIP_NAMES` order); ``n_tree``: the tree's size;
    ``omega``: rotor speed (rad/s) of the prestress; ``stiffening``: with the geometric stiffness.
    """

    def __init__(self, piece: Piece, path: list[PathJoint], frame: np.ndarray, origin_m: np.ndarray,
                 tree_coordinates: list[int], n_tree: int, omega: float, stiffening: bool):
        self.piece = piece
        self.path = path
        self.frame = np.asarray(frame, dtype=complex)
        self.origin = np.asarray(origin_m, dtype=complex)
        self.path_index = np.array([p.coordinate for p in path])
        self.n_tree = n_tree
        self.n = n_tree + piece.n_modal
        self.z_index = np.concatenate([np.asarray(tree_coordinates, dtype=int),
                                       n_tree + np.arange(piece.n_modal)]).astype(int)
        if len(tree_coordinates) != piece.n_tip:
            raise ValueError(f"the piece has {piece.n_tip} interface coordinates, got {len(tree_coordinates)}")
        self.stiffness = piece.reduced(piece.K0) + (omega**2 * piece.reduced(piece.KN_exact) if stiffening else 0.0)
        P = piece.particles
        self.m = P.mass
        self.x = P.position
        self.lin = P.linear
        self.lin_flat = P.linear.reshape(-1, P.linear.shape[2])
        self.pair = P.pair
        self.d = P.offset
        self.theta = P.rotation
        self.theta_flat = P.rotation.reshape(-1, P.rotation.shape[2])
        self.total_mass = float(np.sum(P.mass))

    # ---- kinematics of the frame ----------------------------------------------------------------

    def frame_kinematics(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """J (6 x path joints), twist J q' and bias J' q' of the frame, (v, omega) in frame axes."""
        h = COMPLEX_STEP
        qp, qdp = q[self.path_index], qd[self.path_index]
        qc = qp + 1j * h * qdp
        A = np.eye(3, dtype=complex)
        x = np.zeros(3, dtype=complex)
        axes, points = [], []
        for pj, angle in zip(self.path, qc):
            x = x + A @ pj.offset
            A = A @ pj.transform
            a = A[:, pj.axis]
            axes.append(a)
            points.append(x)
            if pj.revolute:
                A = A @ _rotation(pj.axis, angle)
            else:
                x = x + a * angle
        xb = x + A @ self.origin
        Ab = A @ self.frame
        axes_a, points_a = np.array(axes), np.array(points)
        rev = np.array([pj.revolute for pj in self.path])
        v_cols = np.where(rev[:, None], _cross(axes_a, xb[None, :] - points_a), axes_a)
        w_cols = np.where(rev[:, None], axes_a, 0.0)
        J = np.vstack([Ab.T @ v_cols.T, Ab.T @ w_cols.T])
        twist = J @ qdp
        return J.real, twist.real, twist.imag / h

    # ---- particles -------------------------------------------------------------------------------

    def particles(self, z: np.ndarray, zd: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Positions r, velocities r' (relative to the frame), the bias r''_b of every particle and the pair
        points' section rotations theta."""
        r = self.x + (self.lin_flat @ z).reshape(-1, 3)
        rd = (self.lin_flat @ zd).reshape(-1, 3)
        rb = np.zeros_like(r)
        th = (self.theta_flat @ z).reshape(-1, 3)
        if len(self.pair):
            thd = (self.theta_flat @ zd).reshape(-1, 3)
            d = self.d
            td, tdd, ttd = np.sum(th * d, axis=1), np.sum(thd * d, axis=1), np.sum(th * thd, axis=1)
            r[self.pair] += 0.5 * (th * td[:, None] - d * np.sum(th * th, axis=1)[:, None])
            rd[self.pair] += 0.5 * (th * tdd[:, None] + thd * td[:, None]) - d * ttd[:, None]
            rb[self.pair] = thd * tdd[:, None] - d * np.sum(thd * thd, axis=1)[:, None]
        return r, rd, rb, th

    def transposed_map(self, th: np.ndarray, f: np.ndarray) -> np.ndarray:
        """(dr/dz)^T f for per-particle vectors f (P x 3): the generalized force of the forces f."""
        out = self.lin_flat.T @ f.ravel()
        if len(self.pair):
            d, fp = self.d, f[self.pair]
            u = 0.5 * (d * np.sum(th * fp, axis=1)[:, None] + fp * np.sum(th * d, axis=1)[:, None]) \
                - th * np.sum(d * fp, axis=1)[:, None]
            out += self.theta_flat.T @ u.ravel()
        return out

    def jacobian_map(self, th: np.ndarray) -> np.ndarray:
        """dr/dz of every particle (P x 3 x n)."""
        R = self.lin.copy()
        if len(self.pair):
            d = self.d
            dq = (np.einsum("pi,pj->pij", th, d) + np.sum(th * d, axis=1)[:, None, None] * np.eye(3)
                  - 2.0 * np.einsum("pi,pj->pij", d, th))
            R[self.pair] += 0.5 * dq @ self.theta
        return R

    # ---- Exudyn user functions -------------------------------------------------------------------

    def force(self, mbs: exu.MainSystem, t: float, item: int, y: list[float], yd: list[float]) -> np.ndarray:
        """Generalized forces on the object's coordinates (RHS)."""
        y, yd = np.asarray(y), np.asarray(yd)
        J, (v, w), (bv, bw) = self._split(*self.frame_kinematics(y, yd))
        z, zd = y[self.z_index], yd[self.z_index]
        r, rd, rb, th = self.particles(z, zd)
        a = (bv + np.cross(w, v)) + _cross(bw[None, :], r) + _cross(w[None, :], _cross(w[None, :], r) + 2.0 * rd) + rb
        ma = self.m[:, None] * a
        Qr = np.concatenate([ma.sum(axis=0), _cross(r, ma).sum(axis=0)])
        Qz = self.transposed_map(th, ma)
        out = np.zeros(self.n)
        out[self.path_index] -= J.T @ Qr
        out[self.z_index] -= Qz + self.stiffness @ z
        return out

    def mass(self, mbs: exu.MainSystem, t: float, item: int, y: list[float], yd: list[float]) -> np.ndarray:
        """Mass matrix on the object's coordinates."""
        y, yd = np.asarray(y), np.asarray(yd)
        J = self.frame_kinematics(y, yd)[0]
        z = y[self.z_index]
        r, _, _, th = self.particles(z, np.zeros_like(z))
        R = self.jacobian_map(th)
        m = self.m
        S = m @ r
        Irr = np.eye(3) * np.sum(m * np.sum(r * r, axis=1)) - np.einsum("p,pi,pj->ij", m, r, r)
        rx = np.zeros((len(m), 3, 3))
        rx[:, 0, 1], rx[:, 0, 2], rx[:, 1, 2] = -r[:, 2], r[:, 1], -r[:, 0]
        rx[:, 1, 0], rx[:, 2, 0], rx[:, 2, 1] = r[:, 2], -r[:, 1], r[:, 0]
        Mrr = np.zeros((6, 6))
        Mrr[:3, :3] = self.total_mass * np.eye(3)
        Mrr[:3, 3:] = -skew(S)
        Mrr[3:, :3] = skew(S)
        Mrr[3:, 3:] = Irr
        Mrz = np.vstack([np.einsum("p,pik->ik", m, R), np.einsum("p,pij,pjk->ik", m, rx, R)])
        Mzz = np.einsum("p,pik,pil->kl", m, R, R)
        out = np.zeros((self.n, self.n))
        pi, zi = self.path_index, self.z_index
        out[np.ix_(pi, pi)] += J.T @ Mrr @ J
        out[np.ix_(pi, zi)] += J.T @ Mrz
        out[np.ix_(zi, pi)] += Mrz.T @ J
        out[np.ix_(zi, zi)] += Mzz
        return out

    @staticmethod
    def _split(J: np.ndarray, twist: np.ndarray, bias: np.ndarray):
        return J, (twist[:3], twist[3:]), (bias[:3], bias[3:])

