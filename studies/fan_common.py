"""Shared helpers of the fan studies: run a sweep into results/fans/NAME and draw overlaid fans."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt

from h9.config import ModelConfig
from h9.sweep import CaseFan, Fan, campbell, parse_speeds, write

RESULTS = Path(__file__).resolve().parents[1] / "results" / "fans"
CACHE = Path(__file__).resolve().parents[1] / ".h9cache" / "fans"
"""Sweep points are cached here (not committed), so a rerun after a change of plots is quick."""

METHOD_STYLES = {"fem": {"style": "-"}, "mbs": {"style": "", "marker": "x"}, "fembs": {"style": "", "marker": "o"}}
"""How the three model sides are told apart in the family-coloured overlays: FEM lines, MBS crosses, FEMBS
circles (a cross inside a circle: MBS and FEMBS agree)."""
METHOD_LEGEND = {"fem": ("—", {"ls": "-"}), "mbs": ("×", {"ls": "none", "marker": "x"}),
                 "fembs": ("○", {"ls": "none", "marker": "o", "fillstyle": "none"})}
"""Title symbol and legend-line keywords of each side (:data:`METHOD_STYLES`)."""


def save_fan(fan: Fan, name: str) -> Path:
    """campbell.csv and campbell.json of ``fan`` in results/fans/NAME."""
    out = RESULTS / name
    write(fan, out)
    return out


def method_fans(cfg: ModelConfig, name: str, speeds: dict[str, str], n_modes: int,
                refine: dict[str, int] | None = None) -> dict[str, Fan]:
    """The fan of ``cfg`` by every method in ``speeds`` (method -> speed list, ``h9 campbell --speeds``
    syntax), each written to results/fans/NAME/METHOD; ``refine`` per method (default 3)."""
    fans = {}
    for method, grid in speeds.items():
        fans[method] = campbell(cfg, parse_speeds(grid), method=method, n_modes=n_modes, jobs=2, cache_dir=CACHE,
                                refine=(refine or {}).get(method, 3))
        save_fan(fans[method], f"{name}/{method}")
    return fans


def overlay(ax: plt.Axes, fans: list[tuple[CaseFan, dict]], what: str = "frequency_hz",
            band_hz: tuple[float, float] | None = None) -> None:
    """Draw several cases on one axis (:meth:`CaseFan.draw`); each entry is (case, draw_fan keyword arguments)."""
    for cf, style in fans:
        cf.draw(ax, what, band_hz, **style)


def summary(fan: Fan) -> str:
    p = fan.meta["points"]
    flags = sum(fan.meta["flagged"].values())
    return (f"{p['computed']} points computed ({p['by_shortcut']} by the speed shortcut), {p['cached']} cached, "
            f"{p['refinement']} refinement points, {flags} flagged steps, {fan.meta['seconds']:.1f} s")
