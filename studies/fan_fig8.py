"""Paper Fig. 8: articulated single blade, delta3 = -15 deg, alpha0 = 15 deg: FEM (lines) and Exudyn
MBS (crosses) overlaid, frozen analysis (exact for a blade on a fixed hub).

Writes results/fans/fig8/{fem,mbs}/campbell.{csv,json} and results/fans/fig8/fig8.png.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from fan_common import CACHE, overlay, save_fan, summary

from h9 import config, plots
from h9.sweep import campbell, parse_speeds

FMAX = 100.0


def main() -> None:
    cfg = config.load("blade_articulated").replace(**{"rotor.delta3_deg": -15.0, "rotor.pitch_deg": 15.0})
    fem = campbell(cfg, parse_speeds("0:8:0.1"), method="fem", n_modes=20, jobs=2, cache_dir=CACHE)
    mbs = campbell(cfg, parse_speeds("0:8:0.25"), method="mbs", n_modes=20, jobs=2, cache_dir=CACHE)
    out = save_fan(fem, "fig8/fem").parent
    save_fan(mbs, "fig8/mbs")
    fig, ax = plt.subplots(figsize=(8, 6))
    overlay(ax, [(fem.cases[0], {"style": "-"}), (mbs.cases[0], {"style": "", "marker": "x", "lw": 0.8})])
    plots.frequency_axes(ax, fem.cases[0].speeds_hz, FMAX, operating_hz=6.0,
                         title="Articulated single blade, δ3 = −15°, α0 = 15°: FEM (—) and Exudyn MBS (×)")
    plots.family_legend(ax, ["1.F", "1.L", "1.T"], [("FEM, 32 elements", {"ls": "-"}),
                                                    ("MBS, 64 segments", {"ls": "none", "marker": "x"})])
    plots.save(fig, out / "fig8.png")
    print("FEM:", summary(fem))
    print("MBS:", summary(mbs))


if __name__ == "__main__":
    main()
