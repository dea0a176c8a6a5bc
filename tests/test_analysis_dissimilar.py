"""Analyses of dissimilar rotors (issue 14): MBC refused, frozen warned, Floquet and the blade reduction.

The dissimilar rotors are the ground-resonance model with one of its five lag dampers removed (``--set
rigid_blade.lag_damping_nms_rad=[3000,3000,3000,3000,0]``) and elastic FEM blades with a lag damper on some
blades only (``blade.lag_damper_nms_rad``).
"""

from __future__ import annotations

import csv
import json
import math
import warnings

import numpy as np
import pytest
import scipy.linalg as sla
from scipy.integrate import solve_ivp

from h9 import config
from h9.analysis import analyse, floquet, frozen, mbc, reduction
from h9.analysis.errors import AnalysisWarning, NotApplicable
from h9.build import linear_system
from h9.cli import main
from h9.linear import Dofs, LinearSystem, perturbation_rtol
from h9.modes import solve
from h9.sweep import campbell, fan

DAMPERS = [3000.0, 3000.0, 3000.0, 3000.0, 0.0]
ONE_OUT = f"rigid_blade.lag_damping_nms_rad={DAMPERS}".replace(" ", "")
"""The ground-resonance rotor with blade 5's lag damper removed (--set)."""


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def ground_resonance(speed_hz: float, dampers: list[float] = DAMPERS) -> LinearSystem:
    return linear_system(config.load("ground_resonance", {"rigid_blade.lag_damping_nms_rad": dampers}), speed_hz)


def assert_same_set(a: np.ndarray, b: np.ndarray, rtol: float) -> None:
    """Every value of ``a`` has one of ``b`` within rtol (relative, at least 1e-3 of the largest), as many."""
    assert len(a) == len(b)
    scale = max(float(np.max(np.abs(a))), 1e-300)
    for x in a:
        assert np.min(np.abs(b - x)) <= rtol * max(abs(x), 1e-3 * scale), x


# ---- MBC: refused in one line --------------------------------------------------------------------


def test_mbc_refuses_a_dissimilar_rotor_in_one_line(capsys, tmp_path, monkeypatch) -> None:
    """``h9 modes ... --analysis mbc`` on the rotor with one damper out: exit 2, one line that says MBC is
    exact only for identical blades and points to --analysis floquet. ``h9 campbell`` gives the same line
    before any point runs. Equal entries are identical blades: MBC runs."""
    code, out, err = run(capsys, "modes", "ground_resonance", "--analysis", "mbc", "--speed", "3", "--set", ONE_OUT)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert err.startswith("h9: error: --analysis mbc: MBC is exact only for identical blades")
    assert err.rstrip().endswith("(--analysis floquet)")

    def no_points(*args: object, **kwargs: object) -> None:
        raise AssertionError("a sweep point ran before the refusal")

    monkeypatch.setattr(fan, "run_tasks", no_points)
    code, _, sweep_err = run(capsys, "campbell", "ground_resonance", "--analysis", "mbc", "--speeds", "1:3:1",
                             "--set", ONE_OUT, "--out", str(tmp_path), "--quiet")
    assert code == 2 and sweep_err == err and not (tmp_path / "campbell.csv").exists()
    code, _, err = run(capsys, "modes", "ground_resonance", "--analysis", "mbc", "--speed", "3",
                       "--set", "rigid_blade.lag_damping_nms_rad=[3000,3000,3000,3000,3000]")
    assert code == 0 and err == ""


def test_mbc_refusal_comes_from_the_system_not_the_command_line() -> None:
    """The library refuses by ``meta["identical_blades"]``; without the mark the time-variance check still
    catches the dissimilar blades; the transform itself (Floquet's fixed-frame coordinates) is still built."""
    system = ground_resonance(3.0)
    assert system.meta["identical_blades"] is False
    with pytest.raises(NotApplicable, match="^MBC is exact only for identical blades"):
        analyse(system, "mbc")
    unmarked = system.with_matrices(system.M, system.D, system.K, at_azimuth=system.at_azimuth,
                                    meta={k: v for k, v in system.meta.items() if k != "identical_blades"})
    with pytest.raises(NotApplicable, match="not time-invariant"):
        analyse(unmarked, "mbc")
    assert mbc.transform_unsuitable(system) is None and mbc.transform(system).shape == (7, 7)


# ---- frozen: a warning where the damping means nothing ----------------------------------------------

