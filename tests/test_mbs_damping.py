"""Dampers inside the Exudyn model: joint dampers, the lag damper, structural and suspension damping,
per-blade rotors."""

from __future__ import annotations

import math

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
import pytest

from h9 import config
from h9.mbs import blade as chain
from h9.mbs.assembly import linear_system
from h9.mbs.coordinates import ROUND_OFF
from h9.mbs.ground_resonance_sim import growth_rate
from h9.mbs.helicopter import suspension_stiffness
from h9.mbs.tree import Joint, build, linearize
from h9.modes import solve


def _eigenvalues(system) -> np.ndarray:
    """All eigenvalues of M q'' + D q' + K q = 0 with Im >= 0 (dense first-order form)."""
    n = len(system.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(system.M, system.K), -np.linalg.solve(system.M, system.D)]])
    lam = np.linalg.eigvals(A)
    return lam[lam.imag >= 0]


# --- one joint ------------------------------------------------------------------------------------------


def test_joint_damper_is_d_in_the_linearization_and_decays_at_d_over_2m() -> None:
    """A mass on a prismatic spring-damper joint: the linearization has D = d (a damper, not a driver), and
    Exudyn's own time integration of the tree decays at d / 2m with the damped frequency."""
    m, k, d = 3.0, 1200.0, 7.0
    tree = build([Joint("x", "S", "P", "x", -1, np.zeros(3), np.eye(3), stiffness=k, damping=d, mass=m)])
    M, D, K = linearize(tree)
    assert M[0, 0] == pytest.approx(m, rel=1e-12)
    assert D[0, 0] == pytest.approx(d, rel=1e-12)
    assert K[0, 0] == pytest.approx(k, rel=1e-12)

    mbs = tree.mbs
    sensor = mbs.AddSensor(eii.SensorNode(nodeNumber=tree.node, storeInternal=True,
                                          outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    mbs.systemData.SetODE2Coordinates([1e-3], exu.ConfigurationType.Initial)
    settings = exu.SimulationSettings()
    settings.timeIntegration.numberOfSteps = 4000
    settings.timeIntegration.endTime = 2.0
    settings.timeIntegration.generalizedAlpha.spectralRadius = 1.0  # trapezoidal: no numerical damping
    settings.timeIntegration.verboseMode = 0
    settings.solution.file.write = False
    settings.solution.sensors.writePeriod = 5e-4
    exu.SolveDynamic(mbs, settings)
    data = mbs.GetSensorStoredData(sensor)
    sigma, w = growth_rate(data[:, 0], data[:, 1])
    # trapezoidal rule: relative eigenvalue error (lambda h)^2 / 12 = 1e-4 here
    assert sigma == pytest.approx(-d / (2.0 * m), rel=1e-3)
    assert w == pytest.approx(math.sqrt(k / m - (d / (2.0 * m)) ** 2), rel=1e-3)


def test_damper_on_a_turning_joint_acts_on_the_speed_deviation() -> None:
    """A joint with a reference speed (the drive train): its damper adds D = d but no torque at the reference
    state (Exudyn's D control acts on q' - v_o, v_o the reference speed); without the velocity offset it
    would brake the rotor by d Omega."""
    d, omega = 7.0, 20.0
    hub = Joint("r", "R", "R", "z", -1, np.zeros(3), np.eye(3), damping=d, speed=omega, mass=1.0,
                com=np.array([1.0, 0.0, 0.0]), inertia=np.eye(3))
    tree = build([hub])
    assert tree.residual()[0] == 0.0
    _, D, _ = linearize(tree)
    assert D[0, 0] == pytest.approx(d, rel=1e-12)


# --- lag damper -----------------------------------------------------------------------------------------


@pytest.mark.parametrize("damper_nms_rad, speed_hz", [(2000.0, 3.0), (10000.0, 3.0), (2000.0, 4.5)])
def test_lag_damper_on_a_stiff_articulated_blade(damper_nms_rad: float, speed_hz: float) -> None:
    """The articulated blade made stiff (E, G x 100) on a fixed hub lags as a rigid blade about its hinge:
    I zeta'' + c zeta' + S e Omega^2 zeta = 0, so zeta = c / (2 I nu Omega) with nu = sqrt(S e / I), S and I
    about the lag hinge (offset e) from the geometry: the uniform strip from e to L plus the sections' rotary
    inertia about the rotor axis (unpitched to the bearing, pitched outboard).

    Tension "exact": GYRBLAD's element-wise tension puts a false stiffness on rigid rotations (+7e-4 on
    nu). Tolerance 2e-3: what is left is the blade's elasticity, which falls as 1 / stiffness (measured at
    6 Hz, c = 2000, with the round-off drop of h9.mbs.coordinates off: -2.6e-3, -3.0e-4, -3.9e-5 for
    x 1e2, 1e3, 1e4; here -7e-4 at most). The stiffer x 1e4 blade cannot be used: its largest stiffness
    entries are 1e4 times larger, and the export's drop of entries below 1e-13 of the largest removes the
    centrifugal lag stiffness (nu +16 %)."""
    base = config.load("blade_articulated")
    b = base.blade
    cfg = base.replace(**{"blade.youngs_modulus_pa": 100.0 * b.youngs_modulus_pa,
                          "blade.shear_modulus_pa": 100.0 * b.shear_modulus_pa,
                          "blade.lag_damper_nms_rad": damper_nms_rad, "blade.tension": "exact"})
    omega = 2.0 * math.pi * speed_hz
    rho, mass_per_m = b.density_kg_m3, b.density_kg_m3 * b.width_m * b.thickness_m
    e, L, bearing = b.lag_hinge_m, b.length_m, b.pitch_bearing_m
    i_flap, i_lag = b.width_m * b.thickness_m**3 / 12.0, b.thickness_m * b.width_m**3 / 12.0
    pitch = math.radians(cfg.rotor.pitch_deg)
    S = mass_per_m * (L - e) ** 2 / 2.0
    I = (mass_per_m * (L - e) ** 3 / 3.0 + rho * i_lag * (bearing - e)
         + rho * (i_lag * math.cos(pitch) ** 2 + i_flap * math.sin(pitch) ** 2) * (L - bearing))
    nu = math.sqrt(S * e / I)
    zeta = damper_nms_rad / (2.0 * I * nu * omega)
    expected = nu * omega * (-zeta + 1j * math.sqrt(1.0 - zeta**2))

    lam = _eigenvalues(linear_system(cfg, speed_hz))
    lag = lam[np.argmin(np.abs(lam - expected))]
    assert -lag.real / abs(lag) == pytest.approx(zeta, rel=2e-3)
    assert abs(lag) == pytest.approx(nu * omega, rel=2e-3)


def test_lag_damper_only_on_the_lag_hinge() -> None:
    """The damper sits on the lag-hinge joint and nowhere else (its axis is the rotor axis)."""
    cfg = config.load("blade_articulated", {"blade.lag_damper_nms_rad": 1234.0})
    joints, _ = chain._layout(cfg.blade, cfg.rotor, 0.0)
    damped = [(j.label, j.damping) for j in joints if j.damping != 0.0]
    assert damped == [("lag_hinge", 1234.0)]


# --- structural damping ---------------------------------------------------------------------------------


@pytest.mark.parametrize("name, overrides", [
    ("blade_articulated", {}),
    ("blade_clamped", {}),
    ("blade_clamped", {"blade.width_m": 0.05, "blade.thickness_m": 0.12}),  # first elastic mode: lag
])
def test_structural_damping_ratio_on_the_reference_mode(name: str, overrides: dict) -> None:
    """At Omega = 0 the chain's first elastic flap mode (found here by the modal kinetic energy, h9.modes'
    labels, of the undamped blade: the code picks it by strain energy) has the stated damping ratio, and
    the other flap and lag modes the stiffness-proportional zeta omega / omega_ref (those below 0.5). Torsion
    modes are left out: their undamped torsion correction lowers them by ~3e-4 relative (docstring of
    h9.mbs.blade.structural_damping_coefficient). The narrow, thick blade is stiffer in flap than in lag:
    its first elastic mode is a lag mode, the reference the flap mode above it."""
    zeta = 0.02
    base = config.load(name, {"rotor.n_blades": 1, **overrides})
    undamped = solve(linear_system(base, 0.0))
    elastic = undamped.frequency_hz > 1e-3
    first_flap = next(i for i in np.flatnonzero(elastic) if undamped.labels[i].endswith(".F"))
    omega_ref = 2.0 * math.pi * undamped.frequency_hz[first_flap]
    # the code's eigh in joint coordinates against h9.modes in the exported ones: 2e-8 apart (round-off of
    # the stiff chain's eigenproblem)
    assert chain.flap_reference(base.blade, base.rotor) == pytest.approx(omega_ref, rel=1e-6)

    cfg = base.replace(**{"blade.structural_damping_ratio": zeta})
    lam = _eigenvalues(linear_system(cfg, 0.0))
    checked = 0
    for i in np.flatnonzero(elastic):
        w = 2.0 * math.pi * undamped.frequency_hz[i]
        if undamped.labels[i][-1] not in "FL" or zeta * w / omega_ref > 0.5:  # well below critical
            continue
        mode = lam[np.argmin(np.abs(np.abs(lam) - w))]
        assert abs(mode) == pytest.approx(w, rel=1e-6)  # D proportional to K: |lambda| = omega
        # eigenvalue round-off 5e-8; flap modes near the first torsion mode carry a little torsion (-1.2e-5)
        ratio = 1e-6 if i == first_flap else 5e-5
        assert -mode.real / abs(mode) == pytest.approx(zeta * w / omega_ref, rel=ratio), undamped.labels[i]
        checked += 1
    assert checked >= 4


def test_structural_dampers_are_beta_times_the_elastic_springs() -> None:
    """d_j = beta k_j on every elastic joint with beta = 2 zeta / omega_ref, none on the free hinges; the
    tension terms of the rotating springs are not damped."""
    cfg = config.load("blade_articulated", {"blade.structural_damping_ratio": 0.03})
    beta = 2.0 * 0.03 / chain.flap_reference(cfg.blade, cfg.rotor)
    still, _ = chain._layout(cfg.blade, cfg.rotor, 0.0)
    turning, _ = chain._layout(cfg.blade, cfg.rotor, 40.0)
    for j, r in zip(still, turning):
        assert j.damping == pytest.approx(beta * j.stiffness, rel=1e-14)
        assert r.damping == j.damping
    assert any(r.stiffness != j.stiffness for j, r in zip(still, turning))


# --- suspension -----------------------------------------------------------------------------------------


def test_suspension_dampers() -> None:
    """The six suspension joints get d_i = 2 zeta_i m_i omega_i = 2 zeta_i c_i / omega_i (omega_i =
    2 pi f_s c^_i from the file, c_i the Table 7 springs); nothing else changes, and the drive-train damper
    adds no torque at the reference state (equilibrium residual unchanged)."""
    zetas = [0.01, 0.02, 0.03, 0.04, 0.05, 0.06]
    base = config.load("h9")
    cfg = base.replace(**{"suspension.damping_ratio": zetas})
    plain, damped = linear_system(base, 6.0), linear_system(cfg, 6.0)
    omega = 2.0 * math.pi * base.suspension.factor * np.array(base.suspension.orthotropic_hz)
    expected = 2.0 * np.array(zetas) * suspension_stiffness(base) / omega
    susp = [plain.dofs.labels.index(f"susp.{n}") for n in ("u", "v", "w", "alpha", "beta", "gamma")]
    diff = damped.D - plain.D
    np.testing.assert_allclose(diff[susp, susp], expected, rtol=1e-9)  # Jacobian round-off: 2e-11
    diff[susp, susp] = 0.0
    assert np.max(np.abs(diff)) <= 1e-12 * np.max(np.abs(plain.D))
    assert np.array_equal(damped.M, plain.M) and np.array_equal(damped.K, plain.K)
    assert damped.meta["equilibrium_residual"] == plain.meta["equilibrium_residual"]


# --- per-blade rotors -----------------------------------------------------------------------------------

DAMPED = {"blade.lag_damper_nms_rad": 2000.0, "blade.structural_damping_ratio": 0.01,
          "blade.density_kg_m3": 2796.0}


@pytest.fixture(scope="module")
def damped_h9():
    return linear_system(config.load("h9", DAMPED), 6.0)


def test_equal_per_blade_lists_are_the_scalar_model_exactly(damped_h9) -> None:
    lists = linear_system(config.load("h9", {k: [v] * 5 for k, v in DAMPED.items()}), 6.0)
    for name in "MDK":
        assert np.array_equal(getattr(lists, name), getattr(damped_h9, name)), name
    assert lists.meta["identical_blades"] is damped_h9.meta["identical_blades"] is True


def test_an_undamped_blade_changes_only_its_own_damping(damped_h9) -> None:
    """Blade 2 without lag damper and structural damping: M and K are the same, D differs only in blade 2's
    rows and columns (and it does differ there)."""
    cfg = config.load("h9", {**DAMPED, "blade.lag_damper_nms_rad": [2000.0, 0.0, 2000.0, 2000.0, 2000.0],
                             "blade.structural_damping_ratio": [0.01, 0.0, 0.01, 0.01, 0.01]})
    odd = linear_system(cfg, 6.0)
    assert odd.meta["identical_blades"] is False
    assert np.array_equal(odd.M, damped_h9.M) and np.array_equal(odd.K, damped_h9.K)
    own = odd.dofs.blade_index == 1
    others = np.ix_(~own, ~own)
    assert np.array_equal(odd.D[others], damped_h9.D[others])
    assert np.array_equal(odd.D[np.ix_(own, ~own)], damped_h9.D[np.ix_(own, ~own)])
    assert not np.array_equal(odd.D[np.ix_(own, own)], damped_h9.D[np.ix_(own, own)])


def test_a_heavy_blade_on_a_fixed_hub_changes_only_its_own_block() -> None:
    """Three blades on a driven hub are uncoupled: a 10 % heavier blade 2 changes blade 2's M, D, K block,
    the couplings stay zero and the other blades' blocks are bitwise those of the identical rotor, but for
    the export's round-off drop (h9.mbs.coordinates.ROUND_OFF, relative to the matrix's largest entry,
    which is now the heavy blade's): entries below it are zero in one matrix and kept in the other (measured:
    M only, differences up to 1.0e-13 of the largest entry)."""
    base = config.load("blade_articulated", {"rotor.n_blades": 3, "blade.lag_damper_nms_rad": 500.0})
    heavy = base.replace(**{"blade.density_kg_m3": [2796.0, 1.1 * 2796.0, 2796.0]})
    plain, odd = linear_system(base, 4.0), linear_system(heavy, 4.0)
    own = odd.dofs.blade_index == 1
    for name in "MDK":
        a, b = getattr(plain, name), getattr(odd, name)
        assert not np.any(b[np.ix_(own, ~own)]), name
        assert not np.array_equal(a[np.ix_(own, own)], b[np.ix_(own, own)]), name
        x, y = a[np.ix_(~own, ~own)], b[np.ix_(~own, ~own)]
        drop = ROUND_OFF * max(np.max(np.abs(a)), np.max(np.abs(b)))
        assert np.max(np.abs(x - y)) <= drop, name
