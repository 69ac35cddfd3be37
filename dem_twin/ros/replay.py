"""``dem-twin replay BAG``: re-simulate a recording offline, as fast as possible.

The recording carries what a replay needs: the scene bundled with its meshes, the node's
parameters, every input as received, and the status messages that tie output stamps to
simulated time. Each input is applied at the simulated instant it took effect in the recorded
run; the new recording holds the same inputs and the replay's outputs (stamped in simulated
time). On the CPU two replays of one bag are identical. ``--scene`` replays the same plant
inputs through another design; given several times, through each of them at once, as worlds
of one solver (``worlds.Worlds``), each into a folder of its own (``<k>_<scene>/`` in the
replay's folder) with what its replay alone would give, bit for bit on the CPU.

The replay's folder (``--out``; default ``BAG_replay/`` in the working directory) holds the new
recording, ``replay.mcap``, and the files ``dem-twin run --out`` writes (summary.json, grids,
wear, flows, maps), so ``dem-twin compare`` takes replays as it takes runs.
"""

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from dem_msgs.msg import TwinStatus

from ..helptext import first_paragraph
from ..live import INPUTS, LiveTwin
from ..sinks.bag_inputs import unpack_scene
from ..twin import Twin
from .bag import APPLIED, WindowWriter
from .messages import TOPICS, seconds_of

GRID, STATUS = f"/dem_twin/{TOPICS['grid']}", f"/dem_twin/{TOPICS['status']}"


def read_bag(path: Path) -> dict:
    """Attachments, parameters, inputs [(stamp s, name, value, raw, log ns)], the status
    pairs (stamp s, simulated s) and the windows' end stamps [s] of a recording."""
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        attachments = {a.name: a.data for a in reader.iter_attachments()}
        info = next((m.metadata for m in reader.iter_metadata() if m.name == "dem_twin"), {})
        if "parameters.yaml" not in attachments or "scene.yaml" not in attachments:
            raise ValueError(f"{path}: not a dem_twin recording (no scene or parameters)")
        parameters = yaml.safe_load(attachments["parameters.yaml"])
        topics = {f"{APPLIED}/{n}": n for n in INPUTS}
        inputs, status = [], []
        # Window ends are the grids' stamps: no need to decode the grids themselves.
        grids = reader.iter_messages(topics=[GRID])
        windows = [message.publish_time * 1e-9 for _, _, message in grids]
        for _, channel, message, decoded in reader.iter_decoded_messages(topics=[*topics, STATUS]):
            if channel.topic == STATUS:
                status.append((seconds_of(decoded.header.stamp), decoded.sim_time))
            else:
                name = topics[channel.topic]
                inputs.append(
                    (
                        message.publish_time * 1e-9,
                        name,
                        decoded.data,
                        message.data,
                        message.log_time,
                    )
                )
    if not status:
        raise ValueError(f"{path}: no /dem_twin/status messages to map stamps to simulated time")
    return {
        "source": str(path),
        "attachments": attachments,
        "parameters": parameters,
        "inputs": inputs,
        "status": status,
        "windows": sorted(windows),
        "offline": info.get("mode") == "offline",
    }


def to_sim_time(stamps, status) -> np.ndarray:
    """Simulated time [s] of stamps, interpolated between the status messages (their offset
    shifts when a live run drops lag) and extrapolated at the recorded offset beyond."""
    s = np.array(sorted(status))
    offset = s[:, 0] - s[:, 1]
    return np.asarray(stamps, float) - np.interp(stamps, s[:, 0], offset)


def replay(bag: Path, out: Path, scene=None, device: str = "cpu") -> dict:
    """Replay ``bag`` into the folder ``out`` (see the module's docstring); ``scene``: a scene
    file, or several (then one summary each under ``designs``)."""
    data = read_bag(bag)
    params = data["parameters"]
    scenes = [] if scene is None else [scene] if isinstance(scene, str | Path) else list(scene)
    with tempfile.TemporaryDirectory() as tmp:
        if not scenes:
            scenes = [unpack_scene(data["attachments"], Path(tmp))]
        if len(scenes) == 1:
            twin = Twin(scenes[0], device=device)
        else:
            from ..worlds import Worlds

            twin = Worlds(scenes, device=device)[0]
        if not data["offline"]:
            twin.step(1)  # as the node's configure does
        live = LiveTwin(twin, realtime=False, window=params["window"], belt=params["belt"] or None)
        for name in INPUTS:
            live.inputs[name].low, live.inputs[name].high = params[f"{name}_range"]
        if len(scenes) == 1:
            return _run(live, data, [out], scenes, params)[0]
        outs = [out / f"{k}_{Path(s).stem}" for k, s in enumerate(scenes)]
        return {"designs": _run(live, data, outs, scenes, params)}


