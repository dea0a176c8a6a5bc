"""Finite-element model of the complete free-flying H9 in mixed coordinates.

DOFs: the fuselage (``fus.x|y|z``: translation of the point at the hub's nominal position, the origin;
``fus.rx|ry|rz``: small rotations about the basic axes), the suspension (``susp.u|v|w``: translation of
the shaft's lower end relative to the fuselage, ``susp.alpha|beta``: tilt, ``susp.gamma``: drive-train
torsion), all inertial, and the blade DOFs relative to the rotating hub frame of each blade.

Kinematics. The rigid massless shaft carries the hub: its small rotation is theta_h = theta_f + (alpha,
beta, gamma) and its translation d_h = d_f + (u, v, w) + (alpha, beta, gamma) x (O - S) with S the
suspension point. A blade point at X + u in its frame (azimuth psi_k = Omega t + psi_k0) is at
R = d_h + Lambda(theta_h) R_z(psi_k) (X + u), Lambda = I + [theta]x + 1/2 [theta]x^2. The kinetic energy
to second order is T = 1/2 z'^T M(t) z' + z'^T C(t) z + 1/2 z^T E(t) z, and Lagrange's equations of
this periodic system are

    M z'' + (M' + C - C^T) z' + (C' - E + K_V) z = 0.

The first-order part of R is the blade's FE kinetic energy applied to the blade displacement plus the
rigid field of the hub motion; the second-order terms (hub rotation times blade motion, hub rotation
squared) are added with the blade's translational mass. M' and C' are taken by a 4th-order central
difference in time. Evaluated at one instant this is the paper's frozen linearization; ``at_azimuth``
gives the same at any other rotor azimuth (for Floquet).

Every blade has its own matrices (``cfg.blades``; equal blades share one assembly, so a symmetric
rotor's blocks are bitwise equal): its blocks of M, C, E, K_V and D, its part of the rotor's rigid-body
inertia and so of the suspension's m_i and the total mass properties (of the rotor at rotor.azimuth_deg:
a dissimilar rotor's depend on where its blades stand; they stay constant over ``at_azimuth``). As in
:mod:`h9.structure.rigid_rotor`, a dissimilar rotor's matrices are the homogeneous part only (its imbalance
forces are not modelled).

Suspension stiffness, eq. (3): c_i = m_i (2 pi f_s c^_i)^2 with m_i the rotor mass (u, v, w) and the
rotor's moments of inertia about the suspension point (alpha, beta, gamma), computed from the blade
mass matrices; suspension dampers d_i = 2 zeta_i m_i (2 pi f_s c^_i) with the same m_i. Free-body springs
at the total CG: translations along the basic axes with the total mass, rotations about the principal
axes with the principal inertias. The tail rotor adds only its spin: the gyroscopic matrix -[h]x on the
fuselage rotation rates, h = J_s Omega_tr (+-e_y). The blades' own damping (lag dampers, structural
damping; :class:`h9.structure.blade.BladeMatrices`) acts on their relative DOFs, so it enters D as their
diagonal blocks, as the suspension dampers do on the suspension DOFs (docs/damping.md).

Aerodynamics (``[aero]``, docs/aero.md): every blade's linearized strip-theory airloads
(:mod:`h9.structure.aero`) act on its full displacement u = P q_f + T q_b, so the hub motion enters the
section velocities; they add Q^T C_a Q to D and Q^T K_a T (blade columns only: a static hub displacement
carries the trimmed airloads along) to K (``aero_forms``), periodic like the coupling forms.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from h9.config import ModelConfig
from h9.linear import Dofs, LinearSystem
from h9.rigid_body import principal_axes, rigid_body_mass, skew
from h9.structure.aero import coupled_blocks, rotor_airloads, static_deflection
from h9.structure.assembly import blade_azimuths, rotor_blades
from h9.structure.blade import BladeMatrices

FIXED_LABELS = ("fus.x", "fus.y", "fus.z", "fus.rx", "fus.ry", "fus.rz",
                "susp.u", "susp.v", "susp.w", "susp.alpha", "susp.beta", "susp.gamma")
FIXED_FAMILY = ("R",) * 6 + ("U",) * 6
NF = len(FIXED_LABELS)


def _rz(psi: float) -> np.ndarray:
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class _BladeFields:
    """Rigid fields of one blade in its full DOF space (n_full x 3 each) and its mass integrals."""

    translation: np.ndarray  # unit translations along the blade-frame axes
    rotation: np.ndarray  # unit small rotations about the blade-frame axes
    linear: np.ndarray  # translation fields x * e_j (for the second-order terms)
    mass_kg: float
    second_moment_kg_m2: float  # sum m x^2


def _blade_fields(bm: BladeMatrices) -> _BladeFields:
    n = len(bm.copy_x)
    tr = np.zeros((6 * n, 3))
    rot = np.zeros((6 * n, 3))
    lin = np.zeros((6 * n, 3))
    for k, x in enumerate(bm.copy_x):
        u, v, w, rx, ry, rz = (6 * k + j for j in range(6))
        tr[[u, v, w], [0, 1, 2]] = 1.0
        # rotation eta: translation eta x (x e_x) = x (0, eta_z, -eta_y), section rotation eta
        rot[rx, 0] = 1.0
        rot[w, 1], rot[ry, 1] = -x, 1.0
        rot[v, 2], rot[rz, 2] = x, 1.0
        # translation fields x e_j with their slopes (ry = -w', rz = v')
        lin[u, 0] = x
        lin[v, 1], lin[rz, 1] = x, 1.0
        lin[w, 2], lin[ry, 2] = x, -1.0
    Mt = bm.full_Mt
    mass = float(tr[:, 0] @ Mt @ tr[:, 0])
    i2 = float(lin[:, 0] @ Mt @ lin[:, 0])
    return _BladeFields(tr, rot, lin, mass, i2)


def hub_maps(cfg: ModelConfig) -> tuple[np.ndarray, np.ndarray]:
    """A_d, A_theta (3 x 12): hub translation and small rotation from the fixed-frame DOFs."""
    assert cfg.suspension is not None
    arm = -np.asarray(cfg.suspension.point_m)  # O - S
    A_d = np.zeros((3, NF))
    A_t = np.zeros((3, NF))
    A_d[:, 0:3] = np.eye(3)
    A_d[:, 6:9] = np.eye(3)
    A_d[:, 9:12] = -skew(arm)  # alpha x arm = -[arm]x alpha
    A_t[:, 3:6] = np.eye(3)
    A_t[:, 9:12] = np.eye(3)
    return A_d, A_t


def rotor_rigid_inertia(blades: Sequence[BladeMatrices], fields: Sequence[_BladeFields], azimuths: Sequence[float],
                        point: np.ndarray) -> np.ndarray:
    """6 x 6 rigid-body mass matrix of the (non-spinning) rotor for translation/rotation about ``point``:
    the sum over the blades (matrices and rigid fields, blade 1 first) at their ``azimuths`` (rad)."""
    Mr = np.zeros((6, 6))
    for bm, fl, psi in zip(blades, fields, azimuths, strict=True):
        R = _rz(psi)
        # a rigid motion (t, r) about point: blade-frame translation R^T (t + r x (O - point)), rotation R^T r
        B = np.hstack([fl.translation @ R.T, fl.translation @ R.T @ (-skew(-point)) + fl.rotation @ R.T])
        Mr += B.T @ bm.full_M @ B
    return Mr


def _suspension_rad_s(cfg: ModelConfig) -> np.ndarray:
    """2 pi f_s c^_i (rad/s) of the six suspension DOFs, eq. (3)."""
    assert cfg.suspension is not None
    return 2.0 * math.pi * (cfg.suspension.factor * np.asarray(cfg.suspension.normalised_hz))


def suspension_stiffness(cfg: ModelConfig, rotor_inertia: np.ndarray) -> np.ndarray:
    """Diagonal suspension stiffness (N/m, N m/rad) from eq. (3) with the rotor's m_i."""
    return np.diag(rotor_inertia) * _suspension_rad_s(cfg) ** 2


