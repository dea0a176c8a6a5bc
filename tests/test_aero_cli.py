"""h9 modes with aerodynamics: the Lock number and the hover trim in the table and under "aero" in the JSON."""

import json
import math

import pytest

from h9.cli import main

SET = ("--set", "aero.inflow=momentum")


def run(capsys, *argv):
    code = main(list(argv))
    assert code == 0
    return capsys.readouterr().out


def test_json_has_the_aero_object(capsys):
    doc = json.loads(run(capsys, "modes", "blade_articulated", "--speed", "6", *SET, "--n", "2", "--format", "json"))
    aero = doc["aero"]
    # Lock number rho a c R^4 / I_b of the H9 blade, I_b = m R^3 / 3, m = 2796 kg/m^3 * 0.2 m * 0.05 m
    assert aero["lock_number"] == pytest.approx(3 * 1.225 * 5.73 * 0.2 * 8.0 / (2796.0 * 0.2 * 0.05), rel=1e-12)
    assert aero["inflow"] == "momentum"
    assert aero["inflow_ratio"] == pytest.approx(math.sqrt(aero["thrust_coefficient"] / 2), rel=1e-12)
    assert {"thrust_n", "torque_nm", "coning_deg"} <= set(aero)
    plain = json.loads(run(capsys, "modes", "blade_articulated", "--speed", "6", "--n", "2", "--format", "json"))
    assert "aero" not in plain


def test_table_prints_lock_number_and_trim(capsys):
    out = run(capsys, "modes", "blade_articulated", "--speed", "6", *SET, "--n", "2")
    line = out.splitlines()[1]
    assert line.startswith("aero: Lock number 1.205; hover trim C_T ") and "lambda" in line and "coning" in line
    assert "aero:" not in run(capsys, "modes", "blade_articulated", "--speed", "6", "--n", "2")
