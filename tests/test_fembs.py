"""FEMBS side: Exudyn tree with modally reduced FE blades, against the FEM side and analytic solutions."""

import math

import numpy as np
import pytest

from h9 import config
from h9.analysis import analyse
from h9.build import linear_system
from h9.fembs.assembly import flap_reference
from h9.fembs.pieces import blade_pieces
from h9.linear import perturbation_rtol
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
        # round-off floor: the extrapolation moves by 6.4e6 x a relative perturbation of M, D, K (6e-7 at the
        # test switch's 1e-13; 4e-8 without it is the remaining elastic error)
        assert (10 * f[1e4] - f[1e3]) / 9 == pytest.approx([lag, flap], rel=2e-7 + 1e7 * perturbation_rtol())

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


@pytest.mark.parametrize("key, value", [("blade.density_kg_m3", 2796.0), ("blade.structural_damping_ratio", 0.01)])
def test_equal_per_blade_values_give_the_scalar_result(key, value):
    over = {"rotor.n_blades": 2, "blade.n_modes": 20}
    scalar = linear_system(config.load("blade_articulated", {**over, key: value}), 6.0, "fembs")
    listed = linear_system(config.load("blade_articulated", {**over, key: [value, value]}), 6.0, "fembs")
    for name in ("M", "D", "K"):
        assert np.array_equal(getattr(scalar, name), getattr(listed, name))
    assert scalar.meta["identical_blades"] and listed.meta["identical_blades"]


def test_a_structurally_damped_blade_damps_only_its_own_coordinates():
    """Two blades on a fixed hub, structural damping [0.01, 0]: blade 1's block of D is that of the rotor
    damped throughout, blade 2's that of the undamped rotor (round-off of the Jacobians: 1e-10 of the
    largest entry)."""
    over = {"rotor.n_blades": 2, "blade.n_modes": 20}
    systems = {z: linear_system(config.load("blade_articulated", {**over, "blade.structural_damping_ratio": z}),
                                6.0, "fembs") for z in (0.01, 0.0)}
    mixed = linear_system(config.load("blade_articulated", {**over, "blade.structural_damping_ratio": [0.01, 0.0]}),
                          6.0, "fembs")
    blade = np.asarray(mixed.blade_index)
    for k, z in enumerate((0.01, 0.0)):
        block = np.ix_(blade == k, blade == k)
        D = systems[z].D
        assert np.max(np.abs(mixed.D[block] - D[block])) < 1e-10 * np.max(np.abs(D))
    assert np.all(mixed.D[np.ix_(blade == 0, blade == 1)] == 0.0)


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


def mac(a, b):
    """Modal assurance criterion of two (complex) vectors."""
    return abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real)


def node_shapes(fem_system, fem_modes, fembs_system, fembs_modes):
    """The FE nodes' displacements b{k}.n{i}.* of both sides' mode shapes (FEMBS: meta["node_basis"] @ y)."""
    labels = fembs_system.meta["node_dofs"].labels
    rows = [fem_system.index(lab) for lab in labels]
    return fem_modes.shapes[rows], fembs_system.meta["node_basis"] @ fembs_modes.shapes


def test_blade_mode_shapes_expanded_to_the_fe_nodes_are_the_fem_ones():
    """The FEMBS coordinates expanded to the FE nodes (meta["node_basis"]) give the FEM side's mode shapes:
    the articulated blade at 6 Hz, the 12 lowest modes (1.8 ... 104 Hz), MAC > 0.999 (measured 1 - 2e-7)."""
    cfg = config.load("blade_articulated")
    fem, fembs = linear_system(cfg, 6.0, "fem"), linear_system(cfg, 6.0, "fembs")
    assert fembs.meta["node_dofs"].labels == fem.dof_labels[:6 * cfg.blade.n_elements]
    fem_modes, fembs_modes = solve(fem, 12), solve(fembs, 12)
    assert fembs_modes.labels == fem_modes.labels
    a, b = node_shapes(fem, fem_modes, fembs, fembs_modes)
    assert min(mac(a[:, k], b[:, k]) for k in range(12)) > 0.999


