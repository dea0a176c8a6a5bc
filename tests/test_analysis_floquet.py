"""Floquet analysis: against MBC, against rotating-frame solutions, integrator accuracy, limits."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from h9.analysis import analyse, floquet, mbc
from h9.analysis.errors import NotApplicable
from h9.analysis.periodic import PeriodicSystem
from h9.config import HubSupportConfig, RigidBladeConfig
from h9.linear import LinearSystem
from h9.structure.rigid_rotor import coleman_system

BLADE = RigidBladeConfig(mass_kg=60.0, first_moment_kg_m=210.0, inertia_kg_m2=980.0, hinge_offset_m=0.3,
                         lag_stiffness_nm_rad=0.0, lag_damping_nms_rad=3000.0)
ANISOTROPIC = HubSupportConfig(mass_x_kg=2000.0, mass_y_kg=3000.0, stiffness_x_n_m=363000.0,
                               stiffness_y_n_m=1596000.0, damping_x_ns_m=3450.0, damping_y_ns_m=4950.0)
ISOTROPIC = HubSupportConfig(mass_x_kg=2500.0, mass_y_kg=2500.0, stiffness_x_n_m=8e5, stiffness_y_n_m=8e5,
                             damping_x_ns_m=4000.0, damping_y_ns_m=4000.0)


def rotor(blades: list, hub: HubSupportConfig, omega: float, psi1: float = 0.2) -> LinearSystem:
    n = len(blades)
    return coleman_system(blades, hub, omega, [psi1 + 2 * math.pi * k / n for k in range(n)])


def multipliers(system: LinearSystem) -> np.ndarray:
    mono = floquet.monodromy(PeriodicSystem.from_system(system))
    return np.linalg.eigvals(mono.matrix)


def assert_same_set(a: np.ndarray, b: np.ndarray, rtol: float) -> None:
    assert len(a) == len(b)
    scale = max(np.max(np.abs(a)), 1e-300)
    for x in a:
        assert np.min(np.abs(b - x)) <= rtol * max(abs(x), 1e-3 * scale)


@pytest.mark.parametrize("omega", [16.3, 22.0, 31.4])
@pytest.mark.parametrize("frame", ["fixed", "rotating"])
def test_floquet_equals_mbc_on_ground_resonance(omega: float, frame: str) -> None:
    """Issue 4: MBC and Floquet characteristic exponents agree to 1e-6 relative (measured ~1e-11),
    frequencies resolved beyond +-k Omega, in both frames; unstable (16.3, 31.4) and stable (22.0)."""
    sys = rotor([BLADE] * 5, ANISOTROPIC, omega)
    a = analyse(sys, "mbc", frame=frame).eigenvalues
    b = analyse(sys, "floquet", frame=frame).eigenvalues
    np.testing.assert_allclose(b, a, rtol=1e-6)
    assert (np.max(a.real) > 0) == (omega != 22.0)


def test_mbc_without_the_derivative_terms_is_wrong() -> None:
    """T^T M T, T^T D T, T^T K T alone miss the Coriolis and centrifugal terms of the transformation:
    their eigenvalues are not Floquet exponents (multipliers differ), the full MBC's are."""
    omega = 31.4
    sys = rotor([BLADE] * 5, ANISOTROPIC, omega)
    T = mbc.transform(sys).toarray()
    naive = sys.with_matrices(T.T @ sys.M @ T, T.T @ sys.D @ T, T.T @ sys.K @ T)
    period = 2 * math.pi / omega
    mu = multipliers(sys)
    full = np.exp(np.linalg.eigvals(mbc.mbc_system(sys).state_matrix()) * period)
    assert_same_set(full, mu, 1e-8)
    wrong = np.exp(np.linalg.eigvals(naive.state_matrix()) * period)
    assert max(np.min(np.abs(mu - w)) for w in wrong) > 1e-2


def _rotating_hub_system(sys: LinearSystem) -> LinearSystem:
    """Hub coordinates moved into the rotating frame, x + i y = e^{i Omega t}(xi + i eta), with the
    derivative terms; time-invariant for an isotropic support, any number of blades, alike or not."""
    w = sys.omega_rad_s
    n = sys.n_dof
    T, T1, T2 = np.eye(n), np.zeros((n, n)), np.zeros((n, n))
    T1[:2, :2] = [[0.0, -1.0], [1.0, 0.0]]
    T2[:2, :2] = -np.eye(2)
    M, D, K = sys.M, sys.D, sys.K
    return sys.with_matrices(T.T @ M @ T, T.T @ (D @ T + 2 * w * M @ T1),
                             T.T @ (K @ T + w * D @ T1 + w**2 * M @ T2))


