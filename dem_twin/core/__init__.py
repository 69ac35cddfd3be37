"""The physics core: imports warp and numpy only."""

import warp as wp

wp.config.quiet = True
