"""The twin: a scene's model, state, control and solver, with its feeders, on one device.

No ROS here. The ROS node, the CLI and the offline tools all drive this class. It is a thin
facade: ``build`` translates the scene, the core's ``Model`` (static), ``State`` (what a step
changes), ``Control`` (the live inputs) and ``Solver`` do the physics, the feeders decide what
to insert, and ``Outputs`` reads the results. A twin may also be one world of a batch
(``worlds.Worlds``): it then reads and feeds its own world of the batch's state, and the
batch's worlds advance together.
"""

import logging
import math

import numpy as np

from .build import build
from .core import init_device
from .core.capillary import CAPILLARY_NONE, liquid_volume
from .core.feeders import Feeder
from .core.model import Model
from .core.solver import GRAPH_STEPS, NonFiniteStateError, Solver
from .core.state import CheckpointError, State
from .health import AnomalyLog, speed_limit
from .outputs import Outputs
from .scene import Scene, load_scene
from .scene.scene import TONNES_PER_HOUR

log = logging.getLogger(__name__)


class Twin(Outputs):
    """A running simulation of one scene on one device.

    Args:
        scene: a ``Scene``, a scene file path or a scene dict.
        device: "cpu" or "cuda" (or "cuda:N").
        checkpoint: a checkpoint file (``save_checkpoint``) of this scene to continue from.
    """

    def __init__(self, scene, device: str = "cpu", checkpoint=None):
        init_device(device)
        scene = scene if isinstance(scene, Scene) else load_scene(scene)
        built = build(scene)
        solver = Solver(Model(built.spec, device), built.capacity, built.options)
        self._attach(scene, built, solver, solver.state(), 0, None)
        if checkpoint is not None:
            self.load_checkpoint(checkpoint)

    @classmethod
    def world_of(cls, scene: Scene, built, solver: Solver, state: State, world: int, batch):
        """The twin of ``scene`` (built as ``built``) as world ``world`` of ``batch``'s
        ``solver`` and ``state`` (``worlds.Worlds`` makes them)."""
        twin = cls.__new__(cls)
        twin._attach(scene, built, solver, state, world, batch)
        return twin

    def _attach(self, scene: Scene, built, solver: Solver, state: State, world: int, batch):
        self.scene = scene
        self.resumed_extra: dict | None = None
        """What the caller saved with the checkpoint this twin continues (``save_checkpoint``),
        or None."""
        for wall in self.scene.walls:
            for line in wall.repairs:
                log.warning("mesh repaired: %s", line)
        self.origin = built.origin
        """World position [m] of the device's coordinate origin (``build.local_origin``)."""
        self.fingerprint = built.fingerprint
        """What checkpoints of this scene carry (``build.fingerprint``)."""
        self.time_step_report = built.time_step_report
        self.world = world
        """This twin's world of the state (0 when it runs alone)."""
        self.batch = batch
        """The ``worlds.Worlds`` this twin is a world of (None: it runs alone)."""
        self.solver = solver
        self.model = solver.models[world]
        self.state: State = state
        self.control = self.solver.control(
            moisture=[m.moisture for m in self.scene.materials],
            feed_rate={f.name: f.mass_flow for f in self.scene.feeders},
            world=world,
        )
        self.feeders = [Feeder(spec) for spec in self.scene.feeders]
        self.anomalies = AnomalyLog([w.name for w in self.scene.walls], self.origin)
        """Lost mass, dropped contacts, deep overlaps, implausible impacts (``health``)."""
        self.insertion_shortfall = 0
        self.faults: list[dict] = []
        """Non-finite events: simulated time [s] and the ids of the particles removed."""
        self._start_outputs()
        p = self.scene.particles
        if len(p["radius"]):
            self.solver.add_particles(
                self.state,
                np.asarray(p["position"], float) - self.origin,
                p["velocity"],
                p["angular_velocity"],
                p["radius"],
                p["material"],
                self.liquid_volume(p["radius"], p["material"]),
                world=world,
            )
        for w in self.scene.walls:
            if w.follow_belt is not None:
                self._follow(w)
        self._update_speed_limit()

    def liquid_volume(self, radius, material) -> np.ndarray:
        """Liquid volume [m^3] new particles of these radii [m] and material indices carry,
        at their materials' moisture now (``Control.moisture``)."""
        mats = self.scene.materials
        density = np.array([mats[k].density for k in material])
        moisture = self.control.moisture[np.asarray(material, dtype=int)]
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
        if moisture > 0 and self.model.capillary_model == CAPILLARY_NONE:
            raise ValueError("this scene has no capillary model (solver.capillary_model)")
        if moisture > self.scene.liquid.max_moisture:
            raise ValueError(
                f"moisture {moisture} wt % exceeds liquid.max_moisture "
                f"{self.scene.liquid.max_moisture} wt % the scene was sized for"
            )
        for k, m in enumerate(self.scene.materials):
            if material in (None, m.name):
                self.control.moisture[k] = float(moisture)
        if existing:
            p, mine = self.state.particles, self.state.world_slots(self.world)
            liquid = p.liquid.numpy().copy()
            radius, material = p.radius.numpy()[mine], p.material.numpy()[mine]
            liquid[mine] = self.liquid_volume(radius, material)
            p.liquid.assign(liquid.astype(np.float32))

    def moisture(self, material: int) -> float:
        """Moisture [wt %] material index ``material`` is inserted with now."""
        return float(self.control.moisture[material])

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
            self.control.set_belt_speed(k, speed)
        for w in self.scene.walls:
            if w.follow_belt is not None and belt in (None, w.follow_belt):
                self._follow(w)
        self._update_speed_limit()

    def belt_speed(self, belt: str) -> float:
        """Surface speed [m/s] of the belt named ``belt`` now."""
        return float(self.control.belt_speeds[self._wall_index(belt)])

    def _wall_index(self, name: str) -> int:
        return self.scene.walls.index(self.scene.wall(name))

    def _update_speed_limit(self) -> None:
        """The fastest a particle can move (``health.speed_limit``) at today's wall speeds."""
        c, speeds = self.control, []
        for k, w in enumerate(self.scene.walls):
            spin = float(np.linalg.norm(c.angular_velocities[k]))
            reach = w.radius
            if w.triangles is not None:
                reach = float(np.max(np.linalg.norm(w.triangles - np.asarray(w.origin), axis=2)))
            speed = abs(c.belt_speeds[k]) + float(np.linalg.norm(c.velocities[k])) + spin * reach
            speeds.append(speed)
        belts = {w.name: c.belt_speeds[k] for k, w in enumerate(self.scene.walls)}
        c.set_speed_limit(speed_limit(self.scene, speeds, belts))

    def _follow(self, cylinder) -> None:
        omega = self.belt_speed(cylinder.follow_belt) / cylinder.radius
        k = self.scene.walls.index(cylinder)
        self.control.set_angular_velocity(k, tuple(a * omega for a in cylinder.axis))

    def set_feed_rate(self, tonnes_per_hour: float, feeder: str | None = None) -> None:
        """Set the mass flow [t/h] of one feeder or of all."""
        if not (math.isfinite(tonnes_per_hour) and tonnes_per_hour >= 0):
            raise ValueError(f"feed rate must be finite and >= 0 t/h, got {tonnes_per_hour}")
        for f in self.feeders:
            if feeder in (None, f.spec.name):
                self.control.feed_rate[f.spec.name] = tonnes_per_hour * TONNES_PER_HOUR

    def feed_rate(self, feeder: str | None = None) -> float:
        """Mass flow [kg/s] of one feeder now, or of all together."""
        rates = self.control.feed_rate
        return float(sum(v for k, v in rates.items() if feeder in (None, k)))

    # ----------------------------------------------------------------------------- time
    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return self.solver.time(self.state)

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

    def step(self, count: int = 1, use_graph: bool | None = None) -> None:
        """Advance ``count`` steps, inserting feeder material on the way (``use_graph``: as
        ``Solver.step``; None: graphs where they work). A world of a batch advances the
        whole batch: its worlds share one clock."""
        advance([self] if self.batch is None else self.batch.twins, count, use_graph)

    def _steps_to_feed(self, chunk: int) -> int:
        """``chunk`` steps, or fewer to stop at this twin's next feeder event."""
        for f in self.feeders:
            if f.next_time < math.inf and f.next_time > self.time:
                chunk = min(chunk, max(1, math.ceil((f.next_time - self.time) / self.dt)))
        return chunk

    def _feed(self) -> None:
        due = [f for f in self.feeders if f.due(self.time + 0.5 * self.dt)]
        if not due:
            return
        s, mine = self.state, self.state.world_slots(self.world)
        active = s.particles.flags.numpy()[mine] == 1
        centres = s.x[0].numpy()[mine][active] + self.origin
        radii = s.particles.radius.numpy()[mine][active]
        for f in due:
            velocity = None
            if f.spec.on_belt is not None:
                belt = self.scene.wall(f.spec.on_belt)
                velocity = np.asarray(f.spec.velocity) + self.belt_speed(
                    f.spec.on_belt
                ) * np.asarray(belt.belt_direction)
            flow = self.control.feed_rate[f.spec.name]
            free = len(s.free_slots(self.world))
            pos, rad, vel = f.plan(self.time, flow, centres, radii, velocity, capacity=free)
            if f.held_back:
                self.insertion_shortfall += f.held_back
                log.warning(
                    "feeder %s: capacity full, %d particle(s) not inserted yet (owed)",
                    f.spec.name,
                    f.held_back,
                )
            if len(pos):
                mats = np.full(len(pos), f.spec.material)
                liquid = self.liquid_volume(rad, mats)
                self.solver.add_particles(
                    s, pos - self.origin, vel, np.zeros_like(vel), rad, mats, liquid, self.world
                )
                centres = np.concatenate([centres, pos])
                radii = np.concatenate([radii, rad])

    # ----------------------------------------------------------------------------- checkpoints
    def save_checkpoint(self, path, extra: dict | None = None) -> None:
        """Write the run so far to ``path``: the device state, the live inputs, the feeders'
        planning, the anomalies so far and the outputs' running totals
        (``core.state.State.save``). A twin of the
        same scene started from it (``checkpoint=``) continues exactly as this one would: bit
        for bit on the CPU. (A world of a batch is saved with its batch: ``Worlds``.)
        ``extra``: what the caller keeps with the run (an offline run's files and clock),
        JSON values under "host" and arrays under any other key, in the same file; a twin
        started from it holds it as ``resumed_extra``."""
        self._alone("save_checkpoint")
        extra = dict(extra or {})
        caller = {f"caller.{name}": a for name, a in extra.items() if name != "host"}
        host = {
            "control": self.control.snapshot(),
            "feeders": {f.spec.name: f.snapshot() for f in self.feeders},
            "insertion_shortfall": self.insertion_shortfall,
            "faults": self.faults,
            "anomalies": self.anomalies.snapshot(),
            "outputs": self._output_marks(),
            "caller": extra.get("host"),
        }
        totals = self._output_totals()
        self.state.save(path, self.fingerprint, {"host": host, **totals, **caller})

    def load_checkpoint(self, path) -> None:
        """Continue from a checkpoint of this scene (``save_checkpoint``).

        Raises:
            CheckpointError: the file is not a checkpoint of this scene and build.
        """
        self._alone("load_checkpoint")
        state, extra = State.load(path, self.model, self.fingerprint)
        host = extra.pop("host")
        feeders = host["feeders"]
        if sorted(feeders) != sorted(f.spec.name for f in self.feeders):
            raise CheckpointError(f"{path}: the checkpoint's feeders are not this scene's")
        self.solver.forget(self.state)
        self.state = state
        self.control.restore(host["control"])
        for f in self.feeders:
            f.restore(feeders[f.spec.name])
        self.insertion_shortfall = int(host["insertion_shortfall"])
        self.faults = list(host["faults"])
        self.anomalies.restore(host["anomalies"])
        self._restore_outputs(host["outputs"], extra)
        prefix = "caller."
        self.resumed_extra = {"host": host.get("caller")} | {
            name[len(prefix) :]: a for name, a in extra.items() if name.startswith(prefix)
        }
        log.info("continuing from checkpoint %s at t=%.6g s", path, self.time)

    def _alone(self, what: str) -> None:
        if self.batch is not None:
            raise ValueError(f"{what}: world {self.world} of a batch; use the batch's own")


def advance(twins: list[Twin], count: int, use_graph: bool | None = None) -> None:
    """Advance ``count`` steps of the twins of one solver and state (a twin alone, or the
    worlds of a batch), each inserting its feeders' material on the way."""
    first, controls = twins[0], [t.control for t in twins]
    remaining = int(count)
    while remaining > 0:
        for t in twins:
            t._feed()
        chunk = min(remaining, GRAPH_STEPS)  # one graph: faults surface within it
        for t in twins:
            chunk = t._steps_to_feed(chunk)
        try:
            first.solver.step(first.state, first.state, controls, chunk, use_graph)
        except NonFiniteStateError as exc:
            # Recover: the faulty particles were frozen, never propagated, and removed.
            log.error("%s", exc)
            for t in twins:
                ids = [
                    i for i, w in zip(exc.particle_ids, exc.worlds, strict=True) if w == t.world
                ]
                if ids:
                    t.faults.append({"time": t.time, "particle_ids": ids})
        remaining -= chunk
