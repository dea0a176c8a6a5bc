"""FEM blade aerodynamics (h9.structure.aero) against rigid-blade closed forms and blade-element momentum theory."""

import math

import numpy as np
import pytest

from h9 import config
from h9.airloads import hover_trim, rotor_lifting_blades, section_loads
from h9.modes import solve
from h9.structure.assembly import linear_system

R, CHORD, THICK, RHO_AIR, A = 8.0, 0.4, 0.02, 1.225, 5.73
SPEED_HZ = 5.0
OMEGA = 2 * math.pi * SPEED_HZ
STIFF = (2e14, 4e14)
"""Young's moduli of the two nearly rigid blades whose modes are extrapolated to the rigid limit (:func:`rigid_mode`):
first elastic flap mode ~17 and ~24 per rev. Stiffer blades drown the rigid mode in round-off (at 2e16 a relative
1e-13 on K moves the lag damping by 2e-3)."""
DENSITY = 1404.0
MASS = DENSITY * CHORD * THICK  # kg/m, Lock number 6 with the default air


def rigid_blade(flap_hinge=None, lag_hinge=None, pitch=0.0, aero=None, n_blades=1, youngs=STIFF[0],
                section=(CHORD, THICK)):
    """Uniform blade of mass MASS per metre; ``section`` (width, thickness) sets only its rotary inertia
    (the aerodynamic chord stays CHORD)."""
    blade = {"length_m": R, "width_m": section[0], "thickness_m": section[1], "youngs_modulus_pa": youngs,
             "shear_modulus_pa": youngs / 2.6, "density_kg_m3": DENSITY, "torsion_factor": 0.843,
             "n_elements": 32, "tension": "exact"}
    if flap_hinge is not None:
        blade["flap_hinge_m"] = flap_hinge
    if lag_hinge is not None:
        blade["lag_hinge_m"] = lag_hinge
    return config.from_dict({"name": "rigid", "blade": blade, "rotor": {"n_blades": n_blades, "pitch_deg": pitch},
                             "aero": {"drag_coefficient": 0.0, "chord_m": CHORD, **(aero or {})}})


def mode(system, family):
    """(damped frequency per rev, damping ratio) of the lowest mode of ``family`` (F or L)."""
    m = solve(system, 8)
    i = next(i for i, lab in enumerate(m.labels) if lab.endswith("." + family))
    return np.array([m.frequency_hz[i] / SPEED_HZ, m.damping_ratio[i]])


def rigid_mode(family, **blade):
    """The rigid-blade limit of :func:`mode`: the elastic correction is O(1/E), so 2 m(2 E) - m(E) removes it
    (measured: flap zeta 0.3234959, 0.3234882 at E, 2E -> 0.3234805; the closed form 0.3234804)."""
    low, high = (mode(linear_system(rigid_blade(youngs=e, **blade), SPEED_HZ), family) for e in STIFF)
    return 2.0 * high - low


def hinge_closed_form(e, weight):
    """zeta = C / (2 sqrt(K I)) of a rigid uniform blade on a hinge at e: I = m (R-e)^3/3, and C = int
    weight(x) (x-e)^2 dx (Gauss-Legendre, exact for the polynomial weights used)."""
    x, w = np.polynomial.legendre.leggauss(12)
    return lambda a, b, k: (0.5 * (b - a) * w) @ (weight(0.5 * (a + b) + 0.5 * (b - a) * x) *
                                                  (0.5 * (a + b) + 0.5 * (b - a) * x - e) ** 2)


def test_flap_damping_gamma_over_16():
    """Nearly rigid blade, flap hinge at 0.1 % R, zero collective, no tip loss: zeta = gamma/16 to O(e)."""
    system = linear_system(rigid_blade(flap_hinge=0.001 * R, aero={"tip_loss": 1.0}), SPEED_HZ)
    gamma = system.meta["aero"]["lock_number"]
    assert gamma == pytest.approx(3 * RHO_AIR * A * CHORD * R / MASS, rel=1e-12)
    _, zeta = rigid_mode("F", flap_hinge=0.001 * R, aero={"tip_loss": 1.0})
    assert zeta == pytest.approx(gamma / 16, rel=1e-3)  # hinge offset: -4e-4
    assert system.meta["aero"]["thrust_coefficient"] == 0.0 and system.meta["aero"]["inflow_ratio"] == 0.0


