"""The h9.flap API and the `h9 flap` command (GUIDE.md section 2)."""

import csv
import io
import json
import math

import numpy as np
import pytest

from h9.cli import main
from h9.flap import KEYS, derivatives, parse_list, tables


@pytest.mark.parametrize("text,expected", [
    ("1.15", [1.15]), ("1,2.5,inf", [1.0, 2.5, math.inf]), ("0:0.3:0.1", [0.0, 0.1, 0.2, 0.3]),
    ("-1.1:-0.9:0.1", [-1.1, -1.0, -0.9]), ("-inf", [-math.inf]),
])
def test_parse_list(text, expected):
    assert parse_list(text, "--mu") == pytest.approx(expected)


@pytest.mark.parametrize("text", ["", "a", "1:2", "0:1:0", "1:0:0.1", "1,,2", "nan"])
def test_parse_list_rejects(text):
    with pytest.raises(ValueError, match="--mu"):
        parse_list(text, "--mu")


def test_results_records_save_and_plot(tmp_path):
    res = derivatives([1.15, math.inf], [5.0], [0.0, 0.2], [0.0, -0.5])
    assert len(res.records) == 8
    assert all(tuple(r) == KEYS for r in res.records)
    back = json.loads(res.save(tmp_path / "d.json").read_text())
    assert back["results"][0]["CT_theta0"] == pytest.approx(res.records[0]["CT_theta0"])
    assert math.isinf(back["results"][-1]["P"])
    rows = list(csv.DictReader(io.StringIO(res.save(tmp_path / "d.csv").read_text())))
    assert float(rows[1]["CM_theta_c"]) == pytest.approx(res.records[1]["CM_theta_c"])
    res.plot(tmp_path / "d.png")
    assert (tmp_path / "d.png").stat().st_size > 10_000
    with pytest.raises(ValueError):
        res.save(tmp_path / "d.txt")
    # the load harmonics behind each record; a 5-blade rotor keeps the steady part only (N = 3)
    resp = res.responses[1]
    assert resp.CT.shape == (8, 5) and resp.q.shape == (2, 8, 5)
    assert np.allclose(resp.hub_harmonics("CT", 5)[1:4], 0) and resp.hub_harmonics("CT", 5)[0, 0] == resp.CT[0, 0]


def test_cli_json_matches_the_table(capsys):
    assert main(["flap", "--P", "1.2", "--gamma", "5", "--mu", "0:0.2:0.1", "--theta-q", "0"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [r["mu"] for r in doc["results"]] == pytest.approx([0.0, 0.1, 0.2])
    t = tables.table(10)  # CM_theta_c, P rows
    row = list(t.rows).index(1.2)
    for r, ref in zip(doc["results"], t.values[row, :3]):
        assert set(KEYS) <= set(r)
        assert r["CM_theta_c"] == pytest.approx(ref, abs=max(0.0005, 0.01 * abs(ref)))


def test_cli_csv_and_negative_lists(capsys):
    assert main(["flap", "--P", "inf", "--gamma", "5,10", "--mu", "0.5", "--theta-q", "-inf", "--format", "csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert len(rows) == 2 and rows[0]["P"] == "inf" and rows[0]["theta_q"] == "-inf"
    assert tuple(rows[0]) == KEYS


@pytest.mark.parametrize("argv,word", [
    (["--P", "0.5", "--gamma", "5", "--mu", "0"], "--P"),
    (["--P", "1.2", "--gamma", "-5", "--mu", "0"], "--gamma"),
    (["--P", "1.2", "--gamma", "5", "--mu", "x"], "--mu"),
    (["--P", "1.2", "--gamma", "5", "--mu", "0", "--theta-q", "inf"], "--theta-q"),
    (["--P", "1.2", "--gamma", "5", "--mu", "0", "--modes", "9"], "--modes"),
    (["--gamma", "5", "--mu", "0"], "--P"),
    (["--P", "1.2", "--gamma", "5", "--mu", "0", "--set", "rotor.delta3_deg=0"], "--set"),
])
def test_cli_bad_input_exits_2_with_one_line(argv, word, capsys):
    assert main(["flap", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and word in err


def test_cli_model_blade(capsys):
    """`h9 flap --model`: the configured blade's own modes; P and theta_q come from the blade."""
    assert main(["flap", "--model", "blade_articulated", "--speed", "6", "--mu", "0,0.2", "--gamma", "4",
                 "--set", "rotor.delta3_deg=0", "--format", "csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert len(rows) == 2 and float(rows[0]["gamma"]) == 4.0
    assert 1.0 < float(rows[0]["P"]) < 1.1 and abs(float(rows[0]["theta_q"])) < 1e-9  # hinged blade, no delta3
    assert float(rows[1]["CT_theta0"]) > float(rows[0]["CT_theta0"]) > 0.15
    assert main(["flap", "--model", "blade_articulated", "--mu", "0"]) == 2
    assert "--speed" in capsys.readouterr().err


def test_cli_out_writes_what_it_prints(tmp_path, capsys):
    """`h9 flap --out DIR`: flap.json (the printed JSON), flap.csv and a figure, paths on stdout."""
    argv = ["flap", "--P", "1.15,inf", "--gamma", "5", "--mu", "0:0.3:0.1"]
    assert main(argv) == 0
    printed = json.loads(capsys.readouterr().out)
    assert main([*argv, "--out", str(tmp_path / "f")]) == 0
    paths = capsys.readouterr().out.split()
    assert [p.rsplit("/", 1)[1] for p in paths] == ["flap.json", "flap.csv", "flap.png"]
    assert json.loads((tmp_path / "f" / "flap.json").read_text()) == printed
    rows = list(csv.DictReader(io.StringIO((tmp_path / "f" / "flap.csv").read_text())))
    assert len(rows) == 8 and float(rows[0]["CT_theta0"]) == pytest.approx(printed["results"][0]["CT_theta0"])
    assert (tmp_path / "f" / "flap.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
