"""``dem-twin calibrate belt-speed SCENE --strip FILE``: the belt speed whose stream strikes
the measured wear strip (seed 8.4.1).

The seed set the 633 chute's trajectory from the wear on its deflector plate, since the belt
drives ran off their rating: the strip's centre was put into the model and the belt speed
varied until the stream struck it. Here the strip is a mesh of the worn band (``--strip``) or
the patches of one wall inside a box (``--region WALL X0 Y0 Z0 X1 Y1 Z1``). Each run at a
trial speed warms up (``--warmup`` s) and then measures the stream's impact zone on the
strip's wall over ``--windows`` windows of ``--span`` / ``--windows`` s: the impact-energy
weighted centroid of the wall's patches whose impact energy per area is at least ``--zone``
of the wall's peak. The miss is that centroid's offset from the strip's centre line, across
the strip in the wall's plane (signed; its standard error from the windows' scatter), and the
offset along the strip is reported too. The search is a secant on the signed miss, starting
from the scene's speed and ``--step`` faster, until the miss is within ``--tolerance`` or
``--max-runs`` runs are spent. It reports the speed, the miss and the sensitivity (mm of miss
per 0.1 m/s, with its standard error: a line through the runs within 0.5 m/s of the answer,
weighted by their misses' errors).

``--bag BAG``: a recording of the plant's inputs (as the plant sends them, or the twin's own
recording beside the plant). Its bundled scene is used (unless SCENE is given), moisture and
feed rate are held at their means over the recording (``--inputs``), and the belt speed
sensor's mean is set against the speed the wear gives (``sensor_over_wear``): a plant checks
its belt speed sensor against its wear.
"""

import argparse
import json
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from ..helptext import first_paragraph


@dataclass
class Strip:
    """A worn band on a wall: centre line through ``centre`` along ``along``."""

    centre: np.ndarray
    normal: np.ndarray
    along: np.ndarray
    across: np.ndarray
    """In the wall's plane, normal to ``along``: the direction the miss is measured in."""
    half_width: float
    """Half the band's extent across [m]."""


def strip_from_points(points, weights, normals) -> Strip:
    """The band through weighted surface points [m] with unit normals (their mean sets the
    wall's plane; the band's long axis is the points' principal direction in it)."""
    points, weights = np.asarray(points, float), np.asarray(weights, float)
    if len(points) < 2 or weights.sum() <= 0:
        raise ValueError("a wear strip needs at least two surface points")
    centre = weights @ points / weights.sum()
    ref = normals[0]
    signs = np.where(np.asarray(normals) @ ref < 0, -1.0, 1.0)  # sheets are two-sided
    normal = (weights * signs) @ np.asarray(normals)
    normal /= np.linalg.norm(normal)
    offsets = points - centre
    offsets -= np.outer(offsets @ normal, normal)
    _, _, axes = np.linalg.svd(offsets * np.sqrt(weights)[:, None], full_matrices=False)
    along = axes[0] - (axes[0] @ normal) * normal
    along /= np.linalg.norm(along)
    across = np.cross(normal, along)
    return Strip(centre, normal, along, across, float(np.max(np.abs(offsets @ across))))


def strip_from_mesh(path: Path, scale: float) -> Strip:
    """The band of a mesh file (its faces, area-weighted; ``scale`` to metres)."""
    try:
        mesh = trimesh.load(path, force="mesh")
    except Exception as exc:  # trimesh raises many kinds on a malformed file
        raise ValueError(f"{path}: not a readable mesh ({exc})") from exc
    if len(mesh.faces) == 0:
        raise ValueError(f"{path}: the strip mesh has no faces")
    return strip_from_points(mesh.triangles_center * scale, mesh.area_faces, mesh.face_normals)


def strip_from_region(meta: dict, wall: int, lower, upper) -> Strip:
    """The band of the patches of wall ``wall`` whose centres lie in the box [m]."""
    c = meta["centre"]
    inside = (meta["wall"] == wall) & np.all((c >= lower) & (c <= upper), axis=1)
    if inside.sum() < 2:
        raise ValueError(f"the region holds {int(inside.sum())} patches of the wall: need 2")
    return strip_from_points(c[inside], meta["area"][inside], meta["normal"][inside])


def nearest_wall(meta: dict, strip: Strip) -> int:
    """The wall whose patch lies nearest the strip's centre."""
    return int(meta["wall"][np.argmin(np.linalg.norm(meta["centre"] - strip.centre, axis=1))])


