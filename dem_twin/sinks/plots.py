"""Heat maps of per-triangle quantities on the geometry (matplotlib, off-screen)."""

from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402


def wall_map(triangles, values, label: str, path: Path, title: str, vmax=None) -> None:
    """Triangles seen from the side (x-z) and from above (x-y), coloured by ``values`` (on
    0..vmax, default the largest value). Triangles are drawn in order of value, so where walls
    overlap in a view (a chute's side plates cover its inside seen from the side) the view
    shows the largest value behind each point."""
    order = np.argsort(values, kind="stable")
    triangles, values = np.asarray(triangles)[order], np.asarray(values)[order]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), dpi=110)
    vmax = max(float(values.max()) if vmax is None else float(vmax), 1e-30)
    for ax, (a, b), name in zip(axes, ((0, 2), (0, 1)), ("side (x-z)", "plan (x-y)"), strict=True):
        polys = PolyCollection(
            triangles[:, :, [a, b]], array=values, cmap="inferno", edgecolors="0.6", linewidths=0.2
        )
        polys.set_clim(0.0, vmax)
        ax.add_collection(polys)
        ax.autoscale()
        ax.set_aspect("equal")
        ax.set_title(name)
        ax.set_xlabel("x [m]")
        ax.set_ylabel(("x", "y", "z")[b] + " [m]")
    fig.colorbar(polys, ax=axes, label=label, shrink=0.8)
    fig.suptitle(title)
    fig.savefig(path)
    plt.close(fig)


def ke_profile_plot(profiles: dict, path: Path) -> None:
    """Mean kinetic energy per particle against height, one line per run (``profiles``: run
    name to its ke_profile.csv), like the seed's Graph 4 along the flow."""
    fig, ax = plt.subplots(figsize=(6, 6), dpi=110)
    for name, csv_path in profiles.items():
        data = np.genfromtxt(csv_path, delimiter=",", names=True)
        ax.plot(data["mean_kinetic_energy_J"], data["height_m"], marker=".", label=name)
    ax.set_xlabel("mean kinetic energy per particle [J]")
    ax.set_ylabel("height [m]")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(path)
    plt.close(fig)
