"""Rotating 3D Euler-Bernoulli beam element in the rotating frame (spin about z at Omega).

Node DOFs, in this order: u (axial, x), v (lag, y), w (flap, z), rx (torsion), ry = -w', rz = v'.
Axial displacement and torsion are linear, both bending directions cubic Hermite; all matrices are
consistent and integrated exactly by Gauss quadrature. Per unit length the element carries

* mass: rhoA (u, v, w), rotary inertia of the section about y and z (with the pitch coupling rhoIyz),
  polar inertia rho(Iyy + Izz) for torsion;
* elastic stiffness: EA u'^2, EIzz v''^2 + 2 EIyz v'' w'' + EIyy w''^2, GJ phi'^2;
* centrifugal (rotating-frame) terms at speed Omega (rad/s), with tension N(x):
  geometric stiffness N (v'^2 + w'^2), trapeze N (Iyy + Izz)/A phi'^2, spin softening -Omega^2 rhoA (u^2 + v^2),
  the Coriolis coupling 2 Omega rhoA between u' and v;
* the section's rotational kinetic energy 1/2 w^T J(theta) w with w = Omega e_z + theta' to second order in the
  section rotation theta = (phi, -w', v'): its Omega^2 part contains the propeller moment
  Omega^2 rho (Izz - Iyy) phi^2 (= Omega^2 rho (I_lag - I_flap) cos 2 alpha), its Omega part small gyroscopic
  couplings of the section rotations. Kept whole, a rigid rotation of a spinning blade costs no energy.

``point_mass_matrices`` gives the same kinetic terms for a rigid body at a node (the tip mass).

``element_matrices`` returns M, C, K0, K_omega2, K_N for unit Omega (tension of unit Omega^2): the kinetic energy
has the bilinear part Omega q'^T C q, so the gyroscopic matrix is Omega G with G = C - C^T, and at speed Omega
the element stiffness is K0 + Omega^2 (K_omega2 + K_N).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from h9.rigid_body import skew
from h9.structure.sections import Section

NODE_DOFS = ("u", "v", "w", "rx", "ry", "rz")
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(5)


@dataclass(frozen=True)
class ElementMatrices:
    """12 x 12 element matrices (see module docstring)."""

    M: np.ndarray
    C: np.ndarray
    K0: np.ndarray
    K_omega2: np.ndarray
    K_N: np.ndarray
    spin_moment: np.ndarray
    """2 x 12: int J_yz theta_y and int J_yz theta_z, the section's equilibrium spin moment Omega^2 J_yz
    (about x, per unit Omega^2) paired with the bending rotations; it couples hub and section rotations"""

    @property
    def G(self) -> np.ndarray:
        """Gyroscopic matrix for unit Omega."""
        return self.C - self.C.T


def _shape_rows(L: float, xi: float) -> dict[str, np.ndarray]:
    """Rows mapping the 12 element DOFs to u, v, w, phi and their derivatives at xi = x/L."""
    z = np.zeros(12)
    h = np.array([1 - 3 * xi**2 + 2 * xi**3, L * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3, L * (xi**3 - xi**2)])
    dh = np.array([6 * xi**2 - 6 * xi, L * (1 - 4 * xi + 3 * xi**2), 6 * xi - 6 * xi**2, L * (3 * xi**2 - 2 * xi)]) / L
    ddh = np.array([-6 + 12 * xi, L * (-4 + 6 * xi), 6 - 12 * xi, L * (-2 + 6 * xi)]) / L**2
    lin, dlin = np.array([1 - xi, xi]), np.array([-1.0, 1.0]) / L

    def linear(k: int, f: np.ndarray) -> np.ndarray:
        r = z.copy()
        r[[k, 6 + k]] = f
        return r

    def hermite(disp: int, slope: int, sign: float, f: np.ndarray) -> np.ndarray:
        r = z.copy()
        r[[disp, slope, 6 + disp, 6 + slope]] = f * np.array([1.0, sign, 1.0, sign])
        return r

    # v uses (v, rz = v'); w uses (w, ry = -w')
    return {
        "u": linear(0, lin),
        "du": linear(0, dlin),
        "phi": linear(3, lin),
        "dphi": linear(3, dlin),
        "v": hermite(1, 5, 1.0, h),
        "dv": hermite(1, 5, 1.0, dh),
        "ddv": hermite(1, 5, 1.0, ddh),
        "w": hermite(2, 4, -1.0, h),
        "dw": hermite(2, 4, -1.0, dh),
        "ddw": hermite(2, 4, -1.0, ddh),
    }


def element_matrices(L: float, sec: Section, tension: Callable[[float], float]) -> ElementMatrices:
    """Matrices of one element of length ``L`` (m); ``tension(s)`` is N (N) at s in [0, L] for unit Omega^2."""
    M = np.zeros((12, 12))
    C = np.zeros((12, 12))
    J0 = section_inertia_tensor(sec)
    C_sec, E_sec = section_spin_forms(J0)
    spin_moment = np.zeros((2, 12))
    K0 = np.zeros((12, 12))
    Kw = np.zeros((12, 12))
    KN = np.zeros((12, 12))
    for gx, gw in zip(_GAUSS_X, _GAUSS_W):
        xi = 0.5 * (gx + 1.0)
        wt = 0.5 * gw * L
        r = _shape_rows(L, xi)

        def outer(a: str, b: str, r: dict[str, np.ndarray] = r) -> np.ndarray:
            return np.outer(r[a], r[b])

        M += wt * (
            sec.rhoA * (outer("u", "u") + outer("v", "v") + outer("w", "w"))
            + sec.rhoIzz * outer("dv", "dv")
            + sec.rhoIyy * outer("dw", "dw")
            + sec.rhoIyz * (outer("dv", "dw") + outer("dw", "dv"))
            + sec.rhoIp * outer("phi", "phi")
        )
        K0 += wt * (
            sec.EA * outer("du", "du")
            + sec.EIzz * outer("ddv", "ddv")
            + sec.EIyy * outer("ddw", "ddw")
            + sec.EIyz * (outer("ddv", "ddw") + outer("ddw", "ddv"))
            + sec.GJ * outer("dphi", "dphi")
        )
        rot = np.vstack([r["phi"], -r["dw"], r["dv"]])  # section rotation (rx, ry, rz)
        Kw += wt * (-sec.rhoA * (outer("u", "u") + outer("v", "v")) - rot.T @ E_sec @ rot)
        N = tension(xi * L)
        KN += wt * N * (outer("dv", "dv") + outer("dw", "dw") + sec.trapeze_ratio_m2 * outer("dphi", "dphi"))
        # Coriolis: T has rhoA Omega ((x + u) v' - v u'): u-eq gets -2 rhoA Omega v', v-eq +2 rhoA Omega u'
        C += wt * (sec.rhoA * (outer("v", "u") - outer("u", "v")) + rot.T @ C_sec @ rot)
        spin_moment += wt * J0[1, 2] * rot[1:]
    return ElementMatrices(M, C, K0, Kw, KN, spin_moment)


def point_mass_matrices(mass: float, J: np.ndarray) -> ElementMatrices:
    """6 x 6 matrices (one node, :data:`NODE_DOFS`) of a rigid body of ``mass`` (kg) and inertia tensor ``J``
    (kg m^2, hub axes, about its centre at the node): the same kinetic terms as the element's per unit length
    (translational and rotational mass, Coriolis, spin softening, section spin forms). Its centrifugal
    force is in the tension of the elements inboard."""
    t, r = np.arange(3), np.arange(3, 6)
    M = np.zeros((6, 6))
    C = np.zeros((6, 6))
    Kw = np.zeros((6, 6))
    M[t, t] = mass
    M[np.ix_(r, r)] = J
    C_sec, E_sec = section_spin_forms(J)
    C[1, 0], C[0, 1] = mass, -mass
    C[np.ix_(r, r)] = C_sec
    Kw[0, 0] = Kw[1, 1] = -mass
    Kw[np.ix_(r, r)] = -E_sec
    spin = np.zeros((2, 6))
    spin[0, 4] = spin[1, 5] = J[1, 2]
    return ElementMatrices(M, C, np.zeros((6, 6)), Kw, np.zeros((6, 6)), spin)


def section_inertia_tensor(sec: Section) -> np.ndarray:
    """Mass moment of inertia tensor of the section per unit length (kg m) in hub axes."""
    return np.array([[sec.rhoIp, 0.0, 0.0], [0.0, sec.rhoIyy, -sec.rhoIyz], [0.0, -sec.rhoIyz, sec.rhoIzz]])


def section_spin_forms(J0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """C, E of the section's rotational kinetic energy for unit Omega about z, to second order in theta:

    1/2 (e_z + theta')^T Lambda J0 Lambda^T (e_z + theta') = ... + theta'^T C theta + 1/2 theta^T E theta,
    C = J0 W - 1/2 [J0 e_z]x and E = W^T J0 W + 1/2 (J0 e_z e_z^T + e_z e_z^T J0) - (e_z^T J0 e_z) I, W = [e_z]x.
    """
    ez = np.array([0.0, 0.0, 1.0])
    W = skew(ez)
    C = J0 @ W - 0.5 * skew(J0 @ ez)
    E = W.T @ J0 @ W + 0.5 * (np.outer(J0 @ ez, ez) + np.outer(ez, J0 @ ez)) - (ez @ J0 @ ez) * np.eye(3)
    return C, E

