"""The 633 head chute's sound levels (seed 8.4.4, lines 3748-3797): one calibration on lime,
predictions for olivine sand and briquettes, and the curved inserts in dB(A).

The seed recorded about 90 dB for lime (5-60 mm), 82 dB for olivine sand (0.125-0.5 mm) and
93 dB for briquettes (about 90 mm) at head chutes, with "a standard environmental sound
recording machine" (taken here as A-weighted, its usual reading), and gives no mass flows or
recorder positions. Assumed here: the 633 chute at 500 t/h for all three, the microphone
``mic_633`` 1 m outside the deflector plate, the plates' thicknesses and loss factor in
config/scenes/chute_633.yaml, the materials' own moduli and olivine's grain size in the
scene files.

``run CASE``: one case with one feed seed (``dem-twin run`` files and ``figures.json``): the
microphone's levels (overall, A-weighted, octave bands) over the steady span as the scene
gives them, what each mechanism (the plates' forced and resonant fields, the grains' own
noise) and each wall contributes, and the levels again under each host-side variant of the
assumptions (``VARIANTS``: the microphone moved, the plates thinner or thicker, more or less
damped, the belts radiating as plates), from the span's patch channels (``patches.npz``).
Cases ``lime_e_half`` and the like change a material's sound keys (``MATERIAL_CASES``), which
the kernels use: the flow is the same as the base case's with the same seed (those keys act
only in the sound model), so their difference is exact.

``report RUNS...``: the gain calibrated on lime's 90 dB(A), the predictions against the
seed's levels (mean +- standard error over seeds), the designs against as built, and the
error budget (``report_sound``). ``refigure RUN...``: the sound figures of finished runs again
from their files (after a change to ``VARIANTS``).
"""

import json
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..core import acoustics
from ..core.impact_noise import Plate
from ..core.model import WallBody
from .study import log_progress, run_record, seeded_scene, study_main

SCENES = {
    "lime": "config/scenes/chute_633.yaml",
    "olivine": "config/scenes/chute_633_olivine.yaml",
    "briquettes": "config/scenes/chute_633_briquettes.yaml",
    "option1": "config/scenes/chute_633_option1.yaml",
    "option2": "config/scenes/chute_633_option2.yaml",
}
MATERIAL_CASES = {
    "lime_e_half": ("lime", "lime", lambda m: {"acoustic_youngs_modulus": 0.5 * _own(m)}),
    "lime_e_double": ("lime", "lime", lambda m: {"acoustic_youngs_modulus": 2.0 * _own(m)}),
    "briquettes_e_half": ("briquettes", "briquette",
                          lambda m: {"acoustic_youngs_modulus": 0.5 * _own(m)}),
    "briquettes_e_double": ("briquettes", "briquette",
                            lambda m: {"acoustic_youngs_modulus": 2.0 * _own(m)}),
    "olivine_clods": ("olivine", "olivine",
                      lambda m: {"grain_size": 0.0, "acoustic_youngs_modulus": 0.0}),
}  # fmt: skip
"""Case: (base case, material, the material's sound keys changed): the own modulus halved or
doubled, or the sand striking as clods (the 40 mm parcels whole, as soft as the solver's
5e7 Pa) instead of as separate grains."""
CASES = {**SCENES, **{k: SCENES[v[0]] for k, v in MATERIAL_CASES.items()}}
MIC = "mic_633"
INSERTS = ("insert_option1", "insert_option2")
"""The curved inserts' plates (their hangers not)."""
BELT_PLATE = {"thickness": 0.015, "density": 1200.0, "youngs_modulus": 2.0e8,
              "poisson_ratio": 0.45, "loss_factor": 0.1}  # fmt: skip
"""A 15 mm rubber belt as a plate (the scene's rubber), heavily damped (assumed)."""
VARIANTS = {
    "mic 0.5 m nearer the plate": {"mic": (-0.5, 0.0, 0.0)},
    "mic 0.5 m further": {"mic": (0.5, 0.0, 0.0)},
    "mic 0.5 m higher": {"mic": (0.0, 0.0, 0.5)},
    "mic 0.5 m lower": {"mic": (0.0, 0.0, -0.5)},
    "mic 0.5 m across": {"mic": (0.0, 0.5, 0.0)},
    "plates half as thick": {"thickness": 0.5},
    "plates twice as thick": {"thickness": 2.0},
    "loss factor 0.01": {"loss_factor": 0.01},
    "loss factor 0.05": {"loss_factor": 0.05},
    "belts radiate as 15 mm rubber plates": {"belts": True},
    "inserts as thick as the deflector (20 mm)": {"inserts": 0.020},
}
"""Host-side variants of the assumptions, evaluated on each run's patch channels."""


def _own(material) -> float:
    return material.acoustic_youngs_modulus or material.youngs_modulus


def _scene(case: str, seed: int):
    scene = seeded_scene(Path(CASES[case]), seed)
    if case in MATERIAL_CASES:
        _, name, change = MATERIAL_CASES[case]
        scene.materials = [replace(m, **change(m)) if m.name == name else m
                           for m in scene.materials]  # fmt: skip
    return scene


