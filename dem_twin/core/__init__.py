"""The physics core: imports warp and numpy only."""

import os
import sys

import warp as wp

wp.config.log_level = wp.LOG_WARNING  # no module-load lines on every run


def init_device(device: str):
    """Start Warp and return ``device`` ("cpu", "cuda", "cuda:N").

    On a CPU run Warp's probe for a CUDA driver, which prints a warning from native code on
    machines without one, runs with the process's stderr silenced (nothing else writes there
    at that moment: this runs before any solver exists).

    Raises:
        ValueError: the device does not exist here, naming the devices that do.
    """
    if device == "cpu":
        sys.stderr.flush()
        saved = os.dup(2)
        devnull = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(devnull, 2)
            wp.init()
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            os.close(devnull)
    else:
        wp.init()
    names = [str(d) for d in wp.get_devices()]
    cuda = wp.is_cuda_available()
    if device not in names and not (device == "cuda" and cuda):
        why = "no CUDA device" if not cuda else f"{wp.get_cuda_device_count()} CUDA device(s)"
        raise ValueError(f"device {device!r} is not available here ({why}; devices: {names})")
    return wp.get_device(device)
