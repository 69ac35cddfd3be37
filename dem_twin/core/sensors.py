"""Virtual sensors accumulated inside the step kernel: the impact-energy grid, per-triangle
wall loading (the wear map's inputs) and per-wall-body totals.

Per cubic cell of a scene-defined box (cells x fastest), per wall triangle and per wall body
(meshes, belts, planes and cylinders alike):
* normal impact energy ``1/2 m v_n^2`` [J] at the onset of each particle-wall contact (the
  seed's measure, section 4.9), with the impact count;
* tangential (shear) work [J] dissipated by friction while particles slide or stick on walls,
  ``-F_t . v_t dt`` summed over steps (Archard wear's input);
* per triangle, the Finnie erosion sum ``1/2 m |v|^2 f(alpha)`` [J] over impacts, alpha the
  impact angle from the surface, f the ductile Finnie function
  (``sin 2a - 3 sin^2 a`` below 18.43 deg, ``cos^2 a / 3`` above);
* per surface patch and bin of contact duration, the sound model's terms of each wall impact
  (``record_impact_noise``; ``sound_bands.py`` turns them into band levels);
* high-energy particle-particle contacts (seed 8.4.3): ``1/2 m* v_n^2`` at contact onset, when
  above a threshold, counted once per pair at the contact point.
Per surface patch (``patches.py``: cells of a set size laid over the walls, found from each
contact's point on the surface, so the map does not depend on the tessellation) the impact
energy, count, shear work and Finnie sum, as per triangle. Impacts that land outside the box
are counted in ``outside_count``. Accumulation uses atomic
adds: exact on the CPU (serial), float-order dependent in the last bits on CUDA.
"""

from dataclasses import dataclass

import numpy as np
import warp as wp

from . import impact_noise, sound_bands
from . import patches as patch_grid
from .patches import PatchGrid, PatchLayout, make_patch_grid

HERTZ_TAU = wp.constant(impact_noise.HERTZ_TAU)
LN10 = wp.constant(float(np.log(10.0)))
TAU_NODES = wp.constant(sound_bands.TAU_NODES)
TAU_LOG10_MIN = wp.constant(sound_bands.TAU_LOG10_MIN)
TAU_PER_DECADE = wp.constant(sound_bands.TAU_PER_DECADE)
RADIUS_NODES = wp.constant(sound_bands.RADIUS_NODES)
RADIUS_LOG10_MIN = wp.constant(sound_bands.RADIUS_LOG10_MIN)
RADIUS_PER_DECADE = wp.constant(sound_bands.RADIUS_PER_DECADE)
BANDS2 = wp.constant(2 * len(sound_bands.NOMINAL_CENTRES))


@wp.struct
class Sensors:
    origin: wp.vec3
    """Lower corner of the grid [m]."""
    cell_size: float
    """Cube edge [m]."""
    nx: int
    ny: int
    nz: int
    impact_energy: wp.array(dtype=float)
    """Normal impact energy per cell [J], shape [nx*ny*nz], x fastest."""
    impact_count: wp.array(dtype=int)
    shear_work: wp.array(dtype=float)
    """Tangential work dissipated on walls per cell [J]."""
    pp_energy: wp.array(dtype=float)
    """High-energy particle-particle impact energy per cell [J]."""
    pp_count: wp.array(dtype=int)
    pp_threshold: float
    """Particle-particle impacts below this energy [J] are not recorded."""
    tri_impact_energy: wp.array(dtype=float)
    """Normal impact energy per wall triangle [J], shape [T]."""
    tri_impact_count: wp.array(dtype=int)
    tri_shear_work: wp.array(dtype=float)
    tri_erosion: wp.array(dtype=float)
    """Finnie sum 1/2 m |v|^2 f(alpha) per triangle [J]."""
    wall_impact_energy: wp.array(dtype=float)
    """Normal impact energy per wall body [J], shape [W]."""
    wall_impact_count: wp.array(dtype=int)
    wall_shear_work: wp.array(dtype=float)
    """Tangential work dissipated per wall body [J], shape [W]."""
    outside_count: wp.array(dtype=int)
    """Impacts outside the grid, shape [1]."""
    patches: PatchGrid
    """The same channels per surface patch (``patches.py``), independent of tessellation."""
    grain_radius: wp.array(dtype=float)
    """Per material: radius [m] of the real grains a particle stands for (0: its own)."""
    acoustic_e_star: wp.array(dtype=float)
    """Per material pair: effective modulus from the materials' own moduli [Pa]."""
    rebound: wp.array(dtype=float)
    """Per material pair: 1 + e [-]."""
    sound: int
    """1: record the sound model's terms (the scene has microphones), 0: skip them."""
    sphere_table: wp.array(dtype=float)
    """Acoustic energy per band of a grain's deceleration per a^6 dv^2, flat [TAU_NODES *
    RADIUS_NODES * BANDS * 2] (``sound_bands.sphere_kernel_table``)."""


