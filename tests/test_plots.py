"""Fan plots: what the damping panel shows."""

import numpy as np

from h9.plots import DAMPING_FMIN_HZ, damping_in_band


def test_free_body_modes_are_left_out_of_the_damping_fan():
    f = np.array([[0.01, 0.01], [6.1, 6.2], [80.0, 81.0]])
    z = np.array([[-2e-3, 1e-3], [-0.018, -0.017], [-0.5, -0.5]])
    shown = damping_in_band(f, z, DAMPING_FMIN_HZ, 60.0)
    assert np.all(np.isnan(shown[0])) and np.all(np.isnan(shown[2]))
    assert np.array_equal(shown[1], z[1])


def test_a_single_speed_fan_draws_without_warnings(tmp_path):
    """One rotor speed: the fan's x range is +-0.5 Hz around it instead of a degenerate (warning) range."""
    import warnings

    from h9 import config
    from h9.sweep import campbell, write_pngs

    fan = campbell(config.load("blade_clamped"), [2.0], n_modes=6, progress=False)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        paths = write_pngs(fan, tmp_path)
    assert paths and all(p.stat().st_size > 0 for p in paths)
