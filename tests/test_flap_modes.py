"""Blade modes from h9's FE beam for the flap module, and the convergence trends of the report."""

import numpy as np
import pytest
from scipy.optimize import brentq

from h9 import config
from h9.flap import Aerodynamics, solve
from h9.flap.blade import rigid_blade
from h9.flap.blade_modes import configured_blade, nonrotating_basis, similarity_parameter, uniform_cantilever
from h9.modes import solve as solve_modes
from h9.structure.assembly import linear_system


@pytest.mark.parametrize("P", [1.02, 1.15, 2.0, 5.0])
def test_uniform_cantilever_has_the_asked_flap_frequency(P):
    modes = uniform_cantilever(P, 3)
    assert modes.frequencies[0] == pytest.approx(P, rel=1e-7)  # Rayleigh-quotient precision of the stiff FE matrices
    assert np.all(np.diff(modes.frequencies) > 0)
    # report normalisation: int phi^2 dr = 1, so with the uniform mass (m R^3 / I_b = 3) mass = 3 I
    assert np.allclose(modes.mass, 3 * np.eye(3), atol=2e-3)
    assert np.allclose(modes.stiffness, np.diag(np.diag(modes.stiffness)), atol=1e-8 * modes.stiffness.max())
    r = np.linspace(0.0, 0.05, 6)[1:]
    assert np.all(modes.shapes(r)[0] > 0)  # positive next to the root


def test_string_limit_is_legendre():
    """P = 1: no bending stiffness; phi_1 = sqrt(3) r, nu_2^2 = 6 (the rotating string, P_3)."""
    modes = uniform_cantilever(1.0)
    assert modes.frequencies[0] == pytest.approx(1.0, abs=1e-4)
    assert modes.frequencies[1] == pytest.approx(np.sqrt(6.0), rel=1e-3)
    r = np.linspace(0, 1, 9)
    assert np.allclose(modes.shapes(r)[0][0], np.sqrt(3) * r, atol=2e-4)
    with pytest.raises(ValueError, match="string limit"):
        uniform_cantilever(1.001)


@pytest.mark.parametrize("delta3", [0.0, -30.0])
def test_stiff_hinged_fe_blade_is_the_rigid_blade(delta3):
    """An FE blade on a flap hinge at e, 1000x stiffer: mode 1 is the rigid flap, and the loads match
    rigid_blade, the skewed hinge's pitch (from the FE torsion) matching theta_q = -tan(delta3) per flap angle."""
    cfg = config.load("blade_clamped")
    e = 0.0625
    stiff = cfg.replace(**{"blade.flap_hinge_m": e * cfg.blade.length_m, "rotor.delta3_deg": delta3,
                           "blade.youngs_modulus_pa": 1000 * cfg.blade.youngs_modulus_pa,
                           "blade.shear_modulus_pa": 1000 * cfg.blade.shear_modulus_pa})
    fe = configured_blade(stiff, 6.0, 1)
    rigid = rigid_blade(fe.frequencies[0], hinge_offset=e)
    theta_q = -np.tan(np.radians(delta3)) / (1 - e)  # rigid_blade's q is the tip deflection / R
    if delta3 == 0.0:
        assert fe.frequencies[0] == pytest.approx(np.sqrt(1 + 1.5 * e / (1 - e)), rel=2e-4)
    for mu in (0.0, 0.4):
        a, b = solve(fe, 5.0, mu).derivatives(), solve(rigid, 5.0, mu, theta_q).derivatives()
        for key in ("CT_theta0", "CL_theta_s", "CM_theta_c", "CM_theta0", "CL_alpha_c"):
            assert a[key] == pytest.approx(b[key], rel=2e-3, abs=1e-6), (mu, key)


def test_configured_blade_frequencies_and_delta3_coupling():
    cfg = config.load("blade_articulated").replace(**{"rotor.pitch_deg": 0.0})
    speed = 6.0
    coupling = {}
    for d3 in (-30.0, 30.0):
        c = cfg.replace(**{"rotor.delta3_deg": d3})
        modes = configured_blade(c, speed, 2)
        coupling[d3] = modes.pitch_coupling[0] / modes.hermite[0, -1, 3]  # pitch per unit tip slope
    fe = solve_modes(linear_system(c, speed), n_modes=10)
    flap_hz = [f for f, lab in zip(fe.frequency_hz, fe.labels) if lab.endswith(".F")][:2]
    assert modes.frequencies * speed == pytest.approx(flap_hz, rel=1e-4)
    assert coupling[-30.0] == pytest.approx(-coupling[30.0])
    assert coupling[-30.0] == pytest.approx(np.tan(np.radians(30.0)), rel=0.05)  # positive theta_q = negative delta3


