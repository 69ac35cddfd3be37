"""The solver's options: time step, skins, list sizes, domain and outlets, kernel choices."""

from dataclasses import dataclass


@dataclass
class SolverOptions:
    dt: float
    """Time step [s]."""
    skin: float
    """Neighbour-list skin [m]: pairs closer than r_i + r_j + skin are listed."""
    max_radius: float
    """Largest particle radius the scene can hold [m] (sets the cell size)."""
    wall_skin: float | None = None
    """Wall-candidate skin [m] (None: the pairs' skin): wall elements within r + half of it
    are listed, rebuilt when a particle has moved half of it."""
    neighbour_capacity: int = 24
    wall_candidate_capacity: int = 16
    sort_interval: int = 50
    """Spatially sort particles every this many neighbour rebuilds (0: never)."""
    domain_lower: tuple = (-1e3, -1e3, -1e3)
    """Particles leaving this box [m] are removed and counted as lost."""
    domain_upper: tuple = (1e3, 1e3, 1e3)
    outlets: tuple = ()
    """Outlet boxes ((lower xyz), (upper xyz)) [m] that remove particles."""
    bridge_reach: float = 0.0
    """Largest liquid-bridge rupture distance [m]; the skin must not be smaller."""
    crease_angle: float = 20.0
    """Wall contacts whose normals differ by less than this [deg] are one smooth surface
    feature (see ``step_walls``): above the facet angles of a CAD export of a curved liner,
    below the bends of a chute's plates."""
    overlap_limit: float = 0.5
    """Overlap over radius beyond which a contact is counted as an anomaly [-]."""
    entry_major: bool = False
    """Store per-contact arrays entry-major instead of particle-major (see
    ``State.entries``); off until a GPU measurement shows it pays."""
    half_lists: bool | None = None
    """List each pair once (by the lower id) and compute it once, adding its force to both
    particles atomically; None: on the CPU (where this halves the pair work and stays
    deterministic), not on CUDA (where the step gathers each pair from both sides)."""
    graphs: bool = True
    """Replay the steps as graphs where the step allows it (no moving mesh, capture works);
    False: plain launches, the same run bit for bit (for Nsight Compute, which cannot profile
    the kernel nodes of graphs that can hold conditional nodes, as the step graphs do)."""
    split_step: bool | None = None
    """Give each pair entry and wall candidate a thread of its own, before the step kernel
    sums them (full lists only; the same results bit for bit, see ``make_step_kernel``).
    None: on CUDA for up to ``SPLIT_STEP_MAX_CAPACITY`` particle slots a world, else not.
    Measured on an H100 (BENCHMARKS.md): 2.05 times faster on the live 633 chute (8,000 slots,
    2,300 particles, where one fused thread walks dozens of entries while the GPU idles), 2.1 and
    3.2 times slower on the dense bed at 100k and 1M (1.34 times at 100k, 2026-12-25); with 8
    and 64 worlds of the 633 chute (12k and 96k particles in all) 1.78 and 1.44 times faster
    (2026-12-25): what decides is a world's size, not the batch's. On the CPU it is much
    slower."""
    step_max_registers: int | None = None
    """CUDA: registers per thread at most for the step and pair kernels (``__maxnreg__``); fewer
    let more warps share an SM (more occupancy, more spills to local memory). None: the
    compiler's choice (255 on an H100: 8 warps an SM). A launch setting: what a thread computes
    does not change (ignored on the CPU; on CUDA the demo's particles bit for bit under 64,
    ``TUNE=1 tools/gpu_check.sh``), so not part of a checkpoint's fingerprint. On an H100 a cap
    of 128 made the 100k dense bed 1.26 times slower (spills outweigh occupancy; BENCHMARKS.md,
    2026-12-25)."""
    wall_kernel: bool | None = None
    """Resolve each particle's wall contacts in a kernel of their own (one thread per
    particle), before the step kernel, which adds their sums: the same run bit for bit, and a
    step kernel without the wall passes' registers and local memory, which on CUDA weigh on
    every thread, also those with no wall near. None: on CUDA with the fused step (where the
    wall passes ride in a kernel of every particle), not with the split step nor on the CPU.
    Measured on an H100 (BENCHMARKS.md, 2026-12-25, seventeenth session): the 100k dense bed
    1.21 times faster (0.202 against 0.245 ms a step), the live 633 chute (split) 1.04 times
    slower. How the step's work is laid out over kernels, as the launch settings, so not part
    of a checkpoint's fingerprint."""
    step_block_dim: int | None = None
    """CUDA: threads per block of the step kernels (pair and wall entries, the wall kernel,
    the step). Smaller blocks spread a small scene's few busy warps over more SMs. None:
    ``SMALL_GRID_BLOCK_DIM`` where the slots fill fewer blocks of 256 than the card has SMs
    (``step_block_dim``), else Warp's 256. A launch setting, as ``step_max_registers``."""


