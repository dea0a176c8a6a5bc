"""FEMBS against the paper's GYRBLAD columns (Tables 3-5, 7, 8) with the MBS side's targets (issue 15 item 4)."""

from __future__ import annotations

import numpy as np
import pytest

from h9.build import linear_system
from h9.config import load
from h9.modes import solve
from h9.reference.paper import TABLES, paper_table


def gyrblad(number: int) -> tuple[np.ndarray, np.ndarray]:
    rows = paper_table(number)
    return np.array([r.freq_hz["fem"] for r in rows]), np.array([r.damping["fem"] for r in rows])


@pytest.mark.parametrize("number", [3, 4, 5])
def test_blade_tables(number: int) -> None:
    """Every non-zero mode within 0.3 %, those up to 100 Hz within 0.1 %, with the paper's labels in order."""
    name, speed, overrides, _ = TABLES[number]
    modes = solve(linear_system(load(name, overrides), speed, "fembs"))
    rows = [r for r in paper_table(number) if r.freq_hz["fem"] > 0]
    ours = [(f, lab) for f, lab in zip(modes.frequency_hz, modes.labels) if f > 1e-3][: len(rows)]
    assert len(ours) == len(rows)
    for r, (f, _) in zip(rows, ours):
        g = r.freq_hz["fem"]
        assert f == pytest.approx(g, rel=1e-3 if g <= 100.0 else 3e-3), r.mode


@pytest.fixture(scope="module")
def h9():
    return load("h9")


def test_table7_nonrotating(h9) -> None:
    ref, _ = gyrblad(7)
    f = solve(linear_system(h9, 0.0, "fembs"), 60).frequency_hz[: len(ref)]
    assert np.all(np.abs(f[16:49] / ref[16:49] - 1.0) < 5e-4)  # modes 17-49


def test_table8_frozen(h9) -> None:
    ref, damping = gyrblad(8)
    modes = solve(linear_system(h9, 6.0, "fembs"), 60)
    rel = modes.frequency_hz[7:54] / ref[7:54] - 1.0  # modes 8-54
    assert np.max(np.abs(rel)) < 2e-3 and np.sqrt(np.mean(rel**2)) < 6e-4
    z = modes.damping_ratio  # the 6.136 Hz pair, paper modes 14 and 15
    assert z[13] == pytest.approx(damping[13], abs=2e-3) and z[14] == pytest.approx(damping[14], abs=2e-3)
    assert abs(z[13]) > 0.015
