"""The 886 head chute's rock box with wet fines (seed 8.4.3, lines 3696-3721): held-up mass
against moisture, where the build-up lies, and the high-energy particle-particle contacts.

The seed: the rock box shelf retains fines; "the moisture in the finer material products
allows the growth of the retained material to reach unacceptable proportions" (Fig. 172);
the wall records little energy under the build-up, "the rest of the energy is dissipated
between inter-particle contacts", and the high-energy contacts lie in "a high energy region
developing away from the shelf surface" (Fig. 174).

``run CASE``: config/scenes/chute_886.yaml with one feed seed, the fines at the case's
moisture (``wet_2`` ... ``wet_8``, wt %). The scene's parcels are 40 mm for 8 mm fines
(``COARSE`` = 5): a capillary bridge's force grows with the radius and a parcel's weight with
its cube, so at water's surface tension a parcel's cohesion against its weight (the granular
Bond number) would be 25 times too weak. The scene scales the surface tension by ``COARSE``^2,
which keeps the Bond number of the real fines (the coarse-graining rule of the
speed-against-error report, dem_twin/bench/speed_error.py); ``wet_6_unscaled`` divides it
back to water's, to show what the scaling does; ``wet_6_parcels_20`` runs 6 wt % as 20 mm
parcels (2.5 times the fines, eight times as many, the tension 2.5^2 times the fines' 2 x
water's, the same Bond number), to show what the parcels' size does to the figures (issue 24:
what parcels cost). Every ``EVERY`` s it records the mass in the chute (``CHUTE``: inside the
hood's plan, above the skirts' top) and the build-up (what in it moves slower than
``STILL``): its mass, the share on the rock box (``ROCK_BOX``) and its mass centroid, each
part's row also in the run folder's series.jsonl as it comes. Figures: the held-up and
build-up masses at the end and their growth over the steady span after ``--steady-after`` (a
line fitted, as a share of the feed rate), the outflow against the feed over the last
``LATE`` s, the rock box's share of the build-up,
the impact energy by wall, and the high-energy particle-particle contacts (the scene's
``pp_energy_threshold``) from the run's grids: their rate, energy, centroid and height above
the shelf. The run starts with an empty rock box, which first fills: at 400 t/h it takes
92-98 % of the feed over the first 4 s at every moisture (2026-12-24, one seed each), and a
box of 1.4 x 0.5 m holding a 38 deg bed above its 150 mm lip takes about 580 kg, 5 s of
the stream, which reaches it at 1.5 s; so the defaults run 14 s and take the figures after
9 s, the box full.

A run alone keeps its last part in its folder's checkpoint.npz (deleted once its figures are
out); ``run CASE --seed N --out DIR --resume`` goes on with a run cut off there (a device
call's limit, a session's end) to the figures it would have given unstopped.

``report RUNS...``: each case over its seeds, as markdown.
Geometry: meshes/chute_886/chute_886.md.
"""

import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..offline import ResumeError
from .hopper_1401 import late_outflow
from .study import (
    Prepared,
    run_figures,
    run_record,
    scaled_parcels,
    seeded_scene,
    study_main,
)
from .tables import anomaly_line, by_design, design_table, page_head

SCENE = "config/scenes/chute_886.yaml"
COARSE = 5.0
"""Parcel size over the real fines' size: 40 mm parcels (chute_886.yaml) for 8 mm (seed
Table 7)."""
CASES = {
    "wet_2": (2.0, True, 1.0),
    "wet_4": (4.0, True, 1.0),
    "wet_6": (6.0, True, 1.0),
    "wet_8": (8.0, True, 1.0),
    "wet_6_unscaled": (6.0, False, 1.0),
    "wet_6_parcels_20": (6.0, True, 0.5),
}
"""Case: (moisture [wt %], the scene's Bond-number scaling of the surface tension kept, parcel
size against the scene's 40 mm)."""
CHUTE = ((-0.7, -0.7, -3.3), (1.4, 0.7, 0.6))
"""The chute's inside [m]: the hood's plan (x, y) above the skirts' top (z)."""
ROCK_BOX = ((0.85, -0.7, -1.95), (1.4, 0.7, -1.0))
"""The rock box [m]: from 50 mm in front of its lip (x 0.9) to the impact wall, from the
shelf (z -1.9) to 0.36 m above the retained bed's top at the wall (-1.36)."""
SHELF_Z = -1.9
STILL = 0.1
"""Build-up: particles slower than this [m/s]."""
EVERY, LATE = 0.25, 1.5
TIMES = (2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 13.75)
"""The held-up mass's times in the report [s] (13.75: the last part before the default end)."""


