"""One strip theory: the flap module's hover derivatives (mu = 0) of a blade equal the quasi-static response of
the FEM blade with aerodynamics to collective and cyclic pitch, on the same blade modes."""

import numpy as np
import pytest

from h9 import config
from h9.flap import Aerodynamics, solve
from h9.flap.blade_modes import configured_blade
from h9.structure.aero import rotor_airloads
from h9.structure.assembly import linear_system, rotor_blades

SPEED_HZ = 6.0
TIP_LOSS = 0.97
RTOL = 1e-8
"""The issue asks for 1e-4; measured 4e-12 (the same integrals, taken by two codes)."""


@pytest.fixture(scope="module")
def blade():
    """The articulated H9 blade at zero pitch and delta3 (pure flap modes, no built-in coupling), airloads
    linearized about zero pitch and inflow without profile drag: the flap module's model."""
    cfg = config.load("blade_articulated", {"rotor.pitch_deg": 0.0, "rotor.delta3_deg": 0.0, "aero.inflow": 0.0,
                                            "aero.drag_coefficient": 0.0, "aero.tip_loss": TIP_LOSS})
    modes = configured_blade(cfg, SPEED_HZ, 2)
    assert np.max(np.abs(modes.pitch_coupling)) < 1e-12  # round-off of the eigenvectors
    return cfg, modes


def fe_vectors(system, modes):
    """The modes as FE vectors: w = R phi at the nodes, ry = -phi' inboard of each node, the hinge angle."""
    R = system.dof_position_m[system.index("b1.n32.w")]
    Phi = np.zeros((system.n_dof, modes.n_modes))
    for i in range(1, modes.hermite.shape[1] + 1):
        Phi[system.index(f"b1.n{i}.w")] = R * modes.hermite[:, i - 1, 2]
        Phi[system.index(f"b1.n{i}.ry")] = -modes.hermite[:, i - 1, 3]
    Phi[system.index("b1.flap_hinge")] = modes.hinge_angle
    return Phi, R


def test_flap_module_hover_derivatives_are_the_fem_response(blade):
    """CT_theta0 and the modal response to collective; the 1/rev modal response and the hub moments CL, CM to
    theta_s and theta_c: the flap module's harmonic balance against the FEM's airload matrices (C_a, K_a, the
    pitch forcing -K_a times a unit pitch of every section) on the FE vectors of the same two modes."""
    cfg, modes = blade
    system = linear_system(cfg, SPEED_HZ)
    omega = system.omega_rad_s
    Phi, R = fe_vectors(system, modes)
    bm = rotor_blades(cfg)[0]
    air = rotor_airloads(cfg, [bm], omega).blades[0]
    T = bm.T
    n_copies = len(bm.copy_x)
    pitch = np.zeros(6 * n_copies)
    pitch[3::6] = 1.0  # unit pitch of every section (the flap model pitches the whole blade)
    f_pitch = -air.Ka @ pitch  # full DOFs
    flap = np.zeros(6 * n_copies)  # rigid flap rotation about the hub (w = x, ry = -1): root moment
    flap[2::6], flap[4::6] = bm.copy_x, -1.0
    m, d, k = (Phi.T @ A @ Phi for A in (system.M, system.D, system.K))
    f_modal = Phi.T @ T.T @ f_pitch
    # the flap module's normalisation: gamma = rho a c R^4 / I_b with the FE blade's own I_b
    rigid = np.zeros(system.n_dof)
    for i in range(1, 33):
        rigid[system.index(f"b1.n{i}.w")] = system.dof_position_m[system.index(f"b1.n{i}.w")]
        rigid[system.index(f"b1.n{i}.ry")] = -1.0
    inertia = rigid @ system.M @ rigid
    rho_a_c = cfg.aero.air_density_kg_m3 * cfg.aero.lift_slope_per_rad * cfg.blade.width_m
    gamma = rho_a_c * R**4 / inertia
    load = rho_a_c * omega**2 * R**3  # thrust per blade unit; moments: times R

    # collective: steady response k q0 = f, thrust = all z forces
    q0 = np.linalg.solve(k, f_modal)
    z = np.zeros(6 * n_copies)
    z[2::6] = 1.0
    u0 = T @ Phi @ q0
    ct = z @ (f_pitch - air.Ka @ u0) / load
    # cyclic theta_c cos psi: q = Re(qc e^{i psi}); theta_s sin psi = Re(-i e^{i psi})
    Z = k - omega**2 * m + 1j * omega * d
    qc = np.linalg.solve(Z, f_modal)
    root = {}
    for name, qh, unit in (("theta_c", qc, 1.0), ("theta_s", -1j * qc, -1j)):
        u = T @ Phi @ qh
        S = flap @ (unit * f_pitch - (1j * omega * air.Ca + air.Ka) @ u) / (load * R)  # CS = Re(S e^{i psi})
        root[name] = (qh, S)

    resp = solve(modes, gamma, 0.0, 0.0, aero=Aerodynamics(tip_loss=TIP_LOSS))
    d_flap = resp.derivatives()
    N = resp.n_harmonics
    assert ct == pytest.approx(d_flap["CT_theta0"], rel=RTOL)
    np.testing.assert_allclose(q0, resp.q[:, 0, 0], rtol=RTOL)
    scale = np.max(np.abs(resp.q[:, :, 1:3]))
    for col, name in ((1, "theta_s"), (2, "theta_c")):
        qh, S = root[name]
        np.testing.assert_allclose(qh.real, resp.q[:, 1, col], rtol=RTOL, atol=RTOL * scale)
        np.testing.assert_allclose(-qh.imag, resp.q[:, N + 2, col], rtol=RTOL, atol=RTOL * scale)
        # hub moments: CL = -<CS sin psi> = Im S / 2, CM = -<CS cos psi> = -Re S / 2 (at 1/rev the blade's
        # inertia and centrifugal relief, m_y (q'' + q), cancel, so the root moment is the aerodynamic one)
        assert S.imag / 2 == pytest.approx(d_flap[f"CL_{name}"], rel=RTOL)
        assert -S.real / 2 == pytest.approx(d_flap[f"CM_{name}"], rel=RTOL)
    assert abs(d_flap["CM_theta_c"]) > 1e-3 and abs(d_flap["CL_theta_c"]) > 1e-3  # both parts matter
