# Parameters of the sim node (private ~names). Generated from minitask5/sim/settings.py by
# 'tools/param_table.py yaml sim'; a test checks that the two agree.
# World to simulate: a bare name from worlds/ or a path. [-]
world: comp4034_training
# Seed of every random source (sensor noise, odometry drift, lighting). [-]
seed: 0
# Real-time factor; 0 runs as fast as the machine and ~sync_topics allow. [x]
speed: 1.0
# Sim time after which the node exits (0: never). [s]
time_limit: 0.0
# Physics steps per sim second; /clock is published at this rate. [Hz]
physics_rate: 100.0
# Rate of /odom and the odom -> base_footprint transform. [Hz]
odom_rate: 30.0
# Rate of /scan (the LDS-01 turns at 5 Hz). [Hz]
laser_rate: 5.0
# Nearest range the laser reports. [m]
laser_range_min: 0.12
# Farthest range the laser reports. [m]
laser_range_max: 3.5
# Standard deviation of Gaussian range noise. [m]
laser_noise_std: 0.01
# Report beams with no return as 0.0 instead of inf. [-]
laser_no_return_zero: false
# Rate of camera images (0 disables the camera). [Hz]
camera_rate: 10.0
# Image width. [px]
camera_width: 640
# Image height. [px]
camera_height: 480
# Horizontal field of view (RealSense R200 colour). [rad]
camera_hfov: 1.085
# Standard deviation of per-pixel Gaussian noise. [0-255]
camera_noise_std: 0.0
# Frame brightness varies within +- this fraction. [-]
camera_lighting_variation: 0.0
# Linear acceleration limit of the drive. [m/s^2]
max_linear_accel: 1.0
# Angular acceleration limit of the drive. [rad/s^2]
max_angular_accel: 4.0
# Stop when no /cmd_vel arrived for this long (sim time). [s]
cmd_vel_timeout: 0.5
# Relative noise on each step's distance in odometry. [-]
odom_linear_noise: 0.01
# Relative noise on each step's turn in odometry. [-]
odom_angular_noise: 0.02
# Random-walk yaw drift of odometry while moving. [rad/sqrt(s)]
odom_yaw_drift: 0.001
# perfect: map -> odom corrects drift (as AMCL would); odometry: map -> odom stays at the spawn. [-]
localization: perfect
# Where to write the final statistics JSON on shutdown ('' for nowhere). [-]
stats_path: ''
# std_msgs/Header heartbeat topics of the nodes that sim time must not outrun (each node's decision cycle). [-]
sync_topics: []
# How far sim time may run ahead of the slowest heartbeat; must exceed the synced nodes' cycle period, or the simulator waits for a cycle that is not due yet. [s]
sync_lag: 0.25
# A heartbeat silent this long is no longer waited for. [s (wall)]
sync_timeout: 2.0
