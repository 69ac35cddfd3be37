"""The split step (a thread per list entry and wall candidate) gives the fused step's run bit
for bit: the 633 chute with wet lime on a belt, over the head pulley and onto the plates
(triangles, belts and a cylinder; liquid bridges; constant-torque rolling; impact sensing)."""

import dataclasses

import numpy as np
import pytest
import warp as wp

import dem_twin
from dem_twin.core.kernels_step import make_step_kernel
from dem_twin.core.options import SPLIT_STEP_MAX_CAPACITY
from dem_twin.core.solver import Solver
from dem_twin.resources import shipped_scene
from dem_twin.scene.scene import load_scene, parse_overrides

from .helpers import DEVICE


def _run(split: bool | None, half: bool | None = False, duration: float = 0.8, **launch) -> dict:
    """The 633 chute fed at 250 t/h for ``duration`` [s] with these ``SolverOptions`` (None:
    the solver's default choice; ``launch``: launch settings); its particles (by id), sensor
    window, bridges, rebuilds."""
    scene = load_scene(
        shipped_scene("chute_633.yaml"),
        parse_overrides(["solver.particle_capacity=1200"]),
    )
    twin = dem_twin.Twin(scene, device=DEVICE)
    twin.set_feed_rate(250.0)
    s = twin.solver  # the same scene, on the lists and step asked for
    options = dataclasses.replace(s.options, half_lists=half, split_step=split, **launch)
    twin.solver = Solver(s.model, s.capacity, options)
    assert split is None or twin.solver.split_step == split
    twin.run(duration)
    out = twin.state.particle_arrays()
    order = np.argsort(out["id"])
    out = {k: v[order] for k, v in out.items()}
    window = twin.sensor_window()["window"]
    out["impact_energy"] = window["impact_energy"]
    out["tri_impact_energy"] = window["tri_impact_energy"]
    out["bridges"] = twin.state.bridges[0].numpy()[twin.state.particles.flags.numpy() == 1]
    out["rebuilds"] = twin.state.rebuild_count
    return out


def test_split_step_equals_fused_step():
    fused, split = _run(False), _run(True)
    assert len(fused["id"]) > 300
    assert fused["impact_energy"].sum() > 0  # material reached the sensed walls
    assert fused["bridges"].sum() > 0  # and is wet
    for key, value in fused.items():
        assert np.array_equal(value, split[key]), key


def test_split_step_by_default_only_for_small_scenes_on_cuda():
    """The default (``split_step`` and ``half_lists`` None) runs, on the CPU, the fused step on
    half lists (each pair computed once), which the split step cannot take; on CUDA, full lists
    and, up to 16,000 slots a world (where it was measured to pay, BENCHMARKS.md), the split
    step.
    Reference: the run with those options set explicitly, bit for bit, and not the run of the
    other list layout (whose sums of pair forces differ in their last bits)."""
    on_cuda = DEVICE.startswith("cuda")
    default = _run(None, None, duration=0.25)
    stated = _run(on_cuda, not on_cuda, duration=0.25)
    other = _run(False, on_cuda, duration=0.25)
    assert len(default["id"]) > 150 and default["rebuilds"] > 0
    for key, value in default.items():
        assert np.array_equal(value, stated[key]), key
    assert not np.array_equal(default["velocity"], other["velocity"])  # the check can tell
    # The split step on full lists gives the fused step's bits (above), so on CUDA its choice
    # shows only in the solver's flag: split up to 16,000 slots, fused above.
    twin = dem_twin.Twin(load_scene(shipped_scene("chute_633.yaml")), device=DEVICE)
    s = twin.solver
    assert s.options.split_step is None and s.options.half_lists is None
    assert SPLIT_STEP_MAX_CAPACITY == 16_000
    assert Solver(s.model, 16_000, s.options).split_step is on_cuda
    assert Solver(s.model, 16_001, s.options).split_step is False
    # Worlds: a world's slots decide (64 worlds of 8,000 slots split, as measured to pay).
    assert Solver([s.model] * 64, 8_000, s.options).split_step is on_cuda
    assert Solver([s.model] * 2, 16_001, s.options).split_step is False
    if not on_cuda:  # half lists by default: asked for alone, the split step is refused
        with pytest.raises(ValueError, match="full lists"):
            Solver(s.model, s.capacity, dataclasses.replace(s.options, split_step=True))


def test_launch_settings_reach_the_kernels_and_leave_the_run_unchanged(monkeypatch):
    """Capping the step kernels' registers (more spills) and shrinking their blocks changes
    how they launch, not what a thread computes: the split step's particles bit for bit, and
    its sensor sums (float atomics, summed in the threads' order on CUDA) to float32 rounding.
    The settings reach the kernels (the cap in each step kernel's compile options, the block
    size in each step launch); on the CPU Warp ignores both, so there the run's equality is
    expected by construction and the check is that they are taken where they belong."""
    blocks = []
    launch = wp.launch

    def recording(kernel, *args, **kwargs):
        blocks.append((kernel.key, kwargs.get("block_dim")))
        return launch(kernel, *args, **kwargs)

    plain = _run(True, duration=0.4)
    monkeypatch.setattr(wp, "launch", recording)
    tuned = _run(True, duration=0.4, step_max_registers=64, step_block_dim=64)
    monkeypatch.undo()
    stepped = {key: block for key, block in blocks if "step" in key or "entries" in key}
    assert stepped and set(stepped.values()) == {64}, stepped  # step, pair and wall entries
    m = dem_twin.Twin(load_scene(shipped_scene("chute_633.yaml")), device=DEVICE).solver.model
    models = (m.normal_model, m.rolling_model, m.has_walls, m.capillary_model, True)
    kernels = make_step_kernel(*models, half=False, split=True, max_registers=64)
    assert kernels.step.options["cuda_max_registers"] == 64
    assert kernels.pair_entries.options["cuda_max_registers"] == 64
    assert len(plain["id"]) > 150 and plain["impact_energy"].sum() > 0
    for key in ("id", "position", "velocity", "angular_velocity", "bridges", "rebuilds"):
        assert np.array_equal(plain[key], tuned[key]), key
    for key in ("impact_energy", "tri_impact_energy"):
        np.testing.assert_allclose(tuned[key], plain[key], rtol=1e-4, atol=1e-9)


