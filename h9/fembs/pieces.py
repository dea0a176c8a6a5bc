"""The FE blade cut at its hinges into elastic pieces, each reduced to a few coordinates (Craig-Bampton).

The mesh, elements and sections are the FEM side's (:mod:`h9.structure`): ``n_elements`` rotating
Euler-Bernoulli elements with consistent mass, nodes on the hinges and the pitch bearing. A piece runs
from one cut to the next: the root clamp (x = 0), a hinge or the pitch bearing, to the next one or
the tip. The cut at the (locked) bearing keeps the pitch change out of the outermost piece: a uniformly
pitched piece has modes whose flap and lag parts pair up exactly (below). Each piece is described in
blade axes (x radial, y in the rotor plane, z along the rotor axis; pitch is in the section
properties) relative to its *base*: the tree link carrying its inboard node, which is clamped to it.

Coordinates of a piece (Craig-Bampton with the base as the fixed interface):

* a piece that ends at a cut (the next hinge or the bearing) has that node's six displacements
  u, v, w, rx, ry, rz as *constraint modes* (the static shapes Psi = [-K_ii^-1 K_ib; I] of the
  interior); these six are coordinates of the kinematic tree (three prismatic and three revolute
  joints), so what lies outboard sits on the deformed node;
* its interior nodes add *fixed-interface normal modes*: the non-rotating modes of K0, M with the
  inboard node (and the outboard one, if it is an interface) clamped, lowest first. The outermost
  piece (free tip) has only these: its cantilever modes. They enter as their *family parts*: each
  mode split into its axial (u), lag (v, rz), flap (w, ry) and torsion (rx) DOFs, the parts of each
  family reduced to the directions that carry energy in the norm M + K0 / w_n^2 (w_n the highest mode
  kept; those below SPLIT_TOLERANCE move no Rayleigh quotient by more than that) and M-orthonormalised.
  The span
  contains the modes, and every coordinate has one DOF family, so kinetic-energy shares and mode
  labels mean what they mean on the FEM side (a pitched blade's modes bend about the section's
  principal axes: 75 % flap and 25 % lag at 30 deg, which one family per mode would misreport). A
  pitched piece gets about 1.5 coordinates per mode, an unpitched one exactly one.

With one element per inner piece (the paper's 32-element mesh) the inner pieces have no interior and
are exact; the outermost piece keeps ``n_modes`` modes.

Inertia is carried by *particles*, so that the flexible body's equations (:mod:`h9.fembs.body`) are
those of point masses moving with a floating frame: at each of GAUSS_POINTS Gauss points of every
element a point on the beam axis with the section's mass and three offsets d_k along the principal
axes of the section's rotary inertia J (a pair of points at +-d_k, each offset carrying the pair's
mass; the masses reproduce J exactly, the radial one is zero for a plane section). An offset turns
with the section's small rotation theta as Lambda(theta) d, Lambda = I + [theta]x + [theta]x^2 / 2
(the exponential map to second order, what the FE element's spin forms are built on). The quadrature
is exact for the element's polynomials, so the particles' kinetic energy is the FE element's
consistent one.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
import scipy.linalg as sla

from h9.config import BladeConfig
from h9.rigid_body import skew
from h9.structure.beam import _shape_rows, element_matrices, section_inertia_tensor
from h9.structure.blade import mesh
from h9.structure.sections import centrifugal_tension, section_at

GAUSS_POINTS = 4
"""Gauss points per element for the particles: exact to degree 7 (the products of the element's cubic
shape functions are of degree 6)."""
OFFSET_M = 1.0
"""Length (m) of the rotary-inertia offsets (any value gives the same inertia)."""
TIP_NAMES = ("u", "v", "w", "rx", "ry", "rz")
"""The outboard-interface coordinates of a hinge piece, in the FE node order (ry = -w', rz = v')."""
NODE_FAMILIES = ("S", "L", "F", "T", "F", "L")
"""DOF family of each FE node DOF u, v, w, rx, ry, rz (flap w and ry = -w', lag v and rz = v')."""
SPLIT_TOLERANCE = 1e-13
"""Family-part directions with less energy than this (in M + K0 / w_n^2, of a unit mode) are round-off. The
flap parts of a pitched blade's flap- and lag-like modes are nearly parallel: the directions that tell
them apart carry 1e-10 of the mass but stiffness that matters (dropping those below 1e-10 in the mass
norm alone moved the first frequencies by 2e-5)."""


@dataclass(frozen=True)
class Particles:
    """The Gauss points of a piece; positions relative to its inboard node, blade axes."""

    mass: np.ndarray
    """(G,) kg, the section's mass per Gauss weight"""
    position: np.ndarray
    """(G, 3) m, on the beam axis, undeformed"""
    translation: np.ndarray
    """(G, 3, n) displacement of the axis point per unit coordinate"""
    rotation: np.ndarray
    """(G, 3, n) section rotation theta per unit coordinate"""
    offset: np.ndarray
    """(G, 3, 3) the offsets d_k (rows k) along the principal axes of the section's rotary inertia"""
    offset_mass: np.ndarray
    """(G, 3) kg: J = sum_k offset_mass_k (|d_k|^2 I - d_k d_k^T) per Gauss weight"""

    def mass_matrix(self) -> np.ndarray:
        """The consistent mass matrix on the piece's coordinates (to first order: d_k x theta)."""
        M = np.einsum("g,gik,gil->kl", self.mass, self.translation, self.translation)
        for k in range(3):
            E = np.einsum("gij,gjn->gin", -np.array([skew(d) for d in self.offset[:, k]]), self.rotation)
            M += np.einsum("g,gik,gil->kl", self.offset_mass[:, k], E, E)
        return M


