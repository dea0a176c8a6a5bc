"""Paper Fig. 17: the H9 (delta3 = -15 deg, alpha0 = 15 deg), frozen frequency fans up to 60 Hz for the
soft, medium and stiff orthotropic suspension (f_s = 1, 10, 100), top down (FEM; 0.1 Hz steps and one
refinement round to keep the run to minutes on two shared cores).

Writes results/fans/fig17/{campbell.csv, campbell.json, fig17.png}.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from fan_common import CACHE, save_fan, summary

from h9 import config, plots
from h9.sweep import campbell, grid, parse_speeds

FACTORS = [1.0, 10.0, 100.0]
NAMES = {1.0: "soft", 10.0: "medium", 100.0: "stiff"}
FMAX = 60.0


def main() -> None:
    cfg = config.load("h9")
    fan = campbell(cfg, parse_speeds("0:8:0.1"), grid({"suspension.factor": FACTORS}), n_modes=60, jobs=2,
                   cache_dir=CACHE, refine=1)
    out = save_fan(fan, "fig17")
    fig, axes = plt.subplots(3, 1, figsize=(8, 15), sharex=True)
    for ax, cf, fs in zip(axes, fan.cases, FACTORS):
        cf.draw(ax, lw=0.9)
        plots.frequency_axes(ax, cf.speeds_hz, FMAX, n_blades=5, operating_hz=6.0,
                             title=f"H9, δ3 = −15°, α0 = 15°: {NAMES[fs]} orthotropic suspension (f_s = {fs:g})")
    plots.family_legend(axes[0], ["1.F", "1.L", "1.T", "1.R", "1.U"])
    plots.save(fig, out / "fig17.png")
    print(summary(fan))


if __name__ == "__main__":
    main()
