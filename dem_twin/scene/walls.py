"""The scene's walls: meshes (STL or STEP, in their file's units), belts, planes and
cylinders, each with its material and motion."""

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .meshes import STEP_SUFFIXES, STEP_TOLERANCE, UNITS, load_mesh, rectangle
from .reader import SceneError, Section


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
    thickness: float = 0.0
    """Plate thickness [m] for the sound model (meshes and belts; 0: not a radiating plate)."""
    liner_thickness: float = 0.0
    """Wear liner thickness [m] for its remaining life (meshes; 0: none declared)."""


def material_index(sec: Section, names: list[str]) -> int:
    """The index in ``names`` of the entry's ``material``."""
    return names.index(sec.string("material", choices=tuple(names)))


def _motion(sec: Section, entry: WallEntry) -> None:
    motion = sec.section("motion", None)
    if motion is None:
        return
    entry.velocity = motion.vector("velocity", [0, 0, 0])
    entry.angular_velocity = motion.vector("angular_velocity", [0, 0, 0])
    entry.origin = motion.vector("origin", [0, 0, 0])
    motion.finish()


def _thickness(sec: Section) -> float:
    return sec.number("thickness", 0.0, low=0.0, high=0.5, what=" [m]")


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


def read_walls(root: Section, names: list[str], base: Path, files: list[Path]) -> list[WallEntry]:
    """Every wall of the scene (``meshes``, ``belts``, ``planes``, ``cylinders``), names unique;
    mesh files are read relative to ``base`` and appended to ``files``."""
    walls: list[WallEntry] = []
    for sec in root.sections("meshes"):
        e = WallEntry(sec.string("name"), "mesh", material_index(sec, names), key=sec.path)
        e.triangles, e.repairs, e.units = _mesh_triangles(sec, base, files)
        e.thickness = _thickness(sec)
        e.liner_thickness = sec.number("liner_thickness", 0.0, low=0.0, high=0.5, what=" [m]")
        _motion(sec, e)
        walls.append(e)
        sec.finish()
    for sec in root.sections("belts"):
        e = WallEntry(sec.string("name"), "belt", material_index(sec, names), key=sec.path)
        e.belt_direction = sec.vector("direction", unit=True)
        e.belt_speed = sec.number("speed", 0.0, what=" [m/s]")
        e.thickness = _thickness(sec)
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
        e = WallEntry(sec.string("name"), "plane", material_index(sec, names))
        e.point = sec.vector("point")
        e.normal = sec.vector("normal", unit=True)
        walls.append(e)
        sec.finish()
    for sec in root.sections("cylinders"):
        e = WallEntry(sec.string("name"), "cylinder", material_index(sec, names))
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