def impact_zone(meta: dict, energy: np.ndarray, wall: int, zone: float):
    """Energy-weighted centroid [m] of the wall's patches at or above ``zone`` of its peak
    impact energy per area, or None where the wall was not struck."""
    mine = meta["wall"] == wall
    density = np.where(mine, energy / np.maximum(meta["area"], 1e-12), 0.0)
    if density.max() <= 0:
        return None
    hot = density >= zone * density.max()
    return energy[hot] @ meta["centre"][hot] / energy[hot].sum()


@dataclass
class Setup:
    scene: Path
    belt: str | None
    strip_mesh: tuple | None
    """(path, scale) of a strip mesh, or None."""
    region: tuple | None
    """(wall name, lower, upper) of a strip region, or None."""
    warmup: float
    span: float
    windows: int
    zone: float
    device: str
    moisture: float | None = None
    feed_rate: float | None = None


def _twin(setup: Setup, speed: float):
    """A twin of the scene with the belt at ``speed`` and the held inputs, and its patches."""
    from ..twin import Twin

    twin = Twin(setup.scene, device=setup.device)
    belt = setup.belt or twin.scene.fed_belt()
    twin.set_belt_speed(speed, belt)
    if setup.moisture is not None:
        twin.set_moisture(setup.moisture)
    if setup.feed_rate is not None:
        twin.set_feed_rate(setup.feed_rate)
    return twin, twin.patch_meta()


def _windows(setup: Setup, twin, meta: dict) -> list[np.ndarray]:
    """Warm up, then the patch impact energies [J] of each measuring window."""
    twin.run(setup.warmup)
    twin.sensor_window()  # the warm-up's impacts are not measured
    energies = []
    for _ in range(setup.windows):
        twin.run(setup.span / setup.windows)
        energies.append(twin.sensor_window()["window"]["patch_impact_energy"][: len(meta["area"])])
    return energies


def _anomalies(twin) -> int:
    """The run's anomalous events (lost mass, dropped wall contacts, list overflows, deep
    overlaps, implausible impacts, non-finite states): 0 for a sound run."""
    from ..health import event_count

    return event_count(twin.diagnostics()["anomalies"])


def run_at(setup: Setup, speed: float) -> dict:
    """One run at belt speed ``speed``: the impact zone per window and the miss."""
    twin, meta = _twin(setup, speed)
    strip, wall = _strip_and_wall(setup, twin, meta)
    across, along = [], []
    for energy in _windows(setup, twin, meta):
        centre = impact_zone(meta, energy, wall, setup.zone)
        if centre is not None:
            across.append(float((centre - strip.centre) @ strip.across))
            along.append(float((centre - strip.centre) @ strip.along))
    if not across:
        raise RuntimeError(
            f"at {speed:.3f} m/s the stream never struck wall {twin.scene.walls[wall].name}"
        )
    error = float(np.std(across, ddof=1) / math.sqrt(len(across))) if len(across) > 1 else 0.0
    return {
        "speed": speed,
        "anomalies": _anomalies(twin),
        "miss_across_m": float(np.mean(across)),
        "miss_error_m": error,
        "offset_along_m": float(np.mean(along)),
        "windows_struck": len(across),
        "wall": twin.scene.walls[wall].name,
        "strip": strip,
    }


def write_zone(setup: Setup, speed: float, wall_name: str, path: Path) -> dict:
    """The impact zone on ``wall_name`` at ``speed`` over the whole span, written as a mesh
    (the wall's surface cut to patches, the zone's patches kept; in metres): the band a
    plant's wear would show if its belt ran at that speed."""
    twin, meta = _twin(setup, speed)
    names = [w.name for w in twin.scene.walls]
    if wall_name not in names:
        raise ValueError(f"--wall: scene {twin.scene.name} has no wall {wall_name!r} ({names})")
    wall, energy = names.index(wall_name), np.sum(_windows(setup, twin, meta), axis=0)
    centre = impact_zone(meta, energy, wall, setup.zone)
    if centre is None:
        raise RuntimeError(f"at {speed:.3f} m/s the stream never struck wall {wall_name}")
    density = np.where(meta["wall"] == wall, energy / np.maximum(meta["area"], 1e-12), 0.0)
    hot = np.flatnonzero(density >= setup.zone * density.max())
    faces = meta["display_faces"][np.isin(meta["display_patch"], hot)]
    trimesh.Trimesh(meta["display_vertices"], faces, process=True).export(path)
    return {
        "speed_m_s": speed,
        "anomalies": _anomalies(twin),
        "wall": wall_name,
        "zone_centroid_m": [round(float(v), 4) for v in centre],
        "zone_patches": len(hot),
        "zone_share_of_wall_energy": round(
            float(energy[hot].sum() / energy[meta["wall"] == wall].sum()), 3
        ),
        "strip": str(path),
    }


