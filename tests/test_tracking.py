"""Mode tracking: crossings, veerings, refinement, flags, repeated eigenvalues; the single-blade fans."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from test_sweep_chain import F0, FLAP_SLOPE, L0, MODEL, T0, chain
from threadpoolctl import threadpool_limits

from h9 import build, config
from h9.analysis import analyse
from h9.linear import FAMILIES
from h9.modes import dominant_families, label_modes, mac
from h9.sweep import campbell, parse_speeds
from h9.sweep.fan import guard_modes, track_labels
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
    """``follow="shape"``: coupled flap and lag veer near 4.2 Hz; the 0.5 Hz step is refined there and
    nowhere else, and each track stays on its eigenvalue branch (the lowest track is the lowest mode
    at every speed)."""
    speeds = parse_speeds("0:8:0.5")
    fan = campbell(chain_cfg(pitch=30.0), speeds, builder=chain, n_modes=3, progress=False, refine=3,
                   follow="shape")
    cf = fan.cases[0]
    inserted = cf.speeds_hz[~cf.requested]
    assert len(inserted) > 0 and np.all((inserted > 3.5) & (inserted < 5.5)), inserted
    assert cf.flagged() == [] and cf.veerings() == []
    f = cf.values("frequency_hz")
    lowest = np.array([pt.modes.frequency_hz.min() for pt in cf.points])
    np.testing.assert_allclose(f[0], lowest, rtol=1e-12)
    assert np.all(np.diff(f, axis=0) > 0)  # branches never cross in a veering


def test_veering_hands_the_labels_over():
    """Default ``follow="label"``: the flap mode rises through the lag (4.2 Hz) and torsion (5.1 Hz)
    frequencies, elastically coupled to both. Its track stays flap through both veerings, exchanging
    branches once with the lag and once with the torsion track (recorded for both tracks, not
    flagged); every row's label is its track's name."""
    speeds = parse_speeds("0:8:0.5")
    cf = campbell(chain_cfg(pitch=30.0), speeds, builder=chain, n_modes=3, progress=False, refine=3).cases[0]
    assert cf.flagged() == []
    rows = cf.rows()
    assert rows and all(r["track"] == r["label"] for r in rows)
    veer = sorted(cf.veerings(), key=lambda v: (v[2], v[0]))
    assert [(a, b) for a, b, _ in veer] == [("1.F", "1.L"), ("1.L", "1.F"), ("1.F", "1.T"), ("1.T", "1.F")]
    assert 3.5 < veer[0][2] == veer[1][2] < veer[2][2] == veer[3][2] < 6.0
    f = by_name(cf)
    assert f["1.F"][0] < f["1.L"][0] < f["1.T"][0] and f["1.F"][-1] > f["1.T"][-1] > f["1.L"][-1]
    assert {r["veering"] for r in rows} == {"", "1.F", "1.L", "1.T"}


def test_fans_are_drawn_along_branches():
    """The label-keeping fan of the veering chain, drawn ``along="branch"``, is the continuous-branch
    (``follow="shape"``) fan: every row is one eigenvalue branch, the rows never cross, and a branch
    changes colour (family) at the veering instead of two tracks crossing."""
    speeds = parse_speeds("0:8:0.5")
    label, shape = (campbell(chain_cfg(pitch=30.0), speeds, builder=chain, n_modes=3, progress=False, refine=3,
                             follow=follow).cases[0] for follow in ("label", "shape"))
    np.testing.assert_array_equal(label.speeds_hz, shape.speeds_hz)
    drawn = label.drawn("frequency_hz")
    np.testing.assert_allclose(drawn, shape.values("frequency_hz"), rtol=1e-12)
    assert np.all(np.diff(drawn, axis=0) > 0)
    assert not np.all(np.diff(label.values("frequency_hz"), axis=0) > 0)  # the tracks do cross
    fams = label.families("branch")
    assert fams[0, 0] == "F" and fams[0, -1] == "L" and fams[2, 0] == "T" and fams[2, -1] == "F"
    np.testing.assert_array_equal(np.sort(label.tracks.branch_index(), axis=0), np.sort(label.tracks.index, axis=0))


@pytest.mark.parametrize("follow", ["label", "shape"])
def test_unresolved_step_is_flagged_not_swapped(follow):
    """Across the veering in one coarse step and no refinement, the assignment is flagged."""
    cf = campbell(chain_cfg(pitch=30.0), [3.0, 4.5], builder=chain, n_modes=3, progress=False,
                  refine=0, follow=follow).cases[0]
    assert {name for name, _ in cf.flagged()} == {"1.F", "1.L"}
    rows = cf.rows()
    assert {r["track"] for r in rows if r["flag"] == "ambiguous"} == {"1.F", "1.L"}


def test_eigenvalues_settle_a_mac_near_tie_only_when_far_apart():
    """Two distinct modes whose shapes look alike (mutual MAC 0.9: a MAC near-tie) are matched
    confidently when their eigenvalues are far apart compared with how far each moved; when the
    eigenvalues are close too, the step stays ambiguous."""
    from h9.sweep.tracking import match

    a = np.array([1.0, 0.0, 0.0])
    b = np.array([0.95, np.sqrt(1 - 0.95**2), 0.0])  # MAC(a, b) = 0.9
    ref = np.column_stack([a, b]).astype(complex)
    watch = np.array([True, True])
    for old, new, confident in (([1.0j, 2.0j], [1.01j, 2.01j], True), ([1.0j, 1.05j], [1.03j, 1.04j], False)):
        step = match(ref, ref.copy(), np.array(new), watch, 2, old_eigenvalues=np.array(old))
        assert list(step.new_of) == [0, 1]
        assert bool(step.confident.all()) is confident


def test_tracks_are_named_by_the_label_they_carry_most():
    """Two tracks that start with swapped labels (a degenerate start) are named by their majority; a
    track whose only label is taken by a better claim gets it with a suffix."""
    from h9.sweep.tracking import majority_names

    labels = [("1.F", "1.R", "2.R"), ("1.R", "1.F", "2.R"), ("1.R", "1.F", "2.R"), ("1.R", "1.F", "2.R")]
    index = np.array([[0, 0, 0, 0], [1, 1, 1, 1], [2, 2, 2, 2]])  # track t is mode t at every point
    assert majority_names(index, labels) == ["1.R", "1.F", "2.R"]
    ended = np.array([[0, 0, -1, -1], [-1, -1, 0, 0]])  # two tracks, both only ever "1.F"
    assert majority_names(ended, [("1.F",), ("1.F",), ("1.F",), ("1.F",)]) == ["1.F", "1.F#2"]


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


# ------------------------------------------------------------------------------------ labelling


def test_count_conserving_labels_resolve_double_counted_veering_pairs():
    """Two mixed modes that both lean to torsion (a veering pair of lag and torsion): the paper's
    labelling counts them 1.T, 2.T (and shifts the next lag and torsion ordinals); the conserving one
    gives one lag and one torsion mode, the one with the larger lag share lag. Pure modes and a clean
    55/45 - 45/55 pair are left alone."""
    energy = np.array([[0.93, 0.07, 0.0], [0.11, 0.41, 0.48], [0.13, 0.38, 0.49], [0.0, 0.95, 0.05],
                       [0.0, 0.02, 0.98], [0.55, 0.45, 0.0], [0.45, 0.55, 0.0]])
    energy = np.pad(energy, ((0, 0), (0, len(FAMILIES) - 3)))
    lam = 1j * np.array([10.0, 47.7, 48.6, 92.5, 144.1, 200.0, 204.0])
    assert label_modes(lam, energy) == ("1.F", "1.T", "2.T", "1.L", "3.T", "2.F", "2.L")
    assert label_modes(lam, energy, conserve=True) == ("1.F", "1.L", "1.T", "2.L", "2.T", "2.F", "3.L")
    assert [FAMILIES[k] for k in dominant_families(lam, energy)] == list("FTTLTFL")


def test_table4_paper_labels_and_conserved_labels():
    """Table 4 (6 Hz, alpha0 = 30 deg) is the paper's labelling: its 47.7/48.6 Hz pair (48/41 and
    49/38 % torsion/lag) are both torsion, so the fourth lag mode is 3.L and the second torsion mode
    3.T. Conserving the counts names the same modes as the fan's tracks do: 3.L, 1.T, 4.L, 2.T."""
    modes = analyse(build.linear_system(config.load(MODEL), 6.0), "frozen", 16)
    f = modes.frequency_hz
    pick = [int(np.argmin(abs(f - x))) for x in (47.72, 48.56, 92.48, 144.12)]
    assert [modes.labels[j] for j in pick] == ["1.T", "2.T", "3.L", "3.T"]
    conserved = label_modes(modes.eigenvalues, modes.family_energy, conserve=True)
    assert [conserved[j] for j in pick] == ["3.L", "1.T", "4.L", "2.T"]


