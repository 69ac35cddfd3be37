"""MCAP recordings: read back by two independent readers (mcap's, validating CRCs, and
rosbags' AnyReader, which decodes from the embedded schemas), complete on disk at every
checkpoint with the trailer mcap's own writer would finish them with, and readable after
SIGKILL with at most the last second missing."""

import io
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer
from rclpy.serialization import serialize_message
from rosbags.highlevel import AnyReader
from std_msgs.msg import Float32

from dem_twin.sinks.mcap_checkpoint import CheckpointFile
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


def _write_some(writer: Writer, first: int, count: int) -> None:
    """Records of every kind a recording holds; a chunk ends every 7 messages."""
    if first == 0:
        writer.start(profile="ros2", library="test")
        schema = writer.register_schema(FLOAT32, "ros2msg", schema_text(FLOAT32).encode())
        writer.register_channel("/belt_speed", "cdr", schema, {"offered_qos_profiles": "[]"})
        writer.register_channel("/moisture", "cdr", schema)
        writer.add_attachment(5, 6, "scene.yaml", "text/yaml", b"name: test\n")
    writer.add_metadata(f"part_{first}", {"first": str(first)})
    for k in range(first, first + count):
        data = serialize_message(Float32(data=0.25 * k))
        writer.add_message(1 + k % 2, 1_000 + 10 * k, data, 2_000 + 10 * k)
        if k % 7 == 6:
            writer.flush()
    writer.flush()


def _writer(output) -> Writer:
    return Writer(
        output,
        chunk_size=1 << 40,
        compression=CompressionType.ZSTD,
        enable_crcs=True,
        enable_data_crcs=True,
    )


def test_a_checkpoint_leaves_the_file_mcaps_writer_would_have_finished(tmp_path):
    """Reference: ``mcap.writer.Writer.finish`` for the same calls, written to memory. At each
    checkpoint the file on disk is byte for byte what that writer's finished file would be
    (data end with the data section's CRC, schemas, channels, statistics, chunk, attachment
    and metadata indexes, summary offsets, footer with the summary CRC); the second
    checkpoint's trailer replaces the first's."""
    path = tmp_path / "checkpointed.mcap"
    out = CheckpointFile(path)
    writer = _writer(out)
    for first, count in ((0, 20), (20, 9)):
        _write_some(writer, first, count)
        assert out.checkpoint()
        reference = io.BytesIO()
        finished = _writer(reference)
        _write_some(finished, 0, 20)
        if first:
            _write_some(finished, 20, 9)
        finished.finish()
        assert path.read_bytes() == reference.getvalue()
        assert len(_messages_mcap(path)) == first + count
    assert not out.checkpoint()  # nothing new: nothing written
    writer.finish()
    out.close()
    assert len(_messages_mcap(path)) == 29 and len(_messages_rosbags(path)) == 29


WRITER = """
import sys, time
from dem_twin.sinks.cdr import CdrEncoder
from dem_twin.sinks.mcap_record import McapRecorder
recorder = McapRecorder(sys.argv[1], checkpoint_period=1.0)
data = CdrEncoder().encode("std_msgs/msg/Float32", {"data": 1.0})
saved = recorder.saved
while True:
    log_ns = time.time_ns()
    recorder.write("/belt_speed", "std_msgs/msg/Float32", data, log_ns)
    if recorder.saved != saved:
        saved = recorder.saved
        print("checkpoint", saved, log_ns, flush=True)
    print("write", recorder.message_count, log_ns, flush=True)
    time.sleep(0.01)
"""


def test_sigkill_leaves_a_readable_file_missing_at_most_the_last_second(tmp_path):
    """The writer reports each message it wrote and each checkpoint; after its second, it is
    killed on its own report of a message written 0.9 s after its last checkpoint, when the
    most is at stake.
    The file holds exactly the messages written up to a checkpoint, and those it lost were
    all written within the second (checkpoint period) before the last one written."""
    path = tmp_path / "killed.mcap"
    writer = subprocess.Popen(
        [sys.executable, "-c", WRITER, str(path)], stdout=subprocess.PIPE, text=True
    )
    reports, checkpoints = [], []
    for line in writer.stdout:
        kind, count, log_ns = line.split()
        reports.append((kind, int(count), int(log_ns)))
        if kind == "checkpoint":
            checkpoints.append(int(log_ns))
        elif len(checkpoints) >= 2 and int(log_ns) - checkpoints[-1] > 0.9e9:
            break
    os.kill(writer.pid, signal.SIGKILL)
    writer.wait(timeout=10)
    reports += [(k, int(c), int(t)) for k, c, t in (line.split() for line in writer.stdout)]
    written = [t for kind, _, t in reports if kind == "write"]
    messages = _messages_mcap(path)
    assert len(_messages_rosbags(path)) == len(messages) > 50
    assert [t for _, t, _ in messages] == written[: len(messages)]
    saved = [count for kind, count, _ in reports if kind == "checkpoint"]
    # The last reported checkpoint, or one the kill landed between and its report.
    assert len(messages) in (saved[-1], len(written) + 1)
    tick = 0.1e9  # the writer's 10 ms between messages, with room for a busy machine
    assert written[-1] - messages[-1][1] < 1.0e9 + tick
    assert all(b - a < 1.0e9 + tick for a, b in zip(checkpoints, checkpoints[1:], strict=False))
