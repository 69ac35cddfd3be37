# Remaining life of the wear liners, from the wear ledger: the wear depth accumulated per
# surface patch over every run of the twin on this geometry (dem_twin.liner). Published
# once per window where a wall declares its liner_thickness.

# stamp: end of the window the figures include. frame_id: frame of the positions.
std_msgs/Header header

# Fingerprint of the patch layout the ledger belongs to (a changed geometry starts anew).
string geometry

# Plant time the ledger has watched [s], over all runs.
float64 watched_time

# The first patch to wear through at the current rate: its index in the wear map
# (~/wear_map, one point per patch), its wall, its centre [m], and its remaining life in days
# at the current rate (the last liner_rate_window seconds) and at the mean rate (the ledger's
# depth over its time). first_patch is -1 when no lined patch wears.
int32 first_patch
string first_surface
geometry_msgs/Point first_position
float64 first_days_current
float64 first_days_mean

# Per patch, in the wear map's order (NaN where the wall declares no liner): liner thickness
# left [mm], days to wear through at the current rate and at the mean rate (inf where nothing
# wears).
float32[] remaining
float32[] days_current
float32[] days_mean