class BuildUp:
    """The chute's contents after each part: held-up mass, build-up mass, its rock-box share
    and centroid; each row also appended to ``series`` (JSON lines) where given, so that a run
    cut off before its end still leaves its filling curve. ``resume``: a run going on from its
    checkpoint; the series' rows so far are kept, those of parts after the checkpoint (the
    run stopped before it saved them) dropped when the run gets there again."""

    def __init__(self, series: Path | None = None, resume: bool = False):
        self.series = series
        self.rows: list[dict] = series_rows(series) if resume and series is not None else []
        if series is not None and not resume:
            series.write_text("")  # a rerun's folder: none of the last run's rows

    def __call__(self, twin) -> None:
        again = [r for r in self.rows if r["time_s"] >= twin.time - 1e-9]
        if again:  # parts the run had done past its checkpoint before it stopped
            self.rows = self.rows[: len(self.rows) - len(again)]
            if self.series is not None:
                self.series.write_text("".join(json.dumps(r) + "\n" for r in self.rows))
        p = twin.particles()
        x, m = p["position"], p["mass"]
        inside = np.all((x >= CHUTE[0]) & (x <= CHUTE[1]), axis=1)
        still = inside & (np.linalg.norm(p["velocity"], axis=1) < STILL)
        box = still & np.all((x >= ROCK_BOX[0]) & (x <= ROCK_BOX[1]), axis=1)
        built = float(m[still].sum())
        centre = (m[still] @ x[still] / built).tolist() if built > 0 else [np.nan] * 3
        self.rows.append(
            {"time_s": twin.time, "held_kg": float(m[inside].sum()), "build_up_kg": built,
             "rock_box_kg": float(m[box].sum()), "build_up_centre_m": centre,
             "fed_kg": float(twin.diagnostics()["inserted_mass"])}
        )  # fmt: skip
        if self.series is not None:
            with self.series.open("a") as f:
                f.write(json.dumps(self.rows[-1]) + "\n")


def contacts(grids: Path) -> dict:
    """The high-energy particle-particle contacts in a run's grids.npz (over the summary's
    span): count, energy, count-weighted centroid of the cells they fall in and its height
    above the shelf."""
    with np.load(grids) as g:
        count, energy = g["pp_count"].astype(float), g["pp_energy"]
        lower, cell = np.asarray(g["lower"], float), float(g["cell_size"])
    total = count.sum()
    if total == 0:
        return {"count": 0, "energy_J": 0.0, "centre_m": [np.nan] * 3, "above_shelf_m": np.nan}
    # Grids are (z, y, x); each axis's share of the count, against its cell centres.
    shares = [count.sum(axis=axes) / total for axes in ((0, 1), (0, 2), (1, 2))]
    centre = [
        float(share @ (lower[k] + (np.arange(len(share)) + 0.5) * cell))
        for k, share in enumerate(shares)
    ]
    return {
        "count": int(total),
        "energy_J": float(energy.sum()),
        "centre_m": centre,
        "above_shelf_m": centre[2] - SHELF_Z,
    }


def _growth(rows: list[dict], key: str, after: float) -> float:
    late = [r for r in rows if r["time_s"] >= after - 1e-9]
    if len(late) < 2:
        return 0.0
    return float(np.polyfit([r["time_s"] for r in late], [r[key] for r in late], 1)[0])


def prepare(
    case: str, seed: int, duration: float, steady_after: float, device: str, out: Path,
    resume: bool = False,
):  # fmt: skip
    """One case with one feed seed (module docstring), ready to run alone or as a world; alone
    it keeps a checkpoint of its last part in its folder, which ``resume`` goes on from."""
    moisture, scaled, size = CASES[case]
    scene = scaled_parcels(seeded_scene(SCENE, seed, {"fines": moisture}), size)
    tension = scene.liquid.surface_tension / (1.0 if scaled else COARSE**2)
    scene.liquid = replace(scene.liquid, surface_tension=tension)
    what = {"design": case, "moisture_wt_pct": moisture, "surface_tension_N_m": tension,
            "parcel_scale": size, "seed": seed, "device": device, "duration_s": duration,
            "steady_after_s": steady_after}  # fmt: skip
    if resume:
        what = _resumed(out / "run.json", what)
    (out / "run.json").write_text(json.dumps(what))  # what a run cut off was (load_run)
    (out / "figures.json").unlink(missing_ok=True)  # a rerun's folder: nothing of the last run
    build = BuildUp(out / "series.jsonl", resume)

    def finish(summary: dict, start: float) -> dict:
        rows, s = build.rows, summary["run"]
        feed = _growth(rows, "fed_kg", steady_after)
        end = rows[-1]
        result = {
            **what,
            **run_record(seed, what["device"], duration, steady_after, start),
            "feed_t_per_h": 3.6 * feed,
            "late_outflow_t_per_h": late_outflow(out / "flows.csv", duration - LATE),
            "held_kg_end": end["held_kg"],
            "held_growth_share_of_feed": _growth(rows, "held_kg", steady_after) / max(feed, 1e-9),
            "build_up_kg_end": end["build_up_kg"],
            "build_up_growth_share_of_feed": _growth(rows, "build_up_kg", steady_after)
            / max(feed, 1e-9),
            "rock_box_share_of_build_up": end["rock_box_kg"] / max(end["build_up_kg"], 1e-9),
            "build_up_centre_m": end["build_up_centre_m"],
            "pp_contacts": contacts(out / "grids.npz"),
            "span_s": s["summary_span_s"],
            **run_figures(s, scene),
            "series": rows,
        }
        (out / "figures.json").write_text(json.dumps(result, indent=2))
        return result

    return Prepared(scene, Path(SCENE), out, duration, steady_after, EVERY, build, finish,
                    out / "checkpoint.npz", resume)  # fmt: skip


