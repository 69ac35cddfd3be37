"""``dem-twin bench liggghts``: the CPU path against LIGGGHTS, side by side on one machine.

Both codes run the same cases from the same particles (positions, radii), with the same
materials, stiffness, contact models (Hertz normal, tangential history, Coulomb, constant
rolling torque: LIGGGHTS' ``rolling_friction cdt``), triangle-mesh walls, time step and
Verlet skin (rebuilt on displacement, half the skin, in both):

* the dense bed of ``dem-twin bench`` (N spheres in a box), timed after the same settling
  steps: particle-steps per second on one core each, then its centre-of-mass height, top
  surface height and particle-particle contacts per particle after both runs;
* a heap: a loose column of spheres released on a rough floor, run for the same simulated
  time, its angle of repose fitted by the same code (``calibration.fit``) for both.

LIGGGHTS 3.8.0 is the Debian package ``liggghts`` (``apt-get install liggghts``). Differences
to expect: LIGGGHTS damps with the textbook Tsuji coefficient (it delivers a restitution
off the one asked for; dem_twin corrects it, VERIFICATION.md), and computes each pair once
(Newton's third law) where dem_twin gathers each pair from both sides without atomics.

Prints one JSON line per case.
"""

import argparse
import json
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh

from ..calibration.fit import fit_heap
from ..helptext import first_paragraph
from .bed import LIME, RADIUS, STEEL, bed_particles, granular_bed

LOOP_TIME = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+)")


def _pair_matrix(values) -> str:
    """A 2x2 per-type-pair LIGGGHTS matrix from (lime-lime, lime-steel, steel-steel)."""
    a, b, c = values
    return f"2 {a} {b} {b} {c}"


def liggghts_input(dt: float, skin: float, settle: int, steps: int) -> str:
    """The LIGGGHTS input script for ``bed.data`` and ``walls.stl`` in the working folder."""
    mean = lambda f: (f(LIME), 0.5 * (f(LIME) + f(STEEL)), f(STEEL))  # noqa: E731
    return f"""# written by dem-twin bench liggghts
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
hard_particles yes
read_data bed.data
neighbor {skin:.9g} bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype {LIME.youngs_modulus} {STEEL.youngs_modulus}
fix m2 all property/global poissonsRatio peratomtype {LIME.poisson_ratio} {STEEL.poisson_ratio}
fix m3 all property/global coefficientRestitution peratomtypepair \
{_pair_matrix(mean(lambda m: m.restitution))}
fix m4 all property/global coefficientFriction peratomtypepair \
{_pair_matrix(mean(lambda m: m.friction))}
fix m5 all property/global coefficientRollingFriction peratomtypepair \
{_pair_matrix(mean(lambda m: m.rolling_friction))}
pair_style gran model hertz tangential history rolling_friction cdt
pair_coeff * *
timestep {dt:.9g}
fix gravity all gravity 9.81 vector 0.0 0.0 -1.0
fix walls all mesh/surface file walls.stl type 2
fix wallforce all wall/gran model hertz tangential history rolling_friction cdt \
mesh n_meshes 1 meshes walls
fix integrate all nve/sphere
compute cn all contact/atom
thermo_style custom step atoms ke
thermo 100000
run {settle}
run {steps}
dump final all custom 1 final.dump id radius x y z c_cn
dump_modify final sort id
run 0
"""


def _write_case(folder: Path, position, radius, triangles) -> None:
    lo = np.minimum(position.min(0) - 2 * RADIUS, triangles.reshape(-1, 3).min(0)) - RADIUS
    hi = np.maximum(position.max(0) + 2 * RADIUS, triangles.reshape(-1, 3).max(0)) + RADIUS
    lines = [
        "LIGGGHTS data file (dem-twin bench liggghts)",
        "",
        f"{len(radius)} atoms",
        "2 atom types",
        f"{lo[0]:.9g} {hi[0]:.9g} xlo xhi",
        f"{lo[1]:.9g} {hi[1]:.9g} ylo yhi",
        f"{lo[2]:.9g} {hi[2]:.9g} zlo zhi",
        "",
        "Atoms",
        "",
    ]
    lines += [
        f"{k + 1} 1 {2 * r:.9g} {LIME.density} {x:.9g} {y:.9g} {z:.9g}"
        for k, (r, (x, y, z)) in enumerate(zip(radius, position, strict=True))
    ]
    (folder / "bed.data").write_text("\n".join(lines) + "\n")
    mesh = trimesh.Trimesh(triangles.reshape(-1, 3), np.arange(3 * len(triangles)).reshape(-1, 3))
    mesh.export(folder / "walls.stl", file_type="stl_ascii")


