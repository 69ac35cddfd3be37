"""The node's MCAP recording: every input as received, every output as published, and what a
replay needs (the scene bundled with its meshes, the parameters, the software version)."""

import datetime
from pathlib import Path

import yaml
from rclpy.serialization import serialize_message

from ..scene.scene import bundle
from ..sinks.mcap_record import McapRecorder, qos_profile

APPLIED = "/dem_twin/applied"
"""Recording-only channels: each input as offered to the twin, stamped when it took effect."""
FLOAT32 = "std_msgs/msg/Float32"


def type_name(msg) -> str:
    """``pkg/msg/Type`` of a ROS message instance."""
    return f"{type(msg).__module__.split('.')[0]}/msg/{type(msg).__name__}"


def default_path() -> Path:
    stamp = datetime.datetime.now(datetime.UTC).strftime("%Y%m%dT%H%M%SZ")
    return Path.cwd() / "bags" / f"dem_twin_{stamp}.mcap"


def software_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("dem_twin")
    except PackageNotFoundError:
        return "unknown"


class NodeBag:
    """Wraps an ``McapRecorder`` with ROS serialization."""

    def __init__(self, path: str, scene: Path, parameters: dict, info: dict):
        self.recorder = McapRecorder(Path(path) if path else default_path())
        self.path = self.recorder.path
        for name, data in bundle(scene).items():
            media = "text/yaml" if name.endswith(".yaml") else "model/stl"
            self.recorder.attach(name, data, media)
        self.recorder.attach(
            "parameters.yaml", yaml.safe_dump(parameters, sort_keys=True).encode(), "text/yaml"
        )
        self.recorder.metadata(
            "dem_twin",
            {"version": software_version(), "scene_file": str(scene), **info},
        )
        self.recorder.checkpoint()

    def input(
        self, name: str, topic: str, raw: bytes, received_ns: int, source_ns: int, applied_ns: int
    ) -> None:
        """An input as it arrived on ``topic`` (log time: received, publish time: the
        sender's source timestamp, as rosbag2 records), and as applied on
        ``/dem_twin/applied/<name>`` (publish time: the stamp of the simulated instant it was
        offered to the twin at, which is what a replay applies it at)."""
        for channel, publish_ns, reliable in (
            (topic, source_ns, False),
            (f"{APPLIED}/{name}", applied_ns, True),
        ):
            if channel not in self.recorder.topics:
                self.recorder.channel(channel, FLOAT32, qos_profile(reliable=reliable))
            self.recorder.write(channel, FLOAT32, raw, received_ns, publish_ns)

    def output(self, topic: str, msg, log_ns: int, stamp_ns: int) -> None:
        """An output: log time = when published, publish time = its stamp."""
        self.recorder.write(topic, type_name(msg), serialize_message(msg), log_ns, stamp_ns)

    def checkpoint(self) -> None:
        self.recorder.checkpoint()

    def close(self) -> Path:
        return self.recorder.close()
