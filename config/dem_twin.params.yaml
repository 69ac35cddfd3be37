# Parameters of the dem_twin node (dem-twin node --ros-args --params-file THIS_FILE).
# These are the defaults the node declares (dem_twin/ros/parameters.py; a test keeps the two
# equal). "At configure" parameters take effect at the next configure transition; the others
# act at once. Ranges are enforced on every change; a rejected change keeps the old value.
dem_twin:
  ros__parameters:
    # Scene YAML: a path, or the name of a file in config/scenes (share/dem_twin/config/scenes).
    scene: demo_transfer.yaml            # at configure
    # Where the solver runs: cpu, cuda or cuda:N.
    device: cpu                          # at configure
    # true: simulated time follows the wall clock (live twin); the real-time factor in
    # ~/status and /diagnostics says when the device cannot keep up. false: as fast as
    # possible, publishing simulated time on /clock (consumers set use_sim_time).
    realtime: true
    # Accumulation window of ~/impact_energy, its cloud and ~/sound_levels [s, simulated].
    window: 1.0                          # 0.01 - 600, at configure
    # Rate of ~/status and /diagnostics [Hz, wall clock].
    publish_rate: 1.0                    # 0.1 - 50, at activate
    # Particles as sensor_msgs/PointCloud2 on ~/particles [Hz]; 0 turns them off.
    particles_rate: 0.0                  # 0 - 10, at activate
    # frame_id of every output (the scene's coordinates, REP 103: z up).
    frame_id: chute
    # The belt that the belt_speed input drives; empty: the belt the first feeder loads.
    belt: ""                             # at configure
    # An input silent for this long [s, wall clock] is reported stale in /diagnostics (the
    # twin keeps running on its last good value).
    input_timeout: 5.0                   # 0.1 - 3600
    # Write the run's files here when it ends (cleanup, shutdown, SIGINT or SIGTERM): grid and
    # wear npz, sound levels and flows csv, heat maps, summary.json. Empty: off. The windows
    # are kept in memory until then: for runs of bounded length.
    record_dir: ""                       # at configure
    # Record every input as received and every output to an MCAP file (ros2 bag, Foxglove,
    # rosbags and rerun read it), with the scene, its meshes and these parameters attached:
    # enough to replay the run. The file is complete on disk every half second (a killed
    # node loses at most the last second); SIGINT and SIGTERM finish it.
    record: false                        # at configure
    record_path: ""                      # empty: bags/dem_twin_<UTC time>.mcap, at configure
    # Continue from a checkpoint of this scene (empty: from its start), and write one to
    # checkpoint_path every checkpoint_period seconds and at shutdown (empty: off): after a
    # crash, start again with checkpoint set to that file.
    checkpoint: ""                       # at configure
    # Other scenes run beside scene as worlds of one solver, under the same plant inputs
    # (design options, or an ensemble): each world's outputs under ~/world_<k>/, the worlds'
    # mean and spread of each window under ~/ensemble/mean/ and ~/ensemble/spread/. Not with
    # checkpoints.
    worlds: [""]                         # empty: scene alone, at configure
    # Or an ensemble file (a sweep's ensemble section: members, seed, perturb): its members,
    # drawn around scene (bulk material, feed seeds, input offsets), run beside it as worlds;
    # each plant input reaches a member with the member's offset added.
    ensemble: ""                         # empty: none, at configure
    checkpoint_path: ""                  # at configure
    checkpoint_period: 60.0              # 1 - 86400 [s, wall clock], at activate
    # The rerun viewer: serve the stream on view_port (0: off) at view_bind (this machine
    # only unless changed; connect with rerun rerun+http://127.0.0.1:PORT/proxy), and/or save
    # it to view_rrd. At most view_max_particles particles are sent per window.
    view_port: 0                         # 0 - 65535, at configure
    view_bind: 127.0.0.1                 # at configure
    view_rrd: ""                         # at configure
    view_max_particles: 100000           # 0 - 10000000
    # Configure and activate at start-up; false waits for lifecycle transitions.
    autostart: true
    # Input topics (std_msgs/Float32, sensor-data QoS); remapping works too.
    belt_speed_topic: belt_speed         # [m/s], at configure
    moisture_topic: moisture             # [wt %], at configure
    feed_rate_topic: feed_rate           # [t/h], at configure
    # Accepted input values [low, high]; anything else (and NaN or inf) is rejected, counted
    # in /diagnostics and logged, and the last good value stays in force.
    belt_speed_range: [0.0, 10.0]        # [m/s]
    moisture_range: [0.0, 15.0]          # [wt %]; the scene's liquid.max_moisture also bounds it
    feed_rate_range: [0.0, 5000.0]       # [t/h]
    # Beside the plant's own sensors (times in simulated seconds: the plant's in a live run).
    # Measured levels per microphone (std_msgs/Float32 [dB], {mic}: the scene's microphone
    # name), in dB(A) or unweighted (Z), and the measured mass flow out of the chute (a belt
    # scale [t/h]) weighed at outflow_outlets (empty: every outlet). Empty topics: off.
    measured_sound_topic: ""             # e.g. /plant/sound/{mic}, at configure
    measured_sound_weighting: A          # A or Z, at configure
    measured_outflow_topic: ""           # at configure
    outflow_outlets: [""]                # at configure
    # Nothing is judged before monitor_warmup; an alarm is raised after monitor_hold seconds
    # of disagreement and cleared after as long without.
    monitor_warmup: 3.0                  # 0 - 3600 [s]
    monitor_hold: 2.0                    # 0 - 600 [s]
    # |measured - predicted| for WARN and ERROR: levels [dB], outflow [share of the feed rate].
    sound_warn: 3.0                      # 0.1 - 60 [dB]
    sound_error: 6.0                     # 0.1 - 60 [dB]
    outflow_warn: 0.25                   # 0.01 - 10
    outflow_error: 0.5                   # 0.01 - 10
    # The acoustic gain tracked online (a Kalman filter): drift [dB per sqrt(hour)], one
    # window's measurement error [dB], the largest offset from sensors.sound_gain_db [dB], and
    # the gate [standard deviations] beyond which a level raises an alarm instead.
    gain_drift: 1.0                      # 0 - 100
    gain_noise: 1.5                      # 0.01 - 60
    gain_bound: 6.0                      # 0 - 60
    gain_gate: 3.0                       # 1 - 100
    # Hold-up from the twin's own state over holdup_span seconds, at a steady feed and never
    # over the first holdup_warmup seconds (the chute filling): held mass or a watched region
    # (scene key regions) growing faster than these shares of the feed: WARN; the outflow
    # below these shares of the inflow: WARN, ERROR.
    holdup_warmup: 5.0                   # 0 - 3600 [s]
    holdup_span: 5.0                     # 0.5 - 3600 [s]
    holdup_rise: 0.15                    # 0 - 10
    region_rise: 0.1                     # 0 - 10
    outflow_balance_warn: 0.7            # 0 - 1
    outflow_balance_error: 0.3           # 0 - 1
    # The wear ledger (wear accumulated across runs, crash-safe; a changed geometry starts a
    # new one): loaded at configure, saved every wear_ledger_period [s, wall clock] and at
    # shutdown; wear_ledger_add false reads it without adding (replays). Liner life on
    # ~/liner_life where walls declare liner_thickness, at the rate of the last
    # liner_rate_window seconds and at the mean rate.
    wear_ledger: ""                      # at configure
    wear_ledger_add: true
    wear_ledger_period: 10.0             # 1 - 86400 [s], at activate
    liner_rate_window: 60.0              # 0.1 - 86400 [s], at configure
