# Parameters of speed_arbiter_node (loaded into its private namespace by launch/speed_arbiter.launch).
# The node validates them at start and refuses to start on an invalid value, naming it.

map_type: grid_map          # grid_map (topic elevation_map) | cloud (terrain_cloud) | octomap (octomap_binary, octomap_full)
map_layer: elevation        # GridMap layer holding the terrain height [m]
variance_layer: variance    # GridMap layer holding each cell's height variance [m^2] (elevation_mapping's); "" = none; a map without it is used without (warned once)
# vehicle_file, database_file, modes_file: set by the launch file (paths into this package by default)
initial_mode: driving       # active operation mode at start (a name from the modes file)
rate: 10.0                  # [Hz] speed_limit and speed_limits are published at this rate, input or not
preview_length: 30.0        # [m] path length ahead of the vehicle that is assessed
track_width: 0.0            # [m] distance between the wheel tracks; 0 = the vehicle's (its left and right arm pivots), another value overrides it with a warning
profile_ds: 0.0             # [m] track sample spacing; 0 = half the map resolution (at least 0.02 m)
max_gap: 0.5                # [m] unknown gaps up to this length are filled linearly
grid_resolution: 0.1        # [m] cell size when binning a cloud or an octomap (a coarser octree keeps its own)
cell_statistic: mean        # cell height from its points (cloud) or column tops (octomap): mean | max | min
fill_holes_max_cells: 2     # unknown runs of up to this many cells along a row or column of the map, between known cells, are filled linearly (every map type); 0 = off, at most 32
octomap_min_z: -100.0       # [m] octomap columns: occupied voxels below this are ignored
octomap_max_z: 100.0        # [m] octomap columns: occupied voxels above this are ignored (overhangs, trees)
map_max_height_above_base: 2.0  # [m] clouds and octomaps: points and voxels higher than this above base_frame are not the ground (ceilings, canopies); raise it where the preview climbs more than this
verification: false         # simulate the previewed profiles to verify each decision
time_budget: 0.06           # [s] wall time for the simulations of one decision (every mode together); runs that do not fit are left out (held answers, or the database with margin)
confidence: 0.9             # probability that a limit decided on random road keeps every limit of the mode, in (0.5, 0.999)
simulation_threads: -1     # threads of the simulation pool besides the deciding one; -1 = the hardware concurrency minus one (at least one)
map_timeout: 1.0            # [s] a map older than this (by receive time or header stamp) is stale: FAILSAFE
path_timeout: 2.0           # [s] a path older than this is stale: FAILSAFE
tf_timeout: 0.5             # [s] a path -> base_frame transform older than this is stale: FAILSAFE
fallback_speed: 0.0         # [m/s] commanded in FAILSAFE (never above what already stands)
unknown_terrain_speed: 1.0  # [m/s] over previewed stretches whose heights are unknown
hold_time: 1.0              # [s] after the limit falls it stays down at least this long
rise_rate: 1.0              # [m/s per s] then rises at most this fast
a_brake: 2.0                # [m/s^2] braking deceleration of the speed profile's envelope
base_frame: base_link       # the vehicle's frame; its origin is the vehicle's position on the path
clamp_cmd_vel: false        # also subscribe cmd_vel_in and publish cmd_vel capped by the limit
cmd_vel_timeout: 0.5        # [s] (with clamp_cmd_vel) a limit published longer ago than this gives zero velocity
# The model check (doc/model_check.md): the ride an IMU measures on each driven stretch against the ride predicted there.
imu_topic: ""               # sensor_msgs/Imu topic; "" = no model check
adapt_to_imu: false         # decide with the model check's scale on the predictions (needs imu_topic)
imu_timeout: 0.5            # [s] no accepted IMU message for this long: stale (WARN; the scale stands); a stamp this far ahead of the clock is refused
model_check_stretch: 10.0   # [m] driven distance per checked stretch
model_check_run_in: 5.0     # [m] previewed ground the prediction drives before each stretch
model_check_window: 20      # stretches in the running estimate
model_check_prior_weight: 4.0  # the prior ratio 1 counts as this many stretches (fading as the window fills)
model_check_warn_excess: 0.25  # WARN when measured > (1 + this) x predicted ...
model_check_warn_stretches: 3  # ... on this many stretches in a row
model_check_min_scale: 1.0  # the scale never falls below this (below 1 lets a vehicle that rides better than its model go faster)
model_check_max_scale: 2.0  # nor rises above this
model_check_max_fall: 0.01  # the scale falls by at most this per checked stretch (it rises at once)
