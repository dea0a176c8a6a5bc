"""FEMBS side: Exudyn tree with modally reduced FE blades, against the FEM side and analytic solutions."""

import math

import numpy as np
import pytest

from h9 import config
from h9.build import linear_system
from h9.fembs.pieces import blade_pieces
from h9.modes import solve
from h9.reference.paper import TABLES

ALL = 10_000
"""blade.n_modes that keeps every normal mode of the outermost piece."""
MODES = 40
"""blade.n_modes chosen by results/fembs/convergence.md (the config default is to follow)."""


def frequencies(cfg, speed_hz, method):
    return solve(linear_system(cfg, speed_hz, method)).frequency_hz


def moving(f):
    return f[f > 1e-6]


@pytest.mark.parametrize("model, pitch", [("blade_clamped", 30.0), ("blade_articulated", 30.0)])
def test_particles_carry_the_fe_consistent_mass(model, pitch):
    for piece in blade_pieces(config.load(model).blade, pitch, 40):
        M = piece.particles.mass_matrix()
        exact = piece.reduced(piece.M)
        assert np.max(np.abs(M - exact)) < 1e-12 * np.max(np.abs(exact))


def test_modal_coordinates_are_family_parts_of_the_modes():
    """Every modal coordinate has one DOF family, and their span holds the kept cantilever modes."""
    piece = blade_pieces(config.load("blade_articulated").blade, 30.0, 20)[-1]
    K, M = piece.reduced(piece.K0), piece.reduced(piece.M)
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    f = np.sqrt(w2) / (2 * np.pi)
    assert f[:20] == pytest.approx(piece.frequencies_hz, rel=1e-8)  # Ritz values: the modes themselves
    assert len(piece.families) > 20 and set(piece.families) <= set("SLFT")


@pytest.mark.parametrize("model, speed, over, rtol", [  # 1e-7: the suite's round-off floor of low modes
    ("blade_clamped", 6.0, {"rotor.pitch_deg": 30.0}, 1e-7),
    ("blade_articulated", 0.0, {"rotor.pitch_deg": 30.0, "rotor.delta3_deg": -30.0}, 1e-7),
    ("blade_articulated", 6.0, {"rotor.pitch_deg": 0.0, "rotor.delta3_deg": -30.0}, 1e-7),
    # pitched and hinged: the reference state's propeller moment Omega^2 J_yz acts on the FE's additive
    # hinge + section rotations, and on the tree's composed ones here (docs/fembs.md): 1.5e-5 measured
    ("blade_articulated", 6.0, {"rotor.pitch_deg": 30.0, "rotor.delta3_deg": -30.0}, 3e-5),
])
def test_full_modal_basis_is_the_fem_blade(model, speed, over, rtol):
    """With every mode kept the FEMBS blade spans the FE blade's DOFs: the same eigenvalues (midpoint tension)."""
    cfg = config.load(model, {**over, "blade.n_modes": ALL, "blade.n_elements": 16})
    fem, fembs = moving(frequencies(cfg, speed, "fem")), moving(frequencies(cfg, speed, "fembs"))
    assert len(fembs) == len(fem)
    assert fembs[:40] == pytest.approx(fem[:40], rel=rtol)


