"""STL, OBJ, PLY (and other trimesh formats) and STEP to wall triangles in metres.

Mesh exports carry no units: each mesh entry of a scene says ``units`` (mm by default, the CAD
convention). A STEP file (``.step``/``.stp``) carries its own length unit, read from the file
(a ``units`` given for it must agree), and is tessellated on loading by OpenCASCADE (trimesh's
STEP loader, through cascadio) to a chord error of at most ``tolerance`` [m] (1 mm by default)
and facets at most 0.1 rad apart on curves. Open shells are fine (walls need no inside).
Repairs, each reported: degenerate (zero-area) triangles are dropped and duplicate faces
merged. Refused with an error naming the file: a missing or unreadable file, no triangles,
non-finite vertices.
"""

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh

from .reader import SceneError

UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "in": 0.0254, "ft": 0.3048}
STEP_SUFFIXES = (".step", ".stp")
STEP_TOLERANCE = 1e-3
"""Default chord error of a STEP file's tessellation [m]."""
STEP_ANGULAR_TOLERANCE = 0.1
"""Largest angle between adjacent facets on a curve [rad] (below the wall features' crease
angle, so a tessellated curve stays one surface feature)."""
_STEP_SI = {"MILLI": "mm", "CENTI": "cm", "$": "m"}
_STEP_NAMED = {"INCH": "in", "FOOT": "ft", "MILLIMETRE": "mm", "METRE": "m"}


def step_units(path: Path) -> str:
    """The length unit a STEP file declares (a key of ``UNITS``), from its unit entities."""
    text = path.read_bytes()[:2_000_000].decode("latin-1").upper()
    named = re.search(r"CONVERSION_BASED_UNIT\s*\(\s*'([A-Z]+)'", text)
    if named and "LENGTH_UNIT" in text and named.group(1) in _STEP_NAMED:
        return _STEP_NAMED[named.group(1)]
    for m in re.finditer(r"SI_UNIT\s*\(\s*(\.[A-Z]+\.|\$)\s*,\s*\.METRE\.\s*\)", text):
        prefix = m.group(1).strip(".")
        if prefix in _STEP_SI:
            return _STEP_SI[prefix]
        raise SceneError(f"{path}: STEP length unit {prefix} METRE is not supported")
    raise SceneError(f"{path}: no length unit found in the STEP file")


@dataclass
class LoadedMesh:
    triangles: np.ndarray
    """Triangle vertices [m], shape [T, 3, 3]."""
    repairs: list[str] = field(default_factory=list)
    """What was repaired, for the log."""
    units: str = "m"
    """The file's length unit (a STEP file's own)."""


def rotation_matrix(rpy_deg: tuple) -> np.ndarray:
    """Rotation from roll, pitch, yaw [deg] about fixed x, y, z (REP 103 order)."""
    r, p, y = np.radians(rpy_deg)
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def load_mesh(
    path: Path,
    units: str | None,
    translate=(0, 0, 0),
    rotate_deg=(0, 0, 0),
    tolerance: float = STEP_TOLERANCE,
) -> LoadedMesh:
    """Load a mesh file, convert to metres, then rotate and translate it [m]. ``units``: the
    file's length unit (None for a STEP file: its own); ``tolerance``: a STEP file's chord
    error [m]."""
    if not path.is_file():
        raise SceneError(f"{path}: mesh file not found")
    step = path.suffix.lower() in STEP_SUFFIXES
    scale = 1.0  # trimesh's STEP loader gives metres
    if step:
        declared = step_units(path)
        if units is not None and units != declared:
            raise SceneError(f"{path}: units {units!r} given, but the STEP file is in {declared}")
        extra = {"tol_linear": tolerance * 1e3, "tol_angular": STEP_ANGULAR_TOLERANCE}
    else:
        if units is None:
            raise SceneError(f"{path}: units missing")
        scale, extra = UNITS[units], {}
    try:
        mesh = trimesh.load_mesh(path, process=False, **extra)
    except Exception as exc:  # trimesh raises many types for corrupt files
        raise SceneError(f"{path}: cannot read mesh ({type(exc).__name__}: {exc})") from exc
    if isinstance(mesh, trimesh.Scene):
        geometries = list(mesh.geometry.values())
        if not geometries:
            raise SceneError(f"{path}: file holds no triangles")
        mesh = trimesh.util.concatenate(geometries)
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    faces = np.asarray(mesh.faces, dtype=np.int64)
    if len(faces) == 0:
        raise SceneError(f"{path}: file holds no triangles")
    tris = vertices[faces]
    bad = ~np.all(np.isfinite(tris), axis=(1, 2))
    if bad.any():
        raise SceneError(
            f"{path}: {bad.sum()} triangle(s) have non-finite vertices "
            f"(first: face {np.argmax(bad)})"
        )
    loaded = _finish(tris * scale, path, translate, rotate_deg)
    loaded.units = declared if step else units
    return loaded