def _read_dump(path: Path) -> dict[str, np.ndarray]:
    lines = path.read_text().splitlines()
    header = max(k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    names = lines[header].split()[2:]
    table = np.loadtxt(lines[header + 1 :], ndmin=2)
    return {name: table[:, k] for k, name in enumerate(names)}


def run_liggghts(
    exe: str, folder: Path, position, radius, triangles, dt, skin, settle, steps
) -> dict:
    """Run one case in ``folder``; returns the timed loop and the final particles."""
    _write_case(folder, position, radius, triangles)
    (folder / "in.bench").write_text(liggghts_input(dt, skin, settle, steps))
    done = subprocess.run(
        [exe, "-in", "in.bench", "-echo", "none", "-log", "log.liggghts"],
        cwd=folder,
        capture_output=True,
        text=True,
        check=False,
    )
    loops = LOOP_TIME.findall(done.stdout)
    if done.returncode != 0 or len(loops) < 2:
        tail = (done.stdout + done.stderr)[-2000:]
        raise RuntimeError(f"LIGGGHTS failed in {folder} (exit {done.returncode}):\n{tail}")
    seconds, procs, timed, atoms = loops[1]
    final = _read_dump(folder / "final.dump")
    return {
        "loop_s": float(seconds),
        "procs": int(procs),
        "steps": int(timed),
        "atoms": int(atoms),
        "position": np.stack([final["x"], final["y"], final["z"]], axis=1),
        "radius": final["radius"],
        "contacts": final["c_cn"],
    }


def run_dem_twin(position, radius, triangles, skin_radii, settle, steps) -> dict:
    """The same case on dem_twin's CPU path (one Warp thread)."""
    bed = granular_bed(position, radius, triangles, "cpu", skin=skin_radii)
    bed.step(settle)
    t0 = time.perf_counter()
    bed.step(steps)
    loop = time.perf_counter() - t0
    p = bed.state.particle_arrays()  # the particles still in the domain
    active = bed.state.particles.flags.numpy() == 1
    contacts = bed.solver.contact_counts(bed.state)[active]
    order = np.argsort(p["id"])
    return {
        "solver": bed.solver,
        "loop_s": loop,
        "position": p["position"][order],
        "radius": p["radius"][order],
        "contacts": contacts[order].astype(float),
    }


def _bed_figures(run: dict) -> dict:
    z_top = run["position"][:, 2] + run["radius"]
    return {
        "centre_of_mass_height_m": float(
            np.average(run["position"][:, 2], weights=run["radius"] ** 3)
        ),
        "top_surface_m": float(np.percentile(z_top, 99.0)),
        "contacts_per_particle": float(run["contacts"].mean()),
    }


def bed_case(exe: str, count: int, settle: int, steps: int, skin: float, work: Path) -> dict:
    """Throughput and packing of the dense bed in both codes."""
    position, radius, triangles = bed_particles(count)
    ours = run_dem_twin(position, radius, triangles, skin, settle, steps)
    solver = ours.pop("solver")
    dt, skin_m = solver.options.dt, solver.options.skin
    folder = work / f"bed_{count}"
    folder.mkdir(parents=True, exist_ok=True)
    theirs = run_liggghts(exe, folder, position, radius, triangles, dt, skin_m, settle, steps)
    ours_rate = count * steps / ours["loop_s"]
    theirs_rate = theirs["atoms"] * theirs["steps"] / theirs["loop_s"]
    return {
        "case": "dense_bed",
        "particles": count,
        "dt_s": dt,
        "skin_m": skin_m,
        "settle_steps": settle,
        "timed_steps": steps,
        "dem_twin_particle_steps_per_s": ours_rate,
        "liggghts_particle_steps_per_s": theirs_rate,
        "ratio_dem_twin_over_liggghts": ours_rate / theirs_rate,
        "liggghts_atoms_left": theirs["atoms"],
        "dem_twin": _bed_figures(ours),
        "liggghts": _bed_figures(theirs),
    }


def heap_particles(count: int, seed: int = 1):
    """A loose column: sites 2.2 largest radii apart in a cylinder three times as high as
    wide, jittered, radii 0.96-1.0 of the largest, on a square floor 80 radii across.
    Returns (positions, radii, floor triangles) [m]."""
    rng = np.random.default_rng(seed)
    spacing = 2.2 * RADIUS
    width = 2.0 * max(np.ceil((count / (3.0 * np.pi / 4.0)) ** (1 / 3)), 2.0)  # sites across
    axis = (np.arange(width) - 0.5 * (width - 1)) * spacing
    layers = np.arange(4 * width) * spacing + 1.2 * RADIUS
    grid = np.stack(np.meshgrid(axis, axis, layers, indexing="ij"), -1).reshape(-1, 3)
    grid = grid[np.hypot(grid[:, 0], grid[:, 1]) <= 0.5 * width * spacing]
    grid = grid[np.lexsort((grid[:, 0], grid[:, 1], grid[:, 2]))][:count]
    position = grid + rng.uniform(-0.05, 0.05, grid.shape) * RADIUS
    half = 40.0 * RADIUS
    floor = np.array(
        [
            [(-half, -half, 0.0), (half, -half, 0.0), (half, half, 0.0)],
            [(-half, -half, 0.0), (half, half, 0.0), (-half, half, 0.0)],
        ]
    )
    return position, RADIUS * rng.uniform(0.96, 1.0, len(position)), floor


def _heap_angle(position, radius) -> dict:
    """Angle of repose of an axisymmetric heap on z = 0 (every azimuth folded onto x)."""
    pos = position.copy()
    rho = np.hypot(pos[:, 0], pos[:, 1])
    pos[:, 0] = np.where(pos[:, 0] < 0, -rho, rho)
    pos[:, 1] = 0.0
    on_floor = (pos[:, 2] > 0.0) & (np.abs(pos[:, 0]) < 40.0 * RADIUS)
    fit = fit_heap(pos[on_floor], radius[on_floor], 0.0)
    return {"angle_deg": fit.angle, "uncertainty_deg": fit.uncertainty}


def heap_case(exe: str, count: int, seconds: float, skin: float, work: Path) -> dict:
    """The same collapsing column in both codes, its heap's angle fitted alike."""
    position, radius, floor = heap_particles(count)
    probe = granular_bed(position[:1], radius[:1], floor, "cpu", skin=skin)
    steps = int(round(seconds / probe.solver.options.dt))
    ours = run_dem_twin(position, radius, floor, skin, 0, steps)
    solver = ours.pop("solver")
    folder = work / f"heap_{count}"
    folder.mkdir(parents=True, exist_ok=True)
    theirs = run_liggghts(
        exe, folder, position, radius, floor, solver.options.dt, solver.options.skin, 0, steps
    )
    return {
        "case": "heap",
        "particles": count,
        "simulated_s": steps * solver.options.dt,
        "dt_s": solver.options.dt,
        "dem_twin": {**_heap_angle(ours["position"], ours["radius"]), "wall_s": ours["loop_s"]},
        "liggghts": {
            **_heap_angle(theirs["position"], theirs["radius"]),
            "wall_s": theirs["loop_s"],
        },
    }


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        prog="dem-twin bench liggghts", description=first_paragraph(__doc__)
    )
    parser.add_argument("--particles", "-n", type=int, nargs="+", default=[10000, 50000])
    parser.add_argument("--settle", type=int, default=1000, help="steps before timing")
    parser.add_argument("--steps", type=int, default=2000, help="timed steps")
    parser.add_argument("--skin", type=float, default=0.4, help="Verlet skin [largest radii]")
    parser.add_argument("--heap", type=int, default=3000, help="heap particles (0: no heap)")
    parser.add_argument("--heap-seconds", type=float, default=1.0, help="heap run [s]")
    parser.add_argument("--liggghts", default="liggghts", help="LIGGGHTS executable")
    parser.add_argument("--work", default=None, help="keep LIGGGHTS' files here")
    args = parser.parse_args(argv)
    exe = shutil.which(args.liggghts)
    if exe is None:
        raise SystemExit(f"{args.liggghts} not found (Debian: apt-get install liggghts)")
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(args.work or tmp)
        for n in args.particles:
            print(
                json.dumps(bed_case(exe, n, args.settle, args.steps, args.skin, work)), flush=True
            )
        if args.heap:
            print(json.dumps(heap_case(exe, args.heap, args.heap_seconds, args.skin, work)))


if __name__ == "__main__":
    main()
