"""Flap modes from h9's own rotating-beam finite-element model (:mod:`h9.structure`).

Two entry points:

* :func:`uniform_cantilever` ``(P)``: the report's Appendix C blade, a uniform beam clamped on the
  rotation axis, pitch 0, whose bending stiffness is scaled so that the first rotating flap frequency
  is P per rev (P = 1: no bending stiffness, the rotating string). The FE stiffness is
  K = a K_elastic + Omega^2 K_centrifugal; a is found by root-finding, so one assembly serves every P.
* :func:`configured_blade` ``(cfg, speed_hz)``: any configured blade (hinges, delta3, pitch, stiff root,
  the H9 blade included) at its rotor speed; its flap modes (label F) as a Rayleigh-Ritz basis.

Modes are normalised as the report's (int_0^1 phi^2 dr = 1, positive next to the root; see
:func:`h9.flap.blade.normalised`). Shapes are read from the FE nodal values w (flap) and
ry = -dw/dx, cubic between nodes exactly as the elements interpolate them; at a hinge node the
outboard slope adds the hinge rotation. The modal integrals (mass, stiffness, first moments) are
taken with the FE matrices themselves.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq

from h9 import config
from h9.flap.blade import FlapModes, normalised
from h9.linear import LinearSystem
from h9.modes import solve as solve_modes
from h9.structure.assembly import linear_system

PITCH_RATIO_MODE2 = 0.16
"""theta_q2 / theta_q1 of the report (eq. C1)."""
_CANTILEVER_BETA = (1.875104, 4.694091, 7.854757, 10.995541, 14.137168)
"""beta_n L of the nonrotating cantilever; (beta_1/beta_j)^2 = 0.1596 for j = 2 is the report's 0.16."""

_UNIFORM_BLADE = {
    "length_m": 8.0, "width_m": 0.01, "thickness_m": 0.001, "youngs_modulus_pa": 71.73e9, "shear_modulus_pa": 26.9e9,
    "density_kg_m3": 2796.0, "torsion_factor": 0.843, "tension": "exact",
}
"""The uniform cantilever; only EI / (m Omega^2 R^4) matters, which the scaling sets. The section is
thin (t / R = 1.25e-4) so that its rotary inertia, absent from the report's beam, is negligible (~1e-8)."""


def pitch_ratios(n_modes: int) -> np.ndarray:
    """theta_qj / theta_q1: 1, 0.16 (eq. C1), then (beta_1 / beta_j)^2, the same root-deflection rule."""
    ratio = [1.0, PITCH_RATIO_MODE2] + [(_CANTILEVER_BETA[0] / b) ** 2 for b in _CANTILEVER_BETA[2:]]
    if n_modes > len(ratio):
        raise ValueError(f"at most {len(ratio)} modes are supported, got {n_modes}")
    return np.array(ratio[:n_modes])


STRING_HINGE = 1e-4
"""Root hinge offset (fraction of R) of the P = 1 limit: the rotating string, nu_1 = 1 + 7.5e-5."""


def _blade_config(n_elements: int, hinged: bool) -> config.ModelConfig:
    blade = {**_UNIFORM_BLADE, "n_elements": n_elements}
    if hinged:
        blade["flap_hinge_m"] = STRING_HINGE * blade["length_m"]
    return config.from_dict({"name": "flap_uniform_cantilever", "blade": blade,
                             "rotor": {"n_blades": 1, "pitch_deg": 0.0}})


@lru_cache(maxsize=8)
def _cantilever_matrices(n_elements: int, hinged: bool) -> tuple[LinearSystem, np.ndarray, np.ndarray, np.ndarray]:
    """Flap-DOF blocks of the uniform blade: system, M, K_elastic, K_centrifugal / Omega^2."""
    cfg = _blade_config(n_elements, hinged)
    speed_hz = 1.0
    still, spinning = linear_system(cfg, 0.0), linear_system(cfg, speed_hz)
    flap = _flap_dofs(spinning)
    block = np.ix_(flap, flap)
    k_elastic = still.K[block]
    k_centrifugal = (spinning.K - still.K)[block] / (2.0 * math.pi * speed_hz) ** 2
    return spinning, spinning.M[block], k_elastic, k_centrifugal


