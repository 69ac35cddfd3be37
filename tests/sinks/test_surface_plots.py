"""The wear map's unwrapped plates: a wall bent at a crease comes apart into its plates while
a rolled liner stays one, and a plate flattened onto its own plane is tiled by its patches'
pieces, whose areas sum to the plate's, wherever the patch grid meets it at an angle."""

import numpy as np
import pytest

from dem_twin.core.patches import build_layout
from dem_twin.outputs import display_mesh
from dem_twin.sinks.surface_plots import flattened, plates, unwrapped

SIZE = 0.1


def _rotation(about_y: float, about_z: float) -> np.ndarray:
    a, b = np.radians(about_y), np.radians(about_z)
    ry = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    rz = np.array([[np.cos(b), -np.sin(b), 0], [np.sin(b), np.cos(b), 0], [0, 0, 1]])
    return rz @ ry


def _rectangle(length: float, width: float, rotation: np.ndarray) -> np.ndarray:
    c = np.array([[0, 0, 0], [length, 0, 0], [length, width, 0], [0, width, 0]]) @ rotation.T
    return np.array([[c[0], c[1], c[2]], [c[0], c[2], c[3]]])


def _patches(triangles: np.ndarray) -> dict:
    walls = np.zeros(len(triangles), int)
    lay = build_layout(triangles, walls, SIZE)
    vertices, faces, patch = display_mesh(triangles, walls, lay)
    return {"size": lay.size, "centre": lay.centre, "normal": lay.normal, "area": lay.area,
            "wall": lay.wall, "wall_kinds": ["mesh"], "display_vertices": vertices,
            "display_faces": faces, "display_patch": patch}  # fmt: skip


def _area(triangles_2d: np.ndarray) -> float:
    a, b, c = triangles_2d[:, 0], triangles_2d[:, 1], triangles_2d[:, 2]
    cross = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    return float(0.5 * np.abs(cross).sum())


@pytest.mark.parametrize("about_y, about_z", [(0.0, 0.0), (33.0, 0.0), (33.0, 21.0)])
def test_a_flat_plate_flattened_is_tiled_by_its_patches(about_y, about_z):
    """A 1.25 x 0.85 m plate, level or tilted 33 deg and turned 21 deg against the patch
    grid: its pieces cover 1.0625 m^2 flat, every piece has a patch of the plate (all but
    slivers under 1 % of the area have pieces), and the flattened plate spans its own length
    and width."""
    patches = _patches(_rectangle(1.25, 0.85, _rotation(about_y, about_z)))
    members = np.arange(len(patches["area"]))
    pieces, owner = flattened(patches, members)
    assert _area(pieces) == pytest.approx(1.25 * 0.85, rel=1e-9)
    assert set(owner.tolist()) <= set(members.tolist())
    undrawn = np.setdiff1d(members, owner)  # slivers no piece's centre falls in
    assert patches["area"][undrawn].sum() < 0.01 * patches["area"].sum()
    span = pieces.reshape(-1, 2).max(axis=0)  # the plane's axes: the patches' principal axes
    assert sorted(span.tolist()) == pytest.approx([0.85, 1.25], abs=0.005)


def test_a_crease_parts_the_plates_and_a_rolled_liner_stays_one():
    """An L of two plates at 90 deg is two plates; a quarter-round liner of 1 m radius in 24
    facets (3.75 deg each) is one, though its ends differ by 90 deg."""
    flat = _rectangle(1.0, 0.6, np.eye(3))
    wall = _rectangle(1.0, 0.6, _rotation(-90.0, 0.0))  # up from the first plate's edge x = 0
    assert len(np.unique(plates(_patches(np.concatenate([flat, wall]))))) == 2
    angles = np.radians(np.linspace(0.0, 90.0, 25))
    arc = np.column_stack([np.cos(angles), np.zeros_like(angles), np.sin(angles)])
    tris = []
    for a, b in zip(arc[:-1], arc[1:], strict=True):
        w = np.array([0.0, 0.6, 0.0])
        tris += [[a, b, b + w], [a, b + w, a + w]]
    assert len(np.unique(plates(_patches(np.array(tris))))) == 1


def test_unwrapped_draws_the_loaded_plates(tmp_path):
    """Of the L's two plates, only the loaded one is drawn, named by its wall and its
    centre."""
    patches = _patches(
        np.concatenate([_rectangle(1.0, 0.6, np.eye(3)), _rectangle(1.0, 0.6, _rotation(-90, 0))])
    )
    on_flat = np.abs(patches["normal"][:, 2]) > 0.9
    values = np.where(on_flat, 1.0 + patches["centre"][:, 0], 0.0)
    drawn = unwrapped(patches, values, "W/m^2", ["back_wall"], tmp_path / "u.png", "test")
    assert drawn == ["back_wall at (0.5, 0.3, 0.0) m"]  # a wall of two plates: named by place
    assert (tmp_path / "u.png").stat().st_size > 0


def test_one_plate_of_two_is_flattened_alone():
    """Of the L's patches, those of the floor alone: their pieces cover the floor's 0.6 m^2
    and no piece of the wall."""
    patches = _patches(
        np.concatenate([_rectangle(1.0, 0.6, np.eye(3)), _rectangle(1.0, 0.6, _rotation(-90, 0))])
    )
    floor = np.flatnonzero(np.abs(patches["normal"][:, 2]) > 0.9)
    pieces, owner = flattened(patches, floor)
    assert _area(pieces) == pytest.approx(0.6, rel=1e-9)
    assert set(owner.tolist()) <= set(floor.tolist())
