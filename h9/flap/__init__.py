"""Flap response by Peters and Ormiston's generalized harmonic balance (NASA TN D-7856).

Layers, each usable alone: :mod:`~h9.flap.fourier` (Appendix B operators), :mod:`~h9.flap.blade`
(modal blade data, the rigid hinged blade), :mod:`~h9.flap.blade_modes` (modes from h9's FE beam),
:mod:`~h9.flap.aero` (strip-theory coefficients), :mod:`~h9.flap.balance` (harmonic balance, loads),
:mod:`~h9.flap.api` (sweeps and results), :mod:`~h9.flap.tables` (the report's tables).
"""

from h9.flap.aero import Aerodynamics
from h9.flap.api import (
    DERIVATIVES,
    KEYS,
    FlapResults,
    blade_derivatives,
    derivatives,
    lock_number,
    parse_list,
    reproduce,
    reproduce_all,
)
from h9.flap.balance import Response, solve

__all__ = ["DERIVATIVES", "KEYS", "Aerodynamics", "FlapResults", "Response", "blade_derivatives", "derivatives",
           "lock_number", "parse_list", "reproduce", "reproduce_all", "solve"]
