"""``dem-twin bench``: the benchmarks and the speed-against-error study, each its own command.

``bench`` alone times a dense bed (``bed``); ``bench live SCENE`` the live loop's real-time
factor; ``bench liggghts`` the CPU path against LIGGGHTS; ``bench speed-error SCENE...`` speed
against error; ``bench soak SCENE`` a long run with memory sampled; ``bench worlds SCENE``
many worlds of a scene on one device. ``python -m
dem_twin.bench`` takes the same arguments.
"""

from importlib import import_module

BENCHES = {
    "live": "dem_twin.bench.live",
    "liggghts": "dem_twin.bench.liggghts",
    "soak": "dem_twin.bench.soak",
    "speed-error": "dem_twin.bench.speed_error",
    "worlds": "dem_twin.bench.worlds",
}


def main(argv: list[str]) -> int:
    """Run the benchmark ``argv`` names (the dense bed when it names none)."""
    if argv[:1] and argv[0] in BENCHES:
        result = import_module(BENCHES[argv[0]]).main(argv[1:])
    else:
        result = import_module("dem_twin.bench.bed").main(argv)
    return result if isinstance(result, int) else 0
