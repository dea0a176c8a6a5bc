"""Fourier operators of NASA TN D-7856, Appendix B: coefficients, phase shift, derivative, product.

A 2 pi-periodic function truncated at N harmonics,
``f(psi) = sum_{n=0..N} a_n cos(n psi) + b_n sin(n psi)``, is stored as the vector
``[a_0, ..., a_N, b_0, ..., b_N]`` of length 2(N+1). ``b_0`` multiplies sin(0) and is kept, as in
the report, for symmetry (eqs. 40-42); every operator here leaves it decoupled.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np


def azimuths(n_points: int) -> np.ndarray:
    """The IN equally spaced azimuths psi_i = 2 pi i / IN, rad."""
    return 2.0 * np.pi * np.arange(n_points) / n_points


def coefficients(samples: np.ndarray, n_harmonics: int) -> np.ndarray:
    """Fourier coefficients (eq. B1, by the trapezoidal rule) of samples at :func:`azimuths`.

    ``samples`` has the azimuth along its last axis; the result has 2(N+1) entries there instead.
    Exact for trigonometric polynomials of degree < IN - N.
    """
    samples = np.asarray(samples, dtype=float)
    n_points = samples.shape[-1]
    if n_harmonics >= n_points / 2:
        raise ValueError(f"{n_harmonics} harmonics need more than {2 * n_harmonics} azimuth points, got {n_points}")
    n = np.arange(n_harmonics + 1)
    psi = azimuths(n_points)
    cos, sin = np.cos(np.outer(n, psi)), np.sin(np.outer(n, psi))
    scale = np.full(n_harmonics + 1, 2.0 / n_points)
    scale[0] = 1.0 / n_points
    a = samples @ (cos.T * scale)
    b = samples @ (sin.T * scale)
    return np.concatenate([a, b], axis=-1)


def evaluate(coef: np.ndarray, psi: np.ndarray | float) -> np.ndarray:
    """Value of the series ``coef`` (last axis 2(N+1)) at azimuths ``psi`` (rad)."""
    coef = np.asarray(coef, dtype=float)
    n_harmonics = coef.shape[-1] // 2 - 1
    n = np.arange(n_harmonics + 1)
    psi = np.asarray(psi, dtype=float)
    arg = np.multiply.outer(n, psi)
    return np.tensordot(coef[..., : n_harmonics + 1], np.cos(arg), 1) + np.tensordot(
        coef[..., n_harmonics + 1 :], np.sin(arg), 1
    )


def phase(shift_rad: float, n_harmonics: int) -> np.ndarray:
    """Phase-shift matrix [Phi(Delta)] (eq. B6): coefficients of f(psi + Delta) from those of f."""
    n = np.arange(n_harmonics + 1)
    c, s = np.diag(np.cos(n * shift_rad)), np.diag(np.sin(n * shift_rad))
    return np.block([[c, s], [-s, c]])


def derivative(n_harmonics: int, order: int = 1) -> np.ndarray:
    """Derivative matrix [Theta]^K (eqs. B9-B10): coefficients of d^K f / d psi^K."""
    n = np.diag(np.arange(n_harmonics + 1, dtype=float))
    zero = np.zeros_like(n)
    theta = np.block([[zero, n], [-n, zero]])
    return np.linalg.matrix_power(theta, order)


@lru_cache(maxsize=32)
def _product_basis(n_coef: int, n_harmonics: int) -> np.ndarray:
    """T[c, out, in]: coefficients (out, up to N) of basis_c(f) * basis_in(g), by the trig identities.

    ``c`` runs over the 2(K+1) basis functions cos(k psi), sin(k psi) of f (K = n_coef - 1),
    ``in`` over the 2(N+1) of g. The b_0 row/column is set to carry a_0 of f on the diagonal, as in
    the report's [Pi] (its (N+1)-th row has only a_0 on the diagonal), so that b_0 stays decoupled.
    """
    nk, nn = n_coef, n_harmonics + 1
    t = np.zeros((2 * nk, 2 * nn, 2 * nn))

    def add(c: int, out_kind: int, m: int, inp: int, value: float) -> None:
        # out_kind 0: cos(m psi), 1: sin(m psi); sin(-m) = -sin(m), cos(-m) = cos(m)
        if out_kind == 1 and m < 0:
            m, value = -m, -value
        m = abs(m)
        if m < nn and not (out_kind == 1 and m == 0):
            t[c, out_kind * nn + m, inp] += value

    for k in range(nk):
        for j in range(nn):
            for f_kind in (0, 1):
                for g_kind in (0, 1):
                    if (f_kind == 1 and k == 0) or (g_kind == 1 and j == 0):
                        continue
                    c, inp = f_kind * nk + k, g_kind * nn + j
                    if f_kind == 0 and g_kind == 0:  # cos k cos j
                        add(c, 0, j + k, inp, 0.5)
                        add(c, 0, j - k, inp, 0.5)
                    elif f_kind == 0 and g_kind == 1:  # cos k sin j
                        add(c, 1, j + k, inp, 0.5)
                        add(c, 1, j - k, inp, 0.5)
                    elif f_kind == 1 and g_kind == 0:  # sin k cos j
                        add(c, 1, k + j, inp, 0.5)
                        add(c, 1, k - j, inp, 0.5)
                    else:  # sin k sin j
                        add(c, 0, j - k, inp, 0.5)
                        add(c, 0, j + k, inp, -0.5)
    t[0, nn, nn] = 1.0  # b_0 row: a_0 of f on the diagonal (report's convention)
    return t


def product(coef_f: np.ndarray, n_harmonics: int) -> np.ndarray:
    """Fourier product matrix [Pi(f)] (eqs. B12-B15): coefficients of f g = [Pi(f)] (coefficients of g).

    ``coef_f`` holds the coefficients of the known function f with K harmonics, shape (..., 2(K+1));
    the result has shape (..., 2(N+1), 2(N+1)) and gives the product truncated at N harmonics.
    With K = N this is the report's operator, which uses the harmonics of f up to N only; K = 2N
    makes it the exact Galerkin projection of the product of two N-harmonic series.
    """
    coef_f = np.asarray(coef_f, dtype=float)
    n_coef = coef_f.shape[-1] // 2
    return np.tensordot(coef_f, _product_basis(n_coef, n_harmonics), 1)
