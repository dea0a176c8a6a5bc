"""Paper Fig. 18: the H9 with the soft orthotropic suspension, frozen frequency and damping fans: FEM
(lines, 0.1 Hz steps), Exudyn MBS (crosses, 0.5 Hz steps) and FEMBS (circles, 0.5 Hz steps) overlaid;
unstable speed ranges of the FEM fan shaded.

Writes results/fans/fig18/{fem,mbs,fembs}/campbell.{csv,json}, results/fans/fig18/fig18.png (coloured
by family, a marker per method).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from fan_common import METHOD_LEGEND, METHOD_STYLES, RESULTS, method_fans, overlay, summary

from h9 import config, plots

FMAX = 60.0
TITLE = "H9 soft suspension, δ3 = −15°, α0 = 15°"


def main() -> None:
    cfg = config.load("h9")
    fans = method_fans(cfg, "fig18", {"fem": "0:8:0.1", "mbs": "0:8:0.5", "fembs": "0:8:0.5"}, n_modes=60,
                       refine={"fem": 1, "mbs": 0, "fembs": 0})
    fem = fans["fem"].cases[0]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 11), sharex=True)
    styles = [(fan.cases[0], {**METHOD_STYLES[m], "lw": 0.9 if m == "fem" else 0.7}) for m, fan in fans.items()]
    marks = ", ".join(f"{m.upper()} ({METHOD_LEGEND[m][0]})" for m in fans)
    overlay(top, styles)
    plots.frequency_axes(top, fem.speeds_hz, FMAX, n_blades=5, operating_hz=6.0, title=f"{TITLE}: {marks}, frozen")
    plots.family_legend(top, ["1.F", "1.L", "1.T", "1.R", "1.U"],
                        [(m.upper(), METHOD_LEGEND[m][1]) for m in fans])
    overlay(bottom, styles, "damping_ratio", band_hz=(0.5, FMAX))
    plots.damping_axes(bottom, fem.speeds_hz, fem.drawn("damping_ratio", (0.5, FMAX)), operating_hz=6.0,
                       title="damping of the modes between 0.5 and 60 Hz (shaded: some ζ < −0.001 in the FEM fan)")
    plots.save(fig, RESULTS / "fig18" / "fig18.png")
    for m, fan in fans.items():
        print(f"{m.upper()}:", summary(fan))


if __name__ == "__main__":
    main()
