"""Study files (``h9 campbell STUDY.toml``): bad input is one ConfigError naming the file and the key."""

from __future__ import annotations

import csv
import re

import numpy as np
import pytest

from h9 import config
from h9.cli import main
from h9.config import ConfigError
from h9.sweep.cases import STUDY_KEYS, Case, load_study, parse_speeds, study_or_none

HEAD = 'model = "blade_clamped"\nspeeds = "0:1:1"\n'


def _study(tmp_path, text: str):
    path = tmp_path / "study.toml"
    path.write_text(text, encoding="utf-8")
    return path


def _error(tmp_path, text: str, key: str) -> ConfigError:
    """The ConfigError of ``text``, which must name the study file and ``key``."""
    path = _study(tmp_path, text)
    with pytest.raises(ConfigError) as info:
        load_study(path)
    err = info.value
    assert (err.file, err.key) == (str(path), key), str(err)
    assert str(err).startswith(f"{path}: {key}: ") and "\n" not in str(err)
    return err


def _cli_error(tmp_path, capsys, text: str, key: str) -> str:
    """``h9 campbell STUDY.toml`` exits 2 with one line naming the study file and ``key``."""
    path = _study(tmp_path, text)
    assert main(["campbell", str(path), "--out", str(tmp_path / "out"), "--quiet", "--no-cache"]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert err.startswith(f"h9: error: {path}: {key}: ") and "\n" not in err, captured.err
    assert "Traceback" not in captured.err
    return err


@pytest.mark.parametrize(("text", "key", "message"), [
    ("[[case]]\nset = 5\n", "case[1].set", "must be a table of dotted keys"),
    ('[[case]]\nset = "rotor.pitch_deg=15"\n', "case[1].set", "must be a table of dotted keys"),
    ('[[case]]\nname = "a"\n[[case]]\nset = []\n', "case[2].set", "must be a table"),
    ("case = 5\n", "case", "array of tables"),
    ('[case]\nname = "a"\n', "case", r"write \[\[case\]\], not \[case\]"),
    ("case = [5]\n", "case[1]", "must be a table"),
    ("grid = 5\n", "grid", "must be a table of value lists"),
    ('grid = "rotor.pitch_deg"\n', "grid", "must be a table of value lists"),
])
def test_wrong_types_of_cases_and_grid(tmp_path, text, key, message):
    assert re.search(message, _error(tmp_path, HEAD + text, key).detail)


@pytest.mark.parametrize("speeds", ["5", "true", "[0, true]", '[0, "1"]', "[]", "{ a = 1 }", "[[0, 1]]"])
def test_wrong_types_of_speeds(tmp_path, speeds):
    err = _error(tmp_path, f'model = "blade_clamped"\nspeeds = {speeds}\n', "speeds")
    assert "list of numbers" in err.detail


@pytest.mark.parametrize("speeds", ['"0:1"', '"2:1:1"', '"a,b"', '""', '"0,nan"', '"-1,2"', "[0, -1]", "[0, inf]"])
def test_bad_speeds_name_the_study_file_not_the_option(tmp_path, speeds):
    err = _error(tmp_path, f'model = "blade_clamped"\nspeeds = {speeds}\n', "speeds")
    assert "--speeds" not in str(err)


def test_speeds_as_string_or_list_of_numbers(tmp_path):
    for speeds, expected in (('"0:1:0.5"', [0, 0.5, 1]), ('"0.5, 2"', [0.5, 2]), ("[0, 1.5, 3]", [0, 1.5, 3])):
        study = load_study(_study(tmp_path, f'model = "blade_clamped"\nspeeds = {speeds}\n'))
        np.testing.assert_allclose(study.speeds_hz, expected)


def test_unknown_key_in_a_case_is_an_error_with_a_suggestion(tmp_path, capsys):
    err = _error(tmp_path, HEAD + '[[case]]\nname = "a"\nsets = { "rotor.pitch_deg" = 15.0 }\n', "case[1].sets")
    assert "did you mean 'set'?" in err.detail
    err = _error(tmp_path, HEAD + '[[case]]\nname = "a"\n[[case]]\nlabel = "b"\n', "case[2].label")
    assert "name, set" in err.detail
    text = HEAD + '[[case]]\nsets = { "rotor.pitch_deg" = 1 }\n'
    assert "did you mean 'set'?" in _cli_error(tmp_path, capsys, text, "case[1].sets")


def test_unknown_top_level_key_suggests_the_study_key(tmp_path):
    err = _error(tmp_path, 'model = "blade_clamped"\nspeed = "0:1:1"\n', "speed")
    assert "did you mean 'speeds'?" in err.detail


@pytest.mark.parametrize(("text", "key"), [
    ("[[case]]\nname = 5\n", "case[1].name"),
    ('[[case]]\nname = ""\n', "case[1].name"),
    ("[[case]]\nname = [\"a\"]\n", "case[1].name"),
])
def test_case_name_must_be_a_string(tmp_path, text, key):
    assert "must be a non-empty string" in _error(tmp_path, HEAD + text, key).detail


@pytest.mark.parametrize(("text", "key"), [
    ('[[case]]\nname = "a"\n[[case]]\nname = "b"\n[[case]]\nname = "a"\n', "case[3].name"),
    ('[[case]]\nname = "case 2"\n[[case]]\n', "case[2].name"),  # the default name of the second case
    ('[[case]]\nname = "rotor.pitch_deg=15"\n[grid]\n"rotor.pitch_deg" = [0, 15]\n', "grid"),
    ('[grid]\n"rotor.pitch_deg" = [15, 15]\n', "grid"),
])
def test_case_names_must_be_unique(tmp_path, text, key):
    assert "used twice" in _error(tmp_path, HEAD + text, key).detail


def test_grid_with_cases_and_dotted_keys(tmp_path):
    study = load_study(_study(tmp_path, HEAD + '[[case]]\nname = "a15"\nset = { rotor.pitch_deg = 15.0 }\n'
                                       '[grid]\nrotor.delta3_deg = [0.0, -30.0]\n'))
    assert study.cases == [Case("a15", {"rotor.pitch_deg": 15.0}),
                           Case("rotor.delta3_deg=0.0", {"rotor.delta3_deg": 0.0}),
                           Case("rotor.delta3_deg=-30.0", {"rotor.delta3_deg": -30.0})]
    _error(tmp_path, HEAD + '[[case]]\nset = { rotor.pitch_deg = 1, "rotor.pitch_deg" = 2 }\n', "case[1].set")
    _error(tmp_path, HEAD + '[grid]\n"rotor.pitch_deg" = []\n', "grid.rotor.pitch_deg")
    assert load_study(_study(tmp_path, HEAD + "[grid]\n")).cases == [Case("base")]


def test_study_keys_never_occur_in_model_files():
    assert not set(STUDY_KEYS) & (set(config.SECTIONS) | {"name"})


@pytest.mark.parametrize(("text", "key", "message"), [
    ('speeds = "0:1:1"\n', "model", "is required but missing"),
    ('model = "blade_clamped"\n', "speeds", "is required but missing"),
    ('model = 5\nspeeds = "0:1:1"\n', "model", "must be a string"),
    ('model = ["blade_clamped"]\nspeeds = "0:1:1"\n', "model", "must be a string"),
    ('[[case]]\nname = "a"\n', "model", "is required but missing"),
    ('[grid]\n"rotor.pitch_deg" = [0, 15]\n', "model", "is required but missing"),
    ('model = "blade_clamped"\nmethod = "fem"\n', "speeds", "is required but missing"),
])
def test_a_study_looking_file_reports_its_own_problem(tmp_path, capsys, text, key, message):
    path = _study(tmp_path, text)
    with pytest.raises(ConfigError, match=message):
        study_or_none(path)
    assert message in _cli_error(tmp_path, capsys, text, key)


def test_model_files_and_unreadable_files_are_not_studies(tmp_path, capsys):
    assert study_or_none(config.BUNDLED_MODELS / "blade_clamped.toml") is None
    assert study_or_none("blade_clamped") is None  # a bundled name, loaded by config.load
    assert study_or_none(tmp_path / "missing.toml") is None
    bad = _study(tmp_path, 'model = "blade_clamped"\nspeeds = "0:1:1\n')  # TOML syntax error
    assert study_or_none(bad) is None
    assert main(["campbell", str(bad), "--speeds", "0:1:1", "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"h9: error: {bad}: TOML syntax error") and "\n" not in err


def test_model_relative_to_the_study_file_then_a_bundled_name(tmp_path, monkeypatch):
    bundled = config.BUNDLED_MODELS / "blade_clamped.toml"
    assert load_study(_study(tmp_path, HEAD)).model == bundled
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    (cwd / "blade_clamped.toml").write_text(bundled.read_text(encoding="utf-8"), encoding="utf-8")
    monkeypatch.chdir(cwd)  # the working directory plays no part
    named = 'model = "blade_clamped.toml"\nspeeds = "0:1:1"\n'
    assert load_study(_study(tmp_path, named)).model == bundled
    assert load_study(_study(cwd, named)).model == cwd / "blade_clamped.toml"  # beside the study file first
    err = _error(tmp_path, 'model = "blade_clampd"\nspeeds = "0:1:1"\n', "model")
    assert "did you mean 'blade_clamped'?" in err.detail
    assert all(name in err.detail for name in config.bundled_models())
    _error(tmp_path, 'model = "models/blade_clamped"\nspeeds = "0:1:1"\n', "model")  # a path, not a name


def test_tiny_study_sweep_with_a_bundled_model(tmp_path, capsys):
    path = _study(tmp_path, 'model = "blade_clamped"\nspeeds = [0, 1]\nn_modes = 3\n'
                            '[[case]]\nname = "a15"\nset = { rotor.pitch_deg = 15.0 }\n')
    out = tmp_path / "out"
    assert main(["campbell", str(path), "--out", str(out), "--quiet", "--no-cache"]) == 0, capsys.readouterr().err
    rows = list(csv.DictReader((out / "campbell.csv").open()))
    assert {row["case"] for row in rows} == {"a15"}


def test_repeated_speeds_are_refused():
    """"1,1,1" used to report three speeds and compute one."""
    with pytest.raises(ConfigError, match="distinct"):
        parse_speeds("1,1,1")
    assert list(parse_speeds("2,1")) == [2.0, 1.0]
