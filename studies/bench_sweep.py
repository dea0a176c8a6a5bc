"""Benchmark: an H9 frozen fan of 81 speeds x 60 modes, h9's sweep against the plain route.

* h9's path: ``h9.sweep.campbell`` on the FEM H9 with ``jobs`` processes; M, D, K come from the exact
  quadratic-in-speed shortcut (three builds fit M, D, K = X0 + Omega X1 + Omega^2 X2, checked against a
  fourth), each point is a sparse shift-invert eigen-solution of the 60 lowest modes, then tracking.
* The plain route: at each speed build the Exudyn H9 and call
  ``mbs.ComputeODE2Eigenvalues(computeComplexEigenvalues=True, useAbsoluteValues=False)`` (dense,
  all eigenvalues); timed on ``--plain-points`` speeds and extrapolated per point.
* Check: the shortcut's eigenvalues against a direct build at three speeds.

Run: ``python studies/bench_sweep.py [--jobs 2] [--plain-points 3] [--log results/fans/bench_sweep.txt]``;
prints seconds per point and ratio; ``--log`` also adds the lines, dated and with the load average, to the
top of that file (the benchmark's record).
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from h9 import config
from h9.analysis import analyse
from h9.sweep import Fan, campbell, parse_speeds
from h9.sweep.points import SpeedPolynomial, default_builder

SPEEDS = "0:8:0.1"
N_MODES = 60


def plain_point(cfg: config.ModelConfig, speed_hz: float) -> tuple[float, np.ndarray]:
    """Seconds and eigenvalues of one plain Exudyn point (build, nominal equilibrium, eigenvalues)."""
    from h9.mbs.assembly import equilibrium_state
    from h9.mbs.helicopter import helicopter_joints
    from h9.mbs.tree import build, simulation_settings

    t0 = time.perf_counter()
    tree = build(helicopter_joints(cfg, 2 * np.pi * speed_hz))
    equilibrium_state(tree, "nominal")
    values, _ = tree.mbs.ComputeODE2Eigenvalues(simulation_settings(), computeComplexEigenvalues=True,
                                                useAbsoluteValues=False)
    return time.perf_counter() - t0, np.asarray(values)


def shortcut_check(cfg: config.ModelConfig, speeds: list[float]) -> float:
    """Largest relative frequency difference of the lowest 60 modes, shortcut against direct build."""
    build = default_builder("fem")
    poly = SpeedPolynomial.fit(build, cfg, 8.0)
    if poly is None:
        raise SystemExit("the FEM H9 is not exactly quadratic in the rotor speed: no shortcut")
    worst = 0.0
    with threadpool_limits(1, user_api="blas"):
        for s in speeds:
            a = analyse(build(cfg, s), "frozen", N_MODES).frequency_hz
            b = analyse(poly.at(s), "frozen", N_MODES).frequency_hz
            sel = a > 0.5
            worst = max(worst, float(np.max(np.abs(b[sel] - a[sel]) / a[sel])))
    return worst


def timed(cfg: config.ModelConfig, speeds: np.ndarray, n_modes: int, jobs: int,
          refine: int) -> tuple[float, float, Fan]:
    """Wall seconds, CPU seconds (this process and its workers) and the fan of one sweep."""
    c0, t0 = os.times(), time.perf_counter()
    fan = campbell(cfg, speeds, n_modes=n_modes, jobs=jobs, refine=refine, progress=False)
    c1 = os.times()
    cpu = (c1.user + c1.system + c1.children_user + c1.children_system
           - c0.user - c0.system - c0.children_user - c0.children_system)
    return time.perf_counter() - t0, cpu, fan


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--plain-points", type=int, default=3)
    ap.add_argument("--refine", type=int, default=0,
                    help="refinement rounds (0: exactly the 81 points the plain route would compute)")
    ap.add_argument("--log", help="also record the lines at the top of this file (after its first line)")
    args = ap.parse_args()
    lines: list[str] = []

    def report(line: str) -> None:
        print(line, flush=True)
        lines.append(line)

    cfg = config.load("h9")
    speeds = parse_speeds(SPEEDS)

    t_blade, cpu_blade, _ = timed(config.load("blade_articulated"), speeds, 20, args.jobs, args.refine)
    report(f"single blade, 81 speeds x 20 modes, jobs={args.jobs}: {t_blade:.1f} s wall, {cpu_blade:.1f} s CPU")
    t_h9, cpu_h9, fan = timed(cfg, speeds, N_MODES, args.jobs, args.refine)
    pts = fan.meta["points"]
    report(f"h9 sweep: {len(speeds)} speeds x {N_MODES} modes, {pts['computed']} points ({pts['refinement']} "
          f"refinement, {pts['by_shortcut']} by shortcut), jobs={args.jobs}: {t_h9:.1f} s wall, {cpu_h9:.1f} s CPU, "
          f"{t_h9 / len(speeds):.3f} s per requested speed, {sum(fan.meta['flagged'].values())} flagged steps")

    worst = shortcut_check(cfg, [0.7, 3.3, 6.0])
    report(f"shortcut vs direct build, modes above 0.5 Hz at 0.7/3.3/6.0 Hz: max rel. frequency diff {worst:.2e}")

    c0 = os.times()
    plain = [plain_point(cfg, s) for s in np.linspace(1.0, 7.0, args.plain_points)]
    c1 = os.times()
    t_plain = float(np.mean([t for t, _ in plain]))
    cpu_plain = (c1.user + c1.system - c0.user - c0.system) / args.plain_points
    report(f"plain Exudyn route (ComputeODE2Eigenvalues, complex): {t_plain:.2f} s wall, {cpu_plain:.2f} s CPU "
          f"per point ({args.plain_points} points), {len(plain[0][1])} eigenvalues each")
    report(f"projected plain 81-speed fan: {t_plain * len(speeds):.0f} s wall; ratio plain/h9 = "
          f"{t_plain * len(speeds) / t_h9:.1f}x (wall), {cpu_plain * len(speeds) / cpu_h9:.1f}x (CPU)")
    if args.log:
        _record(Path(args.log), lines, args)


def _record(path: Path, lines: list[str], args: argparse.Namespace) -> None:
    """Insert a dated section with ``lines`` below the first line of ``path`` (newest first)."""
    old = path.read_text().splitlines() if path.exists() else [f"# studies/bench_sweep.py, {os.cpu_count()} cores"]
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    section = [f"## {stamp}, --jobs {args.jobs} --plain-points {args.plain_points}, load average {load}", *lines, ""]
    rest = "\n".join(old[1:]).strip("\n")
    path.write_text("\n".join([old[0], "", *section, rest]).rstrip("\n") + "\n")


if __name__ == "__main__":
    main()
