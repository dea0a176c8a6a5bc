"""Configuration: loading, overrides and every kind of bad input named in one clear line."""

import math
import subprocess
import sys
from pathlib import Path

import pytest

from h9 import config
from h9.cli import main

GOOD_BLADE = """
name = "b"
[blade]
length_m = 8.0
width_m = 0.2
thickness_m = 0.05
youngs_modulus_pa = 7e10
shear_modulus_pa = 2.7e10
density_kg_m3 = 2796.0
torsion_factor = 0.843
flap_hinge_m = 0.25
lag_hinge_m = 0.5
pitch_bearing_m = 0.75
[rotor]
n_blades = 1
"""


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "model.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize("name", config.bundled_models())
def test_bundled_models_load(name):
    cfg = config.load(name)
    assert cfg.name == name


def test_paper_configuration():
    cfg = config.load("models/h9.toml")
    assert cfg.kind == "helicopter"
    assert (cfg.rotor.pitch_deg, cfg.rotor.delta3_deg, cfg.rotor.n_blades) == (15.0, -15.0, 5)
    assert cfg.suspension.kind == "orthotropic" and cfg.suspension.factor == 1.0
    assert cfg.blade.torsion_constant_m4 == pytest.approx(0.843 * 0.2 * 0.05**3 / 3)
    assert cfg.blade.mass_kg * 5 == pytest.approx(1118.4)


def test_overrides_from_file_and_api(tmp_path):
    cfg = config.load("h9", {"rotor.pitch_deg": 30, "suspension.kind": "isotropic", "tail_rotor.spinning": False})
    assert cfg.rotor.pitch_deg == 30.0 and isinstance(cfg.rotor.pitch_deg, float)
    assert cfg.suspension.normalised_hz == (2.0, 2.0, 3.0, 4.0, 4.0, 5.0)
    assert cfg.tail_rotor.spinning is False
    again = cfg.replace(**{"suspension.factor": 10})
    assert again.suspension.factor == 10.0 and again.rotor.pitch_deg == 30.0


def test_parse_override_values():
    assert config.parse_override("rotor.pitch_deg=15") == ("rotor.pitch_deg", 15)
    assert config.parse_override("suspension.kind=isotropic") == ("suspension.kind", "isotropic")
    assert config.parse_override('suspension.kind="isotropic"') == ("suspension.kind", "isotropic")
    assert config.parse_override("tail_rotor.spinning=false") == ("tail_rotor.spinning", False)
    with pytest.raises(config.ConfigError, match="KEY=VALUE"):
        config.parse_override("rotor.pitch_deg")


def expect_error(tmp_path, text, key, fragment, overrides=None):
    p = write(tmp_path, text)
    with pytest.raises(config.ConfigError) as err:
        config.load(p, overrides)
    msg = str(err.value)
    assert str(p) in msg and "\n" not in msg
    if key:
        assert err.value.key == key and key in msg
    assert fragment in msg
    return msg


def test_missing_file(tmp_path):
    with pytest.raises(config.ConfigError, match="not found") as err:
        config.load(tmp_path / "nope.toml")
    assert "nope.toml" in str(err.value)


def test_toml_syntax_error(tmp_path):
    expect_error(tmp_path, GOOD_BLADE + "\n[rotor\n", None, "TOML syntax error")


def test_unknown_key_with_suggestion(tmp_path):
    msg = expect_error(tmp_path, GOOD_BLADE.replace("width_m", "widht_m"), "blade.widht_m", "unknown key")
    assert "did you mean 'width_m'" in msg


def test_unknown_section(tmp_path):
    expect_error(tmp_path, GOOD_BLADE + "\n[fuselag]\nmass_kg = 1\n", "fuselag", "did you mean 'fuselage'")


def test_wrong_type(tmp_path):
    expect_error(tmp_path, GOOD_BLADE.replace("length_m = 8.0", 'length_m = "8"'), "blade.length_m",
                 "must be a number")
    expect_error(tmp_path, GOOD_BLADE.replace("n_blades = 1", "n_blades = 1.5"), "rotor.n_blades",
                 "must be an integer")


@pytest.mark.parametrize("field", ["length_m", "density_kg_m3", "youngs_modulus_pa", "thickness_m"])
def test_non_positive(tmp_path, field):
    text = "\n".join(
        f"{field} = -1.0" if line.startswith(f"{field} ") else line for line in GOOD_BLADE.splitlines()
    )
    expect_error(tmp_path, text, f"blade.{field}", "must be positive")


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_nan_and_inf(tmp_path, value):
    expect_error(tmp_path, GOOD_BLADE.replace("width_m = 0.2", f"width_m = {value}"), "blade.width_m",
                 "must be finite")


