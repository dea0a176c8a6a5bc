"""Blade section stiffness and centrifugal tension along the radius x (m), from BladeConfig.

Stiffnesses (EA in N, EI and GJ in N m^2) are multiplied by ``root_stiffness_factor`` for
x < ``root_stiff_end_m``; the mass per length is uniform. The tension N(x) (N) is either the exact
N = rho A Omega^2 (L^2 - x^2) / 2 or, as in GYRBLAD, that value at the midpoint of each of the
``n_elements`` finite elements, constant per element.
"""

from __future__ import annotations

import numpy as np

from h9.config import BladeConfig

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(4)


def root_factor(blade: BladeConfig, x: np.ndarray) -> np.ndarray:
    return np.where(x < blade.root_stiff_end_m, blade.root_stiffness_factor, 1.0)


def tension(blade: BladeConfig, omega: float, x: np.ndarray, model: str) -> np.ndarray:
    """Centrifugal tension N(x) in N at rotor speed omega (rad/s); model 'exact' or 'midpoint'."""
    x = np.asarray(x, dtype=float)
    L = blade.length_m
    if model == "midpoint":
        h = L / blade.n_elements
        x = (np.minimum(np.floor(x / h), blade.n_elements - 1) + 0.5) * h
    return 0.5 * blade.mass_per_length_kg_m * omega**2 * (L**2 - x**2)


def breakpoints(blade: BladeConfig, a: float, b: float) -> np.ndarray:
    """[a, ..., b] split where a stiffness or the element-wise tension jumps."""
    h = blade.length_m / blade.n_elements
    inner = [blade.root_stiff_end_m] + list(h * np.arange(1, blade.n_elements))
    pts = [a] + [p for p in inner if a < p < b] + [b]
    return np.array(sorted(pts))


def integrate(blade: BladeConfig, f, a: float, b: float) -> float:
    """Integral of f(x) over [a, b] by 4-point Gauss on each smooth piece."""
    total = 0.0
    pts = breakpoints(blade, a, b)
    for lo, hi in zip(pts[:-1], pts[1:]):
        x = 0.5 * (hi + lo) + 0.5 * (hi - lo) * _GAUSS_X
        total += 0.5 * (hi - lo) * float(np.dot(_GAUSS_W, f(x)))
    return total


def compliances(blade: BladeConfig, a: float, b: float) -> dict[str, float]:
    """Elastic flexibility integrals over [a, b]: axial dx/EA, torsion dx/GJ, flap and lag dx/EI."""
    E, G = blade.youngs_modulus_pa, blade.shear_modulus_pa
    A, Iy, Iz, J = blade.area_m2, blade.inertia_flap_m4, blade.inertia_lag_m4, blade.torsion_constant_m4
    return {
        "u": integrate(blade, lambda x: 1.0 / (E * A * root_factor(blade, x)), a, b),
        "rx": integrate(blade, lambda x: 1.0 / (G * J * root_factor(blade, x)), a, b),
        "ry": integrate(blade, lambda x: 1.0 / (E * Iy * root_factor(blade, x)), a, b),
        "rz": integrate(blade, lambda x: 1.0 / (E * Iz * root_factor(blade, x)), a, b),
    }


def tension_stiffness(blade: BladeConfig, omega: float, a: float, b: float, model: str) -> np.ndarray:
    """Tension-proportional rotational stiffness (3x3, section axes torsion/flap/lag, N m/rad) of the cell [a, b].

    Torsion: the trapeze effect N (I_flap + I_lag) / A. Bending: -N h^2 / 12 with h = b - a: the
    chain's piecewise-constant slopes overestimate the tension stiffness by that much at second
    order (modified-equation analysis of the uniform chain); removing it keeps the chain
    fourth-order accurate, as the segments' distributed mass already is. Both are the cell integral
    of N over the cell length squared, so the springs stay exactly linear in N, i.e. in Omega^2.
    """
    h = b - a
    n = integrate(blade, lambda x: tension(blade, omega, x, model), a, b) / h**2
    ip_a = (blade.inertia_flap_m4 + blade.inertia_lag_m4) / blade.area_m2
    return n * np.diag([ip_a, -(h**2) / 12.0, -(h**2) / 12.0])
