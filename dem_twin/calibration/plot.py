"""PNG of a heap with its fitted flanks (matplotlib, off-screen)."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from .heap import HeapResult  # noqa: E402


def plot_heap(result: HeapResult, path: Path, title: str = "") -> None:
    fit = result.fit
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=120)
    circles = [
        Circle((x, z), r) for (x, _, z), r in zip(result.position, result.radius, strict=True)
    ]
    ax.add_collection(
        PatchCollection(circles, facecolor="#c8a165", edgecolor="#6b4f2a", linewidth=0.3)
    )
    ax.plot(fit.profile_x, fit.profile_z, "k.", markersize=3, label="surface (bin tops)")
    for flank, colour in ((fit.left, "tab:blue"), (fit.right, "tab:red")):
        xs = flank.x
        ax.plot(
            xs,
            flank.slope * xs + flank.intercept,
            "-",
            color=colour,
            linewidth=2,
            label=f"fit {flank.angle:.1f} deg",
        )
    lo, hi = result.geometry.x_range
    ax.axhline(result.geometry.base, color="0.4", linewidth=1)
    ax.set_xlim(lo * 1.05, hi * 1.05)
    ax.set_ylim(result.geometry.base - 0.05 * (hi - lo), fit.profile_z.max() * 1.1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(
        title
        or f"angle of repose {fit.angle:.1f} +- {fit.uncertainty:.1f} deg "
        f"({result.method}, {len(result.radius)} particles in the slice)"
    )
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
