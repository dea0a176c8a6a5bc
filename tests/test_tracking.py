"""Mode tracking: crossings, veerings, refinement, flags, repeated eigenvalues; the single-blade fans."""

from __future__ import annotations

import numpy as np
import pytest
from test_sweep_chain import F0, FLAP_SLOPE, L0, MODEL, T0, chain
from threadpoolctl import threadpool_limits

from h9 import build, config
from h9.analysis import analyse
from h9.sweep import campbell, parse_speeds
from h9.sweep.tracking import clusters, track


def chain_cfg(pitch: float = 0.0, delta3: float = 0.0, n_blades: int = 1) -> config.ModelConfig:
    return config.load(MODEL).replace(**{"rotor.pitch_deg": pitch, "rotor.delta3_deg": delta3,
                                         "rotor.n_blades": n_blades})


def by_name(cf):
    return dict(zip(cf.names(), cf.values("frequency_hz")))


def test_uncoupled_modes_keep_their_track_through_crossings():
    """Flap rises through the lag (n = 4.17 Hz) and torsion (5.14 Hz) lines: tracks cross, not swap."""
    speeds = parse_speeds("0:8:0.5")
    cf = campbell(chain_cfg(), speeds, builder=chain, n_modes=3, progress=False).cases[0]
    f = by_name(cf)
    assert set(f) == {"1.F", "1.L", "1.T"}
    flap = np.sqrt(F0**2 + (FLAP_SLOPE * cf.speeds_hz) ** 2)
    np.testing.assert_allclose(f["1.F"], flap, rtol=1e-10)
    np.testing.assert_allclose(f["1.L"], L0, rtol=1e-10)
    np.testing.assert_allclose(f["1.T"], T0, rtol=1e-10)
    assert cf.flagged() == []


def test_veering_is_refined_and_followed_continuously():
    """Coupled flap and lag veer near 4.2 Hz: the 0.5 Hz step is refined there and nowhere else, and
    each track stays on its eigenvalue branch (the lowest track is the lowest mode at every speed)."""
    speeds = parse_speeds("0:8:0.5")
    fan = campbell(chain_cfg(pitch=30.0), speeds, builder=chain, n_modes=3, progress=False, refine=3)
    cf = fan.cases[0]
    inserted = cf.speeds_hz[~cf.requested]
    assert len(inserted) > 0 and np.all((inserted > 3.5) & (inserted < 5.5)), inserted
    assert cf.flagged() == []
    f = cf.values("frequency_hz")
    lowest = np.array([pt.modes.frequency_hz.min() for pt in cf.points])
    np.testing.assert_allclose(f[0], lowest, rtol=1e-12)
    assert np.all(np.diff(f, axis=0) > 0)  # branches never cross in a veering


def test_unresolved_step_is_flagged_not_swapped():
    """Across the veering in one coarse step and no refinement, the assignment is flagged."""
    cf = campbell(chain_cfg(pitch=30.0), [3.0, 4.5], builder=chain, n_modes=3, progress=False,
                  refine=0).cases[0]
    assert {name for name, _ in cf.flagged()} == {"1.F", "1.L"}
    rows = cf.rows()
    assert {r["track"] for r in rows if r["flag"] == "ambiguous"} == {"1.F", "1.L"}


def test_identical_blades_are_matched_as_subspaces():
    """Three identical blades: every eigenvalue is triple, the solver's basis inside it is arbitrary.
    Subspace matching keeps each triple of tracks together and confident through the veering."""
    speeds = parse_speeds("0:8:0.5")
    cf = campbell(chain_cfg(pitch=30.0, delta3=-30.0, n_blades=3), speeds, builder=chain, n_modes=9,
                  progress=False).cases[0]
    assert len(cf.names()) == 9
    assert cf.flagged() == []
    f = cf.values("frequency_hz")
    order = np.argsort(f[:, 1])
    for k in range(3):
        triple = f[order[3 * k: 3 * k + 3]]
        np.testing.assert_allclose(triple, np.broadcast_to(triple[0], triple.shape), rtol=1e-9)
    ids = clusters(cf.points[3].modes.eigenvalues)
    assert len(np.unique(ids)) == 3


def test_track_rejects_unknown_follow_mode():
    with pytest.raises(ValueError, match="follow"):
        track([np.ones(1)], [np.ones((1, 1))], [("1.F",)], np.zeros(1), 1, follow="colour")


