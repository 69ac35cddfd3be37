# Impact energy that the bulk material delivered to the chute's walls during one
# accumulation window, binned on a regular grid of cubic cells (the wear map).
#
# An impact is a particle-wall contact that begins during the window; its energy is the
# normal impact energy at first touch, 0.5 * m * v_n^2 (the seed's measure), with v_n the
# component along the contact normal of the particle velocity relative to the wall surface
# (a moving belt or a rotating drum counts its surface velocity). The impact is binned into
# the cell that holds the contact point. Energies are
# those of the real material: when the twin coarse-grains (one parcel standing for several
# particles) it scales the parcel energy to the mass it represents.
#
# Cell (ix, iy, iz) spans origin + cell_size * [ix, ix+1) x [iy, iy+1) x [iz, iz+1) in
# header.frame_id, and its value sits at flat index i = ix + nx * (iy + ny * iz)
# (x fastest, then y, then z). Cells that no wall passes through stay 0.

# stamp: end of the accumulation window, in simulated time (ROS time in live runs).
# frame_id: frame of the grid axes (REP 103: x, y, z right handed, z up), usually the chute's.
std_msgs/Header header

# Lower corner of cell (0, 0, 0) in header.frame_id [m].
geometry_msgs/Point origin

# Edge length of every (cubic) cell [m].
float64 cell_size

# Number of cells along x, y and z [1]. energy and impact_count have nx * ny * nz entries.
uint32 nx
uint32 ny
uint32 nz

# Length of the accumulation window that ends at header.stamp [s]. Divide energy by it for
# the impact power [W]. Windows of consecutive messages do not overlap.
float64 window_duration

# Impact energy per cell over the window [J], length nx * ny * nz, x fastest.
float32[] energy

# Number of impacts per cell over the window [1], length nx * ny * nz, x fastest.
uint32[] impact_count

# Sum of energy over all cells [J], accumulated in double precision.
float64 energy_total

# Sum of impact_count over all cells [1].
uint64 impact_count_total

# Impacts that fell outside the grid during the window and are in none of the cells, nor in
# the totals [1]. Non-zero means the grid does not cover every wall the material touches.
uint64 impact_count_outside
