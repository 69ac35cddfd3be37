"""Scene files (YAML) to a validated ``Scene``: materials, walls, feeders, particles, solver.

The format is documented in config/README.md. All numbers are SI (m, kg, s, Pa) except mesh
files, which are in the entry's ``units`` (mm by default), and mass flows, in t/h as plants
quote them.
"""

import copy
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from ..core.distributions import SizeDistribution
from ..core.feeders import FeederSpec
from ..core.materials import Material, PairOverride
from ..core.sensors import GridSpec
from ..resources import shipped_config
from .meshes import STEP_SUFFIXES, STEP_TOLERANCE, UNITS, check_units, load_mesh, rectangle
from .reader import SceneError, Section, _yaml11_float, each

TONNES_PER_HOUR = 1000.0 / 3600.0
"""kg/s per t/h."""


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
    neighbour_capacity: int = 24
    capillary_model: str = "none"
    """Liquid bridge law: willett (default when a material is wet), rabinovich, toroidal."""
    split_step: bool | None = None
    """Pair entries and wall candidates in threads of their own; None (``auto``): the
    solver's choice for the device and size (``SolverOptions.split_step``)."""
    crease_angle: float = 20.0
    """[deg] Wall facets meeting at less than this are one smooth surface for contacts."""
    overlap_limit: float = 0.5
    """Overlap over radius beyond which a contact is reported as an anomaly [-]."""


@dataclass
class LiquidConfig:
    surface_tension: float = 0.0728
    """[N/m], water at 20 C."""
    contact_angle: float = 0.0
    """[rad]"""
    density: float = 1000.0
    """[kg/m^3]"""
    max_moisture: float = 0.0
    """Largest moisture [wt %] the run may be set to (sizes the bridge reach)."""


@dataclass
class WallEntry:
    name: str
    kind: str
    """"mesh", "belt", "plane" or "cylinder"."""
    material: int
    triangles: np.ndarray | None = None
    """[T, 3, 3] [m] for meshes and belts."""
    belt_direction: tuple = (0.0, 0.0, 0.0)
    belt_speed: float = 0.0
    """[m/s]"""
    velocity: tuple = (0.0, 0.0, 0.0)
    """[m/s]"""
    angular_velocity: tuple = (0.0, 0.0, 0.0)
    """[rad/s]"""
    origin: tuple = (0.0, 0.0, 0.0)
    """[m]"""
    point: tuple = (0.0, 0.0, 0.0)
    normal: tuple = (0.0, 0.0, 1.0)
    centre: tuple = (0.0, 0.0, 0.0)
    axis: tuple = (1.0, 0.0, 0.0)
    radius: float = 0.0
    length: float = 0.0
    inside: bool = False
    follow_belt: str | None = None
    """Cylinder whose surface speed follows this belt's speed (a head pulley)."""
    repairs: list[str] = field(default_factory=list)
    key: str = ""
    """Where the scene file defines it (``meshes[0]``), for messages."""
    units: str | None = None
    """Units its mesh file was read in (None: not from a file)."""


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
    acoustic_efficiency: float = 0.0
    """Fraction of impact power radiated as sound [-] (``sensors.acoustic_efficiency``)."""

    def wall(self, name: str) -> WallEntry:
        for w in self.walls:
            if w.name == name:
                return w
        raise KeyError(name)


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
        data = _read_with_bases(source, [])
    if overrides:
        data = _merge(data, copy.deepcopy(overrides))
    root = Section(data, "", label)
    name = root.string("name", "scene")
    gravity = root.vector("gravity", [0.0, 0.0, -9.81])
    materials = _materials(root)
    names = [m.name for m in materials]
    solver = _solver(root.section("solver", {}), any(m.moisture > 0 for m in materials))
    liquid = _liquid(root.section("liquid", {}), materials)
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
    walls = _walls(root, names, base, scene_files)
    belts = {w.name for w in walls if w.kind == "belt"}
    for w in walls:
        if w.follow_belt is not None and w.follow_belt not in belts:
            raise SceneError(
                f"{label}: cylinder {w.name!r}: follow_belt {w.follow_belt!r} "
                f"is not a belt (belts: {sorted(belts)})"
            )
    feeders = each(root.sections("feeders"), lambda s: _feeder(s, materials, belts))
    outlets = each(root.sections("outlets"), lambda s: _box(s, with_name=True))
    particles = _particles(root, names)
    grid, microphones, efficiency = _grid(root.section("sensors", None))
    domain_section = root.section("domain", None)
    domain = _box(domain_section) if domain_section else None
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
    scene.acoustic_efficiency = efficiency
    return scene


