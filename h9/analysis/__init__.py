"""Analyses of a LinearSystem: frozen eigen-analysis, multiblade coordinates (MBC), Floquet.

Every analysis takes a :class:`h9.linear.LinearSystem` and returns :class:`h9.modes.Modes`, so the
rest of h9 (tables, sweeps, plots) does not care which one ran.
"""

from __future__ import annotations

from typing import Literal

from h9.linear import LinearSystem
from h9.modes import Modes, solve

Analysis = Literal["frozen", "mbc", "floquet"]
ANALYSES: tuple[str, ...] = ("frozen", "mbc", "floquet")


def analyse(system: LinearSystem, analysis: Analysis = "frozen", n_modes: int | None = None) -> Modes:
    """Modes of ``system`` by the chosen analysis (frozen: eigenvalues at the linearization instant)."""
    if analysis == "frozen":
        return solve(system, n_modes)
    raise NotImplementedError(f"analysis {analysis!r} is not implemented yet")