def _plates(scene, variant: dict) -> list[Plate | None]:
    bodies = [WallBody(w.name, w.material, thickness=w.thickness) for w in scene.walls]
    plates = acoustics.wall_plates(bodies, scene.materials)
    out = []
    for w, p in zip(scene.walls, plates, strict=True):
        if p is not None:
            p = replace(p, thickness=p.thickness * variant.get("thickness", 1.0),
                        loss_factor=variant.get("loss_factor", p.loss_factor))  # fmt: skip
        elif variant.get("belts") and w.kind == "belt":
            p = Plate(**BELT_PLATE)
        if p is not None and "inserts" in variant and w.name in INSERTS:
            p = replace(p, thickness=variant["inserts"])
        out.append(p)
    return out


def _levels(model: acoustics.SoundModel, channels) -> dict:
    level = model.levels(*channels)[0]
    return {"dB": level.level_db, "dBA": level.level_dba, "bands_dB": level.bands_db.tolist()}


def sound_figures(scene, patches: dict) -> dict:
    """The microphone's levels from a run's ``patches.npz`` (module docstring): as the scene
    gives them, by mechanism and wall (A-weighted), and under each of ``VARIANTS``."""
    names = [w.name for w in scene.walls]
    wall = np.array([names.index(str(w)) for w in patches["wall"]])
    geo = {"centre": patches["centre"], "normal": patches["normal"], "area": patches["area"],
           "wall": wall}  # fmt: skip
    mic = np.array([m.position for m in scene.microphones if m.name == MIC], float)
    channels = (patches["noise_plate"], patches["noise_sphere_J"], float(patches["span_s"]))
    base = acoustics.SoundModel(geo, _plates(scene, {}), mic, gain_db=scene.sound_gain_db)
    forced, resonant, sphere = base.patch_energies(*channels[:2])
    parts = {"plates, forced": (forced, base.dipole), "plates, resonant": (resonant, base.even),
             "grains": (0.5 * sphere, base.dipole)}  # fmt: skip
    rho_c, gain = acoustics.RHO_C, 10 ** (scene.sound_gain_db / 10)

    def dba(energy, spread, on=slice(None)):
        i = np.einsum("p,pk->k", spread[0, on], energy[on, :, 1]).sum() / channels[2]
        return float(10 * np.log10(max(rho_c * i * gain, 1e-30) / 20e-6**2))

    by_wall = {}
    for k in np.unique(wall):
        on = wall == k
        total = sum(10 ** (dba(e, s, on) / 10) for e, s in parts.values())
        by_wall[names[k]] = float(10 * np.log10(total))
    variants = {}
    for name, v in VARIANTS.items():
        offset = np.asarray(v.get("mic", (0.0, 0.0, 0.0)), float)
        model = acoustics.SoundModel(geo, _plates(scene, v), mic + offset,
                                     gain_db=scene.sound_gain_db)  # fmt: skip
        variants[name] = _levels(model, channels)
    return {
        "levels": _levels(base, channels),
        "by_mechanism_dBA": {k: dba(*v) for k, v in parts.items()},
        "by_wall_dBA": by_wall,
        "variants": variants,
        "band_hz": acoustics.band_frequencies().tolist(),
        "gain_db": scene.sound_gain_db,
    }


def run(case: str, seed: int, duration: float, steady_after: float, device: str, out: Path):
    """One case with one feed seed (module docstring); returns the figures."""
    from ..offline import run_offline
    from ..twin import Twin

    scene = _scene(case, seed)
    twin = Twin(scene, device=device)
    start = time.perf_counter()
    summary = run_offline(twin, Path(CASES[case]), duration, device, 0.25, out, steady_after,
                          progress=log_progress)  # fmt: skip
    with np.load(out / "patches.npz") as patches:
        figures = sound_figures(scene, dict(patches))
    result = {
        "design": case,
        **run_record(seed, device, duration, steady_after, start),
        "inserted_kg": summary["inserted_kg"],
        "feed_t_per_h": summary["inserted_kg"] / duration * 3.6,
        "chute_impact_power_W": summary["run"]["total_impact_energy_J"]
        / (duration - steady_after),
        "anomalies": summary["run"]["anomalies"],
        **figures,
    }
    (out / "figures.json").write_text(json.dumps(result, indent=2))
    return result


def _report(runs: list[dict]) -> str:
    from .report_sound import write_report

    return write_report(runs)


def refigure(runs: list[str]) -> None:
    """The sound figures of finished runs again, from their own files (``patches.npz``), with
    this module's ``VARIANTS``; the rest of each figures.json is kept."""
    for folder in map(Path, runs):
        figures = json.loads((folder / "figures.json").read_text())
        scene = _scene(figures["design"], figures["seed"])
        with np.load(folder / "patches.npz") as patches:
            figures.update(sound_figures(scene, dict(patches)))
        (folder / "figures.json").write_text(json.dumps(figures, indent=2))


def main(argv=None) -> int:
    import sys

    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["refigure"]:
        refigure(argv[1:])
        return 0
    options = {
        "--duration": (7.0, "simulated s"),
        "--steady-after": (3.5, "levels cover the time after this [s]"),
    }
    return study_main(argv, __spec__.name, __doc__, CASES, options, run, ("design", "levels"),
                      _report)  # fmt: skip


if __name__ == "__main__":
    raise SystemExit(main())
