"""Stability over rotor speed: the growth rate max Re(lambda) and the bands where it is positive."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.optimize import brentq

from h9.linear import LinearSystem


def growth_rate(modes_eigenvalues: np.ndarray) -> float:
    """Largest real part (1/s) of a set of eigenvalues or characteristic exponents."""
    return float(np.max(np.real(modes_eigenvalues)))


def instability_bands(
    growth: Callable[[float], float], start: float, stop: float, step: float, xtol: float = 1e-6
) -> list[tuple[float, float]]:
    """Intervals of the speed variable (same unit as ``start``) where ``growth`` > 0.

    ``growth`` is sampled every ``step`` and each sign change refined by Brent's method to ``xtol``.
    A band narrower than ``step`` can be missed; a band open at either end of the range is
    reported with that end.
    """
    grid = np.arange(start, stop + 0.5 * step, step)
    return bands_from_samples(grid, np.array([growth(x) for x in grid]), growth, xtol)


def bands_from_samples(grid: np.ndarray, values: np.ndarray, growth: Callable[[float], float],
                       xtol: float) -> list[tuple[float, float]]:
    """As :func:`instability_bands`, from ``growth`` already sampled on ``grid``."""
    edges = [brentq(growth, a, b, xtol=xtol, rtol=4 * np.finfo(float).eps)
             for a, b, ga, gb in zip(grid[:-1], grid[1:], values[:-1], values[1:]) if (ga > 0) != (gb > 0)]
    bounds = ([grid[0]] if values[0] > 0 else []) + edges + ([grid[-1]] if values[-1] > 0 else [])
    return [(float(bounds[i]), float(bounds[i + 1])) for i in range(0, len(bounds), 2)]


def growth_function(build: Callable[[float], LinearSystem], analyse: Callable[[LinearSystem], np.ndarray]
                    ) -> Callable[[float], float]:
    """speed -> max Re(lambda) of ``analyse(build(speed))`` (``analyse`` returns eigenvalues)."""
    return lambda speed: growth_rate(analyse(build(speed)))
