"""Shared helpers of the fan studies: run a sweep into results/fans/NAME and draw overlaid fans."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt

from h9.sweep import CaseFan, Fan, write

RESULTS = Path(__file__).resolve().parents[1] / "results" / "fans"
CACHE = Path(__file__).resolve().parents[1] / ".h9cache" / "fans"
"""Sweep points are cached here (not committed), so a rerun after a change of plots is quick."""


def save_fan(fan: Fan, name: str) -> Path:
    """campbell.csv and campbell.json of ``fan`` in results/fans/NAME."""
    out = RESULTS / name
    write(fan, out)
    return out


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

