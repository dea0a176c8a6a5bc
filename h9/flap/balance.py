"""Generalized harmonic balance (eqs. 31-51): flap response, root loads, hub loads and derivatives.

Blade equations (eq. 29a, with the report's dimensionless coefficients, see :mod:`h9.flap.blade`):
[m]{q''} + [D^C]{q'} + [P + K + D^K - D^A]{q} = [D^V]{x}, x = the five forcing columns of
:data:`h9.flap.aero.CONTROLS`. The steady-state periodic solution (no subharmonics, eq. 39) is
expanded in N harmonics; [Pi], [Theta] turn the periodic ODE into 2J(N+1) linear equations (eq. 43).

Pitch-flap coupling: with theta_qj = c_j + theta_q1 rho_j (c = the modes' built-in coupling,
rho = their ``pitch_ratio``), the coupled pitch p(psi) = theta_q1 sum rho_j q_j is carried as an extra
unknown series with the constraint theta_q1 rho.q - p = 0. For theta_q1 = -inf this becomes the
limit rho.q = 0 with p finite (the report's "-inf" rows), with no large numbers in the matrix.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from h9.flap import fourier
from h9.flap.aero import CONTROLS, Aerodynamics, periodic_coefficients
from h9.flap.blade import FlapModes


@dataclass(frozen=True)
class Response:
    """Harmonics (2(N+1) Fourier coefficients, :mod:`h9.flap.fourier` layout) per forcing column.

    ``q``: (J, 2(N+1), 5) modal coordinates; ``CT``, ``CL``, ``CM``: (2(N+1), 5) hub thrust, roll
    (right side down) and pitch (nose up) of one blade, ``CS``, ``CV``: root moment and shear in the
    rotating frame, all per blade as T / (rho a c Omega^2 R^3) and M / (rho a c Omega^2 R^4)
    (Appendix C). Column k is the derivative with respect to ``CONTROLS[k]`` (per rad).
    """

    q: np.ndarray
    CT: np.ndarray
    CL: np.ndarray
    CM: np.ndarray
    CS: np.ndarray
    CV: np.ndarray

    @property
    def n_harmonics(self) -> int:
        return self.CT.shape[0] // 2 - 1

    def derivatives(self) -> dict[str, float]:
        """The steady (a_0) rows: ``CT_theta0`` ... ``CM_alpha_c`` (12) plus the ``*_inflow`` three."""
        out = {}
        for load in ("CT", "CL", "CM"):
            for k, name in enumerate(CONTROLS):
                out[f"{load}_{name}"] = float(getattr(self, load)[0, k])
        return out

    def hub_harmonics(self, load: str, n_blades: int) -> np.ndarray:
        """Harmonics of ``load`` (CT, CL or CM) for a rotor of ``n_blades``: only multiples of b survive (eq. 50)."""
        coef = getattr(self, load).copy()
        n = np.arange(self.n_harmonics + 1)
        keep = np.concatenate([n % n_blades == 0] * 2)
        coef[~keep] = 0.0
        return coef


def _blocks(pi_blocks: np.ndarray) -> np.ndarray:
    """(I, J, n, n) blocks -> (I n, J n) matrix."""
    i, j, n, _ = pi_blocks.shape
    return pi_blocks.transpose(0, 2, 1, 3).reshape(i * n, j * n)


def solve(modes: FlapModes | None, gamma: float, mu: float, theta_q: float = 0.0, *, n_harmonics: int = 3,
          n_points: int = 32, aero: Aerodynamics | None = None, coefficient_harmonics: int | None = None) -> Response:
    """Forced periodic flap response and hub loads of one blade.

    ``modes=None`` is the rigid rotor, P = inf (no flapping). ``gamma`` is the Lock number,
    ``mu`` the advance ratio, ``theta_q`` the applied pitch-flap coupling theta_q1 (may be -inf).
    ``coefficient_harmonics`` K: harmonics of the periodic coefficients used in [Pi]; the report
    uses K = N (the default), 2N gives the exact Galerkin product.
    """
    aero = aero or Aerodynamics()
    if not gamma > 0:
        raise ValueError(f"gamma must be positive, got {gamma:g}")
    if np.isnan(theta_q) or theta_q == np.inf:
        raise ValueError(f"theta_q must be finite or -inf, got {theta_q}")
    n_h = n_harmonics
    n_k = n_h if coefficient_harmonics is None else coefficient_harmonics
    if n_k < n_h:
        raise ValueError(f"coefficient_harmonics must be >= n_harmonics ({n_h}), got {n_k}")
    size = 2 * (n_h + 1)
    c = periodic_coefficients(modes, mu, aero, n_points)

    def coef(samples: np.ndarray) -> np.ndarray:  # azimuth first -> coefficients last
        return fourier.coefficients(np.moveaxis(samples, 0, -1), n_k)

    def pi(samples: np.ndarray) -> np.ndarray:
        return fourier.product(coef(samples), n_h)

    theta1, theta2 = fourier.derivative(n_h, 1), fourier.derivative(n_h, 2)
    eye = np.eye(size)
    forcing = fourier.coefficients(np.moveaxis(c.forcing, 0, -1), n_h)  # (J+2, 5, size)
    n_modes = 0 if modes is None else modes.n_modes
    if n_modes == 0:
        x = np.zeros((0, size, len(CONTROLS)))
        pitch = np.zeros((size, len(CONTROLS)))
    else:
        j = slice(0, n_modes)
        gamma_inv = 1.0 / gamma
        mass = np.vstack([modes.mass, modes.moment_mass, modes.shear_mass]) * gamma_inv  # (J+2, J)
        # stiffness: elastic + centrifugal for the blade rows, the centrifugal relief m_y for the moment row
        stiff = np.vstack([modes.stiffness, modes.moment_mass, np.zeros(n_modes)]) * gamma_inv
        z = stiff[None] + c.stiffness - c.pitch[:, :, None] * modes.pitch_coupling[None, None, :]
        h_all = mass[:, :, None, None] * theta2[None, None] + pi(c.damping) @ theta1 + pi(z)
        h_pitch = -pi(c.pitch)  # (J+2, size, size): the term -int s g V_1 p
        # unknowns: q_1..q_J, p ; equations: the J blade equations and the coupling constraint
        n_eq = (n_modes + 1) * size
        a = np.zeros((n_eq, n_eq))
        a[: n_modes * size, : n_modes * size] = _blocks(h_all[j])
        a[: n_modes * size, n_modes * size :] = h_pitch[j].reshape(n_modes * size, size)
        rho = modes.pitch_ratio
        if np.isinf(theta_q):
            a[n_modes * size :, : n_modes * size] = np.kron(rho[None, :], eye)
        else:
            a[n_modes * size :, : n_modes * size] = np.kron(theta_q * rho[None, :], eye)
            a[n_modes * size :, n_modes * size :] = -eye
        rhs = np.zeros((n_eq, len(CONTROLS)))
        rhs[: n_modes * size] = forcing[j].transpose(0, 2, 1).reshape(n_modes * size, len(CONTROLS))
        sol = np.linalg.solve(a, rhs)
        x = sol[: n_modes * size].reshape(n_modes, size, len(CONTROLS))
        pitch = sol[n_modes * size :]
    cs, cv = (_root_load(row, h_all if n_modes else None, h_pitch if n_modes else None, x, pitch, forcing)
              for row in (n_modes, n_modes + 1))
    sin = np.zeros(size)
    sin[n_h + 2] = 1.0
    cos = np.zeros(size)
    cos[1] = 1.0
    return Response(q=x, CT=cv, CL=-fourier.product(sin, n_h) @ cs, CM=-fourier.product(cos, n_h) @ cs, CS=cs, CV=cv)


def _root_load(row: int, h_all: np.ndarray | None, h_pitch: np.ndarray | None, x: np.ndarray,
               pitch: np.ndarray, forcing: np.ndarray) -> np.ndarray:
    """Harmonics of a root load (eq. 46): the direct aerodynamic part minus H x minus the coupled pitch's."""
    out = forcing[row].T.copy()  # (size, 5)
    if h_all is not None:
        out -= np.einsum("jab,jbk->ak", h_all[row], x)
        out -= h_pitch[row] @ pitch
    return out
