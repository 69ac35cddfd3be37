"""Belt speed from a wear strip (seed 8.4.1) against the ballistic path of a stream thrown off
a head pulley onto a vertical plate."""

import json
import math

import numpy as np
import pytest
import trimesh
import yaml
from mcap_ros2.writer import Writer

from dem_twin.calibration.belt_speed import bag_inputs, strip_from_points
from dem_twin.cli import main
from dem_twin.sinks.cdr import CdrEncoder
from dem_twin.sinks.mcap_run import start_recording

FLOAT32 = "std_msgs/msg/Float32"

G, R_BEAD, PLATE_X, PULLEY_R = 9.81, 0.01, 0.8, 0.1


def impact_height(speed: float) -> float:
    """Where a bead riding the belt at ``speed`` strikes the plate [m]: it leaves the pulley's
    top (v^2 > g (R + r)) at height r with velocity v along x, and touches the plate x = X
    when its centre reaches X - r, at the centre's height: r - g (X - r)^2 / (2 v^2)."""
    return R_BEAD - G * (PLATE_X - R_BEAD) ** 2 / (2 * speed**2)


def _rectangle(path, x, y, z):
    """A rectangle in the plane x = ``x`` spanning ``y`` and ``z`` [m]."""
    v = [[x, y[0], z[0]], [x, y[1], z[0]], [x, y[1], z[1]], [x, y[0], z[1]]]
    trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3]], process=False).export(path)
    return str(path)


def _scene(tmp_path):
    bead = {"density": 2500.0, "youngs_modulus": 5.0e6, "poisson_ratio": 0.3}
    bead.update(restitution=0.3, friction=0.6, rolling_friction=0.05)
    rubber = {**bead, "density": 1200.0, "friction": 0.8}
    steel = {**bead, "density": 7850.0, "friction": 0.4}
    scene = {
        "name": "throw",
        "gravity": [0, 0, -G],
        "solver": {"time_step": "auto", "time_step_factor": 0.05, "particle_capacity": 600},
        "materials": {"bead": bead, "rubber": rubber, "steel": steel},
        "belts": [
            {
                "name": "feed_belt",
                "material": "rubber",
                "centre": [-1.0, 0.0, 0.0],
                "direction": [1.0, 0.0, 0.0],
                "width_axis": [0.0, 1.0, 0.0],
                "length": 2.0,
                "width": 0.4,
                "speed": 3.0,
            }
        ],
        "cylinders": [
            {
                "name": "pulley",
                "material": "rubber",
                "centre": [0.0, 0.0, -PULLEY_R],
                "axis": [0.0, 1.0, 0.0],
                "radius": PULLEY_R,
                "length": 0.4,
                "follow_belt": "feed_belt",
            }
        ],
        "meshes": [
            {
                "name": "plate",
                "file": _rectangle(tmp_path / "plate.stl", PLATE_X, (-0.3, 0.3), (-1.2, 0.3)),
                "units": "m",
                "material": "steel",
            }
        ],
        "feeders": [
            {
                "name": "beads",
                "material": "bead",
                "mass_flow": 8.0,  # t/h: 30 sites an event, an event every 0.14 s
                "region": {"lower": [-1.9, -0.1, 0.012], "upper": [-1.84, 0.1, 0.035]},
                "on_belt": "feed_belt",
                "size": {"distribution": "fixed", "diameter": 2 * R_BEAD},
                "seed": 3,
            }
        ],
        "domain": {"lower": [-2.2, -0.5, -1.4], "upper": [1.0, 0.5, 0.5]},
        "outlets": [{"name": "below", "lower": [-2.2, -0.5, -1.4], "upper": [1.0, 0.5, -1.25]}],
        "sensors": {
            "impact_grid": {
                "lower": [0.6, -0.4, -1.3],
                "upper": [1.0, 0.4, 0.4],
                "cell_size": 0.1,
            },
            "patch_size": 0.01,
        },
    }
    path = tmp_path / "throw.yaml"
    path.write_text(yaml.safe_dump(scene))
    return path


