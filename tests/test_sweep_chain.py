"""Sweep machinery on a small synthetic rotor model: cases, shortcut, cache and resume, executors, output.

``chain`` is a three-DOF "blade" (flap F, lag L, torsion T) per blade whose flap frequency rises with
the rotor speed and crosses the lag and torsion frequencies; ``rotor.pitch_deg`` couples the DOFs
elastically (veering), ``rotor.delta3_deg`` gyroscopically. Its matrices are exactly quadratic in
Omega. The other tests (tests/test_tracking.py) import it.
"""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from h9 import config
from h9.config import ConfigError
from h9.linear import Dofs, LinearSystem
from h9.sweep import campbell, grid, load_study, parse_sets, parse_speeds, parse_values, write
from h9.sweep.cache import Cache
from h9.sweep.executors import RunStats, run_tasks
from h9.sweep.points import PointTask, SpeedPolynomial, default_builder

MODEL = Path(__file__).resolve().parents[1] / "models" / "blade_articulated.toml"
TWO_PI = 2 * math.pi
F0, L0, T0 = 2.0, 5.0, 6.0  # Hz at rest
FLAP_SLOPE = 1.1  # flap frequency ~ 1.1/rev at high speed


def chain_matrices(cfg: config.ModelConfig, speed_hz: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    om = TWO_PI * speed_hz
    eps = 0.15 * math.sin(math.radians(cfg.rotor.pitch_deg))
    g = 0.2 * math.sin(math.radians(cfg.rotor.delta3_deg))
    k = np.diag([(TWO_PI * F0) ** 2 + (FLAP_SLOPE * om) ** 2, (TWO_PI * L0) ** 2, (TWO_PI * T0) ** 2])
    k[0, 1] = k[1, 0] = k[0, 2] = k[2, 0] = eps * (TWO_PI * L0) ** 2
    d = om * np.array([[0.0, g, 0.0], [-g, 0.0, 0.0], [0.0, 0.0, 0.0]])
    return np.eye(3), d, k


def chain(cfg: config.ModelConfig, speed_hz: float) -> LinearSystem:
    """``rotor.n_blades`` identical uncoupled copies of the three-DOF blade."""
    m, d, k = chain_matrices(cfg, speed_hz)
    n = cfg.rotor.n_blades
    eye = np.eye(n)
    return LinearSystem(
        M=np.kron(eye, m), D=np.kron(eye, d), K=np.kron(eye, k),
        dofs=Dofs.blade(("flap", "lag", "torsion"), ("F", "L", "T"), [1.0, 1.0, 1.0]).on_blades(n),
        omega_rad_s=TWO_PI * speed_hz, blade_azimuths_rad=tuple(TWO_PI * b / n for b in range(n)),
    )


GATE: Path | None = None
"""Set (to a cache directory) in the kill-and-resume test's child process only: see :func:`gated_chain`."""
GATE_AT = 4


def gated_chain(cfg: config.ModelConfig, speed_hz: float) -> LinearSystem:
    """``chain``; with GATE set, a build that finds GATE_AT results cached there says so on stdout and waits
    to be killed (the kill-and-resume test, synchronised by the cache's state instead of by sleeps)."""
    if GATE is not None and len(_cached(GATE)) >= GATE_AT:
        print("gated", flush=True)
        threading.Event().wait()
    return chain(cfg, speed_hz)


def _cached(cache_dir: Path) -> list[Path]:
    """The results in a cache directory (not a result being written: those are hidden ``.KEY.PID.tmp.npz``)."""
    return [p for p in cache_dir.glob("*.npz") if not p.name.startswith(".")]


def cubic_chain(cfg: config.ModelConfig, speed_hz: float) -> LinearSystem:
    """Not quadratic in Omega: the shortcut must refuse it."""
    s = chain(cfg, speed_hz)
    K = s.K.copy()
    K[0, 0] += 0.01 * (TWO_PI * speed_hz) ** 3
    return s.with_matrices(s.M, s.D, K)


@pytest.fixture(scope="module")
def cfg() -> config.ModelConfig:
    return config.load(MODEL).replace(**{"rotor.pitch_deg": 0.0, "rotor.delta3_deg": 0.0})


# ---------------------------------------------------------------------------------------------- cases


def test_parse_speeds_includes_both_ends():
    np.testing.assert_allclose(parse_speeds("0:8:0.1"), np.arange(81) * 0.1, atol=1e-12)
    assert len(parse_speeds("0:8:0.1")) == 81
    np.testing.assert_allclose(parse_speeds("1,2.5,6"), [1, 2.5, 6])


@pytest.mark.parametrize("bad", ["8:0:0.1", "0:1:0", "0:1", "a:b:c", "-1:2:1", "1,x"])
def test_parse_speeds_rejects(bad):
    with pytest.raises(ConfigError, match="--speeds"):
        parse_speeds(bad)


def test_value_lists_and_grid():
    assert parse_values("0,-15,-30") == [0, -15, -30]
    assert parse_values("[1, 2],[3, 4]") == [[1, 2], [3, 4]]
    assert parse_values('"a,b",isotropic') == ["a,b", "isotropic"]
    sets = parse_sets(["suspension.factor=1,10,100", "rotor.delta3_deg=0,-15"])
    cases = grid(sets)
    assert len(cases) == 6
    assert cases[0].overrides == {"suspension.factor": 1, "rotor.delta3_deg": 0}
    assert cases[-1].name == "suspension.factor=100,rotor.delta3_deg=-15"
    with pytest.raises(ConfigError, match="--set"):
        parse_sets(["rotor.pitch_deg"])


def test_study_file(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(f'model = "{MODEL}"\nspeeds = "0:2:0.5"\nmethod = "fem"\n'
                     '[[case]]\nname = "a15"\nset = { "rotor.pitch_deg" = 15.0 }\n'
                     '[grid]\n"rotor.delta3_deg" = [0.0, -30.0]\n')
    s = load_study(study)
    assert s.model == MODEL.resolve()
    np.testing.assert_allclose(s.speeds_hz, [0, 0.5, 1, 1.5, 2])
    assert [c.name for c in s.cases] == ["a15", "rotor.delta3_deg=0.0", "rotor.delta3_deg=-30.0"]
    assert s.options == {"method": "fem"}
    study.write_text('model = "x.toml"\nspeeds = "0:1:1"\nfoo = 1\n')
    with pytest.raises(ConfigError, match="foo"):
        load_study(study)
    study.write_text('model = "nope.toml"\nspeeds = "0:1:1"\n')
    with pytest.raises(ConfigError, match="study.toml: model: model file .*nope.toml not found"):
        load_study(study)
    for bad, key in (('labels = "paperish"', "labels"), ('analysis = "floq"', "analysis"), ("n_modes = 0", "n_modes"),
                     ('n_modes = "30"', "n_modes")):
        study.write_text(f'model = "x.toml"\nspeeds = "0:1:1"\n{bad}\n')
        with pytest.raises(ConfigError, match=f"study.toml: {key}:"):
            load_study(study)


# ------------------------------------------------------------------------------------------- shortcut


@pytest.mark.parametrize("which", ["chain", "fem_blade"])
def test_shortcut_reproduces_direct_build(cfg, which):
    """K = K0 + Omega^2 K2, D = Omega G: the fitted matrices and eigenvalues equal a direct build."""
    if which == "chain":
        build, c = chain, cfg.replace(**{"rotor.pitch_deg": 20.0, "rotor.delta3_deg": -30.0})
    else:
        build, c = default_builder("fem"), config.load(MODEL)
    poly = SpeedPolynomial.fit(build, c, 8.0)
    assert poly is not None
    for speed in (0.7, 5.55, 9.3):  # inside and beyond the fit range
        exact, fit = build(c, speed), poly.at(speed)
        assert poly.error(exact) < 1e-10
        with threadpool_limits(1, user_api="blas"):
            a, b = (np.linalg.eigvals(s.state_matrix()) for s in (exact, fit))
        a, b = a[np.argsort(a.imag)], b[np.argsort(b.imag)]
        np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-9 * np.max(np.abs(a)))


def test_shortcut_refuses_non_quadratic_model(cfg):
    assert SpeedPolynomial.fit(cubic_chain, cfg, 8.0) is None
    fan = campbell(cfg, parse_speeds("0:4:1"), builder=cubic_chain, n_modes=3, progress=False)
    assert fan.meta["points"]["by_shortcut"] == 0
    k00 = (TWO_PI * F0) ** 2 + (FLAP_SLOPE * TWO_PI * 4) ** 2 + 0.01 * (TWO_PI * 4) ** 3
    top = fan.cases[0].values("frequency_hz")[:, -1]
    assert np.min(np.abs(top - math.sqrt(k00) / TWO_PI)) < 1e-9


# -------------------------------------------------------------------------------- cache and executors


def _tasks(cfg, speeds, builder=chain):
    return [PointTask(cfg, float(s), builder, "frozen", 3, float(max(speeds)), False) for s in speeds]


def _freqs(results):
    return np.array([r.modes.frequency_hz for r in results])


def test_cache_reuses_only_identical_configuration(cfg, tmp_path):
    speeds = parse_speeds("0:3:1")
    cache = Cache(tmp_path)
    first, again, changed = RunStats(), RunStats(), RunStats()
    a = run_tasks(_tasks(cfg, speeds), cache=cache, progress=False, stats=first)
    b = run_tasks(_tasks(cfg, speeds), cache=cache, progress=False, stats=again)
    c2 = cfg.replace(**{"rotor.pitch_deg": 10.0})
    c = run_tasks(_tasks(c2, speeds), cache=cache, progress=False, stats=changed)
    assert (first.computed, first.cached) == (4, 0)
    assert (again.computed, again.cached) == (0, 4)
    assert (changed.computed, changed.cached) == (4, 0)
    np.testing.assert_array_equal(_freqs(a), _freqs(b))
    assert not np.allclose(_freqs(a), _freqs(c))
    other = run_tasks(_tasks(cfg, speeds)[:1], cache=cache, progress=False, stats=RunStats())
    assert other[0].modes.labels == a[0].modes.labels


KILL_SCRIPT = """
import sys
from pathlib import Path
sys.path.insert(0, {tests!r})
from h9 import config
from h9.sweep import campbell, parse_speeds
import test_sweep_chain
test_sweep_chain.GATE = Path({cache!r})
cfg = config.load({model!r}).replace(**{{"rotor.pitch_deg": 0.0, "rotor.delta3_deg": 0.0}})
campbell(cfg, parse_speeds("0:5.5:0.5"), builder=test_sweep_chain.gated_chain, n_modes=3, shortcut=False,
         refine=0, cache_dir={cache!r}, progress=False)
"""


def test_killed_sweep_resumes_with_only_missing_points(cfg, tmp_path):
    """SIGKILL a running sweep; the rerun computes exactly the points the cache does not hold.

    The child stops itself once GATE_AT of its 12 points are cached (gated_chain) and says so; only then is
    it killed, so the cache holds exactly GATE_AT results whatever the machine's load (no sleeps, no clock)."""
    cache_dir = tmp_path / "cache"
    script = KILL_SCRIPT.format(tests=str(Path(__file__).parent), model=str(MODEL), cache=str(cache_dir))
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    try:
        for line in proc.stdout:  # blocks until the child says it is at the gate, or ends
            if line.strip() == "gated":
                break
        else:
            pytest.fail(f"the sweep ended (exit {proc.wait()}) before {GATE_AT} points were cached")
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        proc.stdout.close()
    assert proc.returncode == -signal.SIGKILL
    assert len(_cached(cache_dir)) == GATE_AT
    fan = campbell(cfg, parse_speeds("0:5.5:0.5"), builder=gated_chain, n_modes=3, shortcut=False, refine=0,
                   cache_dir=cache_dir, progress=False)
    assert fan.meta["points"]["cached"] == GATE_AT
    assert fan.meta["points"]["computed"] == 12 - GATE_AT
    assert len(_cached(cache_dir)) == 12
    fresh = campbell(cfg, parse_speeds("0:5.5:0.5"), builder=chain, n_modes=3, shortcut=False, refine=0,
                     progress=False)
    np.testing.assert_allclose(fan.cases[0].values("frequency_hz"), fresh.cases[0].values("frequency_hz"),
                               rtol=1e-12)


def test_processes_and_dask_give_the_serial_result(cfg):
    distributed = pytest.importorskip("distributed")
    speeds = parse_speeds("0:6:0.5")
    c = cfg.replace(**{"rotor.pitch_deg": 10.0})
    serial = _freqs(run_tasks(_tasks(c, speeds), progress=False))
    procs = _freqs(run_tasks(_tasks(c, speeds), jobs=2, progress=False))
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        on_dask = _freqs(run_tasks(_tasks(c, speeds), scheduler=cluster.scheduler_address, progress=False))
    np.testing.assert_allclose(procs, serial, rtol=1e-12)
    np.testing.assert_allclose(on_dask, serial, rtol=1e-12)


# --------------------------------------------------------------------------------------------- output


def test_campbell_csv_and_metadata(cfg, tmp_path):
    cases = grid(parse_sets(["rotor.pitch_deg=0,20"]))
    fan = campbell(cfg, parse_speeds("0:8:1"), cases=cases, builder=chain, n_modes=3, progress=False)
    csv_path, json_path, lines_path = write(fan, tmp_path)
    assert lines_path.name == "fan_lines.csv"
    rows = list(csv.DictReader(csv_path.open()))
    assert list(rows[0])[:5] == ["speed_hz", "track", "label", "frequency_hz", "damping_ratio"]
    assert len(rows) == 2 * 9 * 3  # cases x requested speeds x modes
    base = [r for r in rows if r["case"] == "rotor.pitch_deg=0" and r["track"] == "1.F"]
    for r in base:  # uncoupled flap DOF: analytic frequency at every speed
        om = TWO_PI * float(r["speed_hz"])
        assert float(r["frequency_hz"]) == pytest.approx(
            math.sqrt((TWO_PI * F0) ** 2 + (FLAP_SLOPE * om) ** 2) / TWO_PI, rel=1e-10)
    meta = json.loads(json_path.read_text())
    assert meta["analysis"] == "frozen" and meta["n_modes"] == 3
    assert meta["config"]["rotor"]["n_blades"] == 1
    assert {"h9", "numpy", "scipy", "python"} <= set(meta["versions"])
    assert [c["set"] for c in meta["cases"]] == [{"rotor.pitch_deg": 0}, {"rotor.pitch_deg": 20}]


def test_rotor_class_of_multiblade_patterns(cfg):
    """Blade amplitudes cos(k psi_b) over five blades: k = 0 collective, 1 and 4 cyclic, 2 and 3
    reactionless; four blades: k = 2 differential. Fewer than three blades: no class."""
    from h9.sweep.points import rotor_class

    for n, expected in ((5, ["collective", "cyclic", "reactionless", "reactionless", "cyclic"]),
                        (4, ["collective", "cyclic", "differential", "cyclic"])):
        system = chain(cfg.replace(**{"rotor.n_blades": n}), 1.0)
        psi = np.repeat(2 * np.pi * np.arange(n) / n, 3)
        shapes = np.column_stack([np.cos(k * psi + 0.3) * np.tile([1.0, 0.2, 0.1], n) for k in range(n)])
        assert list(rotor_class(system, shapes)) == expected
    assert rotor_class(chain(cfg, 1.0), np.ones((3, 2))) == ("", "")
