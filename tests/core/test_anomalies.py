"""Anomalies the device counts and records: deep overlaps, implausible impacts, wall contacts
beyond the most a particle can keep, and particles lost by domain face and last wall.

References: Hertz's largest overlap for an impact at a known speed (a deep one crosses the
limit, a gentle one does not); the impact energy 1/2 m v_n^2 the grid would have taken; the
geometry of an icosahedron (twelve distinct faces around a sphere: eight kept, four dropped at
every step).
"""

import numpy as np
import pytest

from .helpers import RIGID, make

SOFT = {"density": 2500.0, "youngs_modulus": 1e6, "poisson_ratio": 0.25, "restitution": 0.5,
        "friction": 0.0}  # fmt: skip
WALL = {**RIGID, "restitution": 0.5, "friction": 0.0}
R = 0.01
MASS = 4.0 / 3.0 * np.pi * R**3 * SOFT["density"]


def _drop(speed: float, **extra) -> dict:
    """A soft sphere shot at ``speed`` down onto a floor plane, no gravity."""
    return {
        "gravity": [0, 0, 0],
        "materials": {"soft": dict(SOFT), "wall": dict(WALL)},
        "particles": [
            {
                "position": [0.01, 0.02, 1.5 * R],
                "velocity": [0, 0, -speed],
                "radius": R,
                "material": "soft",
            }
        ],  # fmt: skip
        "planes": [{"name": "floor", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "wall"}],
        "domain": {"lower": [-1, -1, -1], "upper": [1, 1, 1]},
        "solver": {"sort_interval": 0, "characteristic_velocity": max(speed, 1.0)},
        **extra,
    }


def hertz_peak_overlap(speed: float) -> float:
    """Largest overlap [m] of an elastic Hertz impact on a rigid plane (no damping: the
    damped one is smaller), delta = (15 m v^2 / (16 E* sqrt(R)))^(2/5)."""
    e_star = SOFT["youngs_modulus"] / (1 - SOFT["poisson_ratio"] ** 2)
    return (15 * MASS * speed**2 / (16 * e_star * np.sqrt(R))) ** 0.4


@pytest.mark.parametrize("speed", [1.0, 8.0])
def test_deep_overlap_is_an_anomaly_with_particle_place_and_wall(speed):
    """At 8 m/s the soft sphere's overlap reaches more than half its radius (Hertz: 0.56 R
    undamped), at 1 m/s a fifth of that: one deep-overlap event in the first case, recorded
    with the particle, the contact point on the floor and the wall, none in the second."""
    twin = make(_drop(speed))
    twin.run(0.02)
    a = twin.diagnostics()["anomalies"]
    deep = hertz_peak_overlap(speed) / R > 0.55
    assert a["deep_overlaps"] == int(deep)
    if deep:
        event = a["first_events"][0]
        assert event["kind"] == "deep_overlap" and event["particle_id"] == 0
        assert event["wall"] == "floor"
        np.testing.assert_allclose(event["position_m"][:2], [0.01, 0.02], atol=1e-3)
        assert 0.5 < event["value"] <= hertz_peak_overlap(speed) / R


def test_impact_faster_than_the_scene_allows_is_kept_out_of_the_grid():
    """With the fastest a particle can move set below the shot's 2 m/s, its impact is an
    anomaly: counted with the energy it would have added (1/2 m v^2), and not in the grid;
    at the scene's own limit (its 2 m/s entry speed) the same impact is recorded."""
    grid = {"impact_grid": {"lower": [-0.1, -0.1, -0.05], "upper": [0.1, 0.1, 0.05],
                            "cell_size": 0.05}}  # fmt: skip
    for limit, implausible in ((None, False), (1.0, True)):
        twin = make(_drop(2.0, sensors=grid))
        if limit is not None:
            twin.control.set_speed_limit(limit)
        twin.run(0.02)
        a = twin.diagnostics()["anomalies"]
        cumulative = twin.sensor_window()["cumulative"]
        recorded = float(cumulative["impact_energy"].sum())
        energy = 0.5 * MASS * 2.0**2
        if implausible:
            assert a["implausible_impacts"] == 1 and recorded == 0.0
            np.testing.assert_allclose(a["implausible_impact_energy_J"], energy, rtol=1e-3)
            np.testing.assert_allclose(a["first_events"][0]["value"], energy, rtol=1e-3)
        else:
            assert a["implausible_impacts"] == 0
            np.testing.assert_allclose(recorded, energy, rtol=1e-3)
            np.testing.assert_allclose(cumulative["wall_impact_energy"][0], recorded, rtol=1e-6)


def test_more_distinct_faces_than_a_particle_keeps_are_counted_nearest_kept():
    """A sphere at the centre of twelve planes facing it along an icosahedron's vertices
    (every pair 63 deg apart or more: twelve distinct features), each 0.995 R away: eight kept,
    four dropped and counted at every step. The four dropped are the farthest: planes set
    slightly farther (0.998 R) are the ones dropped, so the sphere is pushed towards them."""
    phi = (1 + 5**0.5) / 2
    v = np.array([[0, s1, s2 * phi] for s1 in (-1, 1) for s2 in (-1, 1)], float)
    v = np.concatenate([v, np.roll(v, 1, axis=1), np.roll(v, 2, axis=1)])
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    far = set(np.argsort(-v[:, 2])[:4].tolist())  # the four highest: a little farther away
    planes = [
        {"name": f"p{k}", "point": (-(0.998 if k in far else 0.995) * R * n).tolist(),
         "normal": n.tolist(), "material": "wall"}
        for k, n in enumerate(v)
    ]  # fmt: skip
    scene = _drop(0.0, planes=planes)
    scene["particles"][0].update(position=[0, 0, 0], velocity=[0, 0, 0])
    twin = make(scene)
    twin.step(10)
    a = twin.diagnostics()["anomalies"]
    assert a["dropped_wall_contacts"] == 4 * 10
    assert {e["wall"] for e in a["first_events"]} <= {f"p{k}" for k in far}
    # The kept eight push the sphere away from them, towards the dropped four's side.
    x = twin.particles()["position"][0]
    assert np.dot(x, -v[list(far)].mean(axis=0)) > 0
