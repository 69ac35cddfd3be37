"""The reproduction's measures against synthetic inputs of known answer: an elliptical impact
zone on an inclined plate, a falling stream of known mass flow and offset, and seed spreads."""

import math

import numpy as np
import pytest

from dem_twin.calibration.trials import Spread
from dem_twin.reproduce.measures import flux_centroid, impact_ellipse, load_centroid


def _plate(inclination_deg: float, size: float = 0.05):
    """A 3 m x 2 m plate of ``size`` patches, inclined from the horizontal, facing -x and up:
    its fall line ``down`` and horizontal ``across``."""
    t = math.radians(inclination_deg)
    down = np.array([-math.cos(t), 0.0, -math.sin(t)])
    across = np.array([0.0, 1.0, 0.0])
    normal = np.cross(across, down)
    u, v = np.meshgrid(np.arange(-1.0, 1.0, size), np.arange(-1.5, 1.5, size))
    u, v = u + size / 2, v + size / 2
    u, v = u.ravel(), v.ravel()
    origin = np.array([1.2, 0.0, -0.9])
    centres = origin + np.outer(u, down) + np.outer(v, across)
    return centres, u, v, normal, down, across


@pytest.mark.parametrize("angle", [0.0, 35.0, 90.0])
def test_impact_ellipse_recovers_a_gaussian_zone(angle):
    """Impact energy per area falling off as a Gaussian of standard deviations 0.2 m and 0.08 m
    about (0.13, -0.17) m in the plate (a patch centre; 20 mm patches), its long axis
    ``angle`` from the fall line: the zone at half the peak is the ellipse of semi-axes
    sigma * sqrt(2 ln 2) (0.235 and 0.094 m); recovered within half a patch (the zone's edge
    is resolved to a patch), its axis within 3 deg, its centre within 5 mm."""
    centres, u, v, normal, down, across = _plate(69.0, 0.02)
    a = math.radians(angle)
    du, dv = u - 0.13, v + 0.17
    along = du * math.cos(a) + dv * math.sin(a)
    side = -du * math.sin(a) + dv * math.cos(a)
    density = 900.0 * np.exp(-0.5 * ((along / 0.2) ** 2 + (side / 0.08) ** 2))
    patches = {
        "centre": centres,
        "normal": np.tile(normal, (len(u), 1)),
        "area": np.full(len(u), 0.02**2),
        "wall": np.array(["deflector_plate"] * len(u)),
        "impact_energy_per_m2": density,
    }
    zone = impact_ellipse(patches, "deflector_plate")
    half = math.sqrt(2 * math.log(2))
    assert zone.semi_axes[0] == pytest.approx(0.2 * half, abs=0.01)
    assert zone.semi_axes[1] == pytest.approx(0.08 * half, abs=0.01)
    assert zone.angle_deg == pytest.approx(angle, abs=3.0)
    expected = centres[0] + (0.13 - u[0]) * down + (-0.17 - v[0]) * across
    assert np.linalg.norm(zone.centre - expected) < 0.005
    # Half the peak holds 1 - 1/2 of a 2D Gaussian's energy: exp(-ln 2) = 0.5 lies outside.
    assert zone.energy_share == pytest.approx(0.5, abs=0.03)


def test_impact_ellipse_names_a_missing_wall():
    patches = {"wall": np.array(["hood"]), "impact_energy_per_m2": np.zeros(1)}
    with pytest.raises(ValueError, match="deflector_plate"):
        impact_ellipse(patches, "deflector_plate")


