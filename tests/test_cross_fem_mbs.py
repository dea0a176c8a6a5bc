"""Two independent implementations of the same physics: the FEM and the Exudyn H9 (issue 4's cross-check)."""

import numpy as np
import pytest

from h9 import config
from h9.analysis import analyse
from h9.build import linear_system


@pytest.fixture(scope="module")
def systems():
    cfg = config.load("h9")
    return {m: linear_system(cfg, 6.0, m) for m in ("fem", "mbs")}


@pytest.mark.parametrize("analysis", ["frozen"])
def test_fem_and_mbs_agree_on_the_h9(systems, analysis):
    f = {m: analyse(s, analysis, n_modes=70) for m, s in systems.items()}
    ff, fm = f["fem"].frequency_hz, f["mbs"].frequency_hz
    n = min(len(ff), len(fm))
    ff, fm = ff[:n], fm[:n]
    band = (ff > 1.0) & (ff < 60.0)
    assert band.sum() > 40
    assert np.max(np.abs(fm[band] / ff[band] - 1)) < 5e-4
    low = (ff > 1e-3) & (ff <= 1.0)
    assert np.max(np.abs(fm[low] / ff[low] - 1)) < 1e-2
    zf, zm = f["fem"].damping_ratio[:n], f["mbs"].damping_ratio[:n]
    assert np.max(np.abs(zf[band] - zm[band])) < 2e-3
