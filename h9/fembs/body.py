"""A blade's elastic pieces as one Exudyn ObjectGenericODE2 on the kinematic tree (minimal coordinates).

The object's coordinates are the whole tree's (its NodeGenericODE2) followed by the pieces' modal
coordinates (a NodeGenericODE2 per piece with modes). A piece's *frame* is its base link's frame,
turned into blade axes and moved to the piece's inboard node (constant ``frame`` and ``origin_m`` in link
axes); its coordinates z are its tree interface coordinates (:mod:`h9.fembs.pieces`) and its modes.
The bases of a blade's pieces lie on one path from the tree's root, so one forward-kinematics pass
per call serves them all, and their particles are one set (a frame number per particle), so that each
call is a few array operations (:class:`BladeObject`).

Equations (Kane's form for the particles of :class:`h9.fembs.pieces.Particles`): with the frame's
twist nu_r = (v, omega) in frame axes, v of the origin, and nu = (nu_r, z'), a particle at r(z) moves
with V = v + omega x r + r' = B nu, B = [I, -[r]x, dr/dz], and accelerates with
a = B nu' + omega x v + omega x (omega x r) + 2 omega x r' + r''_b (r''_b: the second-order part of a
rotating offset, theta' x (theta' x d)). The generalized inertia force is sum m B^T a. A section is a
pair of points at c +- e (axis point c, offset e = Lambda(theta) d): a pair of mass m/2 each sums to
m (c x a_c + e x a_e) in the moments and m (dc/dz^T a_c + de/dz^T a_e) in the generalized forces, with
a_c = a(c) and a_e = omega x (omega x e) + omega' x e + 2 omega x e' + e''_b, so the axis point (the
section's mass) and each offset (the pair's mass) are particles of their own, the offsets without the
frame's translation. The
frame's twist is nu_r = J(q) q' along the tree path from the inertial root to the base link; J and
the bias J' q' come from the path's forward kinematics evaluated once at complex coordinates
q + i h q' (complex step, exact to round-off). Hence

    mass matrix     G^T (sum m B^T B) G,                  G = [[J, 0], [selection of z]]
    force (RHS)    -G^T sum m B^T (B (J' q', 0) + c) - [0, (K0 + s Omega^2 KN_exact) z + beta K0 z']

with c = omega x v + omega x (omega x r) + 2 omega x r' + r''_b and s = 1 with geometric stiffening:
beta K0 z' the structural (Kelvin-Voigt) damping of the elastic stiffness (:mod:`h9.fembs.assembly`),
K0 the elastic and KN_exact the centrifugal-tension stiffness of the piece on its coordinates, the
prestress of the exact rotating equilibrium at the model's rotor speed Omega (the tension of the
blade outboard of each element, which the nominal forces of the reference state stand for). Exudyn
assembles these with the tree and differentiates them numerically with everything else, so every
coupling (hinges, hub, suspension, fuselage) is in h9's linearization.
"""

from __future__ import annotations

import cmath
from dataclasses import dataclass

import exudyn as exu
import numpy as np
import scipy.linalg as sla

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


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b for (n, 3) arrays."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape), dtype=np.result_type(a, b))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


@dataclass(frozen=True)
class PathState:
    """The path's joints at complex coordinates q + i h q': axes and points (global), and the link frames
    (A, x: axes and origin, global) at the requested depths."""

    axes: np.ndarray
    points: np.ndarray
    frames: dict[int, tuple[np.ndarray, np.ndarray]]
    rates: np.ndarray
    """q' of the path joints"""


