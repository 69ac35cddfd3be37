"""The roll feeder and segregation plate dry and wet (seed 1.5-1.6, 7.3, 8.4.2; lines 620-715,
3518-3530, 3722-3747): clumping, where the wear ridge forms, and the deflectors' effect.

The seed: the raw mix impacts the plate "in one specific region causing a high intensity
energy transfer"; the wear there cuts "a ridge which hinders the movement of the material
down the inclined plate", where "the material compacts and therefore tends to stick" (670);
moisture makes the mix bond and clump; two deflector plates in the stream "may significantly
reduce the high intensity contact interaction and spread the impact energy over a larger
surface area" (Fig. 177).

``run CASE``: the 0.5 m slice (config/scenes/roll_feeder.yaml, or roll_feeder_deflectors.yaml
for the ``deflectors_*`` cases) with one feed seed, the raw mix at the case's moisture (0, 1
or 5 wt %; the library's calibration is at 4). Every ``EVERY`` s after ``--steady-after`` it
takes the particles in the free curtain (off the roll, above the plate, not touching either:
``curtain``) and groups them into clumps: particles whose surfaces are within ``GAP`` of
their mean radius are one clump (contacts and short liquid bridges; ``clumps``). Figures:
the clump size an average kilogram of the curtain is in (particles; 1 for a curtain of
single particles), the share of the curtain's mass in clumps of ``BIG`` particles or more;
along the plate's slope from its top edge, the wear-rate profile (patches averaged across the
slice in ``BIN`` m bins) and where it peaks (the ridge), the impact zone's centroid (impact
power weighted); the plate's total impact energy and peak patch impact power, the deflectors'
impact energy, the outflow and the microphone's level.

``report RUNS...``: each case over its seeds, against the dry as-built case.
Geometry: meshes/roll_feeder/roll_feeder.md.
"""

import json
import math
import time
from pathlib import Path

import numpy as np

from .study import log_progress, run_figures, run_record, scaled_parcels, seeded_scene, study_main
from .tables import anomaly_line, by_design, design_table, page_head

SCENES = {"as_built": "config/scenes/roll_feeder.yaml",
          "deflectors": "config/scenes/roll_feeder_deflectors.yaml"}  # fmt: skip
CASES = {
    f"{prefix}{name}": (design, moisture, 1.0)
    for design, prefix in (("as_built", ""), ("deflectors", "deflectors_"))
    for name, moisture in (("dry", 0.0), ("wet_1", 1.0), ("wet_5", 5.0))
} | {"dry_parcels_12": ("as_built", 0.0, 0.5)}
"""Case: (design, raw mix moisture [wt %], parcel size against the scene's 25 mm).
``dry_parcels_12`` runs the dry mix as 12.5 mm parcels (1.56 times the 8 mm mix against the
scene's 3.1, eight times as many; ``study.scaled_parcels``): what the parcels' size does to
the figures (issue 24: what parcels cost)."""
ROLL_RADIUS = 0.6
PLATE_TOP, PLATE_FOOT = np.array([0.3, -0.75]), np.array([1.5044, -2.0877])
"""The roll's radius about the y axis and the plate's top edge and foot (x, z) [m]
(meshes/roll_feeder/roll_feeder.md)."""
GAP, BIG = 0.1, 4
EVERY, BIN = 0.25, 0.05


def _plate_frame() -> tuple[np.ndarray, np.ndarray]:
    """The plate's down-slope unit vector and its outward normal (x, z)."""
    d = (PLATE_FOOT - PLATE_TOP) / np.linalg.norm(PLATE_FOOT - PLATE_TOP)
    return d, np.array([-d[1], d[0]]) * np.sign(d[0])  # normal up and away from the plate