def _loads(modes, gamma, mu, n_harmonics=3):  # noqa: ANN001, ANN202
    r = solve(modes, gamma, mu, n_harmonics=n_harmonics)
    return np.array([r.CS[0, 0], r.CM[0, 0], r.CL[0, 0]])


def test_harmonic_convergence_trends_of_fig_10():
    """Rigid hinged blade, P = 1.15, gamma = 4, B = 0.97: one harmonic suffices for the steady root moment
    up to mu = 1.0 and for the hub moments up to 0.4; two for the hub moments up to 1.0; beyond, three.
    'Suffices': within 2.5 % of the derivative's range of the N = 8 result."""
    blade = rigid_blade(1.15)
    mus = np.arange(0.0, 1.61, 0.2)
    ref = np.array([_loads(blade, 4.0, m, 8) for m in mus])
    err = {n: np.abs(np.array([_loads(blade, 4.0, m, n) for m in mus]) - ref) / np.abs(ref).max(axis=0)
           for n in (1, 2, 3)}
    ok = 0.025
    assert np.all(err[1][mus <= 1.0 + 1e-9, 0] < ok)
    assert np.all(err[1][mus <= 0.4 + 1e-9, 1:] < ok) and np.all(err[1][mus >= 0.6 - 1e-9, 1:].max(axis=1) > ok)
    assert np.all(err[2][mus <= 1.0 + 1e-9, 1:] < ok) and err[2][mus > 1.0, 1:].max() > ok
    assert np.all(err[3] < 2 * ok) and err[3].max() < err[2].max()


def test_mode_convergence_trends_of_fig_20():
    """Uniform blade, rotating modes, P = 1.15, gamma = 4: higher modes do not matter below mu = 0.6, two modes
    are good to mu = 1.2 (within 2.5 % of the range of the five-mode result), and a third mode more than halves
    the worst error above 1.2 (the report: "the solution converges as the number of modes becomes large")."""
    mus = np.arange(0.0, 1.61, 0.2)
    ref = np.array([_loads(uniform_cantilever(1.15, 5), 4.0, m) for m in mus])
    err = {j: np.abs(np.array([_loads(uniform_cantilever(1.15, j), 4.0, m) for m in mus]) - ref)
           / np.abs(ref).max(axis=0) for j in (1, 2, 3)}
    ok = 0.025
    assert np.all(err[1][mus < 0.6 - 1e-9] < ok) and err[1][mus >= 0.8 - 1e-9].min(axis=1).max() > ok
    assert np.all(err[2][mus <= 1.2 + 1e-9] < ok) and err[2][-1].max() > ok
    assert err[3][mus > 1.2].max() < 0.5 * err[2][mus > 1.2].max()


@pytest.mark.parametrize("form", ["report", "uniform"])
def test_alpha_c_readings(form):
    """No flapping, no reversed flow, B = 1: the report's alpha_c forcing mu sin(psi) U_T / 2 gives
    CT_alpha_c = mu^2 / 4, the uniform inflow -mu alpha_c gives mu / 4 (Table 1)."""
    aero = Aerodynamics(tip_loss=1.0, reversed_flow="neglected", alpha_c=form)
    for mu in (0.1, 0.3):
        d = solve(None, 5.0, mu, aero=aero).derivatives()
        assert d["CT_alpha_c"] == pytest.approx(mu**2 / 4 if form == "report" else mu / 4, rel=1e-12)
        # roll: CS = int F r dr has b1 = mu/6 (report) or mu^2/4 (uniform); CL = -b1/2
        assert d["CL_alpha_c"] == pytest.approx(-mu / 12 if form == "report" else -(mu**2) / 8, rel=1e-12)


