"""``h9 campbell`` and ``h9 mode-shape`` on the command line."""

from __future__ import annotations

import csv
import functools
import io
import json
import re
from importlib import resources

import pytest

from h9.cli import main
from h9.sweep import executors
from h9.sweep.executors import LineProgress


def test_campbell_cli_writes_outputs_and_resumes(tmp_path, capsys):
    args = ["campbell", "blade_articulated", "--speeds", "0:2:1", "--set", "rotor.pitch_deg=0,15",
            "--n", "6", "--out", str(tmp_path), "--quiet"]
    assert main(args) == 0
    err = capsys.readouterr().err
    assert "6 points computed, 0 from the cache" in err
    rows = list(csv.DictReader((tmp_path / "campbell.csv").open()))
    assert {r["case"] for r in rows} == {"rotor.pitch_deg=0", "rotor.pitch_deg=15"}
    assert len(rows) == 2 * 3 * 6
    for name in ("fan_pitch_deg_0_frequency.png", "fan_pitch_deg_15_damping.png", "fan_overlay_damping.png"):
        assert (tmp_path / name).is_file()
    meta = json.loads((tmp_path / "campbell.json").read_text())
    assert meta["model_file"].endswith("h9/models/blade_articulated.toml")  # relative below the working directory
    assert main(args) == 0
    assert "0 points computed, 6 from the cache" in capsys.readouterr().err


def test_campbell_json_names_the_model_file_portably(tmp_path, monkeypatch, capsys):
    """Below the working directory the model file is recorded relative to it, elsewhere as given."""
    model = tmp_path / "models" / "blade.toml"
    model.parent.mkdir()
    model.write_text(resources.files("h9").joinpath("models/blade_articulated.toml").read_text())
    monkeypatch.chdir(tmp_path)
    for where, expected in ((tmp_path, "models/blade.toml"), (tmp_path / "models", "blade.toml")):
        monkeypatch.chdir(where)
        assert main(["campbell", str(model), "--speeds", "0:1:1", "--n", "4", "--out", str(tmp_path / "o"),
                     "--quiet", "--no-cache"]) == 0
        assert json.loads((tmp_path / "o" / "campbell.json").read_text())["model_file"] == expected
    monkeypatch.chdir(tmp_path / "o")
    other = tmp_path / "elsewhere.toml"
    other.write_text(model.read_text())
    assert main(["campbell", str(other), "--speeds", "0:1:1", "--n", "4", "--out", ".", "--quiet", "--no-cache"]) == 0
    assert json.loads((tmp_path / "o" / "campbell.json").read_text())["model_file"] == str(other)
    capsys.readouterr()


def test_campbell_cli_conserved_labels_are_the_track_names(tmp_path, capsys):
    """``--labels conserved`` around Table 4 (alpha0 = 30 deg, 5-6 Hz): every row's label is its track's name."""
    assert main(["campbell", "blade_articulated", "--speeds", "5:6:0.5", "--n", "16", "--labels", "conserved",
                 "--out", str(tmp_path), "--quiet", "--no-cache"]) == 0
    rows = list(csv.DictReader((tmp_path / "campbell.csv").open()))
    assert len(rows) == 3 * 16 and all(r["track"] == r["label"] for r in rows)
    assert {"1.T", "2.T", "3.L", "4.L"} <= {r["label"] for r in rows if r["speed_hz"] == "6"}
    assert json.loads((tmp_path / "campbell.json").read_text())["labels"] == "conserved"


def test_campbell_cli_bad_input_is_one_line_exit_2(tmp_path, capsys):
    for model, bad in (("blade_articulated", ["--speeds", "2:1:1"]),
                       ("blade_articulated", ["--speeds", "0:1:1", "--set", "rotor.pitch_dg=1,2"]),
                       ("blade_articulated", []), ("h9", ["--speeds", "6:6:1", "--analysis", "floquet"])):
        assert main(["campbell", model, "--out", str(tmp_path), "--quiet", *bad]) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("h9: error:") and "\n" not in err