# ------------------------------------------------------------------------------------ single blade

FAN_SPEEDS = parse_speeds("0:8:0.1")
N_MODES = 16  # up to about 150 Hz
DIRECT_EVERY = 10
"""The rows are checked against a direct single-point analysis (no speed shortcut) at every tenth
speed and at both ends of every veering step (a direct build costs as much as the whole fan's point)."""


@pytest.fixture(scope="module", params=[0.0, 15.0, 30.0], ids=lambda a: f"alpha0={a:g}")
def blade_fan(request):
    cfg = config.load(MODEL).replace(**{"rotor.delta3_deg": -30.0, "rotor.pitch_deg": request.param})
    return cfg, campbell(cfg, FAN_SPEEDS, n_modes=N_MODES, progress=False).cases[0]


def test_single_blade_tracks_keep_one_label(blade_fan):
    """0-8 Hz at 0.1 Hz, delta3 = -30 deg: every track's mode carries the track's name as its
    count-conserving single-point label at every speed, through the crossings and veerings; nothing
    is flagged, nothing needed refinement, and the tracks below 100 Hz span 0-8 Hz without a gap."""
    _, cf = blade_fan
    assert cf.flagged() == []
    assert len(cf.points) == len(FAN_SPEEDS)
    labels = [track_labels(pt) for pt in cf.points]
    for t in cf.shown():
        name = cf.tracks.names[t]
        got = {labels[p][j] for p, j in enumerate(cf.tracks.index[t]) if j >= 0}
        assert got == {name}, (name, got)
    low = [n for n, f in by_name(cf).items() if np.nanmax(f) < 100.0]
    assert len(low) >= 10
    for name in low:
        assert not np.isnan(by_name(cf)[name]).any(), name


