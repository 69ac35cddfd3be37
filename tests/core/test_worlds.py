"""Worlds: one solver steps several independent runs in the same launches. Each world of a
batch is the same run alone, bit for bit on the CPU: its particles, sensor channels, outlet
totals, anomalies and list builds, with worlds of another design (geometry), other materials
and other live inputs beside it, lists that grow and sorts that fall at other steps in each.
On CUDA (full lists, no atomic force sums) the particles too, bit for bit, and the sensors'
atomic float sums to their rounding."""

import copy
import dataclasses
from pathlib import Path

import numpy as np
import pytest
import yaml

import dem_twin
from dem_twin.build import build
from dem_twin.core.model import Model
from dem_twin.core.sensors import read_and_reset
from dem_twin.core.solver import Solver
from dem_twin.scene import load_scene

from .helpers import DEVICE

ROOT = Path(dem_twin.__file__).parent.parent
DEMO = ROOT / "config" / "scenes" / "demo_transfer.yaml"
STEPS = 4000


def _scene_dicts() -> list[dict]:
    """The demo chute as built, and another design of it: the receiving belt 0.15 m lower
    and 0.1 m along, wetter lime on steel of less friction."""
    base = yaml.safe_load(DEMO.read_text())
    for mesh in base["meshes"]:
        mesh["file"] = str((DEMO.parent / mesh["file"]).resolve())
    other = copy.deepcopy(base)
    belt = next(b for b in other["belts"] if b["name"] == "receiving_belt")
    belt["centre"] = [belt["centre"][0], belt["centre"][1] + 0.1, belt["centre"][2] - 0.15]
    other["interactions"][0]["friction"] = 0.4
    return [base, other]


def _lattice(lower, upper, spacing=0.075) -> np.ndarray:
    """Points of a cubic lattice in a box [m] (spheres of up to 35 mm radius do not touch)."""
    axes = [np.arange(lo, hi, spacing) for lo, hi in zip(lower, upper, strict=True)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)


def _setup():
    """Models of both designs, one set of solver options (small lists, frequent sorts, so
    that each world grows and sorts at steps of its own), and each world's feed."""
    builds = [build(load_scene(d)) for d in _scene_dicts()]
    models = [Model(b.spec, DEVICE) for b in builds]
    options = dataclasses.replace(builds[0].options, neighbour_capacity=4, sort_interval=3)
    rng = np.random.default_rng(7)
    feeds = []
    for k, b in enumerate(builds):
        over = _lattice((0.05, -0.3, 0.06), (0.5, 0.3, 0.5)) - b.origin  # falls into the chute
        belt = _lattice((-0.9, -0.3, 0.06), (-0.3, 0.3, 0.3)) - b.origin  # on the feed belt
        count = (150, 110)[k]
        feeds.append(
            {
                "position": over[rng.choice(len(over), count, replace=False)],
                "velocity": np.tile([3.0, 0.0, 0.0], (count, 1)),
                "radius": rng.uniform(0.02, 0.035, count),
                "later": belt[rng.choice(len(belt), 40 + 20 * k, replace=False)],
            }
        )
    return models, options, feeds


def _insert(solver, state, feed, key, world):
    pos = feed[key]
    radius = feed["radius"][: len(pos)]
    vel = feed["velocity"][: len(pos)]
    solver.add_particles(state, pos, vel, np.zeros_like(vel), radius, np.zeros(len(pos), int),
                         world=world)  # fmt: skip


