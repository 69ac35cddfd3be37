"""``dem-twin bench``: throughput of the core on a dense granular bed.

The bed: N polydisperse spheres (radius 4.8-5 mm, lime-like, E = 50 MPa) packed densely under
gravity in a box whose floor and sides are triangle meshes (``--wall-triangles``: cut into about
that many, the same particles against each), with Hertz-Mindlin normal and
tangential contact (history), rolling resistance (type A by default) and sliding friction.
Uses the core only (warp and numpy), so it runs on a machine without the scene layer.

Prints JSON: device, N, steps, ms per step by phase, particle-steps per second, mean
contacts per particle, memory, and whether graphs were used.
"""

import argparse
import json
import time
from dataclasses import dataclass

import numpy as np
import warp as wp

from ..core.control import Control
from ..core.materials import Material
from ..core.model import Model, ModelSpec, WallBody
from ..core.options import LAUNCH_SETTINGS, SolverOptions
from ..core.solver import GRAPH_STEPS, Solver
from ..core.state import State
from ..core.timestep import time_step_limits
from ..helptext import first_paragraph

RADIUS = 0.005
"""Largest particle radius [m]."""


def _box_triangles(lower, upper, triangles: int = 10) -> np.ndarray:
    """Floor and four side walls of an open-topped box [m], each cut into k x k squares of
    two triangles, k the nearest to give ``triangles`` in all (10 k^2; 10: one square)."""
    (x0, y0, z0), (x1, y1, z1) = lower, upper
    quads = [
        [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0)],
        [(x0, y0, z0), (x0, y1, z0), (x0, y1, z1), (x0, y0, z1)],
        [(x1, y0, z0), (x1, y0, z1), (x1, y1, z1), (x1, y1, z0)],
        [(x0, y0, z0), (x0, y0, z1), (x1, y0, z1), (x1, y0, z0)],
        [(x0, y1, z0), (x1, y1, z0), (x1, y1, z1), (x0, y1, z1)],
    ]
    k = max(1, round(np.sqrt(triangles / 10)))
    s, t = np.meshgrid(np.arange(k) / k, np.arange(k) / k, indexing="ij")
    s, t = s.ravel()[:, None], t.ravel()[:, None]
    tris = []
    for q in np.asarray(quads, dtype=np.float64):
        o, u, v = q[0], q[1] - q[0], q[3] - q[0]
        a, b = o + s * u + t * v, o + (s + 1 / k) * u + t * v
        c, d = o + (s + 1 / k) * u + (t + 1 / k) * v, o + s * u + (t + 1 / k) * v
        tris += [np.stack([a, b, c], 1), np.stack([a, c, d], 1)]
    return np.concatenate(tris)


def fcc_lattice(count: int, spacing: float) -> tuple[np.ndarray, float, float]:
    """``count`` sites of a face-centred cubic packing (nearest neighbours ``spacing`` apart)
    filling a square column twice as high as wide. Returns (sites [m], width [m], height [m])."""
    a = spacing * np.sqrt(2.0)
    cells = max(int(np.ceil((count / 8.0) ** (1.0 / 3.0))), 1)
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) * a
    layers = int(np.ceil(count / (4 * cells * cells)))
    grid = np.stack(
        np.meshgrid(np.arange(cells), np.arange(cells), np.arange(layers), indexing="ij"), axis=-1
    ).reshape(-1, 3)
    grid = grid[np.lexsort((grid[:, 0], grid[:, 1], grid[:, 2]))]  # fill bottom up
    sites = (grid[:, None, :] * a + basis[None]).reshape(-1, 3)[:count]
    return sites + 0.5 * spacing, cells * a, layers * a + spacing


LIME = Material("lime", 2600.0, 5e7, 0.25, 0.5, 0.5, 0.1)
"""The bed's bulk material (E reduced to 50 MPa, as DEM practice does)."""
STEEL = Material("steel", 7850.0, 2e11, 0.3, 0.5, 0.4, 0.1)
"""The walls' material."""


