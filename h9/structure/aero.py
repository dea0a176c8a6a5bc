"""FEM side of the blade aerodynamics: the strip theory of :mod:`h9.airloads` linearized about the hover trim.

Every blade section (element Gauss points, 5 per piece, pieces split at the root cutout, the pitch bearing
and the tip-loss radius B R) carries the section loads F_n, F_t of :func:`h9.airloads.section_loads` at
the trim velocities U_T = Omega x, U_P = v_i (uniform inflow of :func:`h9.airloads.hover_trim`) and the
collective theta_0 (0 inboard of the pitch bearing). Linearized in the unperturbed rotating blade frame
(axes x radial, y in the direction of rotation, z up; u, v, w, rx, ry = -w', rz = v' the section's
displacement and rotation there, the hub's rigid field included):

    dU_T = v' + Omega u,   dU_P = w',   dtheta = rx
    dF_z = F_n,UT dU_T + F_n,UP dU_P + F_n,theta dtheta,   dF_y = -(F_t,UT dU_T + F_t,UP dU_P + F_t,theta dtheta)
    dF_x = F_n0 ry + F_t0 rz    (the steady loads turning with the deformed span axis)

(the aerodynamic frame turns with the span axis, not with rx, which is pitch). Virtual work
int du . dF dx with the element shape functions gives, per blade in its full DOFs (6 per node copy),
the generalized airload f = f0 - C_a u_full' - K_a u_full (:class:`BladeAirloads`). A rigid rotation of
the rotor changes no angle of attack (the pitch rx it adds is cancelled by the U_P of its rigid-field
velocity) but turns the thrust with the disc: the in-plane part through dF_t = L rx, the radial part
through dF_x; both are needed for the thrust to stay normal to the disc.

* Blades on a fixed hub: u_full = T q, so D += T^T C_a T, K += T^T K_a T.
* The helicopter: u_full = P(t) q_f + T q_b = Q z (:mod:`h9.structure.helicopter`, Q = [P, T], P the hub's
  rigid field in the blade frame), so u_full' = Q z' + Q' z with Q' = [P', 0] and Q^T f gives
  D_a = Q^T C_a Q and K_a = Q^T K_a T on the blade columns, periodic like the kinetic coupling forms
  (:func:`coupled_blocks`). The fixed-frame columns of K_a are zero: a static displacement or tilt of the
  hub (q_f held, q_b = 0) leaves the airloads as they are, turned with the hub. The steady airloads are
  taken as balanced by the trim, by loads that move with the fuselage (weight and anti-torque in a trimmed
  hover), so their turning with a tilted hub is balanced too. (Linearized without that balance, the
  steady thrust turning with the hub but acting at the undisplaced point, Q^T (C_a P' + K_a P) would give
  the free body spurious moments of -T h about any point at height h below the hub, real eigenvalues up
  to 5 1/s.) The hub's velocities, translation and rotation rates, enter in full through D_a.

Neglected (docs/aero.md measures it): the static deflection under the steady airloads (coning, lag, twist;
the linearization is about the undeformed state) and the work of the steady airloads on second-order
kinematics (their geometric stiffness beyond the turning of the load with the section). The constant f0
(the trim's thrust and torque) is not part of the homogeneous linear system, nor is whatever would
balance it on the free body (no gravity, no trim of the fuselage). The inflow is uniform and frozen in
space (no dynamic inflow).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from h9 import airloads
from h9.airloads import HoverTrim, LiftingBlade, section_loads
from h9.config import ModelConfig
from h9.structure.beam import _shape_rows
from h9.structure.blade import BladeMatrices


@dataclass(frozen=True)
class BladeAirloads:
    """Linearized airloads of one blade in its full DOFs (n_full = 6 per node copy): f = f0 - Ca u' - Ka u (SI)."""

    Ca: np.ndarray
    Ka: np.ndarray
    f0: np.ndarray

    def on_fixed_hub(self, bm: BladeMatrices) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """D, K and the steady load in the reduced blade DOFs (hub fixed): T^T Ca T, T^T Ka T, T^T f0."""
        T = bm.T
        return T.T @ self.Ca @ T, T.T @ self.Ka @ T, T.T @ self.f0


def _element_copies(bm: BladeMatrices) -> np.ndarray:
    """(n_elements, 2) node copies an element joins: left node's outboard copy, right node's inboard copy."""
    first = np.searchsorted(bm.copy_x, bm.node_x, side="left")
    last = np.searchsorted(bm.copy_x, bm.node_x, side="right") - 1
    return np.column_stack([last[:-1], first[1:]])


