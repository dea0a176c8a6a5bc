"""Finite-element LinearSystem of a whole model file (dispatch on the model kind)."""

from __future__ import annotations

import math

import scipy.linalg as sla

from h9.config import ModelConfig
from h9.linear import LinearSystem
from h9.structure.blade import BladeMatrices, blade_matrices


def blade_azimuths(cfg: ModelConfig) -> tuple[float, ...]:
    """Azimuth (rad) of every blade at the linearization instant: blade 1 at rotor.azimuth_deg."""
    n = cfg.rotor.n_blades
    psi1 = math.radians(cfg.rotor.azimuth_deg)
    return tuple(psi1 + 2.0 * math.pi * k / n for k in range(n))


def rotor_blade(cfg: ModelConfig) -> BladeMatrices:
    """The matrices of one blade of the rotor of ``cfg``."""
    assert cfg.blade is not None
    return blade_matrices(cfg.blade, cfg.rotor.pitch_deg, cfg.rotor.delta3_deg)


def blades_on_fixed_hub(cfg: ModelConfig, speed_hz: float) -> LinearSystem:
    """``n_blades`` identical blades on a hub turning at ``speed_hz`` (Hz) about a fixed axis.

    The system is time-invariant in the rotating frame, so the frozen analysis is exact here.
    """
    omega = 2.0 * math.pi * speed_hz
    bm = rotor_blade(cfg)
    M, D, K = bm.at(omega)
    n = cfg.rotor.n_blades
    return LinearSystem(
        M=sla.block_diag(*[M] * n),
        D=sla.block_diag(*[D] * n),
        K=sla.block_diag(*[K] * n),
        dofs=bm.dofs.on_blades(n),
        omega_rad_s=omega,
        blade_azimuths_rad=blade_azimuths(cfg),
        meta={"model": cfg.name, "method": "fem", "n_elements": len(bm.node_x) - 1,
              "tension": cfg.blade.tension if cfg.blade else None},
    )


def linear_system(cfg: ModelConfig, speed_hz: float) -> LinearSystem:
    """FEM LinearSystem of ``cfg`` at main-rotor speed ``speed_hz`` (Hz)."""
    if not math.isfinite(speed_hz) or speed_hz < 0:
        raise ValueError(f"rotor speed must be a finite number >= 0 Hz, got {speed_hz}")
    if cfg.kind == "blade":
        return blades_on_fixed_hub(cfg, speed_hz)
    if cfg.kind == "ground_resonance":
        from h9.structure.rigid_rotor import linear_system as rigid_rotor_system

        return rigid_rotor_system(cfg, speed_hz)
    from h9.structure.helicopter import linear_system as helicopter_system

    return helicopter_system(cfg, speed_hz)