def granular_bed(
    position: np.ndarray,
    radius: np.ndarray,
    triangles: np.ndarray,
    device: str,
    rolling: str = "constant_torque",
    skin: float = 0.4,
    **options,
) -> Solver:
    """A solver holding lime spheres at rest at ``position`` with ``radius`` [m], among steel
    ``triangles`` [m], with the Hertz time step (factor 0.05 at 2 m/s) and a Verlet skin of
    ``skin`` largest radii. ``options`` override SolverOptions fields."""
    count = len(radius)
    spec = ModelSpec(
        materials=[LIME, STEEL],
        rolling_model=rolling,
        walls=[WallBody("walls", 1)],
        triangles=triangles,
        triangle_wall=np.zeros(len(triangles), dtype=np.int32),
        characteristic_velocity=2.0,
    )
    model = Model(spec, device)
    shear = [m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio)) for m in (LIME, STEEL)]
    report = time_step_limits(
        model.pair_table,
        "hertz",
        {0: (radius.min(), radius.max())},
        {1},
        np.array([LIME.density, STEEL.density]),
        np.array([LIME.poisson_ratio, STEEL.poisson_ratio]),
        np.array(shear),
        2.0,
        0.05,
    )
    lower, upper = triangles.reshape(-1, 3).min(0), triangles.reshape(-1, 3).max(0)
    settings = {
        "dt": report.recommended,
        "skin": skin * radius.max(),
        "max_radius": radius.max(),
        "neighbour_capacity": 16,
        "wall_candidate_capacity": 8,
        "domain_lower": tuple(lower - 1.0),
        "domain_upper": tuple(upper + 1.0),
    }
    options = SolverOptions(**{**settings, **options})
    solver = Solver(model, count, options)
    bed = Bed(solver, solver.state(), solver.control())
    zeros = np.zeros((count, 3))
    solver.add_particles(bed.state, position, zeros, zeros, radius, np.zeros(count, np.int32))
    return bed


@dataclass
class Bed:
    """A solver with the state and control it advances."""

    solver: Solver
    state: State
    control: Control

    def step(self, count: int, use_graph: bool | None = None) -> None:
        """Advance ``count`` steps in place."""
        self.solver.step(self.state, self.state, self.control, count, use_graph)


def bed_particles(count: int, seed: int = 0, wall_triangles: int = 10):
    """The dense bed: FCC sites 1.97 largest radii apart, radii 0.96-1.0 of the largest
    (about a third of the neighbour pairs start in contact), in an open-topped box of about
    ``wall_triangles`` triangles twice as high as the column. Returns (positions, radii,
    triangles) [m]."""
    rng = np.random.default_rng(seed)
    pos, width, height = fcc_lattice(count, 1.97 * RADIUS)
    lower, upper = (0.0, 0.0, 0.0), (width + 0.5 * RADIUS, width + 0.5 * RADIUS, 2 * height)
    radius = RADIUS * rng.uniform(0.96, 1.0, count)
    return pos, radius, _box_triangles(lower, upper, wall_triangles)


def dense_bed(
    count: int,
    device: str,
    rolling: str = "constant_torque",
    seed: int = 0,
    skin: float = 0.4,
    wall_triangles: int = 10,
    **options,
):
    """A solver holding ``count`` spheres in the dense bed (``bed_particles``); the Verlet
    skin is ``skin`` largest radii. ``options`` override SolverOptions fields."""
    pos, radius, triangles = bed_particles(count, seed, wall_triangles)
    return granular_bed(pos, radius, triangles, device, rolling, skin, **options)


def launch_report(solver: Solver) -> dict:
    """The step kernels' launch settings a run had (``LAUNCH_SETTINGS``), the wall kernel and
    the block size as the solver resolved them (not the options' None)."""
    settings = {name: getattr(solver.options, name) for name in LAUNCH_SETTINGS}
    return {**settings, "wall_kernel": solver.wall_kernel, "step_block_dim": solver.step_block_dim}


def synced(device) -> float:
    """Wall time [s] once the device has finished its queued work."""
    wp.synchronize_device(device)
    return time.perf_counter()


