"""Trimesh geometry of the (deformed) helicopter or blade for mode-shape pictures and GLB export.

A mode shape is drawn from the blade displacements in hub axes (x radial, y in-plane, z along the
rotor axis) turned to each blade's azimuth: the finite-element nodes ``b{k}.n{i}.u|v|w`` or the
Exudyn chain's segment tips ``b{k}.s{i}.u|v|w``; a modally reduced system (FEMBS) carries the map from
its coordinates to its FE nodes' displacements in ``meta["node_dofs"]`` and ``meta["node_basis"]``
(:func:`coordinates`). For the helicopter add the fuselage's rigid motion ``fus.x|y|z|rx|ry|rz``
(small translations, m, of a reference point and small rotations, rad, about reference axes: the hub
point and the basic axes on the FEM side, the total CG and the principal axes on the Exudyn side, as
``meta["rigid_body_point_m"]``, ``meta["rigid_body_axes"]`` say) and the suspension
``susp.u|v|w|alpha|beta|gamma`` (translation, tilt and drive-train twist of the shaft's lower end, 2 m
below the hub, relative to the fuselage). The blades move and turn with the hub. Units m. The fuselage
is a stylised ellipsoid with a tail boom; only its rigid motion is meaningful.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
import trimesh

from h9.config import ModelConfig
from h9.linear import LinearSystem

NODE = re.compile(r"^b(\d+)\.[ns](\d+)\.([uvw])$")
"""A blade station's displacement: FEM node (``n``) or Exudyn segment tip (``s``)."""
COLOURS = {"blade": (40, 90, 200, 255), "hub": (60, 60, 60, 255), "shaft": (110, 110, 110, 255),
           "fuselage": (200, 200, 190, 255), "ghost": (150, 150, 150, 70)}


@dataclass(frozen=True)
class Shape:
    """Node positions (m) of one deformed state: blade polylines, hub point, fuselage rigid motion."""

    blades: list[np.ndarray]
    hub: np.ndarray
    fuselage_translation: np.ndarray
    fuselage_rotation: np.ndarray


def _rz(psi: float) -> np.ndarray:
    c, s = np.cos(psi), np.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def coordinates(system: LinearSystem, x: np.ndarray) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
    """Labels, radii (m) and values of the coordinates a picture is drawn from: the system's own ``x`` and,
    for a modally reduced system (``meta["node_basis"]``, e.g. FEMBS), its FE nodes' displacements
    ``meta["node_basis"] @ x`` labelled by ``meta["node_dofs"]``."""
    if "node_basis" not in system.meta:
        return system.dof_labels, system.dof_position_m, x
    nodes = system.meta["node_dofs"]
    return (system.dof_labels + nodes.labels, np.concatenate([system.dof_position_m, nodes.position_m]),
            np.concatenate([x, system.meta["node_basis"] @ x]))


def _dof(labels: tuple[str, ...], x: np.ndarray, label: str) -> float:
    return float(x[labels.index(label)]) if label in labels else 0.0


def displacement_scale(system: LinearSystem, shape: np.ndarray, size_m: float) -> float:
    """Factor that makes the largest translational node displacement ``size_m``."""
    labels, _, values = coordinates(system, shape)
    idx = [i for i, lab in enumerate(labels) if NODE.match(lab) or lab in
           ("fus.x", "fus.y", "fus.z", "susp.u", "susp.v", "susp.w")]
    peak = float(np.max(np.abs(values[idx]))) if idx else 0.0
    return size_m / peak if peak > 0 else 0.0


def drawable(system: LinearSystem) -> bool:
    """Whether ``system`` has the blade node displacements a mode-shape picture is drawn from."""
    return any(NODE.match(lab) for lab in coordinates(system, np.zeros(system.n_dof))[0])


