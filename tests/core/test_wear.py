"""Wear formulas against hand calculations (Archard V = k W / H, Finnie V = K E_f / H)."""

import numpy as np
import pytest
import warp as wp

from dem_twin.core.sensors import finnie
from dem_twin.core.wear import triangle_areas, wear_depth_rate


def test_archard_and_finnie_depth_rates_by_hand():
    tri = np.array([[[0, 0, 0], [2.0, 0, 0], [0, 1.0, 0]]])  # 1 m^2
    rates = wear_depth_rate(
        shear_work=[500.0],
        erosion_sum=[40.0],
        areas=triangle_areas(tri),
        window=10.0,
        archard=[1e-4],
        finnie=[2e-3],
        hardness=[2e9],
    )
    # Archard: 1e-4 * 500 J / 2e9 Pa = 2.5e-11 m^3 per 10 s on 1 m^2 -> 2.5e-12 m/s.
    year = 8760 * 3600
    np.testing.assert_allclose(rates["archard"], [2.5e-12 * year * 1e3])  # ~0.0788 mm/year
    # Finnie: 2e-3 * 40 / 2e9 = 4e-11 m^3 per 10 s -> 4e-12 m/s.
    np.testing.assert_allclose(rates["finnie"], [4e-12 * year * 1e3])
    none = wear_depth_rate([500.0], [40.0], [1.0], 10.0, [1e-4], [2e-3], [0.0])
    assert none["archard"][0] == 0 and none["finnie"][0] == 0
    with pytest.raises(ValueError):
        wear_depth_rate([1.0], [1.0], [1.0], 0.0, [1.0], [1.0], [1.0])


@wp.kernel
def _finnie(a: wp.array(dtype=float), out: wp.array(dtype=float)):
    k = wp.tid()
    out[k] = finnie(a[k])


def test_finnie_angle_function():
    """f = sin 2a - 3 sin^2 a up to tan a = 1/3, cos^2 a / 3 above (continuous there, peak
    near 17 deg, zero at normal incidence)."""
    deg = np.array([5.0, 15.0, 18.43, 30.0, 60.0, 90.0])
    a = np.radians(deg)
    out = wp.zeros(len(a), dtype=float)
    wp.launch(_finnie, dim=len(a), inputs=[wp.array(a, dtype=float), out])
    expected = np.where(
        a <= np.arctan(1 / 3), np.sin(2 * a) - 3 * np.sin(a) ** 2, np.cos(a) ** 2 / 3
    )
    np.testing.assert_allclose(out.numpy(), expected, atol=1e-6)
    assert abs(out.numpy()[-1]) < 1e-6
