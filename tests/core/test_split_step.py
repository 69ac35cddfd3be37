"""The split step (a thread per list entry and wall candidate) gives the fused step's run bit
for bit: the 633 chute with wet lime on a belt, over the head pulley and onto the plates
(triangles, belts and a cylinder; liquid bridges; constant-torque rolling; impact sensing)."""

import dataclasses

import numpy as np

import dem_twin
from dem_twin.core.solver import SPLIT_STEP_MAX_CAPACITY, Solver
from dem_twin.resources import shipped_scene
from dem_twin.scene.scene import load_scene, parse_overrides

from .helpers import DEVICE


def _run(split: bool) -> dict:
    scene = load_scene(
        shipped_scene("chute_633.yaml"),
        parse_overrides(["solver.particle_capacity=1200"]),
    )
    twin = dem_twin.Twin(scene, device=DEVICE)
    twin.set_feed_rate(250.0)
    s = twin.solver  # the same scene on full lists, split or fused
    options = dataclasses.replace(s.options, half_lists=False, split_step=split)
    twin.solver = Solver(s.model, s.capacity, options)
    assert twin.solver.split_step == split
    twin.run(0.8)
    out = twin.solver.particle_arrays()
    order = np.argsort(out["id"])
    out = {k: v[order] for k, v in out.items()}
    window = twin.sensor_window()["window"]
    out["impact_energy"] = window["impact_energy"]
    out["tri_impact_energy"] = window["tri_impact_energy"]
    out["bridges"] = twin.solver.bridges[0].numpy()[twin.solver.particles.flags.numpy() == 1]
    out["rebuilds"] = twin.solver.rebuild_count
    return out


def test_split_step_equals_fused_step():
    fused, split = _run(False), _run(True)
    assert len(fused["id"]) > 300
    assert fused["impact_energy"].sum() > 0  # material reached the sensed walls
    assert fused["bridges"].sum() > 0  # and is wet
    for key, value in fused.items():
        assert np.array_equal(value, split[key]), key


def test_split_step_by_default_only_for_small_scenes_on_cuda():
    """The default (``split_step`` None) splits on CUDA up to SPLIT_STEP_MAX_CAPACITY slots,
    where it was measured to pay, and never on the CPU (half lists, which it cannot take)."""
    twin = dem_twin.Twin(load_scene(shipped_scene("chute_633.yaml")), device=DEVICE)
    s = twin.solver
    assert s.options.split_step is None
    assert s.split_step == (s.device.is_cuda and s.capacity <= SPLIT_STEP_MAX_CAPACITY)
    big = Solver(s.model, SPLIT_STEP_MAX_CAPACITY + 1, s.options)
    assert not big.split_step
