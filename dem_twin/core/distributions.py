"""Particle size distributions (by diameter) for feeders."""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SizeDistribution:
    """Diameters [m] of inserted particles.

    ``kind``:
    * ``"uniform"``: diameters uniform in [minimum, maximum];
    * ``"normal"``: normal(mean, std) truncated to [minimum, maximum] (by resampling);
    * ``"sieve"``: a sieve table, ``sizes`` [m] ascending with cumulative mass fraction
      ``passing`` (0..1, last 1); the mass fraction in each band is sampled and converted to a
      number fraction (small particles are more numerous per kilogram), then diameters are
      uniform within the band.
    * ``"fixed"``: every diameter equals ``mean``.
    """

    kind: str
    minimum: float = 0.0
    maximum: float = 0.0
    mean: float = 0.0
    std: float = 0.0
    sizes: tuple = ()
    passing: tuple = ()

    def __post_init__(self) -> None:
        if self.kind == "fixed":
            ok = self.mean > 0
        elif self.kind == "uniform":
            ok = 0 < self.minimum <= self.maximum
        elif self.kind == "normal":
            ok = 0 < self.minimum <= self.mean <= self.maximum and self.std >= 0
        elif self.kind == "sieve":
            s, p = np.asarray(self.sizes, float), np.asarray(self.passing, float)
            ok = (
                len(s) >= 2
                and len(s) == len(p)
                and np.all(s > 0)
                and np.all(np.diff(s) > 0)
                and np.all(np.diff(p) >= 0)
                and p[0] >= 0
                and abs(p[-1] - 1.0) < 1e-9
            )
        else:
            raise ValueError(f"unknown size distribution {self.kind!r}")
        if not ok:
            raise ValueError(f"size distribution {self.kind!r}: inconsistent parameters {self}")

    @property
    def smallest(self) -> float:
        """Smallest diameter [m]."""
        if self.kind == "fixed":
            return self.mean
        if self.kind == "sieve":
            return float(self.sizes[np.flatnonzero(np.diff(self.passing) > 0)[0]])
        return self.minimum

    @property
    def largest(self) -> float:
        """Largest diameter [m]."""
        if self.kind == "fixed":
            return self.mean
        if self.kind == "sieve":
            return float(self.sizes[np.flatnonzero(np.diff(self.passing) > 0)[-1] + 1])
        return self.maximum

    def sample(self, rng: np.random.Generator, count: int) -> np.ndarray:
        """``count`` diameters [m]."""
        if self.kind == "fixed":
            return np.full(count, self.mean)
        if self.kind == "uniform":
            return rng.uniform(self.minimum, self.maximum, count)
        if self.kind == "normal":
            out = rng.normal(self.mean, self.std, count)
            bad = (out < self.minimum) | (out > self.maximum)
            while bad.any():
                out[bad] = rng.normal(self.mean, self.std, bad.sum())
                bad = (out < self.minimum) | (out > self.maximum)
            return out
        lo, hi = np.asarray(self.sizes[:-1]), np.asarray(self.sizes[1:])
        mass_fraction = np.diff(self.passing)
        # Number per unit mass in a band ~ mean of 1/d^3 over the band (uniform d).
        per_kg = (lo**-2 - hi**-2) / (2.0 * (hi - lo))
        number = mass_fraction * per_kg
        band = rng.choice(len(number), size=count, p=number / number.sum())
        return rng.uniform(lo[band], hi[band])

    def mean_volume(self, rng_seed: int = 0, samples: int = 20000) -> float:
        """Mean particle volume [m^3] (Monte Carlo for the truncated cases)."""
        d = self.sample(np.random.default_rng(rng_seed), samples)
        return float(np.mean(np.pi / 6.0 * d**3))
