"""The state of a run: everything on the device that a step changes.

A ``State`` holds the particles (positions, velocities, spins and the liquid bridges each
takes part in, double-buffered so a step reads one buffer and writes the other; radius,
mass, material, liquid and id per slot), the contact lists with their history (neighbours,
tangential and rolling springs, wall candidates and wall-contact slots), what the walls and
outlets have recorded so far (the sensors' accumulators, the anomaly counters, the mass each
outlet took), the geometry of moving wall meshes, and the counters a run keeps (steps,
rebuilds, the next particle id). The static description of the scene is the ``Model``; the
live inputs are the ``Control``; the ``Solver`` advances a state under both.

A state may hold several worlds (``worlds``): independent runs of their own models (a design
each, or one model under other inputs) in equal blocks of slots, stepped in the same launches
with no contact across them, each with its own sensors, anomaly counters, outlet totals and
particle ids.

States are independent objects: ``copy`` makes a second one on the same device (a branch of a
run), and ``save``/``load`` write and read a versioned checkpoint that carries the scene's
fingerprint, so a run resumed from it continues exactly as the run it was taken from.
"""

import json
from pathlib import Path

import numpy as np
import warp as wp

from . import sensors as sensor_fields
from .anomalies import AnomalyWindow, make_anomalies, read_and_reset
from .model import ROLLING_C, Model
from .patches import NOISE_FIELDS, PATCH_FIELDS
from .sensors import make_sensors
from .types import (
    FAULT_ID_CAPACITY,
    FLAG_COUNT,
    FLAG_NEIGHBOUR_CAPACITY,
    FLAG_REBUILDS,
    FLAG_WALL_CANDIDATE_CAPACITY,
    FLAG_WALL_REBUILDS,
    MAX_WALL_CONTACTS,
    Contacts,
    Particles,
    Walls,
)

CHECKPOINT_VERSION = 2
"""Layout of a checkpoint file; a file of another version is refused."""

PARTICLE_FIELDS = ("radius", "mass", "inertia", "material", "flags", "liquid", "id")
"""Arrays of ``types.Particles``."""
ENTRY_FIELDS = (
    "neighbour", "touching", "spring_t", "spring_r", "wall_candidate", "wall_slot_wall",
    "wall_slot_normal", "wall_slot_spring_t", "wall_slot_spring_r", "wall_slot_state",
)  # fmt: skip
"""Per-entry arrays of ``types.Contacts`` (shape [entries, capacity])."""
SLOT_FIELDS = (
    "neighbour_count", "wall_candidate_count", "last_wall", "position_at_build",
    "wall_position_at_build", "flags", "fault_ids", "max_overlap_ratio",
)  # fmt: skip
"""The other arrays of ``types.Contacts``."""
ANOMALY_FIELDS = ("counts", "record_ints", "record_floats", "sums")
"""Accumulators of ``anomalies.Anomalies`` (its speed limit is a live input: ``Control``)."""
MOTION_FIELDS = ("x", "v", "w", "bridges")
"""The double-buffered arrays: position [m], velocity [m/s], spin [rad/s], bridges."""
WALL_POSE_FIELDS = ("origin", "tri_a", "tri_b", "tri_c", "tri_normal")
"""Geometry of moving wall meshes in ``types.Walls`` (held only when some mesh moves)."""
COUNTERS = (
    "step_count", "next_id", "holds", "held_steps", "overflow_events", "world_overflow_events",
)  # fmt: skip
LIST_COUNTERS = ("next_id", "world_overflow_events")
"""Counters held per world."""


class CheckpointError(ValueError):
    """A checkpoint that does not fit: another version, scene or model."""


