"""Multiblade transform: structure, time invariance, frames, and its limits."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from h9 import config
from h9.analysis import analyse, mbc
from h9.analysis.errors import NotApplicable
from h9.build import linear_system
from h9.config import HubSupportConfig, RigidBladeConfig
from h9.structure.rigid_rotor import coleman_system

MODEL = Path(__file__).resolve().parents[1] / "models" / "ground_resonance.toml"
BLADE = RigidBladeConfig(mass_kg=60.0, first_moment_kg_m=210.0, inertia_kg_m2=980.0, hinge_offset_m=0.3,
                         lag_stiffness_nm_rad=2.0e4, lag_damping_nms_rad=800.0)
HUB = HubSupportConfig(mass_x_kg=2000.0, mass_y_kg=3000.0, stiffness_x_n_m=4e5, stiffness_y_n_m=1.2e6,
                       damping_x_ns_m=2000.0, damping_y_ns_m=3000.0)


def rotor(n: int, omega: float = 20.0, psi1: float = 0.0, blades: list | None = None):
    return coleman_system(blades or [BLADE] * n, HUB, omega, [psi1 + 2 * math.pi * k / n for k in range(n)])


@pytest.mark.parametrize("n", [3, 4, 5, 6, 7])
def test_coleman_matrix_is_invertible_and_orthogonal_up_to_scale(n: int) -> None:
    """Columns 1, cos m psi_k, sin m psi_k, (-1)^k are orthogonal with norms N, N/2, N/2, N."""
    C = mbc.coleman_columns(0.37 + 2 * np.pi * np.arange(n) / n)
    G = C.T @ C
    expected = np.diag([n if name in ("coll", "diff") else n / 2 for name, _ in mbc.harmonics(n)])
    np.testing.assert_allclose(G, expected, atol=1e-12)


def test_coleman_derivatives_are_those_of_the_columns() -> None:
    psi = 0.37 + 2 * np.pi * np.arange(6) / 6
    h = 1e-5
    for d in (1, 2):
        fd = (mbc.coleman_columns(psi + h, d - 1) - mbc.coleman_columns(psi - h, d - 1)) / (2 * h)
        np.testing.assert_allclose(mbc.coleman_columns(psi, d), fd, atol=1e-8)


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_mbc_system_is_time_invariant_with_anisotropic_support(n: int) -> None:
    """The T' and T'' terms make M_z, D_z, K_z independent of the instant (to rounding)."""
    sys = rotor(n)
    for psi in (0.1, 1.3, 2.9):
        assert mbc.time_variance(sys, sys.at_azimuth(psi)) < 1e-12


def test_labels_and_harmonics() -> None:
    z = mbc.mbc_system(rotor(6))
    assert z.dof_labels == ("hub.x", "hub.y", "coll.lag_hinge", "cyc1c.lag_hinge", "cyc1s.lag_hinge",
                            "cyc2c.lag_hinge", "cyc2s.lag_hinge", "diff.lag_hinge")
    assert list(z.meta["mbc_harmonic"]) == [0, 0, 0, 1, 1, 2, 2, 0]
    assert np.all(z.blade_index == -1)


@pytest.mark.parametrize("n", [3, 4, 5])
def test_reactionless_modes_sit_at_the_blade_frequency_in_the_rotating_frame(n: int) -> None:
    """Collective, differential and cyclic modes with m >= 2 do not couple with the in-plane hub: in the
    fixed frame they lie at nu, nu +- m Omega; shifted into the rotating frame all are at nu."""
    omega = 20.0
    sys = rotor(n, omega)
    I, C = BLADE.inertia_kg_m2, BLADE.lag_damping_nms_rad
    k = BLADE.lag_stiffness_nm_rad + BLADE.first_moment_kg_m * BLADE.hinge_offset_m * omega**2
    blade_lam = (-C + np.sqrt(complex(C**2 - 4 * I * k))) / (2 * I)
    fixed = analyse(sys, "mbc").eigenvalues
    rot = analyse(sys, "mbc", frame="rotating").eigenvalues
    n_reactionless = n - 2  # all but the two cyclic-1 coordinates
    assert np.sum(np.abs(rot - blade_lam) < 1e-9 * abs(blade_lam)) == n_reactionless
    expected = [blade_lam] + [blade_lam + 1j * s * m * omega for m in range(2, (n - 1) // 2 + 1) for s in (1, -1)]
    expected += [blade_lam] if n % 2 == 0 else []
    for lam in expected:
        lam = complex(lam.real, abs(lam.imag))
        assert np.min(np.abs(fixed - lam)) < 1e-9 * abs(lam)


def test_rigid_support_gives_the_blade_alone_in_the_rotating_frame() -> None:
    """With a (nearly) rigid support every lag mode is the isolated blade's in the rotating frame, as the
    frozen analysis (exact for a fixed hub) says; in the fixed frame the cyclic ones move by +-Omega."""
    stiff = replace(HUB, stiffness_x_n_m=1e14, stiffness_y_n_m=1e14)
    omega = 20.0
    sys = coleman_system([BLADE] * 5, stiff, omega, [2 * math.pi * k / 5 for k in range(5)])
    frozen = analyse(sys, "frozen")
    rot = analyse(sys, "mbc", frame="rotating")
    lag = lambda m: m.eigenvalues[[lab.endswith(".L") for lab in m.labels]]  # noqa: E731
    np.testing.assert_allclose(np.sort_complex(lag(rot)), np.sort_complex(lag(frozen)), rtol=1e-6)
    fixed = lag(analyse(sys, "mbc"))
    nu = lag(frozen)[0]
    for s in (1, -1):
        shifted = complex(nu.real, abs(nu.imag + s * omega))
        assert np.min(np.abs(fixed - shifted)) < 1e-6 * abs(shifted)


def test_mbc_refuses_what_it_cannot_do() -> None:
    with pytest.raises(NotApplicable, match=">= 3 blades"):
        mbc.mbc_system(rotor(2))
    uneven = coleman_system([BLADE] * 4, HUB, 20.0, [0.0, 1.5, 3.1, 4.7])
    with pytest.raises(NotApplicable, match="equally spaced"):
        mbc.mbc_system(uneven)
    dissimilar = rotor(5, blades=[BLADE] * 4 + [replace(BLADE, lag_damping_nms_rad=1500.0)])
    with pytest.raises(NotApplicable, match="^MBC is exact only for identical blades"):  # marked by the model
        mbc.mbc_system(dissimilar)
    unmarked = replace(dissimilar, meta={k: v for k, v in dissimilar.meta.items() if k != "identical_blades"})
    with pytest.raises(NotApplicable, match="not time-invariant"):  # found by the time-variance check
        mbc.mbc_system(unmarked)
    with pytest.raises(ValueError, match="unknown frame"):
        analyse(rotor(5), "mbc", frame="inertial")


def test_model_file_dispatch() -> None:
    cfg = config.load(MODEL)
    sys = linear_system(cfg, 4.0)
    assert sys.n_blades == 5 and sys.dof_labels[:2] == ("hub.x", "hub.y")
    assert np.allclose(sys.M, sys.M.T)
    assert len(analyse(sys, "mbc")) == sys.n_dof

