"""Trials of a calibration: several independent heaps at one friction level, with statistics.

One heap's angle scatters by 2-3 deg from one packing to the next, so a trial is a set of heaps
of one material that differ only in their feed's seed (sizes, insertion sites, jitter). A trial
reports the mean angle, its standard error (the heap-to-heap standard deviation over the
square root of the count) and that standard deviation. Heaps run side by side in one scene
(``build_heaps``); ``jobs`` worker processes may each build a share of them.
"""

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .heap import HeapSpec, build_heaps

Z95 = 1.96
"""Half-width of a 95 % interval in standard errors (normal: the means of 6 or more heaps)."""
STUDENT_T95 = {2: 12.71, 3: 4.30, 4: 3.18, 5: 2.78, 6: 2.57, 7: 2.45, 8: 2.36, 9: 2.31, 10: 2.26}
"""Two-sided 95 % Student t quantiles by number of heaps (n - 1 degrees of freedom), for
trials of few heaps; from 11 heaps on, 2.23 falls towards 1.96 and ``Z95`` is used past 30."""


def t95(count: int) -> float:
    """Half-width of the 95 % interval of a mean of ``count`` heaps, in standard errors."""
    if count in STUDENT_T95:
        return STUDENT_T95[count]
    if count <= 30:
        return 2.23 - (2.23 - 2.05) * (count - 11) / 19.0  # t(10 dof) 2.23 to t(29 dof) 2.05
    return Z95


@dataclass
class Spread:
    """One figure over independent samples (heaps of one case, runs with other feed seeds):
    mean, standard deviation, standard error and 95 % interval (Student t)."""

    values: list

    @property
    def count(self) -> int:
        return len(self.values)

    @property
    def mean(self) -> float:
        return float(np.mean(self.values))

    @property
    def std(self) -> float:
        """Sample-to-sample standard deviation (infinite for one sample)."""
        return float(np.std(self.values, ddof=1)) if self.count > 1 else math.inf

    @property
    def error(self) -> float:
        """Standard error of the mean."""
        return self.std / math.sqrt(self.count)

    @property
    def half_width(self) -> float:
        """Half-width of the mean's 95 % interval."""
        return t95(self.count) * self.error if self.count > 1 else math.inf

    def differs_from(self, other: "Spread") -> bool:
        """Whether the two means differ by more than their combined 95 % half-width
        (Welch's standard error, Student t of the smaller sample)."""
        se = math.hypot(self.error, other.error)
        return abs(self.mean - other.mean) > t95(min(self.count, other.count)) * se

    def text(self, digits: int = 3) -> str:
        """``mean +- standard error (s spread)`` in ``digits`` significant figures."""
        return f"{self.mean:.{digits}g} +- {self.error:.2g} (s {self.std:.2g})"


@dataclass
class Trial:
    """Heaps at one friction level (and cohesion scale)."""

    level: float
    tension_scale: float
    angles: list = field(default_factory=list)
    """Each heap's angle [deg] (0 where the material spread flat, no flank to fit)."""
    seeds: list = field(default_factory=list)
    wall_s: float = 0.0

    @property
    def count(self) -> int:
        return len(self.angles)

    @property
    def mean(self) -> float:
        return Spread(self.angles).mean

    @property
    def spread(self) -> float:
        """Heap-to-heap standard deviation [deg]."""
        return Spread(self.angles).std

    @property
    def error(self) -> float:
        """Standard error of the mean [deg]."""
        return Spread(self.angles).error

    @property
    def half_width(self) -> float:
        """Half-width of the mean's 95 % interval [deg]."""
        return Spread(self.angles).half_width

    @classmethod
    def from_record(cls, record: dict) -> "Trial":
        """The trial a calibration record's ``trials`` entry holds (``record``'s inverse)."""
        return cls(
            float(record["level"]),
            float(record["tension_scale"]),
            [float(a) for a in record["angles_deg"]],
            [int(s) for s in record["seeds"]],
            float(record.get("wall_s", 0.0)),
        )

    def record(self) -> dict:
        return {
            "level": round(self.level, 4),
            "tension_scale": self.tension_scale,
            "heaps": self.count,
            "mean_deg": round(self.mean, 2),
            "standard_error_deg": round(self.error, 2),
            "spread_deg": round(self.spread, 2),
            "angles_deg": [round(a, 2) for a in self.angles],
            "seeds": list(self.seeds),
            "wall_s": round(self.wall_s, 1),
        }


def heap_angle(result) -> float:
    """A heap's fitted angle [deg] (0 where the material spread flat: no flank to fit)."""
    return 0.0 if isinstance(result, ValueError) else result.fit.angle


def _heaps(specs: list[HeapSpec], workdir: Path, device: str, measure) -> list:
    return [measure(r) for r in build_heaps(specs, workdir, device)]


def run_heaps(
    specs: list[HeapSpec], workdir: Path, device: str = "cpu", jobs: int = 1, measure=heap_angle
):
    """``measure`` (by default the angle [deg]) of each heap of ``specs`` (in order) and the
    wall time [s]: one run of all side by side, or ``jobs`` worker processes each running a
    share (on the CPU, or on a GPU that small heaps leave mostly idle). ``measure`` takes a
    HeapResult or the ValueError of a flat heap (a module-level function: it crosses into
    the workers)."""
    start = time.perf_counter()
    if jobs <= 1 or len(specs) == 1:
        angles = _heaps(specs, workdir, device, measure)
    else:
        from ..workers import worker_pool

        shares = [specs[k::jobs] for k in range(jobs) if specs[k::jobs]]
        with worker_pool(len(shares)) as pool:
            futures = [
                pool.submit(_heaps, share, workdir / f"job{k}", device, measure)
                for k, share in enumerate(shares)
            ]
            results = [f.result() for f in futures]
        angles = [None] * len(specs)
        for k, share_angles in enumerate(results):
            angles[k::jobs] = share_angles
    return angles, time.perf_counter() - start
