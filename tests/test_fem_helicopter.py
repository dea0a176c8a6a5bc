"""FEM model of the complete H9: Table 1's derived rows, Tables 7 and 8 (GYRBLAD), rotor-azimuth invariance."""

import math

import numpy as np
import pytest

from h9 import config
from h9.modes import solve
from h9.reference.paper import paper_table
from h9.rigid_body import euler_zxz_deg, kardan_angles_deg, principal_axes
from h9.structure.helicopter import HelicopterModel


@pytest.fixture(scope="module")
def h9_cfg():
    return config.load("h9")


@pytest.fixture(scope="module")
def table8_modes(h9_cfg):
    return solve(HelicopterModel(h9_cfg, 6.0).system(), 60)


def test_table1_derived_rows(h9_cfg):
    m, cg, J = HelicopterModel(h9_cfg, 0.0).total_mass_properties()
    vals, axes = principal_axes(J)
    assert m == pytest.approx(9118.4, abs=0.05)
    assert cg == pytest.approx([2.6320, -1.7547, -2.6320], abs=5e-5)
    # alpha0 = 15 deg row of Table 1
    assert vals == pytest.approx([28724.880, 64820.298, 76555.034], abs=0.05)
    assert kardan_angles_deg(axes) == pytest.approx((22.710, 12.584, -11.090), abs=5e-4)
    assert euler_zxz_deg(axes) == pytest.approx((16.411, 25.801, -30.037), abs=1.5e-3)
    m0, _, J0 = HelicopterModel(h9_cfg.replace(**{"rotor.pitch_deg": 0.0}), 0.0).total_mass_properties()
    assert principal_axes(J0)[0] == pytest.approx([28724.780, 64820.231, 76555.202], abs=0.05)


def test_suspension_stiffness_from_eq3(h9_cfg):
    hm = HelicopterModel(h9_cfg.replace(**{"rotor.pitch_deg": 0.0}), 0.0)
    m_i = np.diag(hm.rotor_inertia_at_suspension)
    assert m_i == pytest.approx([1118.4, 1118.4, 1118.4, 16405.3, 16405.3, 23862.9], abs=0.1)
    c = np.array(hm.system().meta["suspension_stiffness"])
    f_hat = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    assert np.sqrt(c / m_i) / (2 * math.pi) == pytest.approx(f_hat, rel=1e-12)
    c10 = np.array(HelicopterModel(hm.cfg.replace(**{"suspension.factor": 10.0}), 0.0).system()
                   .meta["suspension_stiffness"])
    assert c10 == pytest.approx(100 * c, rel=1e-12)


def test_table7_nonrotating(h9_cfg):
    md = solve(HelicopterModel(h9_cfg, 0.0).system(), 54)
    ref = paper_table(7)
    f = md.frequency_hz
    for i, row in enumerate(ref):
        r = row.freq_hz["fem"]
        d = abs(f[i] / r - 1) if r > 0 else 0.0
        if 17 <= i + 1 <= 49:
            assert d < 0.0005, f"mode {i + 1}: {f[i]:.4f} vs {r}"
        if r > 1.0:
            assert d < 0.002, f"mode {i + 1}: {f[i]:.4f} vs {r}"
        if 11 <= i + 1 <= 16:
            assert d < 0.01, f"mode {i + 1}: {f[i]:.4f} vs {r}"
    assert np.all(f[:10] < 1e-3)  # the five flap and five lag hinge modes of the non-rotating rotor


def test_table8_rotating(table8_modes):
    ref = paper_table(8)
    f = table8_modes.frequency_hz
    d = np.array([f[i] / ref[i].freq_hz["fem"] - 1 for i in range(7, 54)])
    assert np.max(np.abs(d)) < 0.002
    assert math.sqrt(np.mean(d**2)) < 0.0006
    z = table8_modes.damping_ratio
    assert sorted([z[13], z[14]]) == pytest.approx([-0.0182, 0.0182], abs=0.002)


def test_frozen_eigenvalues_do_not_depend_on_rotor_azimuth(h9_cfg, table8_modes):
    turned = solve(HelicopterModel(h9_cfg.replace(**{"rotor.azimuth_deg": 36.0}), 6.0).system(), 60)
    lam0, lam1 = table8_modes.eigenvalues[7:], turned.eigenvalues[7:]
    assert np.max(np.abs(lam1 - lam0) / np.abs(lam0)) < 1e-6


def test_tail_rotor_spin_is_a_gyroscopic_term(h9_cfg):
    on = HelicopterModel(h9_cfg, 6.0).system()
    off = HelicopterModel(h9_cfg.replace(**{"tail_rotor.spinning": False}), 6.0).system()
    dD = on.D - off.D
    h = 102.82 * 6.0 * 2 * math.pi * 40 / 7
    assert np.allclose(on.K, off.K) and np.allclose(on.M, off.M)
    # Euler: J w' + w x h = 0, i.e. D = -[h]x with h = J_s Omega_tr e_y
    assert dD[3:6, 3:6] == pytest.approx(np.array([[0, 0, -h], [0, 0, 0], [h, 0, 0]]), rel=1e-12)
    assert np.count_nonzero(dD) == 2


@pytest.mark.parametrize("speed_hz", [0.0, 6.0])
def test_rigid_motion_costs_only_the_free_body_springs(h9_cfg, speed_hz):
    """Turned or shifted as a whole, the spinning free helicopter is still in equilibrium: K z = K_free z."""
    hm = HelicopterModel(h9_cfg, speed_hz)
    s = hm.system()
    k_free = hm._free_body_springs()
    for j in range(6):
        z = np.zeros(s.n_dof)
        z[j] = 1.0
        r = s.K @ z
        r[:6] -= k_free[:, j]
        assert np.max(np.abs(r)) < 1e-6 * np.max(np.abs(k_free)), s.dof_labels[j]


def test_table8_rigid_body_modes(table8_modes):
    """Modes 1-5 (free-body springs with the spinning rotor) as GYRBLAD and SIMPACK give them."""
    ref = paper_table(8)
    for i in range(5):
        assert table8_modes.frequency_hz[i] == pytest.approx(ref[i].freq_hz["fem"], rel=0.01), f"mode {i + 1}"
        assert abs(table8_modes.damping_ratio[i]) < 0.005