def suspension_damping(cfg: ModelConfig, rotor_inertia: np.ndarray) -> np.ndarray:
    """Diagonal suspension dampers d_i = 2 zeta_i m_i (2 pi f_s c^_i) (N s/m, N m s/rad), the m_i of
    :func:`suspension_stiffness`: zeta_i is the damping ratio of the one-DOF movement c^_i describes."""
    assert cfg.suspension is not None
    return 2.0 * np.asarray(cfg.suspension.damping_ratios) * np.diag(rotor_inertia) * _suspension_rad_s(cfg)


@dataclass(frozen=True)
class _BladeForms:
    """One blade's time-invariant pieces of :meth:`HelicopterModel.coupling_forms` at the model's Omega:
    C0 = Omega full_C, E0 = -Omega^2 full_Kw and their products with the reduction T (TMf = T^T full_M,
    TC0 = T^T C0, TC0t = T^T C0^T, TE0 = T^T E0, C0T = C0 T, E0T = E0 T)."""

    bm: BladeMatrices
    fields: _BladeFields
    C0: np.ndarray
    E0: np.ndarray
    TMf: np.ndarray
    TC0: np.ndarray
    TC0t: np.ndarray
    TE0: np.ndarray
    C0T: np.ndarray
    E0T: np.ndarray
    lin_Mt_T: np.ndarray  # 3 x nb: sum m x e_j . u