FROZEN_NOTE = "is no stability answer"


def frozen_json(capsys, *argv: str) -> tuple[list[str], list[str]]:
    """(warnings in the JSON, stderr lines) of ``h9 modes ... --format json``."""
    code, out, err = run(capsys, "modes", *argv, "--format", "json")
    assert code == 0
    return json.loads(out)["warnings"], err.splitlines()


@pytest.mark.parametrize("argv, what", [
    (["ground_resonance", "--speed", "3", "--set", ONE_OUT], "dissimilar blades"),
    (["ground_resonance", "--speed", "3", "--set", "rotor.n_blades=2"], "2 blades"),
    (["h9", "--speed", "6", "--n", "10", "--set", "rotor.n_blades=1"], "1 blade"),
], ids=["dissimilar", "two-blades", "one-bladed-h9"])
def test_frozen_on_a_moving_hub_warns_once_on_stderr_and_in_json(capsys, argv: list[str], what: str) -> None:
    found, lines = frozen_json(capsys, *argv)
    assert len(found) == 1 and lines == [f"h9: warning: {found[0]}"]
    assert f"rotor with {what} on a moving hub {FROZEN_NOTE}" in found[0]
    assert found[0].endswith("use --analysis floquet")


@pytest.mark.parametrize("argv", [
    ["ground_resonance", "--speed", "3"],
    ["ground_resonance", "--speed", "3", "--set", "rigid_blade.lag_damping_nms_rad=[3000,3000,3000,3000,3000]"],
    ["blade_articulated", "--speed", "6", "--n", "6", "--set", "rotor.n_blades=2"],
    ["blade_articulated", "--speed", "6", "--n", "6", "--set", "rotor.n_blades=3",
     "--set", "blade.lag_damper_nms_rad=[0,2000,0]"],
], ids=["identical", "identical-by-list", "two-blades-fixed-hub", "dissimilar-fixed-hub"])
def test_no_frozen_warning_for_identical_blades_or_a_fixed_hub(capsys, argv: list[str]) -> None:
    """Identical blades (3 or more), and blades on a fixed hub, dissimilar or few: the frozen analysis is exact
    in the rotating frame or at least time-invariant in MBC: no warning."""
    assert frozen_json(capsys, *argv) == ([], [])


def test_the_frozen_answer_of_a_one_bladed_rotor_misses_its_instability() -> None:
    """Why the warning: the one-bladed ground-resonance rotor without any damper at 2 Hz. Frozen at one azimuth
    its eigenvalues are imaginary (|Re| < 1e-9: neutrally stable); the monodromy matrix of the periodic system,
    integrated independently of h9's Floquet (scipy DOP853 on at_azimuth's state matrices), has a multiplier
    outside the unit circle (it grows), as Floquet says."""
    cfg = config.load("ground_resonance", {"rotor.n_blades": 1, "rigid_blade.lag_damping_nms_rad": 0.0,
                                           "hub_support.damping_x_ns_m": 0.0, "hub_support.damping_y_ns_m": 0.0})
    system = linear_system(cfg, 2.0)
    with pytest.warns(AnalysisWarning, match="1 blade on a moving hub"):
        lam = analyse(system, "frozen").eigenvalues
    assert np.max(np.abs(lam.real)) < 1e-9
    growth = math.log(np.max(np.abs(np.linalg.eigvals(monodromy_reference(system))))) * system.omega_rad_s / (
        2 * math.pi)
    assert growth > 0.1
    assert np.max(analyse(system, "floquet").eigenvalues.real) == pytest.approx(growth, rel=1e-7)


def test_campbell_carries_the_warning_out_of_the_workers_once(capsys, tmp_path) -> None:
    """A frozen sweep of the two-bladed ground-resonance rotor on two worker processes: the warning once on
    stderr and in campbell.json, also when every point comes from the cache; none for the identical rotor."""
    argv = ["campbell", "ground_resonance", "--set", "rotor.n_blades=2", "--speeds", "1:3:1", "--jobs", "2",
            "--out", str(tmp_path / "two"), "--quiet"]
    for _ in range(2):
        code, _, err = run(capsys, *argv)
        assert code == 0 and err.count("h9: warning:") == 1 and "2 blades on a moving hub" in err
        note = json.loads((tmp_path / "two" / "campbell.json").read_text())["warnings"]
        assert len(note) == 1 and f"h9: warning: {note[0]}\n" in err
    assert "3 from the cache" in err
    code, _, err = run(capsys, "campbell", "ground_resonance", "--speeds", "1:3:1", "--out", str(tmp_path / "five"),
                       "--quiet")
    assert code == 0 and "h9: warning" not in err
    assert json.loads((tmp_path / "five" / "campbell.json").read_text())["warnings"] == []


