"""FEM rotating blade: analytic solutions, mesh convergence and the paper's GYRBLAD tables 3-5."""

import math

import numpy as np
import pytest

from h9 import config
from h9.compare import compare_table
from h9.linear import perturbation_rtol
from h9.modes import solve
from h9.structure.assembly import linear_system
from h9.structure.blade import mesh


def clamped(**over):
    return config.load("blade_clamped", {"blade.tension": "exact", **over})


def family_frequencies(cfg, speed_hz, family):
    md = solve(linear_system(cfg, speed_hz))
    return np.array([f for f, lab in zip(md.frequency_hz, md.labels) if lab.endswith("." + family)])


def test_mesh_puts_nodes_on_hinges_and_bearing():
    b = config.load("blade_articulated").blade
    x = mesh(b)
    assert len(x) == 33
    for pos in (0.25, 0.5, 0.75):
        assert np.min(np.abs(x - pos)) < 1e-12
    assert np.allclose(np.diff(x), 0.25)
    x7 = mesh(b, 7)
    assert len(x7) == 8 and all(np.min(np.abs(x7 - p)) < 1e-12 for p in (0.25, 0.5, 0.75, 8.0))


def rayleigh_factor(beta_l: float, length: float, r2: float) -> float:
    """First-order frequency factor 1 - r^2 int(phi'^2) / (2 int(phi^2)) of rotary inertia on a cantilever mode."""
    x = np.linspace(0.0, length, 4001)
    b = beta_l / length
    s = (math.cosh(beta_l) + math.cos(beta_l)) / (math.sinh(beta_l) + math.sin(beta_l))
    phi = np.cosh(b * x) - np.cos(b * x) - s * (np.sinh(b * x) - np.sin(b * x))
    dphi = b * (np.sinh(b * x) + np.sin(b * x) - s * (np.cosh(b * x) - np.cos(b * x)))
    return 1.0 - 0.5 * r2 * np.trapezoid(dphi**2, x) / np.trapezoid(phi**2, x)


def test_nonrotating_cantilever_bending():
    """Euler-Bernoulli cantilever frequencies, with the first-order rotary-inertia (Rayleigh) correction."""
    cfg = clamped()
    b = cfg.blade
    EI, m, L = b.youngs_modulus_pa * b.inertia_flap_m4, b.mass_per_length_kg_m, b.length_m
    beta_l = np.array([1.875104069, 4.694091133, 7.854757438])
    exact = beta_l**2 * math.sqrt(EI / (m * L**4)) / (2 * math.pi)
    r2 = b.inertia_flap_m4 / b.area_m2
    rayleigh = np.array([rayleigh_factor(bl, L, r2) for bl in beta_l])
    assert family_frequencies(cfg, 0.0, "F")[:3] == pytest.approx(exact * rayleigh, rel=1e-5)


def linear_element_frequency(wave_speed: float, k: float, h: float) -> float:
    """Exact frequency (Hz) of the sampled sine mode k (rad/m) of a uniform chain of linear consistent-mass
    elements of length h: omega_h = (c/h) sqrt(6 (1 - cos kh) / (2 + cos kh)); tends to c k as h -> 0."""
    return wave_speed / h * math.sqrt(6 * (1 - math.cos(k * h)) / (2 + math.cos(k * h))) / (2 * math.pi)


def test_nonrotating_torsion_and_axial():
    cfg = clamped(**{"blade.n_elements": 64})
    b = cfg.blade
    L, h = b.length_m, b.length_m / 64
    ip = b.inertia_flap_m4 + b.inertia_lag_m4
    c_t = math.sqrt(b.shear_modulus_pa * b.torsion_constant_m4 / (b.density_kg_m3 * ip))
    c_a = math.sqrt(b.youngs_modulus_pa / b.density_kg_m3)
    ks = [(2 * n - 1) * math.pi / (2 * L) for n in (1, 2, 3)]
    assert family_frequencies(cfg, 0.0, "T")[:3] == pytest.approx([linear_element_frequency(c_t, k, h) for k in ks],
                                                                  rel=1e-9)
    assert family_frequencies(cfg, 0.0, "S")[:2] == pytest.approx([linear_element_frequency(c_a, k, h) for k in ks[:2]],
                                                                  rel=1e-9)
    # and the continuum quarter-wave value c / (4 L) to the discretisation error (kh)^2 / 24
    assert family_frequencies(cfg, 0.0, "S")[0] == pytest.approx(c_a / (4 * L), rel=ks[0] ** 2 * h**2 / 24 * 1.01)


@pytest.mark.parametrize(
    "nu, expected",
    # uniform cantilever rotating about its root, out-of-plane bending: omega sqrt(m L^4 / EI)
    # (Wright, Smith, Thompson and Zienkiewicz 1982; Hodges and Rutkowski 1981)
    [(1.0, (3.6816, 22.1810)), (6.0, (7.3604, 26.8091)), (12.0, (13.1702, 37.6031))],
)
def test_rotating_uniform_cantilever(nu, expected):
    cfg = clamped()
    b = cfg.blade
    scale = math.sqrt(b.youngs_modulus_pa * b.inertia_flap_m4 / (b.mass_per_length_kg_m * b.length_m**4))
    speed_hz = nu * scale / (2 * math.pi)
    got = 2 * math.pi * family_frequencies(cfg, speed_hz, "F")[:2] / scale
    assert got == pytest.approx(expected, rel=1e-4)


