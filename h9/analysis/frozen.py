"""Frozen analysis: eigenvalues of the periodic equations evaluated at one instant (the paper's).

Exact for blades on a fixed hub (time-invariant in the rotating frame); for a rotor on a moving
fixed frame it is an approximation whose eigenvalues do not even depend on the instant chosen for
identical blades (a symmetry, not accuracy): compare with :mod:`h9.analysis.mbc`.
"""

from __future__ import annotations

from h9.linear import LinearSystem
from h9.modes import Modes, solve


def analyse(system: LinearSystem, n_modes: int | None = None) -> Modes:
    """Modes of the system's matrices as they are (mixed coordinates, one azimuth)."""
    return solve(system, n_modes)
