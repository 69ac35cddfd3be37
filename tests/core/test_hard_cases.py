"""Hard cases for numerical stability (RELIABILITY.md gives the figures): an elastic
frictionless gas keeps its energy, an overlapping burst cannot gain energy, a 10:1
polydisperse pile settles."""

import numpy as np
import pytest

from dem_twin.core.lists import overflow

from .helpers import DEVICE, make

L = 0.1
"""Box edge [m]."""
GAS = {"density": 2500.0, "youngs_modulus": 5e7, "poisson_ratio": 0.25}
WALL = {"density": 7850.0, "youngs_modulus": 2e11, "poisson_ratio": 0.3}


def _box(material="wall"):
    faces = [
        ([0, 0, 0], [0, 0, 1]),
        ([0, 0, L], [0, 0, -1]),
        ([0, 0, 0], [0, 1, 0]),
        ([0, L, 0], [0, -1, 0]),
        ([0, 0, 0], [1, 0, 0]),
        ([L, 0, 0], [-1, 0, 0]),
    ]
    return [
        {"name": f"side{k}", "point": p, "normal": n, "material": material}
        for k, (p, n) in enumerate(faces)
    ]


def _e_star(a, b):
    return 1.0 / (
        (1 - a["poisson_ratio"] ** 2) / a["youngs_modulus"]
        + (1 - b["poisson_ratio"] ** 2) / b["youngs_modulus"]
    )


def elastic_energy(p) -> float:
    """Hertz elastic energy [J] stored in the overlaps of spheres (all of material GAS) with
    each other and with the box: 8/15 E* sqrt(R*) delta^(5/2) per contact."""
    x, r = p["position"].astype(float), p["radius"].astype(float)
    d = np.linalg.norm(x[:, None] - x[None], axis=2)
    overlap = np.triu(r[:, None] + r[None] - d, 1)
    r_eff = r[:, None] * r[None] / (r[:, None] + r[None])
    pairs = np.where(overlap > 0, np.sqrt(r_eff) * np.clip(overlap, 0, None) ** 2.5, 0).sum()
    walls = 0.0
    for k in range(3):
        for gap in (x[:, k], L - x[:, k]):
            delta = np.clip(r - gap, 0, None)
            walls += np.sum(np.sqrt(r) * delta**2.5)
    return 8 / 15 * (_e_star(GAS, GAS) * pairs + _e_star(GAS, WALL) * walls)


def kinetic_energy(p) -> float:
    m, r = p["mass"], p["radius"]
    spin = 0.4 * m * r**2 * np.sum(p["angular_velocity"] ** 2, axis=1)
    return float(0.5 * np.sum(m * np.sum(p["velocity"] ** 2, axis=1) + spin))


def _gas(factor):
    rng = np.random.default_rng(4)
    g = (np.arange(5) + 0.5) * L / 5
    pos = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    vel = rng.normal(0.0, 1.0, pos.shape)
    elastic = {"restitution": 1.0, "friction": 0.0}
    return {
        "gravity": [0, 0, 0],
        "materials": {"gas": {**GAS, **elastic}, "wall": {**WALL, **elastic}},
        "planes": _box(),
        "particles": [
            {"position": a.tolist(), "velocity": b.tolist(), "radius": 0.005, "material": "gas"}
            for a, b in zip(pos, vel, strict=True)
        ],
        "solver": {
            "time_step_factor": factor,
            "characteristic_velocity": 4.0,
            "sort_interval": 0,
        },
    }