def test_stiff_hinged_blade_is_the_rotating_rigid_pendulum():
    """An articulated blade made stiff (E, G x 1e3 and x 1e4, no stiffened root), extrapolated in 1/E to the
    rigid blade: lag and flap at the rigid-body frequencies, with and without geometric stiffening (a rigid
    hinge motion is stiffened by inertia alone). Stiffer blades are not used: round-off of the interface
    joints' stiffness (E A / h) then swamps the 1.9 Hz lag mode (E x 1e6: 2e-6).

    Rigid body outboard of a hinge at e (mass m, centre c from the hinge, inertia J about its centre,
    blade axes x radial, z rotor axis), spinning at Omega: lag nu^2 = Omega^2 m e c / (J_zz + m c^2), flap
    nu^2 = Omega^2 (J_zz - J_xx + m c^2 + m e c) / (J_yy + m c^2)."""
    base = config.load("blade_articulated", {"rotor.pitch_deg": 0.0, "rotor.delta3_deg": 0.0, "blade.tension": "exact",
                                             "blade.root_stiffness_factor": 1.0})
    b, omega = base.blade, 2 * math.pi * 6.0

    def rigid(e):
        length = b.length_m - e
        m, c = b.mass_per_length_kg_m * length, length / 2
        rho = b.density_kg_m3
        J = np.array([rho * (b.inertia_flap_m4 + b.inertia_lag_m4), rho * b.inertia_flap_m4,
                      rho * b.inertia_lag_m4]) * length + np.array([0.0, 1.0, 1.0]) * m * length**2 / 12
        return m, c, J

    m, c, J = rigid(b.lag_hinge_m)
    lag = omega * math.sqrt(m * b.lag_hinge_m * c / (J[2] + m * c**2)) / (2 * math.pi)
    m, c, J = rigid(b.flap_hinge_m)
    flap = omega * math.sqrt((J[2] - J[0] + m * c**2 + m * b.flap_hinge_m * c) / (J[1] + m * c**2)) / (2 * math.pi)
    for stiffening in (True, False):
        f = {}
        for factor in (1e3, 1e4):
            cfg = base.replace(**{"blade.geometric_stiffening": stiffening, "blade.youngs_modulus_pa":
                                  factor * b.youngs_modulus_pa, "blade.shear_modulus_pa": factor * b.shear_modulus_pa})
            md = solve(linear_system(cfg, 6.0, "fembs"))
            assert md.labels[:2] == ("1.L", "1.F")
            f[factor] = md.frequency_hz[:2]
        assert f[1e4] == pytest.approx([lag, flap], rel=1e-5)  # the elastic correction, 3e-6
        assert (10 * f[1e4] - f[1e3]) / 9 == pytest.approx([lag, flap], rel=2e-7)

    # a lag damper c on the hinge: I z'' + c z' + k z = 0 with I = J_zz + m c^2, k = Omega^2 m e c
    m, c, J = rigid(b.lag_hinge_m)
    inertia, k, damper = J[2] + m * c**2, omega**2 * m * b.lag_hinge_m * c, 5000.0
    lam = (-damper + 1j * math.sqrt(4 * inertia * k - damper**2)) / (2 * inertia)
    cfg = base.replace(**{"blade.lag_damper_nms_rad": damper, "blade.youngs_modulus_pa": 1e4 * b.youngs_modulus_pa,
                          "blade.shear_modulus_pa": 1e4 * b.shear_modulus_pa})
    md = solve(linear_system(cfg, 6.0, "fembs"))
    assert md.labels[0] == "1.L"
    assert md.eigenvalues[0] == pytest.approx(lam, rel=1e-5)


@pytest.mark.parametrize("table", [3, 4, 5])
def test_forty_modes_match_fem_to_half_a_permille_up_to_100_hz(table):
    """The paper's blades with MODES modes: FEMBS = FEM within 0.05 % up to 100 Hz, with the same labels."""
    model, speed, over, _ = TABLES[table]
    cfg = config.load(model, {**over, "blade.n_modes": MODES})
    fem, fembs = solve(linear_system(cfg, speed, "fem")), solve(linear_system(cfg, speed, "fembs"))
    n = int(np.sum(fem.frequency_hz <= 100.0))
    assert fembs.labels[:n] == fem.labels[:n]
    assert fembs.frequency_hz[:n] == pytest.approx(fem.frequency_hz[:n], rel=5e-4, abs=1e-9)


