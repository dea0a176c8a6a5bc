"""LinearSystem and its DOF table: construction, validation, save/load."""

from __future__ import annotations

import numpy as np
import pytest

from h9 import build, config
from h9.linear import Dofs, LinearSystem


def test_dof_table_of_a_rotor_on_a_fuselage():
    """Fixed DOFs first, then n copies of one blade's table with the blade prefix and indices."""
    blade = Dofs.blade(("n1.w", "n1.v", "flap_hinge"), ("F", "L", "F"), [1.0, 1.0, 0.25])
    dofs = Dofs.fixed(("fus.x", "susp.alpha"), ("R", "U")) + blade.on_blades(3)
    assert len(dofs) == 2 + 9
    assert dofs.labels[:4] == ("fus.x", "susp.alpha", "b1.n1.w", "b1.n1.v") and dofs.labels[-1] == "b3.flap_hinge"
    np.testing.assert_array_equal(dofs.blade_index, [-1, -1, 0, 0, 0, 1, 1, 1, 2, 2, 2])
    np.testing.assert_array_equal(dofs.blade_dof, [-1, -1, 0, 1, 2, 0, 1, 2, 0, 1, 2])
    assert np.isnan(dofs.position_m[:2]).all() and dofs.position_m[-1] == 0.25
    assert dofs.families == ("R", "U") + ("F", "L", "F") * 3


@pytest.mark.parametrize("bad, message", [
    (dict(families=("F", "X")), "unknown DOF families"),
    (dict(labels=("a", "a")), "not unique"),
    (dict(position_m=np.zeros(3)), "position_m has 3 entries"),
])
def test_dof_table_refuses_inconsistent_columns(bad, message):
    cols = dict(labels=("a", "b"), families=("F", "L"), blade_index=np.zeros(2), blade_dof=np.arange(2),
                position_m=np.zeros(2))
    with pytest.raises(ValueError, match=message):
        Dofs(**{**cols, **bad})


def test_system_refuses_a_table_of_the_wrong_size_and_nan():
    dofs = Dofs.fixed(("a", "b"), ("R", "R"))
    with pytest.raises(ValueError, match="DOF table has 2 entries, expected 3"):
        LinearSystem(np.eye(3), np.zeros((3, 3)), np.eye(3), dofs)
    with pytest.raises(ValueError, match="K contains NaN"):
        LinearSystem(np.eye(2), np.zeros((2, 2)), np.diag([1.0, np.nan]), dofs)


def test_save_and_load_round_trip(tmp_path):
    system = build.linear_system(config.load("blade_articulated"), 6.0)
    system.save(str(tmp_path / "blade.npz"))
    back = LinearSystem.load(str(tmp_path / "blade.npz"))
    for name in ("M", "D", "K", "blade_index", "blade_dof", "dof_position_m"):
        np.testing.assert_array_equal(getattr(back, name), getattr(system, name))
    assert back.dof_labels == system.dof_labels and back.dof_family == system.dof_family
    assert back.omega_rad_s == system.omega_rad_s and back.blade_azimuths_rad == system.blade_azimuths_rad


def test_round_off_switch_perturbs_every_matrix_by_the_requested_relative_size(monkeypatch):
    """H9_PERTURB_RTOL (pytest --perturb): every entry of M, D, K scaled by 1 + rtol r, |r| <= 1, the same
    pattern on both sides of the diagonal (M symmetric, gyroscopic D skew stay so); deterministic; arrays a
    system holds pass on unperturbed (replace, with_matrices); off (unset, empty, 0) changes nothing."""
    from dataclasses import replace

    from h9.linear import PERTURB_ENV

    monkeypatch.delenv(PERTURB_ENV, raising=False)
    plain = build.linear_system(config.load("blade_articulated"), 6.0)
    assert np.abs(plain.D).max() > 0 and np.array_equal(plain.D, -plain.D.T)  # the blade's D: gyroscopic, skew
    for off in ("", "0"):
        monkeypatch.setenv(PERTURB_ENV, off)
        again = LinearSystem(plain.M, plain.D, plain.K, plain.dofs)
        assert again.M is plain.M and again.D is plain.D and again.K is plain.K
    rtol = 1e-13
    monkeypatch.setenv(PERTURB_ENV, repr(rtol))
    one = LinearSystem(plain.M, plain.D, plain.K, plain.dofs)
    two = LinearSystem(plain.M.copy(), plain.D.copy(), plain.K.copy(), plain.dofs)
    for name in ("M", "D", "K"):
        a, p = getattr(plain, name), getattr(one, name)
        nz = a != 0
        rel = p[nz] / a[nz] - 1
        assert np.all(p[~nz] == 0)
        # uniform r: the largest |r| of thousands of entries is within 1 % of 1, and the mean |r| near 1/2
        assert 0.99 * rtol < np.abs(rel).max() <= rtol * (1 + 1e-3), name
        assert 0.4 * rtol < np.abs(rel).mean() < 0.6 * rtol, name
        np.testing.assert_array_equal(getattr(two, name), p)
    np.testing.assert_array_equal(one.M, one.M.T)
    np.testing.assert_array_equal(one.D, -one.D.T)
    passed_on = replace(one, at_azimuth=None)
    derived = one.with_matrices(one.M, one.D, 2.0 * plain.K)
    assert passed_on.M is one.M and passed_on.D is one.D and passed_on.K is one.K
    assert derived.M is one.M and not np.array_equal(derived.K, 2.0 * plain.K)


def test_with_matrices_drops_at_azimuth_so_mbc_of_a_changed_system_works():
    """A copy with more lag damping on every blade is still an MBC system: its exponents are those of the
    model configured with that damper. The old at_azimuth (the unchanged model) is dropped, so MBC skips
    its time-variance check and Floquet says it needs at_azimuth; one passed explicitly is kept."""
    from dataclasses import replace

    from h9.analysis import analyse
    from h9.analysis.errors import NotApplicable

    cfg = config.load("ground_resonance")
    system = build.linear_system(cfg, 3.0)
    D = system.D.copy()
    lag = [system.index(f"b{k}.lag_hinge") for k in range(1, 6)]
    D[lag, lag] += 1000.0
    damped = system.with_matrices(system.M, D, system.K)
    assert damped.at_azimuth is None and issubclass(NotApplicable, ValueError)  # as the docstrings say
    with pytest.raises(NotApplicable, match="not time-invariant"):  # the trap: the old at_azimuth kept
        analyse(replace(damped, at_azimuth=system.at_azimuth), "mbc")
    rebuilt = build.linear_system(cfg.replace(**{"rigid_blade.lag_damping_nms_rad": 4000.0}), 3.0)
    np.testing.assert_allclose(analyse(damped, "mbc").eigenvalues, analyse(rebuilt, "mbc").eigenvalues, rtol=1e-10)
    with pytest.raises(NotApplicable, match="at_azimuth"):
        analyse(damped, "floquet")
    assert system.with_matrices(system.M, D, system.K, at_azimuth=rebuilt.at_azimuth).at_azimuth is rebuilt.at_azimuth
