"""Feeders: insert particles at a mass flow, with a size distribution, without overlaps.

A feeder owns a box region. At each insertion event it places new particles on a jittered
lattice inside the box (spacing 1.05 x the largest diameter, so new particles cannot overlap
each other), skipping lattice sites that an existing particle reaches. Mass that could not be
placed because the region was still occupied is carried to the next event and reported as
``mass_owed`` (a blocked chute shows up there, it is never silently dropped).
The event period is chosen, at each event for the feed rate then in force, so that one event
fills at most half the lattice; while the rate is zero the feeder looks again every
``POLL_PERIOD`` (a rate set later is picked up, as a live twin started on an empty belt needs).

The diameters come from one stream of independent draws, delivered in order: an event takes
from the front of the queue of pending diameters as many as the mass owed pays for and the free
sites hold, and the particle that does not fit yet stays first in the queue. So the delivered
particles are an unbiased sample of the distribution by number, their mass fractions converge
to the distribution's, and at most one particle's mass is owed while the region is free. (Drawing
afresh at each event and dropping the particle that would overshoot the mass owed drops coarse
particles more often: a 30/70 mix by mass of 3 and 5 mm came out 0.31/0.69.)
"""

from dataclasses import dataclass

import numpy as np

from .distributions import SizeDistribution

POLL_PERIOD = 0.1
"""Event period [s] while the feed rate in force is zero."""


@dataclass
class FeederSpec:
    name: str
    material: int
    """Material index of the inserted particles."""
    mass_flow: float
    """Mass flow [kg/s]."""
    lower: tuple
    """Region lower corner [m]."""
    upper: tuple
    """Region upper corner [m]."""
    velocity: tuple
    """Initial velocity of inserted particles [m/s]."""
    sizes: SizeDistribution
    density: float
    """Particle density [kg/m^3] (to convert mass to particle counts)."""
    start: float = 0.0
    """Start time [s]."""
    stop: float = float("inf")
    """Stop time [s]."""
    seed: int = 0
    on_belt: str | None = None
    """Belt whose surface velocity inserted particles take on top of ``velocity`` (the twin
    resolves the name at each insertion, so a belt speed change is followed)."""


