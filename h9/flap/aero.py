"""Quasi-steady strip-theory blade loads (eqs. 16-30, 55-56) as periodic modal coefficients.

Dimensionless lift per unit span (eq. 25a), U_T = r + mu sin psi:
F = (s/2) { U_T^2 [theta0 + theta_s sin psi + theta_c cos psi + sum theta_qj q_j]
            - U_T [lambda + sum phi_j q_j' + mu cos psi sum phi_j' q_j] }.
The section lift is :func:`h9.airloads.section_loads` (the strip theory the model sides share) with
a = 1, no drag, per rho a c Omega^2 R^2; its derivatives about zero pitch and inflow, V_1 = dF/dtheta =
U_T^2/2 and -dF/dU_P = U_T/2, are the coefficients below. It is written
F = s sum_k V_k x_k - s [V^C_j q_j' + (V^K_j + theta_qj V_1) q_j] (eq. 26) with the
forcing "controls" x = (theta0, theta_s, theta_c, alpha_c, lambda_0), all in rad (lambda_0, a uniform
inflow ratio positive down through the disc, is dimensionless).

The alpha_c forcing has two readings, and h9 offers both (``Aerodynamics.alpha_c``):

* ``"report"`` (default): V_4 = mu sin(psi) U_T / 2. It reproduces every tabulated alpha_c derivative
  of Appendix C at P = inf to the printed digit (e.g. CT_alpha_c = 0.0023, 0.0473, 0.1364 at
  mu = 0.1, 0.5, 1.0) and the finite-P cells like the other derivatives. The default, because the
  published tables and the CLI contract are defined by it.
* ``"uniform"``: V_4 = mu U_T / 2, the inflow lambda = -mu alpha_c of a shaft tilted by alpha_c.
  This is the physical shaft-angle derivative and the one Table 1 implies (CT = mu/4,
  a0 = gamma mu / (6 P^2)); with it the tables' alpha_c cells are not reproduced
  (CT_alpha_c(P = inf, mu = 0.1) = mu B^2 / 4 = 0.0235 against the printed 0.0023).
  Use it for design work; tests/test_flap_rigid.py checks it against Table 1.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from h9.airloads import section_loads
from h9.flap.blade import FlapModes
from h9.flap.fourier import azimuths

CONTROLS = ("theta0", "theta_s", "theta_c", "alpha_c", "inflow")
"""Forcing columns of every response: collective, sine and cosine cyclic, shaft angle, inflow."""

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(6)


@dataclass(frozen=True)
class Aerodynamics:
    """Options of the lift model; the defaults are those of the report's Appendix C tables.

    * ``tip_loss`` B: no lift outboard of r = B (eq. 56); ``root_cutout``: none inboard of it.
    * ``reversed_flow``: ``"full"`` s = sgn(U_T); ``"no_lift"`` s = 0 where U_T < 0;
      ``"neglected"`` s = 1 (eq. 22).
    * ``compressibility``: Prandtl-Glauert 1/sqrt(1 - M^2) with M = ``tip_mach`` * U_T, either
      ``"reference"`` (one factor at r = 3/4, psi = 0) or ``"local"`` (at every r, psi) (eqs. 23, 55).
    * ``alpha_c``: ``"report"`` (tables, V_4 = mu sin psi U_T/2) or ``"uniform"`` (V_4 = mu U_T/2).
    """

    tip_loss: float = 0.97
    root_cutout: float = 0.0
    reversed_flow: Literal["full", "no_lift", "neglected"] = "full"
    compressibility: Literal["none", "reference", "local"] = "none"
    tip_mach: float = 0.0
    alpha_c: Literal["report", "uniform"] = "report"

    def __post_init__(self) -> None:
        if not 0.0 <= self.root_cutout < self.tip_loss <= 1.0:
            raise ValueError(f"need 0 <= root_cutout < tip_loss <= 1, got {self.root_cutout:g}, {self.tip_loss:g}")
        choices = {"reversed_flow": ("full", "no_lift", "neglected"),
                   "compressibility": ("none", "reference", "local"), "alpha_c": ("report", "uniform")}
        for name, allowed in choices.items():
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name} must be one of {allowed}, got {getattr(self, name)!r}")
        if self.compressibility != "none" and not 0.0 < self.tip_mach < 1.0:
            raise ValueError(f"tip_mach must lie in (0, 1) with compressibility, got {self.tip_mach:g}")


@dataclass(frozen=True)
class PeriodicCoefficients:
    """Eq. 30 integrals at the IN azimuths, for test functions g = (phi_1 .. phi_J, r, 1).

    Row index g: 0..J-1 the flap equations (D), J the root moment (Q), J+1 the root shear (W).
    Shapes: damping (IN, J+2, J) = int s g V^C_j; stiffness (IN, J+2, J) = int s g V^K_j;
    pitch (IN, J+2) = int s g V_1 (times theta_qj gives D^A, Q^A, W^A); forcing (IN, J+2, 5) = int s g V_k.
    """

    damping: np.ndarray
    stiffness: np.ndarray
    pitch: np.ndarray
    forcing: np.ndarray


def _lift_factor(r: np.ndarray, ut: np.ndarray, aero: Aerodynamics) -> np.ndarray:
    """s(r, psi) inside root_cutout < r < tip_loss."""
    if aero.reversed_flow == "full":
        s = np.sign(ut)
    elif aero.reversed_flow == "no_lift":
        s = (ut > 0).astype(float)
    else:
        s = np.ones_like(ut)
    if aero.compressibility == "reference":
        s = s / np.sqrt(1.0 - (0.75 * aero.tip_mach) ** 2)
    elif aero.compressibility == "local":
        mach = aero.tip_mach * np.abs(ut)
        if np.any(mach >= 1.0):
            raise ValueError(f"local Mach number reaches {mach.max():.3g} >= 1: Prandtl-Glauert does not apply")
        s = s / np.sqrt(1.0 - mach**2)
    return s


def periodic_coefficients(modes: FlapModes | None, mu: float, aero: Aerodynamics,
                          n_points: int) -> PeriodicCoefficients:
    """Sample the eq. 30 integrals at ``n_points`` azimuths; ``modes=None`` means no flap modes (P = inf).

    The radial integrals are exact for the piecewise-cubic shapes (6-point Gauss on every segment,
    split at the reversed-flow boundary r = -mu sin psi, the cutout and the tip loss); with local
    compressibility the span is cut into 16 more segments.
    """
    inner = np.array([aero.root_cutout, aero.tip_loss])
    if aero.compressibility == "local":  # not polynomial in r: subdivide the span
        inner = np.linspace(aero.root_cutout, aero.tip_loss, 17)
    if modes is not None:
        bp = modes.breakpoints
        inner = np.concatenate([inner, bp[(bp > aero.root_cutout) & (bp < aero.tip_loss)]])
    psi = azimuths(n_points)
    sin, cos = np.sin(psi)[:, None], np.cos(psi)[:, None]
    r_rev = np.clip(-mu * np.sin(psi), aero.root_cutout, aero.tip_loss)  # an end point if outside
    breaks = np.sort(np.column_stack([np.broadcast_to(np.unique(inner), (n_points, np.unique(inner).size)),
                                      r_rev]), axis=1)
    a, b = breaks[:, :-1, None], breaks[:, 1:, None]
    r = (0.5 * (a + b) + 0.5 * (b - a) * _GAUSS_X).reshape(n_points, -1)  # (IN, n_r)
    w = np.broadcast_to(0.5 * (b - a) * _GAUSS_W, (n_points, a.shape[1], _GAUSS_X.size)).reshape(n_points, -1)
    ut = r + mu * sin
    sw = _lift_factor(r, ut, aero) * w
    if modes is None:
        phi = dphi = np.zeros((0,) + r.shape)
    else:
        phi, dphi = (f.reshape((modes.n_modes,) + r.shape) for f in modes.shapes(r.ravel()))
    g = np.concatenate([phi, r[None], np.ones_like(r)[None]]) * sw[None]  # test functions x s x weight
    lift = section_loads(ut, 0.0, 0.0, lift_slope=1.0)  # eq. 25a about zero pitch and inflow
    v1 = lift.dn_dtheta  # U_T^2 / 2
    vc = -lift.dn_dup  # U_T / 2
    v4 = mu * sin * vc if aero.alpha_c == "report" else mu * vc
    forcing_v = np.stack([v1, v1 * sin, v1 * cos, v4, lift.dn_dup], axis=-1)  # (IN, n_r, 5)
    gt = g.transpose(1, 0, 2)  # (IN, J+2, n_r): batched matrix products over the azimuths
    return PeriodicCoefficients(
        damping=gt @ (phi * vc).transpose(1, 2, 0),
        stiffness=gt @ (dphi * mu * cos * vc).transpose(1, 2, 0),
        pitch=(gt @ v1[:, :, None])[..., 0],
        forcing=gt @ forcing_v,
    )