class State:
    """The device state of a run of ``model``, or of one run per world.

    Args:
        model: the static model it belongs to, or one per world (models of one structure:
            ``Solver`` checks them).
        world_capacity: particle slots of each world.
        neighbour_capacity, wall_candidate_capacity: list entries per particle (grown by the
            solver when a build overflows them).
        outlets: number of outlet boxes (mass is counted per outlet, then lost mass).
        entry_major: per-entry arrays stored entry-major (see ``SolverOptions.entry_major``).
    """

    def __init__(
        self,
        model,
        world_capacity: int,
        neighbour_capacity: int,
        wall_candidate_capacity: int,
        outlets: int = 0,
        entry_major: bool = False,
    ):
        if world_capacity < 1:
            raise ValueError("particle capacity must be at least 1")
        self.models: list[Model] = list(model) if isinstance(model, (list, tuple)) else [model]
        """The model of each world."""
        self.model = self.models[0]
        self.worlds = len(self.models)
        if self.worlds > 1 and any(m.moving_mesh for m in self.models):
            raise ValueError("worlds with moving wall meshes are not supported")
        self.device = self.model.device
        self.world_capacity = world_capacity
        """Particle slots of each world: slot i belongs to world i // world_capacity."""
        self.capacity = capacity = world_capacity * self.worlds
        """Particle slots of all worlds."""
        self.entry_major = entry_major
        self.step_count = 0
        """Steps advanced so far."""
        self.next_id = [0] * self.worlds
        """Per world: the id the next particle inserted there gets."""
        self.holds = 0
        """Times graph steps held their state for the host to sort or grow the lists."""
        self.held_steps = 0
        """Steps that held (and ran again once the host had acted; see ``FLAG_HOLD``)."""
        self.overflow_events = 0
        """Builds that overflowed a contact list (grown since)."""
        self.world_overflow_events = [0] * self.worlds
        """Per world: the builds that overflowed its lists (grown since)."""
        n = capacity
        self.x = [self._zeros(n, wp.vec3), self._zeros(n, wp.vec3)]
        self.v = [self._zeros(n, wp.vec3), self._zeros(n, wp.vec3)]
        self.w = [self._zeros(n, wp.vec3), self._zeros(n, wp.vec3)]
        self.bridges = [self._zeros(n, int), self._zeros(n, int)]
        """Liquid bridges per particle at the last step."""
        p = Particles()
        for name in PARTICLE_FIELDS:
            dtype = int if name in ("material", "flags", "id") else float
            setattr(p, name, self._zeros(n, dtype))
        self.particles = p
        self.contacts = self.allocate_contacts(neighbour_capacity, wall_candidate_capacity)
        self.world_sensors = [
            make_sensors(
                m.grid, len(m.spec.triangles), len(m.spec.walls), self.device, m.patch_layout,
                m.acoustic_pairs,
            )
            for m in self.models
        ]  # fmt: skip
        """Per world: impact-energy grid, per-triangle and per-patch accumulators
        (``sensors.py``)."""
        self.sensors = self.world_sensors[0]
        self.world_anomalies = [
            make_anomalies(len(m.spec.walls), self.device) for m in self.models
        ]
        """Per world: deep overlaps, implausible impacts, dropped wall contacts, lost
        particles."""
        self.anomalies = self.world_anomalies[0]
        self.outlets = outlets
        self.outlet_mass = self._zeros(self.worlds * (outlets + 1), float)
        """Per world: the mass taken by each outlet box, then the mass lost from the domain
        [kg]."""
        self.outlet_number = self._zeros(self.worlds * (outlets + 1), int)
        self.wall_pose = WallPose(self.model) if self.model.moving_mesh else None
        """Moving meshes only: the walls' origins and triangles, moved by each step."""
        pose = self.wall_pose
        geometry = [pose.walls] if pose is not None else [m.walls for m in self.models]
        self._geometry = wp.array(geometry, dtype=Walls, device=self.device)

    # ----------------------------------------------------------------------------- allocation
    def _zeros(self, shape, dtype) -> wp.array:
        return wp.zeros(shape, dtype=dtype, device=self.device)

    def entries(self, m: int, dtype, fill=0) -> wp.array:
        """A per-entry array (m entries per particle), indexed [entry, particle] in kernels.

        Particle-major storage (the default), seen through a transposed view, keeps one
        particle's entries in shared cache lines: 1.47 times faster on the CPU than
        entry-major (BENCHMARKS.md). Entry-major storage should coalesce a warp's loads on CUDA
        (its threads read one entry of neighbouring particles); ``dem-twin bench --layout``
        measures it. Results are the same either way.
        """
        n = self.capacity
        if self.entry_major:
            return wp.full((m, n), fill, dtype=dtype, device=self.device)
        return wp.full((n, m), fill, dtype=dtype, device=self.device).transpose()

    def allocate_contacts(self, m: int, q: int) -> Contacts:
        """Empty contact lists of ``m`` neighbours and ``q`` wall candidates per particle."""
        n, h = self.capacity, MAX_WALL_CONTACTS  # a slot for every feature a particle keeps
        rolling_c = self.model.rolling_model == ROLLING_C
        c = Contacts()
        c.neighbour = self.entries(m, int)
        c.neighbour_count = self._zeros(n, int)
        c.touching = self.entries(m, int)
        c.spring_t = self.entries(m, wp.vec3)
        c.spring_r = self.entries(m, wp.vec3) if rolling_c else self._zeros((1, 1), wp.vec3)
        c.wall_candidate = self.entries(q, int)
        c.wall_candidate_count = self._zeros(n, int)
        c.wall_slot_wall = self.entries(h, int, fill=-1)
        c.wall_slot_normal = self.entries(h, wp.vec3)
        c.wall_slot_spring_t = self.entries(h, wp.vec3)
        c.wall_slot_spring_r = self.entries(h, wp.vec3)
        c.wall_slot_state = self.entries(h, int)
        c.last_wall = wp.full(n, -1, dtype=int, device=self.device)
        c.position_at_build = self._zeros(n, wp.vec3)
        c.wall_position_at_build = self._zeros(n, wp.vec3)
        flags = np.zeros((self.worlds + 1, FLAG_COUNT), dtype=np.int32)
        flags[1:, FLAG_NEIGHBOUR_CAPACITY], flags[1:, FLAG_WALL_CANDIDATE_CAPACITY] = m, q
        c.flags = wp.array(flags.reshape(-1), dtype=int, device=self.device)
        c.world_capacity = self.world_capacity
        c.fault_ids = self._zeros(FAULT_ID_CAPACITY, int)
        c.max_overlap_ratio = self._zeros(self.worlds, float)
        return c

    def world_walls(self) -> wp.array:
        """Each world's wall geometry (the moving pose where a mesh moves), for the builds."""
        return self._geometry

    def world_slots(self, world: int) -> slice:
        """The slots of ``world``."""
        c = self.world_capacity
        return slice(world * c, (world + 1) * c)

    @property
    def neighbour_capacity(self) -> int:
        return self.contacts.neighbour.shape[0]

    @property
    def wall_candidate_capacity(self) -> int:
        return self.contacts.wall_candidate.shape[0]

    # ----------------------------------------------------------------------------- reading
    def _slots_of(self, flag: int, world: int | None) -> np.ndarray:
        """A mask of the slots whose flag is ``flag`` (in ``world``; default in any)."""
        mask = self.particles.flags.numpy() == flag
        if world is not None:
            mine = np.zeros_like(mask)
            mine[self.world_slots(world)] = True
            mask &= mine
        return mask

    def free_slots(self, world: int | None = None) -> np.ndarray:
        """Indices of unused particle slots (of ``world``; default of every world)."""
        return np.flatnonzero(self._slots_of(0, world))

    def world_outlet_mass(self, world: int = 0) -> np.ndarray:
        """The mass [kg] each outlet of ``world`` took, then the mass it lost."""
        k = self.outlets + 1
        return self.outlet_mass.numpy()[world * k : (world + 1) * k]

    def particle_arrays(self, world: int | None = None) -> dict[str, np.ndarray]:
        """Host copies of the active particles' state (device coordinates), of ``world``
        (default of every world)."""
        p = self.particles
        active = self._slots_of(1, world)
        return {
            "position": self.x[0].numpy()[active].astype(np.float64),
            "velocity": self.v[0].numpy()[active].astype(np.float64),
            "angular_velocity": self.w[0].numpy()[active].astype(np.float64),
            "radius": p.radius.numpy()[active].astype(np.float64),
            "mass": p.mass.numpy()[active].astype(np.float64),
            "material": p.material.numpy()[active].astype(np.int64),
            "id": p.id.numpy()[active].astype(np.int64),
        }

    def _world_flag(self, world: int, flag: int) -> int:
        return int(self.contacts.flags.numpy()[(world + 1) * FLAG_COUNT + flag])

    @property
    def rebuild_count(self) -> int:
        """Neighbour rebuilds of world 0 so far (read from the device)."""
        return self.rebuilds(0)

    def rebuilds(self, world: int) -> int:
        """Neighbour rebuilds of ``world`` so far (read from the device)."""
        return self._world_flag(world, FLAG_REBUILDS)

    @property
    def wall_rebuild_count(self) -> int:
        """Wall-candidate builds on their own of world 0 so far (read from the device)."""
        return self._world_flag(0, FLAG_WALL_REBUILDS)

    def max_overlap_ratio(self, reset: bool = True, world: int | None = None) -> float:
        """Largest overlap / radius since the last reset (in ``world``; default in any, and
        then every world's is reset)."""
        values = self.contacts.max_overlap_ratio.numpy()
        value = float(values.max() if world is None else values[world])
        if reset and world is None:
            self.contacts.max_overlap_ratio.zero_()
        elif reset:
            self.contacts.max_overlap_ratio[world : world + 1].zero_()
        return value

    def read_anomalies(self, world: int = 0) -> AnomalyWindow:
        """The anomalies of ``world`` since the last read (then zeroed; see
        ``core.anomalies``)."""
        return read_and_reset(self.world_anomalies[world])

    # ----------------------------------------------------------------------------- copies
    def _arrays(self) -> dict[str, wp.array]:
        """Every device array of the state, by a name that says where it lives."""
        out = {}
        for name in MOTION_FIELDS:
            out[name] = getattr(self, name)[0]
        for name in PARTICLE_FIELDS:
            out[f"particles.{name}"] = getattr(self.particles, name)
        for name in ENTRY_FIELDS + SLOT_FIELDS:
            out[f"contacts.{name}"] = getattr(self.contacts, name)
        for w, (sensors, anomalies) in enumerate(
            zip(self.world_sensors, self.world_anomalies, strict=True)
        ):
            world = f"world{w}." if w else ""
            for name in sensor_fields.FIELDS:
                out[f"{world}sensors.{name}"] = getattr(sensors, name)
            for name in (*PATCH_FIELDS, "unmapped", *NOISE_FIELDS):
                out[f"{world}sensors.patches.{name}"] = getattr(sensors.patches, name)
            for name in ANOMALY_FIELDS:
                out[f"{world}anomalies.{name}"] = getattr(anomalies, name)
        out["outlet_mass"], out["outlet_number"] = self.outlet_mass, self.outlet_number
        if self.wall_pose is not None:
            for name in WALL_POSE_FIELDS:
                out[f"wall_pose.{name}"] = getattr(self.wall_pose.walls, name)
            out["wall_pose.points"] = self.wall_pose.points
        return out

    def device_bytes(self) -> int:
        """Bytes of the state's device arrays, both buffers of each double-buffered one."""
        arrays = list(self._arrays().values())
        arrays += [getattr(self, name)[1] for name in MOTION_FIELDS]
        return array_bytes(arrays)

    def assign(self, other: "State") -> None:
        """Make this state equal to ``other`` (a state of the same model and capacity),
        reallocating the contact lists where ``other``'s have grown."""
        same = len(other.models) == len(self.models) and all(
            a is b for a, b in zip(other.models, self.models, strict=True)
        )
        if not same or other.capacity != self.capacity:
            raise ValueError("states of different models or capacities cannot be assigned")
        if self.entry_major != other.entry_major:
            raise ValueError("states of different entry layouts cannot be assigned")
        m, q = other.neighbour_capacity, other.wall_candidate_capacity
        if (m, q) != (self.neighbour_capacity, self.wall_candidate_capacity):
            self.contacts = self.allocate_contacts(m, q)
        mine = self._arrays()
        for name, src in other._arrays().items():
            copy_entries(mine[name], src)
        if self.wall_pose is not None:
            self.wall_pose.mesh.refit()
        for name in COUNTERS:
            value = getattr(other, name)
            setattr(self, name, list(value) if isinstance(value, list) else value)

    def copy(self) -> "State":
        """An independent state equal to this one."""
        out = State(
            self.models,
            self.world_capacity,
            self.neighbour_capacity,
            self.wall_candidate_capacity,
            self.outlets,
            self.entry_major,
        )
        out.assign(self)
        return out

    # ----------------------------------------------------------------------------- files
    def save(self, path, fingerprint: str, extra: dict | None = None) -> None:
        """Write a checkpoint: every array, the counters, the format version, the scene's
        ``fingerprint`` (checked on load) and ``extra`` (what the caller keeps beside the
        state: JSON values under "host", numpy arrays under any other key). Written to a
        temporary file and renamed, so a crash while saving leaves the previous one whole."""
        path = Path(path)
        extra = dict(extra or {})
        header = {
            "version": CHECKPOINT_VERSION,
            "fingerprint": fingerprint,
            "world_capacity": self.world_capacity,
            "worlds": self.worlds,
            "neighbour_capacity": self.neighbour_capacity,
            "wall_candidate_capacity": self.wall_candidate_capacity,
            "outlets": self.outlets,
            "entry_major": self.entry_major,
            "counters": {name: getattr(self, name) for name in COUNTERS},
            "host": extra.pop("host", None),
        }
        arrays = {f"state.{name}": a.numpy() for name, a in self._arrays().items()}
        arrays.update({f"extra.{name}": np.asarray(a) for name, a in extra.items()})
        tmp = path.with_name(path.name + ".tmp")
        with open(tmp, "wb") as f:
            np.savez(f, header=np.array(json.dumps(header)), **arrays)
        tmp.replace(path)

    @classmethod
    def load(cls, path, model, fingerprint: str) -> tuple["State", dict]:
        """Read a checkpoint written by ``save`` for a model of the same scene (or the models
        of its worlds, the fingerprint theirs); returns the state and the ``extra`` it was
        saved with.

        Raises:
            CheckpointError: not a checkpoint, another version, or another scene or model.
        """
        path = Path(path)
        try:
            data = np.load(path, allow_pickle=False)
            header = json.loads(str(data["header"]))
        except (OSError, ValueError, KeyError) as exc:
            raise CheckpointError(f"{path}: not a dem_twin checkpoint ({exc})") from None
        if header.get("version") != CHECKPOINT_VERSION:
            raise CheckpointError(
                f"{path}: checkpoint version {header.get('version')}, this build reads "
                f"{CHECKPOINT_VERSION}"
            )
        if header["fingerprint"] != fingerprint:
            raise CheckpointError(
                f"{path}: taken from another scene or model (fingerprint "
                f"{header['fingerprint'][:12]}, this scene {fingerprint[:12]})"
            )
        models = list(model) if isinstance(model, (list, tuple)) else [model]
        if header["worlds"] != len(models):
            raise CheckpointError(f"{path}: {header['worlds']} worlds, not {len(models)}")
        state = cls(
            models,
            header["world_capacity"],
            header["neighbour_capacity"],
            header["wall_candidate_capacity"],
            header["outlets"],
            header["entry_major"],
        )
        for name, dst in state._arrays().items():
            key = f"state.{name}"
            if key not in data.files or data[key].shape != dst.numpy().shape:
                raise CheckpointError(f"{path}: array {name} missing or of another shape")
            dst.assign(data[key])
        if state.wall_pose is not None:
            state.wall_pose.mesh.refit()
        for name, value in header["counters"].items():
            many = name in LIST_COUNTERS
            setattr(state, name, [int(v) for v in value] if many else int(value))
        extra = {k[len("extra.") :]: data[k] for k in data.files if k.startswith("extra.")}
        extra["host"] = header["host"]
        return state, extra