class Path:
    """Forward kinematics along a tree path (:func:`tree_path`) at complex coordinates, in plain Python
    arithmetic (a few hundred scalar operations: faster than numpy's 3-vectors); ``depths``: after how many
    joints the link frames are wanted."""

    def __init__(self, path: list[PathJoint], depths: set[int]):
        self.steps = [(pj.revolute, pj.axis,
                       None if np.array_equal(pj.transform, np.eye(3)) else pj.transform.tolist(),
                       None if not np.any(pj.offset) else pj.offset.tolist()) for pj in path]
        self.index = np.array([pj.coordinate for pj in path])
        self.revolute = np.array([pj.revolute for pj in path])
        self.depths = set(depths)

    def evaluate(self, q: np.ndarray, qd: np.ndarray) -> PathState:
        rates = qd[self.index]
        qc = (q[self.index] + 1j * COMPLEX_STEP * rates).tolist()
        cols = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]  # A's columns
        x = [0.0, 0.0, 0.0]
        axes, points, frames = [], [], {}
        for d, ((revolute, axis, T, o), angle) in enumerate(zip(self.steps, qc), start=1):
            if o is not None:
                x = [x[i] + cols[0][i] * o[0] + cols[1][i] * o[1] + cols[2][i] * o[2] for i in range(3)]
            if T is not None:
                cols = [[cols[0][i] * T[0][j] + cols[1][i] * T[1][j] + cols[2][i] * T[2][j] for i in range(3)]
                        for j in range(3)]
            a = cols[axis]
            axes.append(a)
            points.append(x)
            if revolute:  # A R_axis(angle): the other two columns turn
                c, s = cmath.cos(angle), cmath.sin(angle)
                j, k = (axis + 1) % 3, (axis + 2) % 3
                cj, ck = cols[j], cols[k]
                cols = list(cols)
                cols[j] = [c * cj[i] + s * ck[i] for i in range(3)]
                cols[k] = [c * ck[i] - s * cj[i] for i in range(3)]
            else:
                x = [x[i] + a[i] * angle for i in range(3)]
            if d in self.depths:
                frames[d] = (np.array(cols, dtype=complex).T, np.array(x, dtype=complex))
        return PathState(np.array(axes, dtype=complex), np.array(points, dtype=complex), frames, rates)


@dataclass(frozen=True)
class FlexBody:
    """One piece on its base link (module docstring).

    ``depth``: how many joints of the blade's :class:`Path` lead to the base link; ``frame``, ``origin_m``:
    the piece's axes and inboard node in base-link axes; ``z_index``: the piece's coordinates among its
    object's (its interface joints, in :data:`h9.fembs.pieces.TIP_NAMES` order, then its modes);
    ``stiffness``: K0 + Omega^2 KN_exact (or K0 alone without geometric stiffening) on them; ``damping``:
    the structural damping beta K0 on them (None without).
    """

    piece: Piece
    depth: int
    frame: np.ndarray
    origin_m: np.ndarray
    z_index: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray | None

    @classmethod
    def on_link(cls, piece: Piece, depth: int, frame: np.ndarray, origin_m: np.ndarray, z_index: np.ndarray,
                omega: float, stiffening: bool, beta: float = 0.0) -> FlexBody:
        """The piece with its stiffness at rotor speed ``omega`` (rad/s), with or without geometric stiffening,
        and structural damping ``beta`` (s) times its elastic stiffness K0."""
        if len(z_index) != piece.n:
            raise ValueError(f"the piece has {piece.n} coordinates, got {len(z_index)}")
        K0, KN = piece.stiffness
        return cls(piece, depth, np.asarray(frame, dtype=complex), np.asarray(origin_m, dtype=complex),
                   np.asarray(z_index, dtype=int), K0 + omega**2 * KN if stiffening else K0,
                   beta * K0 if beta > 0.0 else None)


