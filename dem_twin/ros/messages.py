"""Twin frames to ROS messages (packing only: every number comes from the twin).

Arrays go into ``float32[]``/``uint32[]`` fields as ``array.array`` (ROS_FROM_PYPI.md: an
ndarray costs a millisecond per 10k values and fails field checks).
"""

import array
import math

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header

from dem_msgs.msg import ImpactEnergyGrid, SoundLevel, SoundLevels, TwinStatus

from ..core import acoustics

LEVELS = {"OK": 0, "WARN": 1, "ERROR": 2, "STALE": 3}
TOPICS = {
    "grid": "impact_energy",
    "cloud": "impact_energy/cloud",
    "sound": "sound_levels",
    "status": "status",
    "particles": "particles",
    "wear": "wear_map",
}
"""The node's outputs, relative to its namespace (``~/``; ``/dem_twin/`` once resolved)."""


def stamp(seconds: float) -> Time:
    """A ROS time from seconds (>= 0)."""
    ns = int(round(max(seconds, 0.0) * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def seconds_of(time: Time) -> float:
    """Seconds of a ROS time (the inverse of ``stamp``)."""
    return time.sec + time.nanosec * 1e-9


def header(seconds: float, frame_id: str) -> Header:
    return Header(stamp=stamp(seconds), frame_id=frame_id)


def impact_grid(frame: dict, meta: dict, seconds: float, frame_id: str) -> ImpactEnergyGrid:
    """The window's impact-energy grid (``Twin.frame()["sensors"]``)."""
    sensors, grid = frame["sensors"], meta["grid"]
    window = sensors["window"]
    energy = window["impact_energy"].astype(np.float32)
    count = window["impact_count"].astype(np.uint32)
    nx, ny, nz = grid["shape"]
    lower = grid["lower"]
    return ImpactEnergyGrid(
        header=header(seconds, frame_id),
        origin=Point(x=float(lower[0]), y=float(lower[1]), z=float(lower[2])),
        cell_size=float(grid["cell_size"]),
        nx=int(nx),
        ny=int(ny),
        nz=int(nz),
        window_duration=float(sensors["end"] - sensors["start"]),
        energy=array.array("f", energy.tobytes()),
        impact_count=array.array("I", count.tobytes()),
        energy_total=float(window["impact_energy"].astype(np.float64).sum()),
        impact_count_total=int(count.astype(np.uint64).sum()),
        impact_count_outside=int(window["outside_count"][0]),
    )


def cell_centres(meta: dict) -> np.ndarray | None:
    """Centres [m] of the grid's cells, x fastest (None without a grid)."""
    g = meta["grid"]
    return acoustics.cell_centres(g["lower"], g["cell_size"], g["shape"]) if g else None


def point_cloud(points: np.ndarray, channels: dict, seconds: float, frame_id: str) -> PointCloud2:
    """An unorganised PointCloud2 with float32 x, y, z and one float32 field per channel."""
    names = ["x", "y", "z", *channels]
    dtype = np.dtype([(n, "<f4") for n in names])
    data = np.empty(len(points), dtype)
    for k, axis in enumerate("xyz"):
        data[axis] = points[:, k]
    for name, values in channels.items():
        data[name] = values
    fields = [
        PointField(name=n, offset=4 * k, datatype=PointField.FLOAT32, count=1)
        for k, n in enumerate(names)
    ]
    return PointCloud2(
        header=header(seconds, frame_id),
        height=1,
        width=len(points),
        fields=fields,
        is_bigendian=False,
        point_step=dtype.itemsize,
        row_step=dtype.itemsize * len(points),
        data=array.array("B", data.tobytes()),
        is_dense=True,
    )


def impact_cloud(frame: dict, centres: np.ndarray, seconds: float, frame_id: str) -> PointCloud2:
    """The window's grid as points at the centres of the cells that were struck (energy [J])."""
    energy = frame["sensors"]["window"]["impact_energy"]
    hit = np.flatnonzero(energy > 0)
    return point_cloud(centres[hit], {"energy": energy[hit]}, seconds, frame_id)


WEAR_CHANNELS = {
    "normal_x": None,
    "normal_y": None,
    "normal_z": None,
    "area": None,
    "impact_power": "impact_power_per_m2",
    "impact_energy": "impact_energy_per_m2",
    "impacts": "impacts",
    "wear_rate": "wear_rate",
}
"""The wear map's PointCloud2 fields after x, y, z (the patch centre [m]): the patch's unit
normal and area [m^2], impact power [W/m^2] in the window, impact energy [J/m^2] and impacts
since the start, wear rate [mm/year] (Archard + Finnie) over the run so far."""


def wear_map(frame: dict, patches: dict, seconds: float, frame_id: str) -> PointCloud2:
    """The wear map: one point per surface patch (``Twin.patch_meta``, ``frame["patches"]``),
    fields ``WEAR_CHANNELS``."""
    values = frame["patches"]
    normal = np.asarray(patches["normal"])
    channels = {"normal_x": normal[:, 0], "normal_y": normal[:, 1], "normal_z": normal[:, 2],
                "area": patches["area"]}  # fmt: skip
    channels.update({k: values[v] for k, v in WEAR_CHANNELS.items() if v is not None})
    return point_cloud(np.asarray(patches["centre"]), channels, seconds, frame_id)


def particle_cloud(particles: dict, seconds: float, frame_id: str) -> PointCloud2:
    """Particles as points with radius [m] and speed [m/s]."""
    speed = np.linalg.norm(particles["velocity"], axis=1)
    channels = {"radius": particles["radius"], "speed": speed}
    return point_cloud(particles["position"], channels, seconds, frame_id)


def window(
    frame: dict, meta: dict, centres, mics: dict, duration: float, seconds: float, frame_id: str
) -> list[tuple[str, object]]:
    """The messages of one window (``Twin.frame()``), keyed as ``TOPICS``: the grid, its
    cloud, the wear map (for walls with patches) and, with microphones, the sound levels
    (none for a scene without a grid)."""
    if "sensors" not in frame:
        return []
    out = [
        ("grid", impact_grid(frame, meta, seconds, frame_id)),
        ("cloud", impact_cloud(frame, centres, seconds, frame_id)),
    ]
    if len(meta["patches"]["area"]):
        out.append(("wear", wear_map(frame, meta["patches"], seconds, frame_id)))
    if mics:
        levels = sound_levels(frame["sound_levels"], mics, duration, seconds, frame_id)
        out.append(("sound", levels))
    return out


def sound_levels(
    levels: dict, positions: dict, duration: float, seconds: float, frame_id: str
) -> SoundLevels:
    """Levels [dB] per microphone, in the scene's order."""
    return SoundLevels(
        header=header(seconds, frame_id),
        window_duration=float(duration),
        levels=[
            SoundLevel(
                name=name,
                position=Point(x=float(p[0]), y=float(p[1]), z=float(p[2])),
                sound_pressure_level=float(levels[name]),
            )
            for name, p in positions.items()
        ],
    )


def status(fields: dict, seconds: float) -> TwinStatus:
    """TwinStatus from a dict of its fields (level given by name)."""
    values = dict(fields)
    values["level"] = LEVELS[values["level"]]
    return TwinStatus(header=header(seconds, ""), **values)


def diagnostics(entries: list[tuple[str, str, str, dict]], seconds: float) -> DiagnosticArray:
    """A DiagnosticArray from (name, level, message, values) entries."""
    return DiagnosticArray(
        header=header(seconds, ""),
        status=[
            DiagnosticStatus(
                level=bytes([LEVELS[level]]),
                name=name,
                message=message,
                hardware_id="dem_twin",
                values=[KeyValue(key=k, value=_text(v)) for k, v in values.items()],
            )
            for name, level, message, values in entries
        ],
    )


def _text(value) -> str:
    if isinstance(value, float):
        return "inf" if math.isinf(value) else f"{value:.6g}"
    return str(value)