class Feeder:
    """Decides what to insert; the twin reads occupancy and calls the solver."""

    def __init__(self, spec: FeederSpec):
        self.spec = spec
        self.rng = np.random.default_rng(spec.seed)
        lower, upper = np.asarray(spec.lower, float), np.asarray(spec.upper, float)
        if np.any(upper <= lower):
            raise ValueError(f"feeder {spec.name!r}: region upper must exceed lower")
        self.spacing = 1.05 * spec.sizes.largest
        counts = np.floor((upper - lower) / self.spacing).astype(int)
        if np.any(counts < 1):
            raise ValueError(
                f"feeder {spec.name!r}: region smaller than one particle spacing "
                f"({self.spacing:.4g} m)"
            )
        axes = [lower[k] + self.spacing * (np.arange(counts[k]) + 0.5) for k in range(3)]
        grid = np.meshgrid(*axes, indexing="ij")
        self.sites = np.stack([g.ravel() for g in grid], axis=1)
        self.mean_mass = spec.density * spec.sizes.mean_volume(spec.seed)
        self.event_mass = 0.5 * len(self.sites) * self.mean_mass
        """The most mass [kg] one event is planned to owe (half the lattice)."""
        self.period = self.period_at(spec.mass_flow)
        """The event period [s] at the scene's mass flow."""
        self.next_time = spec.start
        self.paid_until = spec.start
        """Simulated time [s] up to which the feed's mass has been owed."""
        self.mass_owed = 0.0
        self.pending_diameters = np.zeros(0)
        """Diameters [m] drawn and not yet inserted, in delivery order, shape [n]."""
        self.mass_inserted = 0.0
        self.count_inserted = 0
        self.held_back = 0
        """Particles the last event planned but left queued: the twin had no room for them."""

    def period_at(self, mass_flow: float) -> float:
        """The event period [s] at a feed rate [kg/s]."""
        return self.event_mass / mass_flow if mass_flow > 0 else POLL_PERIOD

    def due(self, time: float) -> bool:
        return time >= self.next_time and time < self.spec.stop

    def plan(
        self,
        time: float,
        mass_flow: float,
        occupied_centres,
        occupied_radii,
        velocity=None,
        capacity: int | None = None,
    ):
        """Particles to insert now.

        Args:
            time: current simulated time [s].
            mass_flow: the feed rate in force [kg/s] (a live input: ``Control.feed_rate``).
            occupied_centres: existing particle positions [m], shape [k, 3] (any subset that
                includes those near the region).
            occupied_radii: their radii [m].

        Returns:
            (positions [m], radii [m], velocities [m/s]) of the new particles.
            ``velocity`` [m/s] overrides the spec's (a feeder on a moving belt).
            ``capacity``: the most particles the twin can take now (its free slots); those
            beyond it stay first in the queue and their mass stays owed (counted in
            ``held_back``), so a full twin delays the feed and never loses it.
        """
        # Owe the mass up to the next event, including any gap left by a late event.
        self.next_time = time + self.period_at(mass_flow)
        self.mass_owed += mass_flow * max(self.next_time - self.paid_until, 0.0)
        self.paid_until = self.next_time
        free = np.ones(len(self.sites), dtype=bool)
        if len(occupied_centres):
            c = np.asarray(occupied_centres)
            lo = np.asarray(self.spec.lower) - self.spacing
            hi = np.asarray(self.spec.upper) + self.spacing
            near = np.all((c >= lo) & (c <= hi), axis=1)
            c, r = c[near], np.asarray(occupied_radii)[near]
            reach = 0.5 * self.spacing * np.sqrt(3.0)
            for k in range(0, len(c), 256):
                d = np.linalg.norm(self.sites[:, None, :] - c[None, k : k + 256], axis=2)
                free &= ~np.any(d < r[None, k : k + 256] + reach, axis=1)
        sites = self.sites[free]
        self.rng.shuffle(sites)
        diameters, mass = self._take(len(sites))
        self.held_back = 0
        if capacity is not None and len(diameters) > capacity:
            back = diameters[capacity:]
            self.held_back = len(back)
            self.pending_diameters = np.concatenate([back, self.pending_diameters])
            mass -= float(np.sum(self._masses(back)))
            diameters = diameters[:capacity]
        take = len(diameters)
        sites, radii = sites[:take], 0.5 * diameters
        room = 0.5 * self.spacing - radii
        jitter = self.rng.uniform(-1.0, 1.0, (take, 3)) * room[:, None]
        self.mass_owed -= mass
        self.mass_inserted += mass
        self.count_inserted += take
        v = self.spec.velocity if velocity is None else velocity
        velocity = np.tile(np.asarray(v, float), (take, 1))
        return sites + jitter, radii, velocity

    def _take(self, site_count: int) -> tuple[np.ndarray, float]:
        """Diameters [m] from the front of the queue that the mass owed pays for and
        ``site_count`` sites hold (the queue drawn on as far as needed), and their mass [kg]."""
        while True:
            paid = np.cumsum(self._masses(self.pending_diameters))
            take = min(int(np.searchsorted(paid, self.mass_owed, side="right")), site_count)
            if take < len(paid) or take == site_count:
                break
            # All pending are paid for and sites are left: draw about what the rest pays for.
            rest = self.mass_owed - (paid[-1] if len(paid) else 0.0)
            more = min(site_count - take, int(rest / self.mean_mass) + 1)
            drawn = self.spec.sizes.sample(self.rng, more)
            self.pending_diameters = np.concatenate([self.pending_diameters, drawn])
        taken = self.pending_diameters[:take]
        self.pending_diameters = self.pending_diameters[take:]
        return taken, float(paid[take - 1]) if take else 0.0

    def _masses(self, diameters: np.ndarray) -> np.ndarray:
        """Masses [kg] of spheres of ``diameters`` [m] of the feed's density."""
        return self.spec.density * np.pi / 6.0 * np.asarray(diameters, float) ** 3

    def snapshot(self) -> dict:
        """What planning has changed so far (for a checkpoint)."""
        return {
            "rng": self.rng.bit_generator.state,
            "next_time": self.next_time,
            "paid_until": self.paid_until,
            "mass_owed": self.mass_owed,
            "mass_inserted": self.mass_inserted,
            "count_inserted": self.count_inserted,
            "pending_diameters": self.pending_diameters.tolist(),
        }

    def restore(self, values: dict) -> None:
        """Continue from a ``snapshot``."""
        self.rng.bit_generator.state = values["rng"]
        for name in ("next_time", "paid_until", "mass_owed", "mass_inserted"):
            setattr(self, name, float(values[name]))
        self.count_inserted = int(values["count_inserted"])
        self.pending_diameters = np.asarray(values.get("pending_diameters", ()), float)