def test_frozen_caveat_needs_fixed_frame_dofs_and_blades() -> None:
    """The rule on systems without a command line: the rotor with one damper out warns, its multiblade
    system (no blade DOFs left) and the same blades on a fixed hub (no fixed-frame DOFs) do not."""
    system = ground_resonance(3.0)
    assert "dissimilar blades" in frozen.caveat(system)
    identical = ground_resonance(3.0, [3000.0] * 5)
    assert frozen.caveat(identical) is None and frozen.caveat(mbc.mbc_system(identical)) is None
    b = np.flatnonzero(system.blade_index >= 0)
    dofs = Dofs(tuple(np.asarray(system.dof_labels)[b]), tuple(np.asarray(system.dof_family)[b]),
                system.blade_index[b], system.blade_dof[b], system.dof_position_m[b])
    hub_fixed = LinearSystem(*(a[np.ix_(b, b)] for a in (system.M, system.D, system.K)), dofs, system.omega_rad_s,
                             system.blade_azimuths_rad, dict(system.meta))
    assert frozen.caveat(hub_fixed) is None


# ---- Floquet on dissimilar rotors ---------------------------------------------------------------


def monodromy_reference(system: LinearSystem) -> np.ndarray:
    """Phi(T) by scipy's DOP853 (rtol 1e-12) on the state matrices of ``system.at_azimuth`` (no Fourier fit,
    no Magnus)."""
    w = system.omega_rad_s
    n2 = 2 * system.n_dof
    psi0 = system.blade_azimuths_rad[0]

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        return (system.at_azimuth(psi0 + w * t).state_matrix() @ y.reshape(n2, n2)).ravel()

    sol = solve_ivp(rhs, (0.0, 2 * math.pi / w), np.eye(n2).ravel(), method="DOP853", rtol=1e-12, atol=1e-12)
    return sol.y[:, -1].reshape(n2, n2)