def _energy_errors(factor, steps=100_000, every=1000):
    twin = make(_gas(factor))
    total = lambda: kinetic_energy(twin.particles()) + elastic_energy(twin.particles())  # noqa: E731
    e0, errors = total(), []
    for _ in range(steps // every):
        twin.step(every)
        errors.append(total() / e0 - 1.0)
    return np.array(errors)


def test_elastic_gas_keeps_its_energy():
    """125 spheres with e = 1 and no friction in a box, 1e5 steps. The integrator
    (symplectic Euler) conserves a shadow energy that differs from the true one by O(dt):
    no drift, an error that stays within 1 % at the default step (0.05 of the collision
    time) and shrinks with the step."""
    errors, finer = _energy_errors(0.05), _energy_errors(0.025)
    half = len(errors) // 2
    print(
        f"RELIABILITY gas: max |dE|/E0 {np.abs(errors).max():.2e} (factor 0.05), "
        f"{np.abs(finer).max():.2e} (0.025); second-half mean {errors[half:].mean():.2e}"
    )
    assert np.abs(errors).max() < 0.01
    assert abs(errors[half:].mean()) < 0.005  # no secular drift over the second half
    assert np.abs(finer).max() < np.abs(errors).max()


def test_overlapping_burst_gains_no_energy():
    """64 spheres inserted 15 % of a diameter into each other (a packed feeder burst): the
    energy stored in the overlaps is all the motion can ever get, so no sphere moves faster
    than that energy allows, and the total never exceeds it."""
    d, count = 0.01, 4
    g = 0.03 + np.arange(count) * 0.85 * d
    pos = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    damped = {"restitution": 0.5, "friction": 0.5, "rolling_friction": 0.1}
    twin = make(
        {
            "gravity": [0, 0, 0],
            "materials": {"gas": {**GAS, **damped}, "wall": {**WALL, **damped}},
            "planes": _box(),
            "particles": [
                {"position": x.tolist(), "radius": d / 2, "material": "gas"} for x in pos
            ],
            "solver": {"rolling_model": "constant_torque", "characteristic_velocity": 5.0},
        }
    )
    p = twin.particles()
    stored = elastic_energy(p)
    v_max = np.sqrt(2.0 * stored / p["mass"].min())
    fastest, most = 0.0, 0.0
    for _ in range(200):
        twin.step(20)
        p = twin.particles()
        assert len(p["id"]) == len(pos) and np.all(np.isfinite(p["velocity"]))
        fastest = max(fastest, np.linalg.norm(p["velocity"], axis=1).max())
        most = max(most, kinetic_energy(p) + elastic_energy(p))
    print(
        f"RELIABILITY burst: fastest {fastest:.3f} m/s of the {v_max:.3f} m/s bound, "
        f"energy at most {most / stored:.3f} of the stored {stored:.3e} J"
    )
    assert 0.1 * v_max < fastest <= v_max  # the burst moves, within the bound
    assert most <= stored * 1.01


def test_ten_to_one_polydisperse_pile_settles():
    """Spheres of 1 mm to 10 mm radius (10:1) poured into a box settle: kinetic energy
    decays to rest, nothing is lost or non-finite, and the lists grow to the big spheres'
    neighbour counts without dropping contacts."""
    rng = np.random.default_rng(2)
    big = [(x, 0.01) for x in rng.uniform(0.015, 0.085, (12, 3))]
    small = [(x, rng.uniform(0.001, 0.002)) for x in rng.uniform(0.005, 0.095, (400, 3))]
    parts, placed = [], []
    for x, r in big + small:  # drop the overlapping draws
        if all(np.linalg.norm(x - y) > r + s for y, s in placed):
            placed.append((x, r))
            parts.append({"position": x.tolist(), "radius": float(r), "material": "grain"})
    grain = {**GAS, "restitution": 0.3, "friction": 0.5, "rolling_friction": 0.1}
    twin = make(
        {
            "gravity": [0, 0, -9.81],
            "materials": {"grain": grain, "wall": {**WALL, "restitution": 0.3, "friction": 0.5}},
            "planes": _box(),
            "particles": parts,
            "solver": {"rolling_model": "constant_torque", "characteristic_velocity": 2.0},
        }
    )
    energies = []
    # 1.2 s. The tail is rest broken by small rearrangements (1e-4 J events of a few
    # spheres), whose timing a rounding-level change to the contact law moves: the bound is
    # on their mean, with a looser one on the largest, so that jitter or energy growth (which
    # persist) fail and a single event does not.
    for _ in range(48):
        twin.run(0.025)
        p = twin.particles()
        assert len(p["id"]) == len(parts)
        assert all(np.all(np.isfinite(v)) for v in p.values())
        energies.append(kinetic_energy(p))
    print(
        f"RELIABILITY pile: {len(parts)} spheres, kinetic energy {max(energies):.3e} J at most, "
        f"{np.mean(energies[-10:]):.2e} J on average and {max(energies[-10:]):.2e} J at most "
        f"over the last 0.25 s, neighbour lists of "
        f"{twin.state.contacts.neighbour.shape[0]} entries"
    )
    assert max(energies) > 1e-3  # it fell
    assert np.mean(energies[-10:]) < 0.01 * max(energies)  # down a hundredfold
    assert max(energies[-10:]) < 0.02 * max(energies)  # and staying down
    assert overflow(twin.state.contacts)["faults"] == 0
    assert np.all(twin.particles()["position"][:, 2] < L)  # inside the box, below the lid


@pytest.fixture(autouse=True)
def _numpy_errors():
    with np.errstate(invalid="raise", divide="raise", over="raise"):
        yield


def _far_scene(tmp_path, offset):
    """A stream fed onto a 25 deg plate (a mesh in mm), with impact grid and microphone, all
    shifted by ``offset`` [m]."""
    import trimesh

    path = tmp_path / "plate.stl"
    v = np.array([[-200, -150, 0], [200, -150, 0], [200, 150, 0], [-200, 150, 0]], float)
    trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3]], process=False).export(path)
    o = np.asarray(offset, float)
    at = lambda *p: (o + p).tolist()  # noqa: E731
    grain = {**GAS, "restitution": 0.4, "friction": 0.5, "rolling_friction": 0.1}
    return {
        "gravity": [0, 0, -9.81],
        "materials": {"grain": grain, "steel": {**WALL, "restitution": 0.4, "friction": 0.4}},
        "meshes": [
            {
                "name": "plate",
                "file": str(path),
                "units": "mm",
                "rotate_deg": [0, 25, 0],
                "translate": at(0, 0, 0),
                "material": "steel",
            }
        ],
        "feeders": [
            {
                "name": "feed",
                "material": "grain",
                "mass_flow": 3.0,
                "region": {"lower": at(-0.05, -0.05, 0.12), "upper": at(0.05, 0.05, 0.2)},
                "size": {"distribution": "uniform", "min": 0.008, "max": 0.012},
                "seed": 5,
            }
        ],
        "outlets": [{"name": "out", "lower": at(-1, -1, -1), "upper": at(1, 1, -0.3)}],
        "sensors": {
            "impact_grid": {
                "lower": at(-0.3, -0.2, -0.2),
                "upper": at(0.3, 0.2, 0.2),
                "cell_size": 0.05,
            },
            "microphones": [{"name": "mic", "position": at(0.5, 0, 0.3)}],
        },
        "solver": {"rolling_model": "constant_torque", "characteristic_velocity": 3.0},
    }


