"""Heaps for the angle of repose (the seed's method 2, after Zhou et al. 1999).

``box``: particles fed at the top centre of a narrow slot (4 diameters thick: the seed's
40 mm at 10 mm) onto a central shelf 20 diameters wide and 10 high; the heap that stays on the
shelf is measured, the excess spills to the floor. ``plate``: a free heap on a round plate
30 diameters across with a rim one diameter high (the seed's calibration heaps: "on a plane
surface with no other boundary constraints"); material that rolls off falls away. The plate
heap is measured above the rim, over all azimuths. All lengths scale with the mean
particle diameter d, so size series compare geometrically similar heaps.
"""

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh
import yaml

from ..scene.reader import Section
from .fit import HeapFit, fit_heap


@dataclass
class HeapSpec:
    """What heap to build, of which material."""

    material: dict
    """Bulk material as in a scene's ``materials`` entry (may carry ``moisture``)."""
    wall: dict
    """Wall material (box, shelf, plate)."""
    size: dict
    """Diameter distribution as in a feeder's ``size``."""
    particle_wall: dict = field(default_factory=dict)
    """Particle-wall overrides (friction, rolling_friction, rolling_friction_length,
    restitution), as in a scene's ``interactions``."""
    method: str = "box"
    particles: int = 2000
    solver: dict = field(default_factory=dict)
    """Solver options merged into the scene (e.g. rolling_model)."""
    settle_time: float = 1.5
    """Simulated seconds of settling after the feed stops [s]."""
    liquid: dict = field(default_factory=dict)


def load_heap_spec(path_or_dict) -> HeapSpec:
    """Read a repose spec (YAML file or dict); unknown keys are errors naming the key."""
    if isinstance(path_or_dict, dict):
        data, label = path_or_dict, "<repose spec>"
    else:
        label = str(path_or_dict)
        data = yaml.safe_load(Path(path_or_dict).read_text())
    sec = Section(data, "", label)
    spec = HeapSpec(
        material=sec.raw("material"),
        wall=sec.raw("wall"),
        particle_wall=sec.raw("particle_wall", {}),
        size=sec.raw("size"),
        method=sec.string("method", "box", ("box", "plate")),
        particles=sec.integer("particles", 2000, low=50),
        solver=sec.raw("solver", {}),
        settle_time=sec.number("settle_time", 1.5, 0.0),
        liquid=sec.raw("liquid", {}),
    )
    sec.finish()
    return spec


def _mean_diameter(size: dict) -> float:
    if size["distribution"] == "fixed":
        return float(size["diameter"])
    if size["distribution"] == "sieve":
        return float(np.mean(size["sizes"]))
    if size["distribution"] == "normal":
        return float(size["mean"])
    return 0.5 * (float(size["min"]) + float(size["max"]))


def _shelf_mesh(path: Path, half_width: float, height: float, half_depth: float) -> None:
    """An open shelf block: top and two sides (front and back are the slot's walls)."""
    w, h, t = half_width, height, half_depth
    quads = [
        [(-w, -t, h), (w, -t, h), (w, t, h), (-w, t, h)],
        [(-w, -t, 0), (-w, t, 0), (-w, t, h), (-w, -t, h)],
        [(w, -t, 0), (w, -t, h), (w, t, h), (w, t, 0)],
    ]
    v = np.array([p for q in quads for p in q], dtype=float)
    faces = [[4 * k, 4 * k + 1, 4 * k + 2] for k in range(3)]
    faces += [[4 * k, 4 * k + 2, 4 * k + 3] for k in range(3)]
    trimesh.Trimesh(v, faces, process=False).export(path)


@dataclass
class HeapGeometry:
    base: float
    """Level the measured heap stands on [m]."""
    x_range: tuple
    """Base extent along x [m]."""
    slab: float
    """Half-thickness [m] of the slice through the apex that is measured."""