def test_floquet_modes_of_the_rotor_with_one_damper_out(capsys) -> None:
    """``h9 modes models/ground_resonance.toml --analysis floquet`` with one damper out at 3 Hz (ground
    resonance): every mode has real_per_s, no warning, and e^{lambda T} of all its exponents are the
    multipliers of the independently integrated monodromy matrix (1e-8); the largest real_per_s is the growth
    ln(max |mu|) / T > 0."""
    code, out, err = run(capsys, "modes", "models/ground_resonance.toml", "--analysis", "floquet", "--speed", "3",
                         "--set", ONE_OUT, "--format", "json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert doc["warnings"] == [] and all(isinstance(m["real_per_s"], float) for m in doc["modes"])
    system = ground_resonance(3.0)
    period = 2 * math.pi / system.omega_rad_s
    mu = np.linalg.eigvals(monodromy_reference(system))
    lam = np.array([complex(m["real_per_s"], 2 * math.pi * m["frequency_hz"]) for m in doc["modes"]])
    pairs = np.concatenate([lam, lam[lam.imag != 0].conj()])
    assert_same_set(np.exp(pairs * period), mu, 1e-8)
    growth = math.log(np.max(np.abs(mu))) / period
    assert growth > 0.1 and max(m["real_per_s"] for m in doc["modes"]) == pytest.approx(growth, rel=1e-8)


def test_floquet_of_nearly_identical_blades_is_mbc_of_identical_ones() -> None:
    """Floquet is continuous in the dissimilarity: with blade 5's damper 1e-6 larger the multipliers e^{lambda T}
    are those of MBC (a different method) on five equal dampers to 1e-6 (measured 3e-7, the dissimilarity's
    own effect). Not the fixed-frame frequencies: the collective and reactionless lag modes, one multiplier
    for identical blades, split into modes of mixed harmonics."""
    exact = analyse(ground_resonance(3.0, [3000.0] * 5), "mbc").eigenvalues
    near = analyse(ground_resonance(3.0, [3000.0] * 4 + [3000.0 * (1 + 1e-6)]), "floquet").eigenvalues
    period = 2 * math.pi / (2 * math.pi * 3.0)
    assert_same_set(np.exp(near * period), np.exp(exact * period), 1e-6)


def perturbed_floquet(cfg: config.ModelConfig, speed_hz: float) -> LinearSystem:
    """A picklable builder: the FEM side with every entry of M, D, K at every azimuth scaled by 1 + 1e-13 r
    (r in [-1, 1], M symmetric; the same r at every azimuth, so the coefficients stay periodic)."""
    rng = np.random.default_rng(7)
    n = linear_system(cfg, speed_hz).n_dof
    r = {name: rng.uniform(-1.0, 1.0, (n, n)) for name in "MDK"}
    r["M"] = 0.5 * (r["M"] + r["M"].T)

    def perturb(s: LinearSystem) -> LinearSystem:
        return s.with_matrices(*(getattr(s, x) * (1.0 + 1e-13 * r[x]) for x in "MDK"),
                               at_azimuth=lambda psi: perturb(s.at_azimuth(psi)))

    return perturb(linear_system(cfg, speed_hz))


def test_floquet_sweep_of_the_rotor_with_one_damper_out(capsys, tmp_path) -> None:
    """``h9 campbell models/ground_resonance.toml --analysis floquet`` with one damper out: real_per_s in every
    row, the largest at each speed the growth of a single Floquet point; from matrices perturbed by 1e-13 the
    same tracks and labels (nothing decided by round-off)."""
    code, _, err = run(capsys, "campbell", "models/ground_resonance.toml", "--analysis", "floquet", "--speeds",
                       "2:4:0.5", "--set", ONE_OUT, "--out", str(tmp_path), "--quiet", "--no-cache")
    assert code == 0 and "h9: warning" not in err
    rows = list(csv.DictReader((tmp_path / "campbell.csv").open()))
    speeds = sorted({float(r["speed_hz"]) for r in rows})
    assert speeds == [2.0, 2.5, 3.0, 3.5, 4.0] and all(r["real_per_s"] != "" for r in rows)
    for s in (2.0, 4.0):
        top = max(float(r["real_per_s"]) for r in rows if float(r["speed_hz"]) == s)
        assert top == pytest.approx(float(np.max(analyse(ground_resonance(s), "floquet").eigenvalues.real)),
                                    rel=1e-9, abs=1e-12)
    cfg = config.load("ground_resonance", {"rigid_blade.lag_damping_nms_rad": DAMPERS})
    keys = []
    for builder in (None, perturbed_floquet):
        sweep = campbell(cfg, [2.0, 2.5, 3.0, 3.5, 4.0], analysis="floquet", n_modes=7, progress=False,
                         builder=builder)
        keys.append([(r["speed_hz"], r["track"], r["label"], r["rotor_class"]) for r in sweep.cases[0].rows()])
    assert keys[0] == keys[1]


def test_floquet_leaves_out_what_round_off_hides() -> None:
    """Lag dampers of 3e5 N m s/rad (overdamped lag hinges, Re lambda near -300 1/s) at 3 Hz: their multipliers
    (e^{-100}) are round-off of the monodromy matrix. Floquet leaves them out with a warning; what it keeps are
    the MBC eigenvalues (5e-8), and MBC has no other mode that decays by less than e^-18 per revolution."""
    system = ground_resonance(3.0, [3.0e5] * 5)
    period = 2 * math.pi / system.omega_rad_s
    with pytest.warns(AnalysisWarning, match="leaves out the modes that decay by more than a factor 1e\\+10"):
        kept = analyse(system, "floquet").eigenvalues
    exact = analyse(system, "mbc").eigenvalues
    assert len(kept) < len(exact) and np.min(exact.real) * period < math.log(floquet.MULTIPLIER_FLOOR)
    assert np.all(kept.real * period >= math.log(floquet.MULTIPLIER_FLOOR) - 1.0)
    slow = exact[exact.real * period > -18.0]
    assert_same_set(kept[kept.real * period > -18.0], slow, 5e-8)


# ---- the blade reduction of dissimilar blades --------------------------------------------------------


def reference_basis(system: LinearSystem, n_modes: int) -> np.ndarray:
    """The reduction basis of identical blades as it was before issue 14 (blade 1's lowest ``n_modes`` modes
    by frequency, M-orthonormalised real and imaginary parts, the same for every blade), written out."""
    bi, bd = np.asarray(system.blade_index), np.asarray(system.blade_dof)
    ref = np.flatnonzero(bi == 0)
    ref = ref[np.argsort(bd[ref])]
    M, D, K = (a[np.ix_(ref, ref)] for a in (system.M, system.D, system.K))
    blade = LinearSystem(M, D, K, Dofs.blade(tuple(str(i) for i in ref), tuple(np.asarray(system.dof_family)[ref]),
                                             np.full(len(ref), np.nan)))
    shapes = solve(blade, min(n_modes, len(ref)), method="dense").shapes
    L = np.linalg.cholesky(0.5 * (M + M.T))
    u, sv, _ = np.linalg.svd(L.T @ np.hstack([shapes.real, shapes.imag]), full_matrices=False)
    phi = sla.solve_triangular(L.T, u[:, sv > 1e-8 * sv[0]], lower=False)
    fixed = np.flatnonzero(bi < 0)
    basis = np.zeros((system.n_dof, len(fixed) + system.n_blades * phi.shape[1]))
    basis[fixed, np.arange(len(fixed))] = 1.0
    for k in range(system.n_blades):
        rows = [np.flatnonzero((bi == k) & (bd == j))[0] for j in bd[ref]]
        basis[np.ix_(rows, len(fixed) + k * phi.shape[1] + np.arange(phi.shape[1]))] = phi
    return basis


@pytest.mark.parametrize("model, overrides, speed_hz, n_modes", [
    ("h9", {}, 6.0, 6),
    ("h9", {}, 0.0, 4),
    ("blade_articulated", {"rotor.n_blades": 3}, 6.0, 8),
], ids=["h9-6Hz", "h9-at-rest", "fixed-hub"])
def test_identical_blades_keep_the_reduction_as_it_was(model: str, overrides: dict, speed_hz: float,
                                                       n_modes: int) -> None:
    """Identical blades: the basis is bitwise the one of the algorithm before issue 14, and marking the same
    system dissimilar (every blade then its own group, computed once) changes nothing."""
    system = linear_system(config.load(model, overrides), speed_hz)
    red = reduction.reduce(system, n_modes)
    assert np.array_equal(red.meta["reduction_basis"], reference_basis(system, n_modes))
    marked = system.with_matrices(system.M, system.D, system.K, meta={**system.meta, "identical_blades": False})
    again = reduction.reduce(marked, n_modes)
    for x in ("M", "D", "K"):
        assert np.array_equal(getattr(again, x), getattr(red, x)), x


@pytest.fixture(scope="module")
def damped_fixed_hub() -> LinearSystem:
    """Three articulated FEM blades on a fixed hub at 6 Hz, lag dampers of 2000 N m s/rad on blades 1 and 2."""
    cfg = config.load("blade_articulated", {"rotor.n_blades": 3, "blade.lag_damper_nms_rad": [2000.0, 2000.0, 0.0]})
    return linear_system(cfg, 6.0)


def test_each_distinct_blade_keeps_its_own_modes(damped_fixed_hub: LinearSystem) -> None:
    """Blades on a fixed hub are uncoupled, so the system's modes are the blades' own: with every distinct
    blade on its own basis of R = 6 modes, the reduced system has each blade's 6 slowest modes (from that
    blade's blocks alone) to 1e-7 (measured 9e-9: the reduction sets round-off entries of the projected
    matrices to 0). Blade 1's basis for every blade (the identical-blade reduction) misses the undamped
    blade's by more than 10 times that (measured 2.3e-5); the damped blades share one basis."""
    system = damped_fixed_hub
    assert system.meta["identical_blades"] is False

    def own_modes(k: int) -> np.ndarray:
        idx = np.flatnonzero(system.blade_index == k)
        blade = LinearSystem(*(a[np.ix_(idx, idx)] for a in (system.M, system.D, system.K)),
                             Dofs.blade(tuple(map(str, idx)), ("F",) * len(idx), np.zeros(len(idx))))
        lam = np.linalg.eigvals(blade.state_matrix())
        lam = lam[lam.imag >= 0]
        return lam[np.argsort(np.abs(lam))][:6]

    def worst(red: LinearSystem, k: int) -> float:
        """Largest error of blade k's own modes in ``red``, relative to 1e-7 or, under the round-off switch,
        the physical sensitivity of a mode to it (3 delta omega_s^2 / (2 |lambda|^2), omega_s = 1e4 rad/s,
        as tests/test_canonical.py measured; here both sides are perturbed)."""
        got = np.linalg.eigvals(red.state_matrix())
        return max(float(np.min(np.abs(got - x)) / abs(x)) / max(1e-7, 3 * 2 * perturbation_rtol() * 1e8 / (
            2 * abs(x) ** 2)) for x in own_modes(k) if abs(x) > 1e-3)

    red = reduction.reduce(system, 6)
    assert max(worst(red, k) for k in range(3)) < 1.0
    one_basis = reduction.reduce(system.with_matrices(system.M, system.D, system.K,
                                                      meta={**system.meta, "identical_blades": True}), 6)
    assert worst(one_basis, 2) > 10.0
    B, r = red.meta["reduction_basis"], red.meta["reduced_blade_modes"]
    blocks = [B[np.ix_(system.blade_index == k, np.arange(k * r, (k + 1) * r))] for k in range(3)]
    assert np.array_equal(blocks[0], blocks[1]) and not np.allclose(blocks[0], blocks[2])


def test_floquet_of_the_reduced_dissimilar_blades_is_exact(damped_fixed_hub: LinearSystem) -> None:
    """Blades on a fixed hub are time-invariant in the rotating frame (frozen exact), dissimilar or not:
    Floquet in the rotating frame on the reduced system (R = 4) gives its frozen eigenvalues to 1e-8, all
    that decay by less than e^-18 per revolution (faster ones may be left out: round-off of Phi)."""
    red = reduction.reduce(damped_fixed_hub, 4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AnalysisWarning)  # overdamped hinge modes may be left out
        got = analyse(red, "floquet", frame="rotating").eigenvalues
    exact = analyse(red, "frozen").eigenvalues
    period = 2 * math.pi / red.omega_rad_s
    slow = exact[exact.real * period > -18.0]
    assert len(slow) >= 20
    for x in got:
        assert np.min(np.abs(exact - x)) <= 1e-8 * max(abs(x), 1.0), x
    for x in slow:
        assert np.min(np.abs(got - x)) <= 1e-8 * max(abs(x), 1.0), x


def test_reduction_to_every_blade_dof_is_the_full_floquet() -> None:
    """R = all blade DOFs (the rigid-blade rotor: one per blade, one damper out) is a change of coordinates:
    Floquet of the reduced system, fixed frame, equals the full one to 1e-10. The blades' inertias are equal,
    so every blade's basis is the same 1 / sqrt(I), of the same sign (blade 5's aligned to blade 1's)."""
    system = ground_resonance(3.0)
    red = reduction.reduce(system, 1)
    assert red.n_dof == system.n_dof
    np.testing.assert_allclose(analyse(red, "floquet").eigenvalues, analyse(system, "floquet").eigenvalues,
                               rtol=1e-10)
    np.testing.assert_allclose(analyse(system, "floquet", blade_modes=1).eigenvalues,
                               analyse(system, "floquet").eigenvalues, rtol=1e-10)
    B = red.meta["reduction_basis"][2:, 2:]
    assert np.count_nonzero(B - np.diag(np.diag(B))) == 0
    np.testing.assert_allclose(np.diag(B), np.diag(B)[0], rtol=1e-12)  # M perturbed by 1e-13 under --perturb


def test_reduction_leaves_out_relaxation_modes_of_a_large_lag_damper() -> None:
    """A 20 000 N m s/rad lag damper gives the hub-fixed blade a relaxation mode (-186 rad/s) whose shape is
    stiff (Rayleigh frequency 1.2e7 rad/s); in the basis it became a spurious 1.2e7 rad/s oscillator of the
    reduced H9 (Floquet refused: millions of steps). Without it the reduced system's fastest mode is that of
    its blade modes, and its MBC growth rate is the full system's."""
    system = linear_system(config.load("h9", {"blade.lag_damper_nms_rad": 20000.0}), 6.0)
    reduced = reduction.reduce(system, 6)
    fastest = np.max(np.abs(np.linalg.eigvals(reduced.state_matrix())))
    assert fastest < 1e5
    growth = [float(np.max(analyse(s, "mbc").eigenvalues.real)) for s in (reduced, system)]
    assert growth[1] > 0.2  # still ground-resonance unstable: a real number to compare
    assert abs(growth[0] / growth[1] - 1) < 5e-3  # measured 2.5e-3 at R = 4, 6.9e-4 at R = 6, 1.0e-4 at R = 8