def _resumed(path: Path, what: dict) -> dict:
    """``what`` a run going on from its checkpoint is, checked against what it began as
    (``path``, its run.json): the same in everything but the device, where both are named."""
    try:
        began = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise ResumeError(f"{path}: cannot tell what the run cut off was ({exc})") from None
    for key, value in what.items():
        if key != "device" and began.get(key) != value:
            raise ResumeError(f"{path}: {key} {began.get(key)!r}, not {value!r}: another run")
    devices = dict.fromkeys([*began["device"].split(", "), what["device"]])
    return {**what, "device": ", ".join(devices)}


def load_run(folder: Path) -> dict:
    """A run folder's figures for the report: its figures.json, or for a run cut off before
    its end (no figures.json) what it was (run.json) and its series so far, with
    ``cut_off_s``, the time it reached."""
    figures = folder / "figures.json"
    if figures.exists():
        return json.loads(figures.read_text())
    rows = series_rows(folder / "series.jsonl")
    if not rows:
        raise ValueError(
            f"{folder}: no figures.json and no rows in series.jsonl: the run did not finish "
            "its first part"
        )
    run = json.loads((folder / "run.json").read_text())
    return {**run, "series": rows, "cut_off_s": rows[-1]["time_s"]}


def series_rows(series: Path) -> list[dict]:
    """A run's series.jsonl rows (none where it is missing), up to a last line half written
    as the run was killed."""
    rows = []
    for line in series.read_text().splitlines() if series.exists() else []:
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            break
    return rows


def _at(t: float, key: str):
    """A run's ``key`` in its series at time ``t`` (NaN where the run did not reach it)."""

    def get(r):
        rows = [row[key] for row in r["series"] if abs(row["time_s"] - t) < 1e-3]
        return rows[0] if rows else np.nan

    return get


GROWTH_SPAN = 2.0
"""Shortest steady span [s] a growth is fitted over."""


def _growth_to(start: float, end: float, key: str):
    """A run's growth of ``key`` from ``start`` to ``end`` [s], over its feed's."""

    def get(r):
        rows = [row for row in r["series"] if start - 1e-3 <= row["time_s"] <= end + 1e-3]
        if len(rows) < 2 or r["series"][-1]["time_s"] < end - 1e-3:  # cut off before the end
            return np.nan
        return _growth(rows, key, start) / max(_growth(rows, "fed_kg", start), 1e-9)

    return get


def time_table(by: dict[str, list[dict]], base: str, times=TIMES) -> list[str]:
    """Held-up and build-up mass at ``times`` for each case over its seeds (against ``base``),
    and their growth over the span every run's steady part reached; runs cut off count as far
    as they got."""
    runs = [r for rs in by.values() for r in rs]
    start = max(r["steady_after_s"] for r in runs)
    # The growth's span: to where every run that got GROWTH_SPAN s into its steady part got (a
    # run cut off before that end has no growth, a dash: a shorter span would fit noise).
    ends = [r["series"][-1]["time_s"] for r in runs]
    end = min((e for e in ends if e >= start + GROWTH_SPAN - 1e-3), default=start)
    rows = [(f"held at {t:g} s [kg]", _at(t, "held_kg")) for t in times]
    rows += [(f"build-up at {t:g} s [kg]", _at(t, "build_up_kg")) for t in times]
    span = f"{start:g}-{end:g} s"
    rows += [
        (f"held: growth / feed over {span}", _growth_to(start, end, "held_kg")),
        (f"build-up: growth / feed over {span}", _growth_to(start, end, "build_up_kg")),
    ]
    head = ["", "Held-up mass against time (every run, those cut off as far as they got):", ""]
    return head + design_table(by, tuple(rows), base)