def deformed(system: LinearSystem, shape: np.ndarray, phase: float, scale: float) -> Shape:
    """Positions at vibration phase ``phase`` (rad) of the complex ``shape`` times ``scale``."""
    labels, radii, x = coordinates(system, scale * np.real(shape * np.exp(1j * phase)))
    nodes = [(m, i) for i, m in enumerate(labels) if NODE.match(m)]
    if not nodes:
        raise ValueError("mode-shape drawing needs blade displacements b{k}.n{i}.u|v|w or b{k}.s{i}.u|v|w")
    per_blade: dict[int, dict[int, np.ndarray]] = {}
    for label, i in nodes:
        b, n, comp = NODE.match(label).groups()  # type: ignore[union-attr]
        node = per_blade.setdefault(int(b) - 1, {}).setdefault(int(n), np.zeros(4))
        node[0] = radii[i]
        node[1 + "uvw".index(comp)] = x[i]
    point = np.asarray(system.meta.get("rigid_body_point_m", np.zeros(3)), float)
    axes = np.asarray(system.meta.get("rigid_body_axes", np.eye(3)), float)
    r_fus = axes @ np.array([_dof(labels, x, f"fus.r{c}") for c in "xyz"])
    t_fus = np.array([_dof(labels, x, f"fus.{c}") for c in "xyz"]) - np.cross(r_fus, point)  # at the origin
    tilt = np.array([_dof(labels, x, f"susp.{c}") for c in ("alpha", "beta", "gamma")])
    shaft = -np.asarray(system.meta.get("suspension_point_m", (0.0, 0.0, -2.0)), float)
    hub = t_fus + np.array([_dof(labels, x, f"susp.{c}") for c in "uvw"]) + np.cross(tilt, shaft)
    turn = r_fus + tilt  # small rotation of the hub frame
    blades = []
    for b in sorted(per_blade):
        pts = np.array([per_blade[b][n] for n in sorted(per_blade[b])])
        local = np.column_stack([pts[:, 0] + pts[:, 1], pts[:, 2], pts[:, 3]])
        local = np.vstack([[0.0, 0.0, 0.0], local])  # from the hub centre
        psi = system.blade_azimuths_rad[b] if b < len(system.blade_azimuths_rad) else 0.0
        radial = local @ _rz(psi).T
        blades.append(radial + np.cross(turn, radial) + hub)
    return Shape(blades, hub, t_fus, r_fus)


def _tube(points: np.ndarray, radius: float) -> list[trimesh.Trimesh]:
    out = []
    for a, b in zip(points[:-1], points[1:]):
        if np.linalg.norm(b - a) > 1e-9:
            out.append(trimesh.creation.cylinder(radius=radius, segment=np.array([a, b]), sections=8))
    return out


def _paint(mesh: trimesh.Trimesh, colour: tuple[int, int, int, int]) -> trimesh.Trimesh:
    mesh.visual.face_colors = np.tile(colour, (len(mesh.faces), 1))
    return mesh


def meshes(cfg: ModelConfig, s: Shape, ghost: bool = False) -> list[trimesh.Trimesh]:
    """Blades, hub, shaft and (for the helicopter) fuselage of the state ``s``."""
    colour = (lambda part: COLOURS["ghost"]) if ghost else (lambda part: COLOURS[part])
    parts = [_paint(m, colour("blade")) for blade in s.blades for m in _tube(blade, 0.06)]
    parts.append(_paint(trimesh.creation.icosphere(2, radius=0.25).apply_translation(s.hub), colour("hub")))
    if cfg.fuselage is not None and cfg.suspension is not None:
        theta = np.linalg.norm(s.fuselage_rotation)
        rigid = np.eye(4)
        if theta > 0:
            rigid = trimesh.transformations.rotation_matrix(theta, s.fuselage_rotation / theta)
        rigid[:3, 3] += s.fuselage_translation
        low = np.asarray(cfg.suspension.point_m, float)
        shaft = trimesh.creation.cylinder(radius=0.12, segment=np.array([low, [0.0, 0.0, 0.0]]))
        body = trimesh.creation.icosphere(3, radius=1.0)
        body.apply_scale([6.0, 1.6, 1.5])
        body.apply_translation(np.asarray(cfg.fuselage.cg_m, float))
        tail = np.asarray(cfg.tail_rotor.hub_m, float) if cfg.tail_rotor is not None else np.array([11.5, 0, -0.3])
        start = np.asarray(cfg.fuselage.cg_m, float) + [4.0, 0.0, 0.5]
        boom = trimesh.creation.cylinder(radius=0.3, segment=np.array([start, tail]))
        for m, part in ((shaft, "shaft"), (body, "fuselage"), (boom, "fuselage")):
            parts.append(_paint(m.apply_transform(rigid), colour(part)))
    return parts


def scene(cfg: ModelConfig, deformed_shape: Shape, undeformed: Shape) -> trimesh.Scene:
    """A trimesh scene of the deformed state with the undeformed one as a translucent ghost."""
    sc = trimesh.Scene()
    for k, m in enumerate(meshes(cfg, undeformed, ghost=True)):
        sc.add_geometry(m, node_name=f"undeformed_{k}")
    for k, m in enumerate(meshes(cfg, deformed_shape)):
        sc.add_geometry(m, node_name=f"deformed_{k}")
    return sc
