"""The main rotor: each blade from its own config at its azimuth on a hub link, and the chains' constant
stiffness corrections."""

from __future__ import annotations

import numpy as np

from h9.config import ModelConfig
from h9.mbs import blade as blade_chain
from h9.mbs.tree import Joint


def blade_azimuths(cfg: ModelConfig) -> tuple[float, ...]:
    """Azimuth (rad) of every blade, blade 1 at rotor.azimuth_deg, the others following at 2 pi / n."""
    n = cfg.rotor.n_blades
    return tuple(np.deg2rad(cfg.rotor.azimuth_deg) + 2.0 * np.pi * k / n for k in range(n))


def add_rotor(cfg: ModelConfig, omega: float, joints: list[Joint], hub: int, centre: np.ndarray) -> None:
    """Append the blades (blade k from ``cfg.blades[k]``) at their azimuths to the hub link ``hub`` (frame z =
    rotor axis), centred at ``centre``."""
    for k, (blade, psi) in enumerate(zip(cfg.blades, blade_azimuths(cfg))):
        joints += blade_chain.blade_joints(blade, cfg.rotor, omega, k, hub, len(joints), joints[hub], centre, psi)


def fixed_hub_joints(cfg: ModelConfig, omega: float) -> list[Joint]:
    """Hub driven at omega about the global z axis, with the blades on it."""
    joints = [Joint("hub", "R", "R", "z", -1, np.zeros(3), np.eye(3), speed=omega, driven=True)]
    add_rotor(cfg, omega, joints, 0, np.zeros(3))
    return joints


def blade_frames(cfg: ModelConfig, joints: list[Joint]) -> dict[int, np.ndarray]:
    """Blade k's axes (columns: radial, in plane, rotor axis; global components) at the reference state."""
    frames = {}
    for k, psi in enumerate(blade_azimuths(cfg)):
        first = next(j for j in joints if j.blade == k)
        frames[k] = joints[first.parent].frame @ blade_chain.rot_z(psi)
    return frames


def stiffness_corrections(cfg: ModelConfig, omega: float, joints: list[Joint]) -> np.ndarray:
    """Constant stiffness added to the Jacobian (all joints): midpoint tension (if chosen) and torsion order,
    each blade's from its own ``cfg.blades[k]``. They carry no structural damping
    (:func:`h9.mbs.blade.structural_damping_coefficient` says how much that neglects)."""
    n = len(joints)
    dK = np.zeros((n, n))
    blades = np.array([j.blade for j in joints])
    for k, frame in blade_frames(cfg, joints).items():
        idx = np.flatnonzero(blades == k)
        chain = [joints[i] for i in idx]
        dK[np.ix_(idx, idx)] = (blade_chain.tension_correction(cfg.blades[k], omega, chain, frame)
                                + blade_chain.torsion_correction(cfg.blades[k], cfg.rotor))
    return dK