def test_without_geometric_stiffening_the_rotating_clamped_blade_softens():
    """No centrifugal stiffening on the modes: at 6 Hz the first flap mode falls back to its non-rotating
    0.64 Hz (within 1 %: flap has no spin softening but the sections' small spin terms; FEM with stiffening:
    6.20 Hz) and the first lag mode diverges (spin softening Omega^2 above its non-rotating (2 pi 2.56 Hz)^2):
    a real eigenvalue, frequency 0."""
    cfg = config.load("blade_clamped", {"blade.geometric_stiffening": False})
    md = solve(linear_system(cfg, 6.0, "fembs"))

    def first_flap(modes):
        return [f for f, lab in zip(modes.frequency_hz, modes.labels) if lab == "1.F"][0]

    rest, stiffened = (solve(linear_system(cfg, n, "fem")) for n in (0.0, 6.0))
    assert first_flap(md) == pytest.approx(first_flap(rest), rel=0.01)
    assert first_flap(stiffened) > 9 * first_flap(md)
    assert np.any((md.eigenvalues.imag == 0) & (md.eigenvalues.real > 1.0))


def test_equal_per_blade_values_give_the_scalar_result():
    over = {"rotor.n_blades": 2, "blade.n_modes": 20}
    scalar = linear_system(config.load("blade_articulated", over), 6.0, "fembs")
    listed = linear_system(config.load("blade_articulated", {**over, "blade.density_kg_m3": [2796.0, 2796.0]}),
                           6.0, "fembs")
    for name in ("M", "D", "K"):
        assert np.array_equal(getattr(scalar, name), getattr(listed, name))
    assert scalar.meta["identical_blades"] and listed.meta["identical_blades"]


def test_turned_blade_gives_the_same_eigenvalues():
    cfg = config.load("blade_articulated")
    f0 = frequencies(cfg, 6.0, "fembs")
    f36 = frequencies(cfg.replace(**{"rotor.azimuth_deg": 36.0}), 6.0, "fembs")
    assert f36[:30] == pytest.approx(f0[:30], rel=1e-8, abs=1e-8)


def test_reference_state_is_an_equilibrium_and_dofs_are_labelled():
    s = linear_system(config.load("blade_articulated"), 6.0, "fembs")
    assert s.meta["method"] == "fembs" and s.meta["equilibrium_residual"] < 1e-6
    assert s.dof_labels[:7] == ("b1.p1.u", "b1.p1.v", "b1.p1.w", "b1.p1.rx", "b1.p1.ry", "b1.p1.rz", "b1.flap_hinge")
    modal = [i for i, lab in enumerate(s.dof_labels) if ".m" in lab]
    assert set(np.asarray(s.dof_family)[modal]) == {"S", "L", "F", "T"}
    assert np.all(np.isnan(s.dof_position_m[modal]))


@pytest.fixture(scope="module")
def h9_systems():
    cfg = config.load("h9", {"blade.n_modes": MODES})
    return cfg, {m: linear_system(cfg, 6.0, m) for m in ("fem", "fembs")}


@pytest.mark.parametrize("analysis", ["frozen", "mbc"])
def test_h9_fembs_is_fem_at_6_hz(h9_systems, analysis):
    """The free H9 at 6 Hz: FEMBS = FEM within 0.05 % for every mode from 1 to 60 Hz, with the same labels."""
    from h9.analysis import analyse

    _, systems = h9_systems
    fem, fembs = (analyse(systems[m], analysis, n_modes=70) for m in ("fem", "fembs"))
    band = (fem.frequency_hz >= 1.0) & (fem.frequency_hz <= 60.0)
    assert band.sum() > 40
    assert fembs.labels[: len(band)] == fem.labels
    assert fembs.frequency_hz[: len(band)][band] == pytest.approx(fem.frequency_hz[band], rel=5e-4)


def test_h9_rotor_turned_by_a_blade_spacing_has_the_same_eigenvalues(h9_systems):
    cfg, systems = h9_systems
    turned = linear_system(cfg.replace(**{"rotor.azimuth_deg": 36.0}), 6.0, "fembs")
    f0, f36 = (solve(s, 60).frequency_hz for s in (systems["fembs"], turned))
    assert f36 == pytest.approx(f0, rel=1e-7, abs=1e-6)


def test_fembs_refuses_aerodynamics_instead_of_ignoring_them(capsys) -> None:
    from h9.cli import main

    code = main(["modes", "blade_articulated", "--method", "fembs", "--set", "aero.inflow=momentum"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "aero" in err and "FEMBS" in err