def test_mode_shape_cli(tmp_path, capsys):
    assert main(["mode-shape", "blade_articulated", "--speed", "6", "--mode", "3", "--frames", "2",
                 "--out", str(tmp_path)]) == 0
    captured = capsys.readouterr()
    out = captured.out.split()
    assert [p.rsplit(".", 1)[1] for p in out] == ["png", "gif", "glb"]
    assert captured.err == ""  # no step over STEP_NOTE_S
    assert main(["mode-shape", "blade_articulated", "--mode", "999", "--out", str(tmp_path)]) == 2


def test_progress_lines_when_not_a_terminal():
    """A log file gets one line per 10 % of the points, with elapsed time and estimate; none in the
    first ``after_s`` seconds."""
    buf = io.StringIO()
    bar = LineProgress(20, initial=2, after_s=0.0, file=buf)
    for _ in range(18):
        bar.update()
    lines = buf.getvalue().splitlines()
    assert len(lines) == 9 and lines[-1].startswith("campbell: 20/20 points (100 %), ")
    assert re.fullmatch(r"campbell: 4/20 points \(20 %\), \d+ s elapsed, ~\d+ s left", lines[0])
    buf = io.StringIO()
    bar = LineProgress(20, after_s=60.0, file=buf)
    bar.update(20)
    assert buf.getvalue() == ""


def test_campbell_warnings_and_errors_before_the_sweep(tmp_path, monkeypatch, capsys):
    """A --set case's unit slip is a warning on stderr and in campbell.json; progress is plain lines."""
    monkeypatch.setattr(executors, "LineProgress", functools.partial(executors.LineProgress, after_s=0.0))
    assert main(["campbell", "blade_articulated", "--speeds", "0:1:1", "--set", "rotor.delta3_deg=-0.52,-30",
                 "--out", str(tmp_path), "--no-cache", "--n", "4"]) == 0
    err = capsys.readouterr().err
    assert "h9: warning: --set rotor.delta3_deg on " in err and "campbell: 4/4 points (100 %)" in err
    warnings = json.loads((tmp_path / "campbell.json").read_text())["warnings"]
    assert len(warnings) == 1 and "-0.52 deg looks like radians" in warnings[0]
    assert main(["campbell", "h9", "--speeds", "0:400:400", "--out", str(tmp_path), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "blade: cannot turn at --speeds 400 Hz" in err


def test_a_long_step_says_so(monkeypatch, capsys):
    """mode-shape's steps (43 s for the H9's mbc mode 10) print a line when they take long, and one at the end."""
    import time

    from h9 import cli

    monkeypatch.setattr(cli, "STEP_NOTE_S", 0.05)
    with cli._step("mode-shape: analysing 1234 DOFs (mbc)", time.perf_counter()):
        time.sleep(0.5)
    with cli._step("mode-shape: quick", time.perf_counter()):
        pass
    assert re.fullmatch(r"mode-shape: analysing 1234 DOFs \(mbc\) \.\.\. \[0 s\]\n"
                        r"mode-shape: analysing 1234 DOFs \(mbc\): done \[\d s\]\n", capsys.readouterr().err)


def test_campbell_rows_carry_the_real_part():
    """Every campbell.csv row carries Re lambda (real_per_s, 1/s), consistent with its frequency and damping
    ratio: Re lambda = -zeta |lambda|, |lambda| = 2 pi f / sqrt(1 - zeta^2); a real eigenvalue keeps its size."""
    import math

    from h9 import config
    from h9.sweep import campbell
    from h9.sweep.fan import CSV_COLUMNS

    rows = campbell(config.load("ground_resonance"), [0.0, 3.0], n_modes=12, progress=False).cases[0].rows()
    assert list(rows[0]) == [c for c in CSV_COLUMNS]
    for r in rows:
        f, z, re = r["frequency_hz"], r["damping_ratio"], r["real_per_s"]
        if f > 0 and abs(z) < 1:
            assert re == pytest.approx(-z * 2 * math.pi * f / math.sqrt(1 - z * z), rel=1e-9, abs=1e-12)
    assert any(r["frequency_hz"] == 0 and r["real_per_s"] < -1.0 for r in rows)  # damped lag modes at rest