def _strip_and_wall(setup: Setup, twin, meta: dict):
    if setup.strip_mesh is not None:
        strip = strip_from_mesh(*setup.strip_mesh)
        return strip, nearest_wall(meta, strip)
    name, lower, upper = setup.region
    names = [w.name for w in twin.scene.walls]
    if name not in names:
        raise ValueError(f"--region: scene {twin.scene.name} has no wall {name!r} ({names})")
    wall = names.index(name)
    return strip_from_region(meta, wall, np.asarray(lower), np.asarray(upper)), wall


def search(setup: Setup, start: float, step: float, tolerance: float, max_runs: int, log=print):
    """Secant on the signed miss from ``start`` and ``start + step`` [m/s]."""
    runs = []

    def run(speed):
        r = run_at(setup, speed)
        runs.append(r)
        log(
            f"  {speed:.3f} m/s: miss {1000 * r['miss_across_m']:+.1f} +- "
            f"{1000 * r['miss_error_m']:.1f} mm across the strip, "
            f"{1000 * r['offset_along_m']:+.1f} mm along it"
            + (
                f" ({r['anomalies']} anomalous events: see the twin's log)"
                if r["anomalies"]
                else ""
            )
        )
        return r

    a, b = run(start), run(start + step)
    while abs(b["miss_across_m"]) > tolerance and len(runs) < max_runs:
        slope = (b["miss_across_m"] - a["miss_across_m"]) / (b["speed"] - a["speed"])
        if slope == 0:
            break
        guess = b["speed"] - b["miss_across_m"] / slope
        guess = min(max(guess, b["speed"] - 4 * abs(step)), b["speed"] + 4 * abs(step))
        a, b = b, run(max(guess, 0.05))
    best = min(runs, key=lambda r: abs(r["miss_across_m"]))
    slope, slope_error = sensitivity(runs, best["speed"])
    return {
        "belt_speed_m_s": round(best["speed"], 3),
        "miss_mm": round(1000 * best["miss_across_m"], 1),
        "miss_error_mm": round(1000 * best["miss_error_m"], 1),
        "offset_along_mm": round(1000 * best["offset_along_m"], 1),
        "within_tolerance": abs(best["miss_across_m"]) <= tolerance,
        "sensitivity_mm_per_0.1_m_s": round(100 * abs(slope), 1),
        "sensitivity_error_mm_per_0.1_m_s": round(100 * slope_error, 1),
        "wall": best["wall"],
        "strip_centre_m": [round(float(v), 4) for v in best["strip"].centre],
        "runs": [
            {k: (round(v, 4) if isinstance(v, float) else v) for k, v in r.items() if k != "strip"}
            for r in runs
        ],
    }


INPUT_NAMES = ("belt_speed", "moisture", "feed_rate")


def bag_inputs(bag: Path, tmp: Path) -> tuple[Path | None, dict]:
    """A recording's bundled scene (written under ``tmp``; None if it has none) and the mean
    of each plant input in it (``sinks.bag_inputs.read_inputs``)."""
    from ..sinks.bag_inputs import read_inputs, unpack_scene

    attachments, values = read_inputs(bag, INPUT_NAMES)
    means = {name: float(np.mean(series)) for name, series in values.items()}
    return unpack_scene(attachments, tmp), means


def sensitivity(runs: list[dict], speed: float, reach: float = 0.5) -> tuple[float, float]:
    """The miss's slope [m per m/s] near ``speed`` and its standard error: a straight line
    through the runs within ``reach`` [m/s] of it (the two nearest at least), weighted by their
    misses' standard errors (1 mm at least)."""
    near = [r for r in runs if abs(r["speed"] - speed) <= reach]
    if len(near) < 2:
        near = sorted(runs, key=lambda r: abs(r["speed"] - speed))[:2]
    x = np.array([r["speed"] for r in near])
    y = np.array([r["miss_across_m"] for r in near])
    sigma = np.maximum([r["miss_error_m"] for r in near], 1e-3)
    coef, cov = np.polyfit(x, y, 1, w=1.0 / sigma, cov="unscaled")
    return float(coef[0]), float(np.sqrt(cov[0, 0]))


def _scene_speed(scene: Path, belt: str | None) -> float:
    """The speed [m/s] the scene gives ``belt`` (or the fed belt)."""
    from ..scene import load_scene

    loaded = load_scene(scene)
    belt = belt or loaded.fed_belt()
    if belt is None:
        raise ValueError(f"{scene}: no feeder loads a belt: name one with --belt")
    try:
        return loaded.wall(belt).belt_speed
    except KeyError:
        raise ValueError(f"{scene}: no belt {belt!r}") from None


