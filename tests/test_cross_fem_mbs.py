"""Two independent implementations of the same physics: the FEM and the Exudyn H9 (issue 4's cross-check)."""

import numpy as np
import pytest

from h9 import config
from h9.analysis import analyse
from h9.build import linear_system

DAMPED = {"blade.lag_damper_nms_rad": 2000.0, "blade.structural_damping_ratio": 0.01,
          "suspension.damping_ratio": 0.02}
"""Issue 14: every damper of both sides at once (each side damps in its own model)."""


@pytest.fixture(scope="module", params=["undamped", "damped"])
def systems(request):
    cfg = config.load("h9", DAMPED if request.param == "damped" else None)
    return {m: linear_system(cfg, 6.0, m) for m in ("fem", "mbs")}


def _sorted(modes, n):
    """Frequencies and damping, sorted by frequency and then damping (pairs of equal frequency, +-zeta)."""
    f, z = modes.frequency_hz[:n], modes.damping_ratio[:n]
    order = np.lexsort((z, np.round(f, 6)))
    return f[order], z[order]


def _check(systems, analysis):
    modes = {m: analyse(s, analysis, n_modes=70) for m, s in systems.items()}
    n = min(len(m) for m in modes.values())
    ff, zf = _sorted(modes["fem"], n)
    fm, zm = _sorted(modes["mbs"], n)
    band = (ff > 1.0) & (ff < 60.0)
    assert band.sum() > 40
    low = (ff > 1e-3) & (ff <= 1.0)
    assert np.max(np.abs(fm[low] / ff[low] - 1)) < 1e-2
    assert np.max(np.abs(zf[band] - zm[band])) < 2e-3
    assert np.max(np.abs(fm[band] / ff[band] - 1)) < 5e-4


def test_fem_and_mbs_agree_frozen(systems):
    _check(systems, "frozen")


def test_fem_and_mbs_agree_mbc(systems):
    """The exact analysis magnifies blade-mode differences in the regressing modes (f_rot - m n): the
    reactionless 2.F pair at 15.39 Hz rotating sits at 3.39 Hz here."""
    _check(systems, "mbc")
