"""The free-flying H9 as one kinematic tree: fuselage, suspension, drive train, rotor, tail rotor.

Basic axes: x aft, y starboard, z up, main-rotor hub at the origin (paper Table 1). The tree:

* ``fus.x, fus.y, fus.z``: translations of the total centre of gravity along the basic axes;
  ``fus.rx, fus.ry, fus.rz``: rotations about the total system's principal axes (the paper's
  coordinates). The last one carries the fuselage (everything but the main rotor: Table 1's mass,
  CG and inertia, which include the tail rotor). Free-body springs on these six coordinates:
  translations at ``free_body_translation_hz`` with the total mass, rotations at
  ``free_body_rotation_hz`` with the principal inertias (docs/paper_readings.md: this reproduces Table 7's
  0.0102 ... 0.0757 Hz).
* ``susp.u, susp.v, susp.w, susp.alpha, susp.beta``: the elastic suspension at the lower end of the
  rigid massless 2 m shaft, in fuselage axes; ``susp.gamma``: drive-train torsion, the hub turning
  at Omega relative to the fuselage (a constant-speed drive behind a torsion spring). Springs from
  eq. (3), c_i = m_i (2 pi f_s c^_i)^2, with m_i the rotor mass for u, v, w and the rotor's moments
  of inertia about the suspension point for alpha, beta, gamma: the one reading of the unstated m_i
  that reproduces Table 7 (inertias about the hub instead are ~1 % off there). Dampers
  d_i = 2 zeta_i m_i (2 pi f_s c^_i) with the same m_i (``suspension.damping_ratio``); the
  drive-train damper acts on the hub's speed relative to Omega.
* the blades (:mod:`h9.mbs.blade`, blade k from ``cfg.blades[k]``) on the hub link at the azimuths
  of ``rotor.azimuth_deg``;
* the tail rotor: a rigid rotor spinning about y at n * speed_ratio (sign ``spin_sign``) on a
  prescribed-speed joint, modelled as ``n_blades`` thin uniform blades from hub to tip: spin inertia
  T = ``spin_inertia_kg_m2``, in-plane inertia T/2, mass 3 T / R^2 (157.4 kg for the H9; Table 1:
  156.58 kg). Its mass and inertia are in Table 1's fuselage figures, so the same body is taken out
  of the fuselage link: the totals stay Table 1's and only the spin, a gyroscopic coupling of the
  fuselage rotations, is new.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from h9.config import ModelConfig
from h9.mbs.rotor import add_rotor, fixed_hub_joints
from h9.mbs.tree import Joint
from h9.rigid_body import euler_zxz_deg, kardan_angles_deg, principal_axes


@dataclass(frozen=True)
class MassProperties:
    """Rigid-body data of the whole helicopter with the undeformed rotor (Table 1's derived rows)."""

    mass_kg: float
    cg_m: np.ndarray
    inertia_kg_m2: np.ndarray
    """about the CG, basic axes"""
    principal_kg_m2: np.ndarray
    """ascending"""
    principal_axes: np.ndarray
    """columns: principal axes (basic components), right-handed, each closest to its basic axis"""
    rotor_mass_kg: float
    rotor_inertia_hub_kg_m2: np.ndarray
    """about the hub, basic axes"""

    @property
    def kardan_deg(self) -> np.ndarray:
        """alpha, beta, gamma of R = R_z(gamma) R_y(beta) R_x(alpha) (extrinsic x-y-z)."""
        return np.array(kardan_angles_deg(self.principal_axes))

    @property
    def euler_deg(self) -> np.ndarray:
        """psi, theta, phi of R = R_z(psi) R_x(theta) R_z(phi) (Z-X-Z)."""
        return np.array(euler_zxz_deg(self.principal_axes))


def rigid_sum(joints: list[Joint]) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass, centre and inertia about the centre (global axes) of all links at the reference state."""
    total = Joint("sum", "R", "R", "x", -1, np.zeros(3), np.eye(3))
    for j in joints:
        total.add_body(j.mass, j.com, j.inertia)
    return total.mass, total.com, total.inertia


def _tail_rotor_body(cfg: ModelConfig) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass, centre and inertia (global axes) of the tail rotor as thin blades spinning about y."""
    t = cfg.tail_rotor
    T, R = t.spin_inertia_kg_m2, 0.5 * t.diameter_m
    return 3.0 * T / R**2, np.array(t.hub_m, dtype=float), np.diag([0.5 * T, T, 0.5 * T])


def mass_properties(cfg: ModelConfig) -> MassProperties:
    """Total mass, CG, inertia and principal axes of fuselage + undeformed rotor (hub massless)."""
    rotor = fixed_hub_joints(cfg, 0.0)
    m_r, c_r, J_r = rigid_sum(rotor)
    f = cfg.fuselage
    fus = Joint("fus", "R", "R", "x", -1, np.zeros(3), np.eye(3))
    fus.add_body(f.mass_kg, np.array(f.cg_m), np.diag(f.inertia_kg_m2))
    fus.add_body(m_r, c_r, J_r)
    values, axes = principal_axes(fus.inertia)
    J_hub = J_r + m_r * (np.dot(c_r, c_r) * np.eye(3) - np.outer(c_r, c_r))
    return MassProperties(fus.mass, fus.com, fus.inertia, values, axes, m_r, J_hub)


def suspension_modal(cfg: ModelConfig) -> tuple[np.ndarray, np.ndarray]:
    """m_i (kg, kg m^2) and omega_i = 2 pi f_s c^_i (rad/s) of the six suspension coordinates u v w alpha beta
    gamma: the rotor mass, and the rotor's moments of inertia about the suspension point."""
    rotor = fixed_hub_joints(cfg, 0.0)
    m_r, c_r, J_r = rigid_sum(rotor)
    d = c_r - np.array(cfg.suspension.point_m)
    J_s = J_r + m_r * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    m_i = np.array([m_r, m_r, m_r, J_s[0, 0], J_s[1, 1], J_s[2, 2]])
    f_hz = cfg.suspension.factor * np.array(cfg.suspension.normalised_hz)
    return m_i, 2.0 * np.pi * f_hz


def suspension_stiffness(cfg: ModelConfig) -> np.ndarray:
    """c_u, c_v, c_w (N/m) and c_alpha, c_beta, c_gamma (N m/rad) from eq. (3), c_i = m_i omega_i^2."""
    m_i, omega_i = suspension_modal(cfg)
    return m_i * omega_i**2


def suspension_damping(cfg: ModelConfig) -> np.ndarray:
    """d_u, d_v, d_w (N s/m) and d_alpha, d_beta, d_gamma (N m s/rad): d_i = 2 zeta_i m_i omega_i."""
    m_i, omega_i = suspension_modal(cfg)
    return 2.0 * np.array(cfg.suspension.damping_ratios) * m_i * omega_i


def helicopter_joints(cfg: ModelConfig, omega: float) -> list[Joint]:
    """The whole tree at main-rotor speed omega (rad/s)."""
    mp = mass_properties(cfg)
    eye = np.eye(3)
    cg, Rp = mp.cg_m, mp.principal_axes
    k_t = mp.mass_kg * (2.0 * np.pi * np.array(cfg.fuselage.free_body_translation_hz)) ** 2
    k_r = mp.principal_kg_m2 * (2.0 * np.pi * np.array(cfg.fuselage.free_body_rotation_hz)) ** 2
    joints: list[Joint] = []

    def add(label, family, kind, axis, position, frame, stiffness=0.0, parent=None, **kw):
        joints.append(Joint(label, family, kind, axis, len(joints) - 1 if parent is None else parent,
                            np.asarray(position, dtype=float), frame, stiffness, **kw))
        return len(joints) - 1

    for i, a in enumerate("xyz"):
        add(f"fus.{a}", "R", "P", a, cg, eye, k_t[i])
    for i, a in enumerate("xyz"):
        body = add(f"fus.r{a}", "R", "R", a, cg, Rp, k_r[i])
    f = cfg.fuselage
    joints[body].add_body(f.mass_kg, np.array(f.cg_m), np.diag(f.inertia_kg_m2))
    c, d = suspension_stiffness(cfg), suspension_damping(cfg)
    point = np.array(cfg.suspension.point_m)
    for i, (name, kind, a) in enumerate(zip(("u", "v", "w", "alpha", "beta", "gamma"), "PPPRRR", "xyzxyz")):
        hub = add(f"susp.{name}", "U", kind, a, point, eye, c[i], parent=body if i == 0 else None,
                  damping=d[i], speed=omega if name == "gamma" else 0.0)
    add_rotor(cfg, omega, joints, hub, np.zeros(3))
    t = cfg.tail_rotor
    if t is not None:
        m_t, c_t, J_t = _tail_rotor_body(cfg)
        joints[body].add_body(-m_t, c_t, -J_t)
        spin = t.spin_sign * t.speed_ratio * omega if t.spinning else 0.0
        tail = add("tail_rotor.spin", "R", "R", "y", c_t, eye, parent=body, speed=spin, driven=True)
        joints[tail].add_body(m_t, c_t, J_t)
    return joints
