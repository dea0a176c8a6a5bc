"""A delta3 variant study: the articulated single blade at alpha0 = 15 deg with delta3 = 0, -15, -30,
-45 deg (FEM, frozen), frequency fans side by side, and the first torsion branch compared.

Writes results/fans/delta3/{campbell.csv, campbell.json, delta3.png}.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from fan_common import CACHE, save_fan, summary

from h9 import config, plots
from h9.sweep import campbell, grid, parse_speeds

DELTA3 = [0.0, -15.0, -30.0, -45.0]
FMAX = 100.0


def main() -> None:
    cfg = config.load("blade_articulated").replace(**{"rotor.pitch_deg": 15.0})
    fan = campbell(cfg, parse_speeds("0:8:0.1"), grid({"rotor.delta3_deg": DELTA3}), n_modes=20, jobs=2,
                   cache_dir=CACHE)
    out = save_fan(fan, "delta3")
    fig, axes = plt.subplots(1, len(DELTA3), figsize=(16, 5), sharey=True)
    for ax, cf, d3 in zip(axes, fan.cases, DELTA3):
        cf.draw(ax)
        plots.frequency_axes(ax, cf.speeds_hz, FMAX, operating_hz=6.0, title=f"δ3 = {d3:g}°, α0 = 15°")
        if ax is not axes[0]:
            ax.set_ylabel("")
    plots.family_legend(axes[0], ["1.F", "1.L", "1.T"])
    plots.save(fig, out / "delta3.png")
    print(summary(fan))


if __name__ == "__main__":
    main()