@pytest.mark.parametrize("e", [0.25, 1.0])
def test_rigid_hinged_blade_flap_frequency(e):
    """A (nearly) rigid blade on a flap hinge at offset e: nu^2 = 1 + 3 e / (2 (L - e))."""
    cfg = config.load("blade_articulated", {
        "blade.youngs_modulus_pa": 71.73e9 * 1e5, "blade.shear_modulus_pa": 26.9e9 * 1e5,
        "blade.flap_hinge_m": e, "blade.lag_hinge_m": 1.5, "blade.pitch_bearing_m": 2.0,
        "blade.root_stiffness_factor": 1.0, "blade.root_stiff_end_m": 0.0,
        "rotor.pitch_deg": 0.0, "rotor.delta3_deg": 0.0, "blade.tension": "exact"})
    speed_hz = 6.0
    L = cfg.blade.length_m
    nu = math.sqrt(1 + 1.5 * e / (L - e))
    assert family_frequencies(cfg, speed_hz, "F")[0] / speed_hz == pytest.approx(nu, rel=1e-4)


def _jiggled(system, delta, seed):
    """``system`` with every entry of M, D, K scaled by 1 + delta r, r symmetric, uniform in [-1, 1]."""
    n = system.n_dof
    r = np.random.default_rng(seed).uniform(-1.0, 1.0, (n, n))
    r = np.triu(r) + np.triu(r, 1).T
    return system.with_matrices(system.M * (1 + delta * r), system.D * (1 + delta * r), system.K * (1 + delta * r))


def test_mesh_convergence():
    """Refining the articulated blade converges at the Hermite / linear-element rate: the change of a mode's
    frequency from 64 to 128 elements is at most a third of that from 32 to 64 (Hermite bending ~16x, linear
    torsion and extension ~4x), judged on every mode whose change is well above its round-off floor.

    The floor is measured, not guessed: the frequency change under a perturbation of every matrix entry by a
    relative 1e-15 (about 5 ulp, the size of assembly round-off) or by the round-off test switch's size when
    that is on (pytest --perturb), at each mesh. A new input also re-rounds the eigen-solver, so the change
    includes the solver's own noise. The rigid-blade modes (1.L and 1.F: no discretisation error of their
    own) sit at this floor: 1.L's frequency moves by ~4e-7 relative under 1e-13 at 64 elements, ~7e-6 at 128
    (the elastic stiffness EI/h^3 grows with the mesh while the lag restoring stiffness is centrifugal), so
    its mesh-to-mesh changes of 1e-7 are noise (the 64/128/256 values wander). A mode is judged when its
    change is 10x its largest floor; the elastic modes 6-12 change by 5e-7 .. 1e-5 from 64 to 128 elements,
    far above any floor up to the switch's 1e-13, so they are always judged."""
    delta = max(1e-15, perturbation_rtol())
    freqs, floors = [], []
    for n in (32, 64, 128):
        cfg = config.load("blade_articulated", {"blade.n_elements": n, "blade.tension": "exact"})
        system = linear_system(cfg, 6.0)
        f = solve(system, 12).frequency_hz
        freqs.append(f)
        floors.append(np.abs(solve(_jiggled(system, delta, n), 12).frequency_hz / f - 1))
    f32, f64, f128 = freqs
    d1 = np.abs(f64 / f32 - 1)
    d2 = np.abs(f128 / f64 - 1)
    judged = d2 > 10 * np.max(floors, axis=0)
    assert judged[5:].all(), (d2, np.max(floors, axis=0))
    assert np.all(d2[judged] <= d1[judged] / 3), (d1[judged] / d2[judged])
    assert np.max(d2) < 1e-4


@pytest.mark.parametrize("table", [3, 4, 5])
def test_paper_tables_gyrblad(table):
    comp = compare_table(table, "fem")
    for i, row in enumerate(comp.paper):
        assert comp.modes.labels[i] == row.mode, f"Table {table} mode {i + 1}"
        tol = 0.03 if (table, row.mode) == (3, "2.T") else 0.01
        assert abs(comp.diff_pct(i)) < tol, f"Table {table} {row.mode}: {comp.diff_pct(i):+.4f}%"
        assert abs(comp.modes.damping_ratio[i]) < 1e-6


def test_signs_of_pitch_and_delta3_do_not_change_frequencies():
    """Mirror symmetries of the blade; 1e-7 is the dense eigen-solver's precision here (|lambda|max ~ 1e5 rad/s)."""
    ref = solve(linear_system(config.load("blade_articulated"), 6.0), 15).frequency_hz
    for over in ({"rotor.pitch_deg": -30.0}, {"rotor.delta3_deg": 30.0}):
        got = solve(linear_system(config.load("blade_articulated", over), 6.0), 15).frequency_hz
        assert got == pytest.approx(ref, rel=1e-7)
