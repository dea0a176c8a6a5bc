"""Rotating 3D Euler-Bernoulli beam element in the rotating frame (spin about z at Omega).

Node DOFs, in this order: u (axial, x), v (lag, y), w (flap, z), rx (torsion), ry = -w', rz = v'.
Axial displacement and torsion are linear, both bending directions cubic Hermite; all matrices are
consistent and integrated exactly by Gauss quadrature. Per unit length the element carries

* mass: rhoA (u, v, w), rotary inertia of the section about y and z (with the pitch coupling rhoIyz),
  polar inertia rho(Iyy + Izz) for torsion;
* elastic stiffness: EA u'^2, EIzz v''^2 + 2 EIyz v'' w'' + EIyy w''^2, GJ phi'^2;
* centrifugal (rotating-frame) terms at speed Omega (rad/s), with tension N(x):
  geometric stiffness N (v'^2 + w'^2), trapeze N (Iyy + Izz)/A phi'^2, spin softening -Omega^2 rhoA (u^2 + v^2),
  propeller moment Omega^2 rho (Izz - Iyy) phi^2 (= Omega^2 rho (I_lag - I_flap) cos 2 alpha), and the Coriolis
  coupling 2 Omega rhoA between u' and v (a skew gyroscopic matrix).

``element_matrices`` returns M, G, K0, K_omega2, K_N for the tension of unit Omega^2: at speed Omega the
element stiffness is K0 + Omega^2 (K_omega2 + K_N) and the damping (gyroscopic) matrix Omega G.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from h9.structure.sections import Section

NODE_DOFS = ("u", "v", "w", "rx", "ry", "rz")
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(5)


@dataclass(frozen=True)
class ElementMatrices:
    """12 x 12 element matrices (see module docstring)."""

    M: np.ndarray
    G: np.ndarray
    K0: np.ndarray
    K_omega2: np.ndarray
    K_N: np.ndarray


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
    G = np.zeros((12, 12))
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
        Kw += wt * (
            -sec.rhoA * (outer("u", "u") + outer("v", "v")) + sec.propeller_inertia_kg_m * outer("phi", "phi")
        )
        N = tension(xi * L)
        KN += wt * N * (outer("dv", "dv") + outer("dw", "dw") + sec.trapeze_ratio_m2 * outer("dphi", "dphi"))
        # Coriolis: T has rhoA Omega ((x + u) v' - v u'): u-eq gets -2 rhoA Omega v', v-eq +2 rhoA Omega u'
        G += wt * 2.0 * sec.rhoA * (outer("v", "u") - outer("u", "v"))
    return ElementMatrices(M, G, K0, Kw, KN)
