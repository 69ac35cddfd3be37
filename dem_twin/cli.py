"""The ``dem-twin`` command."""

import argparse
import json
import logging
import sys


def _demo(args) -> int:
    """The live twin end to end: the node on the demo scene, driven by the demo bag."""
    from .ros.demo import run

    return run(args.duration, args.device, args.out)


def _run(args) -> int:
    return _run_scene(
        args.scene,
        args.duration,
        args.device,
        args.report_every,
        args.out,
        args.steady_after,
        args.record,
        args.rrd,
    )


def _run_scene(
    path,
    duration: float,
    device: str,
    report_every: float,
    out=None,
    steady_after=0.0,
    record=None,
    rrd=None,
) -> int:
    from . import SceneError, Twin
    from .offline import run_offline

    try:
        twin = Twin(path, device=device)
    except (SceneError, ValueError) as exc:
        print(f"dem-twin: {exc}", file=sys.stderr)
        return 2
    r = twin.time_step_report
    print(
        f"scene {twin.scene.name} ({path}) on {device}: dt {twin.dt:.3e} s "
        f"(contact time {r.contact_time:.3e} s, stable limit {r.stable_limit:.3e} s)"
    )
    summary = run_offline(
        twin,
        path,
        duration,
        device,
        report_every,
        out,
        steady_after,
        record,
        rrd,
        progress=lambda line: print(line, flush=True),
    )
    summary.pop("run", None)
    print(json.dumps(summary, indent=2))
    return 0


def main(argv=None) -> int:
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    parser = argparse.ArgumentParser(prog="dem-twin", description="DEM digital twin of chutes")
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser(
        "demo", help="the live twin: the node on the demo transfer point, driven by a bag"
    )
    demo.add_argument(
        "--duration", type=float, default=5.0, help="simulated seconds (the bag lasts 5)"
    )
    demo.add_argument("--device", default="cpu", help="cpu or cuda")
    demo.add_argument("--out", default=None, help="folder for the files (bags/demo_<time>/)")
    demo.set_defaults(func=_demo)
    p = sub.add_parser("run", help="run a scene offline for a simulated duration")
    p.add_argument("scene", help="scene YAML file")
    p.add_argument("--out", default=None, help="write grids, wear, flows, maps here")
    p.add_argument(
        "--steady-after",
        type=float,
        default=0.0,
        help="summary figures cover only the time after this [s] (steady flow)",
    )
    p.add_argument(
        "--record",
        nargs="?",
        const="",
        default=None,
        help="record an MCAP (default bags/dem_twin_<UTC time>.mcap), replayable",
    )
    p.add_argument("--rrd", default=None, help="save a rerun recording to this .rrd file")
    p.add_argument("--duration", type=float, default=4.0, help="simulated seconds")
    p.add_argument("--device", default="cpu", help="cpu or cuda")
    p.add_argument("--report-every", type=float, default=0.5, help="simulated seconds")
    p.set_defaults(func=_run)
    sub.add_parser(
        "bench",
        help="throughput on a dense bed; 'bench live SCENE': the live loop's real-time "
        "factor; 'bench liggghts': against LIGGGHTS; 'bench speed-error SCENE...': speed "
        "against error; 'bench soak SCENE': a long run with memory sampled "
        "(dem-twin bench [live|liggghts|speed-error|soak] -h)",
        add_help=False,
    )
    sub.add_parser(
        "sound-calibrate",
        help="microphone efficiency from one measured level (dem-twin sound-calibrate -h)",
        add_help=False,
    )
    sub.add_parser(
        "repose", help="angle of repose of a material (dem-twin repose -h)", add_help=False
    )
    sub.add_parser(
        "node", help="the live twin as a ROS 2 node (dem-twin node --ros-args ...)", add_help=False
    )
    sub.add_parser(
        "play", help="publish a bag's messages to ROS (dem-twin play -h)", add_help=False
    )
    sub.add_parser(
        "sweep",
        help="a design study: every combination of a spec's variants as a Ray task "
        "(dem-twin sweep -h)",
        add_help=False,
    )
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["node"]:
        from .ros.node import main as node_main

        return node_main(argv[1:])
    if argv[:1] == ["replay"]:
        from .ros.replay import main as replay_main

        return replay_main(argv[1:])
    if argv[:1] == ["play"]:
        from .ros.play import main as play_main

        return play_main(argv[1:])
    if argv[:2] == ["bench", "live"]:
        from . import bench_live

        bench_live.main(argv[2:])
        return 0
    if argv[:2] == ["bench", "liggghts"]:
        from . import bench_liggghts

        bench_liggghts.main(argv[2:])
        return 0
    if argv[:2] == ["bench", "soak"]:
        from . import bench_soak

        bench_soak.main(argv[2:])
        return 0
    if argv[:2] == ["bench", "speed-error"]:
        from . import speed_error

        return speed_error.main(argv[2:])
    if argv[:1] == ["bench"]:
        from . import bench

        bench.main(argv[1:])
        return 0
    if argv[:1] == ["sweep"]:
        from .sweep import main as sweep_main

        return sweep_main(argv[1:])
    if argv[:1] == ["compare"]:
        from .sinks.compare import compare_main

        return compare_main(argv[1:])
    if argv[:1] == ["sound-calibrate"]:
        from .sinks import sound

        return sound.main(argv[1:])
    if argv[:1] == ["calibrate"]:
        from .calibration.calibrate import calibrate_main

        return calibrate_main(argv[1:])
    if argv[:1] == ["repose-report"]:
        from .calibration.report import report_main

        return report_main(argv[1:])
    if argv[:1] == ["repose"]:
        from .calibration.cli import repose_main

        return repose_main(argv[1:])
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
