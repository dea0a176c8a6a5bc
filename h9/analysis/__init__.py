"""Analyses of a LinearSystem: frozen eigen-analysis, multiblade coordinates (MBC), Floquet.

Every analysis takes a :class:`h9.linear.LinearSystem` and returns :class:`h9.modes.Modes`, so the
rest of h9 (tables, sweeps, plots) does not care which one ran.

* ``frozen`` (:mod:`h9.analysis.frozen`): the matrices at one instant, as the paper tabulates;
* ``mbc`` (:mod:`h9.analysis.mbc`): the exact time-invariant system of N >= 3 identical blades;
* ``floquet`` (:mod:`h9.analysis.floquet`): the exact answer for any periodic system (needs
  ``at_azimuth``), practical up to a few hundred DOFs.

``frame`` (exact analyses only): ``fixed`` reports fixed-frame frequencies; ``rotating`` moves modes
dominated by blade motion into the rotating frame, for comparison with frozen results.
"""

from __future__ import annotations

from typing import Literal

from h9.analysis import floquet, frozen, mbc, reduction
from h9.linear import LinearSystem
from h9.modes import Modes

Analysis = Literal["frozen", "mbc", "floquet"]
ANALYSES: tuple[str, ...] = ("frozen", "mbc", "floquet")
Frame = Literal["fixed", "rotating"]
FRAMES: tuple[str, ...] = ("fixed", "rotating")


def analyse(system: LinearSystem, analysis: Analysis = "frozen", n_modes: int | None = None,
            frame: Frame = "fixed", blade_modes: int | None = None) -> Modes:
    """Modes of ``system`` by the chosen analysis. Raises NotApplicable (:mod:`h9.analysis.errors`, a
    subclass of ValueError) if the analysis does not apply to ``system``, ValueError for an unknown
    ``analysis`` or ``frame``.

    ``blade_modes`` = R: analyse the system with every blade reduced to its R lowest hub-fixed modes
    (:func:`h9.analysis.reduction.reduce`); the shapes are returned in ``system``'s own coordinates.
    """
    if blade_modes is not None:
        reduced = reduction.reduce(system, blade_modes)
        modes = analyse(reduced, analysis, n_modes, frame)
        return Modes(modes.eigenvalues, reduced.meta["reduction_basis"] @ modes.shapes, modes.family_energy,
                     modes.labels)
    if frame not in FRAMES:
        raise ValueError(f"unknown frame {frame!r}; use one of {FRAMES}")
    if analysis == "frozen":
        return frozen.analyse(system, n_modes)
    if analysis == "mbc":
        return mbc.analyse(system, n_modes, frame)
    if analysis == "floquet":
        return floquet.analyse(system, n_modes, frame)
    raise ValueError(f"unknown analysis {analysis!r}; use one of {ANALYSES}")
