"""dem-twin play publishes a bag's messages from another process with their recorded values,
order and timing (scaled by --rate). Reference: the bag itself, read with mcap's reader."""

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import rclpy
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from std_msgs.msg import Float32

from .test_msgs_roundtrip import next_domain_id, ros_env

BAG = Path(__file__).resolve().parents[2] / "bags" / "demo_inputs.mcap"
RATE = 5.0


def _recorded() -> dict[str, list[tuple[float, float]]]:
    out: dict[str, list] = {}
    with open(BAG, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _, channel, message, decoded in reader.iter_decoded_messages():
            out.setdefault(channel.topic, []).append((message.log_time * 1e-9, decoded.data))
    return out


def test_play_sends_the_bag_with_its_timing(tmp_path):
    domain = next_domain_id()
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    node = Node("listener", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    got: dict[str, list] = {}
    for topic in ("/belt_speed", "/moisture", "/feed_rate"):
        node.create_subscription(
            Float32,
            topic,
            lambda m, t=topic: got.setdefault(t, []).append((time.monotonic(), m.data)),
            200,
        )
    env = ros_env(tmp_path, domain)
    player = subprocess.Popen(
        [sys.executable, "-m", "dem_twin.cli", "play", str(BAG), "--rate", str(RATE)],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        while player.poll() is None:
            executor.spin_once(timeout_sec=0.02)
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.02)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
    output = player.stdout.read()
    assert player.returncode == 0, output
    recorded = _recorded()
    for topic, messages in recorded.items():
        values = [v for _, v in got[topic]]
        assert len(values) == len(messages), (topic, values[:3], [v for _, v in messages][:3])
        assert values == pytest.approx([v for _, v in messages]), topic
        # Offsets from the first message, played RATE times faster. Timer jitter is ~10 ms;
        # on a loaded 2-core machine one delivery in fifty came 58 ms late, so the pacing is
        # judged on most messages and a bound for all.
        played = np.array([t for t, _ in got[topic]])
        wanted = np.array([t for t, _ in messages])
        error = np.abs((played - played[0]) - (wanted - wanted[0]) / RATE)
        assert np.median(error) < 0.02 and np.quantile(error, 0.9) < 0.05, (topic, error)
        assert error.max() < 0.25, (topic, error)
    assert "played 153 messages" in output
