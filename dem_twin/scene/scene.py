"""Scene files (YAML) to a validated ``Scene``: materials, walls, feeders, particles, solver.

The format is documented in config/README.md. All numbers are SI (m, kg, s, Pa) except mesh
files, which are in the entry's ``units`` (mm by default), and mass flows, in t/h as plants
quote them. Here: the scene as a whole, its solver and sensors; the file and its ``extends``
chain in ``files``, materials and liquid in ``materials``, walls in ``walls``, feeders and
particles in ``feeders``. The names other modules take from here stay importable here.
"""

import copy
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core.feeders import FeederSpec
from ..core.materials import Material, PairOverride
from ..core.options import launch_setting_errors
from ..core.sensors import GridSpec
from .feeders import TONNES_PER_HOUR, read_feeder, read_particles
from .files import bundle, merge, parse_overrides, read_scene_file, scene_dict
from .materials import (
    LiquidConfig,
    check_calibrations,
    check_cohesion,
    read_liquid,
    read_materials,
)
from .meshes import check_units
from .reader import SceneError, Section, box, each, or_inf
from .walls import WallEntry, read_walls

__all__ = [
    "TONNES_PER_HOUR",
    "LiquidConfig",
    "Microphone",
    "Scene",
    "SceneError",
    "SolverConfig",
    "WallEntry",
    "bounded_points",
    "bundle",
    "load_scene",
    "parse_overrides",
    "scene_dict",
]


@dataclass
class SolverConfig:
    contact_model: str = "hertz"
    rolling_model: str = "none"
    time_step: float | None = None
    """Time step [s]; None: derived from the stiffest contact."""
    time_step_factor: float = 0.05
    """Derived time step as a fraction of the shortest contact time."""
    characteristic_velocity: float = 5.0
    """Impact speed [m/s] the time step and the linear stiffness are sized for."""
    skin: float | None = None
    """Neighbour skin [m]; None: half the smallest radius."""
    particle_capacity: int | None = None
    sort_interval: int = 50
    rolling_damping: float = 0.3
    tangential_damping: bool = True
    """Mindlin tangential dashpot while a contact sticks (README, physics core)."""
    tangential_model: str = "mindlin"
    """mindlin (no-slip stiffness to the Coulomb cap) or mindlin_deresiewicz (partial slip)."""
    neighbour_capacity: int = 24
    capillary_model: str = "none"
    """Liquid bridge law: willett (default when a material is wet), rabinovich, toroidal."""
    split_step: bool | None = None
    """Pair entries and wall candidates in threads of their own; None (``auto``): the
    solver's choice for the device and size (``SolverOptions.split_step``)."""
    graphs: bool = True
    """Replay steps as graphs where the step allows (``SolverOptions.graphs``)."""
    step_max_registers: int | None = None
    """CUDA: registers per thread at most for the step kernels (``SolverOptions``); None
    (``auto``): the compiler's choice."""
    step_block_dim: int | None = None
    """CUDA: threads per block of the step kernels; None (``auto``): the solver's choice (64
    for a scene whose slots fill fewer blocks of 256 than the card has SMs, else 256)."""
    wall_kernel: bool | None = None
    """Wall contacts in a kernel of their own before the step kernel; None (``auto``): the
    solver's choice for the device and step (``SolverOptions.wall_kernel``)."""
    crease_angle: float = 20.0
    """[deg] Wall facets meeting at less than this are one smooth surface for contacts."""
    overlap_limit: float = 0.5
    """Overlap over radius beyond which a contact is reported as an anomaly [-]."""


@dataclass
class Scene:
    name: str
    source: Path | None
    """The scene file (None for a scene given as a dict)."""
    data: dict
    """The scene as read (for recordings)."""
    gravity: tuple
    solver: SolverConfig
    materials: list[Material]
    pair_overrides: dict[tuple[str, str], PairOverride]
    walls: list[WallEntry]
    feeders: list[FeederSpec]
    outlets: list[tuple[str, tuple, tuple]]
    particles: dict[str, np.ndarray]
    domain: tuple[tuple, tuple]
    mesh_files: list[Path] = field(default_factory=list)
    liquid: LiquidConfig = field(default_factory=LiquidConfig)
    grid: GridSpec | None = None
    """The impact-energy grid (``sensors.impact_grid``), None when the scene has none."""
    microphones: list = field(default_factory=list)
    """Virtual microphones (``sensors.microphones``)."""
    sound_gain_db: float = 0.0
    """The sound model's one free constant [dB], added to every level
    (``sensors.sound_gain_db``; calibrated by ``dem-twin sound-calibrate``)."""
    regions: list[tuple[str, tuple, tuple]] = field(default_factory=list)
    """Watched boxes (``regions``: name, lower, upper [m]) whose held mass the twin reports
    (a rock box filling)."""

    def wall(self, name: str) -> WallEntry:
        for w in self.walls:
            if w.name == name:
                return w
        raise KeyError(name)

    def fed_belt(self) -> str | None:
        """The belt the first belt-loading feeder loads (the one a belt-speed input drives
        unless told otherwise), or None."""
        return next((f.on_belt for f in self.feeders if f.on_belt), None)


