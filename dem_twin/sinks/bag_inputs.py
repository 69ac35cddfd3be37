"""A plant's inputs read back from an MCAP recording, without ROS: std_msgs/Float32 messages
on topics named after an input (``/belt_speed`` as a plant sends it, or the twin's own
``/dem_twin/applied/belt_speed``), decoded with rosbags' built-in Jazzy types, and the files
a twin's recording bundles (its scene and meshes)."""

import math
from pathlib import Path

from mcap.reader import make_reader
from rosbags.typesys import Stores, get_typestore

FLOAT32 = "std_msgs/msg/Float32"
APPLIED_PREFIX = "/dem_twin/applied/"


def read_inputs(path: Path, names: tuple[str, ...]) -> tuple[dict, dict]:
    """The recording's attachments (name: bytes) and, per input of ``names`` found, its finite
    values in log order: the twin's applied channel where recorded, else the plant's topic.
    A file that is not a readable MCAP recording is a ValueError naming it."""
    typestore = get_typestore(Stores.ROS2_JAZZY)
    found: dict = {}
    try:
        with open(path, "rb") as f:
            reader = make_reader(f)
            attachments = {a.name: a.data for a in reader.iter_attachments()}
            for schema, channel, message in reader.iter_messages(log_time_order=True):
                name = channel.topic.rsplit("/", 1)[-1]
                if name not in names or schema is None or schema.name != FLOAT32:
                    continue
                value = float(typestore.deserialize_cdr(message.data, FLOAT32).data)
                if math.isfinite(value):
                    applied = channel.topic == APPLIED_PREFIX + name
                    found.setdefault((name, applied), []).append(value)
    except Exception as exc:  # mcap raises many kinds on a truncated or foreign file
        raise ValueError(f"{path}: not a readable MCAP recording ({exc})") from exc
    values = {}
    for name in names:
        series = found.get((name, True)) or found.get((name, False))
        if series:
            values[name] = series
    return attachments, values


def unpack_scene(attachments: dict, folder: Path) -> Path | None:
    """Write a recording's bundled scene and meshes into ``folder``; the scene's path, or None
    where the recording bundles no scene."""
    if "scene.yaml" not in attachments:
        return None
    for name, content in attachments.items():
        if name == "scene.yaml" or name.startswith("meshes/"):
            (folder / name).parent.mkdir(parents=True, exist_ok=True)
            (folder / name).write_bytes(content)
    return folder / "scene.yaml"