# ------------------------------------------------------------------------------------ single blade

FINE = parse_speeds("0:8:0.1")
COARSE = parse_speeds("0:8:0.2")
N_MODES = 16  # up to about 150 Hz


@pytest.fixture(scope="module", params=[0.0, 15.0, 30.0], ids=lambda a: f"alpha0={a:g}")
def blade_fans(request):
    cfg = config.load(MODEL).replace(**{"rotor.delta3_deg": -30.0, "rotor.pitch_deg": request.param})
    fine = campbell(cfg, FINE, n_modes=N_MODES, progress=False).cases[0]
    coarse = campbell(cfg, COARSE, n_modes=N_MODES, progress=False).cases[0]
    return cfg, fine, coarse


def test_single_blade_rows_are_the_single_point_modes(blade_fans):
    """Every campbell row (0-8 Hz, delta3 = -30 deg) is a mode of the single-point analysis at that
    speed with the same label, frequency and damping (the coarse sweep uses the speed shortcut).

    Frequency tolerance 1e-6: perturbing K by 1e-16 (round-off) moves the low hinge modes by up to
    4e-8 relative in the single-point solution itself (K spans 1e12 down to the hinge terms).
    """
    cfg, _, coarse = blade_fans
    rows = coarse.rows()
    with threadpool_limits(1, user_api="blas"):
        for speed in COARSE:
            ref = analyse(build.linear_system(cfg, float(speed)), "frozen", N_MODES + 4)
            at = [r for r in rows if r["speed_hz"] == speed]
            assert len(at) >= N_MODES
            for r in at:
                same = np.flatnonzero(np.isclose(ref.frequency_hz, r["frequency_hz"], rtol=1e-6, atol=1e-9))
                assert r["label"] in [ref.labels[j] for j in same], (speed, r)
                j = same[[ref.labels[j] for j in same].index(r["label"])]
                assert abs(r["damping_ratio"] - ref.damping_ratio[j]) < 1e-8


def test_single_blade_tracks_do_not_swap(blade_fans):
    """No track swaps between 0 and 8 Hz: the 0.2 Hz fan's tracks are the 0.1 Hz fan's tracks at
    every common speed (same name, same frequency), and nothing is flagged in either."""
    _, fine, coarse = blade_fans
    assert fine.flagged() == [] and coarse.flagged() == []
    ff, fc = by_name(fine), by_name(coarse)
    common = np.isin(np.round(fine.speeds_hz, 9), np.round(coarse.speeds_hz[coarse.requested], 9))
    cc = np.isin(np.round(coarse.speeds_hz, 9), np.round(fine.speeds_hz, 9))
    for name in fc:
        if np.nanmax(fc[name]) < 200.0 and name in ff:
            np.testing.assert_allclose(fc[name][cc], ff[name][common], rtol=1e-8, err_msg=name)
    low = [n for n in fc if np.nanmax(fc[n]) < 100.0]
    assert len(low) >= 10 and all(n in ff for n in low)


def test_single_blade_flap_hinge_mode_follows_one_per_rev(blade_fans):
    """A tracked physical branch: the rigid flap-hinge mode 1.F starts in the zero-speed cluster and
    stays just above 1/rev (hinge offset 0.25 m of 8 m: about 1.02/rev)."""
    _, fine, _ = blade_fans
    f = by_name(fine)["1.F"]
    assert f[0] == 0.0
    ratio = f[10:] / fine.speeds_hz[10:]
    assert np.all((ratio > 1.0) & (ratio < 1.06)), ratio


def test_label_following_keeps_labels_and_flags_the_character_exchange():
    """``follow="label"``: every row's label is its track's name; across the flap-lag veering the
    labelled mode is not the MAC continuation, and that step is flagged instead of hidden."""
    speeds = parse_speeds("0:8:0.5")
    cf = campbell(chain_cfg(pitch=30.0), speeds, builder=chain, n_modes=3, progress=False, refine=2,
                  follow="label").cases[0]
    rows = cf.rows()
    assert rows and all(r["track"] == r["label"] for r in rows)
    flagged = {s for _, s in cf.flagged()}
    assert flagged and all(3.5 < s < 5.5 for s in flagged), flagged