def _finish(tris: np.ndarray, path, translate, rotate_deg) -> LoadedMesh:
    repairs = []
    area = 0.5 * np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1)
    scale = max(float(np.ptp(tris.reshape(-1, 3), axis=0).max()), 1e-12)
    degenerate = area <= 1e-12 * scale * scale
    if degenerate.any():
        repairs.append(f"{path}: dropped {degenerate.sum()} zero-area triangle(s)")
        tris = tris[~degenerate]
    if len(tris) == 0:
        raise SceneError(f"{path}: every triangle has zero area")
    # Same three vertices in any order is the same triangle.
    key = np.round(tris / (1e-9 * scale)).astype(np.int64)
    order = np.lexsort((key[..., 2], key[..., 1], key[..., 0]), axis=1)
    key = np.take_along_axis(key, order[..., None], axis=1).reshape(len(tris), 9)
    _, unique = np.unique(key, axis=0, return_index=True)
    if len(unique) < len(tris):
        repairs.append(f"{path}: merged {len(tris) - len(unique)} duplicate triangle(s)")
        tris = tris[np.sort(unique)]
    rot = rotation_matrix(rotate_deg)
    tris = tris @ rot.T + np.asarray(translate, dtype=np.float64)
    return LoadedMesh(tris, repairs)


PLANT_EXTENT = 500.0
"""Largest mesh extent [m] a transfer point's scene plausibly has."""


def check_units(walls, largest: float, label: str) -> None:
    """Refuse a mesh whose size is implausible in its declared units: smaller across than
    ``largest`` (the largest particle's diameter [m]), or larger than a plant
    (``PLANT_EXTENT``), saying how large it reads in its units and in the units that would
    make it plausible. ``walls``: entries with ``name``, ``key`` (where the scene defines
    them), ``units`` and ``triangles`` [m]."""
    for w in walls:
        extent = float(np.ptp(w.triangles.reshape(-1, 3), axis=0).max())
        small = extent < largest
        if not (small or extent > PLANT_EXTENT):
            continue
        raw = extent / UNITS[w.units]  # the file's own numbers
        plausible = [u for u, f in UNITS.items() if max(largest, 1e-9) <= raw * f <= PLANT_EXTENT]
        other = (
            f"; in {plausible[0]} it would be {raw * UNITS[plausible[0]]:.4g} m"
            if (plausible)
            else ""
        )
        why = (
            f"smaller than the largest particle ({largest:.4g} m)"
            if small
            else f"larger than a plant ({PLANT_EXTENT:g} m)"
        )
        raise SceneError(
            f"{label}: {w.key}.units: {w.name!r} read in {w.units} is {extent:.4g} m across, "
            f"{why}{other}: check the file's units"
        )


def rectangle(centre, length_axis, width_axis, length: float, width: float) -> np.ndarray:
    """Two triangles of a rectangle [m] (a flat belt strip or a plate)."""
    c = np.asarray(centre, float)
    u = np.asarray(length_axis, float)
    u = u / np.linalg.norm(u)
    v = np.asarray(width_axis, float)
    v = v - u * np.dot(u, v)
    v = v / np.linalg.norm(v)
    a, b = 0.5 * length * u, 0.5 * width * v
    p = [c - a - b, c + a - b, c + a + b, c - a + b]
    return np.array([[p[0], p[1], p[2]], [p[0], p[2], p[3]]])