@dataclass(frozen=True)
class Piece:
    """One elastic piece (module docstring). Matrices in its local DOFs (6 per node, inboard node first)."""

    x0: float
    """radius (m) of the inboard node (the interface to the base)"""
    nodes: np.ndarray
    """node radii (m), inboard node first"""
    M: np.ndarray
    C: np.ndarray
    """kinetic bilinear form per unit Omega of spin about z (FEM convention), for checks"""
    K0: np.ndarray
    Kw: np.ndarray
    """spin softening per Omega^2 (FEM convention), for checks"""
    KN: np.ndarray
    """centrifugal tension stiffness per Omega^2 with the blade's tension model"""
    KN_exact: np.ndarray
    """the same with the exact tension N(x) (the prestress of the rotating equilibrium)"""
    basis: np.ndarray
    """local DOFs x coordinates: the constraint modes (TIP_NAMES, if ``n_tip``), then the modal coordinates"""
    n_tip: int
    """6 if the outboard node is an interface (tree coordinates), else 0"""
    families: tuple[str, ...]
    """DOF family of every modal coordinate"""
    frequencies_hz: np.ndarray
    """non-rotating fixed-interface frequencies of the normal modes whose span is kept"""
    particles: Particles

    @property
    def n(self) -> int:
        return self.basis.shape[1]

    @property
    def n_modal(self) -> int:
        """modal coordinates (the family parts of the normal modes)"""
        return self.n - self.n_tip

    def reduced(self, A: np.ndarray) -> np.ndarray:
        """basis^T A basis."""
        return self.basis.T @ A @ self.basis

    @cached_property
    def stiffness(self) -> tuple[np.ndarray, np.ndarray]:
        """K0 and KN_exact (per Omega^2) on the piece's coordinates."""
        return self.reduced(self.K0), self.reduced(self.KN_exact)


def cuts_m(blade: BladeConfig) -> list[float]:
    """Radii (m) where the blade is cut into pieces: hinges and pitch bearing."""
    return sorted({x for x in (blade.flap_hinge_m, blade.lag_hinge_m, blade.pitch_bearing_m) if x is not None})


def piece_bounds(blade: BladeConfig) -> list[tuple[int, int]]:
    """(first, last) node index of every piece along the FE mesh."""
    x = mesh(blade)
    ends = [0, *(int(np.argmin(np.abs(x - c))) for c in cuts_m(blade)), len(x) - 1]
    return list(zip(ends[:-1], ends[1:]))


def _tension(blade: BladeConfig, a: float, b: float, model: str):
    """N(s) (N, per Omega^2) on the element [a, b], s from a: the FEM side's element tension."""
    if model == "midpoint":
        n_mid = centrifugal_tension(blade, 1.0, 0.5 * (a + b))
        return lambda s: n_mid
    return lambda s: centrifugal_tension(blade, 1.0, a + s)