def test_scene_far_from_the_origin_runs_as_at_the_origin(tmp_path):
    """The same chute laid out 1 km away from the CAD origin (a large plant) gives the run it
    gives at the origin: the device computes relative to a local origin, so float32 positions
    keep their 1e-7 m resolution instead of 6e-5 m at 1 km."""
    offset = np.array([1000.0, -700.0, 300.0])
    runs = []
    for shift in (np.zeros(3), offset):
        twin = make(_far_scene(tmp_path, shift))
        twin.run(0.4)
        p = twin.particles()
        order = np.argsort(p["id"])
        frame = twin.frame()
        runs.append(
            (
                p["position"][order] - shift,
                p["velocity"][order],
                frame["sensors"]["cumulative"]["impact_energy"],
                frame["sound_levels"]["mic"],
            )
        )
    (x0, v0, e0, db0), (x1, v1, e1, db1) = runs
    print(
        f"RELIABILITY far: {len(x0)} particles, largest position difference "
        f"{np.abs(x1 - x0).max():.2e} m, sound {abs(db1 - db0):.2e} dB"
    )
    assert len(x0) > 50 and len(x0) == len(x1)
    assert np.abs(v0).max() > 0.5 and e0.sum() > 0  # the stream struck the plate
    np.testing.assert_allclose(x1, x0, rtol=0, atol=1e-6)
    np.testing.assert_allclose(v1, v0, rtol=0, atol=1e-4)
    np.testing.assert_allclose(e1, e0, rtol=1e-4, atol=1e-9)
    assert abs(db1 - db0) < 0.01


@pytest.mark.parametrize(
    "rolling, bound",
    [
        # Elastic-plastic spring-dashpot: the spring holds a torque below M_max, so the heap
        # is in static equilibrium and nothing moves beyond float32 rounding.
        ("epsd", 1e-4),
        # Constant torque acts only once a particle rolls (Ai et al. 2011): under a torque
        # below M_max a particle turns one step, is stopped the next, and so on, so a heap's
        # flanks creep at a rate proportional to dt. Bounded here; see RELIABILITY.md.
        ("constant_torque", 5e-3),
    ],
)
def test_settled_heap_does_not_creep(rolling, bound):
    """A heap (600 spheres of 10 mm released as a column on a floor) settled for 60,000
    steps (by 40,000 a last sphere may still be finding its place), then left for 1e5 more:
    it stays at rest, its centre of mass drops and its footprint (rms distance from its
    axis) widens by less than ``bound`` of a diameter."""
    from dem_twin.bench.bed import granular_bed
    from dem_twin.bench.liggghts import heap_particles

    pos, radius, floor = heap_particles(600)
    bed = granular_bed(pos, radius, floor, DEVICE, rolling=rolling)

    def state():
        p = bed.state.particle_arrays()
        x = p["position"][np.argsort(p["id"])]
        centre = x.mean(axis=0)
        footprint = np.sqrt(np.mean(np.sum((x[:, :2] - centre[:2]) ** 2, axis=1)))
        # Translational only: spin about a contact normal meets no resistance in these models
        # (nor in LIGGGHTS' rolling_friction cdt), so a particle may twist in place at rest.
        ke = 0.5 * np.sum(p["mass"] * np.sum(p["velocity"] ** 2, 1))
        return x, centre, footprint, ke

    bed.step(60_000)
    x0, centre0, footprint0, _ = state()
    bed.step(100_000)
    x1, centre1, footprint1, ke = state()
    diameter = 2 * radius.max()
    assert len(x1) == 600 and np.ptp(x0[:, 0]) > 8 * diameter  # a heap, not a column
    drift = np.linalg.norm(centre1 - centre0)
    widening = footprint1 - footprint0
    print(
        f"RELIABILITY heap {rolling}: centre-of-mass drift {drift:.2e} m, footprint widened "
        f"{widening:.2e} m over 1e5 steps, KE {ke:.2e} J"
    )
    assert drift < bound * diameter and abs(widening) < bound * diameter
    weight = np.sum(bed.state.particle_arrays()["mass"]) * 9.81 * diameter
    assert ke < 1e-6 * weight  # at rest: far below lifting the heap by one diameter