def step_traffic_bytes(state: State) -> float:
    """Compulsory memory traffic of one step [bytes]: each array element the step kernel reads
    or writes, counted once (a neighbour's state that other threads also read counts as
    cached). The step can move no less, so bytes / time is a lower bound of the bandwidth used.
    """
    c = state.contacts
    active = state.particles.flags.numpy() == 1
    entries = np.minimum(c.neighbour_count.numpy(), c.neighbour.shape[0])[active].sum()
    touching = (c.touching.numpy() != 0).sum()
    candidates = np.minimum(c.wall_candidate_count.numpy(), c.wall_candidate.shape[0])[active]
    rolling_c = c.spring_r.shape != (1, 1)
    spring = 12 * (2 if rolling_c else 1)  # tangential (and rolling) history per entry
    state_in = 36 + 4 + 20  # x, v, w, bridge count; radius, mass, inertia, material, flags
    lists = 12 + 4 + 4  # position at build, neighbour and wall candidate counts
    state_out = 36 + 4
    slots = 4 * c.wall_slot_wall.shape[0]  # each slot's wall body (its history only where a
    # wall touches: not counted)
    per_entry = 4 + 4 + spring  # neighbour index, touching bits, history read
    return float(
        active.sum() * (state_in + lists + state_out + slots)
        + entries * per_entry
        + touching * spring  # history written
        + candidates.sum() * 4
    )


def kernel_profile(sim, steps: int) -> dict[str, float]:
    """Device time of each kernel and memory operation [ms per step], from Warp's activity
    timing over ``steps`` plain (graph-free) steps that include one forced rebuild. ``sim``: a
    Bed or a Twin (its ``solver``, ``state`` and ``step(count, use_graph=)``). CUDA only: on
    the CPU Warp times no activity and the dict is empty."""
    sim.solver.lists.request_rebuild(sim.state)
    wp.timing_begin(cuda_filter=wp.TIMING_KERNEL | wp.TIMING_MEMCPY | wp.TIMING_MEMSET)
    sim.step(steps, use_graph=False)
    results = wp.timing_end()
    totals: dict[str, float] = {}
    for r in results:
        totals[r.name] = totals.get(r.name, 0.0) + r.elapsed / steps
    return dict(sorted(totals.items(), key=lambda kv: -kv[1]))


