"""Coleman ground-resonance model: rigid lag-hinged blades on a hub with an anisotropic support.

Mixed coordinates (as the paper's H9): the hub displacements x, y (m) are inertial, the lag angles
zeta_k (rad) are measured relative to the rotating hub. Blade k sits at azimuth psi_k = psi_k0 + Omega t
(rotor turning counter-clockwise about +z, azimuth in the sense of rotation), with its lag hinge at
radius e_k. Per blade: mass m, first moment S = integral of rho dm and inertia I = integral of rho^2 dm
about the hinge (rho measured from the hinge), lag spring K_zeta and damper C_zeta. Hub: support masses,
springs and dampers per axis; the blade masses are added to the hub mass on both axes.

Lagrange's equations of the exact nonlinear model, linearized about zeta = 0, x = y = 0, are

  (m_x + sum m_k) x'' + c_x x' + k_x x - sum_k S_k d^2/dt^2 (sin(psi_k) zeta_k) = 0,
  (m_y + sum m_k) y'' + c_y y' + k_y y + sum_k S_k d^2/dt^2 (cos(psi_k) zeta_k) = 0,
  I_k zeta_k'' + C_zeta zeta_k' + (K_zeta + S_k e_k Omega^2) zeta_k + S_k (-x'' sin psi_k + y'' cos psi_k) = 0,

a periodic system; the matrices below are these equations at one instant (the frozen linearization),
and ``at_azimuth`` gives them at any other instant (for Floquet and for checking MBC).
The zeroth-order hub force sum (m_k e_k + S_k) Omega^2 (cos psi_k, sin psi_k) vanishes for identical
blades at equal spacing; for dissimilar blades the matrices are the homogeneous part only.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from h9.config import HubSupportConfig, ModelConfig, RigidBladeConfig
from h9.linear import Dofs, LinearSystem


def coleman_system(
    blades: Sequence[RigidBladeConfig],
    hub: HubSupportConfig,
    omega_rad_s: float,
    azimuths_rad: Sequence[float],
    name: str = "ground_resonance",
) -> LinearSystem:
    """Linear periodic ground-resonance system at the instant where blade k is at ``azimuths_rad[k]``.

    DOFs: ``hub.x``, ``hub.y`` (m, family U) then ``b{k}.lag_hinge`` (rad, family L).
    ``meta["identical_blades"]``: whether all ``blades`` are equal (MBC needs it).
    """
    n = len(blades)
    if len(azimuths_rad) != n:
        raise ValueError(f"{n} blades but {len(azimuths_rad)} azimuths")
    w = omega_rad_s
    psi = np.asarray(azimuths_rad, dtype=float)
    s, c = np.sin(psi), np.cos(psi)
    S = np.array([b.first_moment_kg_m for b in blades])
    m_blades = sum(b.mass_kg for b in blades)
    ndof = 2 + n
    M, D, K = (np.zeros((ndof, ndof)) for _ in range(3))
    M[0, 0] = hub.mass_x_kg + m_blades
    M[1, 1] = hub.mass_y_kg + m_blades
    D[0, 0], D[1, 1] = hub.damping_x_ns_m, hub.damping_y_ns_m
    K[0, 0], K[1, 1] = hub.stiffness_x_n_m, hub.stiffness_y_n_m
    z = slice(2, ndof)
    # hub rows: -S d2/dt2(sin psi zeta) and +S d2/dt2(cos psi zeta)
    M[0, z], D[0, z], K[0, z] = -S * s, -2.0 * w * S * c, w**2 * S * s
    M[1, z], D[1, z], K[1, z] = S * c, -2.0 * w * S * s, -(w**2) * S * c
    # blade rows: inertial coupling to the hub acceleration (M stays symmetric)
    M[z, 0], M[z, 1] = -S * s, S * c
    for k, b in enumerate(blades):
        M[2 + k, 2 + k] = b.inertia_kg_m2
        D[2 + k, 2 + k] = b.lag_damping_nms_rad
        K[2 + k, 2 + k] = b.lag_stiffness_nm_rad + b.first_moment_kg_m * b.hinge_offset_m * w**2

    def at_azimuth(psi1: float) -> LinearSystem:
        shifted = [psi1 + (a - psi[0]) for a in psi]
        return coleman_system(blades, hub, omega_rad_s, shifted, name)

    return LinearSystem(
        M=M,
        D=D,
        K=K,
        dofs=Dofs.fixed(("hub.x", "hub.y"), ("U", "U")) + Dofs(
            tuple(f"b{k + 1}.lag_hinge" for k in range(n)), ("L",) * n, np.arange(n), np.zeros(n, dtype=int),
            np.array([b.hinge_offset_m for b in blades])),
        omega_rad_s=float(omega_rad_s),
        blade_azimuths_rad=tuple(float(a) for a in psi),
        meta={"model": name, "method": "fem", "kind": "ground_resonance",
              "identical_blades": all(b == blades[0] for b in blades)},
        at_azimuth=at_azimuth,
    )


def linear_system(cfg: ModelConfig, speed_hz: float) -> LinearSystem:
    """Ground-resonance LinearSystem of ``cfg`` (``[rigid_blade]`` + ``[hub_support]``) at ``speed_hz`` (Hz)."""
    if cfg.rigid_blade is None or cfg.hub_support is None:
        raise ValueError("a ground-resonance model needs [rigid_blade] and [hub_support]")
    n = cfg.rotor.n_blades
    psi1 = math.radians(cfg.rotor.azimuth_deg)
    azimuths = [psi1 + 2.0 * math.pi * k / n for k in range(n)]
    return coleman_system(cfg.rigid_blades, cfg.hub_support, 2.0 * math.pi * speed_hz, azimuths, cfg.name)
