"""Write a plant's inputs bag: what a plant sends on its three input topics at 10 Hz, each a
constant with an optional normal noise (a sensor's scatter).

Usage (from the repository root):
    .venv/bin/python tools/make_plant_bag.py OUT.mcap --belt-speed 2.86 --feed-rate 500 \\
        --moisture 5 [--duration 10] [--noise 0.01] [--seed 1]
"""

import argparse

import numpy as np
from mcap_ros2.writer import Writer

EPOCH_NS = 1_796_104_800 * 1_000_000_000  # 2026-12-01T06:00:00Z
RATE_HZ = 10


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("--belt-speed", type=float, required=True, help="[m/s]")
    parser.add_argument("--feed-rate", type=float, required=True, help="[t/h]")
    parser.add_argument("--moisture", type=float, required=True, help="[wt %%]")
    parser.add_argument("--duration", type=float, default=10.0, help="[s]")
    parser.add_argument("--noise", type=float, default=0.0, help="relative standard deviation")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    values = {"/belt_speed": args.belt_speed, "/moisture": args.moisture}
    values["/feed_rate"] = args.feed_rate
    with open(args.out, "wb") as f:
        writer = Writer(f)
        schema = writer.register_msgdef("std_msgs/msg/Float32", "float32 data\n")
        for k in range(int(args.duration * RATE_HZ) + 1):
            stamp = EPOCH_NS + k * 1_000_000_000 // RATE_HZ
            for topic, value in values.items():
                reading = value * (1.0 + args.noise * rng.standard_normal())
                writer.write_message(topic, schema, {"data": reading}, stamp, stamp)
        writer.finish()
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
