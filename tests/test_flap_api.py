"""The h9.flap API and the `h9 flap` command (docs/cli_contract.md)."""

import csv
import io
import json
import math

import numpy as np
import pytest

from h9 import config
from h9.cli import main
from h9.flap import KEYS, derivatives, parse_list, tables
from h9.flap.api import blade_derivatives, from_arguments, mu_limit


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
    (["--P", "1.1", "--gamma", "5", "--mu", "0.1", "--speed", "6"], "--speed: only with --model"),
    (["--model", "blade_articulated", "--speed", "6", "--mu", "0", "--theta-q", "1"], "--theta-q: not with --model"),
    (["--P", "1.1", "--gamma", "5", "--mu", "1e6"], "--mu: must lie in 0 ... 1.6 (N = 3 harmonics"),
    (["--P", "1.1", "--gamma", "5", "--mu", "2.1", "--harmonics", "6"], "--mu: must lie in 0 ... 2 (N = 6"),
    (["--model", "blade_articulated", "--speed", "6", "--mu", "0:2:0.1"], "--mu: must lie in 0 ... 1.6"),
    (["--model", "h9", "--speed", "6", "--mu", "0.1", "--modes", "50"], "--modes: must be 1..5, got 50"),
    (["--model", "blade_articulated", "--speed", "6", "--mu", "0", "--harmonics", "16"], "--harmonics: must be 1..15"),
    (["--model", "ground_resonance", "--speed", "3", "--mu", "0.1"], "--model: "),
    (["--model", "blade_clamped", "--set", "blade.n_elements=1", "--speed", "6", "--mu", "0", "--modes", "5"],
     "--modes: the blade has only 2 flap modes"),
    (["--P", "1.0001", "--gamma", "5", "--mu", "0"], "--P: a clamped blade of 32 elements has P >= 1.0027"),
])
def test_cli_bad_input_exits_2_with_one_line(argv, word, capsys):
    assert main(["flap", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and err.startswith(f"h9: error: {word}")


@pytest.mark.parametrize("kwargs", [
    {"mu": "0", "P": "1.2", "gamma": "5", "speed_hz": 6.0},
    {"mu": "0", "P": "1.2", "gamma": "5", "n_modes": 0},
    {"mu": "0", "P": "1.2", "gamma": "5", "n_harmonics": 99},
    {"mu": "0", "P": "1.2", "gamma": "5", "theta_q": "nan"},
    {"mu": "0", "P": "1.2", "gamma": "5", "alpha_c": "constant"},
    {"mu": "1.61", "P": "1.2", "gamma": "5"},
    {"mu": "0", "model": "blade_articulated", "speed_hz": 6.0, "theta_q": "-0.5"},
    {"mu": "0", "model": "blade_articulated", "speed_hz": 6.0, "n_modes": 6},
    {"mu": "0", "model": "blade_articulated", "speed_hz": 6.0, "n_harmonics": 0},
    {"mu": "0", "model": "ground_resonance", "speed_hz": 3.0},
])
def test_from_arguments_messages_start_with_the_argument(kwargs):
    if "model" in kwargs:
        kwargs = {**kwargs, "model": config.load(kwargs["model"])}
    with pytest.raises(ValueError) as err:
        from_arguments(**kwargs)
    assert str(err.value).startswith("--") and ": " in str(err.value) and "\n" not in str(err.value)


def test_mu_bound_at_its_edge():
    """mu_limit(N): 1.6 below 6 harmonics, 2 from 6 on; the same in derivatives and blade_derivatives."""
    assert [mu_limit(n) for n in (1, 3, 5, 6, 15)] == [1.6, 1.6, 1.6, 2.0, 2.0]
    assert len(from_arguments("0:1.6:0.2", "1.15", "5").records) == 9
    assert len(derivatives([1.15], [5.0], [0.2 * 8], n_harmonics=3).records) == 1  # 1.6000000000000001
    assert from_arguments("2", "1.15", "5", n_harmonics=6).records[0]["mu"] == 2.0
    with pytest.raises(ValueError, match="^mu: must lie in 0 ... 1.6"):
        derivatives([1.15], [5.0], [1.7])
    with pytest.raises(ValueError, match="^mu: must lie in 0 ... 2 "):
        derivatives([1.15], [5.0], [2.5], n_harmonics=6)
    with pytest.raises(ValueError, match="^mu: must lie in 0 ... 1.6"):
        blade_derivatives(config.load("blade_articulated"), 6.0, [1.7])


def test_mu_limit_is_where_three_harmonics_stop_converging():
    """P = 1.15, gamma = 5, CT_theta0 against 15 harmonics: N = 3 is close at mu = 1.6, a quarter off at 2."""
    from h9.flap.balance import solve
    from h9.flap.blade_modes import uniform_cantilever

    blade = uniform_cantilever(1.15)

    def ct(mu, n):
        return solve(blade, 5.0, mu, n_harmonics=n).derivatives()["CT_theta0"]

    assert ct(1.6, 3) == pytest.approx(ct(1.6, 15), rel=0.01)
    assert ct(2.0, 3) < 0.8 * ct(2.0, 15)  # 2.88 against 3.79
    assert ct(2.0, 6) == pytest.approx(ct(2.0, 15), rel=0.02)


def test_theta_q_is_the_blades_own_with_a_model():
    """With --model the blade's coupling is used and any --theta-q (0 too) is refused; without, 0 is the default."""
    cfg = config.load("blade_articulated")
    assert from_arguments("0.1", model=cfg, speed_hz=6.0).records[0]["theta_q"] != 0.0
    with pytest.raises(ValueError, match="^--theta-q: not with --model"):
        from_arguments("0.1", model=cfg, speed_hz=6.0, theta_q="0")
    assert from_arguments("0.1", "1.15", "5").records[0]["theta_q"] == 0.0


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
