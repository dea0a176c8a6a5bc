"""Multi-case fans: file names per case, the overlay, the unstable bands (bands.csv) and ``h9 plot``."""

from __future__ import annotations

import csv
import math

import pytest

from h9.cli import main
from h9.sweep import bands
from h9.sweep.cases import Case, case_slugs, grid


def test_case_slugs_say_the_case_in_safe_characters():
    cases = grid({"rotor.delta3_deg": [-30.0, -15, 0], "rotor.pitch_deg": [1e6]})
    assert case_slugs(cases) == ["delta3_deg_-30_pitch_deg_1e06", "delta3_deg_-15_pitch_deg_1e06",
                                 "delta3_deg_0_pitch_deg_1e06"]
    named = [Case("alpha0 = 15 (°)"), Case("a", {"x.k": 1}), Case("b", {"y.k": 1}), Case("c", {"s": "a/b c"})]
    assert case_slugs(named) == ["alpha0_15", "k_1_2", "k_1_3", "s_a_b_c"]


def _row(case: str, track: str, speed: float, f: float, z: float) -> dict:
    return {"case": case, "track": track, "speed_hz": str(speed), "frequency_hz": str(f), "damping_ratio": str(z)}


def test_bands_are_runs_of_unstable_requested_speeds_with_the_peak_growth():
    z = {0: 0.01, 1: -0.02, 2: -0.05, 3: -0.0005, 4: -0.03, 5: -0.03}  # 3: above -UNSTABLE_TOL, breaks the run
    rows = [_row("a", "4.F", s, 5.0, z[s]) for s in range(6)]
    rows += [_row("a", "1.R", s, 0.05, -0.5) for s in range(6)]  # free-body modes below DAMPING_FMIN_HZ
    rows += [_row("b", "1.L", s, 2.0, -0.01) for s in (0, 1, 3)]  # not shown at 2: two bands
    rows += [_row("b", "2.L", s, 3.0, 0.01) for s in range(4)]
    found = bands.bands(rows)
    growth = 0.05 * 2 * math.pi * 5.0 / math.sqrt(1 - 0.05**2)  # -zeta |lambda|
    assert found[0] == bands.Band("a", "4.F", 1.0, 2.0, pytest.approx(growth, rel=1e-14), 2.0, 5.0)
    assert [(b.case, b.track, b.start_hz, b.end_hz) for b in found] == [
        ("a", "4.F", 1.0, 2.0), ("a", "4.F", 4.0, 5.0), ("b", "1.L", 0.0, 1.0), ("b", "1.L", 3.0, 3.0)]
    text = bands.summary(found, ["a", "b", "c"])
    assert "c  stable" in text and text.count("peak growth") == 4


def _files(path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(path.glob("*.png"))}


def test_ground_resonance_fan_names_cases_overlays_them_reports_bands_and_replots(tmp_path, capsys):
    """The exact (MBC) ground-resonance model is unstable near 2-3 Hz and 4-6 Hz (results/stability:
    12-20 and 25-38 rad/s); ``h9 plot`` redraws the same pixels without the sweep."""
    out = tmp_path / "fan"
    assert main(["campbell", "ground_resonance", "--analysis", "mbc", "--speeds", "1:6.5:0.5", "--set",
                 "rigid_blade.lag_damping_nms_rad=3000,1000", "--out", str(out), "--quiet", "--no-cache"]) == 0
    std = capsys.readouterr()
    stems = ["lag_damping_nms_rad_3000", "lag_damping_nms_rad_1000", "overlay"]
    pngs = [f"fan_{s}_{w}.png" for s in stems for w in ("frequency", "damping")]
    assert sorted(_files(out)) == sorted(pngs)
    assert std.out.split() == [str(out / n) for n in ("campbell.csv", "campbell.json", "fan_lines.csv", *pngs,
                                                      "bands.csv")]
    with (out / "bands.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == bands.COLUMNS
    for case in ("rigid_blade.lag_damping_nms_rad=3000", "rigid_blade.lag_damping_nms_rad=1000"):
        mine = [(float(r["start_hz"]), float(r["end_hz"])) for r in rows if r["case"] == case]
        assert mine == [(2.0, 3.0), (4.5, 5.5)]
        assert all(float(r["peak_growth_per_s"]) > 0.3 for r in rows)
    assert "unstable speed bands" in std.err and "peak growth" in std.err
    drawn = _files(out)
    for p in out.glob("*.png"):
        p.unlink()
    assert main(["plot", str(out)]) == 0
    assert capsys.readouterr().out.split() == [str(out / n) for n in (*pngs, "bands.csv")]
    assert _files(out) == drawn  # the same pixels as the sweep drew
    assert main(["plot", str(out), "--fmax", "5", "--operating-speed", "3"]) == 0
    assert _files(out).keys() == drawn.keys() and _files(out) != drawn


def test_single_case_keeps_the_plain_names_and_plot_refuses_other_directories(tmp_path, capsys):
    assert main(["campbell", "ground_resonance", "--analysis", "mbc", "--speeds", "5:6:1", "--out", str(tmp_path),
                 "--quiet", "--no-cache"]) == 0
    assert sorted(_files(tmp_path)) == ["fan_damping.png", "fan_frequency.png"]
    assert "  base  2.U " in capsys.readouterr().err  # the support mode in the 4-6 Hz band
    (tmp_path / "fan_lines.csv").unlink()
    for where, missing in ((tmp_path, "fan_lines.csv"), (tmp_path / "nothing", "campbell.json")):
        assert main(["plot", str(where)]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"h9: error: {where}: no {missing}") and err.count("\n") == 1
