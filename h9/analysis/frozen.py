"""Frozen analysis: eigenvalues of the periodic equations evaluated at one instant (the paper's).

Exact for blades on a fixed hub (time-invariant in the rotating frame, identical blades or not); for
a rotor on a moving fixed frame it is an approximation whose eigenvalues do not even depend on the
instant chosen for identical blades (a symmetry, not accuracy): compare with :mod:`h9.analysis.mbc`.
With fewer than three blades or dissimilar ones on a moving hub the frozen periodic terms act as
damping (a one-bladed H9 at 6 Hz without any dissipation gets zeta = +0.67 at 1.1 Hz), so the damping
is no stability answer: :func:`analyse` says so with an AnalysisWarning (:func:`caveat`).
"""

from __future__ import annotations

import warnings

import numpy as np

from h9.analysis.errors import AnalysisWarning
from h9.linear import LinearSystem
from h9.modes import Modes, solve


def caveat(system: LinearSystem) -> str | None:
    """Why the frozen damping of ``system`` is no stability answer (one line), or None: a rotor on a
    moving hub (fixed-frame and blade DOFs) with fewer than three blades or dissimilar ones
    (``meta["identical_blades"]`` False)."""
    bi = np.asarray(system.blade_index)
    if not (np.any(bi < 0) and np.any(bi >= 0)):
        return None
    n = system.n_blades
    if n < 3:
        what = f"{n} blade{'s' if n != 1 else ''}"
    elif system.meta.get("identical_blades") is False:
        what = "dissimilar blades"
    else:
        return None
    return (f"the frozen analysis of a rotor with {what} on a moving hub is no stability answer (its periodic "
            "terms, frozen at one azimuth, act as damping even without any dissipation): use --analysis floquet")


def analyse(system: LinearSystem, n_modes: int | None = None) -> Modes:
    """Modes of the system's matrices as they are (mixed coordinates, one azimuth); warns
    (AnalysisWarning) where the damping is no stability answer (:func:`caveat`)."""
    reason = caveat(system)
    if reason:
        warnings.warn(reason, AnalysisWarning, stacklevel=2)
    return solve(system, n_modes)