def _blade_forms(bm: BladeMatrices, fl: _BladeFields, w: float) -> _BladeForms:
    C0 = w * bm.full_C
    E0 = -(w**2) * bm.full_Kw
    T = bm.T
    return _BladeForms(bm, fl, C0, E0, T.T @ bm.full_M, T.T @ C0, T.T @ C0.T, T.T @ E0, C0 @ T, E0 @ T,
                       fl.linear.T @ bm.full_Mt @ T)


class HelicopterModel:
    """The coupled H9 at rotor speed ``omega`` (rad/s); ``system(psi1)`` linearizes at blade-1 azimuth psi1."""

    def __init__(self, cfg: ModelConfig, speed_hz: float):
        if cfg.fuselage is None or cfg.suspension is None or cfg.blade is None:
            raise ValueError("the helicopter model needs [blade], [fuselage] and [suspension]")
        self.cfg = cfg
        self.omega = 2.0 * math.pi * speed_hz
        self.blades = rotor_blades(cfg)
        fields = {id(bm): _blade_fields(bm) for bm in self.blades}
        self.fields = tuple(fields[id(bm)] for bm in self.blades)
        forms = {id(bm): _blade_forms(bm, fields[id(bm)], self.omega) for bm in self.blades}
        self._forms = tuple(forms[id(bm)] for bm in self.blades)
        self.A_d, self.A_t = hub_maps(cfg)
        self.nb = len(self.blades[0].dofs)
        self.n_blades = cfg.rotor.n_blades
        self.n = NF + self.n_blades * self.nb
        self.air = rotor_airloads(cfg, self.blades, self.omega)
        self._constant_parts()

    # ---- parts that do not depend on time ---------------------------------------------------------

    def _constant_parts(self) -> None:
        cfg, w = self.cfg, self.omega
        fus, sus = cfg.fuselage, cfg.suspension
        assert fus is not None and sus is not None
        n = self.n
        # kinetic forms of the fuselage (DOFs 0..5); shaft and hub are massless
        self.M0 = np.zeros((n, n))
        self.M0[:6, :6] = rigid_body_mass(fus.mass_kg, np.asarray(fus.cg_m), np.diag(fus.inertia_kg_m2))
        # potential energy: blades (relative DOFs), suspension, free-body springs
        self.KV = np.zeros((n, n))
        kb = {id(bm): bm.K0 + w**2 * bm.KN for bm in self.blades}
        for k, bm in enumerate(self.blades):
            s = self._blade_slice(k)
            self.KV[s, s] = kb[id(bm)]
        point = np.asarray(sus.point_m)
        self.rotor_inertia_at_suspension = rotor_rigid_inertia(self.blades, self.fields, blade_azimuths(cfg), point)
        c = suspension_stiffness(cfg, self.rotor_inertia_at_suspension)
        self.KV[6:12, 6:12] += np.diag(c)
        self.KV[:6, :6] += self._free_body_springs()
        # constant part of D: tail-rotor gyroscopics on the fuselage rotation rates, suspension dampers,
        # the blades' own dampers (relative DOFs)
        self.D_const = np.zeros((n, n))
        tr = cfg.tail_rotor
        if tr is not None and tr.spinning:
            h = tr.spin_sign * tr.spin_inertia_kg_m2 * tr.speed_ratio * w * np.array([0.0, 1.0, 0.0])
            self.D_const[3:6, 3:6] = -skew(h)
        self.D_const[6:12, 6:12] += np.diag(suspension_damping(cfg, self.rotor_inertia_at_suspension))
        for k, bm in enumerate(self.blades):
            s = self._blade_slice(k)
            self.D_const[s, s] += bm.damping

    def total_mass_properties(self) -> tuple[float, np.ndarray, np.ndarray]:
        """Total mass (kg), CG (m) and inertia about the CG in basic axes (kg m^2) of the non-spinning H9."""
        fus = self.cfg.fuselage
        assert fus is not None
        Mr = rotor_rigid_inertia(self.blades, self.fields, blade_azimuths(self.cfg), np.zeros(3))
        Mt = rigid_body_mass(fus.mass_kg, np.asarray(fus.cg_m), np.diag(fus.inertia_kg_m2)) + Mr
        m = Mt[0, 0]
        cg = np.array([Mt[5, 1], Mt[3, 2], Mt[4, 0]]) / m  # M_theta_d = m [cg]x
        J_origin = Mt[3:, 3:]
        J_cg = J_origin + m * skew(cg) @ skew(cg)
        return m, cg, J_cg

    def _free_body_springs(self) -> np.ndarray:
        fus = self.cfg.fuselage
        assert fus is not None
        m, cg, J = self.total_mass_properties()
        inertias, axes = principal_axes(J)
        kt = m * (2.0 * math.pi * np.asarray(fus.free_body_translation_hz)) ** 2
        kr = inertias * (2.0 * math.pi * np.asarray(fus.free_body_rotation_hz)) ** 2
        # translation of the CG: d + theta x cg = d - [cg]x theta
        B = np.hstack([np.eye(3), -skew(cg)])
        K = B.T @ np.diag(kt) @ B
        K[3:, 3:] += axes @ np.diag(kr) @ axes.T
        return K

    def _blade_slice(self, k: int) -> slice:
        return slice(NF + k * self.nb, NF + (k + 1) * self.nb)

    # ---- time-dependent kinetic forms -------------------------------------------------------------

    def _constant_kinetic_forms(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The time-invariant parts of M, C, E: the fuselage and the blade-blade blocks."""
        M = self.M0.copy()
        C = np.zeros_like(M)
        E = np.zeros_like(M)
        w = self.omega
        blocks = {id(bm): (bm.M, w * bm.C, -(w**2) * bm.Kw) for bm in self.blades}
        for k, bm in enumerate(self.blades):
            b = self._blade_slice(k)
            M[b, b], C[b, b], E[b, b] = blocks[id(bm)]
        return M, C, E

    def _rigid_field(self, fl: _BladeFields, Rt: np.ndarray, wz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """P (n_full x 12), the blade-frame rigid field of the hub motion for the blade frame R_z(psi) (Rt its
        transpose), and its time derivative P' (``wz`` = Omega [e_z]x)."""
        Rt_dot = -wz @ Rt
        P = fl.translation @ Rt @ self.A_d + fl.rotation @ Rt @ self.A_t
        Pd = fl.translation @ Rt_dot @ self.A_d + fl.rotation @ Rt_dot @ self.A_t
        return P, Pd

    def aero_forms(self, psi1: float) -> tuple[np.ndarray, np.ndarray]:
        """The airloads' D_a, K_a (n x n) with blade 1 at psi1: Q^T C_a Q and Q^T K_a T on the blade columns,
        Q = [P, T] (:mod:`h9.structure.aero`: no fixed-frame columns in K_a); zero without ``[aero]``."""
        n = self.n
        Da, Ka = np.zeros((n, n)), np.zeros((n, n))
        if self.air is None:
            return Da, Ka
        wz = self.omega * skew(np.array([0.0, 0.0, 1.0]))
        f = slice(0, NF)
        for k, (bf, ba) in enumerate(zip(self._forms, self.air.blades)):
            P, _ = self._rigid_field(bf.fields, _rz(psi1 + 2.0 * math.pi * k / self.n_blades).T, wz)
            b = self._blade_slice(k)
            D_f, K_fb, D_bf, D_bb, K_bb = coupled_blocks(ba, P, bf.bm.T)
            Da[f, f] += D_f[:, :NF]
            Da[f, b] += D_f[:, NF:]
            Ka[f, b] += K_fb
            Da[b, f] += D_bf
            Da[b, b] += D_bb
            Ka[b, b] += K_bb
        return Da, Ka

    def coupling_forms(self, t: float, psi1: float) -> list[tuple[np.ndarray, np.ndarray]]:
        """Time-dependent rows and columns of M, C, E (blade 1 at psi1 + Omega t).

        For each form X the pair (X[f, :], X[b, f]) with f the 12 fixed-frame DOFs and b all blade DOFs;
        the rest of X is constant (``_constant_kinetic_forms``).
        """
        w = self.omega
        n, nbt = self.n, self.n - NF
        Mr, Cr, Er = (np.zeros((NF, n)) for _ in range(3))
        Mc, Cc, Ec = (np.zeros((nbt, NF)) for _ in range(3))
        f = slice(0, NF)
        La = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])  # La eta = e_y x eta
        Lc = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 0.0, 0.0]])  # (La eta) x e_z
        Sb = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
        De = np.diag([1.0, 0.0, 1.0])
        wz = w * skew(np.array([0.0, 0.0, 1.0]))
        for k, bf in enumerate(self._forms):
            fl, Mf, T = bf.fields, bf.bm.full_M, bf.bm.T
            psi = psi1 + w * t + 2.0 * math.pi * k / self.n_blades
            Rt = _rz(psi).T
            # first order: blade displacement u = P q_f + T q_b, with P the rigid field of the hub motion
            P, Pd = self._rigid_field(fl, Rt, wz)
            b = self._blade_slice(k)
            bc = slice(b.start - NF, b.stop - NF)
            MP, MPd, C0P, E0P = Mf @ P, Mf @ Pd, bf.C0 @ P, bf.E0 @ P
            # M = Q^T M Q with Q = [P, T]
            Mr[:, f] += P.T @ MP
            Mr[:, b] += MP.T @ T
            Mc[bc] += bf.TMf @ P
            # C = Q^T M Q' + Q^T C0 Q  (Q' has only the fixed columns Pd)
            Cr[:, f] += P.T @ MPd + P.T @ C0P
            Cr[:, b] += P.T @ bf.C0T
            Cc[bc] += bf.TMf @ Pd + bf.TC0 @ P
            # E = Q'^T M Q' + Q'^T C0 Q + Q^T C0^T Q' + Q^T E0 Q
            Er[:, f] += Pd.T @ MPd + Pd.T @ C0P + P.T @ (bf.C0.T @ Pd) + P.T @ E0P
            Er[:, b] += Pd.T @ bf.C0T + P.T @ bf.E0T
            Ec[bc] += bf.TC0t @ Pd + bf.TE0 @ P
            # second order, translational mass: eta = Rt A_t q_f (hub rotation in blade axes)
            Et = Rt @ self.A_t  # 3 x 12
            # (a) m v0.(eta' x u) and (d) m v0.(eta x u'), v0 = Omega x e_y
            Cfb = w * Et.T @ La.T @ bf.lin_Mt_T
            Cr[:, b] += Cfb
            Cc[bc] += Cfb.T
            # (c) m v0.(eta x (Omega e_z x u)) = -Omega^2 sum m x u_y eta_z
            Efb = w**2 * Et.T @ Lc.T @ bf.lin_Mt_T
            Er[:, b] += Efb
            Ec[bc] += Efb.T
            # (f) the section's spin moment Omega^2 J_yz (about x; nonzero with pitch) times the second-order
            # part 1/2 eta x theta of the composed section rotation: 1/2 Omega^2 J_yz (eta_y theta_z - eta_z theta_y)
            Efb = 0.5 * w**2 * Et.T @ np.vstack([np.zeros(self.nb), bf.bm.spin_moment[1], -bf.bm.spin_moment[0]])
            Er[:, b] += Efb
            Ec[bc] += Efb.T
            # (b) 1/2 Omega I2 (eta'_x eta_y + eta'_y eta_x) and (e) -1/2 Omega^2 I2 (eta_x^2 + eta_z^2)
            Cr[:, f] += 0.5 * w * fl.second_moment_kg_m2 * Et.T @ Sb @ Et
            Er[:, f] += -(w**2) * fl.second_moment_kg_m2 * Et.T @ De @ Et
        return [(Mr, Mc), (Cr, Cc), (Er, Ec)]

    def system(self, psi1: float | None = None) -> LinearSystem:
        """Frozen linearization with blade 1 at azimuth ``psi1`` (rad; default rotor.azimuth_deg)."""
        if psi1 is None:
            psi1 = math.radians(self.cfg.rotor.azimuth_deg)

        def full(const: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
            out = const.copy()
            out[:NF] += rows
            out[NF:, :NF] += cols
            return out

        M0, C0, E0 = self._constant_kinetic_forms()
        (Mr, Mc), (Cr, Cc), (Er, Ec) = self.coupling_forms(0.0, psi1)
        M, C, E = full(M0, Mr, Mc), full(C0, Cr, Cc), full(E0, Er, Ec)
        zero = np.zeros_like(M0)
        if self.omega > 0:
            h = 1e-3 / self.omega
            forms = [self.coupling_forms(s * h, psi1) for s in (-2, -1, 1, 2)]

            def rate(i: int, part: int) -> np.ndarray:  # 4th-order central difference in time
                a, b, c, d = (fm[i][part] for fm in forms)
                return (a - 8 * b + 8 * c - d) / (12 * h)

            Md = full(zero, rate(0, 0), rate(0, 1))
            Cd = full(zero, rate(1, 0), rate(1, 1))
        else:
            Md = Cd = zero
        D = Md + C - C.T + self.D_const
        K = Cd - E + self.KV
        meta = {}
        if self.air is not None:
            Da, Ka = self.aero_forms(psi1)
            D, K = D + Da, K + Ka
            bm = self.blades[0]
            meta["aero"] = self.air.summary(static_deflection(bm, self.air.blades[0], bm.at(self.omega)[1:]))
        M = 0.5 * (M + M.T)
        n_bl = self.n_blades
        return LinearSystem(
            M=M,
            D=D,
            K=K,
            dofs=Dofs.fixed(FIXED_LABELS, FIXED_FAMILY) + self.blades[0].dofs.on_blades(n_bl),
            omega_rad_s=self.omega,
            blade_azimuths_rad=tuple(psi1 + 2.0 * math.pi * k / n_bl for k in range(n_bl)),
            meta={"model": self.cfg.name, "method": "fem", "n_elements": len(self.blades[0].node_x) - 1,
                  "tension": self.cfg.blade.tension if self.cfg.blade else None,
                  "identical_blades": self.cfg.identical_blades,
                  "suspension_stiffness": suspension_stiffness(self.cfg, self.rotor_inertia_at_suspension).tolist(),
                  **meta},
            at_azimuth=self.system,
        )


def linear_system(cfg: ModelConfig, speed_hz: float) -> LinearSystem:
    """Frozen FEM linearization of the helicopter ``cfg`` at ``speed_hz`` (Hz), blade 1 at rotor.azimuth_deg."""
    return HelicopterModel(cfg, speed_hz).system()
