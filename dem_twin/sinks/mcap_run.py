"""Recordings of runs as the node records them, without ROS: what a replay needs (the scene
bundled with its meshes, the parameters, the software version) and the twin's windows as the
node's output messages, serialized from the .msg definitions (``cdr``, ``window_messages``).

``OfflineRecording`` is an offline run's (``dem-twin run --record``, each case of a sweep);
the node's recording (``dem_twin/ros/bag.py``) starts the same way and writes its windows
with the same ``WindowRecorder`` when it replays. Nothing here imports rclpy or dem_msgs, so
an offline run and a Ray worker record with neither loaded.
"""

import datetime
from pathlib import Path

import yaml

from ..health import anomaly_lines, event_count
from ..resources import shipped_config
from ..scene.scene import bundle
from .cdr import CdrEncoder, constants
from .mcap_record import McapRecorder
from .window_messages import OUTPUTS, STATUS, cell_centres, status, window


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


def node_parameters() -> dict:
    """The node's parameters at their defaults, as config/dem_twin.params.yaml lists them
    (tests/ros/test_node.py keeps the file equal to the node's declarations)."""
    listed = yaml.safe_load(shipped_config("dem_twin.params.yaml").read_text())
    return listed["dem_twin"]["ros__parameters"]


def start_recording(path: str, scene: Path, parameters: dict, info: dict) -> McapRecorder:
    """A new recording (``path`` "": bags/dem_twin_<UTC time>.mcap) holding what a replay
    needs, checkpointed: the scene as loaded (its ``extends`` chain merged) with its meshes
    and the file as written, ``parameters.yaml`` and a ``dem_twin`` metadata record with the
    version, the scene file and ``info``."""
    recorder = McapRecorder(Path(path) if path else default_path())
    for name, data in bundle(scene).items():
        media = "text/yaml" if name.endswith(".yaml") else "model/stl"
        recorder.attach(name, data, media)
    # The file as written (comments and all; scene.yaml above is what a replay loads).
    recorder.attach(f"scene_source/{Path(scene).name}", Path(scene).read_bytes(), "text/yaml")
    recorder.attach(
        "parameters.yaml", yaml.safe_dump(parameters, sort_keys=True).encode(), "text/yaml"
    )
    recorder.metadata(
        "dem_twin", {"version": software_version(), "scene_file": str(scene), **info}
    )
    recorder.checkpoint()
    return recorder


class WindowRecorder:
    """Writes a twin's windows to a recording as the node would publish them, stamped in
    simulated time (offline runs and replays): grid, cloud, wear map, sound levels and a
    status. ``mode``: a TwinStatus mode (``MODE_OFFLINE``, ``MODE_REPLAY``)."""

    def __init__(self, recorder: McapRecorder, twin, frame_id: str, mode: int):
        self.recorder, self.twin, self.frame_id, self.mode = recorder, twin, frame_id, mode
        self.meta = twin.sink_meta()
        self.centres = cell_centres(self.meta)
        self.mics = {m.name: m.position for m in twin.scene.microphones}
        self.encoder = CdrEncoder()
        self.offline = mode == constants(STATUS)["MODE_OFFLINE"]

    def _write(self, key: str, fields: dict, seconds: float) -> None:
        ns = int(round(seconds * 1e9))
        topic, type_name = OUTPUTS[key]
        data = self.encoder.encode(type_name, fields)
        self.recorder.write(f"/dem_twin/{topic}", type_name, data, ns, ns)

    def write(self, frame: dict, start: float, end: float, live=None) -> None:
        """One window ``Twin.frame()`` spanning [start, end] [s]; ``live``: its inputs."""
        for key, fields in window(
            frame, self.meta, self.centres, self.mics, end - start, end, self.frame_id
        ):
            self._write(key, fields, end)
        self._write("status", status(self.status_fields(frame, end, live), end), end)

    def status_fields(self, frame: dict, end: float, live=None) -> dict:
        """TwinStatus's fields for a window ending at ``end`` [s] (level by name)."""
        d = frame["diagnostics"]
        inputs = {n: c.value for n, c in live.inputs.items()} if live is not None else {}
        fields = {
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
            "message": "offline" if self.offline else "replay",
            "lost_mass": d["anomalies"]["lost_kg"],
            "anomaly_count": event_count(d["anomalies"]),
            # no plant sensors offline (dem_twin.ros.watch is the node's)
            "monitor_level": 0,
            "monitor_message": "no plant sensors",
            "acoustic_gain_offset": 0.0,
            "acoustic_gain_sigma": float("nan"),
            "measured_outflow": float("nan"),
            "predicted_outflow": float("nan"),
        }
        lines = anomaly_lines(d["anomalies"], self.meta["overlap_limit"])
        if lines:
            fields.update(level="WARN", message=f"{fields['message']}: anomaly: {lines[0]}")
        if d["faults"]:
            fields["level"] = "ERROR"
        return fields


class OfflineRecording:
    """An offline run (``dem-twin run --record``) recorded like the node's, replayable: the
    node's default parameters with this run's scene, device and window."""

    def __init__(self, path: str, scene: Path, twin, window: float, device: str):
        parameters = node_parameters()
        parameters.update(scene=str(scene), device=device, realtime=False, window=window)
        info = {"scene": twin.scene.name, "device": device, "time_step_s": f"{twin.dt!r}"}
        self.recorder = start_recording(path, Path(scene), parameters, {**info, "mode": "offline"})
        mode = constants(STATUS)["MODE_OFFLINE"]
        self.writer = WindowRecorder(self.recorder, twin, parameters["frame_id"], mode)

    def write(self, frame: dict, start: float, end: float) -> None:
        self.writer.write(frame, start, end)

    def close(self) -> Path:
        return self.recorder.close()
