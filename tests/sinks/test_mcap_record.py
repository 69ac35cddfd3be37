"""MCAP recordings: read back by two independent readers (mcap's, validating CRCs, and
rosbags' AnyReader, which decodes from the embedded schemas), complete on disk at every
checkpoint, and readable after SIGKILL with at most the last second missing."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from rclpy.serialization import serialize_message
from rosbags.highlevel import AnyReader
from std_msgs.msg import Float32

from dem_twin.sinks.mcap_record import RULE, McapRecorder, schema_text

FLOAT32 = "std_msgs/msg/Float32"


def _messages_mcap(path: Path) -> list:
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        return [(c.topic, m.log_time, m.publish_time) for _, c, m in reader.iter_messages()]


def _messages_rosbags(path: Path) -> list:
    with AnyReader([path]) as reader:
        return [
            (c.topic, t, reader.deserialize(raw, c.msgtype)) for c, t, raw in reader.messages()
        ]


def test_schema_text_appends_each_nested_type_once_depth_first():
    """ros2msg format (as rosbag2 writes it): the type's .msg, then each nested type after a
    rule of 80 '=' and ``MSG: pkg/Type``; Header brings builtin_interfaces/Time."""
    text = schema_text("dem_msgs/msg/SoundLevels")
    names = [line[5:] for line in text.splitlines() if line.startswith("MSG: ")]
    assert names == [
        "std_msgs/Header",
        "builtin_interfaces/Time",
        "dem_msgs/SoundLevel",
        "geometry_msgs/Point",
    ]
    assert text.count(RULE) == 4
    assert "SoundLevel[] levels" in text.split(RULE)[0]


def test_recording_reads_back_in_both_readers_at_a_checkpoint_and_when_closed(tmp_path):
    path = tmp_path / "run.mcap"
    recorder = McapRecorder(path, checkpoint_period=1e9)
    for k in range(20):
        data = serialize_message(Float32(data=0.5 * k))
        recorder.write("/belt_speed", FLOAT32, data, 1_000_000_000 + k, 2_000_000_000 + k)
    recorder.attach("scene.yaml", b"name: test\n", "text/yaml")
    recorder.checkpoint()
    midway = tmp_path / "midway.mcap"
    midway.write_bytes(path.read_bytes())  # what a crash at this moment would leave
    for k in range(20, 30):
        data = serialize_message(Float32(data=0.5 * k))
        recorder.write("/belt_speed", FLOAT32, data, 1_000_000_000 + k, 2_000_000_000 + k)
    recorder.close()
    for file, count in ((midway, 20), (path, 30)):
        assert len(_messages_mcap(file)) == count
        decoded = _messages_rosbags(file)
        assert [m.data for _, _, m in decoded] == pytest.approx([0.5 * k for k in range(count)])
        assert _messages_mcap(file)[0][1:] == (1_000_000_000, 2_000_000_000)
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        assert reader.get_header().profile == "ros2"
        attachments = {a.name: a.data for a in reader.iter_attachments()}
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        channel = next(iter(reader.get_summary().channels.values()))
    assert attachments == {"scene.yaml": b"name: test\n"}
    info = yaml.safe_load(metadata["rosbag2"]["serialized_metadata"])
    assert info["version"] == 9 and info["message_count"] == 30
    assert metadata["rosbag2"]["ROS_DISTRO"] == "jazzy"
    topic = info["topics_with_message_count"][0]
    assert topic["message_count"] == 30 and topic["topic_metadata"]["type"] == FLOAT32
    assert topic["topic_metadata"]["type_description_hash"].startswith("RIHS01_")
    qos = yaml.safe_load(channel.metadata["offered_qos_profiles"])
    assert isinstance(qos, list) and qos[0]["reliability"] == "reliable"


WRITER = """
import sys, time
from rclpy.serialization import serialize_message
from std_msgs.msg import Float32
from dem_twin.sinks.mcap_record import McapRecorder
recorder = McapRecorder(sys.argv[1], checkpoint_period=1.0)
print("ready", flush=True)
data = serialize_message(Float32(data=1.0))
while True:
    recorder.write("/belt_speed", "std_msgs/msg/Float32", data, time.time_ns())
    time.sleep(0.01)
"""


def test_sigkill_leaves_a_readable_file_missing_at_most_the_last_second(tmp_path):
    path = tmp_path / "killed.mcap"
    writer = subprocess.Popen(
        [sys.executable, "-c", WRITER, str(path)], stdout=subprocess.PIPE, text=True
    )
    assert writer.stdout.readline().strip() == "ready"
    time.sleep(3.5)
    killed_at = time.time_ns()
    os.kill(writer.pid, signal.SIGKILL)
    writer.wait(timeout=10)
    messages = _messages_mcap(path)
    assert len(messages) > 100
    assert killed_at - messages[-1][1] < 1.1e9  # at most the last second (and a tick) lost
    assert len(_messages_rosbags(path)) == len(messages)
