"""From a configuration to a LinearSystem, on either model side."""

from __future__ import annotations

from typing import Literal

from h9.config import ModelConfig
from h9.linear import LinearSystem

Method = Literal["fem", "mbs"]
METHODS: tuple[str, ...] = ("fem", "mbs")


def linear_system(cfg: ModelConfig, speed_hz: float, method: Method = "fem") -> LinearSystem:
    """Linearize the model ``cfg`` at main-rotor speed ``speed_hz`` (Hz) with the FEM or Exudyn side."""
    if method == "fem":
        from h9.structure.assembly import linear_system as build
    elif method == "mbs":
        from h9.mbs.assembly import linear_system as build
    else:
        raise ValueError(f"unknown method {method!r}; use one of {METHODS}")
    return build(cfg, speed_hz)