@pytest.mark.parametrize("blades, azimuths", [
    ([BLADE] * 2, None),
    ([BLADE, replace(BLADE, lag_damping_nms_rad=1000.0, lag_stiffness_nm_rad=3e4)], None),
    ([BLADE] * 4 + [replace(BLADE, lag_damping_nms_rad=500.0)], None),
    ([BLADE] * 3, [0.2, 1.9, 4.4]),
], ids=["two-blade", "two-dissimilar", "five-one-damper-off", "three-unequally-spaced"])
def test_floquet_on_systems_mbc_cannot_handle(blades: list, azimuths: list | None) -> None:
    """Two-bladed, dissimilar and unequally spaced rotors (MBC inapplicable) on an isotropic support: in
    fully rotating coordinates they are time-invariant, so the Floquet multipliers must be e^{lambda T}
    of that system."""
    omega = 27.0
    sys = rotor(blades, ISOTROPIC, omega) if azimuths is None else coleman_system(blades, ISOTROPIC, omega, azimuths)
    exact = np.exp(np.linalg.eigvals(_rotating_hub_system(sys).state_matrix()) * 2 * math.pi / omega)
    assert_same_set(multipliers(sys), exact, 1e-8)
    modes = analyse(sys, "floquet")
    assert len(modes) == sys.n_dof
    period = 2 * math.pi / omega
    assert_same_set(np.exp(np.concatenate([modes.eigenvalues, modes.eigenvalues.conj()]) * period), exact, 1e-8)


def test_magnus_monodromy_matches_an_independent_integrator() -> None:
    """Sixth-order Magnus against scipy's DOP853 at tight tolerance, and its order of convergence."""
    sys = rotor([BLADE] * 5, ANISOTROPIC, 25.0)
    periodic = PeriodicSystem.from_system(sys)
    w = sys.omega_rad_s
    period = 2 * math.pi / w

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        n2 = 2 * sys.n_dof
        return (periodic.state_matrix(periodic.psi0 + w * t) @ y.reshape(n2, n2)).ravel()

    ref = solve_ivp(rhs, (0, period), np.eye(2 * sys.n_dof).ravel(), method="DOP853", rtol=1e-13, atol=1e-13)
    phi_ref = ref.y[:, -1].reshape(2 * sys.n_dof, -1)
    err = [np.max(np.abs(floquet.monodromy(periodic, n_steps=k, n_samples=8).matrix - phi_ref)) for k in (16, 32)]
    assert err[1] < 1e-6 * np.max(np.abs(phi_ref))
    assert err[0] / err[1] > 2**5  # sixth order (2^6 = 64 in the asymptotic range)
    default = floquet.monodromy(periodic).matrix
    assert np.max(np.abs(default - phi_ref)) < 1e-9 * np.max(np.abs(phi_ref))


def test_periodic_fit_reproduces_the_model() -> None:
    sys = rotor([BLADE] * 5, ANISOTROPIC, 25.0)
    periodic = PeriodicSystem.from_system(sys)
    assert periodic.fit_error < 1e-12
    for psi in (0.123, 2.5, 5.9):
        other = sys.at_azimuth(psi)
        for got, exp in zip(periodic.matrices(psi), (other.M, other.D, other.K)):
            np.testing.assert_allclose(got, exp, atol=1e-9 * np.max(np.abs(exp)))


def test_floquet_refuses_what_it_cannot_do() -> None:
    sys = rotor([BLADE] * 5, ANISOTROPIC, 25.0)
    with pytest.raises(NotApplicable, match="at_azimuth"):
        analyse(replace(sys, at_azimuth=None), "floquet")
    with pytest.raises(NotApplicable, match="impractical.*at least 64 Magnus steps.*--blade-modes R"):
        analyse(rotor([BLADE] * 1000, ANISOTROPIC, 25.0), "floquet")  # 2004 states: 64 steps are too many
    with pytest.raises(NotApplicable, match="speed > 0"):
        analyse(rotor([BLADE] * 5, ANISOTROPIC, 0.0), "floquet")