def _run(models, options, feeds, belt_speeds, use_graph=True):
    """Step the worlds of ``models`` together; returns each world's outputs."""
    solver = Solver(models, 600, options)
    state = solver.state()
    controls = [solver.control(world=k) for k in range(len(models))]
    for k, c in enumerate(controls):
        c.set_belt_speed(2, belt_speeds[k])  # the receiving belt
        _insert(solver, state, feeds[k], "position", k)
    solver.step(state, state, controls, STEPS // 2, use_graph)
    for k in range(len(models)):
        _insert(solver, state, feeds[k], "later", k)
    solver.step(state, state, controls, STEPS - STEPS // 2, use_graph)
    out = []
    for k in range(len(models)):
        p = state.particle_arrays(world=k)
        order = np.argsort(p["id"])
        world = {f"p.{name}": v[order] for name, v in p.items()}
        world.update({f"s.{n}": v for n, v in read_and_reset(state.world_sensors[k]).items()})
        world["outlets"] = state.world_outlet_mass(k)
        window = state.read_anomalies(k)
        world["anomaly_counts"] = np.array([window.counts[kind] for kind in sorted(window.counts)])
        world["lost_face_mass"] = np.array(list(window.lost_face_mass.values()))
        world["overlap"] = np.array(state.max_overlap_ratio(reset=False, world=k))
        flags = state.contacts.flags.numpy().reshape(-1, 12)[k + 1]
        world["builds"] = flags[[4, 9, 10, 11]]  # rebuilds, wall rebuilds, capacities
        out.append(world)
    return out, state


def _differ(a: np.ndarray, b: np.ndarray) -> bool:
    """Bit for bit; on CUDA the sensors' float channels are sums of atomic adds, whose order
    changes from run to run, so there they agree to float32 rounding (a run alone differs from
    itself as much: ``test_split_step``'s runs are bitwise only in the particles)."""
    if DEVICE == "cpu" or a.dtype.kind != "f" or a.shape != b.shape:
        return not np.array_equal(a, b)
    return not np.allclose(a, b, rtol=1e-5, atol=1e-9 * max(float(np.abs(a).max()), 1e-30))


@pytest.mark.parametrize(
    ("use_graph", "wall_kernel"),
    [(True, None), (False, None), (True, True)],
    ids=["graphs", "plain", "wall kernel"],
)
def test_each_world_of_a_batch_is_its_run_alone(use_graph, wall_kernel):
    """Also with the wall kernel, whose list of particles with wall candidates spans the
    worlds."""
    models, options, feeds = _setup()
    options = dataclasses.replace(options, wall_kernel=wall_kernel)
    assert Solver(models, 600, options).wall_kernel == bool(wall_kernel)
    speeds = (2.5, 1.8)
    alone = [_run([models[k]], options, [feeds[k]], [speeds[k]])[0][0] for k in range(2)]
    together, state = _run(models, options, feeds, speeds, use_graph)
    for k in range(2):
        differ = [n for n in alone[k] if _differ(alone[k][n], together[k][n])]
        if DEVICE != "cpu":  # the particles and counts bit for bit, the float sums rounded
            differ += [n for n in alone[k] if n.startswith("p.") and not np.array_equal(
                alone[k][n], together[k][n])]  # fmt: skip
        assert not differ, f"world {k} differs from its run alone in {differ}"
    # The comparison has something to compare: both worlds moved material and hit walls,
    # their lists grew to capacities of their own, and they rebuilt and sorted at steps of
    # their own (the sorts held graph batches for the host).
    assert all(len(w["p.id"]) > 100 for w in together)
    assert all(w["s.wall_impact_count"].sum() > 0 for w in together)
    assert state.overflow_events >= 1
    rebuilds, _, capacity, _ = zip(*(w["builds"] for w in together), strict=True)
    assert capacity[0] != capacity[1] and max(capacity) > options.neighbour_capacity
    assert rebuilds[0] != rebuilds[1] and min(rebuilds) >= 2 * options.sort_interval
    assert not np.array_equal(together[0]["p.position"][:100], together[1]["p.position"][:100])


def test_models_that_cannot_share_a_step_are_refused():
    models, options, _ = _setup()
    d = _scene_dicts()[0]
    d["solver"]["rolling_model"] = "epsd"
    other = Model(build(load_scene(d)).spec, DEVICE)
    with pytest.raises(ValueError, match="world 1: rolling_model differs"):
        Solver([models[0], other], 100, options)
    solver = Solver(models, 100, options)
    with pytest.raises(ValueError, match="2 worlds"):
        solver.step(solver.state(), solver.state(), solver.control(), 1)