@pytest.mark.parametrize(("e", "tip_loss", "cutout"), [(0.001, 1.0, 0.0), (0.05, 0.97, 0.0), (0.05, 0.9, 0.8)])
def test_flap_damping_with_hinge_offset_and_tip_loss(e, tip_loss, cutout):
    """zeta = (rho c a Omega / 2) int_{max(e, cut)}^{B R} x (x-e)^2 dx / (2 sqrt(K I)),
    K = Omega^2 m [(R^3 - e^3)/3 - e (R^2 - e^2)/2], I = m (R - e)^3 / 3, and nu^2 = K / (I Omega^2)."""
    e *= R
    inertia = MASS * (R - e) ** 3 / 3
    stiffness = OMEGA**2 * MASS * ((R**3 - e**3) / 3 - e * (R**2 - e**2) / 2)
    damping = 0.5 * RHO_AIR * CHORD * A * OMEGA * hinge_closed_form(e, lambda x: x)(max(e, cutout), tip_loss * R, 0)
    zeta = damping / (2 * math.sqrt(stiffness * inertia))
    nu_d, z = rigid_mode("F", flap_hinge=e, aero={"tip_loss": tip_loss, "root_cutout_m": cutout})
    assert z == pytest.approx(zeta, rel=1e-5)
    assert nu_d == pytest.approx(math.sqrt(stiffness / inertia) / OMEGA * math.sqrt(1 - zeta**2), rel=1e-5)


LAG_HINGE = 0.5
LAG_SECTION = (0.1 * CHORD, 10 * THICK)
"""Narrow and deep, same area: the lag rotary inertia is 1e-4 of the chord-wide blade's (7e-6 of I_hinge)."""


def lag_closed_form(pitch_rad, cd0, lam, tip_loss):
    """zeta of the rigid lag mode (hinge at e, flap clamped): C = (rho c / 2) int_e^R (x-e)^2 [a theta v_i chi(x < B R)
    + 2 cd0 Omega x] dx, K = Omega^2 m e (R-e)^2 / 2, I = m (R-e)^3 / 3."""
    e = LAG_HINGE
    v_i = lam * OMEGA * R
    induced = A * pitch_rad * v_i * hinge_closed_form(e, lambda x: np.ones_like(x))(e, tip_loss * R, 0)
    profile = 2 * cd0 * OMEGA * hinge_closed_form(e, lambda x: x)(e, R, 0)
    damping = 0.5 * RHO_AIR * CHORD * (induced + profile)
    inertia = MASS * (R - e) ** 3 / 3
    stiffness = OMEGA**2 * MASS * e * (R - e) ** 2 / 2
    return damping / (2 * math.sqrt(stiffness * inertia))


def test_lag_damping_from_profile_drag():
    """Zero collective, no inflow: only cd0 damps the lag mode (no flap coupling: dF_n/dU_T = 0)."""
    cd0 = 0.012
    _, zeta = rigid_mode("L", lag_hinge=LAG_HINGE, aero={"drag_coefficient": cd0, "inflow": 0.0}, section=LAG_SECTION)
    assert zeta == pytest.approx(lag_closed_form(0.0, cd0, 0.0, 0.97), rel=2e-4)


def test_lag_damping_from_induced_terms():
    """Collective 8 deg and a given inflow ratio: the induced term a theta v_i adds to cd0 (flap clamped, so the
    lag mode is one DOF; the dF_n/dU_T flap force it also makes acts on the nearly rigid flap and does ~no work)."""
    cd0, lam, pitch = 0.01, 0.05, math.radians(8.0)
    _, zeta = rigid_mode("L", lag_hinge=LAG_HINGE, pitch=8.0, aero={"drag_coefficient": cd0, "inflow": lam},
                         section=LAG_SECTION)
    closed = lag_closed_form(pitch, cd0, lam, 0.97)
    assert closed > 2 * lag_closed_form(0.0, cd0, 0.0, 0.97)  # the induced term dominates here
    assert zeta == pytest.approx(closed, rel=2e-4)


