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


def test_static_hub_motion_carries_the_airloads_along(model):
    """The trimmed airloads move with the hub: K_a has no fixed-frame columns (a static displacement or tilt of
    fuselage, suspension or hub changes no airload), while the blade columns couple back to the hub."""
    _, Ka = model.aero_forms(0.3)
    assert not np.any(Ka[:, :12])
    assert np.max(np.abs(Ka[:12, 12:])) > 1e3


def test_roll_rate_damping_of_the_held_rotor(model):
    """Hub rolling at a rate p about x with the blades held: U_P = x sin(psi) p on every blade, so
    D[rx, rx] = (N/2) (rho c/2) Omega [a int_0^{B R} x^3 dx + cd0 int_0^R x^3 dx] (sin^2 averaged over N >= 3
    blades), about the hub, the origin of fus.rx; and the same about y."""
    cfg = model.cfg
    Da, _ = model.aero_forms(0.7)
    rx, ry = (model.system(0.7).index(f"fus.{a}") for a in ("rx", "ry"))
    a, cd0, B, R = cfg.aero.lift_slope_per_rad, cfg.aero.drag_coefficient, cfg.aero.tip_loss, cfg.blade.length_m
    closed = 5 / 2 * 0.5 * cfg.aero.air_density_kg_m3 * cfg.blade.width_m * model.omega * (a * B**4 + cd0) * R**4 / 4
    assert Da[rx, rx] == pytest.approx(closed, rel=1e-12)
    assert Da[ry, ry] == pytest.approx(closed, rel=1e-12)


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