def _lowest(m: np.ndarray, k: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Lowest ``n`` eigenpairs of k x = lambda m x, solved with the DOFs scaled to unit mass diagonal."""
    d = 1.0 / np.sqrt(np.diag(m))
    lam, vec = sla.eigh(k * np.outer(d, d), m * np.outer(d, d), subset_by_index=[0, n - 1])
    return lam, vec * d[:, None]


def _flap_dofs(system: LinearSystem) -> np.ndarray:
    """Mask of the out-of-plane DOFs w, ry and the flap hinge (decoupled from the rest at pitch 0, delta3 0)."""
    return np.array([lab.endswith((".w", ".ry", ".flap_hinge")) for lab in system.dof_labels])


def _stiffness_factor(flap_frequency: float, n_elements: int) -> float:
    """Factor a on the uniform blade's elastic stiffness that makes its first rotating flap frequency P."""
    p2 = float(flap_frequency) ** 2
    hinged = flap_frequency == 1.0
    _, m, k_el, k_cf = _cantilever_matrices(n_elements, hinged)
    nu2 = lambda a: _lowest(m, a * k_el + k_cf, 1)[0][0]  # noqa: E731
    base = nu2(0.0)
    if hinged:
        a = 0.0
    elif p2 < base:
        raise ValueError(f"P = {flap_frequency:g}: a clamped blade of {n_elements} elements has P >= "
                         f"{math.sqrt(base):.6f} (P = 1 exactly is the string limit; P in between needs a finer "
                         "beam: n_elements of h9.flap.derivatives)")
    else:
        hi = 1e-3
        while nu2(hi) < p2:
            hi *= 4.0
        a = brentq(lambda x: nu2(x) - p2, 0.0, hi, xtol=1e-14, rtol=1e-13)
    return a


def _stiffness_scale(flap_frequency: float, n_elements: int) -> tuple[LinearSystem, np.ndarray, np.ndarray]:
    """System, mass and stiffness (per Omega^2) of the uniform blade whose first rotating flap frequency is P."""
    system, m, k_el, k_cf = _cantilever_matrices(n_elements, flap_frequency == 1.0)
    return system, m, _stiffness_factor(flap_frequency, n_elements) * k_el + k_cf


def similarity_parameter(flap_frequency: float, n_elements: int = 32) -> float:
    """EI / (m Omega^2 R^4) of the uniform cantilever with first rotating flap frequency P (the report's Fig. 16)."""
    b = _UNIFORM_BLADE
    ei = b["youngs_modulus_pa"] * b["width_m"] * b["thickness_m"] ** 3 / 12.0
    mass = b["density_kg_m3"] * b["width_m"] * b["thickness_m"]
    return _stiffness_factor(flap_frequency, n_elements) * ei / (mass * b["length_m"] ** 4)


def _uniform_modes(vec_flap: np.ndarray, system: LinearSystem, m: np.ndarray, k: np.ndarray, source: str) -> FlapModes:
    flap = _flap_dofs(system)
    vec = np.zeros((system.n_dof, vec_flap.shape[1]))
    vec[flap] = vec_flap
    big_m, big_k = np.zeros((system.n_dof,) * 2), np.zeros((system.n_dof,) * 2)
    big_m[np.ix_(flap, flap)], big_k[np.ix_(flap, flap)] = m, k
    return _flap_modes(vec, big_m, big_k, system, 0.0, pitch_ratios(vec.shape[1]), source, False)


@lru_cache(maxsize=256)
def uniform_cantilever(flap_frequency: float, n_modes: int = 2, n_elements: int = 32) -> FlapModes:
    """The report's blade: uniform, clamped at r = 0, first rotating flap frequency P per rev (rotating modes).

    Without bending stiffness a clamped FE blade stays stiffer than the string (nu_1 = 1.0028 with 32
    elements: the root boundary layer is thinner than an element); P = 1 exactly is therefore the
    string limit itself, the blade without bending stiffness on a root hinge at r = 1e-4
    (nu_1 = 1.00008, shapes the odd Legendre polynomials). Values between are not reachable.
    """
    system, m, k = _stiffness_scale(flap_frequency, n_elements)
    _, vec = _lowest(m, k, n_modes)
    return _uniform_modes(vec, system, m, k, f"uniform cantilever (FEM, {n_elements} elements), P = {flap_frequency:g}")


def nonrotating_basis(flap_frequency: float, n_modes: int = 2, n_elements: int = 32) -> FlapModes:
    """The uniform blade with ``n_modes`` nonrotating cantilever modes as modal functions (the report's Fig. 21).

    The modes are coupled through the centrifugal stiffness; as in the report, the bending stiffness is
    chosen so that the first eigenfrequency of this reduced model equals P.
    """
    if not flap_frequency > 1.0:
        raise ValueError(f"P must exceed 1 for a nonrotating-mode basis, got {flap_frequency:g}")
    system, m, k_el, k_cf = _cantilever_matrices(n_elements, False)
    _, vec = _lowest(m, k_el, n_modes)
    m_r, k_el_r, k_cf_r = (vec.T @ a @ vec for a in (m, k_el, k_cf))
    nu2 = lambda a: sla.eigh(a * k_el_r + k_cf_r, m_r, eigvals_only=True)[0]  # noqa: E731
    p2 = float(flap_frequency) ** 2
    hi = 1e-3
    while nu2(hi) < p2:
        hi *= 4.0
    a = brentq(lambda x: nu2(x) - p2, 0.0, hi, xtol=1e-14, rtol=1e-13) if nu2(0.0) < p2 else 0.0
    if nu2(a) > p2 * (1 + 1e-9):
        raise ValueError(f"P = {flap_frequency:g} is below what {n_modes} nonrotating modes can represent")
    return _uniform_modes(vec, system, m, a * k_el + k_cf,
                          f"uniform cantilever, {n_modes} nonrotating modes, P = {flap_frequency:g}")


def configured_blade(cfg: config.ModelConfig, speed_hz: float, n_modes: int = 2) -> FlapModes:
    """The first ``n_modes`` flap modes (label F) of one blade of ``cfg`` at ``speed_hz`` (Hz), hub fixed.

    Real mode shapes (phase-aligned on the tip flap deflection) form a Ritz basis, so mass and stiffness
    are the projected FE matrices. Their torsion, averaged over the span with the hover lift weight r^2,
    is the built-in pitch-flap coupling (it carries delta3 through the skewed flap hinge).
    """
    if cfg.blade is None:
        raise ValueError("configured_blade needs a model with a [blade] section")
    if not speed_hz > 0:
        raise ValueError(f"speed_hz must be positive, got {speed_hz}")
    data = config.to_dict(cfg)
    one_blade = config.from_dict({"name": cfg.name, "blade": data["blade"], "rotor": {**data["rotor"], "n_blades": 1}})
    system = linear_system(one_blade, speed_hz)
    modes = solve_modes(system, n_modes=min(system.n_dof, 6 * n_modes + 6))
    flap = [i for i, lab in enumerate(modes.labels) if lab.endswith(".F") and modes.frequency_hz[i] > 0]
    if len(flap) < n_modes:
        raise ValueError(f"the blade has only {len(flap)} flap modes, asked for {n_modes}")
    tip = system.index(f"b1.n{len(_node_x(system)) - 1}.w")
    vec = modes.shapes[:, flap[:n_modes]]
    vec = np.real(vec * np.exp(-1j * np.angle(vec[tip]))[None, :])
    return _flap_modes(vec, system.M, system.K / system.omega_rad_s**2, system, cfg.rotor.delta3_deg,
                       pitch_ratios(n_modes),
                       f"{cfg.name} at {speed_hz:g} Hz (FEM), modes {[modes.labels[i] for i in flap[:n_modes]]}", True)


def _node_x(system: LinearSystem) -> np.ndarray:
    """Node radii (m) of blade 1, node 0 (the clamped root at x = 0) included."""
    x = {0: 0.0}
    for lab, pos in zip(system.dof_labels, system.dof_position_m):
        parts = lab.split(".")
        if parts[0] == "b1" and parts[1].startswith("n") and parts[1][1:].isdigit():
            x[int(parts[1][1:])] = float(pos)
    return np.array([x[i] for i in range(len(x))])


def _flap_hinge(system: LinearSystem, delta3_deg: float) -> tuple[int, int, np.ndarray] | None:
    """(node, DOF index, axis) of blade 1's flap hinge, or None; the axis is (sin d3, cos d3, 0)."""
    if "b1.flap_hinge" not in system.dof_labels:
        return None
    dof = system.index("b1.flap_hinge")
    node = int(np.argmin(np.abs(_node_x(system) - system.dof_position_m[dof])))
    d3 = math.radians(delta3_deg)
    return node, dof, np.array([math.sin(d3), math.cos(d3), 0.0])


def _nodal(vec: np.ndarray, system: LinearSystem, dof: str,
           hinge: tuple[int, int, np.ndarray] | None, component: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodal values of ``dof`` (w, ry or rx) per mode (J, n_nodes), inboard and outboard of a hinge node.

    ``vec`` is indexed like ``system``'s DOFs; ``component`` is the hinge axis component that adds the
    hinge angle to this rotation outboard (None for a displacement: pass -1).
    """
    n_nodes = len(_node_x(system))
    inboard = np.zeros((vec.shape[1], n_nodes))
    for i in range(1, n_nodes):
        inboard[:, i] = vec[system.index(f"b1.n{i}.{dof}")]
    outboard = inboard.copy()
    if hinge is not None and component >= 0:
        node, col, axis = hinge
        outboard[:, node] += axis[component] * vec[col]
    return inboard, outboard


def _flap_modes(vec: np.ndarray, m: np.ndarray, k: np.ndarray, system: LinearSystem, delta3_deg: float,
                ratio: np.ndarray, source: str, with_torsion: bool) -> FlapModes:
    """FlapModes from FE vectors ``vec`` (columns over ``system``'s DOFs), mass m and stiffness k / Omega^2."""
    x = _node_x(system)
    radius = x[-1]
    hinge = _flap_hinge(system, delta3_deg)
    w, _ = _nodal(vec, system, "w", hinge, -1)
    scale = radius / w[:, -1]  # tip deflection = R, i.e. phi(1) = 1
    vec = vec * scale[None, :]
    w, _ = _nodal(vec, system, "w", hinge, -1)
    ry_in, ry_out = _nodal(vec, system, "ry", hinge, 1)
    phi = w / radius
    hermite = np.stack([phi[:, :-1], -ry_out[:, :-1], phi[:, 1:], -ry_in[:, 1:]], axis=-1)
    unit, rigid = np.zeros(system.n_dof), np.zeros(system.n_dof)
    for i in range(1, len(x)):
        unit[system.index(f"b1.n{i}.w")] = 1.0
        rigid[system.index(f"b1.n{i}.w")] = x[i]
        rigid[system.index(f"b1.n{i}.ry")] = -1.0
    inertia = rigid @ m @ rigid  # I_b = int m x^2 dx (+ rotary inertia), kg m^2
    mass = vec.T @ m @ vec / inertia
    stiffness = vec.T @ k @ vec / inertia
    coupling = np.zeros(vec.shape[1])
    if with_torsion:  # span average of the torsion with the hover lift weight r^2
        _, rx = _nodal(vec, system, "rx", hinge, 0)
        r = x / radius
        coupling = 3.0 * np.trapezoid(rx * r**2, r, axis=1)
    return normalised(FlapModes(
        breakpoints=x / radius, hermite=hermite, mass=0.5 * (mass + mass.T),
        stiffness=0.5 * (stiffness + stiffness.T), shear_mass=radius * (vec.T @ m @ unit) / inertia,
        moment_mass=(vec.T @ m @ rigid) / inertia, pitch_ratio=ratio, pitch_coupling=coupling, source=source,
        hinge_angle=None if hinge is None else vec[hinge[1]],
    ))
