"""Paper Fig. 8: articulated single blade, delta3 = -15 deg, alpha0 = 15 deg: FEM (lines), Exudyn MBS
(crosses) and FEMBS (circles) overlaid, frozen analysis (exact for a blade on a fixed hub).

Writes results/fans/fig8/{fem,mbs,fembs}/campbell.{csv,json}, results/fans/fig8/fig8.png (coloured
by family, a marker per method).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from fan_common import METHOD_LEGEND, METHOD_STYLES, RESULTS, method_fans, overlay, summary

from h9 import config, plots

FMAX = 100.0
LEGEND = {"fem": "FEM, 32 elements", "mbs": "MBS, 64 segments", "fembs": "FEMBS, 40 modes"}


def main() -> None:
    cfg = config.load("blade_articulated").replace(**{"rotor.delta3_deg": -15.0, "rotor.pitch_deg": 15.0})
    fans = method_fans(cfg, "fig8", {"fem": "0:8:0.1", "mbs": "0:8:0.25", "fembs": "0:8:0.25"}, n_modes=20)
    fig, ax = plt.subplots(figsize=(8, 6))
    overlay(ax, [(fan.cases[0], {**METHOD_STYLES[m], "lw": 1.2 if m == "fem" else 0.8}) for m, fan in fans.items()])
    marks = ", ".join(f"{m.upper()} ({METHOD_LEGEND[m][0]})" for m in fans)
    plots.frequency_axes(ax, fans["fem"].cases[0].speeds_hz, FMAX, operating_hz=6.0,
                         title=f"Articulated single blade, δ3 = −15°, α0 = 15°: {marks}")
    plots.family_legend(ax, ["1.F", "1.L", "1.T"], [(LEGEND[m], METHOD_LEGEND[m][1]) for m in fans])
    plots.save(fig, RESULTS / "fig8" / "fig8.png")
    for m, fan in fans.items():
        print(f"{m.upper()}:", summary(fan))


if __name__ == "__main__":
    main()
