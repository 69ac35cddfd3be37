"""Anomalies found on the device: events a correct run of a sound scene does not have.

Each kind is counted, and the first ``RECORD_CAPACITY`` events of an accumulation window are
recorded with the particle's id, the place [m, device coordinates], the wall body involved
(-1: none or another particle) and a value:

* ``DEEP_OVERLAP``: a contact whose overlap went beyond ``StepParams.overlap_limit`` of the
  radius (value: overlap / radius); counted once per contact, when it goes that deep.
* ``IMPLAUSIBLE_IMPACT``: an impact faster than the scene allows (``Anomalies.speed_limit``
  plus the wall's own surface speed; twice the limit between two particles). Its energy is
  not added to the impact grid (value: the energy it would have added [J]). Checked where
  impacts are recorded, so in scenes with an impact grid.
* ``DROPPED_WALL_CONTACT``: a particle touching more distinct wall features than
  ``MAX_WALL_CONTACTS``: the farthest contact goes (value: its distance [m]).
* ``LOST``: a particle that left the domain box, or whose position is not finite (value: its
  mass [kg]; the wall is the one it last touched). Lost mass is also summed per domain face
  (``DOMAIN_FACES``) and per last-touched wall.

Counts use atomic adds, so they are exact on any device; which events fill the records
first is the threads' order (fixed on the CPU).
"""

from dataclasses import dataclass

import numpy as np
import warp as wp

DEEP_OVERLAP = wp.constant(0)
IMPLAUSIBLE_IMPACT = wp.constant(1)
DROPPED_WALL_CONTACT = wp.constant(2)
LOST = wp.constant(3)
KINDS = ("deep_overlap", "implausible_impact", "dropped_wall_contact", "lost")
"""Names of the kinds, in index order."""
RECORD_CAPACITY = 256
"""Events recorded in full per accumulation window (all are counted)."""
DOMAIN_FACES = ("x-", "x+", "y-", "y+", "z-", "z+", "non-finite position")
"""Faces of the domain box a lost particle left through (last: its position was not finite),
in the order of the lost masses in ``Anomalies.sums``."""


SUM_IMPLAUSIBLE = wp.constant(0)
"""Index into ``Anomalies.sums``: energy of the implausible impacts [J], kept out of the grid."""
SUM_LOST_FACE = wp.constant(1)
"""First of seven indices into ``Anomalies.sums``: mass lost through each face of the domain
box [kg] (``DOMAIN_FACES`` order); then, from ``SUM_LOST_WALL``, mass lost per wall body it
last touched [kg], W + 1 entries (last: none)."""
SUM_LOST_WALL = wp.constant(8)


@wp.struct
class Anomalies:
    """Counters and records, in few arrays: a kernel that takes this struct copies it for
    each thread on the CPU, where a particle slot costs its arguments' size."""

    speed_limit: wp.array(dtype=float)
    """Fastest a particle can move in the scene [m/s], shape [1]: set by the host (it follows
    the live belt speeds), read by the step; not reset with the counters."""
    counts: wp.array(dtype=int)
    """Events per kind, then the records taken (may exceed the capacity: the rest were only
    counted), shape [len(KINDS) + 1]."""
    record_ints: wp.array2d(dtype=int)
    """Kind, particle id and wall body (-1: none) of each record, shape [RECORD_CAPACITY, 3]."""
    record_floats: wp.array2d(dtype=float)
    """Where it happened [m, device coordinates] and the value, shape [RECORD_CAPACITY, 4]."""
    sums: wp.array(dtype=float)
    """Implausible energy [J] and lost mass [kg] (``SUM_*``), shape [8 + W + 1]."""


@wp.func
def record_anomaly(
    anomalies: Anomalies, kind: int, particle: int, wall: int, where: wp.vec3, value: float
):
    """Count one event and record it while records are free."""
    wp.atomic_add(anomalies.counts, kind, 1)
    k = wp.atomic_add(anomalies.counts, anomalies.counts.shape[0] - 1, 1)
    if k < anomalies.record_ints.shape[0]:
        anomalies.record_ints[k, 0] = kind
        anomalies.record_ints[k, 1] = particle
        anomalies.record_ints[k, 2] = wall
        anomalies.record_floats[k, 0] = where[0]
        anomalies.record_floats[k, 1] = where[1]
        anomalies.record_floats[k, 2] = where[2]
        anomalies.record_floats[k, 3] = value


FIELDS = ("counts", "record_ints", "record_floats", "sums")
"""The fields read and reset each window (not the speed limit)."""


def make_anomalies(wall_count: int, device) -> Anomalies:
    """Zeroed counters for a model of ``wall_count`` wall bodies."""
    a = Anomalies()
    a.speed_limit = wp.full(1, float("inf"), dtype=float, device=device)
    a.counts = wp.zeros(len(KINDS) + 1, dtype=int, device=device)
    a.record_ints = wp.zeros((RECORD_CAPACITY, 3), dtype=int, device=device)
    a.record_floats = wp.zeros((RECORD_CAPACITY, 4), dtype=float, device=device)
    a.sums = wp.zeros(SUM_LOST_WALL + wall_count + 1, dtype=float, device=device)
    return a


@dataclass
class AnomalyWindow:
    """Host copy of one window's anomalies (positions still in device coordinates)."""

    counts: dict[str, int]
    records: list[dict]
    """At most ``RECORD_CAPACITY``: kind, particle, wall (index, -1 none), position, value."""
    implausible_energy: float
    """[J]"""
    lost_face_mass: dict[str, float]
    """[kg] per domain face."""
    lost_wall_mass: np.ndarray
    """[kg] per wall body, last entry: particles that touched no wall."""


def read_and_reset(anomalies: Anomalies) -> AnomalyWindow:
    """Host copies of the counters, then zero them (one accumulation window)."""
    host = {name: getattr(anomalies, name).numpy().copy() for name in FIELDS}
    counts, ints, floats, sums = (host[name] for name in FIELDS)
    taken = min(int(counts[-1]), RECORD_CAPACITY)
    records = [
        {
            "kind": KINDS[int(ints[k, 0])],
            "particle": int(ints[k, 1]),
            "wall": int(ints[k, 2]),
            "position": floats[k, :3].astype(float),
            "value": float(floats[k, 3]),
        }
        for k in range(taken)
    ]
    for name in FIELDS:
        getattr(anomalies, name).zero_()
    faces = sums[SUM_LOST_FACE : SUM_LOST_FACE + len(DOMAIN_FACES)]
    return AnomalyWindow(
        counts={kind: int(counts[k]) for k, kind in enumerate(KINDS)},
        records=records,
        implausible_energy=float(sums[SUM_IMPLAUSIBLE]),
        lost_face_mass={f: float(m) for f, m in zip(DOMAIN_FACES, faces, strict=True)},
        lost_wall_mass=sums[SUM_LOST_WALL:].astype(float),
    )
