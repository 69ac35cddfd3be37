"""The 886 study's measures on known particles and grids: the build-up is what in the chute
moves slower than STILL, the rock box's share of it is what lies in its box, and the
high-energy contacts' centroid is the count-weighted mean of their cells' centres."""

import json

import numpy as np
import pytest

import dem_twin
from dem_twin.reproduce.chute_886 import SHELF_Z, BuildUp, contacts

FINES = {
    "density": 4000.0,
    "youngs_modulus": 5e7,
    "poisson_ratio": 0.25,
    "restitution": 0.1,
    "friction": 0.7,
}


def test_build_up_is_the_still_material_in_the_chute(tmp_path):
    # (position, velocity): in the chute or not, still or not, on the rock box or not.
    cases = [
        ((1.2, 0.0, -1.7), (0.0, 0.0, 0.0), "box"),  # retained on the shelf
        ((1.1, 0.3, -1.5), (0.05, 0.0, 0.0), "box"),  # creeping on the bed
        ((0.3, 0.0, -2.8), (0.0, 0.0, -0.02), "still"),  # stuck on the spoon
        ((0.6, 0.0, -0.5), (2.5, 0.0, -3.0), "moving"),  # the stream
        ((0.0, 0.0, -3.6), (0.0, 0.0, 0.0), "outside"),  # on the receiving belt
    ]
    radii = [0.02, 0.025, 0.03, 0.02, 0.025]
    parts = [
        {"position": list(p), "velocity": list(v), "radius": r, "material": "fines"}
        for (p, v, _), r in zip(cases, radii, strict=True)
    ]
    twin = dem_twin.Twin(
        {"gravity": [0, 0, 0], "materials": {"fines": FINES}, "particles": parts}, device="cpu"
    )
    build = BuildUp(tmp_path / "series.jsonl")
    build(twin)
    build(twin)
    row = build.rows[-1]
    lines = (tmp_path / "series.jsonl").read_text().splitlines()
    assert [json.loads(line) for line in lines] == build.rows  # each part's row, as it comes
    p = twin.particles()
    mass = {round(r, 4): m for r, m in zip(p["radius"], p["mass"], strict=True)}
    m = np.array([4000.0 * 4.0 / 3.0 * np.pi * r**3 for r in radii])
    assert [mass[round(r, 4)] for r in radii] == pytest.approx(m.tolist(), rel=1e-5)
    kinds = [c[2] for c in cases]
    still = np.array([k in ("box", "still") for k in kinds])
    assert row["held_kg"] == pytest.approx(m[:4].sum(), rel=1e-5)
    assert row["build_up_kg"] == pytest.approx(m[still].sum(), rel=1e-5)
    assert row["rock_box_kg"] == pytest.approx(m[:2].sum(), rel=1e-5)
    x = np.array([c[0] for c in cases])
    centre = m[still] @ x[still] / m[still].sum()
    assert row["build_up_centre_m"] == pytest.approx(centre.tolist(), abs=1e-5)


def test_contacts_centroid_is_the_count_weighted_cell_centre(tmp_path):
    lower, cell = np.array([-0.8, -0.8, -4.0]), 0.1
    count = np.zeros((47, 16, 23), int)  # (z, y, x)
    energy = np.zeros(count.shape)
    count[20, 8, 19], energy[20, 8, 19] = 30, 9.0  # x 1.15, y 0.05, z -1.95
    count[25, 3, 10], energy[25, 3, 10] = 10, 1.0  # x 0.25, y -0.45, z -1.45
    np.savez(tmp_path / "grids.npz", lower=lower, cell_size=cell, pp_count=count,
             pp_energy=energy)  # fmt: skip
    c = contacts(tmp_path / "grids.npz")
    assert c["count"] == 40 and c["energy_J"] == pytest.approx(10.0)
    expected = (30 * np.array([1.15, 0.05, -1.95]) + 10 * np.array([0.25, -0.45, -1.45])) / 40
    assert c["centre_m"] == pytest.approx(expected.tolist(), abs=1e-9)
    assert c["above_shelf_m"] == pytest.approx(expected[2] - SHELF_Z, abs=1e-9)
    np.savez(tmp_path / "empty.npz", lower=lower, cell_size=cell, pp_count=0 * count,
             pp_energy=energy * 0)  # fmt: skip
    assert contacts(tmp_path / "empty.npz")["count"] == 0


