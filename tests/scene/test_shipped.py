"""The shipped plant scenes: every file loads, builds and runs on the CPU; the committed
meshes are what tools/make_meshes.py generates; design variants extend their base."""

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh
import yaml

import dem_twin
from dem_twin.scene import SceneError

ROOT = Path(__file__).parents[2]
SCENES = sorted((ROOT / "config" / "scenes").glob("*.yaml"))


@pytest.mark.parametrize("path", SCENES, ids=[p.stem for p in SCENES])
def test_shipped_scene_runs_a_few_steps(path):
    twin = dem_twin.Twin(path)
    twin.step(200)
    d = twin.diagnostics()
    state = twin.particles()
    assert np.isfinite(state["position"]).all() and np.isfinite(state["velocity"]).all()
    assert d["lost_mass"] == 0.0
    # Scenes start empty and fill from their feeders: by 200 steps the first parcels exist.
    assert d["particle_count"] > 0
    assert sum(f.mass_inserted for f in twin.feeders) > 0


def _generator():
    spec = importlib.util.spec_from_file_location("make_meshes", ROOT / "tools" / "make_meshes.py")
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    finally:
        sys.path.remove(str(ROOT / "tools"))
    return module


def test_committed_meshes_match_the_generator():
    """meshes/*.stl are reproducible from the script that documents their dimensions."""
    gen = _generator()
    assert {p.stem for p in (ROOT / "meshes").glob("*.stl")} == set(gen.BUILDERS)
    for name, build in gen.BUILDERS.items():
        committed = trimesh.load(ROOT / "meshes" / f"{name}.stl", process=False)
        built = build()
        np.testing.assert_allclose(
            np.sort(committed.triangles.reshape(-1, 9), axis=0),
            np.sort(built.triangles.reshape(-1, 9) * 1000.0, axis=0),
            atol=1e-2,  # mm, float32 STL
            err_msg=name,
        )


def test_variant_extends_its_base(tmp_path):
    """``extends``: mappings merge key by key, lists replace, mesh paths follow the base."""
    base_dir, variant_dir = tmp_path / "base", tmp_path / "variants"
    base_dir.mkdir()
    variant_dir.mkdir()
    v = np.array([[0, 0, 0], [1000, 0, 0], [1000, 1000, 0]], float)
    trimesh.Trimesh(v, [[0, 1, 2]], process=False).export(base_dir / "plate.stl")
    rock = {"density": 2600, "youngs_modulus": 5e7, "poisson_ratio": 0.25}
    base = {
        "name": "base",
        "materials": {"rock": {**rock, "restitution": 0.5, "friction": 0.5}},
        "meshes": [{"name": "plate", "file": "plate.stl", "material": "rock"}],
        "solver": {"time_step_factor": 0.05, "characteristic_velocity": 3.0},
    }
    (base_dir / "base.yaml").write_text(yaml.safe_dump(base))
    variant = {
        "extends": "../base/base.yaml",
        "name": "variant",
        "materials": {"rock": {"friction": 0.2}},
        "solver": {"time_step_factor": 0.1},
    }
    (variant_dir / "variant.yaml").write_text(yaml.safe_dump(variant))
    scene = dem_twin.load_scene(variant_dir / "variant.yaml")
    assert scene.name == "variant"
    assert scene.materials[0].friction == 0.2 and scene.materials[0].restitution == 0.5
    assert scene.solver.time_step_factor == 0.1 and scene.solver.characteristic_velocity == 3.0
    assert len(scene.walls[0].triangles) == 1  # the base's mesh, found from the variant
    (variant_dir / "loop.yaml").write_text("extends: loop.yaml\nname: loop\n")
    with pytest.raises(SceneError, match="extends itself"):
        dem_twin.load_scene(variant_dir / "loop.yaml")


def test_live_preset_is_the_reports_knobs_on_its_base():
    """chute_633_live.yaml is chute_633.yaml with the knobs of the live preset that the
    speed-against-error report picks (its rule: the fastest run within the live limits whose
    angle of repose neither moves by more than its error bar nor leaves its material's
    calibration tolerance), its lime calibrated again at that stiffness: if the report, the
    base or the library changes, the preset says so here instead of drifting from what the
    report measured."""
    import json

    from dem_twin.bench.speed_error_runs import apply_knobs, default_variants
    from dem_twin.scene.scene import scene_dict

    report = ROOT / "docs" / "reports" / "speed_error_cpu_long" / "speed_error.json"
    name = json.loads(report.read_text())["chute_633"]["live"]["name"]
    knobs = {v.name: v for v in default_variants(100.0, 0.025)}[name].knobs
    path = ROOT / "config" / "scenes" / "chute_633.yaml"
    base = dem_twin.load_scene(path)
    expected = dem_twin.load_scene(apply_knobs(scene_dict(path), knobs, base))
    live = dem_twin.load_scene(ROOT / "config" / "scenes" / "chute_633_live.yaml")
    assert live.solver.time_step_factor == expected.solver.time_step_factor
    for a, b in zip(live.materials, expected.materials, strict=True):
        assert a.name == b.name and a.youngs_modulus == pytest.approx(b.youngs_modulus)
    assert len(live.walls) == len(expected.walls) and live.feeders == expected.feeders
    # Its lime holds its angle at the preset's stiffness: a library entry calibrated (and
    # resolved) under the preset's own settings, which the loader checks against the scene.
    from dem_twin.scene.materials import library_entries

    lime = next(m for m in live.materials if m.name == "lime")
    entry = library_entries()["lime_live"]
    held = entry["calibration"]
    assert held["resolved"] and held["calibrated_for"]["youngs_modulus"] == lime.youngs_modulus
    assert held["calibrated_for"]["time_step_factor"] == live.solver.time_step_factor
    assert (
        lime.friction == entry["friction"] and lime.rolling_friction == entry["rolling_friction"]
    )
    # ... run as calibrated, not waved through: no accept_uncalibrated, and the cohesion its
    # heaps had (water's 0.0728 N/m times the entry's scale, at the entry's own size).
    raw = scene_dict(ROOT / "config" / "scenes" / "chute_633_live.yaml")
    assert "accept_uncalibrated" not in raw["materials"]["lime"]
    assert live.liquid.surface_tension == pytest.approx(0.0728 * entry["surface_tension_scale"])
