"""MCAP recordings that ros2 bag, Foxglove, rosbags and rerun read (profile ros2, ros2msg
schemas, cdr messages, chunked with CRCs), and that stay readable if the recorder is killed.

Messages arrive already serialized (CDR, as they travel on the wire: rclpy serializes the
node's, ``cdr`` those of runs recorded without ROS); this module needs no ROS. Schemas are the
installed .msg files with every nested type appended, as rosbag2 writes them.

Crash safety: every ``checkpoint_period`` the chunk in progress ends and goes to disk with a
provisional summary and footer after it, in one write over the previous ones, fsynced
(``mcap_checkpoint.CheckpointFile``), so the file on disk is a complete MCAP as of its last
checkpoint at every moment: a process killed with SIGKILL loses only what came after it.
``close`` writes the final trailer, with the rosbag2 metadata record, through mcap's writer.
"""

import json
import os
import re
import sys
import time
from pathlib import Path

import yaml
from mcap.writer import CompressionType, Writer

from .mcap_checkpoint import CheckpointFile

ROS_DISTRO = "jazzy"
PRIMITIVES = {
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
    "int32", "uint32", "int64", "uint64", "string", "wstring",
}  # fmt: skip
RULE = "=" * 80


def share_dirs() -> list[Path]:
    """Where installed interface packages keep their .msg files."""
    prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    return [Path(p) / "share" for p in [*prefixes, sys.prefix]]


def msg_text(type_name: str) -> str:
    """The .msg text of ``pkg/msg/Type`` (or ``pkg/Type``)."""
    package, name = type_name.split("/")[0], type_name.split("/")[-1]
    for share in share_dirs():
        path = share / package / "msg" / f"{name}.msg"
        if path.is_file():
            return path.read_text()
    raise FileNotFoundError(f"no {package}/msg/{name}.msg under {share_dirs()}")


def type_hash(type_name: str) -> str:
    """The RIHS01 type hash of ``pkg/msg/Type`` from its installed .json ("" if none)."""
    package, name = type_name.split("/")[0], type_name.split("/")[-1]
    for share in share_dirs():
        path = share / package / "msg" / f"{name}.json"
        if path.is_file():
            for entry in json.loads(path.read_text()).get("type_hashes", []):
                if entry.get("type_name") == f"{package}/msg/{name}":
                    return entry["hash_string"]
    return ""


def nested_types(text: str, package: str) -> list[str]:
    """``pkg/Type`` of each non-primitive field of a .msg text, in order."""
    found = []
    for line in text.splitlines():
        line = line.split("#")[0].strip()
        if not line or "=" in line.split()[0] or len(line.split()) < 2:
            continue
        kind = re.sub(r"\[.*\]$", "", line.split()[0])
        kind = re.sub(r"<=\d+$", "", kind)
        if kind in PRIMITIVES or "=" in line.split()[1]:
            continue
        if kind == "Header":
            kind = "std_msgs/Header"
        found.append(kind if "/" in kind else f"{package}/{kind}")
    return found


def schema_text(type_name: str) -> str:
    """ros2msg schema: the type's text, then each nested type once (depth first), each after
    a rule of 80 '=' and ``MSG: pkg/Type``."""
    package = type_name.split("/")[0]
    root = msg_text(type_name)
    parts, seen = [root], set()

    def visit(text: str, pkg: str) -> None:
        for nested in nested_types(text, pkg):
            if nested in seen:
                continue
            seen.add(nested)
            body = msg_text(nested)
            parts.append(f"{RULE}\nMSG: {nested}\n{body}")
            visit(body, nested.split("/")[0])

    visit(root, package)
    return "\n".join(p.rstrip("\n") for p in parts) + "\n"


def qos_profile(reliable: bool = True, depth: int = 10, latched: bool = False) -> list[dict]:
    """rosbag2 (Jazzy) offered QoS: a list of profiles with string values (``latched``:
    transient-local durability)."""
    never = {"sec": 9223372036, "nsec": 854775807}
    return [
        {
            "history": "keep_last",
            "depth": depth,
            "reliability": "reliable" if reliable else "best_effort",
            "durability": "transient_local" if latched else "volatile",
            "deadline": never,
            "lifespan": never,
            "liveliness": "automatic",
            "liveliness_lease_duration": never,
            "avoid_ros_namespace_conventions": False,
        }
    ]


