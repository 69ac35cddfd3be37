"""The twin: owns device, model and state; takes live inputs; advances simulated time.

No ROS here. The ROS node, the CLI and the offline tools all drive this class.
"""

import dataclasses
import logging
import math

import numpy as np

from .core import acoustics, init_device, wear
from .core.capillary import liquid_volume
from .core.feeders import Feeder
from .core.model import Cylinder, Model, ModelSpec, Plane, WallBody
from .core.patches import display_mesh
from .core.sensors import read_and_reset
from .core.solver import GRAPH_STEPS, NonFiniteStateError, Solver, SolverOptions
from .core.timestep import (
    TimeStepReport,
    UnstableTimeStepError,
    check_time_step,
    time_step_limits,
)
from .core.wear import triangle_areas, wear_depth_rate
from .health import AnomalyLog, speed_limit
from .scene import Scene, load_scene
from .scene.scene import TONNES_PER_HOUR, bounded_points

log = logging.getLogger(__name__)

DEFAULT_FEED_CAPACITY = 20000
"""Particle slots a scene with feeders gets when it names no capacity."""


def local_origin(scene: Scene) -> np.ndarray:
    """A whole-metre point at the middle of the scene's geometry (walls, feeders, outlets,
    particles, impact grid) [m]. The device works in coordinates relative to it, so float32
    positions keep their resolution (about 1e-7 of the distance) in a plant laid out far
    from the CAD origin; whole metres keep the shift exact."""
    pts = bounded_points(scene)
    pts += [np.array([w.point]) for w in scene.walls if w.kind == "plane"]
    if scene.grid is not None:
        pts.append(np.array([scene.grid.lower, scene.grid.upper]))
    if not pts:
        return np.zeros(3)
    allp = np.concatenate(pts).astype(float)
    return np.round(0.5 * (allp.min(axis=0) + allp.max(axis=0)))


def _model_spec(scene: Scene, origin: np.ndarray) -> ModelSpec:
    """The scene's model, in coordinates relative to ``origin`` [m]."""
    walls, tris, tri_wall, planes, cylinders = [], [], [], [], []
    for k, w in enumerate(scene.walls):
        walls.append(
            WallBody(
                w.name,
                w.material,
                w.velocity,
                w.angular_velocity,
                tuple(np.asarray(w.origin, float) - origin),
                w.belt_direction,
                w.belt_speed,
            )
        )
        if w.triangles is not None:
            tris.append(w.triangles - origin)
            tri_wall.append(np.full(len(w.triangles), k, dtype=np.int32))
        elif w.kind == "plane":
            planes.append(Plane(tuple(np.asarray(w.point, float) - origin), w.normal, k))
        elif w.kind == "cylinder":
            centre = tuple(np.asarray(w.centre, float) - origin)
            cylinders.append(Cylinder(centre, w.axis, w.radius, w.length, k, w.inside))
    cfg = scene.solver
    return ModelSpec(
        materials=scene.materials,
        pair_overrides=scene.pair_overrides,
        normal_model=cfg.contact_model,
        rolling_model=cfg.rolling_model,
        gravity=scene.gravity,
        walls=walls,
        triangles=np.concatenate(tris) if tris else np.zeros((0, 3, 3)),
        triangle_wall=np.concatenate(tri_wall) if tri_wall else np.zeros(0, dtype=np.int32),
        planes=planes,
        cylinders=cylinders,
        characteristic_velocity=cfg.characteristic_velocity,
        rolling_damping=cfg.rolling_damping,
        capillary_model=cfg.capillary_model,
        surface_tension=scene.liquid.surface_tension,
        contact_angle=scene.liquid.contact_angle,
        liquid_density=scene.liquid.density,
    )