def heap_scene(spec: HeapSpec, workdir: Path) -> tuple[dict, HeapGeometry, float, float]:
    """A scene dict for the heap, its measuring geometry, and the feed and settling
    durations [s]."""
    d = _mean_diameter(spec.size)
    mat = spec.material
    mass = mat["density"] * math.pi / 6.0 * d**3
    # Heaps of different sizes are similar in time as well as space: times scale with
    # sqrt(d / g), referred to 10 mm particles.
    time_scale = math.sqrt(d / 0.01)
    fill_time = max(2.0, spec.particles / 400.0) * time_scale
    tph = spec.particles * mass / fill_time * 3.6
    walls = {"planes": [], "meshes": [], "cylinders": []}
    if spec.method == "box":
        half_t, half_l = 2.0 * d, 25.0 * d
        shelf_w, shelf_h = 10.0 * d, 10.0 * d
        for name, point, normal in (
            ("front", (0, -half_t, 0), (0, 1, 0)),
            ("back", (0, half_t, 0), (0, -1, 0)),
            ("left", (-half_l, 0, 0), (1, 0, 0)),
            ("right", (half_l, 0, 0), (-1, 0, 0)),
            ("floor", (0, 0, 0), (0, 0, 1)),
        ):
            walls["planes"].append(
                {"name": name, "point": list(point), "normal": list(normal), "material": "wall"}
            )
        shelf = workdir / "shelf.stl"
        _shelf_mesh(shelf, shelf_w, shelf_h, half_t)
        walls["meshes"].append(
            {"name": "shelf", "file": str(shelf), "units": "m", "material": "wall"}
        )
        # Large enough (5 x 2 x 7 lattice sites) to clear between insertion events.
        region = {
            "lower": [-3 * d, -half_t + 0.6 * d, 22 * d],
            "upper": [3 * d, half_t - 0.6 * d, 30 * d],
        }
        geometry = HeapGeometry(shelf_h, (-shelf_w, shelf_w), half_t)
        domain = {
            "lower": [-half_l - d, -half_t - d, -d],
            "upper": [half_l + d, half_t + d, 60 * d],
        }
    else:
        plate_r = 15.0 * d
        walls["cylinders"].append(
            {
                "name": "plate",
                "centre": [0, 0, -0.5 * d],
                "axis": [0, 0, 1],
                "radius": plate_r,
                "length": d,
                "material": "wall",
            }
        )
        # A rim one diameter high keeps the first layer on the plate (a smooth plate lets
        # the first particles roll away, so no base forms: the usual remedy in heap tests).
        walls["cylinders"].append(
            {
                "name": "rim",
                "centre": [0, 0, 0.5 * d],
                "axis": [0, 0, 1],
                "radius": plate_r,
                "length": d,
                "inside": True,
                "material": "wall",
            }
        )
        region = {"lower": [-3 * d, -3 * d, 16 * d], "upper": [3 * d, 3 * d, 24 * d]}
        geometry = HeapGeometry(d, (-plate_r, plate_r), 2.0 * d)
        domain = {"lower": [-20 * d, -20 * d, -5 * d], "upper": [20 * d, 20 * d, 50 * d]}
    solver = {
        "rolling_model": "epsd",  # type C holds a static heap (Ai et al. 2011)
        "time_step_factor": 0.05,
        "characteristic_velocity": 2.0,
        "particle_capacity": spec.particles + 200,
        **spec.solver,
    }
    scene = {
        "name": f"repose_{spec.method}",
        "materials": {"bulk": dict(mat), "wall": dict(spec.wall)},
        "interactions": [{"materials": ["bulk", "wall"], **spec.particle_wall}]
        if spec.particle_wall
        else [],
        **{k: v for k, v in walls.items() if v},
        "feeders": [
            {
                "name": "feed",
                "material": "bulk",
                "mass_flow": tph,
                "region": region,
                "velocity": [0, 0, -0.5],
                "size": spec.size,
                "stop": fill_time,
                "seed": 7,
            }
        ],
        "domain": domain,
        "solver": solver,
        "liquid": dict(spec.liquid),
    }
    return scene, geometry, fill_time, spec.settle_time * time_scale


@dataclass
class HeapResult:
    fit: HeapFit
    position: np.ndarray
    radius: np.ndarray
    geometry: HeapGeometry
    particles: int
    simulated_s: float
    wall_s: float
    method: str


def build_heap(spec: HeapSpec, workdir: Path, device: str = "cpu") -> HeapResult:
    """Feed the heap, let it settle, and fit its angle."""
    from ..twin import Twin

    workdir.mkdir(parents=True, exist_ok=True)
    scene, geometry, fill_time, settle_time = heap_scene(spec, workdir)
    twin = Twin(scene, device=device)
    start = time.perf_counter()
    twin.run(fill_time)
    settle_end = fill_time + settle_time
    while twin.time < settle_end - 0.5 * twin.dt:
        twin.run(min(0.25, settle_end - twin.time))
        d = twin.diagnostics()
        if d["particle_count"] and d["kinetic_energy"] / d["particle_count"] < 1e-9:
            break  # at rest: below a nanojoule per particle
    wall = time.perf_counter() - start
    p = twin.particles()
    pos = p["position"].copy()
    if spec.method == "plate":
        # Axisymmetric heap: fold every azimuth onto one section, x -> sign(x) * radius, so
        # the whole surface (not one slice) feeds the two flank fits.
        rho = np.hypot(pos[:, 0], pos[:, 1])
        pos[:, 0] = np.where(pos[:, 0] < 0, -rho, rho)
        pos[:, 1] = 0.0
    keep = np.abs(pos[:, 1]) < geometry.slab
    lo, hi = geometry.x_range
    keep &= (pos[:, 0] > lo) & (pos[:, 0] < hi)
    keep &= pos[:, 2] > geometry.base
    fed = twin.feeders[0]
    if fed.mass_owed > 0.05 * fed.mass_inserted:
        raise RuntimeError(f"heap feed blocked: {fed.mass_owed:.3g} kg not inserted")
    fit = fit_heap(pos[keep], p["radius"][keep], geometry.base, geometry.x_range)
    return HeapResult(
        fit,
        pos[keep],
        p["radius"][keep],
        geometry,
        len(p["radius"]),
        twin.time,
        wall,
        spec.method,
    )