def test_single_blade_rows_are_the_single_point_modes(blade_fan):
    """Every checked campbell row is a mode of the direct single-point analysis at that speed
    (``h9.build`` + ``analyse``, as ``h9 modes``): same frequency, damping and label, and the track's
    name is that analysis's count-conserving label.

    Frequency tolerance 1e-6: perturbing K by 1e-16 (round-off) moves the low hinge modes by up to
    4e-8 relative in the single-point solution itself (K spans 1e12 down to the hinge terms).
    """
    cfg, cf = blade_fan
    rows = cf.rows()
    veer = {round(s, 9) for _, _, s in cf.veerings()}
    check = [s for k, s in enumerate(FAN_SPEEDS) if k % DIRECT_EVERY == 0 or round(s, 9) in veer
             or round(s + 0.1, 9) in veer]
    with threadpool_limits(1, user_api="blas"):
        for speed in check:
            ref = analyse(build.linear_system(cfg, float(speed)), "frozen", N_MODES + guard_modes(N_MODES))
            conserved = label_modes(ref.eigenvalues, ref.family_energy, conserve=True)
            at = [r for r in rows if r["speed_hz"] == speed]
            assert len(at) >= N_MODES
            for r in at:
                j = int(np.argmin(abs(ref.frequency_hz - r["frequency_hz"])))
                assert r["frequency_hz"] == pytest.approx(ref.frequency_hz[j], rel=1e-6, abs=1e-9), (speed, r)
                if ref.frequency_hz[j] == 0.0:  # the zero-speed flap and lag hinge modes: a double zero
                    continue
                assert r["label"] == ref.labels[j] and r["track"] == conserved[j], (speed, r)
                assert abs(r["damping_ratio"] - ref.damping_ratio[j]) < 1e-8


def test_single_blade_veerings_are_hand_overs(blade_fan):
    """Every recorded veering is an exchange of two tracks of different families between two MAC
    branches within 15% in frequency: each track's new mode continues the partner's previous branch.
    The flap-lag veering of the brief (2.L / 3.F near 2.3 Hz) is one of them for alpha0 = 15, 30."""
    cfg, cf = blade_fan
    names, idx = cf.tracks.names, cf.tracks.index
    veer = cf.veerings()
    assert veer
    pairs = {(a, b, s) for a, b, s in veer}
    for a, b, s in veer:
        assert (b, a, s) in pairs
        assert a.split(".")[1] != b.split(".")[1]
        p = int(np.flatnonzero(np.isclose(cf.speeds_hz, s))[0])
        ta, tb = names.index(a), names.index(b)
        lam0, lam1 = cf.points[p - 1].modes.eigenvalues, cf.points[p].modes.eigenvalues
        assert abs(lam1[idx[ta, p]]) / abs(lam1[idx[tb, p]]) == pytest.approx(1.0, rel=0.15)
        step = mac(cf.points[p - 1].modes.shapes[:, [idx[ta, p - 1], idx[tb, p - 1]]],
                   cf.points[p].modes.shapes[:, [idx[ta, p], idx[tb, p]]])
        assert step[1, 0] > step[0, 0] and step[0, 1] > step[1, 1], (a, b, s, step)
        assert abs(lam0[idx[tb, p - 1]]) > 0
    if cfg.rotor.pitch_deg > 0:
        assert any({a, b} == {"2.L", "3.F"} and 2.0 < s < 2.6 for a, b, s in veer)