def _read_yaml(source: Path) -> dict:
    try:
        data = yaml.safe_load(source.read_text())
    except FileNotFoundError:
        raise SceneError(f"{source}: scene file not found") from None
    except yaml.YAMLError as exc:
        raise SceneError(f"{source}: not valid YAML ({exc})") from None
    if not isinstance(data, dict):
        raise SceneError(f"{source}: expected a mapping of scene keys, got {type(data).__name__}")
    return data


def _read_with_bases(source: Path, chain: list[Path]) -> dict:
    """A scene file merged onto the file it ``extends`` (a design variant: mappings merge key
    by key, anything else, lists included, replaces the base's value). Mesh and belt ``file``
    paths of a base are made relative to the variant's folder."""
    data = _read_yaml(source)
    parent = data.pop("extends", None)
    if parent is None:
        return data
    if not isinstance(parent, str):
        raise SceneError(f"{source}: extends: expected a scene file name, got {parent!r}")
    path = (source.parent / parent).resolve()
    if path in chain or path == source.resolve():
        raise SceneError(f"{source}: extends: {parent} extends itself")
    merged = _read_with_bases(path, chain + [source.resolve()])
    for key in ("meshes", "belts"):
        for entry in merged.get(key) or []:
            if isinstance(entry, dict) and isinstance(entry.get("file"), str):
                entry["file"] = str(
                    Path(os.path.relpath(path.parent / entry["file"], source.parent))
                )
    return _merge(merged, data)


def scene_dict(source: Path) -> dict:
    """A scene file as a dict (its ``extends`` chain merged) whose mesh and belt files are
    absolute paths, so that ``load_scene`` reads it from any folder."""
    source = Path(source)
    data = _read_with_bases(source, [])
    for key in ("meshes", "belts"):
        for entry in data.get(key) or []:
            if isinstance(entry, dict) and isinstance(entry.get("file"), str):
                entry["file"] = str((source.parent / entry["file"]).resolve())
    return data


def bundle(source: Path) -> dict[str, bytes]:
    """A scene file as self-contained files (for a recording): ``scene.yaml`` (its
    ``extends`` chain merged, mesh and belt files pointing to ``meshes/``) and each mesh."""
    source = Path(source)
    data = _read_with_bases(source, [])
    files: dict[str, bytes] = {}
    for key in ("meshes", "belts"):
        for entry in data.get(key) or []:
            if isinstance(entry, dict) and isinstance(entry.get("file"), str):
                mesh = (source.parent / entry["file"]).resolve()
                name = f"meshes/{mesh.name}"
                files[name] = mesh.read_bytes()
                entry["file"] = name
    files["scene.yaml"] = yaml.safe_dump(data, sort_keys=False).encode()
    return files


def _merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def _materials(root: Section) -> list[Material]:
    sec = root.section("materials")
    out = []
    for name in sec.data:
        m = sec.section(name)
        if m.has("library"):
            m = Section(_library_entry(m), m.path, m.source)
        try:
            out.append(
                Material(
                    name=name,
                    density=m.number("density", low=0.0, low_open=True, what=" [kg/m^3]"),
                    youngs_modulus=m.number(
                        "youngs_modulus", low=0.0, low_open=True, what=" [Pa]"
                    ),
                    poisson_ratio=m.number("poisson_ratio", low=0.0, high=0.499),
                    restitution=m.number("restitution", low=0.0, high=1.0, low_open=True),
                    friction=m.number("friction", low=0.0),
                    rolling_friction=m.number("rolling_friction", 0.0, low=0.0),
                    rolling_friction_length=m.number(
                        "rolling_friction_length", 0.0, low=0.0, what=" [m]"
                    ),
                    moisture=m.number("moisture", 0.0, low=0.0, high=100.0, what=" [wt %]"),
                    hardness=m.number("hardness", 0.0, low=0.0, what=" [Pa]"),
                    archard_coefficient=m.number("archard_coefficient", 0.0, low=0.0),
                    finnie_coefficient=m.number("finnie_coefficient", 0.0, low=0.0),
                )
            )
        except SceneError:
            raise
        except ValueError as exc:
            raise sec.error(name, str(exc)) from None
        m.finish()
    sec.check("", bool(out), "at least one material is required")
    return out


