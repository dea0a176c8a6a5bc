"""FEM H9 with blade aerodynamics: hub motion in the section velocities, MBC = Floquet, rigid-rotor checks."""

import math

import numpy as np
import pytest
from test_analysis_floquet import assert_same_set

from h9.analysis import analyse, floquet
from h9.analysis.reduction import reduce
from h9.build import linear_system
from h9.config import load
from h9.structure.helicopter import HelicopterModel

AERO = {"aero.inflow": "momentum"}


@pytest.fixture(scope="module")
def model():
    return HelicopterModel(load("h9", AERO), 6.0)


def test_no_aero_section_no_airloads():
    system = linear_system(load("h9"), 6.0)
    assert "aero" not in system.meta


def test_thrust_turns_with_the_disc(model):
    """A static rigid tilt of the fuselage (rotor along) changes no angle of attack but turns the thrust:
    the force on the fuselage DOFs is ~T eta along x for a tilt eta about y, -T eta along y for one about x,
    and nothing along z; a shift of the fuselage changes nothing. Exactly: the radial half is the normal
    force F_n0 turning with the span axis, the in-plane half dF_t = L rx the lift L = F_n0 + D phi (the
    small-angle theory is not rotation-invariant at the order of the profile drag's share D phi), so the
    force is (T + T_L) / 2 with T_L the thrust without profile drag (4.5e-4 more than T here)."""
    from dataclasses import replace

    from h9.airloads import blade_thrust

    _, Ka = model.aero_forms(0.3)
    thrust = model.air.trim.thrust_n
    v = model.air.trim.inflow_m_s(model.omega, 8.0)
    lift = sum(blade_thrust(replace(b, drag_coefficient=0.0), model.omega, v)[0] for b in model.air.lifting)
    assert thrust > 1e5 and 0 < lift / thrust - 1 < 2e-3
    x, y, z, rx, ry = (model.system(0.3).index(f"fus.{a}") for a in ("x", "y", "z", "rx", "ry"))
    assert -Ka[x, ry] == pytest.approx((thrust + lift) / 2, rel=1e-9)
    assert Ka[y, rx] == pytest.approx((thrust + lift) / 2, rel=1e-9)
    assert abs(Ka[z, rx]) + abs(Ka[z, ry]) < 1e-9 * thrust
    assert np.max(np.abs(Ka[:, [x, y, z]])) < 1e-9 * thrust


def test_heave_damping_is_the_thrust_derivative(model):
    """Hub moving up at w: dT/dw = -dT/dv_i at fixed collective; from the strip theory (exact: T is linear
    in the inflow) against the force on fus.z."""
    from h9.airloads import blade_thrust

    Da, _ = model.aero_forms(0.0)
    z = model.system(0.0).index("fus.z")
    omega, v = model.omega, model.air.trim.inflow_m_s(model.omega, 8.0)
    dT = sum(blade_thrust(b, omega, v + 1.0)[0] - blade_thrust(b, omega, v)[0] for b in model.air.lifting)
    assert Da[z, z] == pytest.approx(-dT, rel=1e-9)


def test_trim_in_meta():
    system = linear_system(load("h9", AERO), 6.0)
    aero = system.meta["aero"]
    assert aero["inflow_ratio"] == pytest.approx(math.sqrt(aero["thrust_coefficient"] / 2), rel=1e-12)
    assert 0.5 < aero["coning_deg"] < 3.0


FLOQUET_STEPS = 3200


def test_mbc_equals_floquet_with_aerodynamics():
    """The hover rotor's airloads are axisymmetric, so MBC stays exact: the reduced H9 (4 hub-fixed modes per
    blade) with aerodynamics, every Floquet exponent equals an MBC eigenvalue to 1e-8 (as without air,
    tests/test_fem_damping.py), modes decaying by more than e^-18 per revolution left out."""
    system = reduce(linear_system(load("h9", AERO), 6.0), 4)
    period = 2.0 * math.pi / system.omega_rad_s
    mbc_lam = analyse(system, "mbc").eigenvalues
    floquet_lam = floquet.analyse(system, n_steps=FLOQUET_STEPS).eigenvalues
    resolved = [lam[lam.real * period > -18.0] for lam in (floquet_lam, mbc_lam)]
    assert len(resolved[1]) >= 45
    assert_same_set(*resolved, 1e-8)
