"""The 633 head chute's findings (seed 6.2, 7.2, 8.4.1): as built and with the curved inserts.

``run``: one design (``as_built``, ``option1``, ``option2``) with one feed seed, at the seed's
scale (lime at 500 t/h, the size distribution of Table 7, 12.4 s simulated) unless
``--duration`` says otherwise; the figures cover the steady span after ``--steady-after``
(the stream reaches 634 at 2.5 s and its outflow is steady by about 4 s). It writes the run's
files (``dem-twin run --out``) and ``figures.json``:

* the impact zone on the deflector plate (and on an insert) from the patch map
  (``measures.impact_ellipse``: centroid, semi-axes, angle from the plate's fall line);
* impact energy in the steady span by wall, on the chute's walls in all, the peak patch's
  impact power, the wear hot spot and the microphone's level;
* the centring index: where the mass flow leaves the chute (its flux centroid in the plane of
  the skirts' top, z = -3.45 m, where the chute's walls end) and where the load lies on 634
  (its mass centroid under the skirts, y 1.5-2.5 m, before the outlet), as offsets from 634's
  centre line (x = -0.1 m) and from the chute's centre plane (y = 0), in mm and as shares of
  the widths across them (the skirts 1.0 m apart, 634 1.6 m wide, the hood 1.5 m inside).

``report RUNS...``: every design's figures over its seeds (mean +- standard error, spread),
each option against as built (whether the difference is larger than the seeds' spread), as
markdown. Geometry: meshes/chute_633/chute_633.md.
"""

import json
import time
from pathlib import Path

import numpy as np

from .measures import flux_centroid, impact_ellipse, load_centroid
from .study import log_progress, run_figures, run_record, seeded_scene, study_main

DESIGNS = {
    "as_built": "config/scenes/chute_633.yaml",
    "option1": "config/scenes/chute_633_option1.yaml",
    "option2": "config/scenes/chute_633_option2.yaml",
}
INSERTS = {"option1": "insert_option1", "option2": "insert_option2"}
"""Each option's insert wall (where its stream is turned)."""
CENTRE_X = -0.1
"""634's centre line [m] (x), under the floor's end."""
EXIT_Z, EXIT_SLAB = -3.45, 0.25
"""The chute's exit plane [m] (the skirts' top) and the slab above it that samples the flow."""
LOAD_BOX = ((-1.0, 1.5, -4.6), (0.8, 2.5, -3.45))
"""Over 634 under the skirts, downstream of the chute (the load settled, before the outlet)."""
WIDTHS = {"skirts": 1.0, "belt_634": 1.6, "hood": 1.5}
"""Widths [m] the centring index is a share of: across 634 at the exit (the skirts' spacing)
and on the belt, and across the chute (the hood's inside width)."""


class Sampler:
    """Keeps the particles near the exit plane and over 634 at each part after ``after`` s."""

    def __init__(self, after: float):
        self.after, self.snapshots = after, 0
        self.parts: dict[str, list] = {"positions": [], "velocities": [], "masses": []}

    def __call__(self, twin) -> None:
        if twin.time <= self.after:
            return
        p = twin.particles()
        z = p["position"][:, 2]
        near = ((z >= EXIT_Z) & (z < EXIT_Z + EXIT_SLAB)) | np.all(
            (p["position"] >= LOAD_BOX[0]) & (p["position"] <= LOAD_BOX[1]), axis=1
        )
        for key, name in (("positions", "position"), ("velocities", "velocity")):
            self.parts[key].append(p[name][near])
        self.parts["masses"].append(p["mass"][near])
        self.snapshots += 1

    def samples(self) -> dict:
        return {k: np.concatenate(v) if v else np.zeros((0, 3)) for k, v in self.parts.items()}


def centring(samples: dict, snapshots: int) -> dict:
    """The centring index from the sampled particles (module docstring)."""
    out = flux_centroid(samples, EXIT_Z, EXIT_SLAB, snapshots)
    load = load_centroid(samples, *LOAD_BOX, snapshots)
    exit_x, exit_y, belt_x = out["x_m"] - CENTRE_X, out["y_m"], load["x_m"] - CENTRE_X
    return {
        "exit_x_mm": 1000.0 * exit_x,
        "exit_x_share": exit_x / WIDTHS["skirts"],
        "exit_y_mm": 1000.0 * exit_y,
        "exit_y_share": exit_y / WIDTHS["hood"],
        "exit_mass_flow_t_h": 3.6 * out["mass_flow_kg_s"],
        "belt_x_mm": 1000.0 * belt_x,
        "belt_x_share": belt_x / WIDTHS["belt_634"],
        "belt_load_kg": load["mass_kg"],
    }


def figures(design: str, summary: dict, out: Path, scene, samples: dict, snapshots: int):
    """The run's figures from its file sink's ``summary``, its patch map in ``out`` and the
    particle samples."""
    with np.load(out / "patches.npz") as f:
        patches = {k: f[k] for k in f.files}
    zones = {"deflector_plate": impact_ellipse(patches, "deflector_plate")}
    if design in INSERTS:
        zones[INSERTS[design]] = impact_ellipse(patches, INSERTS[design])
    return {
        "span_s": summary["summary_span_s"],
        **run_figures(summary, scene),
        "insert_wall": INSERTS.get(design),
        "zones": {k: (z.to_json() if z is not None else None) for k, z in zones.items()},
        "centring": centring(samples, snapshots),
        "snapshots": snapshots,
    }


def run(design: str, seed: int, duration: float, steady_after: float, device: str, out: Path):
    """One design with one feed seed (module docstring); returns the figures."""
    from ..offline import run_offline
    from ..twin import Twin

    path = Path(DESIGNS[design])
    scene = seeded_scene(path, seed)
    twin = Twin(scene, device=device)
    sampler = Sampler(steady_after)
    start = time.perf_counter()
    summary = run_offline(
        twin,
        path,
        duration,
        device,
        0.1,
        out,
        steady_after,
        progress=log_progress,
        on_part=sampler,
    )
    result = {
        "design": design,
        **run_record(seed, device, duration, steady_after, start),
        "inserted_kg": summary["inserted_kg"],
        **figures(design, summary["run"], out, scene, sampler.samples(), sampler.snapshots),
    }
    (out / "figures.json").write_text(json.dumps(result, indent=2))
    return result


def _report(runs: list[dict]) -> str:
    from .report_633 import write_report

    return write_report(runs)


def main(argv=None) -> int:
    options = {
        "--duration": (12.4, "simulated s (seed: 12.4)"),
        "--steady-after": (4.0, "figures cover the time after this [s]"),
    }
    return study_main(
        argv, __spec__.name, __doc__, DESIGNS, options, run, ("design", "centring"), _report
    )


if __name__ == "__main__":
    raise SystemExit(main())