@pytest.mark.parametrize(("pitch", "tip_loss", "n_blades"), [(8.0, 1.0, 4), (12.0, 0.97, 5)])
def test_hover_thrust_against_momentum_theory(pitch, tip_loss, n_blades):
    """Untwisted blade, uniform inflow: C_T = (sigma a / 2)(theta B^3/3 - lambda B^2/2) with lambda = sqrt(C_T/2),
    i.e. lambda = [-s B^2/2 + sqrt(s^2 B^4/4 + 8 s theta B^3/3)] / 4, s = sigma a / 2 (BEMT, no profile drag)."""
    cfg = rigid_blade(flap_hinge=0.25, pitch=pitch, aero={"tip_loss": tip_loss}, n_blades=n_blades)
    theta = math.radians(pitch)
    s = n_blades * CHORD / (math.pi * R) * A / 2
    lam = (-s * tip_loss**2 / 2 + math.sqrt(s**2 * tip_loss**4 / 4 + 8 * s * theta * tip_loss**3 / 3)) / 4
    ct = s * (theta * tip_loss**3 / 3 - lam * tip_loss**2 / 2)
    assert ct == pytest.approx(2 * lam**2, rel=1e-12)
    system = linear_system(cfg, SPEED_HZ)
    aero = system.meta["aero"]
    assert aero["inflow_ratio"] == pytest.approx(lam, rel=1e-12)
    assert aero["thrust_coefficient"] == pytest.approx(ct, rel=1e-12)
    # the FEM's element-by-element steady load adds up to the same thrust per blade
    from h9.structure.aero import rotor_airloads
    from h9.structure.assembly import rotor_blades

    bm = rotor_blades(cfg)
    air = rotor_airloads(cfg, bm, OMEGA)
    w_dofs = np.arange(len(bm[0].copy_x)) * 6 + 2
    thrust = air.blades[0].f0[w_dofs].sum()
    assert thrust * n_blades == pytest.approx(ct * RHO_AIR * math.pi * R**2 * (OMEGA * R) ** 2, rel=1e-12)


def test_profile_drag_torque():
    """C_Q of the profile drag alone at zero thrust: sigma cd0 B... over the whole blade, sigma cd0 / 8."""
    cfg = rigid_blade(flap_hinge=0.25, aero={"drag_coefficient": 0.01}, n_blades=4)
    trim = hover_trim(rotor_lifting_blades(cfg), OMEGA, cfg.aero)
    sigma = 4 * CHORD / (math.pi * R)
    assert trim.inflow_ratio == 0.0
    assert trim.torque_coefficient == pytest.approx(sigma * 0.01 / 8, rel=1e-12)


def test_section_loads_are_the_small_angle_strip_theory():
    """F_n = L cos phi - D sin phi, F_t = L sin phi + D cos phi to first order in phi, and the derivatives."""
    ut, up, th, a, cd0, k = 200.0, 6.0, 0.2, 5.7, 0.011, 0.3
    s = section_loads(ut, up, th, lift_slope=a, drag_coefficient=cd0, half_rho_chord=k)
    phi = up / ut
    lift, drag = k * a * ut**2 * (th - phi), k * cd0 * ut**2
    assert s.normal == pytest.approx(lift - drag * phi, rel=1e-14)
    assert s.tangential == pytest.approx(lift * phi + drag, rel=1e-14)
    h = 1e-6
    for name, arg in (("ut", 0), ("up", 1), ("theta", 2)):
        args = [ut, up, th]
        plus, minus = list(args), list(args)
        plus[arg] += h
        minus[arg] -= h
        sp = section_loads(*plus, lift_slope=a, drag_coefficient=cd0, half_rho_chord=k)
        sm = section_loads(*minus, lift_slope=a, drag_coefficient=cd0, half_rho_chord=k)
        assert getattr(s, f"dn_d{name}") == pytest.approx((sp.normal - sm.normal) / (2 * h), rel=1e-7)
        assert getattr(s, f"dt_d{name}") == pytest.approx((sp.tangential - sm.tangential) / (2 * h), rel=1e-7, abs=1e-9)
