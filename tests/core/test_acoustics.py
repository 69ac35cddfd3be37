"""Virtual microphones against the inverse-square law for a point source and incoherent
addition (the model in dem_twin/core/acoustics.py)."""

import numpy as np

from dem_twin.core.acoustics import calibrate_efficiency, cell_centres, sound_levels


def test_point_source_inverse_square_and_absolute_level():
    energy, window, eta = 2.0, 0.5, 1e-4  # J, s: 0.4 mW of sound
    mics = np.array([[1.0, 0, 0], [2.0, 0, 0], [10.0, 0, 0]])
    levels = sound_levels(np.zeros((1, 3)), [energy], window, mics, eta)
    intensity = eta * energy / window / (4 * np.pi * 1.0**2)
    np.testing.assert_allclose(levels[0], 10 * np.log10(intensity * 413.0 / 20e-6**2))
    np.testing.assert_allclose(levels[0] - levels[1], 20 * np.log10(2), rtol=1e-9)  # 6.02 dB
    np.testing.assert_allclose(levels[0] - levels[2], 20.0, rtol=1e-9)


def test_incoherent_sources_add_3_db_and_calibration_inverts():
    one = sound_levels(np.array([[0, 0, 1.0]]), [1.0], 1.0, np.zeros((1, 3)), 1e-5)
    two = sound_levels(
        np.array([[0, 0, 1.0], [0, 0, -1.0]]), [1.0, 1.0], 1.0, np.zeros((1, 3)), 1e-5
    )
    np.testing.assert_allclose(two - one, 10 * np.log10(2), rtol=1e-9)
    unit = sound_levels(np.array([[0, 0, 1.0]]), [1.0], 1.0, np.zeros((1, 3)), 1.0)[0]
    eta = calibrate_efficiency(90.0, unit)
    np.testing.assert_allclose(
        sound_levels(np.array([[0, 0, 1.0]]), [1.0], 1.0, np.zeros((1, 3)), eta)[0], 90.0
    )


def test_cell_centres_follow_grid_order():
    c = cell_centres((0, 0, 0), 0.5, (2, 3, 4))
    assert c.shape == (24, 3)
    np.testing.assert_allclose(c[0], [0.25, 0.25, 0.25])
    np.testing.assert_allclose(c[1], [0.75, 0.25, 0.25])  # x fastest
    np.testing.assert_allclose(c[2], [0.25, 0.75, 0.25])
    np.testing.assert_allclose(c[6], [0.25, 0.25, 0.75])
