"""Solver health: contact-buffer overflow is grown, never silent; non-finite states are caught
within one step with the particle's id and do not spread; rotating meshes carry material."""

import numpy as np
import trimesh

from .helpers import RIGID, ROCK, floor, make


def _pile(capacity):
    rng = np.random.default_rng(5)
    x = rng.uniform(-0.03, 0.03, (400, 3)) + [0, 0, 0.04]
    return {
        "gravity": [0, 0, -9.81],
        "materials": {"rock": ROCK, "wall": {**RIGID, "restitution": 0.5, "friction": 0.5}},
        "planes": [floor()],
        "particles": [{"position": p.tolist(), "radius": 0.004, "material": "rock"} for p in x],
        "solver": {"time_step_factor": 0.1, "neighbour_capacity": capacity, "skin": 0.004},
    }


def test_neighbour_overflow_grows_and_matches_a_roomy_run():
    """Brute-force reference: a run whose lists never overflow gives identical results."""
    small, roomy = make(_pile(4)), make(_pile(64))
    for twin in (small, roomy):
        twin.step(600)
    assert small.state.overflow_events > 0
    assert roomy.state.overflow_events == 0
    assert small.state.contacts.neighbour.shape[0] > 4
    a, b = small.particles(), roomy.particles()
    np.testing.assert_array_equal(
        a["position"][np.argsort(a["id"])], b["position"][np.argsort(b["id"])]
    )


def test_non_finite_state_caught_with_id_and_contained():
    twin = make(_pile(24))
    twin.step(300)
    p = twin.particles()
    touching = twin.state.contacts.touching.numpy().sum(axis=0)
    slot = int(np.flatnonzero(touching >= 2)[0])  # a particle with contacts
    bad_id = int(twin.state.particles.id.numpy()[slot])
    v = twin.state.v[0].numpy()
    v[slot] = [np.nan, 0.0, 0.0]
    twin.state.v[0].assign(v)
    twin.step(1)
    assert twin.faults and twin.faults[0]["particle_ids"] == [bad_id]
    after = twin.particles()
    assert len(after["id"]) == len(p["id"]) - 1 and bad_id not in after["id"]
    assert all(np.all(np.isfinite(a)) for a in after.values())
    twin.step(100)  # the run goes on
    assert np.all(np.isfinite(twin.particles()["position"]))


def test_rotating_mesh_carries_a_sphere(tmp_path):
    """A turntable (square plate spinning about z at 2 rad/s) carries a resting sphere with
    friction: its speed approaches omega x distance."""
    v = np.array([[-300, -300, 0], [300, -300, 0], [300, 300, 0], [-300, 300, 0]], float)
    trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3]], process=False).export(tmp_path / "t.stl")
    r, dist, omega = 0.01, 0.15, 2.0
    twin = make(
        {
            "gravity": [0, 0, -9.81],
            "materials": {
                "rock": {**ROCK, "rolling_friction": 0.3},
                "wall": {**RIGID, "restitution": 0.5, "friction": 0.8, "rolling_friction": 0.3},
            },
            "meshes": [
                {
                    "name": "table",
                    "file": str(tmp_path / "t.stl"),
                    "units": "mm",
                    "material": "wall",
                    "motion": {"angular_velocity": [0, 0, omega]},
                }
            ],
            "particles": [{"position": [dist, 0, r * 0.999], "radius": r, "material": "rock"}],
            "solver": {"time_step_factor": 0.1, "rolling_model": "epsd"},
        }
    )
    twin.run(0.5)
    p = twin.particles()
    radius = np.linalg.norm(p["position"][0, :2])
    speed = np.linalg.norm(p["velocity"][0, :2])
    np.testing.assert_allclose(speed, omega * radius, rtol=0.05)
    np.testing.assert_allclose(radius, dist, rtol=0.1)  # friction holds it against the spin
