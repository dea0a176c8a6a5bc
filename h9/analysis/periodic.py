"""Fourier form of a rotor's periodic coefficients M(psi), D(psi), K(psi).

A rotor model in mixed coordinates has coefficients that depend on the azimuth psi of blade 1 only
through rigid rotations, i.e. through low harmonics of psi. Sampling ``LinearSystem.at_azimuth`` at
2H + 1 equal steps gives the Fourier coefficients up to harmonic H exactly when the coefficients are
band-limited to H; :meth:`PeriodicSystem.from_system` raises H until an extra, off-grid sample is
reproduced to ``tol``. Evaluating the series is then much cheaper than rebuilding the model, which
is what makes the Floquet integration of larger models affordable.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from h9.analysis.errors import NotApplicable
from h9.linear import LinearSystem


@dataclass(frozen=True)
class PeriodicSystem:
    """M, D, K as Fourier series in psi (rad): X(psi) = sum_h C_h e^{i h (psi - psi0)}, |h| <= H."""

    base: LinearSystem
    """the system at psi0 (DOF tables, speed, azimuths)"""
    coefficients: np.ndarray
    """complex, shape (3, 2H + 1, n, n): M, D, K; harmonic order h = 0, 1, ..., H, -H, ..., -1"""
    fit_error: float
    """largest relative error of the series at the off-grid check azimuth"""

    @property
    def psi0(self) -> float:
        return self.base.blade_azimuths_rad[0]

    @property
    def n_harmonics(self) -> int:
        return (self.coefficients.shape[1] - 1) // 2

    @cached_property
    def _real_series(self) -> np.ndarray:
        """The series as real terms: rows C_0, 2 Re C_h, -2 Im C_h (h = 1 ... H) of the flattened M, D, K,
        so that X(psi) = C_0 + sum_h (2 Re C_h cos h d - 2 Im C_h sin h d), d = psi - psi0, is one real
        matrix-vector product (the coefficients of h and -h are conjugate: M, D, K are real)."""
        H = self.n_harmonics
        c = self.coefficients.transpose(1, 0, 2, 3).reshape(2 * H + 1, -1)
        return np.vstack([c[:1].real, 2.0 * c[1 : H + 1].real, -2.0 * c[1 : H + 1].imag])

    def matrices(self, psi: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """M, D, K with blade 1 at azimuth ``psi`` (rad)."""
        H = self.n_harmonics
        d = np.arange(1, H + 1) * (psi - self.psi0)
        n = self.coefficients.shape[-1]
        M, D, K = (np.concatenate([[1.0], np.cos(d), np.sin(d)]) @ self._real_series).reshape(3, n, n)
        return M, D, K

    def state_matrix(self, psi: float) -> np.ndarray:
        """x' = A(psi) x with x = [q, q']."""
        M, D, K = self.matrices(psi)
        n = M.shape[0]
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:] = -np.linalg.solve(M, np.hstack([K, D]))
        return A

    @classmethod
    def from_system(cls, system: LinearSystem, tol: float = 1e-6, max_harmonics: int = 16) -> PeriodicSystem:
        """Fit the series to ``system.at_azimuth`` (see module docstring).

        Both H9 sides fit to ~1e-12 with H = 2; matrices from finite differences carry noise that no
        number of harmonics removes (an earlier Exudyn H9: 3e-6), hence the loose default.
        """
        if system.at_azimuth is None:
            raise NotApplicable("this LinearSystem has no at_azimuth: its periodic coefficients are unknown")
        psi0 = system.blade_azimuths_rad[0] if system.blade_azimuths_rad else 0.0
        H, err = 2, np.inf
        while True:
            n_s = 2 * H + 1
            samples = [system.at_azimuth(psi0 + 2.0 * np.pi * j / n_s) for j in range(n_s)]
            stack = np.array([[s.M, s.D, s.K] for s in samples])  # (n_s, 3, n, n)
            coeffs = np.fft.fft(stack, axis=0).transpose(1, 0, 2, 3) / n_s
            fit = cls(system, coeffs, np.nan)
            probe = system.at_azimuth(psi0 + 2.0 * np.pi * 0.3819660 / n_s)
            got = fit.matrices(probe.blade_azimuths_rad[0])
            err = max(float(np.max(np.abs(g - e)) / max(np.max(np.abs(e)), 1e-300))
                      for g, e in zip(got, (probe.M, probe.D, probe.K)))
            if err <= tol:
                return cls(system, coeffs, err)
            if 2 * H > max_harmonics:
                raise ValueError(f"the coefficients are not band-limited to {max_harmonics} harmonics "
                                 f"(fit error {err:.1e})")
            H *= 2
