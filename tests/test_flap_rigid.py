"""Table 1 of NASA TN D-7856: closed forms of the rigid, centrally hinged, spring-restrained blade.

Table 1 is the classical first-harmonic solution without reversed flow, B = 1, alpha_c as the uniform
inflow -mu alpha_c (the form Table 1 implies). The one-harmonic balance reproduces it exactly in hover
and, with the exact Galerkin product (coefficient harmonics 2N), to the stated order in mu. The
report's own [Pi] (coefficients up to N only) drops the coefficients' second harmonic and differs
at O(mu^2): that is tested too, because it is what the Appendix C tables use.
"""

import numpy as np
import pytest

from h9.flap import Aerodynamics, solve
from h9.flap.blade import rigid_blade

TABLE1_AERO = Aerodynamics(tip_loss=1.0, reversed_flow="neglected", alpha_c="uniform")
CASES = [(1.15, 8.0), (1.4, 5.0), (1.0, 6.0)]
CONTROLS = ("theta0", "theta_s", "theta_c", "alpha_c")


def table1(P: float, gamma: float, mu: float) -> dict[str, tuple[float, float, float, float]]:
    """(CT, a0, a1, b1) derivatives of Table 1 (as reconstructed in docs/flap_method.md)."""
    C = 8 * (P**2 - 1) / gamma
    D = 1 + C**2
    G = gamma / P**2
    return {
        "theta0": ((1 + 1.5 * mu**2) / 6, gamma * (1 + mu**2) / (8 * P**2), -(8 / 3) * mu * (1 + C * G / 16) / D,
                   (8 / 3) * mu * (C - G / 16) / D),
        "theta_s": (mu / 4, gamma * mu / (6 * P**2), (-(1 + 2 * mu**2) - (2 / 9) * mu**2 * C * G) / D,
                    (C * (1 + 1.5 * mu**2) - (2 / 9) * mu**2 * G) / D),
        "theta_c": (0.0, 0.0, C * (1 + mu**2 / 2) / D, 1 / D),
        "alpha_c": (mu / 4, gamma * mu / (6 * P**2), -(mu**2) * (2 + (2 / 9) * C * G) / D,
                    mu**2 * (2 * C - (2 / 9) * G) / D),
    }


def one_harmonic(P: float, gamma: float, mu: float, k: int | None = 2) -> dict[str, tuple[float, ...]]:
    r = solve(rigid_blade(P), gamma, mu, n_harmonics=1, aero=TABLE1_AERO, coefficient_harmonics=k)
    # layout (a0, a1, b0, b1)
    return {c: (r.CT[0, i], r.q[0, 0, i], r.q[0, 1, i], r.q[0, 3, i]) for i, c in enumerate(CONTROLS)}


@pytest.mark.parametrize("P,gamma", CASES)
def test_table1_exact_in_hover(P, gamma):
    num, ref = one_harmonic(P, gamma, 0.0), table1(P, gamma, 0.0)
    for c in CONTROLS:
        assert np.allclose(num[c], ref[c], atol=1e-13, rtol=1e-12), c


# order of the first term Table 1 leaves out: (CT, a0, a1, b1); None = exact at every mu
ORDER = {"theta0": (None, None, 3, 3), "theta_s": (None, None, 4, 4), "theta_c": (None, None, 4, 4),
         "alpha_c": (None, None, 4, 4)}


@pytest.mark.parametrize("P,gamma", CASES)
def test_table1_to_the_stated_order_in_mu(P, gamma):
    mus = (0.05, 0.1)
    err = [{c: np.subtract(one_harmonic(P, gamma, m)[c], table1(P, gamma, m)[c]) for c in CONTROLS} for m in mus]
    for c in CONTROLS:
        for j, order in enumerate(ORDER[c]):
            small, large = abs(err[0][c][j]), abs(err[1][c][j])
            if order is None or large < 1e-12:
                assert large < 1e-12, (c, j, large)
            else:
                assert large < 0.05, (c, j, large)  # a small remainder at mu = 0.1 ...
                assert np.log2(large / small) > order - 0.1, (c, j, small, large)  # ... of the stated order


def test_report_product_drops_second_harmonic_coefficients():
    """With the report's [Pi] (K = N = 1) the mu^2 term of a1/theta_s is -3/2 instead of Table 1's -2 (P = 1)."""
    mu = 0.01
    a1 = one_harmonic(1.0, 6.0, mu, k=None)["theta_s"][2]
    assert (a1 + 1) / mu**2 == pytest.approx(-1.5, abs=1e-3)
    a1_exact = one_harmonic(1.0, 6.0, mu)["theta_s"][2]
    assert (a1_exact + 1) / mu**2 == pytest.approx(-2.0, abs=1e-3)


@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_hub_moments_are_the_first_harmonics_of_flapping(mu):
    """Table 1 footnote: CS = (C/8) beta, so CM = -(C/16) a1 and CL = -(C/16) b1 (any mu, N = 1)."""
    P, gamma = 1.15, 8.0
    C = 8 * (P**2 - 1) / gamma
    r = solve(rigid_blade(P), gamma, mu, n_harmonics=1, aero=TABLE1_AERO)
    assert np.allclose(r.CM[0, :4], -(C / 16) * r.q[0, 1, :4], atol=1e-14)
    assert np.allclose(r.CL[0, :4], -(C / 16) * r.q[0, 3, :4], atol=1e-14)


def test_hover_control_moment_magnitude_and_phase():
    """Eq. 52: CM_thetac = -(1/16) C^2/(1+C^2), CL_thetac = -(1/16) C/(1+C^2); P = 1.15, gamma = 8: about 72 deg."""
    P, gamma = 1.15, 8.0
    C = 8 * (P**2 - 1) / gamma
    d = solve(rigid_blade(P), gamma, 0.0, n_harmonics=1, aero=TABLE1_AERO).derivatives()
    assert d["CM_theta_c"] == pytest.approx(-C**2 / (16 * (1 + C**2)), rel=1e-12)
    assert d["CL_theta_c"] == pytest.approx(-C / (16 * (1 + C**2)), rel=1e-12)
    phase = np.degrees(np.arctan2(d["CL_theta_c"], d["CM_theta_c"]) + np.pi)
    assert phase == pytest.approx(np.degrees(np.arctan(1 / C)), abs=1e-9)
    assert 71.0 < phase < 73.0


def test_hinge_offset_raises_the_flap_frequency():
    """nu^2 = 1 + 3e / (2(1 - e)) for a uniform blade without spring; P below it is refused."""
    e = 0.05
    nu = np.sqrt(1 + 1.5 * e / (1 - e))
    modes = rigid_blade(nu, hinge_offset=e)
    assert modes.frequencies[0] == pytest.approx(nu)
    with pytest.raises(ValueError):
        rigid_blade(1.0, hinge_offset=e)
