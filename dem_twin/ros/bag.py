"""The node's MCAP recording: every input as received, every output as published, and what a
replay needs (the scene bundled with its meshes, the parameters, the software version)."""

import datetime
from pathlib import Path

import yaml
from rclpy.serialization import serialize_message

from dem_msgs.msg import TwinStatus

from ..health import anomaly_lines, event_count
from ..scene.scene import bundle
from ..sinks.mcap_record import McapRecorder, qos_profile
from . import messages

APPLIED = "/dem_twin/applied"
"""Recording-only channels: each input as offered to the twin, stamped when it took effect."""
FLOAT32 = "std_msgs/msg/Float32"


def type_name(msg) -> str:
    """``pkg/msg/Type`` of a ROS message instance."""
    return f"{type(msg).__module__.split('.')[0]}/msg/{type(msg).__name__}"


def utc_stamp() -> str:
    """Now, for file names: 20261216T171032Z."""
    return datetime.datetime.now(datetime.UTC).strftime("%Y%m%dT%H%M%SZ")


def default_path() -> Path:
    return Path.cwd() / "bags" / f"dem_twin_{utc_stamp()}.mcap"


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
        # The file as written (comments and all; scene.yaml above is what a replay loads).
        self.recorder.attach(
            f"scene_source/{Path(scene).name}", Path(scene).read_bytes(), "text/yaml"
        )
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


class WindowWriter:
    """Writes a twin's windows to a recording as the node would publish them, stamped in
    simulated time (offline runs and replays): grid, cloud, sound levels and a status."""

    def __init__(self, bag: NodeBag, twin, frame_id: str, mode: int):
        self.bag, self.twin, self.frame_id, self.mode = bag, twin, frame_id, mode
        self.meta = twin.sink_meta()
        self.centres = messages.cell_centres(self.meta)
        self.mics = {m.name: m.position for m in twin.scene.microphones}

    def _write(self, key: str, msg, seconds: float) -> None:
        ns = int(round(seconds * 1e9))
        topic = f"/dem_twin/{messages.TOPICS[key]}"
        self.bag.recorder.write(topic, type_name(msg), serialize_message(msg), ns, ns)

    def write(self, frame: dict, start: float, end: float, live=None) -> None:
        """One window ``Twin.frame()`` spanning [start, end] [s]; ``live``: its inputs."""
        for key, msg in messages.window(
            frame, self.meta, self.centres, self.mics, end - start, end, self.frame_id
        ):
            self._write(key, msg, end)
        d = frame["diagnostics"]
        inputs = {n: c.value for n, c in live.inputs.items()} if live is not None else {}
        status = {
            "scene": self.twin.scene.name,
            "mode": self.mode,
            "sim_time": float(end),
            "real_time_factor": 0.0,  # not measured: offline work is not paced
            "time_step": float(self.twin.dt),
            "steps_per_second": 0.0,
            "particle_count": d["particle_count"],
            "particle_capacity": d["particle_capacity"],
            "particle_mass": d["particle_mass"],
            "belt_speed": inputs.get("belt_speed", 0.0),
            "moisture": inputs.get("moisture", 0.0),
            "feed_rate": inputs.get("feed_rate", 0.0),
            "input_age": float("inf"),
            "level": "OK",
            "message": "offline" if self.mode == TwinStatus.MODE_OFFLINE else "replay",
            "lost_mass": d["anomalies"]["lost_kg"],
            "anomaly_count": event_count(d["anomalies"]),
        }
        lines = anomaly_lines(d["anomalies"], self.twin.solver.options.overlap_limit)
        if lines:
            status.update(level="WARN", message=f"{status['message']}: anomaly: {lines[0]}")
        if d["faults"]:
            status["level"] = "ERROR"
        self._write("status", messages.status(status, end), end)


class OfflineRecording:
    """An offline run (``dem-twin run --record``) recorded like the node's, replayable."""

    def __init__(self, path: str, scene: Path, twin, window: float, device: str):
        from .parameters import PARAMETERS

        parameters = {name: spec[1] for name, spec in PARAMETERS.items()}
        parameters.update(scene=str(scene), device=device, realtime=False, window=window)
        info = {"scene": twin.scene.name, "device": device, "time_step_s": f"{twin.dt!r}"}
        self.bag = NodeBag(path, Path(scene), parameters, {**info, "mode": "offline"})
        self.writer = WindowWriter(self.bag, twin, parameters["frame_id"], TwinStatus.MODE_OFFLINE)

    def write(self, frame: dict, start: float, end: float) -> None:
        self.writer.write(frame, start, end)

    def close(self) -> Path:
        return self.bag.close()
