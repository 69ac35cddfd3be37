"""Publish a recording's messages to ROS with their original timing (what ``ros2 bag play``
does; rosbag2 is not installable here).

Messages go out as recorded (raw CDR), at ``log_time`` offsets from the first one, scaled by
``rate``. With ``follow_clock`` the offsets are taken on the ROS clock from /clock (sim time),
so a twin running as fast as possible receives each input at the simulated instant it was
recorded at.
"""

import argparse
import importlib
import math
import sys
import time

import rclpy
from mcap.reader import make_reader
from rclpy.clock import Clock
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile

from ..helptext import first_paragraph

MATCH_SETTLE = 0.5
"""Seconds to wait after every topic has a subscriber, for the subscribers' side to match."""


def message_class(schema_name: str):
    """The Python class of a ROS type named ``pkg/msg/Type``."""
    package, kind, name = schema_name.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


class Player(Node):
    """Plays one MCAP file; ``done`` turns true after the last message."""

    def __init__(
        self,
        path: str,
        rate: float = 1.0,
        topics=None,
        follow_clock: bool = False,
        wait_for_subscribers: float = 5.0,
        **kwargs,
    ):
        params = [Parameter("use_sim_time", value=True)] if follow_clock else []
        super().__init__("dem_twin_player", parameter_overrides=params, **kwargs)
        if not rate > 0:
            raise ValueError(f"rate must be > 0, got {rate}")
        self.rate, self.follow_clock = rate, follow_clock
        # Discovery takes a moment, and each side matches the other in its own time: messages
        # published before both have are lost. Start once every topic has a subscriber and
        # half a second more has passed (or after ``wait_for_subscribers`` in any case).
        self._wait_until = time.monotonic() + wait_for_subscribers
        self._matched_at = None
        self._file = open(path, "rb")  # noqa: SIM115 (read lazily while playing)
        reader = make_reader(self._file)
        summary = reader.get_summary()
        channels = summary.channels.values() if summary else []
        wanted = [c for c in channels if topics is None or c.topic in topics]
        self._publishers_by_channel = {
            c.id: self.create_publisher(
                message_class(summary.schemas[c.schema_id].name), c.topic, QoSProfile(depth=100)
            )
            for c in wanted
        }
        self._messages = reader.iter_messages(
            topics=[c.topic for c in wanted], log_time_order=True
        )
        self._pending = None
        self._t0 = None  # first message's log time [ns]
        self._start = None  # clock reading [s] the first message is played at
        self.published = 0
        self.done = not wanted
        self.create_timer(0.005, self._play, clock=Clock())

    def wait_for_delivery(self, timeout: float = 2.0) -> None:
        """Let reliable subscribers acknowledge the last messages before the process ends."""
        for publisher in self._publishers_by_channel.values():
            publisher.wait_for_all_acked(Duration(seconds=timeout))

    def _ready(self) -> bool:
        """Every topic has had a subscriber for MATCH_SETTLE s (or the wait is over)."""
        if self._t0 is not None or time.monotonic() >= self._wait_until:
            return True
        if any(p.get_subscription_count() == 0 for p in self._publishers_by_channel.values()):
            return False
        self._matched_at = self._matched_at or time.monotonic()
        return time.monotonic() >= self._matched_at + MATCH_SETTLE

    def _now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def played_for(self) -> float:
        """Seconds of the player's clock since the first message was due (-inf before)."""
        return -math.inf if self._start is None else self._now() - self._start

    def _play(self) -> None:
        if self.done:
            return
        now = self._now()
        if self.follow_clock and now == 0.0:
            return  # no /clock yet
        if self.follow_clock and self._start is None:
            self._start = now  # the bag's first message belongs to the clock's first reading
        if not self._ready():
            return  # (on /clock, messages falling due meanwhile go out at once after)
        while True:
            if self._pending is None:
                self._pending = next(self._messages, None)
                if self._pending is None:
                    self.done = True
                    self._file.close()
                    return
            _, channel, message = self._pending
            if self._t0 is None:
                self._t0 = message.log_time
                self._start = now if self._start is None else self._start
            due = self._start + (message.log_time - self._t0) * 1e-9 / self.rate
            if now < due:
                return
            self._publishers_by_channel[channel.id].publish(message.data)
            self.published += 1
            self._pending = None


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="dem-twin play", description=first_paragraph(__doc__))
    parser.add_argument("bag", help="MCAP file")
    parser.add_argument("--rate", type=float, default=1.0, help="playback speed factor")
    parser.add_argument("--topics", nargs="+", default=None, help="play only these topics")
    parser.add_argument(
        "--clock", action="store_true", help="time by /clock (sim time) instead of wall time"
    )
    parser.add_argument(
        "--wait-for-subscribers",
        type=float,
        default=5.0,
        help="start once every topic has a subscriber, or after this many seconds",
    )
    args, ros_args = parser.parse_known_args(argv)
    rclpy.init(args=["dem-twin-play", *ros_args])
    node = None
    try:
        node = Player(args.bag, args.rate, args.topics, args.clock, args.wait_for_subscribers)
        start = time.monotonic()
        while rclpy.ok() and not node.done:
            rclpy.spin_once(node, timeout_sec=0.05)
        node.wait_for_delivery()
        print(f"played {node.published} messages in {time.monotonic() - start:.1f} s")
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (OSError, ValueError) as exc:
        print(f"dem-twin play: {exc}", file=sys.stderr)
        return 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
