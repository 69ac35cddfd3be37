"""The node's MCAP recording: every input as received, every output as published, and what a
replay needs (the scene bundled with its meshes, the parameters, the software version).

The recording is started, and a replay's windows are written, as an offline run's are
(``dem_twin/sinks/mcap_run.py``, which needs no ROS); the node's outputs go in as rclpy
serialized them for publishing.
"""

from pathlib import Path

from rclpy.serialization import serialize_message

from ..sinks.mcap_record import qos_profile
from ..sinks.mcap_run import WindowRecorder, start_recording, utc_stamp

__all__ = ["APPLIED", "FLOAT32", "NodeBag", "WindowWriter", "type_name", "utc_stamp"]

APPLIED = "/dem_twin/applied"
"""Recording-only channels: each input as offered to the twin, stamped when it took effect."""
FLOAT32 = "std_msgs/msg/Float32"


def type_name(msg) -> str:
    """``pkg/msg/Type`` of a ROS message instance."""
    return f"{type(msg).__module__.split('.')[0]}/msg/{type(msg).__name__}"


class NodeBag:
    """Wraps an ``McapRecorder`` with ROS serialization."""

    def __init__(self, path: str, scene: Path, parameters: dict, info: dict):
        self.recorder = start_recording(path, Path(scene), parameters, info)
        self.path = self.recorder.path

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

    def output(self, topic: str, msg, log_ns: int, stamp_ns: int, latched: bool = False) -> None:
        """An output: log time = when published, publish time = its stamp; ``latched``: its
        publisher offers transient-local durability."""
        if topic not in self.recorder.topics:
            self.recorder.channel(topic, type_name(msg), qos_profile(latched=latched))
        self.recorder.write(topic, type_name(msg), serialize_message(msg), log_ns, stamp_ns)

    def checkpoint(self) -> None:
        self.recorder.checkpoint()

    def close(self) -> Path:
        return self.recorder.close()


class WindowWriter(WindowRecorder):
    """Writes a replay's windows to ``bag`` (a ``NodeBag``) as an offline run writes its
    own (``sinks.mcap_run.WindowRecorder``)."""

    def __init__(self, bag: NodeBag, twin, frame_id: str, mode: int):
        super().__init__(bag.recorder, twin, frame_id, mode)