@wp.func(inline=True)
def cell_index(sensors: Sensors, p: wp.vec3):
    """Flat cell index of point p, or -1 outside the grid."""
    d = (p - sensors.origin) / sensors.cell_size
    ix = int(wp.floor(d[0]))
    iy = int(wp.floor(d[1]))
    iz = int(wp.floor(d[2]))
    if ix < 0 or iy < 0 or iz < 0 or ix >= sensors.nx or iy >= sensors.ny or iz >= sensors.nz:
        return -1
    return ix + sensors.nx * (iy + sensors.ny * iz)


@wp.func(inline=True)
def finnie(alpha: float):
    """Ductile Finnie erosion function of the impact angle from the surface [rad]."""
    if alpha <= 0.3217:  # 18.43 deg, tan = 1/3
        s = wp.sin(alpha)
        return wp.sin(2.0 * alpha) - 3.0 * s * s
    c = wp.cos(alpha)
    return c * c / 3.0


@wp.func(inline=True)
def node_share(value: float, log10_min: float, per_decade: int, nodes: int):
    """The lower node of ``value`` on a log scale and the upper node's share (as
    ``sound_bands.node_weights``)."""
    x = (wp.log(value) / LN10 - log10_min) * float(per_decade)
    x = wp.clamp(x, 0.0, float(nodes - 1))
    k = wp.min(int(wp.floor(x)), nodes - 2)
    return k, x - float(k)


@wp.func(inline=True)
def record_impact_noise(sensors: Sensors, q: int, r: float, m: float, mat: int, pair: int,
                        speed: float):  # fmt: skip
    """The sound model's terms of an impact at normal speed ``speed`` [m/s] on patch q by a
    particle of radius r [m] and mass m [kg] (``impact_noise.py``): its grains (the particle
    itself unless its material names a grain size) each strike with impulse J = (1 + e) m_g
    v for a Hertz duration set by the real moduli, n = m / m_g of them, incoherently: the
    plate term n J^2 shared between the two duration nodes either side, and the grains'
    acceleration noise per band interpolated from its table in duration and grain radius."""
    a = sensors.grain_radius[mat]
    if a <= 0.0:
        a = r
    s = a / r
    m_g = m * s * s * s
    e_star = sensors.acoustic_e_star[pair]
    tau = HERTZ_TAU * wp.pow(m_g * m_g / (a * e_star * e_star * speed), 0.2)
    dv = sensors.rebound[pair] * speed
    kt, ft = node_share(tau, TAU_LOG10_MIN, TAU_PER_DECADE, TAU_NODES)
    j2 = m * m_g * dv * dv
    wp.atomic_add(sensors.patches.noise_plate, q * TAU_NODES + kt, (1.0 - ft) * j2)
    wp.atomic_add(sensors.patches.noise_plate, q * TAU_NODES + kt + 1, ft * j2)
    kr, fr = node_share(a, RADIUS_LOG10_MIN, RADIUS_PER_DECADE, RADIUS_NODES)
    a3 = a * a * a
    strength = m / m_g * a3 * a3 * dv * dv
    r00 = (kt * RADIUS_NODES + kr) * BANDS2
    r10 = r00 + RADIUS_NODES * BANDS2
    t = sensors.sphere_table
    for k in range(BANDS2):
        low = (1.0 - fr) * t[r00 + k] + fr * t[r00 + BANDS2 + k]
        high = (1.0 - fr) * t[r10 + k] + fr * t[r10 + BANDS2 + k]
        wp.atomic_add(sensors.patches.noise_sphere, q * BANDS2 + k,
                      strength * ((1.0 - ft) * low + ft * high))  # fmt: skip


