"""Write bags/demo_inputs.mcap: the plant inputs that drive `make demo`.

What a plant would send on its three input topics at 10 Hz for 5 s: the feed belt at 3.0 m/s
ramping to 4.0 m/s between 1.0 and 2.5 s, lime moisture stepping from 4 to 7 wt % at 3.0 s,
and a steady 200 t/h feed. Times are log times from 2026-12-01 06:00:00 UTC; the player plays
them as offsets from the first message.

Run from the repository root: .venv/bin/python tools/make_demo_bag.py
"""

from pathlib import Path

from mcap_ros2.writer import Writer

OUT = Path(__file__).resolve().parent.parent / "bags" / "demo_inputs.mcap"
EPOCH_NS = 1_796_104_800 * 1_000_000_000  # 2026-12-01T06:00:00Z
RATE_HZ, DURATION_S = 10, 5.0


def belt_speed(t: float) -> float:
    """Feed belt speed [m/s]: 3.0, ramping to 4.0 over 1.0-2.5 s."""
    return 3.0 + 1.0 * min(max((t - 1.0) / 1.5, 0.0), 1.0)


def moisture(t: float) -> float:
    """Lime moisture [wt %]: 4, then 7 from 3.0 s."""
    return 4.0 if t < 3.0 else 7.0


def main() -> None:
    with open(OUT, "wb") as f:
        writer = Writer(f)
        schema = writer.register_msgdef("std_msgs/msg/Float32", "float32 data\n")
        for k in range(int(DURATION_S * RATE_HZ) + 1):
            t = k / RATE_HZ
            stamp = EPOCH_NS + int(round(t * 1e9))
            for topic, value in (
                ("/belt_speed", belt_speed(t)),
                ("/moisture", moisture(t)),
                ("/feed_rate", 200.0),
            ):
                writer.write_message(topic, schema, {"data": value}, stamp, stamp)
        writer.finish()
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