class Twin:
    """A running simulation of one scene on one device.

    Args:
        scene: a ``Scene``, a scene file path or a scene dict.
        device: "cpu" or "cuda" (or "cuda:N").
    """

    def __init__(self, scene, device: str = "cpu"):
        init_device(device)
        self.scene = scene if isinstance(scene, Scene) else load_scene(scene)
        for wall in self.scene.walls:
            for line in wall.repairs:
                log.warning("mesh repaired: %s", line)
        self.origin = local_origin(self.scene)
        """World position [m] of the device's coordinate origin (see ``local_origin``)."""
        self.model = Model(_model_spec(self.scene, self.origin), device)
        self.feeders = [Feeder(spec) for spec in self.scene.feeders]
        radii = self._radius_ranges()
        r_min = min(lo for lo, _ in radii.values()) if radii else 0.01
        r_max = max(hi for _, hi in radii.values()) if radii else 0.01
        cfg = self.scene.solver
        self.time_step_report = self._time_step_report(radii)
        dt = cfg.time_step if cfg.time_step is not None else self.time_step_report.recommended
        try:
            check_time_step(dt, self.time_step_report)
        except UnstableTimeStepError as exc:
            key = "time_step" if cfg.time_step is not None else "time_step_factor"
            where = self.scene.source or "<scene dict>"
            raise UnstableTimeStepError(f"{where}: solver.{key}: {exc}") from None
        explicit = len(self.scene.particles["radius"])
        capacity = cfg.particle_capacity or max(
            explicit + (DEFAULT_FEED_CAPACITY if self.feeders else 0), 1
        )
        reach = self._bridge_reach(radii)
        skin = cfg.skin if cfg.skin is not None else max(0.5 * r_min, 1.05 * reach)
        options = SolverOptions(
            dt=dt,
            skin=skin,
            wall_skin=min(skin, 0.5 * r_min),
            bridge_reach=reach,
            max_radius=r_max,
            neighbour_capacity=cfg.neighbour_capacity,
            sort_interval=cfg.sort_interval,
            domain_lower=self._local(self.scene.domain[0]),
            domain_upper=self._local(self.scene.domain[1]),
            outlets=tuple((self._local(lo), self._local(hi)) for _, lo, hi in self.scene.outlets),
            grid=self._local_grid(self.scene.grid),
            split_step=cfg.split_step,
            crease_angle=cfg.crease_angle,
            overlap_limit=cfg.overlap_limit,
        )
        self.solver = Solver(self.model, capacity, options)
        self.anomalies = AnomalyLog([w.name for w in self.scene.walls], self.origin)
        """Lost mass, dropped contacts, deep overlaps, implausible impacts (``health``)."""
        self._health_read_at = 0.0
        self.insertion_shortfall = 0
        self._cumulative = None
        self._window_start = 0.0
        self._cumulative_start = 0.0
        self.faults: list[dict] = []
        """Non-finite events: simulated time [s] and the ids of the particles removed."""
        p = self.scene.particles
        if explicit:
            self.solver.add_particles(
                np.asarray(p["position"], float) - self.origin,
                p["velocity"],
                p["angular_velocity"],
                p["radius"],
                p["material"],
                self._liquid(p["radius"], p["material"]),
            )
        for w in self.scene.walls:
            if w.follow_belt is not None:
                self._follow(w)
        self._update_speed_limit()

    # ----------------------------------------------------------------------------- set-up
    def _local(self, point) -> tuple:
        """A world point [m] in device coordinates."""
        return tuple((np.asarray(point, float) - self.origin).tolist())

    def _local_grid(self, grid):
        if grid is None:
            return None
        return dataclasses.replace(
            grid, lower=self._local(grid.lower), upper=self._local(grid.upper)
        )

    def _radius_ranges(self) -> dict[int, tuple[float, float]]:
        out: dict[int, tuple[float, float]] = {}

        def add(mat, lo, hi):
            old = out.get(mat, (math.inf, 0.0))
            out[mat] = (min(old[0], lo), max(old[1], hi))

        p = self.scene.particles
        for mat in np.unique(p["material"]):
            r = p["radius"][p["material"] == mat]
            add(int(mat), float(r.min()), float(r.max()))
        for f in self.feeders:
            add(f.spec.material, 0.5 * f.spec.sizes.smallest, 0.5 * f.spec.sizes.largest)
        return out

    def _time_step_report(self, radii) -> TimeStepReport:
        mats = self.scene.materials
        shear = np.array([m.youngs_modulus / (2 * (1 + m.poisson_ratio)) for m in mats])
        return time_step_limits(
            self.model.pair_table,
            self.scene.solver.contact_model,
            radii or {0: (0.01, 0.01)},
            {w.material for w in self.scene.walls},
            np.array([m.density for m in mats]),
            np.array([m.poisson_ratio for m in mats]),
            shear,
            self.scene.solver.characteristic_velocity,
            self.scene.solver.time_step_factor,
        )

    def _bridge_reach(self, radii) -> float:
        """Largest rupture distance [m]: two of the largest particles at the highest moisture
        each giving all their liquid to one bridge."""
        if self.model.capillary_model == 0:
            return 0.0
        moisture = max(self.scene.liquid.max_moisture, 0.0)
        largest = max((hi for _, hi in radii.values()), default=0.0)
        density = max(m.density for m in self.scene.materials)
        mass = 4.0 / 3.0 * np.pi * largest**3 * density
        volume = 2.0 * float(liquid_volume(mass, moisture, self.scene.liquid.density))
        return (1.0 + 0.5 * self.scene.liquid.contact_angle) * volume ** (1.0 / 3.0)

    def _liquid(self, radius, material) -> np.ndarray:
        """Liquid volume [m^3] each new particle carries at its material's moisture."""
        mats = self.scene.materials
        density = np.array([mats[k].density for k in material])
        moisture = np.array([mats[k].moisture for k in material])
        mass = 4.0 / 3.0 * np.pi * np.asarray(radius) ** 3 * density
        return liquid_volume(mass, moisture, self.scene.liquid.density)

    # ----------------------------------------------------------------------------- inputs
    def set_moisture(self, moisture: float, material: str | None = None, existing: bool = False):
        """Set the moisture [wt %, wet basis] of one material or of all wet-capable ones.

        New material (feeders) carries the new moisture, so the bridges it forms take the new
        volume. ``existing=True`` also re-wets the particles already in the scene.
        """
        if not (math.isfinite(moisture) and 0.0 <= moisture < 99.0):
            raise ValueError(f"moisture must be in [0, 99) wt %, got {moisture}")
        if moisture > 0 and self.model.capillary_model == 0:
            raise ValueError("this scene has no capillary model (solver.capillary_model)")
        if moisture > self.scene.liquid.max_moisture:
            raise ValueError(
                f"moisture {moisture} wt % exceeds liquid.max_moisture "
                f"{self.scene.liquid.max_moisture} wt % the scene was sized for"
            )
        for k, m in enumerate(self.scene.materials):
            if material in (None, m.name):
                self.scene.materials[k] = dataclasses.replace(m, moisture=float(moisture))
        if existing:
            s = self.solver
            radius, material_idx = s.particles.radius.numpy(), s.particles.material.numpy()
            s.particles.liquid.assign(self._liquid(radius, material_idx).astype(np.float32))

    def set_belt_speed(self, speed: float, belt: str | None = None) -> None:
        """Set the surface speed [m/s] of one belt, or of every belt (and the pulleys that
        follow it). Negative speeds run the belt backwards."""
        if not math.isfinite(speed):
            raise ValueError(f"belt speed must be finite, got {speed}")
        driven = [k for k, w in enumerate(self.scene.walls) if w.kind == "belt"]
        driven = [k for k in driven if belt in (None, self.scene.walls[k].name)]
        if not driven:
            what = f"no belt {belt!r}" if belt is not None else "no belt"
            raise ValueError(f"scene {self.scene.name} has {what}: a belt speed drives nothing")
        for k in driven:
            self.scene.walls[k].belt_speed = float(speed)
            self.model.set_belt_speed(k, speed)
        for w in self.scene.walls:
            if w.follow_belt is not None and belt in (None, w.follow_belt):
                self._follow(w)
        self._update_speed_limit()

    def _update_speed_limit(self) -> None:
        """The fastest a particle can move (``health.speed_limit``) at today's wall speeds."""
        speeds = []
        for k, w in enumerate(self.scene.walls):
            body = self.model.spec.walls[k]
            spin = float(np.linalg.norm(body.angular_velocity))
            reach = w.radius
            if w.triangles is not None:
                reach = float(np.max(np.linalg.norm(w.triangles - np.asarray(w.origin), axis=2)))
            speed = abs(w.belt_speed) + float(np.linalg.norm(body.velocity)) + spin * reach
            speeds.append(speed)
        self.solver.set_speed_limit(speed_limit(self.scene, speeds))

    def _follow(self, cylinder) -> None:
        speed = self.scene.wall(cylinder.follow_belt).belt_speed
        omega = speed / cylinder.radius
        k = self.scene.walls.index(cylinder)
        self.model.set_angular_velocity(k, tuple(a * omega for a in cylinder.axis))

    def set_feed_rate(self, tonnes_per_hour: float, feeder: str | None = None) -> None:
        """Set the mass flow [t/h] of one feeder or of all."""
        for f in self.feeders:
            if feeder in (None, f.spec.name):
                f.set_mass_flow(tonnes_per_hour * TONNES_PER_HOUR)

    # ----------------------------------------------------------------------------- time
    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return self.solver.time

    @property
    def dt(self) -> float:
        """Time step [s]."""
        return self.solver.options.dt

    def steps_for(self, duration: float) -> int:
        """Whole steps in ``duration`` simulated seconds."""
        if not (math.isfinite(duration) and duration >= 0):
            raise ValueError(f"duration must be a finite number of seconds >= 0, got {duration}")
        return int(round(duration / self.dt))

    def run(self, duration: float) -> None:
        """Advance ``duration`` simulated seconds (rounded to whole steps)."""
        self.step(self.steps_for(duration))

    def run_in_parts(self, duration: float, parts: int):
        """Advance ``duration`` simulated seconds (whole steps) in ``parts`` near-equal parts,
        yielding the simulated time [s] each began at (a run reporting as it goes)."""
        total, parts = self.steps_for(duration), max(int(parts), 1)
        for k in range(parts):
            begin = self.time
            self.step(total * (k + 1) // parts - total * k // parts)
            yield begin

    def step(self, count: int = 1) -> None:
        """Advance ``count`` steps, inserting feeder material on the way."""
        remaining = int(count)
        while remaining > 0:
            self._feed()
            chunk = min(remaining, GRAPH_STEPS)  # one graph: faults surface within it
            for f in self.feeders:
                if f.next_time < math.inf and f.next_time > self.time:
                    chunk = min(chunk, max(1, math.ceil((f.next_time - self.time) / self.dt)))
            try:
                self.solver.step(chunk)
            except NonFiniteStateError as exc:
                # Recover: the faulty particles were frozen, never propagated, and removed.
                log.error("%s", exc)
                self.faults.append({"time": self.time, "particle_ids": exc.particle_ids})
            remaining -= chunk

    def _feed(self) -> None:
        due = [f for f in self.feeders if f.due(self.time + 0.5 * self.dt)]
        if not due:
            return
        s = self.solver
        active = s.particles.flags.numpy() == 1
        centres = s.x[0].numpy()[active] + self.origin
        radii = s.particles.radius.numpy()[active]
        for f in due:
            velocity = None
            if f.spec.on_belt is not None:
                belt = self.scene.wall(f.spec.on_belt)
                velocity = np.asarray(f.spec.velocity) + belt.belt_speed * np.asarray(
                    belt.belt_direction
                )
            pos, rad, vel = f.plan(self.time, centres, radii, velocity)
            free = len(s.free_slots())
            if len(pos) > free:
                self.insertion_shortfall += len(pos) - free
                log.warning(
                    "feeder %s: capacity full, %d particle(s) not inserted",
                    f.spec.name,
                    len(pos) - free,
                )
                pos, rad, vel = pos[:free], rad[:free], vel[:free]
            if len(pos):
                mats = np.full(len(pos), f.spec.material)
                liquid = self._liquid(rad, mats)
                s.add_particles(pos - self.origin, vel, np.zeros_like(vel), rad, mats, liquid)
                centres = np.concatenate([centres, pos])
                radii = np.concatenate([radii, rad])

    # ----------------------------------------------------------------------------- outputs
    def particles(self) -> dict[str, np.ndarray]:
        """Host copies of the active particles: position [m], velocity [m/s],
        angular_velocity [rad/s], radius [m], mass [kg], material (index), id."""
        p = self.solver.particle_arrays()
        p["position"] += self.origin
        return p

    def sensor_window(self) -> dict:
        """The impact-energy grid and per-triangle channels accumulated since the last call
        (one accumulation window), with their cumulative totals and the window's span.

        Keys: ``window`` and ``cumulative``, each a dict of arrays named as in
        ``core.sensors.FIELDS`` (cells x fastest, shape ``grid_shape`` when reshaped);
        ``start`` and ``end`` [s] of the window; ``grid_shape`` (nx, ny, nz).
        """
        if self.scene.grid is None:
            raise ValueError("the scene defines no sensors.impact_grid")
        window = read_and_reset(self.solver.sensors)
        if self._cumulative is None:
            self._cumulative = {k: v.copy() for k, v in window.items()}
            self._cumulative_start = self._window_start
        else:
            for k, v in window.items():
                self._cumulative[k] += v
        start, self._window_start = self._window_start, self.time
        return {
            "window": window,
            "cumulative": {k: v.copy() for k, v in self._cumulative.items()},
            "start": start,
            "end": self.time,
            "grid_shape": self.scene.grid.shape,
        }

    def kinetic_energy_profile(self, axis, edges) -> dict[str, np.ndarray]:
        """Particle kinetic energy along the flow (seed Graph 4): particles binned by their
        position along ``axis`` (a direction, e.g. down the chute) at ``edges`` [m].

        Returns ``centres`` [m], ``total`` kinetic energy per bin [J] (translational and
        rotational), ``mean`` per particle [J] (NaN in empty bins) and ``count``.
        """
        p = self.particles()
        axis = np.asarray(axis, float) / np.linalg.norm(axis)
        s = p["position"] @ axis
        ke = 0.5 * p["mass"] * np.sum(p["velocity"] ** 2, axis=1)
        ke += 0.2 * p["mass"] * p["radius"] ** 2 * np.sum(p["angular_velocity"] ** 2, axis=1)
        edges = np.asarray(edges, float)
        which = np.digitize(s, edges) - 1
        inside = (which >= 0) & (which < len(edges) - 1)
        total = np.bincount(which[inside], ke[inside], minlength=len(edges) - 1)
        count = np.bincount(which[inside], minlength=len(edges) - 1)
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = total / count
        return {
            "centres": 0.5 * (edges[1:] + edges[:-1]),
            "total": total,
            "mean": mean,
            "count": count,
        }

    def sound_levels(self, window: dict) -> dict[str, float]:
        """Sound pressure level [dB re 20 uPa] at each microphone for a ``sensor_window()``
        (the model in ``core/acoustics.py``)."""
        mics = self.scene.microphones
        if not mics:
            return {}
        g = self.scene.grid
        levels = acoustics.sound_levels(
            acoustics.cell_centres(g.lower, g.cell_size, g.shape),
            window["window"]["impact_energy"],
            max(window["end"] - window["start"], self.dt),
            np.array([m.position for m in mics]),
            self.scene.acoustic_efficiency,
        )
        return {m.name: float(v) for m, v in zip(mics, levels, strict=True)}

    def sink_meta(self) -> dict:
        """What sinks need to know once: scene name, grid, wall triangles, names."""
        g = self.scene.grid
        spec = self.model.spec
        return {
            "scene": self.scene.name,
            "grid": {"lower": g.lower, "cell_size": g.cell_size, "shape": g.shape} if g else None,
            "triangles": np.asarray(spec.triangles, float) + self.origin,
            "areas": triangle_areas(spec.triangles),
            "outlets": [name for name, _, _ in self.scene.outlets],
            "microphones": [m.name for m in self.scene.microphones],
            "microphone_positions": [list(m.position) for m in self.scene.microphones],
            "acoustic_efficiency": self.scene.acoustic_efficiency,
            "triangle_walls": [spec.walls[w].name for w in spec.triangle_wall],
            "wall_names": [w.name for w in spec.walls],
            "overlap_limit": self.solver.options.overlap_limit,
            "wear_coefficients": self._wear_coefficients(),
            "patches": self.patch_meta(),
        }

    def _wear_coefficients(self, walls=None) -> dict[str, np.ndarray]:
        """Archard and Finnie coefficients [-] and hardness [Pa] of the material of each
        triangle's wall (or of each of ``walls``)."""
        spec = self.model.spec
        walls = spec.triangle_wall if walls is None else walls
        return wear.coefficients([self.scene.materials[spec.walls[w].material] for w in walls])

    def patch_meta(self) -> dict:
        """The surface patches (``core/patches.py``): edge ``size`` [m], ``centre`` [m] and
        unit ``normal`` [P, 3], ``area`` [m^2], ``wall`` (index into ``wall_names``), the
        kind of each wall body (mesh, belt, plane, cylinder), and the walls cut to patch size
        for drawing (``display_vertices`` [m], ``display_faces``, ``display_patch``)."""
        lay, spec = self.solver.patch_layout, self.model.spec
        vertices, faces, patch = display_mesh(spec.triangles, spec.triangle_wall, lay)
        return {
            "display_vertices": vertices + self.origin,
            "display_faces": faces,
            "display_patch": patch,
            "size": lay.size,
            "centre": lay.centre + self.origin,
            "normal": lay.normal,
            "area": lay.area,
            "wall": lay.wall,
            "wall_kinds": [w.kind for w in self.scene.walls],
            "wear_coefficients": self._wear_coefficients(lay.wall),
        }

    def patch_map(self, window: dict) -> dict[str, np.ndarray]:
        """The wear map per surface patch for a ``sensor_window()`` result (see
        ``core.wear.patch_map``; wear rates over the run so far)."""
        lay = self.solver.patch_layout
        return wear.patch_map(
            lay.area,
            window["window"],
            window["cumulative"],
            max(window["end"] - window["start"], self.dt),
            max(window["end"] - self._cumulative_start, self.dt),
            self._wear_coefficients(lay.wall),
        )

    def frame(self) -> dict:
        """A host-side snapshot of the outputs for sinks: the sensor window (and cumulative
        totals), wear rates, microphone levels, outlet masses and diagnostics."""
        out = {"time": self.time, "diagnostics": self.diagnostics()}
        if self.scene.grid is not None:
            window = self.sensor_window()
            out.update(
                sensors=window,
                wear=self.wear_rates(window),
                patches=self.patch_map(window),
                sound_levels=self.sound_levels(window),
                ke_profile=self.kinetic_energy_profile(*self._height_bins()),
            )
        return out

    def _height_bins(self) -> tuple[np.ndarray, np.ndarray]:
        """Against gravity, bins of one grid cell spanning the domain (the impact grid where
        the domain is unbounded, over 100 m): the axis and edges [m] of the kinetic energy
        profile that frames carry (the seed's Graph 4)."""
        g = self.scene.grid
        up = -np.asarray(self.scene.gravity, float)
        up = up / np.linalg.norm(up) if np.linalg.norm(up) > 0 else np.array([0.0, 0.0, 1.0])
        lower, upper = (np.asarray(b, float) for b in self.scene.domain)
        if np.max(upper - lower) > 100.0:
            lower, upper = np.asarray(g.lower, float), np.asarray(g.upper, float)
        corners = np.array(np.meshgrid(*zip(lower, upper, strict=True))).reshape(3, -1).T
        h = corners @ up
        count = max(int(np.ceil((h.max() - h.min()) / g.cell_size)), 1)
        return up, h.min() + g.cell_size * np.arange(count + 1)

    def wear_rates(self, window: dict) -> dict[str, np.ndarray]:
        """Wear depth rates [mm/year] per wall triangle (Archard and Finnie) from a
        ``sensor_window()`` result, with the coefficients of each triangle's material."""
        spec = self.model.spec
        w = window["window"]
        count = len(spec.triangle_wall)
        c = self._wear_coefficients()
        return wear_depth_rate(
            w["tri_shear_work"][:count],
            w["tri_erosion"][:count],
            triangle_areas(spec.triangles),
            max(window["end"] - window["start"], self.dt),
            c["archard"],
            c["finnie"],
            c["hardness"],
        )

    def diagnostics(self) -> dict:
        """Solver health: particles (count, capacity, mass [kg]), mass fed so far [kg],
        kinetic energy [J], momentum [kg m/s], max overlap / radius since the last call,
        counts, and the run's anomalies so far (``anomalies``: ``AnomalyLog.summary``)."""
        p = self.particles()
        m = p["mass"]
        inertia = 0.4 * m * p["radius"] ** 2
        outlet_mass = self.solver.outlet_mass.numpy()
        max_overlap = self.solver.max_overlap_ratio(reset=True)
        self.anomalies.add(
            self.solver.read_anomalies(), self._health_read_at, self.time, max_overlap
        )
        self._health_read_at = self.time
        faults = sum(len(f["particle_ids"]) for f in self.faults)
        return {
            "time": self.time,
            "particle_count": int(len(m)),
            "particle_capacity": self.solver.capacity,
            "particle_mass": float(m.sum()),
            "kinetic_energy": float(
                0.5 * np.sum(m * np.sum(p["velocity"] ** 2, axis=1))
                + 0.5 * np.sum(inertia * np.sum(p["angular_velocity"] ** 2, axis=1))
            ),
            "momentum": (m[:, None] * p["velocity"]).sum(axis=0).tolist(),
            "max_overlap_ratio": max_overlap,
            "rebuilds": self.solver.rebuild_count,
            "overflow_events": self.solver.overflow_events,
            "faults": list(self.faults),
            "outlet_mass": {
                name: float(outlet_mass[k]) for k, (name, _, _) in enumerate(self.scene.outlets)
            },
            "lost_mass": float(outlet_mass[-1]),
            "inserted_mass": sum(f.mass_inserted for f in self.feeders),
            "feeder_mass_owed": {f.spec.name: f.mass_owed for f in self.feeders},
            "insertion_shortfall": self.insertion_shortfall,
            "anomalies": self.anomalies.summary(self.solver.overflow_events, faults),
        }