@wp.func(inline=True)
def record_wall_impact(
    sensors: Sensors,
    p: wp.vec3,
    element: int,
    triangles: int,
    wall: int,
    m: float,
    v_rel: wp.vec3,
    n: wp.vec3,
    r: float,
    mat: int,
    pair: int,
    q: int,
):
    """An impact at p on wall element ``element`` (patch q, -1 for none) of wall body
    ``wall``: its energy on the wall's, the grid's, the triangle's and the patch's channels,
    with the triangle's and patch's erosion and the sound model's terms."""
    v_n = wp.dot(v_rel, n)
    if v_n >= 0.0:
        return
    energy = 0.5 * m * v_n * v_n
    wp.atomic_add(sensors.wall_impact_energy, wall, energy)
    wp.atomic_add(sensors.wall_impact_count, wall, 1)
    k = cell_index(sensors, p)
    if k >= 0:
        wp.atomic_add(sensors.impact_energy, k, energy)
        wp.atomic_add(sensors.impact_count, k, 1)
    else:
        wp.atomic_add(sensors.outside_count, 0, 1)
    if element < triangles:
        speed = wp.length(v_rel)
        alpha = wp.asin(wp.min(-v_n / speed, 1.0))
        wp.atomic_add(sensors.tri_impact_energy, element, energy)
        wp.atomic_add(sensors.tri_impact_count, element, 1)
        erosion = 0.5 * m * speed * speed * finnie(alpha)
        wp.atomic_add(sensors.tri_erosion, element, erosion)
        if q >= 0:
            wp.atomic_add(sensors.patches.impact_energy, q, energy)
            wp.atomic_add(sensors.patches.impact_count, q, 1)
            wp.atomic_add(sensors.patches.erosion, q, erosion)
            if sensors.sound != 0:
                record_impact_noise(sensors, q, r, m, mat, pair, -v_n)
        else:
            wp.atomic_add(sensors.patches.unmapped, 0, 1)


@wp.func(inline=True)
def record_wall_shear(
    sensors: Sensors,
    p: wp.vec3,
    element: int,
    triangles: int,
    wall: int,
    f: wp.vec3,
    v_rel: wp.vec3,
    n: wp.vec3,
    dt: float,
    q: int,
):
    """A touching wall contact's shear work over the step dt on the wall's, the grid's, the
    triangle's and the patch's (q, -1 for none) channels."""
    f_t = f - n * wp.dot(f, n)
    v_t = v_rel - n * wp.dot(v_rel, n)
    work = -wp.dot(f_t, v_t) * dt
    if work <= 0.0:
        return
    wp.atomic_add(sensors.wall_shear_work, wall, work)
    k = cell_index(sensors, p)
    if k >= 0:
        wp.atomic_add(sensors.shear_work, k, work)
    if element < triangles:
        wp.atomic_add(sensors.tri_shear_work, element, work)
        if q >= 0:
            wp.atomic_add(sensors.patches.shear_work, q, work)


