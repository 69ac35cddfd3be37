"""Wear that builds across restarts, and the liners' remaining life.

A ``WearLedger`` holds, per surface patch (``Twin.patch_meta``), the wear depth [mm]
accumulated over the plant time the twin has watched, and that time [s]: each accumulation
window adds its depth (the window's wear rate times its span). The ledger is saved
crash-safely (written beside the file, flushed to disk, then renamed over it, so a reader
finds the old ledger or the new, never half of one) and reloaded at start when its geometry
fingerprint matches the twin's patches. A changed geometry starts a new ledger, keeping the
old file beside it and saying so.

Remaining life: where a wall declares its liner's thickness (``liner_thickness``), each
patch's days until the wear reaches it, at the current rate (the last ``recent`` seconds of
windows) and at the mean rate (the ledger's depth over its time).
"""

import hashlib
import json
import os
from collections import deque
from pathlib import Path

import numpy as np

SECONDS_PER_YEAR = 365.25 * 86400.0
FORMAT = 1
"""The ledger file's format version."""


def geometry_fingerprint(patches: dict) -> str:
    """A digest of the patch layout (centres and normals to the micrometre, areas to the
    square millimetre, owning walls): equal layouts give equal fingerprints."""
    digest = hashlib.sha256()
    for key, scale in (("centre", 1e6), ("normal", 1e6), ("area", 1e6)):
        values = np.round(np.asarray(patches[key], float) * scale).astype(np.int64)
        digest.update(values.tobytes())
    digest.update(np.asarray(patches["wall"], np.int64).tobytes())
    return digest.hexdigest()[:16]


class WearLedger:
    """Accumulated wear per patch, its watched time and the recent windows' rates.

    Args:
        patches: ``Twin.patch_meta()`` (``centre``, ``normal``, ``area``, ``wall``, and
            ``liner_thickness`` [m] per patch, 0 where the wall declares none).
        recent: seconds of windows the current rate is taken over.
    """

    def __init__(self, patches: dict, recent: float = 60.0):
        self.fingerprint = geometry_fingerprint(patches)
        count = len(patches["area"])
        self.depth_mm = np.zeros(count)
        self.watched_s = 0.0
        self.thickness_mm = 1e3 * np.asarray(patches.get("liner_thickness", np.zeros(count)))
        self.recent = float(recent)
        self._recent = deque()  # (span s, depth mm per patch)

    def add(self, rate_mm_per_year: np.ndarray, span: float) -> None:
        """One window of ``span`` [s] at ``rate_mm_per_year`` per patch."""
        depth = np.asarray(rate_mm_per_year, float) * span / SECONDS_PER_YEAR
        self.depth_mm += depth
        self.watched_s += span
        self._recent.append((span, depth))
        while sum(s for s, _ in self._recent) - self._recent[0][0] >= self.recent:
            self._recent.popleft()

    def current_rate(self) -> np.ndarray:
        """[mm/year] per patch over the recent windows (zeros before the first)."""
        span = sum(s for s, _ in self._recent)
        if span <= 0.0:
            return np.zeros_like(self.depth_mm)
        return sum(d for _, d in self._recent) / span * SECONDS_PER_YEAR

    def mean_rate(self) -> np.ndarray:
        """[mm/year] per patch over the whole ledger."""
        if self.watched_s <= 0.0:
            return np.zeros_like(self.depth_mm)
        return self.depth_mm / self.watched_s * SECONDS_PER_YEAR

    def life(self) -> dict:
        """Remaining life per patch in days at the current and at the mean rate (inf where
        nothing wears, nan where no liner is declared), and the first patch to wear through
        at the current rate (``first``: index, or -1 when none wears)."""
        lined = self.thickness_mm > 0.0
        left = np.where(lined, np.maximum(self.thickness_mm - self.depth_mm, 0.0), np.nan)
        out = {"remaining_mm": left}
        for key, rate in (("days_current", self.current_rate()), ("days_mean", self.mean_rate())):
            with np.errstate(divide="ignore", invalid="ignore"):
                days = np.where(rate > 0.0, left / rate * 365.25, np.inf)
            out[key] = np.where(lined, days, np.nan)
        finite = np.where(lined, out["days_current"], np.inf)
        out["first"] = int(np.argmin(finite)) if np.isfinite(finite).any() else -1
        return out

    # ------------------------------------------------------------------ persistence
    def save(self, path: Path) -> None:
        """Write the ledger to ``path`` crash-safely (beside, flushed, renamed over)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        header = {"format": FORMAT, "fingerprint": self.fingerprint, "watched_s": self.watched_s}
        spare = path.with_name(path.name + ".tmp")
        with open(spare, "wb") as f:
            np.savez(f, header=json.dumps(header), depth_mm=self.depth_mm)
            f.flush()
            os.fsync(f.fileno())
        os.replace(spare, path)
        folder = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(folder)
        finally:
            os.close(folder)

    def load(self, path: Path) -> str:
        """Continue from the ledger at ``path``; returns what was done, for the log: loaded,
        none there yet, or a new ledger begun (the old file kept as ``PATH.<fingerprint>``)
        because its geometry differs or it cannot be read."""
        path = Path(path)
        if not path.exists():
            return f"wear ledger {path}: none yet, a new one begins"
        try:
            with np.load(path) as data:
                header = json.loads(str(data["header"]))
                depth = np.asarray(data["depth_mm"], float)
        except (OSError, ValueError, KeyError) as exc:
            kept = path.with_name(f"{path.name}.unreadable")
            os.replace(path, kept)
            return f"wear ledger {path}: unreadable ({exc}); kept as {kept}, a new one begins"
        if header.get("fingerprint") != self.fingerprint or len(depth) != len(self.depth_mm):
            kept = path.with_name(f"{path.name}.{header.get('fingerprint', 'old')}")
            os.replace(path, kept)
            return (
                f"wear ledger {path}: made for another geometry (fingerprint "
                f"{header.get('fingerprint')} against {self.fingerprint}); kept as {kept}, "
                "a new one begins"
            )
        self.depth_mm = depth
        self.watched_s = float(header["watched_s"])
        days = self.watched_s / 86400.0
        return (
            f"wear ledger {path}: continued ({days:.3g} days watched, geometry {self.fingerprint})"
        )
