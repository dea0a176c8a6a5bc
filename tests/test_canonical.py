"""Machine-independent modes and fans: canonical bases of degenerate eigenspaces (h9/canonical.py).

A relative perturbation of 1e-13 of every entry of M, D, K stands for another CPU or BLAS (round-off
is about 1e-16; 1e-13 is a thousand times more)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from h9 import canonical, config
from h9.analysis import analyse
from h9.build import linear_system
from h9.linear import LinearSystem, perturbation_rtol
from h9.modes import mac, solve
from h9.sweep import campbell, parse_speeds

ROOT = Path(__file__).resolve().parents[1]
DELTA = 1e-13


def perturbed(system: LinearSystem, delta: float = DELTA, seed: int = 1) -> LinearSystem:
    """``system`` with every entry of M (symmetrically), D and K scaled by 1 + delta r, r in [-1, 1]."""
    rng = np.random.default_rng([seed, round(system.omega_rad_s * 1e6)])

    def scaled(a: np.ndarray, symmetric: bool) -> np.ndarray:
        r = rng.uniform(-1.0, 1.0, a.shape)
        return a * (1.0 + delta * (0.5 * (r + r.T) if symmetric else r))

    return system.with_matrices(scaled(system.M, True), scaled(system.D, False), scaled(system.K, False))


def perturbed_fem(cfg: config.ModelConfig, speed_hz: float) -> LinearSystem:
    """A picklable builder: the FEM side, perturbed."""
    return perturbed(linear_system(cfg, speed_hz, method="fem"))


def column_mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.diag(mac(a, b))


def test_zero_modes_of_the_h9_at_rest_are_its_hinges_in_multiblade_components():
    """At rest the H9's ten free hinges (5 flap, 5 lag) are zero modes: labelled 1.F ... 5.F, 1.L ...
    5.L, each flap and lag set in the order collective, cos 1, sin 1, cos 2, sin 2 (checked on blade
    1: collective and cosine components move it, sine components at azimuth 0 do not, to 1e-3 of the
    largest component: the free-hinge space mixes with the free-body modes at 1e-5 under 1e-13), and the same
    shapes (MAC > 1 - 1e-6) from perturbed matrices, although the solver then returns other vectors."""
    system = linear_system(config.load("h9"), 0.0)
    md, pert = solve(system, 20), solve(perturbed(system), 20)
    assert np.all(md.eigenvalues[:10] == 0) and md.frequency_hz[10] > 0.005
    assert md.labels[:10] == ("1.F", "2.F", "3.F", "4.F", "5.F", "1.L", "2.L", "3.L", "4.L", "5.L")
    assert pert.labels[:10] == md.labels[:10]
    assert np.all(column_mac(md.shapes[:, :10], pert.shapes[:, :10]) > 1 - 1e-6)
    for hinge, modes in (("b1.flap_hinge", range(5)), ("b1.lag_hinge", range(5, 10))):
        i = system.index(hinge)
        moves = [abs(md.shapes[i, k]) > 1e-3 * np.max(np.abs(md.shapes[:, k])) for k in modes]
        assert moves == [True, True, False, True, False]


def test_a_slow_physical_mode_is_not_taken_for_a_zero_mode():
    """The exact (MBC) H9 at 6 Hz has a gyroscopic free-body mode at 4.0e-3 rad/s (0.63 mHz), below
    the splitting of a double zero under round-off: it is kept with its frequency."""
    modes = analyse(linear_system(config.load("h9"), 6.0), "mbc", 4)
    assert modes.eigenvalues[0] != 0
    assert abs(modes.eigenvalues[0]) == pytest.approx(3.98e-3, rel=0.01)


def test_cluster_members_get_one_eigenvalue_and_the_cut_keeps_clusters_whole():
    """The reactionless pairs of the H9 at 6 Hz are exact doubles: both members carry one eigenvalue,
    and asking for a number of modes that ends inside a pair returns the whole pair."""
    system = linear_system(config.load("h9"), 6.0)
    md = solve(system, 40)
    pairs = [i for i in range(len(md) - 1) if md.eigenvalues[i + 1] == md.eigenvalues[i] and md.frequency_hz[i] > 1]
    assert len(pairs) >= 5
    i = pairs[0]
    assert len(solve(system, i + 1)) == i + 2


def test_normalise_breaks_ties_by_the_first_dof():
    """Equally large components (a sine multiblade component has two) give the first of them +1."""
    v = np.array([[0.2], [-0.95], [0.95], [0.1]])
    out = canonical.normalise(v * np.exp(0.7j))
    np.testing.assert_allclose(out[:, 0], [-0.2 / 0.95, 1.0, -1.0, -0.1 / 0.95], atol=1e-15)


def rows_by_key(fan) -> dict[tuple[float, str], dict]:
    return {(r["speed_hz"], r["track"]): r for cf in fan.cases for r in cf.rows()}


@pytest.mark.slow
def test_h9_fan_from_perturbed_matrices_has_the_same_rows_tracks_and_labels():
    """Issue 12: the H9 fan 0-8 Hz at 0.5 Hz (60 modes) from matrices perturbed by 1e-13 has the same
    rows, tracks and labels, and the same frequencies within 1e-7 (relative) from about 1 Hz up.

    The low modes themselves move more than that, in proportion to the perturbation (a physical
    sensitivity, not round-off of the analysis): measured 1.9e-7 at 0.52 Hz (the cyclic flap-hinge
    mode at 0.5 Hz; 1.9e-8 for delta = 1e-14), 2.4e-5 for the free-body modes at 0.01 Hz. Both fit a
    change of lambda^2 of about delta omega_s^2 with omega_s = 1e4 rad/s, the stiffest modes' scale
    (4e-6 and 2e-7 rad^2/s^2 measured); over nine perturbation seeds the largest was 1.3 times that
    (the 3.L collective mode at 0.59-1.1 Hz). A frequency is held to three times the estimate,
    relative 3 delta omega_s^2 / (2 (2 pi f)^2), where that is larger than 1e-7 (below 1.9 Hz for
    delta = 1e-13)."""
    cfg = config.load("h9")
    speeds = parse_speeds("0:8:0.5")
    base = rows_by_key(campbell(cfg, speeds, n_modes=60, jobs=2, progress=False))
    pert = rows_by_key(campbell(cfg, speeds, n_modes=60, jobs=2, progress=False, builder=perturbed_fem))
    assert base.keys() == pert.keys()
    assert [r["label"] for r in base.values()] == [pert[k]["label"] for k in base]
    delta = DELTA + 2 * perturbation_rtol()  # the test switch perturbs both fans on top
    for key, row in base.items():
        f, g = row["frequency_hz"], pert[key]["frequency_hz"]
        if f > 0:
            assert g == pytest.approx(f, rel=max(1e-7, 3 * delta * 1e8 / (2 * (2 * np.pi * f) ** 2))), key


@pytest.mark.slow
def test_the_main_job_reproduces_the_committed_fan():
    """Issue 12: the README's main job (FEM H9, 0-8 Hz at 0.1 Hz, 60 modes) gives the committed
    results/fan/campbell.csv: the same rows and labels, frequencies within 1e-6 above 0.5 Hz. Not
    under the round-off switch: it compares with a file computed without it (the perturbed-fan test
    above is the switch's check)."""
    if perturbation_rtol():
        pytest.skip("compares with the unperturbed committed fan; see the perturbed-fan test")
    with (ROOT / "results" / "fan" / "campbell.csv").open() as fh:
        committed = {(float(r["speed_hz"]), r["track"]): r for r in csv.DictReader(fh)}
    fan = campbell(config.load(ROOT / "models" / "h9.toml"), parse_speeds("0:8:0.1"), n_modes=60, jobs=2,
                   progress=False)
    rows = rows_by_key(fan)
    assert rows.keys() == committed.keys()
    for key, row in rows.items():
        assert row["label"] == committed[key]["label"], key
        f = float(committed[key]["frequency_hz"])
        if f > 0.5:
            assert row["frequency_hz"] == pytest.approx(f, rel=1e-6), key