def curtain(position: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Which particles fly free between the roll and the plate: in front of the roll's axis
    (x > 0), clear of the roll's surface and above the plate's plane, each by more than a
    radius, and above the plate's foot."""
    x, z = position[:, 0], position[:, 2]
    d, n = _plate_frame()
    rel = np.column_stack([x, z]) - PLATE_TOP
    above = rel @ n > 2.0 * radius
    off_roll = np.hypot(x, z) > ROLL_RADIUS + 2.0 * radius
    return (x > 0.0) & above & off_roll & (z > PLATE_FOOT[1]) & (z < 0.0)


def clumps(position: np.ndarray, radius: np.ndarray, gap: float = GAP) -> np.ndarray:
    """A clump label per particle: particles whose surfaces lie within ``gap`` times their
    mean radius are joined (transitively)."""
    n = len(radius)
    labels = np.arange(n)
    if n < 2:
        return labels
    pairs = []
    for start in range(0, n, 512):
        block = slice(start, min(start + 512, n))
        dist = np.linalg.norm(position[block, None, :] - position[None, :, :], axis=2)
        reach = (radius[block, None] + radius[None, :]) * (1.0 + 0.5 * gap)
        i, j = np.nonzero((dist < reach) & (np.arange(n)[None, :] > np.arange(n)[block, None]))
        pairs.append(np.column_stack([i + start, j]))
    pairs = np.vstack(pairs)
    while len(pairs):
        low = np.minimum(labels[pairs[:, 0]], labels[pairs[:, 1]])
        before = labels.copy()
        np.minimum.at(labels, pairs[:, 0], low)
        np.minimum.at(labels, pairs[:, 1], low)
        labels = labels[labels]  # follow each label to its own label
        if np.array_equal(labels, before):
            break
    return labels


class Curtain:
    """Clump sizes in the curtain at each part after ``after`` s: per sample the particles'
    masses and the size (particles) of the clump each is in."""

    def __init__(self, after: float):
        self.after = after
        self.masses: list[np.ndarray] = []
        self.sizes: list[np.ndarray] = []

    def __call__(self, twin) -> None:
        if twin.time <= self.after:
            return
        p = twin.particles()
        free = curtain(p["position"], p["radius"])
        labels = clumps(p["position"][free], p["radius"][free])
        counts = np.bincount(labels, minlength=len(labels))
        self.masses.append(p["mass"][free])
        self.sizes.append(counts[labels])

    def figures(self) -> dict:
        m = np.concatenate(self.masses) if self.masses else np.zeros(0)
        size = np.concatenate(self.sizes) if self.sizes else np.zeros(0)
        total = m.sum()
        return {
            "curtain_samples": int(len(m)),
            "clump_size_by_mass": float(m @ size / total) if total else math.nan,
            "share_in_big_clumps": float(m[size >= BIG].sum() / total) if total else math.nan,
        }


def plate_profile(patches: dict, wall: str = "segregation_plate", bin_m: float = BIN) -> dict:
    """Along the plate's slope from its top edge: the wear rate and impact power per m^2
    averaged over the patches in each bin (area weighted), the wear ridge (the wear
    profile's peak) and the impact-power weighted centroid [m]; the plate's own peak patch
    impact power [W/m^2] (the run's peak patch may lie on a deflector)."""
    on = patches["wall"] == wall
    centre, area = patches["centre"][on], patches["area"][on]
    d, _ = _plate_frame()
    s = (centre[:, [0, 2]] - PLATE_TOP) @ d
    length = float(np.linalg.norm(PLATE_FOOT - PLATE_TOP))
    edges = np.arange(0.0, length + bin_m, bin_m)
    which = np.clip(np.digitize(s, edges) - 1, 0, len(edges) - 2)
    area_bin = np.bincount(which, area, minlength=len(edges) - 1)
    out = {"edges_m": edges.round(4).tolist()}
    for key in ("wear_rate", "impact_power_per_m2"):
        value = np.bincount(which, patches[key][on] * area, minlength=len(edges) - 1)
        with np.errstate(invalid="ignore", divide="ignore"):
            out[key] = np.where(area_bin > 0, value / area_bin, 0.0).tolist()
    wear = np.array(out["wear_rate"])
    power = patches["impact_power_per_m2"][on] * area
    centres = 0.5 * (edges[1:] + edges[:-1])
    out["ridge_m"] = float(centres[int(np.argmax(wear))]) if wear.max() > 0 else math.nan
    out["impact_centroid_m"] = float(power @ s / power.sum()) if power.sum() > 0 else math.nan
    out["peak_W_per_m2"] = float(patches["impact_power_per_m2"][on].max()) if on.any() else 0.0
    return out


def run(case: str, seed: int, duration: float, steady_after: float, device: str, out: Path):
    """One case with one feed seed (module docstring); returns its figures."""
    from ..offline import run_offline
    from ..twin import Twin

    design, moisture, size = CASES[case]
    path = Path(SCENES[design])
    scene = scaled_parcels(seeded_scene(path, seed, {"fines": moisture}), size)
    twin = Twin(scene, device=device)
    sampler = Curtain(steady_after)
    start = time.perf_counter()
    summary = run_offline(
        twin,
        path,
        duration,
        device,
        EVERY,
        out,
        steady_after,
        progress=log_progress,
        on_part=sampler,
    )
    s = summary["run"]
    with np.load(out / "patches.npz") as f:
        patches = {k: f[k] for k in f.files}
    figures = run_figures(s, scene)
    walls = figures["wall_impact_energy_J"]
    result = {
        "design": case,
        "moisture_wt_pct": moisture,
        "parcel_scale": size,
        **run_record(seed, device, duration, steady_after, start),
        **sampler.figures(),
        "plate": plate_profile(patches),
        **figures,
        "deflectors_impact_energy_J": sum(v for w, v in walls.items() if "deflector" in w),
    }
    (out / "figures.json").write_text(json.dumps(result, indent=2))
    return result


ROWS = (
    ("clump size by mass, curtain [particles]", lambda r: r["clump_size_by_mass"]),
    (f"curtain mass in clumps of {BIG}+ [share]", lambda r: r["share_in_big_clumps"]),
    ("wear ridge, from the plate's top [m]", lambda r: r["plate"]["ridge_m"]),
    ("impact centroid, from the plate's top [m]", lambda r: r["plate"]["impact_centroid_m"]),
    ("plate impact energy [J]", lambda r: r["wall_impact_energy_J"]["segregation_plate"]),
    ("deflectors' impact energy [J]", lambda r: r["deflectors_impact_energy_J"]),
    ("peak patch impact power, all walls [W/m^2]", lambda r: r["peak_patch_W_per_m2"]),
    ("peak patch impact power, plate [W/m^2]", lambda r: r["plate"]["peak_W_per_m2"]),
    ("wear hot spot [mm/year]", lambda r: r["wear_hot_spot_mm_per_year"]),
    ("mic_plate [dB]", lambda r: r["sound_dB"]["mic_plate"]),
    ("to the strand [t/h]", lambda r: r["outlet_t_per_h"]["to_strand"]),
)


def write_report(runs: list[dict]) -> str:
    """Every case over its seeds, against the dry as-built case."""
    by = by_design(runs, "dry")
    by = {c: by[c] for c in CASES if c in by}
    title = "Roll feeder and segregation plate: dry and wet, with and without the deflectors"
    lines = page_head(title, runs, by, "dry")
    lines += design_table(by, ROWS, "dry")
    lines += ["", anomaly_line(runs)]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    options = {
        "--duration": (6.0, "simulated s"),
        "--steady-after": (2.0, "figures cover the time after this [s]"),
    }
    keys = ("design", "clump_size_by_mass", "share_in_big_clumps")
    return study_main(argv, __spec__.name, __doc__, CASES, options, run, keys, write_report)


if __name__ == "__main__":
    raise SystemExit(main())