def load_scene(path_or_dict, overrides: dict | None = None) -> Scene:
    """Read and validate a scene from a YAML file path or a dict.

    Args:
        path_or_dict: a scene file (paths in it are relative to its folder) or a scene dict
            (paths relative to the working directory).
        overrides: keys merged onto the scene as ``extends`` merges a variant onto its base
            (``{"solver": {"time_step_factor": 0.2}}``), validated like the rest.

    Raises:
        SceneError: naming the file, the key and what was expected.
    """
    if isinstance(path_or_dict, dict):
        data, source, base = copy.deepcopy(path_or_dict), None, Path.cwd()
        label = "<scene dict>"
    else:
        source = Path(path_or_dict)
        label, base = str(source), source.parent
        data = read_scene_file(source)
    if overrides:
        data = merge(data, copy.deepcopy(overrides))
    root = Section(data, "", label)
    name = root.string("name", "scene")
    gravity = root.vector("gravity", [0.0, 0.0, -9.81])
    materials, library = read_materials(root)
    names = [m.name for m in materials]
    solver = _solver(root.section("solver", {}), any(m.moisture > 0 for m in materials))
    check_calibrations(library, materials, solver)
    liquid = read_liquid(root.section("liquid", {}), materials)
    overrides = {}
    for item in root.sections("interactions"):
        pair = item.raw("materials")
        item.check(
            "materials",
            isinstance(pair, list) and len(pair) == 2 and all(p in names for p in pair),
            f"expected two material names from {names}, got {pair!r}",
        )
        overrides[tuple(pair)] = PairOverride(
            restitution=item.number("restitution", None, 0.0, 1.0, low_open=True),
            friction=item.number("friction", None, 0.0),
            rolling_friction=item.number("rolling_friction", None, 0.0),
            rolling_friction_length=item.number("rolling_friction_length", None, 0.0),
        )
        item.finish()
    scene_files: list[Path] = []
    walls = read_walls(root, names, base, scene_files)
    belts = {w.name for w in walls if w.kind == "belt"}
    for w in walls:
        if w.follow_belt is not None and w.follow_belt not in belts:
            raise SceneError(
                f"{label}: cylinder {w.name!r}: follow_belt {w.follow_belt!r} "
                f"is not a belt (belts: {sorted(belts)})"
            )
    feeders = each(root.sections("feeders"), lambda s: read_feeder(s, materials, belts))
    check_cohesion(library, liquid, feeders, materials)
    outlets = each(root.sections("outlets"), lambda s: box(s, with_name=True))
    regions = each(root.sections("regions"), lambda s: box(s, with_name=True))
    particles = read_particles(root, names)
    grid, microphones, gain = _grid(root.section("sensors", None))
    domain_section = root.section("domain", None)
    domain = box(domain_section) if domain_section else None
    if domain_section:
        domain_section.finish()
    root.finish()
    lengths = set(map(len, particles.values()))
    scene = Scene(
        name,
        source,
        data,
        gravity,
        solver,
        materials,
        overrides,
        walls,
        feeders,
        outlets,
        particles,
        domain or ((0, 0, 0), (0, 0, 0)),
        scene_files,
    )
    if not (len(lengths) <= 1):
        raise SceneError(f"{label}: particles: inconsistent array lengths")
    largest = max([f.sizes.largest for f in feeders], default=0.0)
    if len(particles["radius"]):
        largest = max(largest, 2.0 * float(np.max(particles["radius"])))
    check_units([w for w in walls if w.units is not None], largest, label)
    if domain is None:
        scene.domain = _default_domain(scene)
    scene.liquid = liquid
    scene.grid = grid
    scene.microphones = microphones
    scene.sound_gain_db = gain
    scene.regions = regions
    return scene


