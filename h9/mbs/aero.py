"""Exudyn side of the blade aerodynamics: strip-theory airloads as the kinematic tree's forceUserFunction.

The user function gets the tree's coordinates q and velocities q' and returns generalized forces on every
joint. It does its own forward kinematics of the tree (nonlinear, exact rigid-body motion of every link:
rotations about, and translations along, the joints' reference axes) and evaluates the section loads of
:func:`h9.airloads.section_loads` at Gauss points on every blade segment (5 per piece of a segment, pieces
split at the root cutout, the pitch bearing and B R), from

* the point's velocity relative to the air, V = v - v_air, v_air = -v_i e_Z (uniform inflow of the hover
  trim along the reference rotor axis, frozen in space);
* the aerodynamic frame: span axis e_x' = the link's current radial axis, e_t = the reference in-plane axis
  projected normal to it, e_n = e_x' x e_t; U_T = V . e_t, U_P = V . e_n (the spanwise component is
  ignored);
* the pitch theta = angle of the link's current chord from e_t towards e_n (collective, elastic twist,
  delta3 and the blade's joints turn the chord).

The trunk (fuselage, suspension, hub: every joint of no blade) enters with its velocities only; its
positions are held at the reference in the airloads: a static displacement or tilt of the hub carries
the trimmed airloads along (their balance by the trim moves with the fuselage), as on the FEM side
(:mod:`h9.structure.aero`).

The force F_n e_n - F_t e_t at the current point x contributes a_j . ((x - c_j) x F) to a revolute joint j
(axis a_j through c_j, current) and a_j . F to a prismatic one, for every joint on its path to the root.
Exudyn linearizes this like the rest of the tree (the forceUserFunction is part of the object's
equations and its numerical Jacobian, :mod:`h9.mbs.tree`), so the FEM side's analytic linearization
(:mod:`h9.structure.aero`) is checked independently.

Two modes (:class:`TreeAirloads`):

* ``"perturbation"`` (with the nominal equilibrium): J(q)^T (F(q, q') - F_0), F_0 the point forces at the
  reference state; its Jacobian there is J_0^T dF, the FEM's linearization (steady loads balanced, their
  work on second-order kinematics neglected);
* ``"full"`` (with the deformed equilibrium): J(q)^T F(q, q'); the static solve then finds the blades
  coned, lagged and twisted under centrifugal plus steady airloads, and the Jacobian there includes the
  steady airloads' geometric stiffness: the consistent trim (docs/aero.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from h9 import airloads
from h9.config import ModelConfig
from h9.linear import Dofs
from h9.mbs.tree import Joint

Mode = Literal["perturbation", "full"]


def _rodrigues(axes: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotations by ``angles`` about unit ``axes`` (n, 3)."""
    c, s = np.cos(angles)[:, None, None], np.sin(angles)[:, None, None]
    a = axes
    K = np.zeros((len(a), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -a[:, 2], a[:, 1], -a[:, 0]
    K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = a[:, 2], -a[:, 1], a[:, 0]
    return c * np.eye(3) + s * K + (1.0 - c) * np.einsum("ni,nj->nij", a, a)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b of (n, 3) arrays (np.cross is slow on many short rows)."""
    out = np.empty(a.shape if a.ndim >= b.ndim else b.shape)
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def _prefix_products(R: np.ndarray) -> np.ndarray:
    """S_j = R_0 R_1 ... R_j for (n, 3, 3) R (inclusive scan in log2(n) batched products)."""
    S = R.copy()
    k = 1
    while k < len(S):
        S[k:] = S[:-k] @ S[k:]
        k *= 2
    return S


@dataclass(frozen=True)
class _Chain:
    """One blade's joints (a serial chain on the hub link) and its Gauss points."""

    joints: np.ndarray  # global joint indices, chain order
    revolute: np.ndarray  # (n,) bool
    axes: np.ndarray  # (n, 3) reference axes
    points: np.ndarray  # (n, 3) reference joint positions
    link: np.ndarray  # (m,) chain position of the link carrying each Gauss point (-1: the hub link)
    X: np.ndarray  # (m, 3) reference positions of the Gauss points
    weight: np.ndarray
    lift_slope: np.ndarray
    drag: np.ndarray
    half_rho_chord: float
    span: np.ndarray  # (3,) reference radial axis
    tangent: np.ndarray  # (3,) reference in-plane axis
    chord: np.ndarray  # (m, 3) reference chord directions
    first: np.ndarray  # (n,) index of the first Gauss point on a link at or outboard of each chain joint


def _blade_chain(joints: list[Joint], k: int, lb: airloads.LiftingBlade, frame: np.ndarray,
                 centre: np.ndarray) -> _Chain:
    idx = np.array([i for i, j in enumerate(joints) if j.blade == k])
    chain = [joints[i] for i in idx]
    for a, b in zip(idx[:-1], idx[1:]):
        if joints[b].parent != a:
            raise ValueError("a blade's joints must form a chain in index order")
    seg = [i for i, j in enumerate(chain) if j.mass > 0]  # segment carriers
    lo = np.array([chain[i].radius_m for i in seg])
    hi = np.append(lo[1:], lb.radius_m)
    bounds = [(0.0, lo[0], -1)] + [(a, b, i) for a, b, i in zip(lo, hi, seg)]
    link, X, w = [], [], []
    for a, b, i in bounds:
        if b <= a:
            continue
        x, wt = airloads.span_points(lb, (a, b))
        keep = (x > a) & (x < b)
        link += [i] * int(keep.sum())
        X.append(x[keep])
        w.append(wt[keep])
    r = np.concatenate(X)
    theta = airloads.pitch_at(lb, r)
    chord = (np.cos(theta)[:, None] * frame[:, 1] + np.sin(theta)[:, None] * frame[:, 2])
    return _Chain(
        joints=idx, revolute=np.array([j.kind == "R" for j in chain]),
        axes=np.array([j.axis_vector for j in chain]), points=np.array([j.position for j in chain]),
        link=np.array(link), X=centre + r[:, None] * frame[:, 0], weight=np.concatenate(w),
        lift_slope=lb.lift_slope_at(r), drag=lb.drag_at(r), half_rho_chord=lb.half_rho_chord,
        span=frame[:, 0], tangent=frame[:, 1], chord=chord,
        first=np.searchsorted(np.array(link), np.arange(len(chain)), side="left"))


class TreeAirloads:
    """The forceUserFunction of a tree of ``joints`` (the whole tree or a branch tree of it, blades as
    ``Joint.blade``); ``lifting[k]``, ``frames[k]`` (columns radial, in-plane, axis; global) belong to blade k."""

    def __init__(self, joints: list[Joint], lifting: dict[int, airloads.LiftingBlade], frames: dict[int, np.ndarray],
                 centre: np.ndarray, inflow_m_s: float, mode: Mode):
        if mode not in ("perturbation", "full"):
            raise ValueError(f"unknown airload mode {mode!r}")
        self.n = len(joints)
        self.mode = mode
        blades = sorted({j.blade for j in joints if j.blade >= 0})
        self.chains = [_blade_chain(joints, k, lifting[k], frames[k], centre) for k in blades]
        self.trunk = [i for i, j in enumerate(joints) if j.blade < 0]
        self.is_trunk = np.array([j.blade < 0 for j in joints])
        self.parent = np.array([j.parent for j in joints])
        self.revolute = np.array([j.kind == "R" for j in joints])
        self.axes = np.array([j.axis_vector for j in joints])
        self.points = np.array([j.position for j in joints])
        self.hub = {int(self.parent[c.joints[0]]) for c in self.chains}
        if len(self.hub) > 1:
            raise ValueError("all blades must sit on one hub link")
        self.hub_path = self._path(next(iter(self.hub))) if self.chains else []
        axis = frames[blades[0]][:, 2] if blades else np.array([0.0, 0.0, 1.0])
        self.v_air = -inflow_m_s * axis
        self.chain_of = {int(g): k for k, ch in enumerate(self.chains) for g in ch.joints}
        self.reference_forces: list[np.ndarray] | None = None
        self._base: dict | None = None
        if self.chains:
            q0, qd0 = np.zeros(self.n), np.array([j.speed for j in joints])
            if mode == "perturbation":
                self.reference_forces = [st["F"] for st in self._evaluate(q0, qd0)["chains"]]
            self._base = self._evaluate(q0, qd0)

    def _path(self, link: int) -> list[int]:
        """Trunk joints from ``link`` down to the root (link first)."""
        out = []
        while link >= 0:
            out.append(link)
            link = int(self.parent[link])
        return out

    def _trunk_kinematics(self, q: np.ndarray, qd: np.ndarray) -> dict[int, tuple]:
        """(dR, d, omega, v0, a, c) of every trunk joint: link motion x = dR X + d, twist v(x) = omega x x + v0,
        current axis a and axis point c."""
        out: dict[int, tuple] = {}
        root = (np.eye(3), np.zeros(3), np.zeros(3), np.zeros(3))
        for i in self.trunk:
            dR_p, d_p, w_p, v_p = out[int(self.parent[i])][:4] if self.parent[i] >= 0 else root
            a = dR_p @ self.axes[i]
            c = dR_p @ self.points[i] + d_p
            if self.revolute[i]:
                R = _rodrigues(self.axes[i][None], np.array([q[i]]))[0]
                dR = dR_p @ R
                d = dR_p @ (self.points[i] - R @ self.points[i]) + d_p
                w, v = w_p + a * qd[i], v_p - qd[i] * _cross(a, c)
            else:
                dR, d, w, v = dR_p, d_p + a * q[i], w_p, v_p + a * qd[i]
            out[i] = (dR, d, w, v, a, c)
        return out

    def _chain_state(self, ch: _Chain, hub: tuple, q: np.ndarray, qd: np.ndarray) -> dict[str, np.ndarray]:
        """One chain's kinematics on the hub link ``hub`` = (dR, d, omega, v0): per joint the current axis a,
        axis point c and link twist (w, v); per Gauss point the position x, velocity, span axis, chord."""
        dR_h, d_h, w_h, v_h = hub
        qc, qdc = q[ch.joints], qd[ch.joints]
        R = _rodrigues(ch.axes, np.where(ch.revolute, qc, 0.0))
        dR = dR_h @ _prefix_products(R)  # link rotations
        dR_p = np.concatenate([dR_h[None], dR[:-1]])
        a = np.einsum("nij,nj->ni", dR_p, ch.axes)
        step = np.where(ch.revolute[:, None], np.einsum("nij,nj->ni", dR_p, ch.points - np.einsum(
            "nij,nj->ni", R, ch.points)), a * qc[:, None])
        d = d_h + np.cumsum(step, axis=0)
        d_p = np.concatenate([d_h[None], d[:-1]])
        c = np.einsum("nij,nj->ni", dR_p, ch.points) + d_p
        w = w_h + np.cumsum(np.where(ch.revolute[:, None], a * qdc[:, None], 0.0), axis=0)
        v = v_h + np.cumsum(np.where(ch.revolute[:, None], -qdc[:, None] * _cross(a, c), a * qdc[:, None]), axis=0)
        hub_pt = ch.link < 0
        L = np.where(hub_pt, 0, ch.link)
        Rp = np.where(hub_pt[:, None, None], dR_h, dR[L])
        x = np.einsum("mij,mj->mi", Rp, ch.X) + np.where(hub_pt[:, None], d_h, d[L])
        vel = _cross(np.where(hub_pt[:, None], w_h, w[L]), x) + np.where(hub_pt[:, None], v_h, v[L])
        return {"a": a, "c": c, "w": w, "v": v, "x": x, "vel": vel, "span": Rp @ ch.span,
                "chord": np.einsum("mij,mj->mi", Rp, ch.chord)}

    def _loads(self, ch: _Chain, x: np.ndarray, vel: np.ndarray, span: np.ndarray, chord: np.ndarray,
               sel: slice) -> np.ndarray:
        """Gauss-point forces (weights included) of the points ``sel`` (module docstring)."""
        t = ch.tangent - (span @ ch.tangent)[:, None] * span
        t /= np.linalg.norm(t, axis=1)[:, None]
        n = _cross(span, t)
        V = vel - self.v_air
        theta = np.arctan2(np.einsum("mi,mi->m", chord, n), np.einsum("mi,mi->m", chord, t))
        s = airloads.section_loads(np.einsum("mi,mi->m", V, t), np.einsum("mi,mi->m", V, n), theta,
                                   lift_slope=ch.lift_slope[sel], drag_coefficient=ch.drag[sel],
                                   half_rho_chord=ch.half_rho_chord)
        return ch.weight[sel, None] * (s.normal[:, None] * n - s.tangential[:, None] * t)

    def _generalized(self, k: int, x: np.ndarray, F: np.ndarray, a: np.ndarray, c: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Chain k's joint forces from its point forces F at x (the reference forces taken off in the
        perturbation mode), and the chain's total force and moment about the origin."""
        ch = self.chains[k]
        if self.reference_forces is not None:
            F = F - self.reference_forces[k]
        m = len(ch.link)
        Fc = np.zeros((m + 1, 3))
        Nc = np.zeros((m + 1, 3))
        Fc[:m] = np.cumsum(F[::-1], axis=0)[::-1]  # sums over the points from i on (they are in link order)
        Nc[:m] = np.cumsum(_cross(x, F)[::-1], axis=0)[::-1]
        F_sub, N_sub = Fc[ch.first], Nc[ch.first]
        Q = np.where(ch.revolute, np.einsum("ni,ni->n", a, N_sub - _cross(c, F_sub)), np.einsum("ni,ni->n", a, F_sub))
        return Q, Fc[0], Nc[0]

    def _evaluate(self, q: np.ndarray, qd: np.ndarray) -> dict:
        """Everything at (q, q'): trunk kinematics (trunk positions at the reference, module docstring), chain
        states and forces, the joint forces ``out``."""
        trunk = self._trunk_kinematics(np.where(self.is_trunk, 0.0, q), qd)
        chains, parts = [], []
        for k, ch in enumerate(self.chains):
            st = self._chain_state(ch, trunk[int(self.parent[ch.joints[0]])][:4], q, qd)
            st["F"] = self._loads(ch, st["x"], st["vel"], st["span"], st["chord"], slice(None))
            chains.append(st)
            parts.append(self._generalized(k, st["x"], st["F"], st["a"], st["c"]))
        hub = self._hub_lever(trunk)
        return {"q": q.copy(), "qd": qd.copy(), "hub": hub, "chains": chains, "parts": parts,
                "out": self._assemble(hub, parts)}

    def _hub_lever(self, trunk: dict) -> tuple[np.ndarray, np.ndarray]:
        """For the joints on the hub's path: Q = A N + B F from the blades' total force F and moment N about
        the origin (revolute: a . (N - c x F), prismatic: a . F)."""
        A = np.array([trunk[i][4] for i in self.hub_path]).reshape(-1, 3)
        C = np.array([trunk[i][5] for i in self.hub_path]).reshape(-1, 3)
        rev = self.revolute[self.hub_path][:, None]
        return np.where(rev, A, 0.0), np.where(rev, -_cross(A, C), A)  # a . (c x F) = F . (a x c)

    def _assemble(self, hub: tuple[np.ndarray, np.ndarray], parts: list) -> np.ndarray:
        out = np.zeros(self.n)
        F_hub, N_hub = np.zeros(3), np.zeros(3)
        for ch, (Q, F, N) in zip(self.chains, parts):
            out[ch.joints] = Q
            F_hub += F
            N_hub += N
        out[self.hub_path] = hub[0] @ N_hub + hub[1] @ F_hub
        return out

    def _one_joint(self, base: dict, g: int, dq: float, dqd: float) -> np.ndarray:
        """The joint forces when only blade joint g moved from the base state by dq (position) or dqd
        (velocity): the links outboard of it move rigidly, so only their points are re-evaluated."""
        k = self.chain_of[g]
        ch, st = self.chains[k], base["chains"][k]
        p = int(np.flatnonzero(ch.joints == g)[0])
        sel = slice(int(ch.first[p]), len(ch.link))
        a_p, c_p = st["a"][p], st["c"][p]
        x, vel, span, chord = st["x"][sel], st["vel"][sel], st["span"][sel], st["chord"][sel]
        a, c = st["a"], st["c"]
        if dq != 0.0:
            if ch.revolute[p]:
                G = _rodrigues(a_p[None], np.array([dq]))[0]
                x_new = (x - c_p) @ G.T + c_p
                c = np.concatenate([c[: p + 1], (c[p + 1:] - c_p) @ G.T + c_p])
                a = np.concatenate([a[: p + 1], a[p + 1:] @ G.T])
            else:
                G = np.eye(3)
                x_new = x + dq * a_p
                c = np.concatenate([c[: p + 1], c[p + 1:] + dq * a_p])
            w_p, v_p = st["w"][p], st["v"][p]
            vel = _cross(w_p, x_new) + v_p + (vel - _cross(w_p, x) - v_p) @ G.T
            x, span, chord = x_new, span @ G.T, chord @ G.T
        else:
            vel = vel + (dqd * _cross(a_p, x - c_p) if ch.revolute[p] else dqd * a_p)
        F = st["F"].copy()
        F[sel] = self._loads(ch, x, vel, span, chord, sel)
        xs = st["x"].copy()
        xs[sel] = x
        parts = list(base["parts"])
        parts[k] = self._generalized(k, xs, F, a, c)
        return self._assemble(base["hub"], parts)

    def __call__(self, mbs: object, t: float, item: int, q: object, q_t: object) -> np.ndarray:
        """Generalized airloads on every joint (the forceUserFunction).

        Exudyn's numerical Jacobian moves one coordinate at a time from the state it linearizes at, so that
        state is kept: a call that differs from it in one blade joint re-evaluates only the points outboard
        of that joint (:meth:`_one_joint`, the same nonlinear airloads), one that differs in a trunk position
        or in a joint off the hub's path returns its forces; any other call is evaluated in full and becomes
        the kept state.
        """
        if not self.chains:
            return np.zeros(self.n)
        q, qd = np.asarray(q, dtype=float), np.asarray(q_t, dtype=float)
        base = self._base
        if base is not None:
            moved, spun = np.flatnonzero(q != base["q"]), np.flatnonzero(qd != base["qd"])
            if len(moved) + len(spun) == 0:
                return base["out"].copy()
            if len(moved) + len(spun) == 1:
                g = int(moved[0]) if len(moved) else int(spun[0])
                if g in self.chain_of:
                    return self._one_joint(base, g, q[g] - base["q"][g], qd[g] - base["qd"][g])
                if len(moved) or g not in self.hub_path:  # a trunk position, or a joint off the hub's path
                    return base["out"].copy()
                return self._evaluate(q, qd)["out"]
        self._base = self._evaluate(q, qd)
        return self._base["out"].copy()


@dataclass(frozen=True)
class AeroSpec:
    """What the Exudyn trees need to carry the airloads: the lifting blades and frames by blade index, the
    rotor centre, the trim inflow (m/s) and the mode; :meth:`for_joints` makes the user function of a tree."""

    lifting: dict[int, airloads.LiftingBlade]
    frames: dict[int, np.ndarray]
    centre: np.ndarray
    inflow_m_s: float
    mode: Mode
    trim: airloads.HoverTrim
    lock_number: float

    def summary(self, dofs: Dofs, coordinates: np.ndarray, radius_m: float) -> dict[str, object]:
        """LinearSystem.meta["aero"]: Lock number, C_T, lambda, thrust, torque; with ``mode = "full"`` blade 1's
        tip flap w/R (coning), lag v/R and twist (deg) at the linearization state (``coordinates``, physical)."""
        t = self.trim
        out: dict[str, object] = {"lock_number": self.lock_number, "thrust_coefficient": t.thrust_coefficient,
                                  "inflow_ratio": t.inflow_ratio, "inflow": "momentum" if t.momentum else "given",
                                  "thrust_n": t.thrust_n, "torque_nm": t.torque_nm}
        if self.mode == "full":
            tip = max(int(lab.split(".")[1][1:]) for lab in dofs.labels if lab.startswith("b1.s"))

            def at(name: str) -> float:
                return float(coordinates[dofs.labels.index(f"b1.s{tip}.{name}")])

            out |= {"coning_deg": np.degrees(at("w") / radius_m), "lag_deg": np.degrees(at("v") / radius_m),
                    "tip_twist_deg": np.degrees(at("rx"))}
        return out

    def for_joints(self, joints: list[Joint]) -> TreeAirloads | None:
        if not any(j.blade >= 0 for j in joints):
            return None
        return TreeAirloads(joints, self.lifting, self.frames, self.centre, self.inflow_m_s, self.mode)


def aero_spec(cfg: ModelConfig, omega: float, frames: dict[int, np.ndarray], centre: np.ndarray,
              mode: Mode) -> AeroSpec | None:
    """The airloads of the rotor of ``cfg`` at Omega (rad/s); None without ``[aero]``."""
    if cfg.aero is None:
        return None
    lifting = airloads.rotor_lifting_blades(cfg)
    trim = airloads.hover_trim(lifting, omega, cfg.aero)
    return AeroSpec(dict(enumerate(lifting)), frames, np.asarray(centre, dtype=float),
                    trim.inflow_m_s(omega, lifting[0].radius_m), mode, trim,
                    airloads.lock_number(cfg.blades[0], cfg.aero))
