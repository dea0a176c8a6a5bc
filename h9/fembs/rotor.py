"""The FEMBS rotor: per blade its hinge-piece interface joints and hinges on the hub link, and where each
elastic piece (:mod:`h9.fembs.pieces`) sits.

Blade k (azimuth psi_k, blade axes B = hub frame R_z(psi_k), root at the rotor centre) gets, for every
piece but the outermost, six joints at the piece's outboard node (prismatic along the blade axes
x, y, z, then revolute about x, y, z: ``b{k}.p{j}.u|v|w|rx|ry|rz``, families S, L, F, T, F, L; to first
order the node's FE displacements and rotations) and then the hinge at that node, if it is one
(``b{k}.flap_hinge`` about (sin d3, cos d3, 0), ``b{k}.lag_hinge`` about z, in blade axes, with the
blade's lag damper as its joint damper; the locked pitch bearing has none: pitch is in the section
properties). The links are massless: each piece's
mass is in its flexible body on the link of its inboard joint (the hub for the root piece).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from h9.config import BladeConfig, ModelConfig, RotorConfig
from h9.fembs.pieces import TIP_NAMES, Piece, blade_pieces
from h9.mbs.blade import rot_z
from h9.mbs.rotor import blade_azimuths
from h9.mbs.tree import Joint

TIP_FAMILY = {"u": "S", "v": "L", "w": "F", "rx": "T", "ry": "F", "rz": "L"}


@dataclass(frozen=True)
class Placement:
    """Where one piece sits: its blade, base link, axes and inboard node in base-link axes, interface joints."""

    blade: int
    index: int
    """piece number along the blade, 0 = root"""
    piece: Piece
    base: int
    frame: np.ndarray
    origin_m: np.ndarray
    tip_joints: tuple[int, ...]
    blade_frame: np.ndarray
    """blade axes in global axes (reference state)"""
    centre_m: np.ndarray
    """the blade root (rotor centre), global"""


def add_blades(cfg: ModelConfig, joints: list[Joint], hub: int, centre: np.ndarray,
               blades: Sequence[int] | None = None) -> list[Placement]:
    """Append the joints of every blade (or of ``blades``, 0-based) to the hub link ``hub`` (frame z = rotor
    axis, blades rooted at ``centre``); return the pieces' placements, blade by blade, root first."""
    azimuths = blade_azimuths(cfg)
    out = []
    for k in range(len(azimuths)) if blades is None else blades:
        out += add_blade(cfg.blades[k], cfg.rotor, k, azimuths[k], joints, hub, centre)
    return out


def add_blade(blade: BladeConfig, rotor: RotorConfig, k: int, psi: float, joints: list[Joint], hub: int,
              centre: np.ndarray) -> list[Placement]:
    """Append the joints of ``blade`` as blade ``k`` (0-based) at azimuth ``psi`` (rad) to the hub link
    ``hub``; return its pieces' placements, root first."""
    d3 = np.deg2rad(rotor.delta3_deg)
    B = joints[hub].frame @ rot_z(psi)
    first, base = len(joints), hub
    hinges = {round(x, 12): name for name, x in (("flap_hinge", blade.flap_hinge_m),
                                                   ("lag_hinge", blade.lag_hinge_m)) if x is not None}

    def add(label: str, family: str, kind: str, axis: str, parent: int, x: float, frame: np.ndarray,
            damping: float = 0.0) -> int:
        joints.append(Joint(f"b{k + 1}.{label}", family, kind, axis, parent, centre + B @ np.array([x, 0.0, 0.0]),
                            frame, damping=damping, blade=k, blade_dof=len(joints) - first, radius_m=x))
        return len(joints) - 1

    out = []
    for j, piece in enumerate(blade_pieces(blade, rotor.pitch_deg, blade.n_modes)):
        below, link = base, joints[base]
        frame = link.frame.T @ B
        origin = link.frame.T @ (centre + B @ np.array([piece.x0, 0.0, 0.0]) - link.position)
        tips: list[int] = []
        if piece.n_tip:
            x1 = float(piece.nodes[-1])
            parent = base
            for name, kind, axis in zip(TIP_NAMES, "PPPRRR", "xyzxyz"):
                parent = add(f"p{j + 1}.{name}", TIP_FAMILY[name], kind, axis, parent, x1, B)
                tips.append(parent)
            hinge = hinges.get(round(x1, 12))
            if hinge == "flap_hinge":  # axis (sin d3, cos d3, 0) = R_z(-d3) e_y
                base = add(hinge, "F", "R", "y", parent, x1, B @ rot_z(-d3))
            elif hinge == "lag_hinge":
                base = add(hinge, "L", "R", "z", parent, x1, B, damping=blade.lag_damper_nms_rad)
            else:
                base = parent
        out.append(Placement(k, j, piece, below, frame, origin, tuple(tips), B, np.asarray(centre, dtype=float)))
    return out
