"""Angle of repose: the fitter against synthetic heaps of known slope; wet heaps are steeper
than dry ones (capillary cohesion, seed section 4.6)."""

import numpy as np
import pytest

from dem_twin.calibration.fit import fit_heap
from dem_twin.calibration.heap import HeapSpec, build_heap


@pytest.mark.parametrize("angle", [18.0, 27.0, 33.0, 41.0])
def test_fitter_recovers_synthetic_heap(angle):
    """Particles packed under the profile z = H - |x| tan(angle) on a base at z = 0.1 m."""
    rng = np.random.default_rng(int(angle))
    r, base, half = 0.005, 0.1, 0.1
    slope = np.tan(np.radians(angle))
    height = half * slope
    x = rng.uniform(-half, half, 20000)
    surface = base + height - np.abs(x) * slope
    z = surface - r - rng.uniform(0, 1, x.size) ** 4 * (surface - base)  # dense near the top
    pos = np.stack([x, rng.uniform(-0.02, 0.02, x.size), z], axis=1)
    keep = z > base + r
    fit = fit_heap(pos[keep], np.full(keep.sum(), r), base, (-half, half))
    assert abs(fit.angle - angle) < 0.5
    assert abs(fit.left.angle - angle) < 0.5 and abs(fit.right.angle - angle) < 0.5


def _heap(moisture):
    bead = {
        "density": 2500.0,
        "youngs_modulus": 1e6,
        "poisson_ratio": 0.3,
        "restitution": 0.3,
        "friction": 0.3,
        "rolling_friction_length": 2e-5,
        "moisture": moisture,
    }
    wall = {
        "density": 2500.0,
        "youngs_modulus": 1e6,
        "poisson_ratio": 0.3,
        "restitution": 0.3,
        "friction": 0.5,
    }
    spec = HeapSpec(
        material=bead,
        wall=wall,
        size={"distribution": "uniform", "min": 0.0036, "max": 0.0044},
        particles=700,
        settle_time=1.0,
    )
    return spec


def test_wet_heap_is_steeper(tmp_path):
    dry = build_heap(_heap(0.0), tmp_path / "dry")
    wet = build_heap(_heap(2.0), tmp_path / "wet")
    # Steeper by more than the two heaps' combined uncertainty.
    assert wet.fit.angle - dry.fit.angle > np.hypot(dry.fit.uncertainty, wet.fit.uncertainty)