def test_fembs_mode_shape_is_drawn_like_the_fem_one(tmp_path, capsys):
    """``h9 mode-shape --method fembs`` draws (exit 0, PNG/GIF/GLB); the picture's blade (tip path over a
    vibration cycle, scaled to a 0.5 m peak) is the FEM side's within 1 mm for 1.F, 2.F, 2.L at 6 Hz."""
    from h9 import geometry
    from h9.cli import main

    cfg = config.load("blade_articulated")
    systems = {m: linear_system(cfg, 6.0, m) for m in ("fem", "fembs")}
    assert geometry.drawable(systems["fembs"])
    for k in (1, 2, 3):
        tips = []
        for s in systems.values():
            shape = solve(s, 10).shapes[:, k]
            scale = geometry.displacement_scale(s, shape, 0.5)
            rest = geometry.deformed(s, shape, 0.0, 0.0).blades[0]
            assert rest[-1, 0] == pytest.approx(cfg.blade.length_m) and np.all(rest[:, 1:] == 0.0)
            path = np.array([geometry.deformed(s, shape, p, scale).blades[0][-1] - rest[-1] for p in (0.0, -np.pi / 2)])
            tips.append(path * np.sign(path.flat[np.argmax(np.abs(path))]))
        np.testing.assert_allclose(tips[1], tips[0], atol=1e-3)
    code = main(["mode-shape", "blade_articulated", "--mode", "2", "--speed", "6", "--method", "fembs",
                 "--frames", "2", "--out", str(tmp_path)])
    assert code == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mode_2.gif", "mode_2.glb", "mode_2.png"]


@pytest.fixture(scope="module")
def h9_systems():
    cfg = config.load("h9", {"blade.n_modes": MODES})
    return cfg, {m: linear_system(cfg, 6.0, m) for m in ("fem", "fembs")}


@pytest.fixture(scope="module")
def h9_modes(h9_systems):
    _, systems = h9_systems
    return {a: tuple(analyse(systems[m], a, n_modes=70) for m in ("fem", "fembs")) for a in ("frozen", "mbc")}


@pytest.mark.parametrize("analysis", ["frozen", "mbc"])
def test_h9_fembs_is_fem_at_6_hz(h9_modes, analysis):
    """The free H9 at 6 Hz: FEMBS = FEM within 0.05 % for every mode from 1 to 60 Hz, with the same labels."""
    fem, fembs = h9_modes[analysis]
    band = (fem.frequency_hz >= 1.0) & (fem.frequency_hz <= 60.0)
    assert band.sum() > 40
    assert fembs.labels[: len(band)] == fem.labels
    assert fembs.frequency_hz[: len(band)][band] == pytest.approx(fem.frequency_hz[band], rel=5e-4)


def test_h9_rotor_turned_by_a_blade_spacing_has_the_same_eigenvalues(h9_systems):
    cfg, systems = h9_systems
    turned = linear_system(cfg.replace(**{"rotor.azimuth_deg": 36.0}), 6.0, "fembs")
    f0, f36 = (solve(s, 60).frequency_hz for s in (systems["fembs"], turned))
    assert f36 == pytest.approx(f0, rel=1e-7, abs=1e-6)


def test_h9_mode_shapes_on_the_fe_nodes_are_the_fem_ones(h9_systems, h9_modes):
    """The H9 at 6 Hz, MBC: every mode from 1 to 60 Hz without a neighbour within 0.1 % has the FEM side's
    shape on the blades' FE nodes, MAC > 0.999 (measured 1 - 7e-6). (The fuselage coordinates are not
    compared: FEM's turn about the hub point and basic axes, the Exudyn sides' about the CG and principal
    axes.)"""
    _, systems = h9_systems
    fem, fembs = h9_modes["mbc"]
    a, b = node_shapes(systems["fem"], fem, systems["fembs"], fembs)
    f = fem.frequency_hz
    gap = np.array([np.min(np.abs(np.delete(f, k) - f[k])) / f[k] for k in range(len(f))])
    check = np.flatnonzero((f >= 1.0) & (f <= 60.0) & (gap > 1e-3))
    assert len(check) > 30
    assert fembs.labels[: len(f)] == fem.labels
    assert min(mac(a[:, k], b[:, k]) for k in check) > 0.999


# ---- structural damping (docs/damping.md) -------------------------------------------------------------

@pytest.mark.parametrize("model", ["blade_articulated", "h9"])
def test_flap_reference_is_the_models_own_and_the_fe_blades(model):
    """omega_ref is the first elastic flap mode of the undamped FEMBS blade's own linearization at rest
    (1e-6; measured 7e-12), and that of the full FE blade of the FEM side (its modes reduced to 40: 1e-8,
    measured 2e-11)."""
    from h9.structure.blade import blade_matrices, reference_flap_rad_s

    cfg = config.load(model)
    omega_ref = flap_reference(cfg.blade, cfg.rotor)
    if cfg.kind == "blade":
        md = solve(linear_system(cfg, 0.0, "fembs"))
        first_flap = next(i for i, f in enumerate(md.frequency_hz) if f > 1e-3 and md.labels[i].endswith("F"))
        assert 2 * math.pi * md.frequency_hz[first_flap] == pytest.approx(omega_ref, rel=1e-6)
    fe = blade_matrices(cfg.blade, cfg.rotor.pitch_deg, cfg.rotor.delta3_deg)
    assert reference_flap_rad_s(fe.M, fe.K0, fe.dofs.families) == pytest.approx(omega_ref, rel=1e-8)