def test_wall_kernel_gives_the_same_run(monkeypatch):
    """Wall contacts in a kernel of their own (``SolverOptions.wall_kernel``), their sums added
    by the step kernel: the fused step's run bit for bit, fused or split, particles, bridges and
    sensor grids (the wall kernel senses in the particles' order, as the step kernel did; on
    CUDA the grids' float atomics sum in any order, so there to float32 rounding), and
    the wall kernel is what resolves the walls (launched once a step, before the step)."""
    keys = []
    launch = wp.launch

    def recording(kernel, *args, **kwargs):
        keys.append(kernel.key)
        return launch(kernel, *args, **kwargs)

    fused = _run(False, duration=0.3)
    monkeypatch.setattr(wp, "launch", recording)
    fused_apart = _run(False, duration=0.3, wall_kernel=True)
    monkeypatch.undo()
    split_apart = _run(True, duration=0.3, wall_kernel=True)
    walls = [k for k in keys if "wall_step" in k]
    steps = [k for k in keys if "_make_step" in k and "wall_step" not in k]
    assert walls and len(walls) == len(steps), (len(walls), len(steps))
    assert len(fused["id"]) > 150 and fused["impact_energy"].sum() > 0 and fused["bridges"].sum()
    grids = ("impact_energy", "tri_impact_energy")  # float atomics: on CUDA in any order
    for key, value in fused.items():
        for other in (fused_apart, split_apart):
            if key in grids and DEVICE.startswith("cuda"):
                np.testing.assert_allclose(other[key], value, rtol=1e-4, atol=1e-9)
            else:
                assert np.array_equal(value, other[key]), key


def test_wall_kernel_by_default_only_with_the_fused_step_on_cuda():
    """The default (``wall_kernel`` None) moves the wall contacts to their own kernel where it
    was measured to pay (the fused step on CUDA: the 100k dense bed, BENCHMARKS.md), not with
    the split step (the live chute, where it cost 4 %) nor on the CPU; asked for, it is taken
    anywhere (its run: ``test_wall_kernel_gives_the_same_run``)."""
    on_cuda = DEVICE.startswith("cuda")
    twin = dem_twin.Twin(load_scene(shipped_scene("chute_633.yaml")), device=DEVICE)
    s = twin.solver
    assert s.options.wall_kernel is None
    small, large = Solver(s.model, 16_000, s.options), Solver(s.model, 16_001, s.options)
    assert (small.wall_kernel, large.wall_kernel) == (False, on_cuda)
    assert (small.split_step, large.split_step) == (on_cuda, False)
    asked = Solver(s.model, s.capacity, dataclasses.replace(s.options, wall_kernel=True))
    refused = Solver(s.model, 16_001, dataclasses.replace(s.options, wall_kernel=False))
    assert asked.wall_kernel and not refused.wall_kernel


def test_small_scenes_launch_smaller_blocks_on_cuda():
    """By default (``step_block_dim`` None) a scene whose slots fill fewer blocks of 256 than
    the card has SMs launches its step kernels in blocks of 64 (the live chute: 1.18 times
    faster on an H100, BENCHMARKS.md); a larger one, and any on the CPU, Warp's 256; a block
    size asked for is taken."""
    on_cuda = DEVICE.startswith("cuda")
    twin = dem_twin.Twin(load_scene(shipped_scene("chute_633.yaml")), device=DEVICE)
    s = twin.solver
    assert s.options.step_block_dim is None
    filled = 256 * (s.device.sm_count if on_cuda else 1)
    small, large = Solver(s.model, filled - 1, s.options), Solver(s.model, filled, s.options)
    assert (small.step_block_dim, large.step_block_dim) == (64 if on_cuda else None, None)
    asked = Solver(s.model, filled - 1, dataclasses.replace(s.options, step_block_dim=128))
    assert asked.step_block_dim == 128


@pytest.mark.parametrize(
    ("setting", "message"),
    [({"step_max_registers": 16}, "step_max_registers 16"),
     ({"step_block_dim": 100}, "step_block_dim 100")],
)  # fmt: skip
def test_bad_launch_settings_are_refused(setting, message):
    twin = dem_twin.Twin(load_scene(shipped_scene("chute_633.yaml")), device=DEVICE)
    s = twin.solver
    with pytest.raises(ValueError, match=message):
        Solver(s.model, s.capacity, dataclasses.replace(s.options, **setting))
