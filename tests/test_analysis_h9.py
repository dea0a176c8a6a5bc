"""Exact analyses on the complete H9: MBC against Floquet at one speed, and MBC against frozen."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from h9 import config
from h9.analysis import analyse, floquet, mbc
from h9.analysis.periodic import PeriodicSystem
from h9.analysis.reduction import reduce
from h9.build import linear_system
from h9.linear import LinearSystem
from h9.modes import _one_per_pair

SPEED_HZ = 6.0


def _h9(method: str) -> LinearSystem:
    cfg = config.load(Path(__file__).resolve().parents[1] / "models" / "h9.toml")
    return linear_system(cfg, SPEED_HZ, method)


@pytest.fixture(scope="module", params=["fem", "mbs"])
def h9(request: pytest.FixtureRequest) -> LinearSystem:
    return _h9(request.param)


@pytest.mark.parametrize("method", ["fem", "mbs"])
def test_mbc_equals_floquet_on_the_reduced_h9(method: str) -> None:
    """Issue 4: on the H9 of either side (blades reduced to 6 hub-fixed complex modes each, the same
    periodic system for both analyses) every Floquet exponent, resolved into the fixed frame, equals an
    MBC eigenvalue to 1e-6 relative (measured with 1024 steps: FEM 6e-9, Exudyn 5e-9); a rigid-body
    mode below 0.1 rad/s is held to 1e-7 rad/s absolute instead."""
    red = reduce(_h9(method), 6)
    periodic = PeriodicSystem.from_system(red)
    lam, _ = _one_per_pair(*floquet.exponents(red, floquet.monodromy(periodic, n_steps=1024), "fixed"), red.M, red.K)
    ref = np.linalg.eigvals(mbc.mbc_system(red).state_matrix())
    ref = ref[ref.imag >= -1e-9]
    assert len(lam) == len(ref) == red.n_dof
    for x in lam:
        nearest = ref[np.argmin(np.abs(ref - x))]
        err = abs(nearest - x)
        assert err <= (1e-6 * abs(nearest) if abs(nearest) > 0.1 else 1e-7)


def test_exact_and_frozen_h9_differ_as_established(h9: LinearSystem) -> None:
    """docs/paper_readings.md: the frozen H9 has the unstable pair near 6.136 Hz (Table 8's 14/15, damping
    -0.0182); the exact (MBC) spectrum instead has a ground-resonance-like pair near 3.05 Hz with
    damping about -0.06 and no unstable mode near 6.1 Hz (growth > 0.01 1/s, modes above 0.2 Hz)."""
    def unstable(modes) -> list[tuple[float, float]]:  # free-body modes < 0.2 Hz: spurious damping
        return [(f, z) for f, z, lam in zip(modes.frequency_hz, modes.damping_ratio, modes.eigenvalues)
                if lam.real > 0.01 and f > 0.2]

    frozen = unstable(analyse(h9, "frozen", 40))
    exact = unstable(analyse(h9, "mbc", 40))
    assert [round(f, 1) for f, _ in frozen] == [6.1]
    assert frozen[0][1] == pytest.approx(-0.0182, abs=0.002)
    assert [round(f, 1) for f, _ in exact] == [3.1]
    assert exact[0][1] == pytest.approx(-0.06, abs=0.01)


def test_reactionless_modes_are_the_same_in_frozen_and_exact() -> None:
    """Reactionless blade modes (the identical pairs of Table 8: cyclic m >= 2 of five blades) exert no
    net force on the hub, so the exact analysis, shifted into the rotating frame, must give the frozen
    values for them (measured: within 1e-7); the collective and cyclic-1 modes are where the two differ."""
    system = _h9("fem")
    frozen = analyse(system, "frozen", 40).eigenvalues
    exact = analyse(system, "mbc", 60, frame="rotating").eigenvalues
    pairs = [frozen[i] for i in range(len(frozen) - 1)
             if abs(frozen[i + 1] - frozen[i]) < 1e-6 * abs(frozen[i]) and abs(frozen[i]) > 1.0]
    assert len(pairs) >= 6
    for lam in pairs:
        assert np.min(np.abs(exact - lam)) < 1e-6 * abs(lam)  # the eigen-solutions' accuracy (~1e-7)
    # not vacuous: some frozen modes have no exact counterpart within 0.1 %
    assert max(np.min(np.abs(exact - lam)) / abs(lam) for lam in frozen[10:40]) > 1e-3


def test_analyse_with_reduced_blades_returns_full_coordinate_shapes():
    """analyse(..., blade_modes=R) is the analysis of the reduced system, shapes mapped back (x = B y)."""
    system = linear_system(config.load("h9"), 6.0)
    reduced = reduce(system, 4)
    direct = analyse(reduced, "frozen", 20)
    modes = analyse(system, "frozen", 20, blade_modes=4)
    assert modes.shapes.shape == (system.n_dof, 20)
    assert np.array_equal(modes.eigenvalues, direct.eigenvalues) and modes.labels == direct.labels
    assert np.allclose(modes.shapes, reduced.meta["reduction_basis"] @ direct.shapes)