def test_finer_parcels_keep_the_fines_bond_number():
    """20 mm parcels (scaled_parcels at 0.5) for the scene's 40 mm: a parcel's bridge force at
    contact, 2 pi R gamma cos(theta) (theta = 0; Willett et al. 2000), against its weight is
    the same, the scene holds the eight times as many parcels, and a high-energy contact is
    one of the same speed."""
    from dem_twin.reproduce.study import scaled_parcels, seeded_scene

    def bond(scene):
        r = scene.feeders[0].sizes.mean / 2
        weight = scene.feeders[0].density * 4 / 3 * np.pi * r**3 * 9.81
        return 2 * np.pi * r * scene.liquid.surface_tension / weight

    path = "config/scenes/chute_886.yaml"
    coarse = seeded_scene(path, 1, {"fines": 6.0})
    fine = scaled_parcels(seeded_scene(path, 1, {"fines": 6.0}), 0.5)
    assert fine.feeders[0].sizes.mean == pytest.approx(0.02)
    assert fine.feeders[0].sizes.maximum == pytest.approx(coarse.feeders[0].sizes.maximum / 2)
    assert bond(fine) == pytest.approx(bond(coarse), rel=1e-12)
    assert fine.solver.particle_capacity >= 8 * coarse.solver.particle_capacity
    # A high-energy contact is the same speed's: the threshold follows the parcel's mass.
    assert fine.grid.pp_threshold == pytest.approx(coarse.grid.pp_threshold / 8)
    # The study's other cases run the scene as shipped (their committed runs stay repeatable).
    same = scaled_parcels(seeded_scene(path, 1, {"fines": 6.0}), 1.0)
    assert (same.feeders, same.solver, same.liquid) == (
        coarse.feeders,
        coarse.solver,
        coarse.liquid,
    )


def test_a_run_cut_off_counts_in_the_time_table_as_far_as_it_got(tmp_path):
    """A run folder without figures.json (cut off by a device call's limit) is read from its
    run.json and series.jsonl; the time table gives each case's mass at each time over its
    seeds, leaves the cut-off run out where it did not get, and fits the growth over the span
    every run reached: series growing at 10 and 20 kg/s against a feed of 100 kg/s give 0.1
    and 0.2."""
    from dem_twin.reproduce.chute_886 import load_run, time_table

    def series(rate, end, offset=0.0):
        times = np.arange(0.25, end + 1e-9, 0.25)
        return [{"time_s": t, "held_kg": offset + rate * t, "build_up_kg": rate * t,
                 "fed_kg": 100.0 * t} for t in times]  # fmt: skip

    cut = tmp_path / "wet_6_parcels_20_seed1"
    cut.mkdir()
    what = {"design": "wet_6_parcels_20", "seed": 1, "device": "cuda", "duration_s": 14.0,
            "steady_after_s": 8.75}  # fmt: skip
    (cut / "run.json").write_text(json.dumps(what))
    (cut / "series.jsonl").write_text("".join(json.dumps(r) + "\n" for r in series(20.0, 12.0)))
    short = load_run(cut)
    assert short["cut_off_s"] == pytest.approx(12.0) and len(short["series"]) == 48
    full = [
        {"design": "wet_6", "seed": s, "steady_after_s": 9.0, "series": series(10.0, 14.0, o)}
        for s, o in ((1, 0.0), (2, 4.0))
    ]
    brief = {**short, "seed": 2, "series": series(30.0, 9.5), "cut_off_s": 9.5}  # 0.5 s in
    lines = time_table({"wet_6": full, "wet_6_parcels_20": [short, brief]}, "wet_6")
    row = {line.split(" | ")[0].lstrip("| "): line.split(" | ")[1:] for line in lines}
    # A run cut off 0.5 s into its steady part sets no span and has no growth: 0.2 is seed 1's.
    assert "held: growth / feed over 9-12 s" in row
    assert row["held at 2 s [kg]"][0].startswith("22 +- 2")  # 20 and 24 kg
    assert row["held at 13.75 s [kg]"][1] == "-"  # the cut-off run never got there
    assert row["held: growth / feed over 9-12 s"][0].startswith("0.1 +- ")
    assert float(row["build-up: growth / feed over 9-12 s"][1]) == pytest.approx(0.2)