def _liquid(sec: Section, materials: list[Material]) -> LiquidConfig:
    wettest = max(m.moisture for m in materials)
    cfg = LiquidConfig(
        surface_tension=sec.number("surface_tension", 0.0728, 0.0, what=" [N/m]"),
        contact_angle=math.radians(sec.number("contact_angle_deg", 0.0, 0.0, 90.0)),
        density=sec.number("density", 1000.0, 0.0, low_open=True, what=" [kg/m^3]"),
        max_moisture=sec.number("max_moisture", wettest, 0.0, 99.0, what=" [wt %]"),
    )
    sec.finish()
    for m in materials:
        if m.moisture > cfg.max_moisture:
            raise SceneError(
                f"{sec.source}: materials.{m.name}.moisture: {m.moisture:g} wt % is above "
                f"liquid.max_moisture, {cfg.max_moisture:g} wt % (the wettest feed the scene "
                "is sized for): lower it, or raise liquid.max_moisture"
            )
    return cfg


LIBRARY_KEYS = (
    "density",
    "youngs_modulus",
    "poisson_ratio",
    "restitution",
    "friction",
    "rolling_friction",
    "rolling_friction_length",
    "moisture",
)


def _library_entry(m: Section) -> dict:
    """A material taken from config/materials.yaml (``library: NAME``), with any of its
    properties overridden by the other keys of the entry."""
    name = m.string("library")
    path = shipped_config("materials.yaml")
    entries = yaml.safe_load(path.read_text())["materials"]
    m.check("library", name in entries, f"expected a material of {path}: {sorted(entries)}")
    merged = {k: v for k, v in entries[name].items() if k in LIBRARY_KEYS}
    merged.update({k: v for k, v in m.data.items() if k != "library"})
    return merged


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
        neighbour_capacity=sec.integer("neighbour_capacity", 24, low=4),
        crease_angle=sec.number("crease_angle_deg", 20.0, 0.0, 89.0, what=" [deg]"),
        overlap_limit=sec.number("overlap_limit", 0.5, 0.0, 2.0, low_open=True),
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
    sec.finish()
    return cfg


def _material(sec: Section, names: list[str]) -> int:
    return names.index(sec.string("material", choices=tuple(names)))


def _motion(sec: Section, entry: WallEntry) -> None:
    motion = sec.section("motion", None)
    if motion is None:
        return
    entry.velocity = motion.vector("velocity", [0, 0, 0])
    entry.angular_velocity = motion.vector("angular_velocity", [0, 0, 0])
    entry.origin = motion.vector("origin", [0, 0, 0])
    motion.finish()


def _mesh_triangles(sec: Section, base: Path, files: list[Path]) -> tuple[np.ndarray, list]:
    name = sec.string("file")
    path = base / name
    files.append(path)
    step = path.suffix.lower() in STEP_SUFFIXES
    units = None if step and not sec.has("units") else sec.string("units", "mm", tuple(UNITS))
    tolerance = STEP_TOLERANCE
    if step:
        tolerance = sec.number("tolerance", STEP_TOLERANCE, 1e-5, 0.005, what=" [m]")
    if not path.is_file():
        raise sec.error("file", f"mesh file not found: {path.resolve()}")
    try:
        mesh = load_mesh(
            path,
            units,
            sec.vector("translate", [0, 0, 0]),
            sec.vector("rotate_deg", [0, 0, 0]),
            tolerance,
        )
    except SceneError as exc:
        raise sec.error("units" if "units" in str(exc) else "file", str(exc)) from None
    return mesh.triangles, mesh.repairs, mesh.units