def test_hinge_outside_blade(tmp_path):
    expect_error(tmp_path, GOOD_BLADE.replace("flap_hinge_m = 0.25", "flap_hinge_m = 9.0"), "blade.flap_hinge_m",
                 "inside the blade")


def test_hinges_in_wrong_order(tmp_path):
    expect_error(tmp_path, GOOD_BLADE.replace("lag_hinge_m = 0.5", "lag_hinge_m = 0.1"), "blade.lag_hinge_m",
                 "inboard of blade.flap_hinge_m")


def test_coincident_flap_and_lag_hinge(tmp_path):
    """Neither blade model has a node for two hinges at one radius (was a ValueError traceback)."""
    expect_error(tmp_path, GOOD_BLADE.replace("lag_hinge_m = 0.5", "lag_hinge_m = 0.25"), "blade.lag_hinge_m",
                 "must not coincide with blade.flap_hinge_m")


def test_bad_choice_and_bad_override(tmp_path):
    expect_error(tmp_path, GOOD_BLADE, "rotor.pitch_dg", "did you mean 'pitch_deg'", {"rotor.pitch_dg": 3.0})
    expect_error(tmp_path, GOOD_BLADE, "suspension.factor", "no [suspension] section", {"suspension.factor": 10})
    with pytest.raises(config.ConfigError, match="must be one of 'orthotropic', 'isotropic'"):
        config.load("h9", {"suspension.kind": "isotropc"})
    with pytest.raises(config.ConfigError, match="^--set rotor.pitch_deg on .*h9.toml: must be finite"):
        config.load("h9", {"rotor.pitch_deg": math.nan})


