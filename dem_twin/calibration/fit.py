"""Angle of repose from particle positions, measured automatically (not by eye).

The free surface of the heap is the highest particle top (centre z + radius) in bins along x,
one particle diameter wide. Each flank (left and right of the apex) is fitted by least squares
over the bins whose height lies between 15 % and 85 % of the heap height (the rounded apex and
the toe are left out). The angle is the mean of the two flank angles; its uncertainty combines
the regression standard errors of both flanks with half their difference (an asymmetric heap is
less certain).
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FlankFit:
    slope: float
    """dz/dx [-] (positive on the left flank)."""
    intercept: float
    """z at x = 0 [m]."""
    slope_error: float
    """Standard error of the slope [-]."""
    x: np.ndarray
    z: np.ndarray

    @property
    def angle(self) -> float:
        """Flank angle [deg]."""
        return float(np.degrees(np.arctan(abs(self.slope))))

    @property
    def angle_error(self) -> float:
        return float(np.degrees(self.slope_error / (1.0 + self.slope**2)))


@dataclass(frozen=True)
class HeapFit:
    angle: float
    """Angle of repose [deg], mean of both flanks."""
    uncertainty: float
    """One-sigma uncertainty [deg]."""
    left: FlankFit
    right: FlankFit
    base: float
    """Heap base level [m]."""
    profile_x: np.ndarray
    profile_z: np.ndarray


def _fit_line(x: np.ndarray, z: np.ndarray) -> FlankFit:
    if len(x) < 3:
        raise ValueError("too few surface points on a flank to fit (is the heap built?)")
    a = np.stack([x, np.ones_like(x)], axis=1)
    coef, residual, *_ = np.linalg.lstsq(a, z, rcond=None)
    dof = len(x) - 2
    sigma2 = float(residual[0]) / dof if dof > 0 and residual.size else 0.0
    sxx = np.sum((x - x.mean()) ** 2)
    return FlankFit(float(coef[0]), float(coef[1]), float(np.sqrt(sigma2 / sxx)), x, z)


def surface_profile(position, radius, bin_width, x_range=None):
    """Highest particle top per x bin: (bin centres [m], tops [m])."""
    x, top = position[:, 0], position[:, 2] + radius
    lo, hi = x_range if x_range is not None else (x.min(), x.max())
    edges = np.arange(lo, hi + bin_width, bin_width)
    which = np.digitize(x, edges) - 1
    centres, tops = [], []
    for b in range(len(edges) - 1):
        sel = which == b
        if sel.any():
            centres.append(0.5 * (edges[b] + edges[b + 1]))
            tops.append(top[sel].max())
    return np.array(centres), np.array(tops)


def fit_heap(position, radius, base: float, x_range=None, band=(0.15, 0.85)) -> HeapFit:
    """Fit both flanks of a heap standing on z = ``base`` [m].

    Args:
        position: particle centres [m], shape [N, 3] (only the heap's particles: those on the
            shelf or plate, in a slab through the apex).
        radius: radii [m], shape [N].
        base: level the heap stands on [m].
        x_range: (lower, upper) [m] limits of the base (the shelf or plate edges).
    """
    position, radius = np.asarray(position, float), np.asarray(radius, float)
    above = position[:, 2] + radius > base
    position, radius = position[above], radius[above]
    width = 2.0 * float(np.median(radius))
    px, pz = surface_profile(position, radius, width, x_range)
    height = pz - base
    apex = int(np.argmax(height))
    h_max = height[apex]
    in_band = (height > band[0] * h_max) & (height < band[1] * h_max)
    left = in_band & (np.arange(len(px)) < apex)
    right = in_band & (np.arange(len(px)) > apex)
    fl, fr = _fit_line(px[left], pz[left]), _fit_line(px[right], pz[right])
    angle = 0.5 * (fl.angle + fr.angle)
    spread = 0.5 * abs(fl.angle - fr.angle)
    sigma = float(np.sqrt(0.25 * (fl.angle_error**2 + fr.angle_error**2) + spread**2))
    return HeapFit(angle, sigma, fl, fr, base, px, pz)