def _walls(root: Section, names: list[str], base: Path, files: list[Path]) -> list[WallEntry]:
    walls: list[WallEntry] = []
    for sec in root.sections("meshes"):
        e = WallEntry(sec.string("name"), "mesh", _material(sec, names), key=sec.path)
        e.triangles, e.repairs, e.units = _mesh_triangles(sec, base, files)
        _motion(sec, e)
        walls.append(e)
        sec.finish()
    for sec in root.sections("belts"):
        e = WallEntry(sec.string("name"), "belt", _material(sec, names), key=sec.path)
        e.belt_direction = sec.vector("direction", unit=True)
        e.belt_speed = sec.number("speed", 0.0, what=" [m/s]")
        if sec.has("file"):
            e.triangles, e.repairs, e.units = _mesh_triangles(sec, base, files)
        else:
            e.triangles = rectangle(
                sec.vector("centre"),
                e.belt_direction,
                sec.vector("width_axis", [0, 1, 0]),
                sec.number("length", low=0.0, low_open=True),
                sec.number("width", low=0.0, low_open=True),
            )
        walls.append(e)
        sec.finish()
    for sec in root.sections("planes"):
        e = WallEntry(sec.string("name"), "plane", _material(sec, names))
        e.point = sec.vector("point")
        e.normal = sec.vector("normal", unit=True)
        walls.append(e)
        sec.finish()
    for sec in root.sections("cylinders"):
        e = WallEntry(sec.string("name"), "cylinder", _material(sec, names))
        e.centre = sec.vector("centre")
        e.axis = sec.vector("axis", unit=True)
        e.radius = sec.number("radius", low=0.0, low_open=True, what=" [m]")
        e.length = sec.number("length", low=0.0, low_open=True, what=" [m]")
        e.inside = sec.boolean("inside", False)
        e.origin = e.centre
        if sec.has("follow_belt"):
            e.follow_belt = sec.string("follow_belt")
        else:
            rpm = sec.number("rpm", 0.0, what=" [rev/min]")
            e.angular_velocity = tuple(a * rpm * 2 * math.pi / 60 for a in e.axis)
        walls.append(e)
        sec.finish()
    seen = set()
    for w in walls:
        if w.name in seen:
            raise SceneError(f"{root.source}: wall name {w.name!r} is used twice")
        seen.add(w.name)
    return walls


def _sizes(sec: Section) -> SizeDistribution:
    kind = sec.string("distribution", choices=("fixed", "uniform", "normal", "sieve"))
    pos = dict(low=0.0, low_open=True, what=" [m]")
    try:
        if kind == "fixed":
            return SizeDistribution("fixed", mean=sec.number("diameter", **pos))
        if kind == "uniform":
            return SizeDistribution(
                "uniform", minimum=sec.number("min", **pos), maximum=sec.number("max", **pos)
            )
        if kind == "normal":
            return SizeDistribution(
                "normal",
                mean=sec.number("mean", **pos),
                std=sec.number("std", low=0.0),
                minimum=sec.number("min", **pos),
                maximum=sec.number("max", **pos),
            )
        sizes, passing = sec.raw("sizes"), sec.raw("passing")
        sec.check(
            "sizes",
            isinstance(sizes, list) and isinstance(passing, list),
            "sizes [m] and passing [0..1] must be lists",
        )
        return SizeDistribution("sieve", sizes=tuple(sizes), passing=tuple(passing))
    except (ValueError, TypeError) as exc:
        raise sec.error("distribution", str(exc)) from None


