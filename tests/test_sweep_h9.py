"""Sweeps with the exact analyses (MBC on the complete H9, Floquet on reduced blades) and reduced sweeps."""

from __future__ import annotations

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from h9 import build, config
from h9.analysis import analyse
from h9.analysis.errors import NotApplicable
from h9.sweep import campbell, points

SPEEDS = [5.0, 5.5, 6.0]
N_MODES = 20


def assert_rows_are_modes(rows: list[dict], ref) -> None:
    """Every row's frequency (1e-6 relative) and damping (1e-6) is that of the nearest mode of ``ref``."""
    for r in rows:
        j = int(np.argmin(abs(ref.frequency_hz - r["frequency_hz"]) + abs(ref.damping_ratio - r["damping_ratio"])))
        assert r["frequency_hz"] == pytest.approx(ref.frequency_hz[j], rel=1e-6, abs=1e-9)
        assert r["damping_ratio"] == pytest.approx(ref.damping_ratio[j], abs=1e-6)


@pytest.fixture(scope="module")
def mbc_fan():
    cfg = config.load("h9")
    return cfg, campbell(cfg, SPEEDS, analysis="mbc", n_modes=N_MODES, progress=False).cases[0]


def test_mbc_sweep_gives_tracks(mbc_fan):
    """Every requested speed has the lowest N_MODES modes on tracks, the track names are unique and
    the lowest N_MODES tracks run through every point (requested and refined)."""
    _, cf = mbc_fan
    rows = cf.rows()
    assert {r["speed_hz"] for r in rows} == set(SPEEDS)
    for s in SPEEDS:
        assert len([r for r in rows if r["speed_hz"] == s]) >= N_MODES
    names = cf.names()
    assert len(names) == len(set(names)) >= N_MODES
    assert np.all(np.isfinite(cf.values("frequency_hz")[:N_MODES]))


def test_mbc_sweep_rows_are_the_exact_modes(mbc_fan):
    """At 6 Hz the rows are the single-point multiblade modes (frequency, damping), among them the
    ground-resonance-like unstable pair near 3.05 Hz (damping -0.06) of the exact analysis."""
    cfg, cf = mbc_fan
    with threadpool_limits(1, user_api="blas"):
        ref = analyse(build.linear_system(cfg, 6.0), "mbc", N_MODES + 4)
    rows = [r for r in cf.rows() if r["speed_hz"] == 6.0]
    assert_rows_are_modes(rows, ref)
    unstable = [r for r in rows if r["damping_ratio"] < -0.01]
    assert unstable and all(abs(r["frequency_hz"] - 3.05) < 0.05 for r in unstable)


def test_floquet_sweep_of_the_reduced_h9_equals_mbc():
    """blade_modes=4: the Floquet sweep's rows at 5.75 and 6 Hz are the MBC modes of the same reduced
    H9 (1e-6), and the lowest tracks run through both speeds."""
    from h9.analysis.reduction import reduce

    cfg = config.load("h9")
    speeds = [5.75, 6.0]
    fan = campbell(cfg, speeds, analysis="floquet", n_modes=N_MODES, blade_modes=4, refine=0, progress=False).cases[0]
    for s in speeds:
        with threadpool_limits(1, user_api="blas"):
            ref = analyse(reduce(build.linear_system(cfg, s), 4), "mbc", N_MODES + 4)
        rows = [r for r in fan.rows() if r["speed_hz"] == s]
        assert len(rows) >= N_MODES
        assert_rows_are_modes([r for r in rows if r["frequency_hz"] > 0.1], ref)
    assert np.all(np.isfinite(fan.values("frequency_hz")[:10]))


def test_reduced_sweep_tracks_in_full_coordinates():
    """blade_modes: the reduction basis differs from speed to speed (real modes at rest, complex ones
    turning), so shapes are tracked in the full coordinates; on the single blade the reduced frozen
    fan equals the full one (the lowest modes are exact), with the same tracks and no flags."""
    cfg = config.load("blade_articulated")
    speeds = [0.0, 1.0, 2.0, 3.0]
    reduced = campbell(cfg, speeds, n_modes=3, blade_modes=3, progress=False).cases[0]
    full = campbell(cfg, speeds, n_modes=3, progress=False).cases[0]
    assert reduced.flagged() == [] and len(reduced.rows()) == len(full.rows())
    for a, b in zip(reduced.rows(), full.rows()):
        assert (a["speed_hz"], a["track"]) == (b["speed_hz"], b["track"])
        assert a["frequency_hz"] == pytest.approx(b["frequency_hz"], rel=1e-7, abs=1e-9)
        assert a["mac"] > 0.99
    with pytest.raises(NotApplicable, match="MBC"):
        campbell(cfg, speeds, analysis="mbc", blade_modes=3, progress=False)


def test_frozen_h9_sweep_is_reproducible_across_processes():
    """2.3-2.7 Hz, where the reactionless flap and lag pairs cross near 14 Hz: one process and two worker
    processes give the same tracks row for row (exact doubles get one basis; ARPACK a fixed start)."""
    cfg = config.load("h9")
    speeds = [2.3, 2.4, 2.5, 2.6, 2.7]
    one, two = (campbell(cfg, speeds, n_modes=45, jobs=jobs, progress=False).cases[0].rows() for jobs in (1, 2))
    assert len(one) >= 45 * len(speeds)
    assert one == two


def test_mbs_sweep_does_not_depend_on_processes_or_blas_threads():
    """The Exudyn side's speed polynomial is fitted single-threaded wherever it is fitted: a 2-process
    sweep (fit in the parent) run with 2-thread BLAS gives the rows of a 1-process sweep. The thread
    count moves the difference quotients by ~1e-8, which renamed tracks of the committed MBS fans."""
    cfg = config.load("h9")
    rows = {}
    with threadpool_limits(2, user_api="blas"):
        for jobs in (1, 2):
            points._POLYNOMIALS.clear()  # each run fits its own (the cache is per process)
            fan = campbell(cfg, [0.0, 0.5], method="mbs", n_modes=30, jobs=jobs, refine=0, progress=False)
            rows[jobs] = fan.cases[0].rows()
    assert rows[1] == rows[2]
