"""A blade's elastic pieces as one Exudyn ObjectGenericODE2 on the kinematic tree (minimal coordinates).

The object's coordinates are the whole tree's (its NodeGenericODE2) followed by the pieces' modal
coordinates (a NodeGenericODE2 per piece with modes). A piece's *frame* is its base link's frame,
turned into blade axes and moved to the piece's inboard node (constant ``frame`` and ``origin_m`` in link
axes); its coordinates z are its tree interface coordinates (:mod:`h9.fembs.pieces`) and its modes.
The bases of a blade's pieces lie on one path from the tree's root, so one forward-kinematics pass
per call serves them all (:class:`BladeObject`).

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

from dataclasses import dataclass, replace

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
    transform: np.ndarray | None
    """joint frame in parent-link axes (None: the identity)"""
    offset: np.ndarray | None
    """joint position relative to the parent link's origin, parent-link axes (m; None: zero)"""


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


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b for (n, 3) arrays."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape), dtype=np.result_type(a, b))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def _moment(r: np.ndarray, f: np.ndarray) -> np.ndarray:
    """sum_p r_p x f_p for (P, 3) arrays."""
    m = r.T @ f
    return np.array([m[1, 2] - m[2, 1], m[2, 0] - m[0, 2], m[0, 1] - m[1, 0]])


@dataclass(frozen=True)
class PathState:
    """The path's joints at complex coordinates q + i h q': axes and points (global), frame after each joint."""

    axes: np.ndarray
    points: np.ndarray
    frames: list[tuple[np.ndarray, np.ndarray]]
    """(A, x) of every joint's link: axes and origin, global"""
    rates: np.ndarray
    """q' of the path joints"""


class Path:
    """Forward kinematics along a tree path (:func:`tree_path`), evaluated at complex coordinates."""

    def __init__(self, path: list[PathJoint]):
        self.joints = [replace(pj, offset=None if not np.any(pj.offset) else pj.offset,
                               transform=None if np.array_equal(pj.transform, np.eye(3)) else pj.transform)
                       for pj in path]
        self.index = np.array([pj.coordinate for pj in path])
        self.revolute = np.array([pj.revolute for pj in path])

    def evaluate(self, q: np.ndarray, qd: np.ndarray) -> PathState:
        rates = qd[self.index]
        qc = q[self.index] + 1j * COMPLEX_STEP * rates
        A = np.eye(3, dtype=complex)
        x = np.zeros(3, dtype=complex)
        n = len(self.joints)
        axes = np.empty((n, 3), dtype=complex)
        points = np.empty((n, 3), dtype=complex)
        frames = []
        for i, (pj, angle) in enumerate(zip(self.joints, qc)):
            if pj.offset is not None:
                x = x + A @ pj.offset
            if pj.transform is not None:
                A = A @ pj.transform
            a = A[:, pj.axis]
            axes[i] = a
            points[i] = x
            if pj.revolute:  # A R_axis(angle): the other two columns turn
                c, s = np.cos(angle), np.sin(angle)
                j, k = (pj.axis + 1) % 3, (pj.axis + 2) % 3
                A = A.copy()
                A[:, j], A[:, k] = c * A[:, j] + s * A[:, k], c * A[:, k] - s * A[:, j]
            else:
                x = x + a * angle
            frames.append((A, x))
        return PathState(axes, points, frames, rates)