@wp.func(inline=True)
def record_pair_impact(sensors: Sensors, p: wp.vec3, m_eff: float, v_n: float):
    energy = 0.5 * m_eff * v_n * v_n
    if v_n < 0.0 and energy >= sensors.pp_threshold:
        k = cell_index(sensors, p)
        if k >= 0:
            wp.atomic_add(sensors.pp_energy, k, energy)
            wp.atomic_add(sensors.pp_count, k, 1)


@dataclass
class GridSpec:
    lower: tuple
    """Grid lower corner [m]."""
    upper: tuple
    """Grid upper corner [m] (rounded up to whole cells)."""
    cell_size: float
    """Cube edge [m]."""
    pp_threshold: float = float("inf")
    """Record particle-particle impacts above this energy [J] (inf: none)."""
    patch_size: float = 0.05
    """Edge of the surface patches [m] (``patches.py``)."""
    sound: bool = True
    """Record the sound model's terms per patch (a scene records them when it has
    microphones)."""

    @property
    def shape(self) -> tuple[int, int, int]:
        span = np.asarray(self.upper, float) - np.asarray(self.lower, float)
        return tuple(int(v) for v in np.maximum(np.ceil(span / self.cell_size - 1e-9), 1))


FIELDS = {
    "impact_energy": float,
    "impact_count": int,
    "shear_work": float,
    "pp_energy": float,
    "pp_count": int,
    "tri_impact_energy": float,
    "tri_impact_count": int,
    "tri_shear_work": float,
    "tri_erosion": float,
    "wall_impact_energy": float,
    "wall_impact_count": int,
    "wall_shear_work": float,
    "outside_count": int,
}


def make_sensors(
    grid: GridSpec | None,
    triangles: int,
    walls: int,
    device,
    layout: PatchLayout | None = None,
    acoustic: dict | None = None,
) -> Sensors:
    """Zeroed accumulators for ``triangles`` wall triangles, ``walls`` wall bodies (one-element
    arrays when there is no grid) and the patches of ``layout`` (none when None);
    ``acoustic`` the sound model's inputs (``materials.acoustic_pairs``; None: one material
    at 1 Pa, for a model that records nothing)."""
    s = Sensors()
    nx, ny, nz = grid.shape if grid else (1, 1, 1)
    s.origin = wp.vec3(*(grid.lower if grid else (0.0, 0.0, 0.0)))
    s.cell_size = grid.cell_size if grid else 1.0
    s.nx, s.ny, s.nz = nx, ny, nz
    s.pp_threshold = grid.pp_threshold if grid else float("inf")
    sizes = {"tri": max(triangles, 1), "wall": max(walls, 1), "outside": 1}
    for name, dtype in FIELDS.items():
        size = sizes.get(name.split("_")[0], nx * ny * nz)
        setattr(s, name, wp.zeros(size, dtype=dtype, device=device))
    s.patches = make_patch_grid(layout or patch_grid.build_layout([], [], 1.0), device)
    acoustic = acoustic or {"grain_radius": [0.0], "e_star": [1.0], "rebound": [1.0]}
    s.grain_radius = wp.array(acoustic["grain_radius"], dtype=float, device=device)
    s.acoustic_e_star = wp.array(acoustic["e_star"], dtype=float, device=device)
    s.rebound = wp.array(acoustic["rebound"], dtype=float, device=device)
    s.sound = int(bool(grid and grid.sound))
    table = sound_bands.sphere_kernel_table() if s.sound else np.zeros(1)
    s.sphere_table = wp.array(np.ravel(table), dtype=float, device=device)
    return s


def read_and_reset(sensors: Sensors) -> dict[str, np.ndarray]:
    """Host copies of every accumulator, then zero them (one accumulation window)."""
    out = {}
    for name in FIELDS:
        arr = getattr(sensors, name)
        out[name] = arr.numpy().copy()
        arr.zero_()
    out.update(patch_grid.read_and_reset(sensors.patches))
    return out
