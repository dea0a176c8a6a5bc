"""Finite-element LinearSystem of a whole model file (dispatch on the model kind)."""

from __future__ import annotations

import math

import scipy.linalg as sla

from h9.config import BladeConfig, ModelConfig
from h9.linear import LinearSystem
from h9.structure.aero import rotor_airloads, static_deflection
from h9.structure.blade import BladeMatrices, blade_matrices


def blade_azimuths(cfg: ModelConfig) -> tuple[float, ...]:
    """Azimuth (rad) of every blade at the linearization instant: blade 1 at rotor.azimuth_deg."""
    n = cfg.rotor.n_blades
    psi1 = math.radians(cfg.rotor.azimuth_deg)
    return tuple(psi1 + 2.0 * math.pi * k / n for k in range(n))


def rotor_blades(cfg: ModelConfig) -> tuple[BladeMatrices, ...]:
    """The matrices of every blade of the rotor of ``cfg`` (``cfg.blades``, blade 1 first).

    Each distinct blade is assembled once and shared, so equal blades get the very same arrays (a
    per-blade list with equal entries gives bitwise the scalar result)."""
    built: dict[BladeConfig, BladeMatrices] = {}
    for blade in cfg.blades:
        if blade not in built:
            built[blade] = blade_matrices(blade, cfg.rotor.pitch_deg, cfg.rotor.delta3_deg)
    return tuple(built[blade] for blade in cfg.blades)


def blades_on_fixed_hub(cfg: ModelConfig, speed_hz: float) -> LinearSystem:
    """The ``n_blades`` blades of ``cfg.blades`` on a hub turning at ``speed_hz`` (Hz) about a fixed axis.

    The system is time-invariant in the rotating frame, so the frozen analysis is exact here. With
    ``[aero]`` every blade gets its linearized airloads (:mod:`h9.structure.aero`) and ``meta["aero"]`` the
    trim and blade 1's static response to the steady airloads.
    """
    omega = 2.0 * math.pi * speed_hz
    bms = rotor_blades(cfg)
    matrices = {id(bm): bm.at(omega) for bm in bms}
    M, D, K = zip(*(matrices[id(bm)] for bm in bms))
    meta = {}
    air = rotor_airloads(cfg, bms, omega)
    if air is not None:  # strip theory about the hover trim (h9.structure.aero), blade by blade
        aero = {id(ba): ba.on_fixed_hub(bm) for bm, ba in zip(bms, air.blades)}
        D = tuple(d + aero[id(ba)][0] for d, ba in zip(D, air.blades))
        K = tuple(k + aero[id(ba)][1] for k, ba in zip(K, air.blades))
        meta["aero"] = air.summary(static_deflection(bms[0], air.blades[0], matrices[id(bms[0])][1:]))
    return LinearSystem(
        M=sla.block_diag(*M),
        D=sla.block_diag(*D),
        K=sla.block_diag(*K),
        dofs=bms[0].dofs.on_blades(len(bms)),
        omega_rad_s=omega,
        blade_azimuths_rad=blade_azimuths(cfg),
        meta={"model": cfg.name, "method": "fem", "n_elements": len(bms[0].node_x) - 1,
              "tension": cfg.blade.tension if cfg.blade else None, "identical_blades": cfg.identical_blades, **meta},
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