class BladeObject:
    """The Exudyn user functions of one blade: its pieces (:class:`FlexBody`, root first) on one :class:`Path`
    as one set of Gauss points (axis points and section offsets), ``n`` object coordinates."""

    def __init__(self, path: list[PathJoint], bodies: list[FlexBody], n: int):
        self.path = Path(path, {b.depth for b in bodies})
        self.bodies, self.n = bodies, n
        self.z_index = np.concatenate([b.z_index for b in bodies])
        nz = len(self.z_index)
        cols = np.cumsum([0] + [b.piece.n for b in bodies])
        parts = [b.piece.particles for b in bodies]
        rows = np.cumsum([0] + [len(P.mass) for P in parts])
        G = rows[-1]
        self.m = np.concatenate([P.mass for P in parts])
        self.x = np.concatenate([P.position for P in parts])
        self.d = np.concatenate([P.offset for P in parts])
        self.mu = np.concatenate([P.offset_mass for P in parts])
        self.frame_of = np.concatenate([np.full(len(P.mass), f) for f, P in enumerate(parts)])
        self.per_frame = (self.frame_of[None, :] == np.arange(len(bodies))[:, None]).astype(float)
        self.translation = np.zeros((G, 3, nz))
        self.rotation = np.zeros((G, 3, nz))
        for f, P in enumerate(parts):
            self.translation[rows[f]: rows[f + 1], :, cols[f]: cols[f + 1]] = P.translation
            self.rotation[rows[f]: rows[f + 1], :, cols[f]: cols[f + 1]] = P.rotation
        self.N = self.translation.reshape(-1, nz)
        self.T = self.rotation.reshape(-1, nz)
        self.stiffness = sla.block_diag(*[b.stiffness for b in bodies])
        damped = any(b.damping is not None for b in bodies)
        self.damping = sla.block_diag(*[np.zeros_like(b.stiffness) if b.damping is None else b.damping
                                        for b in bodies]) if damped else None
        self.slices = [slice(rows[f], rows[f + 1]) for f in range(len(bodies))]
        self._frames: tuple[bytes, tuple] = (b"", ())
        self._sections: tuple[bytes, tuple] = (b"", ())

    # ---- kinematics ------------------------------------------------------------------------------

    def frame_kinematics(self, state: PathState, b: FlexBody) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """J (6 x ``depth`` path joints), twist J q' and bias J' q' of a piece's frame, (v, omega) in its axes."""
        d = b.depth
        A, x = state.frames[d]
        xb = x + A @ b.origin_m
        Ab = A @ b.frame
        axes, points, rev = state.axes[:d], state.points[:d], self.path.revolute[:d]
        v_cols = np.where(rev[:, None], _cross(axes, xb[None, :] - points), axes)
        J = np.vstack([Ab.T @ v_cols.T, Ab.T @ (axes * rev[:, None]).T])
        twist = J @ state.rates[:d]
        return J.real, twist.real, twist.imag / COMPLEX_STEP

    def sections(self, z: np.ndarray, zd: np.ndarray):
        """Axis points c and their velocities c' (G x 3), section rotations theta and their rates (G x 3), the
        offsets e = Lambda(theta) d, their velocities e' and biases e''_b (G x 3 offsets x 3)."""
        c = self.x + (self.N @ z).reshape(-1, 3)
        cd = (self.N @ zd).reshape(-1, 3)
        th = (self.T @ z).reshape(-1, 1, 3)
        thd = (self.T @ zd).reshape(-1, 1, 3)
        d = self.d
        td, tdd, ttd = np.sum(th * d, axis=2), np.sum(thd * d, axis=2), np.sum(th * thd, axis=2)
        e = d + _cross(th, d) + 0.5 * (th * td[..., None] - d * np.sum(th * th, axis=2)[..., None])
        ed = _cross(thd, d) + 0.5 * (thd * td[..., None] + th * tdd[..., None]) - d * ttd[..., None]
        eb = thd * tdd[..., None] - d * np.sum(thd * thd, axis=2)[..., None]
        return c, cd, th, e, ed, eb

    def offset_transpose(self, th: np.ndarray, f: np.ndarray) -> np.ndarray:
        """sum_k (de_k/dtheta)^T f_k per Gauss point (G x 3) for offset forces f (G x 3 x 3)."""
        d = self.d
        g = _cross(d, f) + 0.5 * (f * np.sum(th * d, axis=2)[..., None] + d * np.sum(th * f, axis=2)[..., None]
                                  - 2.0 * th * np.sum(d * f, axis=2)[..., None])
        return g.sum(axis=1)

    def offset_jacobian(self, th: np.ndarray) -> np.ndarray:
        """de_k/dz (G x 3 offsets x 3 x nz)."""
        d = self.d
        t = np.broadcast_to(th, d.shape)
        De = (-np.array([[skew(dk) for dk in dg] for dg in d])
              + 0.5 * (np.sum(t * d, axis=2)[..., None, None] * np.eye(3) + np.einsum("gki,gkj->gkij", t, d)
                       - 2.0 * np.einsum("gki,gkj->gkij", d, t)))
        return np.einsum("gkij,gjn->gkin", De, self.rotation)

    # ---- Exudyn user functions -------------------------------------------------------------------

    def frame_terms(self, y: np.ndarray, yd: np.ndarray) -> tuple:
        """Per piece J, and the frame's accelerations as they act on a point r with velocity r' (frame axes):
        alpha + gamma r + spin r'. The last result is kept: Exudyn's differences of the modal coordinates
        leave the path's coordinates as they are."""
        key = y[self.path.index].tobytes() + yd[self.path.index].tobytes()
        if key != self._frames[0]:
            state = self.path.evaluate(y, yd)
            kin = [self.frame_kinematics(state, b) for b in self.bodies]
            alpha, gamma, spin = [], [], []
            for _, tw, bi in kin:
                W = skew(tw[3:])
                alpha.append(bi[:3] + W @ tw[:3])
                gamma.append(skew(bi[3:]) + W @ W)
                spin.append(2.0 * W)
            f = self.frame_of
            self._frames = (key, ([k[0] for k in kin], np.array(alpha)[f], np.array(gamma)[f], np.array(spin)[f]))
        return self._frames[1]

    def section_terms(self, z: np.ndarray, zd: np.ndarray) -> tuple:
        """:meth:`sections` of z, z'; the last result is kept (differences of the trunk's and the hinges'
        coordinates leave the pieces' coordinates as they are)."""
        key = z.tobytes() + zd.tobytes()
        if key != self._sections[0]:
            self._sections = (key, self.sections(z, zd))
        return self._sections[1]

    def force(self, mbs: exu.MainSystem, t: float, item: int, y: list[float], yd: list[float]) -> np.ndarray:
        """Generalized forces on the object's coordinates (RHS)."""
        y, yd = np.asarray(y), np.asarray(yd)
        Js, alpha, gamma, spin = self.frame_terms(y, yd)
        z, zd = y[self.z_index], yd[self.z_index]
        c, cd, th, e, ed, eb = self.section_terms(z, zd)
        ac = alpha + np.einsum("gij,gj->gi", gamma, c) + np.einsum("gij,gj->gi", spin, cd)
        ae = np.einsum("gij,gkj->gki", gamma, e) + np.einsum("gij,gkj->gki", spin, ed) + eb
        mac, mae = self.m[:, None] * ac, self.mu[..., None] * ae
        forces = self.per_frame @ mac
        moments = self.per_frame @ (_cross(c, mac) + _cross(e, mae).sum(axis=1))
        out = np.zeros(self.n)
        for b, J, F, Mo in zip(self.bodies, Js, forces, moments):
            out[self.path.index[: b.depth]] -= J.T @ np.concatenate([F, Mo])
        Qz = self.N.T @ mac.ravel() + self.T.T @ self.offset_transpose(th, mae).ravel()
        out[self.z_index] -= Qz + self.stiffness @ z
        if self.damping is not None:
            out[self.z_index] -= self.damping @ zd
        return out

    def mass(self, mbs: exu.MainSystem, t: float, item: int, y: list[float], yd: list[float]) -> np.ndarray:
        """Mass matrix on the object's coordinates."""
        y, yd = np.asarray(y), np.asarray(yd)
        state = self.path.evaluate(y, yd)
        z = y[self.z_index]
        c, _, th, e, _, _ = self.sections(z, np.zeros_like(z))
        E = self.offset_jacobian(th)
        out = np.zeros((self.n, self.n))
        zi = self.z_index
        for b, sl in zip(self.bodies, self.slices):
            J = self.frame_kinematics(state, b)[0]
            m, mu, cs, es, Ns, Es = self.m[sl], self.mu[sl], c[sl], e[sl], self.translation[sl], E[sl]
            inertia = (np.eye(3) * (np.sum(m * np.sum(cs * cs, axis=1)) + np.sum(mu * np.sum(es * es, axis=2)))
                       - np.einsum("g,gi,gj->ij", m, cs, cs) - np.einsum("gk,gki,gkj->ij", mu, es, es))
            Mrr = np.zeros((6, 6))
            Mrr[:3, :3] = np.sum(m) * np.eye(3)
            Mrr[:3, 3:] = -skew(m @ cs)
            Mrr[3:, :3] = skew(m @ cs)
            Mrr[3:, 3:] = inertia
            cx = np.array([skew(v) for v in cs])
            ex = np.array([[skew(v) for v in eg] for eg in es])
            Mrz = np.vstack([np.einsum("g,gin->in", m, Ns),
                             np.einsum("g,gij,gjn->in", m, cx, Ns) + np.einsum("gk,gkij,gkjn->in", mu, ex, Es)])
            pi = self.path.index[: b.depth]
            out[np.ix_(pi, pi)] += J.T @ Mrr @ J
            out[np.ix_(pi, zi)] += J.T @ Mrz
            out[np.ix_(zi, pi)] += Mrz.T @ J
        out[np.ix_(zi, zi)] += (np.einsum("g,gia,gib->ab", self.m, self.translation, self.translation)
                                + np.einsum("gk,gkia,gkib->ab", self.mu, E, E))
        return out