def test_strip_geometry_from_points():
    """A band 0.4 m long along y and 0.04 m across z on the plane x = 0.8: centre, long axis
    and the across direction (z) as built."""
    y, z = np.meshgrid(np.linspace(-0.2, 0.2, 21), np.linspace(-0.47, -0.43, 5))
    points = np.stack([np.full(y.size, 0.8), y.ravel(), z.ravel()], axis=1)
    normals = np.tile([-1.0, 0.0, 0.0], (len(points), 1))
    strip = strip_from_points(points, np.ones(len(points)), normals)
    np.testing.assert_allclose(strip.centre, [0.8, 0.0, -0.45], atol=1e-12)
    assert abs(abs(strip.along @ [0, 1, 0]) - 1) < 1e-9
    assert abs(abs(strip.across @ [0, 0, 1]) - 1) < 1e-9
    assert strip.half_width == pytest.approx(0.02)


def _inputs_bag(path, belt_speeds, feed_rate):
    """A plant's inputs as it sends them: std_msgs/Float32 on /belt_speed and /feed_rate."""
    with open(path, "wb") as f:
        writer = Writer(f)
        schema = writer.register_msgdef("std_msgs/msg/Float32", "float32 data\n")
        for k, speed in enumerate(belt_speeds):
            stamp = 1_796_104_800_000_000_000 + k * 100_000_000
            for topic, value in (("/belt_speed", speed), ("/feed_rate", feed_rate)):
                writer.write_message(topic, schema, {"data": value}, stamp, stamp)
        writer.finish()
    return str(path)


def test_belt_speed_from_strip_matches_the_ballistic_path(tmp_path, capsys):
    """The strip is laid where beads at 2.6 m/s strike the plate by the ballistic path
    (-0.443 m); the search starts at the scene's 3.0 m/s and must find 2.6 m/s within
    0.05 m/s (17 mm of impact height), with the path's sensitivity, g (X - r)^2 / v^3 per
    m/s, within a quarter. The plant's bag says its belt runs at 2.86 m/s (a NaN among the
    readings, left out): the sensor reads 10 % over what the wear says."""
    true_speed = 2.6
    z = impact_height(true_speed)
    strip = _rectangle(tmp_path / "strip.stl", PLATE_X, (-0.2, 0.2), (z - 0.02, z + 0.02))
    out = tmp_path / "result.json"
    readings = [2.85, 2.87, float("nan"), 2.86, 2.86]
    bag = _inputs_bag(tmp_path / "plant.mcap", readings, 8.0)
    args = ["calibrate", "belt-speed", str(_scene(tmp_path)), "--strip", strip, "--bag", bag]
    args += ["--step", "-0.3", "--warmup", "1.2", "--span", "0.6", "--tolerance", "0.005"]
    code = main(args + ["--out", str(out)])
    result = json.loads(out.read_text())
    assert code == 0 and result["within_tolerance"], capsys.readouterr().out
    assert abs(result["belt_speed_m_s"] - true_speed) < 0.05
    sensitivity = 100 * G * (PLATE_X - R_BEAD) ** 2 / true_speed**3  # mm per 0.1 m/s
    assert result["sensitivity_mm_per_0.1_m_s"] == pytest.approx(sensitivity, rel=0.25)
    assert result["wall"] == "plate"
    assert all(r["anomalies"] == 0 for r in result["runs"])
    assert math.isclose(result["strip_centre_m"][2], z, abs_tol=1e-4)
    assert result["inputs_held"] == {"feed_rate": pytest.approx(8.0)}
    assert result["belt_speed_sensor_m_s"] == pytest.approx(2.86, abs=1e-3)
    assert result["sensor_over_wear"] == pytest.approx(1.1, abs=0.025)