def test_elastic_fem_blades_on_a_fixed_hub_reduced() -> None:
    """Three elastic FEM blades on a fixed hub (time-invariant in the rotating frame, frozen exact):
    the blade-mode reduction keeps the lowest complex modes exactly, and on the reduced system MBC
    shifted into the rotating frame and Floquet in the rotating frame both give the frozen eigenvalues."""
    from pathlib import Path

    from h9 import config
    from h9.analysis.reduction import reduce
    from h9.build import linear_system

    base = config.load(Path(__file__).resolve().parents[1] / "models" / "blade_articulated.toml")
    sys = linear_system(base.replace(**{"rotor.n_blades": 3}), 6.0)
    red = reduce(sys, 8)
    assert red.n_dof <= 3 * 16 < sys.n_dof and red.at_azimuth is not None  # at most 2 x 8 per blade
    frozen = analyse(red, "frozen").eigenvalues
    np.testing.assert_allclose(frozen[:24], analyse(sys, "frozen", 24).eigenvalues, rtol=1e-8)
    for analysis in ("mbc", "floquet"):
        got = analyse(red, analysis, frame="rotating").eigenvalues
        np.testing.assert_allclose(np.sort(got.imag), np.sort(frozen.imag), rtol=1e-7)


@pytest.fixture(scope="module")
def blade() -> LinearSystem:
    from h9 import build, config

    return build.linear_system(config.load("blade_articulated"), 6.0)


def test_stiff_blade_is_refused_before_integrating(blade: LinearSystem, monkeypatch) -> None:
    """The audit's case: one articulated blade on a fixed hub at 6 Hz (388 states, axial modes near
    1.2e6 rad/s) needs ~389,000 steps, hours; it is refused at once, naming the steps, the stiff mode and
    the frozen analysis (exact there: only blade DOFs). "At once" is checked by what runs, not by the clock
    (a wall-clock bound judges the machine's load): no periodic system is set up, no step is taken."""
    steps, seconds, rho = floquet.cost(blade)
    assert steps > 300_000 and rho > 1e6 and seconds > 3600
    calls = []

    def forbidden(name):
        def record(*args, **kwargs):
            calls.append(name)
            raise AssertionError(f"{name} called: the refusal came after integrating began")
        return record

    monkeypatch.setattr(floquet, "monodromy", forbidden("monodromy"))
    monkeypatch.setattr(floquet, "magnus6_step", forbidden("magnus6_step"))
    monkeypatch.setattr(floquet.PeriodicSystem, "from_system", forbidden("PeriodicSystem.from_system"))
    with pytest.raises(NotApplicable, match=rf"{steps:,} Magnus steps per revolution.*rad/s.*use frozen$"):
        analyse(blade, "floquet")
    assert calls == []


def test_budget_override_and_frozen_exact_for_the_blade(blade: LinearSystem) -> None:
    """budget_s on the blade reduced to its 4 lowest modes (1120 steps, ~0.06 s estimated): below the
    estimate NotApplicable (before the fit: no at_azimuth needed), above it the default's result, which is
    the frozen one (what the refusal above says); an explicit n_steps is estimated and checked too."""
    from h9.analysis.reduction import reduce

    red = reduce(blade, 4)
    steps, seconds, rho = floquet.cost(red)
    assert steps == floquet.steps_per_revolution(rho, 1.0 / 6.0) > 2 * floquet.N_SAMPLES and seconds < 1.0
    with pytest.raises(NotApplicable, match=f"{steps:,} Magnus steps per revolution"):
        floquet.analyse(replace(red, at_azimuth=None), budget_s=0.5 * seconds)
    default = floquet.analyse(red).eigenvalues
    np.testing.assert_array_equal(floquet.analyse(red, budget_s=2 * seconds).eigenvalues, default)
    np.testing.assert_allclose(default, analyse(red, "frozen").eigenvalues, rtol=1e-8)
    with pytest.raises(NotApplicable, match=r"10000000 Magnus steps \(n_steps\)"):
        floquet.analyse(red, n_steps=10**7)
    assert floquet.step_seconds(1964) > 1.0 > floquet.step_seconds(104)  # the full and the reduced H9
