"""Lift options of the strip theory (eqs. 22-23, 55-56) against direct quadrature, blade without flapping."""

import numpy as np
import pytest
from scipy.integrate import dblquad, quad

from h9.flap import Aerodynamics, solve


def thrust_theta0(aero: Aerodynamics, mu: float) -> float:
    return solve(None, 5.0, mu, aero=aero).derivatives()["CT_theta0"]


def reference(mu: float, s) -> float:  # noqa: ANN001
    """CT_theta0 = (1/2pi) int int s(r, psi) U_T^2 / 2 dr dpsi over 0 < r < 1, by adaptive quadrature."""
    val, _ = dblquad(lambda r, psi: s(r, r + mu * np.sin(psi)) * (r + mu * np.sin(psi)) ** 2 / 2,
                     0.0, 2 * np.pi, 0.0, 1.0, epsabs=1e-11)
    return val / (2 * np.pi)


def test_root_cutout_and_tip_loss_in_hover():
    aero = Aerodynamics(tip_loss=0.95, root_cutout=0.2)
    assert thrust_theta0(aero, 0.0) == pytest.approx((0.95**3 - 0.2**3) / 6, rel=1e-13)


@pytest.mark.parametrize("mode", ["full", "no_lift", "neglected"])
def test_reversed_flow_options(mode):
    mu, b = 0.8, 0.97
    s = {"full": lambda r, ut: np.sign(ut) * (r < b), "no_lift": lambda r, ut: (ut > 0) * (r < b),
         "neglected": lambda r, ut: 1.0 * (r < b)}[mode]
    # azimuth: the report's 32-point trapezoidal rule against adaptive quadrature (smooth in psi)
    got = solve(None, 5.0, mu, aero=Aerodynamics(reversed_flow=mode), n_points=128).derivatives()["CT_theta0"]
    assert got == pytest.approx(reference(mu, s), rel=1e-6)


def test_prandtl_glauert():
    mach = 0.6
    ref = Aerodynamics(compressibility="reference", tip_mach=mach)
    factor = 1 / np.sqrt(1 - (0.75 * mach) ** 2)
    assert thrust_theta0(ref, 0.3) == pytest.approx(thrust_theta0(Aerodynamics(), 0.3) * factor, rel=1e-13)
    local = Aerodynamics(compressibility="local", tip_mach=mach)
    exact, _ = quad(lambda r: r**2 / 2 / np.sqrt(1 - (mach * r) ** 2), 0, 0.97)
    assert thrust_theta0(local, 0.0) == pytest.approx(exact, rel=1e-9)
    with pytest.raises(ValueError, match="Mach"):
        thrust_theta0(Aerodynamics(compressibility="local", tip_mach=0.8), 0.5)


def test_inflow_column():
    """A uniform inflow lambda (down through the disc) lowers the thrust: CT_lambda = -B^2/4 without flapping."""
    d = solve(None, 5.0, 0.0).derivatives()
    assert d["CT_inflow"] == pytest.approx(-(0.97**2) / 4, rel=1e-13)


def test_bad_options():
    with pytest.raises(ValueError):
        Aerodynamics(tip_loss=1.2)
    with pytest.raises(ValueError):
        Aerodynamics(reversed_flow="sometimes")
    with pytest.raises(ValueError):
        Aerodynamics(compressibility="local")