def test_cli_bad_input_exits_2_with_one_line(tmp_path, capsys):
    p = write(tmp_path, GOOD_BLADE.replace("density_kg_m3 = 2796.0", "density_kg_m3 = -2796.0"))
    assert main(["modes", str(p), "--format", "json"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "blade.density_kg_m3: must be positive" in err and str(p) in err
    assert main(["modes", "h9", "--set", "rotor.delta3_dg=-15"]) == 2
    assert main(["modes", "h9", "--speed", "-1"]) == 2
    assert main(["modes", "h9", "--nope"]) == 2


def test_console_script_missing_file_no_traceback():
    r = subprocess.run([sys.executable, "-m", "h9.cli", "modes", "models/does-not-exist.toml", "--format", "json"],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and r.stderr.strip().count("\n") == 0
    assert "does-not-exist.toml" in r.stderr


def test_parse_number_list():
    assert config.parse_number_list("0:1:0.25", "--x") == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert config.parse_number_list("1.15, inf", "--P") == [1.15, float("inf")]
    for bad in ("1:0:0.1", "0:1:0", "0:1", "a,b", "nan", "0:inf:1"):
        with pytest.raises(config.ConfigError, match="--x") as err:
            config.parse_number_list(bad, "--x")
        assert "\n" not in str(err.value)


@pytest.mark.parametrize("drop,overrides,pieces", [
    ((), {}, 4),  # root, flap hinge, lag hinge, bearing, tip
    ((), {"blade.root_stiff_end_m": 1.0}, 5),
    ((), {"blade.root_stiff_end_m": 0.75}, 4),  # on the bearing: no extra piece
    (("flap_hinge_m", "lag_hinge_m", "pitch_bearing_m"), {}, 1),  # clamped
])
def test_n_elements_at_least_one_per_piece(tmp_path, drop, overrides, pieces):
    """The FE mesh puts a node on every hinge, the bearing and the stiff-root end: one element per piece."""
    from h9.structure.blade import blade_matrices

    text = "\n".join(line for line in GOOD_BLADE.splitlines() if line.split(" ")[0] not in drop)
    if pieces > 1:
        expect_error(tmp_path, text, "blade.n_elements", f"must be at least {pieces} (one FE element",
                     {**overrides, "blade.n_elements": pieces - 1})
    cfg = config.load(write(tmp_path, text), {**overrides, "blade.n_elements": pieces})
    assert len(cfg.blade.breakpoints_m) == pieces + 1
    node_x = blade_matrices(cfg.blade, 0.0, 0.0).node_x
    assert len(node_x) == pieces + 1 and list(node_x) == pytest.approx(cfg.blade.breakpoints_m)  # smallest mesh


@pytest.mark.parametrize("model,overrides,key,fragment", [
    ("h9", {"rotor.n_blades": 1000}, "rotor.n_blades", "must be at most 12 (real main rotors"),
    ("ground_resonance", {"rotor.n_blades": 13}, "rotor.n_blades", "must be at most 12"),
    ("h9", {"tail_rotor.n_blades": 21}, "tail_rotor.n_blades", "must be 3 ... 20"),
    ("h9", {"tail_rotor.n_blades": 2}, "tail_rotor.n_blades", "axisymmetric"),
    ("blade_articulated", {"blade.n_elements": 1001}, "blade.n_elements", "at most 1000 with rotor.n_blades = 1"),
    ("h9", {"blade.n_elements": 201}, "blade.n_elements", "at most 200 with rotor.n_blades = 5"),
    ("h9", {"rotor.n_blades": 12, "blade.n_segments": 84}, "blade.n_segments", "at most 83 with rotor.n_blades = 12"),
    ("blade_clamped", {"blade.n_segments": 10**6}, "blade.n_segments", "n_blades * n_segments <= 1000"),
])
def test_counts_that_scale_memory_are_bounded(model, overrides, key, fragment):
    with pytest.raises(config.ConfigError) as err:
        config.load(model, overrides)
    assert err.value.key == key and fragment in str(err.value) and f"{model}.toml" in str(err.value)


def test_counts_at_their_bounds_load():
    assert config.load("h9", {"rotor.n_blades": 12, "blade.n_segments": 83}).rotor.n_blades == 12
    assert config.load("h9", {"blade.n_elements": 200, "blade.n_segments": 200}).blade.n_elements == 200
    assert config.load("blade_articulated", {"blade.n_elements": 1000, "blade.n_segments": 1000})
    assert config.load("h9", {"tail_rotor.n_blades": 20}).tail_rotor.n_blades == 20


def test_cli_too_few_elements_or_too_many_blades_exits_2(capsys):
    assert main(["modes", "blade_articulated", "--set", "blade.n_elements=3"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--set blade.n_elements on " in err
    assert "blade_articulated.toml: must be at least 4" in err
    assert main(["modes", "h9", "--set", "rotor.n_blades=1000"]) == 2  # was a 280 GiB allocation
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--set rotor.n_blades on " in err and "h9.toml: must be at most 12" in err


def test_a_list_argument_expanding_to_too_many_values_is_refused_at_once():
    """--speeds 0:1:1e-9 would have built 10^9 speeds (the CLI hung); one line naming the key instead."""
    with pytest.raises(config.ConfigError, match=r"--speeds: '0:1:1e-9' gives 1,000,000,00\d values; at most 100,000"):
        config.parse_number_list("0:1:1e-9", "--speeds")
    assert len(config.parse_number_list(f"1:{config.MAX_LIST}:1", "--speeds")) == config.MAX_LIST
    with pytest.raises(config.ConfigError, match="at most"):
        config.parse_number_list(f"0:{config.MAX_LIST}:1", "--speeds")


def test_repeated_set_keys_and_a_directory_are_errors(tmp_path, capsys):
    """`--set k=a --set k=b` kept only b; a directory given as the model was "not found"."""
    from h9.cli import main

    with pytest.raises(config.ConfigError, match="--set rotor.pitch_deg: given twice"):
        config.parse_overrides(["rotor.pitch_deg=15", "rotor.pitch_deg=20"])
    assert main(["campbell", "blade_clamped", "--speeds", "1", "--set", "rotor.pitch_deg=15",
                 "--set", "rotor.pitch_deg=20", "--out", str(tmp_path / "o")]) == 2
    assert "given twice" in capsys.readouterr().err
    (tmp_path / "m.toml").mkdir()
    with pytest.raises(config.ConfigError, match="is a directory"):
        config.load(tmp_path / "m.toml")
    with pytest.raises(config.ConfigError, match="^--set: expects KEY=VALUE"):
        config.parse_override("=3")


def test_near_coincident_hinges_are_refused():
    with pytest.raises(config.ConfigError, match="shorter than 1e-05 of the blade length"):
        config.load("blade_articulated", {"blade.lag_hinge_m": 0.2500001})
    assert config.load("blade_articulated", {"blade.lag_hinge_m": 0.26}).blade.lag_hinge_m == 0.26


def test_a_bad_set_key_is_reported_as_set_not_as_the_file(capsys):
    """`--set blade.lag_damping_nms_rad=3` was "h9.toml: blade.lag_damping_nms_rad: unknown key"."""
    with pytest.raises(config.ConfigError) as err:
        config.load("h9", {"blade.lag_damping_nms_rad": 3})
    assert str(err.value).startswith("--set blade.lag_damping_nms_rad on ") and "unknown key" in str(err.value)
    assert main(["modes", "h9", "--set", "blade.lag_damping_nms_rad=3"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("h9: error: --set blade.lag_damping_nms_rad on ") and "\n" not in err


def test_fuselage_inertias_obey_the_triangle_inequality(tmp_path):
    """No mass distribution has I_x + I_y < I_z; Table 1's 7200 / 36000 / 36000 is valid (equality)."""
    assert config.load("h9").fuselage.inertia_kg_m2 == (7200.0, 36000.0, 36000.0)
    with pytest.raises(config.ConfigError, match=r"^--set fuselage.inertia_kg_m2 on .*7200 \+ 36000 < 80000"):
        config.load("h9", {"fuselage.inertia_kg_m2": [7200, 36000, 80000]})
    text = (Path(config.BUNDLED_MODELS) / "h9.toml").read_text()
    p = write(tmp_path, text.replace("[7200.0, 36000.0, 36000.0]", "[80000.0, 7200.0, 36000.0]"))
    with pytest.raises(config.ConfigError) as err:
        config.load(p)
    assert err.value.key == "fuselage.inertia_kg_m2" and str(p) in str(err.value)


@pytest.mark.parametrize("name", config.bundled_models())
def test_bundled_models_and_the_papers_speeds_are_plausible(name, recwarn):
    """No warning for a bundled model, nor for the fans' speeds up to 8 Hz (the H9's tip: Mach 1.17)."""
    config.check_speeds(config.load(name), [0.0, 6.0, 8.0])
    assert not [w for w in recwarn if issubclass(w.category, config.PlausibilityWarning)]


@pytest.mark.parametrize("key,value,fragment", [
    ("rotor.delta3_deg", -0.52, "-0.52 deg looks like radians (-0.52 rad = -29.8 deg)"),
    ("rotor.pitch_deg", 0.26, "looks like radians"),
    ("blade.youngs_modulus_pa", 71.73, "71.73 Pa is softer than any structural material"),
])
def test_unit_slips_warn(key, value, fragment):
    with pytest.warns(config.PlausibilityWarning, match=f"^--set {key} on .*h9.toml: ") as rec:
        config.load("h9", {key: value})
    assert fragment in str(rec[0].message)


def test_rotor_speeds_rad_s_warns_and_impossible_strain_is_an_error():
    cfg = config.load("h9")
    for speed in (37.7, 20.0):  # 6 Hz given in rad/s; 20 Hz is Mach 2.9 on the H9
        with pytest.warns(config.PlausibilityWarning, match="did you give rad/s"):
            config.check_speeds(cfg, [0.0, speed], "--speeds")
    for overrides in ({"blade.length_m": 8000.0}, {"blade.youngs_modulus_pa": 71.73}):
        bad = cfg.replace(**overrides)
        config.check_speeds(bad, [0.0])  # at rest nothing stretches
        with pytest.raises(config.ConfigError, match=r"blade: cannot turn at --speed 6 Hz: centrifugal strain") as err:
            config.check_speeds(bad, [6.0])
        assert err.value.key == "blade" and "h9.toml" in str(err.value)
    with pytest.raises(config.ConfigError, match="centrifugal strain"):
        config.check_speeds(cfg, [360.0])


# ---- per-blade values and damping keys (issue 14) ---------------------------------------------------------


def test_per_blade_lists_give_every_blade_its_value():
    cfg = config.load("h9", {"blade.density_kg_m3": [2796, 2796, 2796, 2796, 2850],
                             "blade.lag_damper_nms_rad": [2000, 2000, 2000, 2000, 0]})
    assert [b.density_kg_m3 for b in cfg.blades] == [2796.0] * 4 + [2850.0]
    assert [b.lag_damper_nms_rad for b in cfg.blades] == [2000.0] * 4 + [0.0]
    assert cfg.blade == cfg.blades[0] and not cfg.identical_blades
    # the lists survive a round trip and a later --set of a scalar replaces one of them
    assert config.from_dict(config.to_dict(cfg), cfg.source) == cfg
    scalar = cfg.replace(**{"blade.density_kg_m3": 2796})
    assert [key for key, _ in scalar.per_blade] == ["blade.lag_damper_nms_rad"]


def test_equal_list_entries_are_the_scalar_blade():
    listed = config.load("h9", {"blade.density_kg_m3": [2796.0] * 5})
    plain = config.load("h9")
    assert listed.identical_blades and listed.blades == plain.blades
    rigid = config.load("ground_resonance", {"rigid_blade.lag_damping_nms_rad": [3000.0] * 5})
    assert rigid.identical_blades and rigid.rigid_blades == config.load("ground_resonance").rigid_blades
    one_out = config.load("ground_resonance", {"rigid_blade.lag_damping_nms_rad": [4067.5] * 4 + [0]})
    assert [b.lag_damping_nms_rad for b in one_out.rigid_blades] == [4067.5] * 4 + [0.0]
    assert not one_out.identical_blades


@pytest.mark.parametrize("key, value, fragment", [
    ("blade.density_kg_m3", [2796, 2850], "has 2 values but rotor.n_blades = 5"),
    ("blade.n_elements", [32] * 5, "cannot vary per blade"),
    ("blade.tension", ["exact"] * 5, "cannot vary per blade"),
    ("blade.lag_hinge_m", [0.5] * 5, "cannot vary per blade"),
    ("blade.density_kg_m3", [], "empty list"),
    ("blade.density_kg_m3", [2796, 2796, -1, 2796, 2796], "must be positive"),
    ("blade.lag_damper_nms_rad", [0, 0, 0, 0, "x"], "must be a number"),
    ("blade.structural_damping_ratio", 1.5, "must be below 1"),
    ("suspension.damping_ratio", [0.1, 0.2], "list of 6 numbers"),
    ("suspension.damping_ratio", -0.1, "must not be negative"),
])
def test_bad_per_blade_and_damping_values_name_the_key(key, value, fragment):
    with pytest.raises(config.ConfigError) as err:
        config.load("h9", {key: value})
    assert key.split("[")[0] in str(err.value) and fragment in str(err.value) and "h9.toml" in str(err.value)


def test_per_blade_checks_each_blade_and_the_blade_count():
    with pytest.raises(config.ConfigError, match=r"blade 3: first moment\^2 exceeds"):
        config.load("ground_resonance", {"rigid_blade.first_moment_kg_m": [210, 210, 300, 210, 210]})
    with pytest.raises(config.ConfigError, match="rigid_blade.mass_kg on .*: has 5 values but rotor.n_blades = 4"):
        config.load("ground_resonance", {"rigid_blade.mass_kg": [60.0] * 5, "rotor.n_blades": 4})
    with pytest.raises(config.ConfigError, match="blade.lag_damper_nms_rad on .*: needs a lag hinge"):
        config.load("blade_clamped", {"blade.lag_damper_nms_rad": 100.0})


def test_cli_wrong_per_blade_list_exits_2_naming_key_and_file(capsys):
    code = main(["modes", "ground_resonance", "--set", "rigid_blade.lag_damping_nms_rad=[1,2,3]"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "rigid_blade.lag_damping_nms_rad" in err and "ground_resonance.toml" in err


def test_suspension_damping_scalar_or_six():
    assert config.load("h9", {"suspension.damping_ratio": 0.02}).suspension.damping_ratios == (0.02,) * 6
    six = (0.01, 0.02, 0.03, 0.04, 0.05, 0.06)
    assert config.load("h9", {"suspension.damping_ratio": list(six)}).suspension.damping_ratios == six
    assert config.load("h9").suspension.damping_ratios == (0.0,) * 6


def test_aero_section_defaults_forms_and_errors():
    assert config.load("h9").aero is None
    cfg = config.load("h9", {"aero.inflow": "momentum"})
    assert cfg.aero == config.AeroConfig() and cfg.aero.chord_m is None and cfg.aero.tip_loss == 0.97
    assert config.load("h9", {"aero.inflow": 0.05}).aero.inflow == 0.05
    for key, value, fragment in (("aero.inflow", "uniform", "must be 'momentum' or"),
                                 ("aero.inflow", 1.5, "must lie in [0, 1)"),
                                 ("aero.tip_loss", 1.2, "must lie in (0, 1]"),
                                 ("aero.root_cutout_m", 7.9, "inboard of the lifting tip"),
                                 ("aero.lift_slope", 6.0, "unknown key")):
        with pytest.raises(config.ConfigError) as err:
            config.load("h9", {key: value})
        assert key in str(err.value) and fragment in str(err.value) and "h9.toml" in str(err.value)
    with pytest.raises(config.ConfigError, match=r"\[aero\] needs elastic blades"):
        config.load("ground_resonance", {"aero.inflow": 0.05})
