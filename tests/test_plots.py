"""Fan plots: what the damping panel shows."""

import numpy as np

from h9.plots import DAMPING_FMIN_HZ, damping_in_band


def test_free_body_modes_are_left_out_of_the_damping_fan():
    f = np.array([[0.01, 0.01], [6.1, 6.2], [80.0, 81.0]])
    z = np.array([[-2e-3, 1e-3], [-0.018, -0.017], [-0.5, -0.5]])
    shown = damping_in_band(f, z, DAMPING_FMIN_HZ, 60.0)
    assert np.all(np.isnan(shown[0])) and np.all(np.isnan(shown[2]))
    assert np.array_equal(shown[1], z[1])