def blade_airloads(bm: BladeMatrices, lb: LiftingBlade, omega: float, inflow_m_s: float) -> BladeAirloads:
    """C_a, K_a, f0 of one blade at Omega (rad/s) and uniform inflow v_i (m/s) (module docstring)."""
    n_full = 6 * len(bm.copy_x)
    Ca, Ka = np.zeros((n_full, n_full)), np.zeros((n_full, n_full))
    f0 = np.zeros(n_full)
    for e, (left, right) in enumerate(_element_copies(bm)):
        a, b = bm.node_x[e], bm.node_x[e + 1]
        x, w = airloads.span_points(lb, (a, b))
        inside = (x > a) & (x < b)
        x, w = x[inside], w[inside]
        if len(x) == 0:
            continue
        s = section_loads(omega * x, inflow_m_s, airloads.pitch_at(lb, x), lift_slope=lb.lift_slope_at(x),
                          drag_coefficient=lb.drag_at(x), half_rho_chord=lb.half_rho_chord)
        rows = [_shape_rows(b - a, (xi - a) / (b - a)) for xi in x]
        N = {k: np.array([r[k] for r in rows]) for k in ("u", "v", "w", "phi", "dv", "dw")}  # (n_points, 12)

        def form(left_rows: np.ndarray, coef: np.ndarray, right_rows: np.ndarray, w: np.ndarray = w) -> np.ndarray:
            return np.einsum("pi,p,pj->ij", left_rows, w * coef, right_rows)

        # -dQ/du': Q = int N_w^T dF_z + N_v^T dF_y + N_u^T dF_x
        c_el = -(form(N["w"], s.dn_dut, N["v"]) + form(N["w"], s.dn_dup, N["w"])
                 - form(N["v"], s.dt_dut, N["v"]) - form(N["v"], s.dt_dup, N["w"]))
        k_el = -(form(N["w"], omega * s.dn_dut, N["u"]) + form(N["w"], s.dn_dtheta, N["phi"])
                 - form(N["v"], omega * s.dt_dut, N["u"]) - form(N["v"], s.dt_dtheta, N["phi"])
                 - form(N["u"], s.normal, N["dw"]) + form(N["u"], s.tangential, N["dv"]))
        f_el = N["w"].T @ (w * s.normal) - N["v"].T @ (w * s.tangential)
        idx = np.r_[6 * left : 6 * left + 6, 6 * right : 6 * right + 6]
        ix = np.ix_(idx, idx)
        Ca[ix] += c_el
        Ka[ix] += k_el
        f0[idx] += f_el
    return BladeAirloads(Ca, Ka, f0)


@dataclass(frozen=True)
class RotorAirloads:
    """The airloads of every blade (blade 1 first; equal blades share one object) and the rotor's trim."""

    blades: tuple[BladeAirloads, ...]
    lifting: tuple[LiftingBlade, ...]
    trim: HoverTrim
    lock_number: float
    omega: float

    def summary(self, static: dict[str, float] | None = None) -> dict[str, object]:
        """The trim for LinearSystem.meta["aero"]: Lock number, C_T, lambda, thrust, torque (+ ``static``)."""
        t = self.trim
        return {"lock_number": self.lock_number, "thrust_coefficient": t.thrust_coefficient,
                "inflow_ratio": t.inflow_ratio, "inflow": "momentum" if t.momentum else "given",
                "thrust_n": t.thrust_n, "torque_nm": t.torque_nm, **(static or {})}


def rotor_airloads(cfg: ModelConfig, bms: Sequence[BladeMatrices], omega: float) -> RotorAirloads | None:
    """Airloads of the rotor of ``cfg`` (matrices ``bms``, one per blade) at Omega; None without ``[aero]``."""
    if cfg.aero is None:
        return None
    lifting = airloads.rotor_lifting_blades(cfg)
    trim = airloads.hover_trim(lifting, omega, cfg.aero)
    v_i = trim.inflow_m_s(omega, lifting[0].radius_m)
    built: dict[tuple[int, int], BladeAirloads] = {}
    out = []
    for bm, lb in zip(bms, lifting, strict=True):
        key = (id(bm), id(lb))
        if key not in built:
            built[key] = blade_airloads(bm, lb, omega, v_i)
        out.append(built[key])
    return RotorAirloads(tuple(out), lifting, trim, airloads.lock_number(cfg.blades[0], cfg.aero), omega)


def static_deflection(bm: BladeMatrices, ba: BladeAirloads, D_K: tuple[np.ndarray, np.ndarray]) -> dict[str, float]:
    """Blade 1's linear static response to the steady airloads on a fixed hub, (K + K_a) q = f0 (``D_K`` = the
    blade's structural D, K at the speed): tip flap w/R (coning), lag v/R and twist rx, in deg."""
    _, K = D_K
    _, Ka, f0 = ba.on_fixed_hub(bm)
    q = np.linalg.solve(K + Ka, f0)
    tip = len(bm.node_x) - 1
    R = bm.node_x[-1]

    def at(dof: str) -> float:
        return float(q[bm.dofs.labels.index(f"n{tip}.{dof}")])

    return {"coning_deg": math.degrees(at("w") / R), "lag_deg": math.degrees(at("v") / R),
            "tip_twist_deg": math.degrees(at("rx"))}


def coupled_blocks(ba: BladeAirloads, P: np.ndarray, T: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One blade's aerodynamic D, K in the helicopter's z = [q_f, q_b] (module docstring): the fixed-frame
    rows D_f (12 x (12 + nb)) and K_fb (12 x nb, blade columns), the blade rows' fixed columns D_bf
    (nb x 12) and the constant blade block (D_bb, K_bb); K has no fixed-frame columns."""
    CaP, CaT, KaT = ba.Ca @ P, ba.Ca @ T, ba.Ka @ T
    D_f = np.hstack([P.T @ CaP, P.T @ CaT])
    return D_f, P.T @ KaT, T.T @ CaP, T.T @ CaT, T.T @ KaT
