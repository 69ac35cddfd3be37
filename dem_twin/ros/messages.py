"""Twin frames to ROS messages: ``sinks.window_messages`` packs them as dicts (what the
ROS-free recorder writes), ``to_message`` makes the rclpy messages the node publishes.

Arrays go into ``float32[]``/``uint32[]`` fields as ``array.array`` (ROS_FROM_PYPI.md: an
ndarray costs a millisecond per 10k values and fails field checks).
"""

import array
import math
from importlib import import_module

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header

from dem_msgs.msg import ImpactEnergyGrid, SoundLevels, TwinStatus

from ..sinks import window_messages

LEVELS = {"OK": 0, "WARN": 1, "ERROR": 2, "STALE": 3}
TOPICS = {
    "grid": "impact_energy",
    "cloud": "impact_energy/cloud",
    "sound": "sound_levels",
    "status": "status",
    "particles": "particles",
    "wear": "wear_map",
    "life": "liner_life",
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


def to_message(cls, values: dict):
    """A message of type ``cls`` from a dict of its fields (``sinks.window_messages``):
    nested dicts become the field's message type, numeric arrays ``array.array`` (of the
    field's element type, whatever the input's)."""
    msg = cls()
    types = cls.get_fields_and_field_types()
    for name, value in values.items():
        kind = types[name]
        inner = kind[len("sequence<") : -1] if kind.startswith("sequence<") else None
        if isinstance(value, dict):
            value = to_message(type(getattr(msg, name)), value)
        elif inner is not None and "/" in inner:
            element = _message_class(inner)
            value = [to_message(element, v) for v in value]
        elif inner is not None:
            code = ARRAY_CODES[inner]
            value = array.array(code, np.asarray(value, dtype=np.dtype(code)).tobytes())
        setattr(msg, name, value)
    return msg


def float_array(values) -> array.array:
    """A ``float32[]`` field's value from any numbers numpy takes."""
    return array.array("f", np.asarray(values, np.float32).tobytes())


ARRAY_CODES = {"float": "f", "double": "d", "uint32": "I", "uint8": "B", "int32": "i"}
"""``array.array`` type codes of the primitive sequences the outputs use."""


def _message_class(name: str):
    package, _, kind = name.partition("/")
    return getattr(import_module(f"{package}.msg"), kind)


CLASSES = {"grid": ImpactEnergyGrid, "cloud": PointCloud2, "wear": PointCloud2,
           "sound": SoundLevels}  # fmt: skip
"""The message type of each window output."""


def window(
    frame: dict, meta: dict, centres, mics: dict, duration: float, seconds: float, frame_id: str
) -> list[tuple[str, object]]:
    """The messages of one window (``Twin.frame()``), keyed as ``TOPICS``: the grid, its
    cloud, the wear map (for walls with patches) and, with microphones, the sound levels
    (none for a scene without a grid), packed by ``sinks.window_messages``."""
    packed = window_messages.window(frame, meta, centres, mics, duration, seconds, frame_id)
    return [(key, to_message(CLASSES[key], values)) for key, values in packed]


def particle_cloud(particles: dict, seconds: float, frame_id: str) -> PointCloud2:
    """Particles as points with radius [m] and speed [m/s]."""
    speed = np.linalg.norm(particles["velocity"], axis=1)
    channels = {"radius": particles["radius"], "speed": speed}
    cloud = window_messages.point_cloud(particles["position"], channels, seconds, frame_id)
    return to_message(PointCloud2, cloud)


def status(fields: dict, seconds: float) -> TwinStatus:
    """TwinStatus from a dict of its fields (level given by name)."""
    return to_message(TwinStatus, window_messages.status(fields, seconds))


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