def test_nonrotating_modes_converge_more_slowly_fig_21():
    """Nonrotating cantilever modes as modal functions (P = 1.15, gamma = 4): one mode is adequate up to
    mu = 0.4, more modes converge toward the rotating-mode answer, but slower than rotating modes do."""
    mus = np.arange(0.0, 1.61, 0.2)
    ref = np.array([_loads(uniform_cantilever(1.15, 4), 4.0, m) for m in mus])
    scale = np.abs(ref).max(axis=0)

    def err(modes_of_j, j):  # noqa: ANN001, ANN202
        return np.abs(np.array([_loads(modes_of_j(1.15, j), 4.0, m) for m in mus]) - ref) / scale

    nonrot = {j: err(nonrotating_basis, j) for j in (1, 2, 3)}
    assert np.all(nonrot[1][mus <= 0.4 + 1e-9] < 0.025) and nonrot[1][mus >= 0.8 - 1e-9].min() > 0.025
    high = mus >= 0.4 - 1e-9
    assert np.all(nonrot[3][high].max(axis=1) < nonrot[2][high].max(axis=1))
    assert np.all(nonrot[2][high].max(axis=1) < nonrot[1][high].max(axis=1))
    for j in (2, 3):
        assert err(uniform_cantilever, j)[high].max() < nonrot[j][high].max()


def test_root_spring_on_the_hinge():
    """A flap-hinge spring K_beta on the (1e5 x) stiff hinged FE blade gives the rigid blade with
    P^2 = 1 + 3e / (2(1 - e)) + K_beta / (I_hinge Omega^2), I_hinge = (1 - e)^3 I_b."""
    cfg = config.load("blade_clamped")
    e, spring = 0.0625, 0.2
    stiff = cfg.replace(**{"blade.flap_hinge_m": e * cfg.blade.length_m,
                           "blade.youngs_modulus_pa": 1e5 * cfg.blade.youngs_modulus_pa})
    fe = configured_blade(stiff, 6.0, 1).with_root_spring(spring)
    p = np.sqrt(1 + 1.5 * e / (1 - e) + spring / (1 - e) ** 3)
    assert fe.frequencies[0] == pytest.approx(p, rel=3e-4)
    rigid = rigid_blade(p, hinge_offset=e)
    assert rigid_blade(1.0).with_root_spring(0.21).frequencies[0] == pytest.approx(1.1)
    for mu in (0.0, 0.4):
        a, b = solve(fe, 5.0, mu).derivatives(), solve(rigid, 5.0, mu).derivatives()
        for key in ("CT_theta0", "CL_theta_s", "CM_theta_c", "CM_theta0"):
            assert a[key] == pytest.approx(b[key], rel=3e-3, abs=1e-6), (mu, key)
    with pytest.raises(ValueError, match="no flap hinge"):
        uniform_cantilever(1.2).with_root_spring(0.1)


def test_with_frequencies_changes_only_the_frequencies():
    """The rigid blade at P = 1.15 given nu = 1.3 is the rigid blade at P = 1.3; the shapes and masses stay."""
    moved = rigid_blade(1.15).with_frequencies(np.array([1.3]))
    assert moved.frequencies == pytest.approx([1.3], rel=1e-14)
    for mu in (0.0, 0.5):
        a, b = solve(moved, 5.0, mu).derivatives(), solve(rigid_blade(1.3), 5.0, mu).derivatives()
        assert all(a[k] == pytest.approx(b[k], rel=1e-12, abs=1e-15) for k in a)
    blade = uniform_cantilever(1.15)
    second = blade.with_frequencies(blade.frequencies + np.array([0.0, -0.2]))
    assert second.frequencies == pytest.approx(blade.frequencies + np.array([0.0, -0.2]), rel=1e-12)
    assert np.array_equal(second.hermite, blade.hermite) and np.array_equal(second.mass, blade.mass)
    with pytest.raises(ValueError, match="uncoupled"):
        nonrotating_basis(1.15, 2).with_frequencies(np.array([1.15, 3.0]))  # coupled through the tension
    with pytest.raises(ValueError, match="positive"):
        blade.with_frequencies(np.array([1.15]))


def test_similarity_parameter_limits():
    """EI / (m Omega^2 R^4): 0 for the string (P = 1); for a stiff blade P^2 -> beta_1^4 s + 1.193 (Southwell,
    1.193 = the centrifugal Rayleigh quotient of the nonrotating mode, whose root the report puts at P = 1.09)."""
    assert similarity_parameter(1.0) == 0.0
    s = similarity_parameter(5.0)
    assert 1.875104**4 * s + 1.1933 == pytest.approx(25.0, rel=2e-4)
    assert 0 < similarity_parameter(1.04) < similarity_parameter(1.15) < s


def test_similarity_parameter_matches_the_caption_of_fig_16():
    """Fig. 16's curve "P = 1.15, EI / (m Omega^2 R^4) = 0.015": the exact beam at 0.015 prints as P = 1.15."""
    p = brentq(lambda x: similarity_parameter(x) - 0.015, 1.1, 1.2, xtol=1e-6)
    assert round(p, 2) == 1.15