def test_flux_centroid_recovers_a_streams_mass_flow_and_offset():
    """A stream of 100 kg/s falling at 5 m/s, centred 0.3 m off in x, sampled in 60 snapshots
    with rebounding particles (moving up) that carry no flow down: the slab estimate returns
    the mass flow within 5 % and the centre within 1 cm."""
    rng = np.random.default_rng(5)
    mass, speed, flow, snapshots = 0.1, 5.0, 100.0, 60
    per_metre = flow / speed / mass  # particles per metre of stream
    pos, vel = [], []
    for _ in range(snapshots):
        n = rng.poisson(per_metre * 2.0)
        z = rng.uniform(-5.0, -3.0, n)
        x = rng.normal(0.3, 0.1, n)
        y = rng.normal(0.0, 0.15, n)
        pos.append(np.stack([x, y, z], 1))
        vel.append(np.tile([0.0, 0.0, -speed], (n, 1)))
        up = rng.uniform([-1, -0.5, -3.5], [1, 0.5, -3.3], (20, 3))  # rebounds, moving up
        pos.append(up)
        vel.append(np.tile([0.0, 0.0, 2.0], (20, 1)))
    p, v = np.concatenate(pos), np.concatenate(vel)
    samples = {"positions": p, "velocities": v, "masses": np.full(len(p), mass)}
    out = flux_centroid(samples, -3.45, 0.2, snapshots)
    assert out["mass_flow_kg_s"] == pytest.approx(flow, rel=0.05)
    assert out["x_m"] == pytest.approx(0.3, abs=0.01) and abs(out["y_m"]) < 0.01
    box = load_centroid(samples, (-2, -1, -5), (2, 1, -4), snapshots)
    assert box["mass_kg"] == pytest.approx(flow / speed, rel=0.05)  # 1 m of stream
    assert box["x_m"] == pytest.approx(0.3, abs=0.01)


def test_spread_differs_only_beyond_its_interval():
    """Three seeds each: means 2 and 11 with s.d. 1 differ (Welch t = 11, t95(3) = 4.3);
    means 2 and 2.5 do not (t = 0.61)."""
    a, b, c = Spread([1.0, 2.0, 3.0]), Spread([10.0, 11.0, 12.0]), Spread([1.5, 2.5, 3.5])
    assert a.error == pytest.approx(1 / math.sqrt(3))
    assert a.half_width == pytest.approx(4.30 / math.sqrt(3))
    assert a.differs_from(b) and not a.differs_from(c)


def test_a_single_seed_is_judged_against_the_other_sides_prediction_interval():
    """Two seeds that differ by 10 standard errors are larger than the spread (Welch, t of 1
    degree of freedom: 12.7). One seed against three is judged by the three's 95 % prediction
    interval for one more run: s 0.1, t(2 dof) 4.303, sqrt(1 + 1/3), so +-0.497 (Hahn and
    Meeker 1991, eq. 4.1); one seed against one has no spread, and the table says so."""
    from dem_twin.reproduce.tables import against

    base = Spread([10.0, 10.2])
    assert against(Spread([20.0, 20.2]), base).endswith("larger than the spread")
    assert against(Spread([10.1, 10.3]), base).endswith("within the spread")
    three = Spread([10.0, 10.1, 10.2])
    assert against(Spread([10.6]), three).endswith("larger than the spread (one seed against 3)")
    assert against(Spread([10.55]), three).endswith("within the spread (one seed against 3)")
    assert against(three, Spread([9.65])).endswith("within the spread (one seed against 3)")
    assert against(Spread([20.0]), Spread([10.0])).endswith("one seed: no spread to judge it by")
    assert against(base, Spread([20.0])).startswith("-9.9 (-50 %)")


def test_a_figure_a_run_does_not_have_is_left_out_of_the_table():
    """A microphone that heard nothing (None) is a dash, not a crash; the other seed's value
    stands alone."""
    from dem_twin.reproduce.tables import design_table

    runs = {"as_built": [{"mic": None}, {"mic": 60.0}], "option": [{"mic": None}, {"mic": None}]}
    lines = design_table(runs, (("mic [dB]", lambda r: r["mic"]),), "as_built")
    assert lines[-1] == "| mic [dB] | 60 | - | - |"


def test_a_run_cut_off_before_a_figure_is_left_out_of_its_comparison():
    """The seeds that reached a figure are compared as the cell shows them: a third run cut off
    before it (NaN) leaves two against three (10.0 and 10.2 against 20.0, 20.1 and 20.2: Welch,
    t of 1 degree of freedom, larger than the spread), not a dash."""
    import math

    from dem_twin.reproduce.tables import against

    three = Spread([20.0, 20.1, 20.2])
    assert against(Spread([10.0, 10.2, math.nan]), three) == against(Spread([10.0, 10.2]), three)
    assert against(Spread([10.0, 10.2, math.nan]), three).endswith("larger than the spread")
    assert against(Spread([math.nan]), three) == "-"