def run(
    count: int,
    device: str,
    steps: int,
    settle: int,
    rolling: str,
    graph: bool,
    profile: bool = False,
    skin: float = 0.4,
    layout: str = "particle",
    lists: str = "auto",
    split: str = "off",
    wall_triangles: int = 10,
    launch: dict | None = None,
) -> dict:
    """Settle a bed, then time ``steps`` steps and each phase separately (``launch``: the
    step kernels' launch settings, ``SolverOptions`` fields of ``LAUNCH_SETTINGS``)."""
    launch = launch or {}
    wp.init()
    half = {"auto": None, "half": True, "full": False}[lists]
    bed = dense_bed(
        count,
        device,
        rolling,
        skin=skin,
        entry_major=layout == "entry",
        half_lists=half,
        split_step=split == "on",
        wall_triangles=wall_triangles,
        **launch,
    )
    solver, state = bed.solver, bed.state
    dev = solver.device
    batch = GRAPH_STEPS  # one graph per batch
    bed.step(batch, use_graph=graph)  # compile and capture
    for _ in range(max(settle // batch, 0)):
        bed.step(batch, use_graph=graph)
    rebuilds0 = state.rebuild_count
    t0 = synced(dev)
    for _ in range(max(steps // batch, 1)):
        bed.step(batch, use_graph=graph)
    t1 = synced(dev)
    timed = max(steps // batch, 1) * batch
    rebuilds = state.rebuild_count - rebuilds0
    # Phases, timed alone: the step's kernels, and one neighbour rebuild.
    t2 = synced(dev)
    for _ in range(timed):
        solver.step_kernels(state, bed.control)
    t3 = synced(dev)
    for _ in range(10):
        solver.lists.rebuild(state)
    t4 = synced(dev)
    contacts = solver.contact_counts(state).sum()
    traffic = step_traffic_bytes(state)
    total = t1 - t0
    extra = {"kernel_ms_per_step": kernel_profile(bed, batch)} if profile else {}
    return {
        "device": dev.name if dev.is_cuda else "cpu (1 thread)",
        "device_alias": dev.alias,
        "particles": count,
        "wall_triangles": int(solver.model.walls.triangle_count),
        "steps": timed,
        "dt_s": solver.options.dt,
        "graph": bool(graph),
        "rolling_model": rolling,
        "skin_radii": skin,
        "entry_major": state.contacts.neighbour.is_contiguous,
        "ms_per_step": 1e3 * total / timed,
        "ms_per_step_by_phase": {
            "step_kernel": 1e3 * (t3 - t2) / timed,
            "rebuild_each": 1e3 * (t4 - t3) / 10,
            "rebuilds_per_step": rebuilds / timed,
        },
        "particle_steps_per_s": count * timed / total,
        "step_traffic_bytes": traffic,
        "step_kernel_GB_per_s": traffic / ((t3 - t2) / timed) / 1e9,
        "contacts_per_particle": float(contacts) / count,
        "half_lists": solver.half_lists,
        "split_step": solver.split_step,
        **launch_report(solver),
        "device_array_bytes": solver.device_bytes(state),
        "bytes_per_particle": solver.device_bytes(state) / count,
        **extra,
    }


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="dem-twin bench", description=first_paragraph(__doc__))
    parser.add_argument("--particles", "-n", type=int, nargs="+", default=[10000])
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--settle", type=int, default=1000)
    parser.add_argument(
        "--rolling", default="constant_torque", choices=["none", "constant_torque", "epsd"]
    )
    parser.add_argument("--no-graph", action="store_true", help="launch every step (no graphs)")
    parser.add_argument("--skin", type=float, default=0.4, help="Verlet skin [largest radii]")
    parser.add_argument(
        "--layout",
        default="particle",
        choices=["particle", "entry"],
        help="per-contact storage: particle-major (the solver's default) or entry-major",
    )
    parser.add_argument(
        "--lists",
        default="auto",
        choices=["auto", "half", "full"],
        help="pair lists: each pair once (half) or from both sides (full); auto: the "
        "solver's default for the device (half on the CPU, full on CUDA)",
    )
    parser.add_argument(
        "--split",
        default="off",
        choices=["on", "off"],
        help="a thread per list entry and wall candidate before the per-particle step (full "
        "lists only: with --lists auto, CUDA)",
    )
    parser.add_argument(
        "--wall-triangles",
        type=int,
        nargs="+",
        default=[10],
        help="the box's walls cut into about this many triangles (several: one run each, the "
        "same particles against each mesh)",
    )
    parser.add_argument(
        "--max-registers",
        type=int,
        default=None,
        help="CUDA: registers per thread at most for the step kernels (SolverOptions)",
    )
    parser.add_argument(
        "--block-dim", type=int, default=None, help="CUDA: threads per block of the step kernels"
    )
    parser.add_argument(
        "--wall-kernel",
        nargs="?",
        const="on",
        default="auto",
        choices=["auto", "on", "off"],
        help="wall contacts in a kernel of their own (SolverOptions.wall_kernel; alone: on); "
        "auto: the solver's default (on CUDA with the fused step)",
    )
    parser.add_argument(
        "--profile",
        action="store_true",
        help="add each kernel's device time per step (CUDA activity timing, one rebuild)",
    )
    args = parser.parse_args(argv)
    for n, walls in ((n, w) for n in args.particles for w in args.wall_triangles):
        result = run(
            n,
            args.device,
            args.steps,
            args.settle,
            args.rolling,
            not args.no_graph,
            args.profile,
            args.skin,
            args.layout,
            args.lists,
            args.split,
            walls,
            {
                "step_max_registers": args.max_registers,
                "step_block_dim": args.block_dim,
                "wall_kernel": {"auto": None, "on": True, "off": False}[args.wall_kernel],
            },
        )
        print(json.dumps(result), flush=True)


if __name__ == "__main__":
    main()
