"""Write the blockage demo's bags: a plant's inputs and its own sensors, normal and blocked.

The "plant" is the demo transfer (config/scenes/demo_transfer.yaml) run offline with another
feed seed than the twin's (an independent realisation of the same flow), at the demo's steady
inputs (feed belt 3.0 m/s, 4 wt %, 200 t/h). What its sensors would read is taken from that
run, window by window (0.25 s), and written as a plant sends it:
- the three inputs at 10 Hz, constant;
- a sound level meter per microphone at 4 Hz (/plant/sound/<mic>, dB(A)): the run's level,
  1 dB above the model's (the calibration's own error, which the online tracking must learn),
  with 0.5 dB of scatter;
- a belt scale on the receiving belt at 4 Hz (/plant/outflow, t/h): the run's outflow over the
  last second (a belt scale integrates), with 2 % of the feed as scatter.
bags/plant_normal.mcap is that alone. bags/plant_blockage.mcap is the same but for a blockage
from --block-at for --block-for seconds: nothing reaches the belt scale (0 t/h) and the levels
fall by 15 dB (the stream no longer strikes the plates; what remains is the plant's
background), while the feed goes on; then the chute runs clear again. The synthetic sensors
are a demo's stand-in for a plant's: they say so here.

Run from the repository root (about two minutes on a CPU): .venv/bin/python
tools/make_blockage_bag.py [--duration 10] [--block-at 5] [--block-for 2]
"""

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np
from mcap_ros2.writer import Writer

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from dem_twin import Twin  # noqa: E402
from dem_twin.scene import load_scene  # noqa: E402

EPOCH_NS = 1_796_104_800 * 1_000_000_000  # 2026-12-01T06:00:00Z
SCENE = ROOT / "config" / "scenes" / "demo_transfer.yaml"
INPUTS = {"/belt_speed": 3.0, "/moisture": 4.0, "/feed_rate": 200.0}
WINDOW, INPUT_HZ = 0.25, 10
CALIBRATION_ERROR_DB, SOUND_SCATTER_DB, SCALE_SCATTER = 1.0, 0.5, 0.02
BLOCKED_DROP_DB = 15.0


def plant_run(duration: float, seed: int) -> dict:
    """The plant: the demo scene with feed seed ``seed``; per window, its end [s], dB(A) per
    microphone and outflow [t/h]."""
    scene = load_scene(SCENE)
    scene.feeders[0] = dataclasses.replace(scene.feeders[0], seed=seed)
    twin = Twin(scene)
    steps = max(int(round(WINDOW / twin.dt)), 1)
    out = {"end": [], "outflow": [], **{m.name: [] for m in scene.microphones}}
    last = 0.0
    while twin.time < duration - 1e-9:
        twin.step(steps)
        frame = twin.frame()
        mass = sum(frame["diagnostics"]["outlet_mass"].values())
        out["end"].append(twin.time)
        out["outflow"].append((mass - last) / (steps * twin.dt) * 3.6)
        last = mass
        for mic in scene.microphones:
            out[mic.name].append(frame["sound_levels_a"][mic.name])
        print(f"plant t={twin.time:.2f} s", flush=True)
    return {k: np.array(v) for k, v in out.items()}


def write_bag(path: Path, run: dict, blocked_span: tuple | None, seed: int) -> None:
    rng = np.random.default_rng(seed)
    mics = [k for k in run if k not in ("end", "outflow")]
    with open(path, "wb") as f:
        writer = Writer(f)
        schema = writer.register_msgdef("std_msgs/msg/Float32", "float32 data\n")

        def put(topic, value, t):
            stamp = EPOCH_NS + int(round(t * 1e9))
            writer.write_message(topic, schema, {"data": float(value)}, stamp, stamp)

        duration = float(run["end"][-1])
        for k in range(int(duration * INPUT_HZ) + 1):
            for topic, value in INPUTS.items():
                put(topic, value, k / INPUT_HZ)
        for k, end in enumerate(run["end"]):
            blocked = blocked_span is not None and blocked_span[0] < end <= blocked_span[1]
            for mic in mics:
                level = run[mic][k] + CALIBRATION_ERROR_DB + rng.normal(0.0, SOUND_SCATTER_DB)
                put(f"/plant/sound/{mic}", level - (BLOCKED_DROP_DB if blocked else 0.0), end)
            second = run["outflow"][max(k - int(round(1.0 / WINDOW)) + 1, 0) : k + 1]
            flow = np.mean(second) + rng.normal(0.0, SCALE_SCATTER * INPUTS["/feed_rate"])
            put("/plant/outflow", 0.0 if blocked else max(flow, 0.0), end)
        writer.finish()
    print(f"wrote {path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=10.0, help="[s]")
    parser.add_argument("--block-at", type=float, default=5.0, help="[s]")
    parser.add_argument("--block-for", type=float, default=2.0, help="[s]")
    parser.add_argument("--seed", type=int, default=2, help="the plant's feed seed")
    parser.add_argument("--out", default=str(ROOT / "bags"))
    parser.add_argument(
        "--normal-only", action="store_true", help="write plant_normal.mcap alone (a long run)"
    )
    args = parser.parse_args()
    run = plant_run(args.duration, args.seed)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    write_bag(out / "plant_normal.mcap", run, None, args.seed)
    if not args.normal_only:
        span = (args.block_at, args.block_at + args.block_for)
        write_bag(out / "plant_blockage.mcap", run, span, args.seed)


if __name__ == "__main__":
    main()