def test_structural_damping_on_its_reference_mode_and_above():
    """At Omega = 0 the modal body's damping is beta K0, i.e. D = beta K: every oscillating mode has
    zeta_k = zeta |lambda_k| / omega_ref, the reference mode (the lowest oscillating one, flap) exactly zeta
    (1e-7; measured 6e-9), and the overdamped ones leave real eigenvalues at or below -1 / beta, half of
    them (the creep modes) in [-2 / beta, -1 / beta]."""
    zeta = 0.02
    cfg = config.load("blade_articulated", {"blade.structural_damping_ratio": zeta})
    modes = analyse(linear_system(cfg, 0.0, "fembs"), "frozen")
    lam = modes.eigenvalues
    oscillating = np.flatnonzero(np.abs(lam.imag) > 0)
    ref = oscillating[0]
    assert modes.labels[ref].endswith("F")
    omega_ref = flap_reference(cfg.blade, cfg.rotor)
    assert abs(lam[ref]) == pytest.approx(omega_ref, rel=1e-7)
    assert -lam[ref].real / abs(lam[ref]) == pytest.approx(zeta, rel=1e-7)
    higher = oscillating[1:]
    assert len(higher) >= 10
    np.testing.assert_allclose(-lam[higher].real / np.abs(lam[higher]), zeta * np.abs(lam[higher]) / omega_ref,
                               rtol=1e-6)
    beta = 2.0 * zeta / omega_ref
    creep = lam[(lam.imag == 0) & (lam != 0)].real
    assert len(creep) > 50 and np.all(creep <= -(1.0 - 1e-6) / beta)
    slow = creep[creep > -2.0 / beta]
    assert len(slow) > 50 and np.all(slow >= -2.0 / beta)


DAMPED = {"blade.lag_damper_nms_rad": 2000.0, "blade.structural_damping_ratio": 0.01,
          "suspension.damping_ratio": 0.02}
"""Every damper at once, as tests/test_cross_fem_mbs.py: each side damps inside its own model."""


def _damped_band(modes):
    """Frequencies and damping ratios of the modes from 1 to 60 Hz with |lambda| below 2 pi 60 rad/s,
    sorted by frequency, then damping. The FEM H9 (over 600 DOFs) is solved for the 70 eigenvalues nearest
    -0.5 rad/s, the FEMBS H9 densely: its list also holds the overdamped modes of the structural damping
    (real eigenvalues from -1 / beta down to -beta omega_k^2, -1.8e9 rad/s, whose round-off-split pairs
    show up at a few Hz with zeta = 1 - 1e-16; in MBC the rotor-shifted ones, |lambda| > 900 rad/s)."""
    f, z = modes.frequency_hz, modes.damping_ratio
    keep = (f > 1.0) & (f < 60.0) & (np.abs(modes.eigenvalues) < 2 * np.pi * 60.0)
    order = np.lexsort((z[keep], np.round(f[keep], 6)))
    return f[keep][order], z[keep][order]


@pytest.fixture(scope="module")
def damped_h9():
    cfg = config.load("h9", DAMPED)
    return {m: linear_system(cfg, 6.0, m) for m in ("fem", "fembs")}


@pytest.mark.parametrize("analysis", ["frozen", "mbc"])
def test_damped_h9_fembs_is_fem_at_6_hz(damped_h9, analysis):
    """The H9 at 6 Hz with lag dampers 2000 N m s/rad, structural damping 1 % and suspension dampers 2 %:
    FEMBS = FEM within 5e-4 in frequency and 0.002 in damping ratio from 1 to 60 Hz (measured frozen 9.8e-5
    and 4.5e-5, MBC 1.1e-4 and 2.7e-5)."""
    fem = analyse(damped_h9["fem"], analysis, n_modes=70)
    fembs = analyse(damped_h9["fembs"], analysis)
    (ff, zf), (fb, zb) = _damped_band(fem), _damped_band(fembs)
    assert len(ff) > 40 and len(fb) == len(ff)
    assert np.max(zf) > 0.1  # the damping is there (the elastic lag and torsion modes)
    assert np.max(np.abs(fb / ff - 1)) < 5e-4
    assert np.max(np.abs(zb - zf)) < 2e-3


def test_fembs_refuses_aerodynamics_instead_of_ignoring_them(capsys) -> None:
    from h9.cli import main

    code = main(["modes", "blade_articulated", "--method", "fembs", "--set", "aero.inflow=momentum"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "aero" in err and "FEMBS" in err