def belt_speed_main(argv) -> int:
    parser = argparse.ArgumentParser(
        prog="dem-twin calibrate belt-speed", description=first_paragraph(__doc__)
    )
    parser.add_argument("scene", nargs="?", help="scene YAML (default: the bag's own)")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--strip", help="mesh of the worn band (STL, OBJ, PLY)")
    where.add_argument("--region", nargs=7, metavar=("WALL", "X0", "Y0", "Z0", "X1", "Y1", "Z1"))
    where.add_argument(
        "--measure",
        type=float,
        metavar="SPEED",
        help="no search: run at SPEED [m/s] and write the impact zone on --wall to --write-strip",
    )
    parser.add_argument("--wall", help="with --measure: the wall whose impact zone is written")
    parser.add_argument("--write-strip", help="with --measure: the zone's mesh (STL) [m]")
    parser.add_argument("--units", default="m", choices=("m", "mm"), help="the strip mesh's")
    parser.add_argument("--bag", help="a recording: its scene and mean inputs")
    parser.add_argument(
        "--inputs",
        nargs="*",
        default=["moisture", "feed_rate"],
        choices=("moisture", "feed_rate"),
        help="the bag's inputs held at their means in the runs",
    )
    parser.add_argument("--belt", help="the belt whose speed is sought (default: the fed one)")
    parser.add_argument(
        "--start", type=float, help="first speed [m/s] (default: the bag's sensor, or the scene's)"
    )
    parser.add_argument("--step", type=float, default=0.3, help="second speed - first [m/s]")
    parser.add_argument("--tolerance", type=float, default=0.025, help="miss [m] accepted")
    parser.add_argument("--max-runs", type=int, default=6)
    parser.add_argument("--warmup", type=float, default=2.0, help="[s] before measuring")
    parser.add_argument("--span", type=float, default=1.0, help="[s] measured per run")
    parser.add_argument("--windows", type=int, default=4, help="windows of the span")
    parser.add_argument("--zone", type=float, default=0.5, help="share of the peak")
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--out", help="write the result as JSON here too")
    args = parser.parse_args(argv)
    if args.scene is None and args.bag is None:
        parser.error("give a SCENE or a --bag")
    if args.measure is not None and not (args.wall and args.write_strip):
        parser.error("--measure needs --wall and --write-strip")
    with tempfile.TemporaryDirectory() as tmp:
        scene, inputs = Path(args.scene) if args.scene else None, {}
        if args.bag:
            try:
                bag_scene, inputs = bag_inputs(Path(args.bag), Path(tmp))
            except (OSError, ValueError) as exc:
                print(f"dem-twin calibrate belt-speed: {exc}")
                return 2
            scene = scene or bag_scene
            if scene is None:
                print(f"dem-twin calibrate belt-speed: {args.bag} bundles no scene: give SCENE")
                return 2
        held = {k: inputs[k] for k in args.inputs if k in inputs}
        region = None
        if args.region:
            name, *box = args.region
            region = (name, [float(v) for v in box[:3]], [float(v) for v in box[3:]])
        setup = Setup(
            scene,
            args.belt,
            (Path(args.strip), 1e-3 if args.units == "mm" else 1.0) if args.strip else None,
            region,
            args.warmup,
            args.span,
            args.windows,
            args.zone,
            args.device,
            held.get("moisture"),
            held.get("feed_rate"),
        )
        try:
            if args.measure is not None:
                result = write_zone(setup, args.measure, args.wall, Path(args.write_strip))
                if args.out:
                    Path(args.out).write_text(json.dumps(result, indent=2) + "\n")
                print(json.dumps(result, indent=2))
                return 0
            print(f"belt speed from the wear strip on {scene}")
            start = args.start
            if start is None:  # what the plant believes, else what the scene says
                start = inputs.get("belt_speed") or _scene_speed(scene, args.belt)
            result = search(setup, start, args.step, args.tolerance, args.max_runs)
        except (ValueError, RuntimeError) as exc:
            print(f"dem-twin calibrate belt-speed: {exc}")
            return 2
    result["inputs_held"] = held
    if "belt_speed" in inputs:
        sensor = inputs["belt_speed"]
        result["belt_speed_sensor_m_s"] = round(sensor, 3)
        result["sensor_over_wear"] = round(sensor / result["belt_speed_m_s"], 4)
    text = json.dumps(result, indent=2)
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n")
    return 0 if result["within_tolerance"] else 1