def test_measured_zone_lies_on_the_ballistic_impact(tmp_path):
    """At 2.8 m/s the written impact zone is centred where the ballistic path strikes the
    plate (within a patch, 10 mm), across the stream's width (the feed spans y +- 0.1 m)."""
    strip, out = tmp_path / "zone.stl", tmp_path / "zone.json"
    args = ["calibrate", "belt-speed", str(_scene(tmp_path)), "--measure", "2.8"]
    args += ["--wall", "plate", "--write-strip", str(strip), "--out", str(out)]
    assert main(args + ["--warmup", "1.2", "--span", "0.6"]) == 0
    zone = json.loads(out.read_text())
    assert zone["zone_centroid_m"][2] == pytest.approx(impact_height(2.8), abs=0.01)
    mesh = trimesh.load(strip, force="mesh")
    assert mesh.bounds[0][0] == pytest.approx(PLATE_X) and mesh.bounds[1][0] == pytest.approx(
        PLATE_X
    )
    assert abs(mesh.centroid[2] - impact_height(2.8)) < 0.01
    assert mesh.bounds[1][1] - mesh.bounds[0][1] > 0.1


def test_bad_strip_or_bag_is_a_clear_error(tmp_path, capsys):
    """An empty strip mesh, a truncated bag and a bag without a scene each end the command
    with a message naming the file, not a traceback."""
    scene = str(_scene(tmp_path))
    bad = tmp_path / "strip.stl"
    bad.write_text("solid nothing\nendsolid\n")
    assert main(["calibrate", "belt-speed", scene, "--strip", str(bad)]) == 2
    assert "strip.stl" in capsys.readouterr().out
    good = _rectangle(tmp_path / "good.stl", PLATE_X, (-0.2, 0.2), (-0.5, -0.4))
    truncated = tmp_path / "cut.mcap"
    truncated.write_bytes(
        open(_inputs_bag(tmp_path / "whole.mcap", [2.8] * 5, 8.0), "rb").read()[:40]
    )
    assert main(["calibrate", "belt-speed", scene, "--strip", good, "--bag", str(truncated)]) == 2
    assert "cut.mcap" in capsys.readouterr().out
    plain = _inputs_bag(tmp_path / "plain.mcap", [2.8] * 5, 8.0)
    assert main(["calibrate", "belt-speed", "--strip", good, "--bag", plain]) == 2
    assert "plain.mcap bundles no scene" in capsys.readouterr().out


def test_a_twin_recording_gives_its_scene_and_applied_inputs(tmp_path):
    """A twin's recording (the scene bundled with its meshes, each input on the plant's topic
    and, as the twin applied it, on /dem_twin/applied/): the scene comes back with its mesh,
    and the applied series is preferred to the raw one (the twin's range check rejected the
    raw 99.0 reading, which it never applied)."""
    scene = _scene(tmp_path)
    recorder = start_recording(str(tmp_path / "twin.mcap"), scene, {"window": 1.0}, {})
    encode = CdrEncoder().encode
    for k, (raw, applied) in enumerate([(2.7, 2.7), (99.0, None), (2.9, 2.9)]):
        stamp = 1_796_104_800_000_000_000 + k * 10**8
        recorder.write("/belt_speed", FLOAT32, encode(FLOAT32, {"data": raw}), stamp, stamp)
        if applied is not None:
            data = encode(FLOAT32, {"data": applied})
            recorder.write("/dem_twin/applied/belt_speed", FLOAT32, data, stamp, stamp)
    recorder.close()
    out = tmp_path / "unpacked"
    out.mkdir()
    bundled, means = bag_inputs(tmp_path / "twin.mcap", out)
    assert means == {"belt_speed": pytest.approx(2.8, abs=1e-6)}
    loaded = yaml.safe_load(bundled.read_text())
    assert loaded["name"] == "throw"
    assert any(p.suffix == ".stl" for p in out.rglob("*"))
