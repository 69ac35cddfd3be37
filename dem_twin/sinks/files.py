"""Per-run output files: grids and wear (npz), microphone levels and flows (csv), heat maps of
impact energy and wear on the geometry (PNG), and a summary (JSON)."""

import csv
import json
from pathlib import Path

import numpy as np

from ..core.wear import patch_map, triangle_wear

TONNES_PER_HOUR_PER_KG_S = 3.6


class FileSink:
    """Collects frames and writes the run's files into ``out`` on ``close``.

    ``steady_after`` [s]: the summary figures (grids, wear rates, mean sound levels, mass
    flow) cover only the frames after this time, so a chute that starts empty is judged in
    steady flow; the csv files keep every frame. A frame within half a time step of it (the
    meta's ``time_step``) is the frame at it: a part's end falls on whole steps, so the frame
    asked for at 9 s may come at 9.00002 s, and the span would otherwise begin a part early."""

    def __init__(self, out: Path, steady_after: float = 0.0):
        self.out = Path(out)
        self.steady_after = float(steady_after)
        self.meta: dict = {}
        self.rows: list[dict] = []
        self.last: dict | None = None
        self.start: dict | None = None  # the last frame at or before steady_after
        self.tolerance = 1e-9
        """[s]: how far after ``steady_after`` a frame still counts as at it."""

    def open(self, meta: dict) -> None:
        """``meta``: scene name, grid (lower, cell_size, shape), triangles [T, 3, 3] [m],
        triangle areas [m^2], outlet and microphone names, the time step [s]."""
        self.out.mkdir(parents=True, exist_ok=True)
        self.meta = meta
        self.tolerance = max(1e-9, 0.5 * float(meta.get("time_step", 0.0)))

    def write(self, frame: dict) -> None:
        self.rows.append(
            {
                "time": frame["time"],
                "outlet_mass": dict(frame["diagnostics"]["outlet_mass"]),
                "particles": frame["diagnostics"]["particle_count"],
                "sound_levels": dict(frame.get("sound_levels", {})),
                "sound_levels_a": dict(frame.get("sound_levels_a", {})),
                "sound_bands": dict(frame.get("sound_bands", {})),
                "impact_energy": float(frame["sensors"]["window"]["impact_energy"].sum())
                if "sensors" in frame
                else 0.0,
                "ke_profile": frame.get("ke_profile"),
            }
        )
        self.last = frame
        if frame["time"] <= self.steady_after + self.tolerance:
            self.start = {
                "time": frame["time"],
                "outlet_mass": dict(frame["diagnostics"]["outlet_mass"]),
                "cumulative": {
                    k: np.array(v, copy=True)
                    for k, v in frame.get("sensors", {}).get("cumulative", {}).items()
                },
            }

    def snapshot(self) -> tuple[dict, dict[str, np.ndarray]]:
        """What the sink holds so far, to continue a run from its checkpoint (``restore``):
        its rows (JSON values) and the steady span's start (its totals as arrays)."""
        rows = [{**r, "ke_profile": _listed(r["ke_profile"])} for r in self.rows]
        start = None if self.start is None else {k: self.start[k] for k in ("time", "outlet_mass")}
        cumulative = {} if self.start is None else self.start["cumulative"]
        return {"rows": rows, "start": start}, dict(cumulative)

    def restore(self, held: dict, cumulative: dict[str, np.ndarray]) -> None:
        """Continue from a ``snapshot`` (a run continued from its checkpoint): the rows so far
        and the span's start; the next frame written follows the last row."""
        self.rows = [{**r, "ke_profile": _arrays(r["ke_profile"])} for r in held["rows"]]
        start = held["start"]
        self.start = None if start is None else {**start, "cumulative": dict(cumulative)}

    def _cumulative(self) -> dict[str, np.ndarray]:
        """Sensor totals over the summary's span (after ``steady_after``)."""
        cum = self.last["sensors"]["cumulative"]
        if self.start is None:
            return cum
        return {k: v - self.start["cumulative"].get(k, 0) for k, v in cum.items()}

    def _span(self) -> tuple[float, float]:
        """(start, end) [s] of the summary's span."""
        return (0.0 if self.start is None else self.start["time"], self.last["time"])

    def close(self) -> dict:
        """Write every file; returns the summary."""
        if self.last is None:
            raise RuntimeError("no frame was written")
        start, end = self._span()
        if end <= start:
            raise RuntimeError(f"no frame after steady_after = {self.steady_after} s")
        summary = {
            "scene": self.meta["scene"],
            "simulated_s": self.last["time"],
            "frames": len(self.rows),
            "summary_span_s": [start, end],
            "files": {},
        }
        self._flows(summary)
        self._anomalies(summary)
        if "sensors" in self.last:
            self._grids(summary)
            self._wear(summary)
            self._microphones(summary)
            self._ke_profile(summary)
            self._patches(summary)
        path = self.out / "summary.json"
        summary["files"]["summary"] = path.name
        path.write_text(json.dumps(summary, indent=2))
        return summary

    def _flows(self, summary) -> None:
        names = list(self.meta["outlets"])
        path = self.out / "flows.csv"
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(
                ["time_s", "particles"]
                + [f"{n}_kg" for n in names]
                + [f"{n}_t_per_h" for n in names]
            )
            prev_t, prev = 0.0, dict.fromkeys(names, 0.0)
            for row in self.rows:
                dt = max(row["time"] - prev_t, 1e-12)
                rates = [
                    (row["outlet_mass"][n] - prev[n]) / dt * TONNES_PER_HOUR_PER_KG_S
                    for n in names
                ]
                w.writerow(
                    [row["time"], row["particles"]]
                    + [row["outlet_mass"][n] for n in names]
                    + rates
                )
                prev_t, prev = row["time"], row["outlet_mass"]
        summary["outlet_kg"] = self.rows[-1]["outlet_mass"]
        before = self.start["outlet_mass"] if self.start else dict.fromkeys(names, 0.0)
        start, end = self._span()
        span = end - start
        summary["outlet_t_per_h"] = {
            n: (self.rows[-1]["outlet_mass"][n] - before[n]) / span * TONNES_PER_HOUR_PER_KG_S
            for n in names
        }
        summary["files"]["flows"] = path.name

    def _anomalies(self, summary) -> None:
        """The run's anomalies (``health.AnomalyLog.summary``) and a line for each kind."""
        from ..health import anomaly_lines

        anomalies = self.last["diagnostics"].get("anomalies")
        if anomalies is not None:
            summary["anomalies"] = anomalies
            limit = self.meta.get("overlap_limit", 0.5)
            summary["anomaly_warnings"] = anomaly_lines(anomalies, limit)

    def _grids(self, summary) -> None:
        g = self.meta["grid"]
        nx, ny, nz = g["shape"]
        cum = self._cumulative()
        grids = {
            k: v.reshape(nz, ny, nx)
            for k, v in cum.items()
            if not k.startswith(("tri_", "wall_", "patch_")) and k != "outside_count"
        }
        path = self.out / "grids.npz"
        np.savez_compressed(path, lower=np.asarray(g["lower"]), cell_size=g["cell_size"], **grids)
        energy = grids["impact_energy"]
        peak = np.unravel_index(int(np.argmax(energy)), energy.shape)
        centre = np.asarray(g["lower"]) + (np.array(peak[::-1]) + 0.5) * g["cell_size"]
        summary.update(
            total_impact_energy_J=float(energy.sum()),
            peak_cell_energy_J=float(energy.max()),
            peak_cell_centre_m=centre.tolist(),
            impacts=int(grids["impact_count"].sum()),
        )
        summary["files"]["grids"] = path.name

    def _run_wear(self) -> dict[str, np.ndarray]:
        """Wear rates [mm/year] over the summary's span."""
        start, end = self._span()
        m = self.meta
        return triangle_wear(self._cumulative(), m["areas"], end - start, m["wear_coefficients"])

    def _wear(self, summary) -> None:
        cum = self._cumulative()
        wear = self._run_wear()
        count = len(self.meta["triangles"])
        walls = np.array(self.meta.get("triangle_walls", [""] * count), dtype=str)
        path = self.out / "wear.npz"
        np.savez_compressed(
            path,
            triangles=self.meta["triangles"],
            areas=self.meta["areas"],
            **{k: v[:count] for k, v in cum.items() if k.startswith("tri_")},
            archard_mm_per_year=wear["archard"],
            finnie_mm_per_year=wear["finnie"],
            wall=walls,
        )
        summary["walls"] = {
            str(name): {
                "impact_energy_J": float(cum["wall_impact_energy"][k]),
                "impacts": int(cum["wall_impact_count"][k]),
                "shear_work_J": float(cum["wall_shear_work"][k]),
            }
            for k, name in enumerate(self.meta["wall_names"])
        }
        if count and not self._has_wear_coefficients():
            summary["wear_note"] = (
                "no wear rates: no wall material has wear coefficients (set hardness with "
                "archard_coefficient or finnie_coefficient on the wall materials)"
            )
        summary["files"]["wear"] = path.name

    def _has_wear_coefficients(self) -> bool:
        """Whether any triangle's material can wear (hardness and a wear coefficient)."""
        c = self.meta["wear_coefficients"]
        return bool(np.any((c["hardness"] > 0) & ((c["archard"] > 0) | (c["finnie"] > 0))))

    def _microphones(self, summary) -> None:
        """microphones.csv (each window's overall, A-weighted and octave-band levels per
        microphone) and the summary's energy means of them over the steady span."""
        names = list(self.meta["microphones"])
        if not names:
            return
        bands = [f"{f:g}Hz" for f in self.meta["sound_band_hz"]]
        path = self.out / "microphones.csv"
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            header = ["time_s"]
            for n in names:
                header += [f"{n}_dB", f"{n}_dBA"] + [f"{n}_{b}_dB" for b in bands]
            w.writerow(header)
            for row in self.rows:
                line = [row["time"]]
                for n in names:
                    line += [row["sound_levels"].get(n, ""), row["sound_levels_a"].get(n, "")]
                    line += row["sound_bands"].get(n, [""] * len(bands))
                w.writerow(line)
        rows = [r for r in self.rows if r["time"] > self._span()[0]]
        summary["sound_levels_dB"] = _means(names, [[r["sound_levels"][n] for n in names]
                                                    for r in rows])  # fmt: skip
        summary["sound_levels_dBA"] = _means(names, [[r["sound_levels_a"][n] for n in names]
                                                     for r in rows])  # fmt: skip
        summary["sound_bands_dB"] = {
            n: _means(bands, [r["sound_bands"][n] for r in rows]) for n in names
        }
        summary["sound_band_hz"] = list(self.meta["sound_band_hz"])
        summary["sound_gain_db"] = self.meta["sound_gain_db"]
        summary["files"]["microphones"] = path.name

    def _ke_profile(self, summary) -> None:
        """Mean kinetic energy per particle against height over the summary's span (the
        seed's Graph 4): total energy and particle count per height bin, summed over the
        span's frames, then divided."""
        start = self._span()[0]
        profiles = [r["ke_profile"] for r in self.rows if r["time"] > start and r["ke_profile"]]
        total = np.sum([p["total"] for p in profiles], axis=0)
        count = np.sum([p["count"] for p in profiles], axis=0)
        path = self.out / "ke_profile.csv"
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["height_m", "mean_kinetic_energy_J", "mean_particles"])
            for h, e, n in zip(profiles[0]["centres"], total, count, strict=True):
                w.writerow([h, e / n if n else "", n / len(profiles)])
        summary["files"]["ke_profile"] = path.name

    def _patch_map(self) -> dict[str, np.ndarray]:
        """The wear map per surface patch over the summary's span (``core.wear.patch_map``):
        impact power [W/m^2] and energy [J/m^2], impacts, wear rates [mm/year]."""
        cum = self._cumulative()
        start, end = self._span()
        p = self.meta["patches"]
        return patch_map(p["area"], cum, cum, end - start, end - start, p["wear_coefficients"])

    def _patches(self, summary) -> None:
        """patches.npz, the patch hot spots in the summary and the pictures: the chute in 3D
        coloured by impact power and by wear rate per m^2, and its major plates unwrapped."""
        from .surface_plots import render_3d, unwrapped

        p = self.meta["patches"]
        if not len(p["area"]):
            return
        m = self._patch_map()
        cum = self._cumulative()
        count = len(p["area"])
        path = self.out / "patches.npz"
        np.savez_compressed(
            path,
            size=p["size"],
            centre=p["centre"],
            normal=p["normal"],
            area=p["area"],
            wall=np.array(self.meta["wall_names"], dtype=str)[p["wall"]],
            shear_work_J=cum["patch_shear_work"][:count],
            erosion_sum_J=cum["patch_erosion"][:count],
            noise_plate=cum["patch_noise_plate"][:count],
            noise_sphere_J=cum["patch_noise_sphere"][:count],
            span_s=np.subtract(*self._span()[::-1]),
            **{k: v for k, v in m.items()},
        )
        summary["files"]["patches"] = path.name
        chute = np.array(p["wall_kinds"])[p["wall"]] == "mesh"
        power = np.where(chute, m["impact_power_per_m2"], 0.0)
        summary["patch_size_m"] = p["size"]
        if power.max() > 0:
            hot = int(np.argmax(power))
            summary.update(
                peak_impact_power_W_per_m2=float(power[hot]),
                peak_impact_power_centre_m=p["centre"][hot].tolist(),
            )
        wear = np.where(chute, m["wear_rate"], 0.0)
        if self._has_wear_coefficients() and wear.max() > 0:
            hot = int(np.argmax(wear))
            summary.update(
                wear_hot_spot_mm_per_year=float(wear[hot]),
                wear_hot_spot_centre_m=p["centre"][hot].tolist(),
            )
        start, end = self._span()
        maps = [("energy_map", "impact_power", m["impact_power_per_m2"], "impact power [W/m^2]")]
        if self._has_wear_coefficients():
            maps.append(("wear_map", "wear_rate", m["wear_rate"], "wear rate [mm/year]"))
        particles = (self.last.get("particles") or {}).get("position")
        for name, short, values, label in maps:
            title = f"{self.meta['scene']}: {label}, t = {start:.2f}-{end:.2f} s"
            render_3d(p, values, label, self.out / f"{name}.png", title, particles)
            summary["files"][name] = f"{name}.png"
            flat = self.out / f"unwrapped_{short}.png"
            if unwrapped(p, values, label, self.meta["wall_names"], flat, title):
                summary["files"][f"unwrapped_{short}"] = flat.name


def _means(names: list[str], levels: list[list[float]]) -> dict[str, float | None]:
    """Mean level per name over windows [dB]: the energy average of the pressure squared (a
    silent window, -inf dB, counts as zero); None when every window was silent."""
    with np.errstate(divide="ignore"):
        mean = 10 * np.log10(np.mean(10 ** (np.array(levels, float).reshape(-1, len(names)) / 10),
                                     axis=0))  # fmt: skip
    return {n: (float(mean[k]) if np.isfinite(mean[k]) else None) for k, n in enumerate(names)}


def _listed(profile: dict | None) -> dict | None:
    """A kinetic energy profile's arrays as lists (JSON; NaN goes as NaN)."""
    return None if profile is None else {k: np.asarray(a).tolist() for k, a in profile.items()}


def _arrays(profile: dict | None) -> dict | None:
    """``_listed``'s inverse."""
    return None if profile is None else {k: np.asarray(a) for k, a in profile.items()}
