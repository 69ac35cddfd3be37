# Running status of the twin: how far it has simulated, whether it keeps up with the plant,
# and the plant conditions it is simulating. Published about once a second.

# Level of state, same values as diagnostic_msgs/DiagnosticStatus.
uint8 OK = 0
uint8 WARN = 1
uint8 ERROR = 2
uint8 STALE = 3

# Values of mode.
uint8 MODE_LIVE = 0
uint8 MODE_REPLAY = 1
uint8 MODE_OFFLINE = 2

# stamp: the simulated instant the status describes: the ROS time it stands for in live
# runs, simulated time (as on /clock) in runs as fast as possible.
std_msgs/Header header

# Name of the scene being simulated (its file name without extension).
string scene

# MODE_LIVE: paced to the wall clock beside the plant; MODE_REPLAY: inputs from a recording;
# MODE_OFFLINE: as fast as possible, no live inputs.
uint8 mode

# Simulated time since the twin started [s].
float64 sim_time

# Simulated seconds advanced per wall-clock second over the last status interval [1].
# Live runs should hold 1.0; below 1.0 the solver cannot keep up (level becomes WARN).
float32 real_time_factor

# Solver time step [s].
float64 time_step

# Solver steps per wall-clock second over the last status interval [1/s].
float32 steps_per_second

# Particles (parcels when coarse-grained) in the domain now [1].
uint32 particle_count

# Most particles the twin has room for [1]. At capacity the feeder stops spawning.
uint32 particle_capacity

# Mass of material in the domain now [kg]. Rising at constant feed rate means hold-up
# (build-up or blockage) in the chute.
float64 particle_mass

# Plant inputs in use now (the last value received, or the scene's default).
# Belt speed [m/s].
float32 belt_speed
# Moisture of the material [wt %, water mass / total mass * 100].
float32 moisture
# Feed rate onto the belt [t/h].
float32 feed_rate

# Age of the newest of those inputs in wall-clock time [s]; inf when none has been received.
float32 input_age

# Overall level (OK, WARN, ERROR, STALE) and a human-readable message saying why, for
# example "real-time factor 0.62 < 0.95" or "particle capacity reached".
uint8 level
string message

# Anomalies since the twin started (each kind is an entry of /diagnostics "dem_twin:
# anomalies"): mass of the particles that left the domain [kg], and the count of every
# anomalous event (particles lost, wall contacts dropped, contacts deeper than the overlap
# limit, impacts faster than the scene allows, non-finite states, contact lists grown) [1].
# Zero in a sound run of a sound scene.
float64 lost_mass
uint32 anomaly_count

# Beside the plant's own sensors (dem_twin.monitor): the worst of the comparisons with the
# measured sound levels and outflow and of the hold-up alarms (level as above; OK when none is
# configured), and its message naming the sensor, the size of the disagreement and since when.
uint8 monitor_level
string monitor_message

# The acoustic model's free constant tracked online from the measured levels: the offset [dB]
# added to the scene's sensors.sound_gain_db, and its standard deviation [dB]. 0 and NaN when
# no measured level is subscribed.
float32 acoustic_gain_offset
float32 acoustic_gain_sigma

# Mass flow out of the chute over the last window [t/h]: measured (a belt scale; NaN when none
# is subscribed) and predicted (the twin's outlets).
float32 measured_outflow
float32 predicted_outflow