def _normal_modes(K: np.ndarray, M: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``n`` lowest mass-normalised modes of K, M and their frequencies (Hz)."""
    if n == 0 or K.shape[0] == 0:
        return np.zeros((K.shape[0], 0)), np.zeros(0)
    w2, phi = sla.eigh(K, M, subset_by_index=[0, min(n, K.shape[0]) - 1])
    return phi, np.sqrt(np.maximum(w2, 0.0)) / (2.0 * np.pi)


def family_parts(phi: np.ndarray, M: np.ndarray, K: np.ndarray, dof_families: np.ndarray
                 ) -> tuple[np.ndarray, tuple[str, ...]]:
    """The family parts of the mass-normalised modes ``phi`` (columns) of K, M: per family the directions
    that carry energy in M + K / w_n^2, M-orthonormal, and their families (module docstring)."""
    if phi.shape[1] == 0:
        return phi, ()
    energy = M + K / float(np.max(np.diag(phi.T @ K @ phi)))
    cols, fams = [], []
    for f in ("S", "L", "F", "T"):
        parts = np.where((dof_families == f)[:, None], phi, 0.0)
        w, v = np.linalg.eigh(parts.T @ energy @ parts)
        span = parts @ v[:, w > SPLIT_TOLERANCE]
        wm, vm = np.linalg.eigh(span.T @ M @ span)  # then M-orthonormal (well conditioned for the solvers)
        cols.append(span @ (vm / np.sqrt(wm)))
        fams += [f] * span.shape[1]
    return np.hstack(cols), tuple(fams)


def _particles(blade: BladeConfig, pitch_deg: float, nodes: np.ndarray, basis: np.ndarray) -> Particles:
    gx, gw = np.polynomial.legendre.leggauss(GAUSS_POINTS)
    mass, pos, trans, rot, off, off_mass = [], [], [], [], [], []
    for e, (a, b) in enumerate(zip(nodes[:-1], nodes[1:])):
        h = b - a
        sec = section_at(blade, pitch_deg, 0.5 * (a + b))
        moments, axes = np.linalg.eigh(section_inertia_tensor(sec))
        pair_mass = (np.sum(moments) - 2.0 * moments) / (2.0 * OFFSET_M**2)  # per length, of both points
        B = basis[6 * e: 6 * e + 12]
        for xi_g, w_g in zip(0.5 * (gx + 1.0), 0.5 * gw * h):
            r = _shape_rows(h, xi_g)
            mass.append(w_g * sec.rhoA)
            pos.append([a + xi_g * h - nodes[0], 0.0, 0.0])
            trans.append(np.vstack([r["u"], r["v"], r["w"]]) @ B)
            rot.append(np.vstack([r["phi"], -r["dw"], r["dv"]]) @ B)
            off.append(OFFSET_M * axes.T)
            off_mass.append(w_g * np.where(pair_mass > 1e-14 * np.sum(moments), pair_mass, 0.0))
    return Particles(*(np.array(v) for v in (mass, pos, trans, rot, off, off_mass)))


@lru_cache(maxsize=16)
def blade_pieces(blade: BladeConfig, pitch_deg: float, n_modes: int) -> tuple[Piece, ...]:
    """The pieces of ``blade`` at collective ``pitch_deg``, root first; the outermost keeps ``n_modes``
    normal modes (all it has if fewer), the hinge pieces all of theirs."""
    x = mesh(blade)
    bounds = piece_bounds(blade)
    out = []
    for k, (i0, i1) in enumerate(bounds):
        nodes = x[i0: i1 + 1]
        n_loc = 6 * len(nodes)
        mats = {name: np.zeros((n_loc, n_loc)) for name in ("M", "C", "K0", "Kw", "KN", "KN_exact")}
        for e, (a, b) in enumerate(zip(nodes[:-1], nodes[1:])):
            sec = section_at(blade, pitch_deg, 0.5 * (a + b))
            em = element_matrices(b - a, sec, _tension(blade, a, b, blade.tension))
            idx = np.ix_(np.r_[6 * e: 6 * e + 12], np.r_[6 * e: 6 * e + 12])
            for name, value in (("M", em.M), ("C", em.C), ("K0", em.K0), ("Kw", em.K_omega2), ("KN", em.K_N)):
                mats[name][idx] += value
            mats["KN_exact"][idx] += element_matrices(b - a, sec, _tension(blade, a, b, "exact")).K_N
        last = k == len(bounds) - 1
        n_tip = 0 if last else 6
        interior = np.arange(6, n_loc - n_tip)
        boundary = np.arange(n_loc - n_tip, n_loc)
        K, M = mats["K0"], mats["M"]
        phi, f = _normal_modes(K[np.ix_(interior, interior)], M[np.ix_(interior, interior)],
                               n_modes if last else len(interior))
        phi, families = family_parts(phi, M[np.ix_(interior, interior)], K[np.ix_(interior, interior)],
                                     np.tile(NODE_FAMILIES, len(nodes))[interior])
        basis = np.zeros((n_loc, n_tip + phi.shape[1]))
        if n_tip:
            basis[boundary, :n_tip] = np.eye(n_tip)
            if len(interior):
                basis[interior, :n_tip] = -np.linalg.solve(K[np.ix_(interior, interior)], K[np.ix_(interior, boundary)])
        basis[interior, n_tip:] = phi
        out.append(Piece(float(nodes[0]), nodes, basis=basis, n_tip=n_tip, families=families, frequencies_hz=f,
                         particles=_particles(blade, pitch_deg, nodes, basis), **mats))
    return tuple(out)