class FlexBody:
    """One piece on its base link (module docstring): its contributions to its blade object's mass matrix
    and forces.

    ``depth``: how many joints of the blade's :class:`Path` lead to the base link; ``frame``, ``origin_m``:
    the piece's axes and inboard node in base-link axes; ``z_index``: the piece's coordinates among the
    object's (its interface joints, in :data:`h9.fembs.pieces.TIP_NAMES` order, then its modes); ``omega``:
    rotor speed (rad/s) of the prestress; ``stiffening``: with the geometric stiffness.
    """

    def __init__(self, piece: Piece, depth: int, frame: np.ndarray, origin_m: np.ndarray, z_index: np.ndarray,
                 omega: float, stiffening: bool):
        if len(z_index) != piece.n:
            raise ValueError(f"the piece has {piece.n} coordinates, got {len(z_index)}")
        self.piece = piece
        self.depth = depth
        self.frame = np.asarray(frame, dtype=complex)
        self.origin = np.asarray(origin_m, dtype=complex)
        self.z_index = np.asarray(z_index, dtype=int)
        K0, KN = piece.stiffness
        self.stiffness = K0 + omega**2 * KN if stiffening else K0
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

    def frame_kinematics(self, path: Path, state: PathState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """J (6 x ``depth`` path joints), twist J q' and bias J' q' of the frame, (v, omega) in frame axes."""
        d = self.depth
        A, x = state.frames[d - 1]
        xb = x + A @ self.origin
        Ab = A @ self.frame
        axes, points, rev = state.axes[:d], state.points[:d], path.revolute[:d]
        v_cols = np.where(rev[:, None], _cross(axes, xb[None, :] - points), axes)
        J = np.vstack([Ab.T @ v_cols.T, Ab.T @ (axes * rev[:, None]).T])
        twist = J @ state.rates[:d]
        return J.real, twist.real, twist.imag / COMPLEX_STEP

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

    def add_force(self, out: np.ndarray, path: Path, state: PathState, y: np.ndarray, yd: np.ndarray) -> None:
        """Add the piece's generalized forces (RHS) to ``out`` (the object's coordinates)."""
        J, twist, bias = self.frame_kinematics(path, state)
        v, w, bv, bw = twist[:3], twist[3:], bias[:3], bias[3:]
        z, zd = y[self.z_index], yd[self.z_index]
        r, rd, rb, th = self.particles(z, zd)
        W = skew(w)
        a = (bv + W @ v) + r @ (skew(bw) + W @ W).T + (2.0 * rd) @ W.T + rb
        ma = self.m[:, None] * a
        Qr = np.concatenate([ma.sum(axis=0), _moment(r, ma)])
        out[path.index[: self.depth]] -= J.T @ Qr
        out[self.z_index] -= self.transposed_map(th, ma) + self.stiffness @ z

    def add_mass(self, out: np.ndarray, path: Path, state: PathState, y: np.ndarray) -> None:
        """Add the piece's mass matrix to ``out`` (the object's coordinates)."""
        J = self.frame_kinematics(path, state)[0]
        z = y[self.z_index]
        r, _, _, th = self.particles(z, np.zeros_like(z))
        R = self.jacobian_map(th)
        m = self.m
        S = m @ r
        rx = np.zeros((len(m), 3, 3))
        rx[:, 0, 1], rx[:, 0, 2], rx[:, 1, 2] = -r[:, 2], r[:, 1], -r[:, 0]
        rx[:, 1, 0], rx[:, 2, 0], rx[:, 2, 1] = r[:, 2], -r[:, 1], r[:, 0]
        Mrr = np.zeros((6, 6))
        Mrr[:3, :3] = self.total_mass * np.eye(3)
        Mrr[:3, 3:] = -skew(S)
        Mrr[3:, :3] = skew(S)
        Mrr[3:, 3:] = np.eye(3) * np.sum(m * np.sum(r * r, axis=1)) - np.einsum("p,pi,pj->ij", m, r, r)
        Mrz = np.vstack([np.einsum("p,pik->ik", m, R), np.einsum("p,pij,pjk->ik", m, rx, R)])
        pi, zi = path.index[: self.depth], self.z_index
        out[np.ix_(pi, pi)] += J.T @ Mrr @ J
        out[np.ix_(pi, zi)] += J.T @ Mrz
        out[np.ix_(zi, pi)] += Mrz.T @ J
        out[np.ix_(zi, zi)] += np.einsum("p,pik,pil->kl", m, R, R)


class BladeObject:
    """The Exudyn user functions of one blade: its pieces (:class:`FlexBody`) on one :class:`Path`, ``n``
    object coordinates."""

    def __init__(self, path: Path, bodies: list[FlexBody], n: int):
        self.path, self.bodies, self.n = path, bodies, n

    def force(self, mbs: exu.MainSystem, t: float, item: int, y: list[float], yd: list[float]) -> np.ndarray:
        """Generalized forces on the object's coordinates (RHS)."""
        y, yd = np.asarray(y), np.asarray(yd)
        state = self.path.evaluate(y, yd)
        out = np.zeros(self.n)
        for b in self.bodies:
            b.add_force(out, self.path, state, y, yd)
        return out

    def mass(self, mbs: exu.MainSystem, t: float, item: int, y: list[float], yd: list[float]) -> np.ndarray:
        """Mass matrix on the object's coordinates."""
        y, yd = np.asarray(y), np.asarray(yd)
        state = self.path.evaluate(y, yd)
        out = np.zeros((self.n, self.n))
        for b in self.bodies:
            b.add_mass(out, self.path, state, y)
        return out
