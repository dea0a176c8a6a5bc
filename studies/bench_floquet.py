"""Benchmark: Floquet on dissimilar rotors (issue 14), against its targets.

* Rigid blades: the ground-resonance rotor with one lag damper out (``rigid_blade.lag_damping_nms_rad =
  [3000, 3000, 3000, 3000, 0]``, 7 DOFs): one whole Floquet point (``linear_system`` + ``analyse(...,
  "floquet")``: build, fit of the periodic coefficients, monodromy, exponents) at every speed of its fan's
  range, 1 ... 7 Hz; best of ``--repeat`` per speed. Target: at most 0.1 s per speed.
* The FEM H9 with a lag damper of DAMPER_NMS_RAD on blades 1 to 4 and none on blade 5
  (``blade.lag_damper_nms_rad``), at 6 Hz, blades reduced to R = 6 hub-fixed modes (``--blade-modes 6``):
  the whole point once (build + ``analyse(..., "floquet", blade_modes=6)``), then its parts. Target: at
  most 60 s.

Single-threaded BLAS (as the sweeps run). Prints the numbers and the targets; ``--log`` also adds them,
dated and with the load average, to the top of that file (the benchmark's record).

    python studies/bench_floquet.py [--repeat 3] [--log results/stability/bench_floquet.txt]
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings
from pathlib import Path

import numpy as np
from bench_record import Report, record
from threadpoolctl import threadpool_limits

from h9 import config
from h9.analysis import analyse, floquet
from h9.analysis.errors import AnalysisWarning
from h9.analysis.periodic import PeriodicSystem
from h9.analysis.reduction import reduce
from h9.build import linear_system
from h9.modes import from_eigenpairs

RIGID_TARGET_S = 0.1
H9_TARGET_S = 60.0
RIGID_SPEEDS_HZ = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0)
H9_SPEED_HZ = 6.0
BLADE_MODES = 6
DAMPER_NMS_RAD = 1.0e4
"""Lag damper of the H9's blades 1-4 (N m s/rad): 10 % of critical for a blade's first lag mode (1.9 Hz)
on a fixed hub at 6 Hz."""


def rigid_config() -> config.ModelConfig:
    return config.load("ground_resonance", {"rigid_blade.lag_damping_nms_rad": [3000.0] * 4 + [0.0]})


def h9_config() -> config.ModelConfig:
    return config.load("h9", {"blade.lag_damper_nms_rad": [DAMPER_NMS_RAD] * 4 + [0.0]})


def seconds(run: object) -> tuple[float, object]:
    """Wall seconds and result of ``run()``."""
    t0 = time.perf_counter()
    out = run()
    return time.perf_counter() - t0, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs per rigid-rotor speed (the best counts)")
    ap.add_argument("--log", help="also record the lines at the top of this file (after its first line)")
    args = ap.parse_args()
    report = Report()

    warnings.simplefilter("ignore", AnalysisWarning)  # the left-out strongly damped modes are counted below
    with threadpool_limits(1, user_api="blas"):
        cfg = rigid_config()
        best = {}
        for speed in RIGID_SPEEDS_HZ:
            best[speed] = min(seconds(lambda s=speed: analyse(linear_system(cfg, s), "floquet"))[0]
                              for _ in range(args.repeat))
        worst = max(best, key=best.get)
        steps = [floquet.cost(linear_system(cfg, s))[0] for s in RIGID_SPEEDS_HZ]
        report(f"rigid blades (ground_resonance, lag dampers [3000 x 4, 0], 7 DOFs), one Floquet point "
               f"(build included) at {RIGID_SPEEDS_HZ[0]:g} ... {RIGID_SPEEDS_HZ[-1]:g} Hz, best of {args.repeat}: "
               f"median {statistics.median(best.values()):.3f} s, largest {best[worst]:.3f} s at {worst:g} Hz "
               f"({min(steps)} ... {max(steps)} steps); target <= {RIGID_TARGET_S:g} s per speed: "
               f"{'met' if best[worst] <= RIGID_TARGET_S else 'NOT met'}")

        cfg = h9_config()
        total, modes = seconds(lambda: analyse(linear_system(cfg, H9_SPEED_HZ), "floquet",
                                               blade_modes=BLADE_MODES))
        t_build, full = seconds(lambda: linear_system(cfg, H9_SPEED_HZ))
        if full.meta.get("identical_blades") is not False:
            raise SystemExit("the FEM H9 does not mark per-blade lag dampers as dissimilar blades")
        t_reduce, red = seconds(lambda: reduce(full, BLADE_MODES))
        n_steps, _, rho = floquet.cost(red)
        t_fit, periodic = seconds(lambda: PeriodicSystem.from_system(red))
        t_mono, mono = seconds(lambda: floquet.monodromy(periodic))
        t_exp, parts = seconds(lambda: from_eigenpairs(red, *floquet.exponents(red, mono)))
        left_out = 2 * red.n_dof - len(floquet.exponents(red, mono)[0])
        report(f"H9, lag dampers [{DAMPER_NMS_RAD:g} x 4, 0] N m s/rad, {H9_SPEED_HZ:g} Hz, --blade-modes "
               f"{BLADE_MODES}: {red.n_dof} DOFs ({full.n_dof} unreduced), {2 * red.n_dof} states, {n_steps} Magnus "
               f"steps (stiffest |lambda| {rho:.3g} rad/s), {left_out} strongly damped exponents left out")
        report(f"H9 point (build + analyse): {total:.1f} s; target <= {H9_TARGET_S:g} s: "
               f"{'met' if total <= H9_TARGET_S else 'NOT met'}")
        report(f"H9 parts: build {t_build:.2f} s, reduction {t_reduce:.2f} s, fit of the periodic coefficients "
               f"{t_fit:.2f} s, monodromy {t_mono:.2f} s ({t_mono / n_steps * 1e3:.2f} ms per step; estimate "
               f"{floquet.step_seconds(2 * red.n_dof) * 1e3:.2f}), exponents {t_exp:.2f} s")
        growth = float(np.max(modes.eigenvalues.real))
        same = np.allclose(np.sort_complex(parts.eigenvalues), np.sort_complex(modes.eigenvalues), rtol=1e-9)
        report(f"H9 largest Re lambda {growth:+.4f} 1/s ({len(modes)} modes; parts give the same: {same})")
    if args.log:
        record(Path(args.log), report, "bench_floquet.py", f"--repeat {args.repeat}")



if __name__ == "__main__":
    main()
