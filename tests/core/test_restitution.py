"""Delivered restitution with the F_n >= 0 clamp (VERIFICATION.md section 1).

References: Thornton et al. 2013's fit beta(e) for Hertz contact (independent of our ODE
inversion), and the requested e itself for full solver impacts with both normal laws.
"""

import numpy as np
import pytest

from dem_twin.core.restitution import damping_for_restitution, delivered_restitution

from .helpers import RIGID, floor, make, scene, track

THORNTON_H = [
    -6.918798,
    -16.41105,
    146.8049,
    -796.4559,
    2928.711,
    -7206.864,
    11494.29,
    -11342.18,
    6276.757,
    -1489.915,
]


def thornton_beta(e):
    acc = THORNTON_H[-1]
    for c in reversed(THORNTON_H[:-1]):
        acc = c + e * acc
    alpha = e * acc
    return np.sqrt(1.0 / (1.0 - (1.0 + e) ** 2 * np.exp(alpha)) - 1.0)


@pytest.mark.parametrize("e", [0.1, 0.2, 0.4, 0.6, 0.8, 0.9])
def test_hertz_damping_matches_thornton_fit(e):
    """Our inverted beta agrees with Thornton's published fit, and delivers e within 0.01."""
    beta = damping_for_restitution("hertz", e)
    np.testing.assert_allclose(beta, thornton_beta(e), rtol=0.02)
    assert abs(delivered_restitution("hertz", thornton_beta(e)) - e) < 0.01


def test_textbook_damping_does_not_deliver():
    """The textbook beta = -ln e / sqrt(ln^2 e + pi^2) with the clamp delivers more than asked
    (the failure VERIFICATION.md warns about): our table must differ from it."""
    e = 0.2
    textbook = -np.log(e) / np.sqrt(np.log(e) ** 2 + np.pi**2)
    assert delivered_restitution("linear", textbook) > e + 0.05
    np.testing.assert_allclose(
        delivered_restitution("linear", damping_for_restitution("linear", e)), e, atol=1e-3
    )


LIME = {"density": 2600.0, "youngs_modulus": 5e7, "poisson_ratio": 0.25, "friction": 0.0}


@pytest.mark.parametrize("model", ["hertz", "linear"])
@pytest.mark.parametrize("e", [0.1, 0.3, 0.5, 0.7, 0.9, 1.0])
def test_delivered_restitution_particle_wall(model, e):
    """A soft lime particle (E = 50 MPa, R = 10 mm) hits a rigid floor at 2 m/s."""
    mats = {"lime": {**LIME, "restitution": e}, "wall": {**RIGID, "restitution": e, "friction": 0}}
    part = {
        "position": [0, 0, 0.01001],
        "velocity": [0, 0, -2.0],
        "radius": 0.01,
        "material": "lime",
    }
    twin = make(
        scene(mats, [part], "auto", planes=[floor()], contact_model=model, time_step_factor=0.02)
    )
    steps = int(4 * twin.time_step_report.contact_time / twin.dt) + 50
    hist = track(twin, steps, every=steps)
    np.testing.assert_allclose(hist[-1]["velocity"][0, 2] / 2.0, e, atol=0.01)


@pytest.mark.parametrize("model", ["hertz", "linear"])
@pytest.mark.parametrize("e", [0.1, 0.5, 0.9])
def test_delivered_restitution_particle_particle(model, e):
    """Two lime particles of different size collide head on."""
    mats = {"lime": {**LIME, "restitution": e}}
    parts = [
        {"position": [-0.0101, 0, 0], "velocity": [1.0, 0, 0], "radius": 0.01, "material": "lime"},
        {
            "position": [0.00601, 0, 0],
            "velocity": [-1.0, 0, 0],
            "radius": 0.006,
            "material": "lime",
        },
    ]
    twin = make(scene(mats, parts, "auto", contact_model=model, time_step_factor=0.02))
    steps = int(4 * twin.time_step_report.contact_time / twin.dt) + 50
    end = track(twin, steps, every=steps)[-1]
    v = end["velocity"][:, 0]
    np.testing.assert_allclose((v[1] - v[0]) / 2.0, e, atol=0.01)
