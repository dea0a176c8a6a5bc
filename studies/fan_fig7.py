"""Paper Fig. 7: articulated single blade, delta3 = -30 deg, alpha0 = 0 / 15 / 30 deg (FEM, frozen).

Writes results/fans/fig7/{campbell.csv, campbell.json, fig7.png}. Run: ``python studies/fan_fig7.py``.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from fan_common import CACHE, overlay, save_fan, summary

from h9 import config, plots
from h9.sweep import campbell, grid, parse_speeds

STYLES = [{"style": "-"}, {"style": "--"}, {"style": "-."}]
FMAX = 100.0


def main() -> None:
    cfg = config.load("blade_articulated").replace(**{"rotor.delta3_deg": -30.0})
    cases = grid({"rotor.pitch_deg": [0.0, 15.0, 30.0]})
    fan = campbell(cfg, parse_speeds("0:8:0.1"), cases, n_modes=20, jobs=2, cache_dir=CACHE)
    out = save_fan(fan, "fig7")
    fig, ax = plt.subplots(figsize=(8, 6))
    overlay(ax, list(zip(fan.cases, STYLES)))
    plots.frequency_axes(ax, fan.cases[0].speeds_hz, FMAX, operating_hz=6.0,
                         title="Articulated single blade, δ3 = −30°: α0 = 0° (—), 15° (– –), 30° (–·–)")
    plots.family_legend(ax, ["1.F", "1.L", "1.T"], [("α0 = 0°", {"ls": "-"}), ("α0 = 15°", {"ls": "--"}),
                                                    ("α0 = 30°", {"ls": "-."})])
    plots.save(fig, out / "fig7.png")
    print(summary(fan))


if __name__ == "__main__":
    main()