def test_a_run_cut_off_early_or_half_written_is_read_for_what_it_holds(tmp_path):
    """A run killed mid-line keeps its whole rows; one cut off before its steady part has no
    growth (a dash, not a zero that reads as no growth); one with no rows is a clear error;
    a report of cut-off runs alone still gives the time table."""
    from dem_twin.reproduce.chute_886 import load_run, time_table, write_report

    def folder(name, end, tail=""):
        d = tmp_path / name
        d.mkdir()
        what = {"design": name, "seed": 1, "device": "cpu", "duration_s": 14.0,
                "steady_after_s": 9.0, "surface_tension_N_m": 3.64}  # fmt: skip
        (d / "run.json").write_text(json.dumps(what))
        rows = [{"time_s": t, "held_kg": 10.0 * t, "build_up_kg": 5.0 * t, "fed_kg": 100.0 * t,
                 "rock_box_kg": 5.0 * t, "build_up_centre_m": [1.0, 0.0, -1.7]}
                for t in np.arange(0.25, end + 1e-9, 0.25)]  # fmt: skip
        (d / "series.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows) + tail)
        return d

    killed = load_run(folder("wet_6", 12.0, tail='{"time_s": 12.2'))
    early = load_run(folder("wet_8", 5.0))
    assert killed["cut_off_s"] == pytest.approx(12.0) and early["cut_off_s"] == pytest.approx(5.0)
    lines = time_table({"wet_6": [killed], "wet_8": [early]}, "wet_6")
    growth = next(line for line in lines if line.startswith("| held: growth"))
    assert growth.split(" | ")[1:3] == ["0.1", "-"]  # 10 kg/s against 100: 0.1; none: a dash
    report = write_report([killed, early])
    assert "No run reached its end" in report and "wet_8 seed 1 on cpu at 5 of 14 s" in report
    (tmp_path / "none").mkdir()
    with pytest.raises(ValueError, match="did not finish its first part"):
        load_run(tmp_path / "none")


def test_a_variant_is_reported_against_the_case_it_varies(tmp_path):
    """The 20 mm parcels at 6 wt % differ from the 6 wt % case in their size alone: the report
    sets them against it (held 30 against 20 kg/s: +50 % at 2 s), not against the 2 wt % base
    of the moisture table (where 30 against 10 kg/s would mix the size with the moisture)."""
    from dem_twin.reproduce.chute_886 import load_run, write_report

    def folder(name, rate):
        d = tmp_path / name
        d.mkdir()
        what = {"design": name, "seed": 1, "device": "cpu", "duration_s": 14.0,
                "steady_after_s": 9.0, "surface_tension_N_m": 3.64}  # fmt: skip
        (d / "run.json").write_text(json.dumps(what))
        rows = [{"time_s": t, "held_kg": rate * t, "build_up_kg": rate * t, "fed_kg": 100.0 * t}
                for t in np.arange(0.25, 10.0 + 1e-9, 0.25)]  # fmt: skip
        (d / "series.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
        return load_run(d)

    report = write_report([folder("wet_2", 10.0), folder("wet_6", 20.0),
                           folder("wet_6_parcels_20", 30.0)])  # fmt: skip
    moisture, variants = report.split("The variants' held-up mass")
    assert "wet_6 against wet 2" in moisture and "parcels" not in moisture.split("|", 1)[1]
    row = next(line for line in variants.splitlines() if line.startswith("| held at 2 s"))
    assert row.split(" | ")[1:3] == ["40", "60"]
    assert row.split(" | ")[3].startswith("+20 (+50 %)")


def test_finished_variants_stand_against_the_case_they_vary():
    """The committed runs: the finished 20 mm run against the three 40 mm runs at 6 wt %, its
    build-up at the end against their mean (worked out here from the figures); without the
    6 wt % case, the variants stand alone, set against neither the 2 wt % base nor each other."""
    from pathlib import Path

    from dem_twin.reproduce.chute_886 import load_run, write_report

    runs = Path(dem_twin.__file__).parent.parent / "docs" / "reports" / "seed" / "chute_886_runs"
    forty = [load_run(runs / f"wet_6_seed{s}") for s in (1, 2, 3)]
    twenty, dry = load_run(runs / "wet_6_parcels_20_seed3"), load_run(runs / "wet_2_seed1")
    variants = write_report([dry, *forty, twenty]).split("each against the case it varies:")[1]
    row = next(line for line in variants.splitlines() if line.startswith("| build-up (slower"))
    mean = np.mean([r["build_up_kg_end"] for r in forty])
    change = twenty["build_up_kg_end"] - mean
    assert row.split(" | ")[3].startswith(f"{change:+.3g} ({100 * change / mean:+.0f} %)")
    unscaled = {**twenty, "design": "wet_6_unscaled"}
    alone = write_report([dry, twenty, unscaled])
    assert "wet_6_parcels_20 against" not in alone and "against wet 6 unscaled" not in alone


def test_a_rerun_into_a_folder_starts_from_nothing(tmp_path):
    """The last run's figures and series in a run folder go when a run is prepared there, so
    a rerun that is cut off cannot pass for the old one."""
    from dem_twin.reproduce.chute_886 import prepare

    (tmp_path / "figures.json").write_text("{}")
    (tmp_path / "series.jsonl").write_text('{"time_s": 1.0}\n')
    prepare("wet_6", 2, 14.0, 9.0, "cpu", tmp_path)
    assert not (tmp_path / "figures.json").exists()
    assert (tmp_path / "series.jsonl").read_text() == ""
    assert json.loads((tmp_path / "run.json").read_text())["seed"] == 2
