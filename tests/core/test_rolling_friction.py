"""Rolling resistance (Ai et al. 2011) and the ramp start angle (VERIFICATION.md 2 and 5).

References: type A on a flat decelerates at (5/7) mu_r g and stops after 7 v0^2/(10 mu_r g);
a sphere with rolling resistance stays at rest on an incline when tan(theta) <= mu_r and, once
the torque is fully mobilised, accelerates at (5/7) g (sin - mu_r cos); a raft that cannot roll
slides from tan(theta) = mu with acceleration g (sin - mu cos).
"""

import numpy as np
import pytest

from .helpers import RIGID, floor, make

G = 9.81
ROCK = {"density": 2600.0, "youngs_modulus": 5e7, "poisson_ratio": 0.25, "restitution": 0.5}


def _tilted(theta):
    return [G * np.sin(theta), 0.0, -G * np.cos(theta)]


def _twin(particles, mu, mu_r, model, gravity, factor=0.1):
    return make(
        {
            "gravity": list(gravity),
            "materials": {
                "rock": {**ROCK, "friction": mu, "rolling_friction": mu_r},
                "wall": {**RIGID, "restitution": 0.5, "friction": mu, "rolling_friction": mu_r},
            },
            "planes": [floor()],
            "particles": particles,
            "solver": {"rolling_model": model, "time_step_factor": factor, "sort_interval": 0},
        }
    )


def _settled_sphere(r, v0=0.0):
    return {
        "position": [0, 0, r * 0.9995],
        "velocity": [v0, 0, 0],
        "angular_velocity": [0, v0 / r, 0],
        "radius": r,
        "material": "rock",
    }


def test_type_a_deceleration_and_stop_distance():
    r, v0, mu_r = 0.01, 0.5, 0.05
    twin = _twin([_settled_sphere(r, v0)], 0.5, mu_r, "constant_torque", [0, 0, -G])
    a = 5.0 / 7.0 * mu_r * G
    twin.run(0.5)
    p = twin.particles()
    np.testing.assert_allclose(p["velocity"][0, 0], v0 - a * twin.time, rtol=0.02)
    twin.run(v0 / a - 0.5 + 0.3)
    p = twin.particles()
    np.testing.assert_allclose(p["position"][0, 0], 7 * v0**2 / (10 * mu_r * G), rtol=0.02)
    assert abs(p["velocity"][0, 0]) < 1e-3


@pytest.mark.parametrize("model", ["constant_torque", "epsd"])
def test_incline_holds_below_mu_r(model):
    r, mu_r = 0.01, 0.2
    twin = _twin([_settled_sphere(r)], 0.8, mu_r, model, _tilted(np.arctan(0.8 * mu_r)))
    twin.run(0.5)
    assert abs(twin.particles()["position"][0, 0]) < 0.01 * r


def test_epsd_incline_rolls_above_mu_r():
    r, mu_r = 0.01, 0.2
    theta = np.arctan(1.5 * mu_r)
    twin = _twin([_settled_sphere(r)], 0.8, mu_r, "epsd", _tilted(theta))
    twin.run(0.2)
    x0, t0 = twin.particles()["velocity"][0, 0], twin.time
    twin.run(0.2)
    accel = (twin.particles()["velocity"][0, 0] - x0) / (twin.time - t0)
    expected = 5.0 / 7.0 * G * (np.sin(theta) - mu_r * np.cos(theta))
    np.testing.assert_allclose(accel, expected, rtol=0.03)


def _raft(r):
    return [
        {"position": [2 * r * i, 2 * r * j, r * 0.9995], "radius": r, "material": "rock"}
        for i in range(3)
        for j in range(3)
    ]


@pytest.mark.parametrize("offset_deg", [-3.0, 3.0])
def test_ramp_starts_at_atan_mu(offset_deg):
    r, mu = 0.01, 0.3
    theta = np.arctan(mu) + np.radians(offset_deg)
    twin = _twin(_raft(r), mu, 1.0, "epsd", _tilted(theta))
    twin.run(0.1)
    v0, t0 = twin.particles()["velocity"][:, 0].mean(), twin.time
    twin.run(0.2)
    p = twin.particles()
    if offset_deg < 0:
        assert np.abs(p["velocity"][:, 0]).max() < 1e-3
    else:
        accel = (p["velocity"][:, 0].mean() - v0) / (twin.time - t0)
        np.testing.assert_allclose(accel, G * (np.sin(theta) - mu * np.cos(theta)), rtol=0.03)