class McapRecorder:
    """One recording. ``write`` takes CDR bytes with their log and publish times [ns]."""

    def __init__(self, path: str | Path, checkpoint_period: float = 1.0, clock=time.monotonic):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = CheckpointFile(self.path)
        self._writer = Writer(
            self._file,
            chunk_size=1 << 40,  # chunks end at checkpoints, not by size
            compression=CompressionType.ZSTD,
            enable_crcs=True,
            enable_data_crcs=True,
        )
        self._writer.start(profile="ros2", library="dem_twin")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self.topics: dict[str, dict] = {}
        self.period, self.clock = checkpoint_period, clock
        self._last_checkpoint = clock()
        self.first_ns = self.last_ns = None
        self.message_count = 0
        self.saved = 0
        """Messages on disk as of the last checkpoint (a SIGKILL loses only the others)."""
        self.checkpoint()

    def channel(self, topic: str, type_name: str, qos: list[dict] | None = None) -> int:
        """Register ``topic`` (once) with its type ``pkg/msg/Type`` and offered QoS."""
        if topic in self._channels:
            return self._channels[topic]
        if type_name not in self._schemas:
            self._schemas[type_name] = self._writer.register_schema(
                type_name, "ros2msg", schema_text(type_name).encode()
            )
        qos = qos or qos_profile()
        self._channels[topic] = self._writer.register_channel(
            topic,
            "cdr",
            self._schemas[type_name],
            {"offered_qos_profiles": yaml.safe_dump(qos, sort_keys=False)},
        )
        self.topics[topic] = {"type": type_name, "qos": qos, "count": 0}
        return self._channels[topic]

    def write(
        self, topic: str, type_name: str, data: bytes, log_ns: int, publish_ns: int | None = None
    ) -> None:
        channel = self.channel(topic, type_name)
        self.topics[topic]["count"] += 1
        self.message_count += 1
        self._writer.add_message(
            channel, log_ns, bytes(data), log_ns if publish_ns is None else publish_ns
        )
        self.first_ns = log_ns if self.first_ns is None else min(self.first_ns, log_ns)
        self.last_ns = log_ns if self.last_ns is None else max(self.last_ns, log_ns)
        if self.clock() - self._last_checkpoint >= self.period:
            self.checkpoint()

    def attach(self, name: str, data: bytes, media_type: str = "application/octet-stream"):
        now = time.time_ns()
        self._writer.add_attachment(now, now, name, media_type, bytes(data))

    def metadata(self, name: str, data: dict[str, str]) -> None:
        self._writer.add_metadata(name, {k: str(v) for k, v in data.items()})

    def checkpoint(self) -> None:
        """End the chunk in progress and put it on disk with a provisional trailer (fsynced):
        the file on disk is now a complete MCAP with every message written so far."""
        self._writer.flush()
        self._file.checkpoint()
        self.saved = self.message_count
        self._last_checkpoint = self.clock()

    def close(self) -> Path:
        """Add the rosbag2 metadata record and finish the file."""
        self.metadata(
            "rosbag2", {"serialized_metadata": self._rosbag2_metadata(), "ROS_DISTRO": ROS_DISTRO}
        )
        self._writer.finish()
        self._file.close()
        self.saved = self.message_count
        return self.path

    def _rosbag2_metadata(self) -> str:
        first = self.first_ns or 0
        duration = (self.last_ns or first) - first
        topics = [
            {
                "topic_metadata": {
                    "name": topic,
                    "type": t["type"],
                    "serialization_format": "cdr",
                    "offered_qos_profiles": t["qos"],
                    "type_description_hash": type_hash(t["type"]),
                },
                "message_count": t["count"],
            }
            for topic, t in self.topics.items()
        ]
        info = {
            "version": 9,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": first},
            "message_count": sum(t["count"] for t in self.topics.values()),
            "topics_with_message_count": topics,
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [self.path.name],
            "files": [
                {
                    "path": self.path.name,
                    "starting_time": {"nanoseconds_since_epoch": first},
                    "duration": {"nanoseconds": duration},
                    "message_count": sum(t["count"] for t in self.topics.values()),
                }
            ],
            "custom_data": {},
            "ros_distro": ROS_DISTRO,
        }
        return yaml.safe_dump(info, sort_keys=False)