def _run(live: LiveTwin, data: dict, outs: list[Path], scenes: list, params: dict) -> list:
    from ..sinks.files import FileSink
    from .bag import NodeBag

    twins = [live.twin, *live.others]
    each = []
    for twin, out, scene in zip(twins, outs, scenes, strict=True):
        files = FileSink(out)
        files.open(twin.sink_meta())
        recording = out / "replay.mcap"
        info = {"replay_of": data["source"], "mode": "replay"}
        bag = NodeBag(str(recording), scene, params, info)
        writer = WindowWriter(bag, twin, params["frame_id"], TwinStatus.MODE_REPLAY)
        each.append((twin, out, files, recording, bag, writer))
    twin = live.twin
    inputs = data["inputs"]
    applied = to_sim_time([i[0] for i in inputs], data["status"]) if inputs else []
    # Windows end where the recorded run's did (the live loop's, or an offline run's reports);
    # without recorded windows, every ``window`` seconds, to the last status.
    ends = list(to_sim_time(data["windows"], data["status"])) if data["windows"] else []
    if not ends:
        last = max(s for _, s in data["status"])
        ends = list(np.arange(1, int(last / params["window"] + 1e-9) + 1) * params["window"])
    windows, start = 0, twin.time
    rejections: dict[str, int] = {}
    # Where a window ends on the step an input took effect at, the window goes first, as in
    # the node (windows close inside a tick, inputs apply at the next one).
    events = sorted(
        [(int(round(t / twin.dt)), 0, None) for t in ends]
        + [(int(round(t / twin.dt)), 1, k) for k, t in enumerate(applied)]
    )
    for target, kind, k in events:
        if target > twin.state.step_count:
            twin.step(target - twin.state.step_count)
        if kind == 0:
            for world, _, files, _, _, writer in each:
                frame = world.frame()
                writer.write(frame, start, twin.time, live)
                files.write(frame)
            windows, start = windows + 1, twin.time
            continue
        _, name, value, raw, log_ns = inputs[k]
        reason = live.offer(name, value)
        if reason:
            rejections[reason] = rejections.get(reason, 0) + 1
        topic = f"/{params[f'{name}_topic'].lstrip('/')}"
        now = int(round(twin.time * 1e9))  # the replay runs on simulated time
        for *_, bag, _ in each:
            bag.input(name, topic, raw, now, log_ns, now)
    results = []
    for world, out, files, recording, bag, _ in each:
        bag.close()
        summary = files.close() if windows else {}
        results.append(
            {
                "recording": str(recording),
                "files": str(out),
                "scene": world.scene.name,
                "simulated_s": float(world.time),
                "windows": windows,
                "inputs": len(inputs),
                "rejected": sum(rejections.values()),
                "rejections": rejections,
                "anomaly_warnings": summary.get("anomaly_warnings", []),
            }
        )
    return results


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="dem-twin replay", description=first_paragraph(__doc__))
    parser.add_argument("bag", type=Path, help="a dem_twin MCAP recording")
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        help="folder for replay.mcap and the run's files (default BAG_replay/ here)",
    )
    parser.add_argument(
        "--scene",
        type=Path,
        action="append",
        default=None,
        help="replay through this scene; repeated: through each at once, as worlds",
    )
    parser.add_argument("--device", default="cpu", help="cpu or cuda (default cpu)")
    args = parser.parse_args(argv)
    out = args.out or Path.cwd() / f"{args.bag.stem}_replay"
    try:
        result = replay(args.bag, out, args.scene, args.device)
    except (OSError, ValueError) as exc:
        print(f"dem-twin replay: {exc}", file=sys.stderr)
        return 2
    print(yaml.safe_dump(result, sort_keys=False), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
