"""Paper Fig. 18: the H9 with the soft orthotropic suspension, frozen frequency and damping fans: FEM
(lines, 0.1 Hz steps) and Exudyn MBS (crosses, 0.5 Hz steps) overlaid; unstable speed ranges of the
FEM fan shaded.

Writes results/fans/fig18/{fem,mbs}/campbell.{csv,json} and results/fans/fig18/fig18.png.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from fan_common import CACHE, overlay, save_fan, summary

from h9 import config, plots
from h9.sweep import campbell, parse_speeds

FMAX = 60.0


def main() -> None:
    cfg = config.load("h9")
    fem = campbell(cfg, parse_speeds("0:8:0.1"), method="fem", n_modes=60, jobs=2, cache_dir=CACHE, refine=1)
    mbs = campbell(cfg, parse_speeds("0:8:0.5"), method="mbs", n_modes=60, jobs=2, cache_dir=CACHE, refine=0)
    out = save_fan(fem, "fig18/fem").parent
    save_fan(mbs, "fig18/mbs")
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 11), sharex=True)
    styles = [(fem.cases[0], {"style": "-", "lw": 0.9}), (mbs.cases[0], {"style": "", "marker": "x", "lw": 0.7})]
    overlay(top, styles)
    plots.frequency_axes(top, fem.cases[0].speeds_hz, FMAX, n_blades=5, operating_hz=6.0,
                         title="H9 soft suspension, δ3 = −15°, α0 = 15°: FEM (—) and Exudyn MBS (×), frozen")
    plots.family_legend(top, ["1.F", "1.L", "1.T", "1.R", "1.U"])
    overlay(bottom, styles, "damping_ratio", band_hz=(0.5, FMAX))
    plots.damping_axes(bottom, fem.cases[0].speeds_hz, fem.cases[0].drawn("damping_ratio", (0.5, FMAX)),
                       operating_hz=6.0,
                       title="damping of the modes between 0.5 and 60 Hz (shaded: some ζ < −0.001 in the FEM fan)")
    plots.save(fig, out / "fig18.png")
    print("FEM:", summary(fem))
    print("MBS:", summary(mbs))


if __name__ == "__main__":
    main()
