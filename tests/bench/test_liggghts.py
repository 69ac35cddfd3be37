"""The LIGGGHTS side-by-side benchmark's inputs, checked without LIGGGHTS (CI has none):
the same particles, materials, time step and skin go into its files, the heap column starts
without overlaps, and the heap angle is measured right on a cone of known slope."""

import numpy as np
import pytest

from dem_twin.bench import liggghts as bl
from dem_twin.bench.bed import LIME, STEEL, bed_particles


def test_input_script_carries_the_same_physics():
    script = bl.liggghts_input(2.0e-5, 0.002, 100, 200)
    assert "pair_style gran model hertz tangential history rolling_friction cdt" in script
    assert f"youngsModulus peratomtype {LIME.youngs_modulus} {STEEL.youngs_modulus}" in script
    mu_mixed = 0.5 * (LIME.friction + STEEL.friction)  # dem_twin's pair rule (mean)
    assert f"coefficientFriction peratomtypepair 2 {LIME.friction} {mu_mixed}" in script
    assert "timestep 2e-05" in script and "neighbor 0.002 bin" in script
    assert "run 100\nrun 200\n" in script


def test_data_file_holds_the_bed(tmp_path):
    pos, radius, tris = bed_particles(500)
    bl._write_case(tmp_path, pos, radius, tris)
    lines = (tmp_path / "bed.data").read_text().splitlines()
    assert "500 atoms" in lines
    bounds = np.array([[float(v) for v in line.split()[:2]] for line in lines if "lo " in line])
    atoms = np.array([line.split() for line in lines[lines.index("Atoms") + 2 :]], float)
    assert len(atoms) == 500 and np.all(atoms[:, 1] == 1)
    np.testing.assert_allclose(atoms[:, 2], 2 * radius, rtol=1e-8)
    np.testing.assert_allclose(atoms[:, 4:7], pos, atol=1e-9)
    corners = np.concatenate([atoms[:, 4:7], tris.reshape(-1, 3)])
    assert np.all(corners > bounds[:, 0]) and np.all(corners < bounds[:, 1])
    assert (tmp_path / "walls.stl").read_text().count("facet normal") == len(tris)


def test_heap_column_starts_without_overlaps():
    pos, radius, floor = bl.heap_particles(1500)
    assert len(pos) == 1500 and np.all(pos[:, 2] - radius > 0)
    d = np.linalg.norm(pos[:, None] - pos[None], axis=2) - radius[:, None] - radius[None]
    np.fill_diagonal(d, 1.0)
    assert d.min() > 0.0


@pytest.mark.parametrize("slope_deg", [20.0, 30.0])
def test_heap_angle_of_a_cone(slope_deg):
    """Spheres filling a cone of the given slope (every azimuth) measure that slope."""
    r, spacing = bl.RADIUS, 2.0 * bl.RADIUS
    base = 30 * r
    axis = np.arange(-base, base + spacing, spacing)
    x, y, z = (a.ravel() for a in np.meshgrid(axis, axis, np.arange(0, base, spacing) + r))
    inside = z + r <= np.tan(np.radians(slope_deg)) * (base - np.hypot(x, y))
    pos = np.stack([x, y, z], axis=1)[inside]
    angle = bl._heap_angle(pos, np.full(len(pos), r))
    assert angle["angle_deg"] == pytest.approx(slope_deg, abs=1.5)