LAUNCH_SETTINGS = ("step_max_registers", "step_block_dim", "wall_kernel")
"""The options that change how the step's kernels are laid out and launch, never what they
compute."""


def launch_setting_errors(max_registers: int | None, block_dim: int | None) -> dict[str, str]:
    """What is wrong with the launch settings, by option name (empty: nothing; None is the
    default of each)."""
    errors = {}
    if max_registers is not None and not 24 <= max_registers <= 255:
        errors["step_max_registers"] = (
            f"expected at most 255 and at least 24 (a thread's registers), got {max_registers}"
        )
    if block_dim is not None and not (32 <= block_dim <= 1024 and block_dim % 32 == 0):
        errors["step_block_dim"] = f"expected a multiple of 32 up to 1024, got {block_dim}"
    return errors


SMALL_GRID_BLOCK_DIM = 64
"""Threads per block of a small scene's step kernels by default: on an H100 the live 633 chute
(8,192 slots, 32 blocks of 256 on 132 SMs) stepped in 0.146 ms with blocks of 64 against
0.172 with 256, 1.18 times faster (BENCHMARKS.md, 2026-12-25, eighteenth session); a scene
whose slots fill every SM with blocks of 256 was not measured with smaller ones, and keeps
256."""


def step_block_dim(option: int | None, device, capacity: int) -> int | None:
    """The step kernels' threads per block for ``capacity`` slots (of all worlds) on
    ``device``: the option where it gives one, else ``SMALL_GRID_BLOCK_DIM`` on CUDA where the
    slots fill fewer blocks of 256 than the card has SMs, else None (Warp's 256)."""
    if option is None and device.is_cuda and capacity < 256 * device.sm_count:
        return SMALL_GRID_BLOCK_DIM
    return option


SPLIT_STEP_MAX_CAPACITY = 16_000
"""Largest capacity a world that gets the split step by default on CUDA: twice the measured 8,000
slots where it pays (the crossover, between that and 100k where it loses, is not measured)."""


def step_layout(
    options: SolverOptions, cuda: bool, world_capacity: int
) -> tuple[bool, bool, bool]:
    """How the step lays out its work as ``options`` ask, each None resolved for the device
    (``cuda``) and a world's slots: half lists (on the CPU), the split step (on CUDA with full
    lists, for worlds of up to ``SPLIT_STEP_MAX_CAPACITY`` slots) and the wall kernel (on CUDA
    with the fused step). Returns (half lists, split step, wall kernel)."""
    half = (not cuda) if options.half_lists is None else bool(options.half_lists)
    split = options.split_step
    if split is None:
        split = cuda and not half and world_capacity <= SPLIT_STEP_MAX_CAPACITY
    if split and half:
        raise ValueError("the split step needs full lists (half_lists=False)")
    apart = cuda and not split if options.wall_kernel is None else options.wall_kernel
    return half, bool(split), bool(apart)
