"""Compare CUDA-graph stepping with plain launches on a feeder scene (device debugging aid).

Run from the repository root on a CUDA machine: python tools/graph_check.py
"""

import sys

sys.path.insert(0, ".")

import dem_twin  # noqa: E402
from tests.core.test_timestep_feeders import _feed_scene  # noqa: E402

for graph in (50, 0):
    twin = dem_twin.Twin(_feed_scene(10.0, outlet=False), device="cuda")
    twin.graph_steps = graph
    for _ in range(6):
        twin.run(0.05)
        p = twin.particles()
        d = twin.diagnostics()
        zmin = p["position"][:, 2].min() if len(p["id"]) else 0.0
        print(
            f"graph={graph} t={twin.time:.3f} n={len(p['id'])} mass={p['mass'].sum():.4f} "
            f"inserted={twin.feeders[0].mass_inserted:.4f} lost={d['lost_mass']:.4f} "
            f"rebuilds={d['rebuilds']} zmin={zmin:.3f} faults={len(twin.faults)}",
            flush=True,
        )