def _feeder(sec: Section, materials: list[Material], belts: set[str]) -> FeederSpec:
    region = sec.section("region")
    lower, upper = _box(region)
    region.finish()
    on_belt = sec.raw("on_belt", None)
    if on_belt is not None:
        sec.check("on_belt", on_belt in belts, f"expected a belt name from {sorted(belts)}")
    size = sec.section("size")
    sizes = _sizes(size)
    size.finish()
    material = _material(sec, [m.name for m in materials])
    return FeederSpec(
        name=sec.string("name"),
        material=material,
        mass_flow=sec.number("mass_flow", low=0.0, what=" [t/h]") * TONNES_PER_HOUR,
        lower=lower,
        upper=upper,
        velocity=sec.vector("velocity", [0, 0, 0]),
        sizes=sizes,
        density=materials[material].density,
        start=sec.number("start", 0.0, low=0.0),
        stop=_or_inf(sec.number("stop", None, low=0.0)),
        seed=sec.integer("seed", 0, low=0),
        on_belt=on_belt,
    )


@dataclass
class Microphone:
    name: str
    position: tuple
    """[m]"""


def _grid(sec: Section | None) -> tuple[GridSpec | None, list[Microphone], float]:
    """The impact grid, the virtual microphones and the acoustic efficiency."""
    if sec is None:
        return None, [], 0.0
    mics = each(
        sec.sections("microphones"), lambda m: Microphone(m.string("name"), m.vector("position"))
    )
    efficiency = sec.number("acoustic_efficiency", 1e-5, 0.0, 1.0, low_open=True)
    box = sec.section("impact_grid")
    lower, upper = _box(box)
    size = box.number("cell_size", low=0.0, low_open=True, what=" [m]")
    box.finish()
    threshold = _or_inf(sec.number("pp_energy_threshold", None, 0.0, what=" [J]"))
    patch = sec.number("patch_size", 0.05, 0.0, low_open=True, what=" [m]")
    sec.finish()
    grid = GridSpec(lower, upper, size, threshold, patch)
    cells = int(np.prod(grid.shape))
    sec.check("impact_grid", cells <= 50_000_000, f"{cells} cells: use larger cells")
    return grid, mics, efficiency


def _or_inf(value: float | None) -> float:
    return math.inf if value is None else value


def _box(sec: Section, with_name: bool = False):
    lower, upper = sec.vector("lower"), sec.vector("upper")
    sec.check(
        "upper",
        all(u > lo for u, lo in zip(upper, lower, strict=True)),
        f"every component must exceed lower {list(lower)}",
    )
    return (sec.string("name"), lower, upper) if with_name else (lower, upper)


def _particles(root: Section, names: list[str]) -> dict[str, np.ndarray]:
    rows = root.sections("particles")
    out = {k: [] for k in ("position", "velocity", "angular_velocity", "radius", "material")}
    for sec in rows:
        out["position"].append(sec.vector("position"))
        out["velocity"].append(sec.vector("velocity", [0, 0, 0]))
        out["angular_velocity"].append(sec.vector("angular_velocity", [0, 0, 0]))
        out["radius"].append(sec.number("radius", low=0.0, low_open=True, what=" [m]"))
        out["material"].append(_material(sec, names))
        sec.finish()
    return {
        "position": np.array(out["position"], float).reshape(-1, 3),
        "velocity": np.array(out["velocity"], float).reshape(-1, 3),
        "angular_velocity": np.array(out["angular_velocity"], float).reshape(-1, 3),
        "radius": np.array(out["radius"], float),
        "material": np.array(out["material"], np.int64),
    }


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


def parse_overrides(items: list[str]) -> dict:
    """``KEY.PATH=VALUE`` strings (VALUE read as YAML) as a nested overrides dict for
    ``load_scene``: ``["solver.time_step_factor=0.2"]`` -> ``{"solver": {...: 0.2}}``."""
    out: dict = {}
    for item in items:
        key, sep, value = item.partition("=")
        path = key.strip().split(".")
        if not sep or not all(path):
            raise SceneError(f"--set {item!r}: expected KEY.PATH=VALUE")
        node = out
        for part in path[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise SceneError(f"--set {item!r}: {part} is set to a value already")
        try:
            node[path[-1]] = _yaml11_float(yaml.safe_load(value))
        except yaml.YAMLError as exc:
            raise SceneError(f"--set {item!r}: value is not valid YAML ({exc})") from None
    return out