def array_bytes(arrays) -> int:
    """Bytes of distinct arrays: elements times element size (a transposed view of a whole
    array reports a smaller ``capacity`` than the storage it sees)."""
    seen = {id(a): a for a in arrays if isinstance(a, wp.array)}
    return sum(a.size * wp.types.type_size_in_bytes(a.dtype) for a in seen.values())


def copy_entries(dst: wp.array, src: wp.array) -> None:
    """Copy an array into another of the same shape (per-entry arrays may be transposed
    views: their contiguous storage is copied)."""
    if not src.is_contiguous:
        dst, src = dst.transpose(), src.transpose()
    wp.copy(dst, src)


class WallPose:
    """The pose of a model's walls that a state owns where some mesh moves: origins and
    triangles (in a ``types.Walls`` whose other fields are the model's) and their BVH."""

    def __init__(self, model: Model):
        self.walls = model.wall_struct()
        for name in WALL_POSE_FIELDS:
            setattr(self.walls, name, wp.clone(getattr(model.walls, name)))
        self.points = wp.clone(model.mesh.points)
        """Triangle corners of the BVH [m], three per triangle."""
        count = len(self.points)
        indices = wp.array(np.arange(count, dtype=np.int32), dtype=int, device=model.device)
        self.mesh = wp.Mesh(points=self.points, indices=indices)
        self.walls.mesh = self.mesh.id
