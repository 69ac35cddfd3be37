"""Material calibration by the angle of repose (seed section 5): heaps, the angle fitter,
the search, and the validation report against Zhou et al.'s correlation."""