PAPER_LABEL_GAP = {
    15.0: "paper labelling at 3.3 and 4.1 Hz: a veering pair both leans to one family (0.44/0.47 and "
          "0.45/0.45 F/T): 8 of 1377 rows carry a shifted ordinal",
    30.0: "paper labelling (as Table 4 at 6 Hz) at 3.3-3.6, 3.9, 4.0, 6.0, 7.5 and 7.6 Hz: veering pairs both lean "
          "to one family: 29 of 1377 rows carry a shifted ordinal",
}


@pytest.mark.parametrize("rule", ["paper", "conserved"])
def test_single_blade_rows_carry_their_tracks_label(blade_fan, rule, request):
    """The issue's literal criterion: every row's single-point label (``h9 modes --labels RULE``) is
    its track's name, so no track changes label from 0 to 8 Hz. With the conserved rule it holds at
    every alpha0. With the paper's rule (the default, which Table 4 fixes) it holds at alpha0 = 0; at
    15 and 30 deg the paper's labelling double-counts one family of some veering pairs (as Table 4
    does at 6 Hz): strict xfail naming the gap."""
    cfg, cf = blade_fan
    if rule == "paper" and cfg.rotor.pitch_deg in PAPER_LABEL_GAP:
        request.applymarker(pytest.mark.xfail(strict=True, reason=PAPER_LABEL_GAP[cfg.rotor.pitch_deg]))
    rows = dataclasses.replace(cf, label_rule=rule).rows()
    assert len(rows) >= N_MODES * len(FAN_SPEEDS)
    wrong = [(r["speed_hz"], r["track"], r["label"]) for r in rows if r["track"] != r["label"]]
    assert wrong == []


def test_single_blade_flap_hinge_mode_follows_one_per_rev(blade_fan):
    """A tracked physical branch: the rigid flap-hinge mode 1.F starts in the zero-speed cluster and
    stays just above 1/rev (hinge offset 0.25 m of 8 m: about 1.02/rev)."""
    _, cf = blade_fan
    f = by_name(cf)["1.F"]
    assert f[0] == 0.0
    ratio = f[10:] / cf.speeds_hz[10:]
    assert np.all((ratio > 1.0) & (ratio < 1.06)), ratio


def test_single_blade_branches_do_not_cross_at_veerings(blade_fan):
    """Drawn along branches, the two modes of every recorded veering keep their frequency order across
    the hand-over step (the curves approach and part; only the tracks' labels change sides)."""
    _, cf = blade_fan
    branch = cf.tracks.branch_index()
    f = [pt.modes.frequency_hz for pt in cf.points]
    checked = 0
    for a, b, s in cf.veerings():
        p = int(np.flatnonzero(np.isclose(cf.speeds_hz, s))[0])
        ja, jb = (cf.tracks.index[cf.tracks.names.index(n), p - 1] for n in (a, b))
        ra, rb = (int(np.flatnonzero(branch[:, p - 1] == j)[0]) for j in (ja, jb))
        before = f[p - 1][branch[ra, p - 1]] - f[p - 1][branch[rb, p - 1]]
        after = f[p][branch[ra, p]] - f[p][branch[rb, p]]
        assert before * after > 0, (a, b, s)
        checked += 1
    assert checked >= 2


def test_equal_shares_give_the_first_family_whatever_the_round_off():
    """The cos/sin members of a 50/50 flap/lag pair have equal shares; round-off of 1e-8 must not give
    them different families (SHARE_DIGITS)."""
    from h9.modes import largest_share

    energy = np.array([[0.5 + 3e-9, 0.5 - 3e-9, 0.0], [0.5 - 3e-9, 0.5 + 3e-9, 0.0], [0.3, 0.7, 0.0]])
    assert list(largest_share(energy)) == [0, 0, 1]


def test_handover_prefers_a_branch_of_the_tracks_multiblade_class():
    """Two lag tracks displaced onto flap branches take the lag branches of their own class, although
    the collective one is nearer in frequency (CLASS_PENALTY); a pair of equal eigenvalues no longer
    leaves that choice to round-off."""
    from h9.sweep.tracking import handover

    labels = ["5.L reactionless", "1.L collective", "9.F reactionless", "10.F collective"]
    new_labels = ["9.F reactionless", "10.F collective", "5.L reactionless", "1.L collective"]
    eigenvalues = 1j * np.array([91.45, 91.44, 88.0, 89.5])  # by frequency alone: 5.L -> 89.5 (collective)
    branch = np.array([0, 1, 2, 3])  # every track's MAC branch has the other family
    out = handover(labels, branch, new_labels, eigenvalues)
    assert list(out) == [2, 3, 0, 1]