def _solver(sec: Section, wet: bool) -> SolverConfig:
    models = ("none", "willett", "rabinovich", "toroidal")
    cfg = SolverConfig(
        capillary_model=sec.string("capillary_model", "willett" if wet else "none", models),
        contact_model=sec.string("contact_model", "hertz", ("hertz", "linear")),
        rolling_model=sec.string("rolling_model", "none", ("none", "constant_torque", "epsd")),
        time_step_factor=sec.number("time_step_factor", 0.05, 0.0, 0.5, low_open=True),
        characteristic_velocity=sec.number("characteristic_velocity", 5.0, 0.0, low_open=True),
        sort_interval=sec.integer("sort_interval", 50, low=0),
        rolling_damping=sec.number("rolling_damping", 0.3, 0.0),
        tangential_damping=sec.boolean("tangential_damping", True),
        tangential_model=sec.string(
            "tangential_model", "mindlin", ("mindlin", "mindlin_deresiewicz")
        ),
        neighbour_capacity=sec.integer("neighbour_capacity", 24, low=4),
        crease_angle=sec.number("crease_angle_deg", 20.0, 0.0, 89.0, what=" [deg]"),
        overlap_limit=sec.number("overlap_limit", 0.5, 0.0, 2.0, low_open=True),
        graphs=sec.boolean("graphs", True),
    )
    step = sec.raw("time_step", "auto")
    if step != "auto":
        cfg.time_step = sec.number("time_step", low=0.0, low_open=True, what=" [s] or 'auto'")
    skin = sec.raw("skin", "auto")
    if skin != "auto":
        cfg.skin = sec.number("skin", low=0.0, low_open=True, what=" [m] or 'auto'")
    cap = sec.raw("particle_capacity", "auto")
    if cap != "auto":
        cfg.particle_capacity = sec.integer("particle_capacity", low=1)
    if sec.raw("split_step", "auto") != "auto":
        cfg.split_step = sec.boolean("split_step", False)
    if sec.raw("step_max_registers", "auto") != "auto":
        cfg.step_max_registers = sec.integer("step_max_registers")
    if sec.raw("step_block_dim", "auto") != "auto":
        cfg.step_block_dim = sec.integer("step_block_dim")
    if sec.raw("wall_kernel", "auto") != "auto":
        cfg.wall_kernel = sec.boolean("wall_kernel", False)
    for key, error in launch_setting_errors(cfg.step_max_registers, cfg.step_block_dim).items():
        raise sec.error(key, error)
    sec.finish()
    return cfg


@dataclass
class Microphone:
    name: str
    position: tuple
    """[m]"""
    room_constant: float = 0.0
    """R = S a / (1 - a) [m^2] of the enclosure the microphone is in (0: free field)."""


def _microphone(sec: Section) -> Microphone:
    mic = Microphone(sec.string("name"), sec.vector("position"))
    room = sec.section("enclosure", None)
    if room is not None:
        area = room.number("surface_area", low=0.0, low_open=True, what=" [m^2]")
        alpha = room.number("absorption", low=0.0, high=0.99, low_open=True)
        mic.room_constant = area * alpha / (1.0 - alpha)
        room.finish()
    return mic


def _grid(sec: Section | None) -> tuple[GridSpec | None, list[Microphone], float]:
    """The impact grid, the virtual microphones and the sound model's gain [dB]."""
    if sec is None:
        return None, [], 0.0
    mics = each(sec.sections("microphones"), _microphone)
    gain = sec.number("sound_gain_db", 0.0, -100.0, 100.0, what=" [dB]")
    grid_section = sec.section("impact_grid")
    lower, upper = box(grid_section)
    size = grid_section.number("cell_size", low=0.0, low_open=True, what=" [m]")
    grid_section.finish()
    threshold = or_inf(sec.number("pp_energy_threshold", None, 0.0, what=" [J]"))
    patch = sec.number("patch_size", 0.05, 0.0, low_open=True, what=" [m]")
    sec.finish()
    grid = GridSpec(lower, upper, size, threshold, patch, sound=bool(mics))
    cells = int(np.prod(grid.shape))
    sec.check("impact_grid", cells <= 50_000_000, f"{cells} cells: use larger cells")
    return grid, mics, gain


def bounded_points(scene: Scene) -> list[np.ndarray]:
    """Points [m] bounding what a scene places in space: mesh vertices, cylinder extents,
    feeder regions, outlet boxes and explicit particles (planes are unbounded)."""
    pts = [w.triangles.reshape(-1, 3) for w in scene.walls if w.triangles is not None]
    pts += [
        np.array([w.centre]) + np.array([[-1], [1]]) * (w.radius + 0.5 * w.length)
        for w in scene.walls
        if w.kind == "cylinder"
    ]
    pts += [np.array([f.lower, f.upper]) for f in scene.feeders]
    pts += [np.array([b[1], b[2]]) for b in scene.outlets]
    if len(scene.particles["position"]):
        pts.append(np.asarray(scene.particles["position"], float).reshape(-1, 3))
    return pts


def _default_domain(scene: Scene) -> tuple[tuple, tuple]:
    """Bounding box of walls, feeders and particles, grown by 10 % and at least 0.5 m."""
    pts = bounded_points(scene)
    if not pts or any(w.kind == "plane" for w in scene.walls):
        # Planes are unbounded: without an explicit domain, keep a wide one.
        return ((-1e3,) * 3, (1e3,) * 3)
    allp = np.concatenate(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    margin = np.maximum(0.1 * (hi - lo), 0.5)
    return tuple((lo - margin).tolist()), tuple((hi + margin).tolist())
