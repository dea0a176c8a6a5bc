"""Unstable speed bands of a fan: per case and track, the runs of requested speeds where a mode grows.

A row (of ``campbell.csv``, or :meth:`h9.sweep.fan.CaseFan.rows`) is unstable when its damping ratio is
below ``-UNSTABLE_TOL`` and its frequency at least ``DAMPING_FMIN_HZ``: what the damping fans show and
shade (:mod:`h9.plots`). Its growth rate is Re λ = -ζ |λ| in 1/s, with |λ| = 2π f / sqrt(1 - ζ²) (f > 0).
The tolerance is relative (ζ, not Re λ): the frozen H9 has ζ down to -1.3e-4 on some twenty tracks
(Re λ up to 4e-3 1/s) that a small absolute threshold would all report, and genuinely unstable pairs at
ζ = -0.02 (Re λ up to 0.8 1/s; results/fan). A band runs from the first to the last unstable requested
speed of the track (sampled: the true edges lie within one step outside); it breaks where the track is
stable or not shown.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import astuple, dataclass, fields
from pathlib import Path
from typing import Any

BANDS_FILE = "bands.csv"

UNSTABLE_TOL = 1e-3
"""Damping ratio below -UNSTABLE_TOL counts as unstable (bands, and the shading of the damping fans). The
frozen H9's eigen-solutions carry numerical damping of order 1e-5 even at rest, so a tighter threshold
would shade everything."""

DAMPING_FMIN_HZ = 0.2
"""Modes below this are left out of damping fans and bands: the H9's free-body modes (0.01-0.06 Hz, springs
far softer than anything else) carry numerical damping of either sign up to ~2e-3 in the frozen analysis."""


@dataclass(frozen=True)
class Band:
    """One unstable speed range of one track (speeds and frequencies in Hz, growth rate in 1/s)."""

    case: str
    track: str
    start_hz: float
    end_hz: float
    peak_growth_per_s: float
    peak_speed_hz: float
    frequency_hz_at_peak: float


COLUMNS = tuple(f.name for f in fields(Band))


def growth_per_s(frequency_hz: float, damping_ratio: float) -> float:
    """Re λ (1/s) of a mode of damped frequency ``frequency_hz`` (> 0) and damping ratio -Re λ / |λ|."""
    return -damping_ratio * 2.0 * math.pi * frequency_hz / math.sqrt(1.0 - damping_ratio**2)


def unstable(frequency_hz: float, damping_ratio: float) -> bool:
    """Whether a row counts as unstable (module docstring)."""
    return frequency_hz >= DAMPING_FMIN_HZ and damping_ratio < -UNSTABLE_TOL


def bands(rows: Iterable[Mapping[str, Any]]) -> list[Band]:
    """The unstable bands of campbell rows (keys ``case, track, speed_hz, frequency_hz, damping_ratio``;
    numbers or their CSV strings), in the order of the cases, then by track and speed."""
    speeds: dict[str, set[float]] = {}
    runs: dict[tuple[str, str], dict[float, tuple[float, float]]] = {}
    for r in rows:
        s, f, z = float(r["speed_hz"]), float(r["frequency_hz"]), float(r["damping_ratio"])
        speeds.setdefault(r["case"], set()).add(s)
        if unstable(f, z):
            runs.setdefault((r["case"], r["track"]), {})[s] = (growth_per_s(f, z), f)
    grids = {case: sorted(grid) for case, grid in speeds.items()}
    found = [b for (case, track), points in runs.items() for b in _runs(case, track, grids[case], points)]
    order = list(grids)
    return sorted(found, key=lambda b: (order.index(b.case), b.start_hz, b.track))


def _runs(case: str, track: str, grid: Sequence[float], points: dict[float, tuple[float, float]]) -> list[Band]:
    """The bands of one track: maximal runs of consecutive ``grid`` speeds that are in ``points``
    (speed -> (growth rate, frequency))."""
    out, run = [], []
    for s in [*grid, math.nan]:
        if s in points:
            run.append(s)
            continue
        if run:
            peak = max(run, key=lambda x: points[x][0])
            out.append(Band(case, track, run[0], run[-1], points[peak][0], peak, points[peak][1]))
            run = []
    return out


def from_csv(path: str | Path) -> list[Band]:
    """The bands of a ``campbell.csv``."""
    with Path(path).open(newline="") as fh:
        return bands(csv.DictReader(fh))


def write(found: Sequence[Band], path: str | Path) -> Path:
    """``bands.csv``: one row per band (:data:`COLUMNS`; a header only when nothing is unstable)."""
    path = Path(path)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        w.writerows([f"{v:.15g}" if isinstance(v, float) else v for v in astuple(b)] for b in found)
    return path


def summary(found: Sequence[Band], cases: Sequence[str]) -> str:
    """A short table of the bands per case (every case listed, "stable" when it has none)."""
    lines = [f"unstable speed bands (damping ratio < -{UNSTABLE_TOL:g}, modes from {DAMPING_FMIN_HZ:g} Hz):"]
    width = max(len(c) for c in cases)
    for case in cases:
        mine = [b for b in found if b.case == case]
        if not mine:
            lines.append(f"  {case:<{width}}  stable")
        for b in mine:
            speeds = f"{b.start_hz:g}-{b.end_hz:g} Hz"
            lines.append(f"  {case:<{width}}  {b.track:<16} {speeds:<14} peak growth {b.peak_growth_per_s:.3g} 1/s "
                         f"at {b.peak_speed_hz:g} Hz (f = {b.frequency_hz_at_peak:.4g} Hz)")
    return "\n".join(lines)