def _per_s(key: str):
    return lambda r: r["pp_contacts"][key] / (r["span_s"][1] - r["span_s"][0])


ROWS = (
    ("feed [t/h]", lambda r: r["feed_t_per_h"]),
    ("outflow over the last 1.5 s [t/h]", lambda r: r["late_outflow_t_per_h"]),
    ("held in the chute at the end [kg]", lambda r: r["held_kg_end"]),
    ("held: growth / feed", lambda r: r["held_growth_share_of_feed"]),
    ("build-up (slower than 0.1 m/s) at the end [kg]", lambda r: r["build_up_kg_end"]),
    ("build-up: growth / feed", lambda r: r["build_up_growth_share_of_feed"]),
    ("build-up on the rock box (share)", lambda r: r["rock_box_share_of_build_up"]),
    ("build-up centroid x [m]", lambda r: r["build_up_centre_m"][0]),
    ("build-up centroid z [m]", lambda r: r["build_up_centre_m"][2]),
    ("high-energy p-p contacts [1/s]", _per_s("count")),
    ("their energy [J/s]", _per_s("energy_J")),
    ("their centroid x [m]", lambda r: r["pp_contacts"]["centre_m"][0]),
    ("their height above the shelf [m]", lambda r: r["pp_contacts"]["above_shelf_m"]),
    ("impact energy, impact wall [J]", lambda r: r["wall_impact_energy_J"]["impact_wall"]),
    ("impact energy, rock box shelf [J]", lambda r: r["wall_impact_energy_J"]["rock_box"]),
    ("impact energy, spoon [J]", lambda r: r["wall_impact_energy_J"]["spoon"]),
)


VARIANT_BASE = "wet_6"
"""The case the variants (another parcel size, the tension unscaled) differ from alone."""


def _split(by: dict[str, list[dict]]) -> tuple[dict, dict]:
    """The moisture cases, and the variants after the case they vary (where it ran)."""
    plain = {c: rs for c, rs in by.items() if CASES[c][1:] == (True, 1.0)}
    varied = {c: rs for c, rs in by.items() if c not in plain}
    if varied and VARIANT_BASE in plain:
        varied = {VARIANT_BASE: plain[VARIANT_BASE], **varied}
    return plain, varied


def write_report(runs: list[dict]) -> str:
    """Every moisture case over its seeds, against the 2 wt % case (or the first of ``CASES``
    that ran), then the variants against ``VARIANT_BASE`` alone (what one change does: a
    variant against another moisture, or against another variant, would mix two; where
    ``VARIANT_BASE`` did not run, the variants stand without a comparison); the held-up mass
    against time likewise; runs cut off before their end (``load_run``) in the time tables
    only."""

    def grouped(rs):
        by = by_design(rs, "wet_2")
        return {c: by[c] for c in CASES if c in by}

    done = [r for r in runs if "cut_off_s" not in r]
    by, every = grouped(done), grouped(runs)
    tension = "; ".join(f"{c} {rs[0]['surface_tension_N_m']:.3g} N/m" for c, rs in every.items())
    note = f" Growth: a line fitted over that span. Surface tension: {tension}."
    title = "886 rock box: held-up mass against moisture"
    (plain, varied), (plain_all, varied_all) = _split(by), _split(every)
    if done:
        lines = page_head(title, done, by, next(iter(plain), VARIANT_BASE), note)
        if plain:
            lines += design_table(plain, ROWS, next(iter(plain)))
        if varied:
            lines += ["", "The variants, each against the case it varies:", ""]
            lines += design_table(varied, ROWS, VARIANT_BASE)
        lines += ["", anomaly_line(done)]
    else:
        lines = [f"# {title}", "", "No run reached its end: the held-up mass only." + note]
    if plain_all:
        lines += time_table(plain_all, next(iter(plain_all)))
    if varied_all:
        lines += ["", "The variants' held-up mass against time, each against the case it varies:"]
        lines += time_table(varied_all, VARIANT_BASE)[2:]
    cut = [r for r in runs if "cut_off_s" in r]
    if cut:
        lines += ["", "Cut off before their end (in the time tables only): " + "; ".join(
            f"{r['design']} seed {r['seed']} on {r['device']} at {r['cut_off_s']:.4g} of "
            f"{r['duration_s']:g} s" for r in cut) + "."]  # fmt: skip
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    options = {
        "--duration": (14.0, "simulated s"),
        "--steady-after": (9.0, "figures cover the time after this [s] (the box full)"),
    }
    keys = ("design", "build_up_kg_end", "build_up_growth_share_of_feed")
    return study_main(
        argv, __spec__.name, __doc__, CASES, options, None, keys, write_report, load_run, prepare,
        resumable=True,
    )  # fmt: skip


if __name__ == "__main__":
    raise SystemExit(main())
