# A real TurtleBot3 Waffle Pi as its drivers and Ubuntu 20.04 + Noetic give it, not Gazebo's idealised one:
# - LDS-01 (hls_lfcd_lds_driver): no return reads 0.0, not inf; range noise grows with range (data sheet:
#   +-15 mm below 0.5 m, +-3.5 % beyond); returns are lost on dark surfaces far away and at grazing angles.
# - Raspberry Pi camera (raspicam_node): only JPEG sensor_msgs/CompressedImage at 640x480, some sensor noise.
# - Wheel odometry of a real waffle: 2 % more distance and 3 % more turn than driven (a few degrees a turn),
#   plus noise and a yaw random walk.
# - No map -> odom from anyone: without a map or SLAM nothing corrects the drift but the explorer itself.
# Run with camera_transport:=compressed for the explorer (mission.launch profile:=tb3_real does both).
# Every other value is the default of config/sim.yaml.
world: comp4034_training
seed: 0
speed: 1.0
time_limit: 0.0
physics_rate: 100.0
odom_rate: 30.0
laser_rate: 5.0
laser_range_min: 0.12
laser_range_max: 3.5
laser_noise_std: 0.01
laser_noise_relative: 0.0175
laser_no_return_zero: true
laser_dropout: 0.01
laser_dark_dropout: 0.5
laser_grazing_dropout: 0.5
camera_rate: 10.0
camera_width: 640
camera_height: 480
camera_hfov: 1.085
camera_transport: compressed
camera_jpeg_quality: 80
camera_noise_std: 3.0
camera_lighting_variation: 0.1
max_linear_accel: 1.0
max_angular_accel: 4.0
cmd_vel_timeout: 0.5
odom_linear_noise: 0.01
odom_angular_noise: 0.02
odom_yaw_drift: 0.002
odom_linear_scale_error: 0.02
odom_angular_scale_error: 0.03
odom_curvature_error: 0.0
localization: none
localization_period: 2.0
fault_scan_drop: 0.0
fault_scan_bad_beams: 0.0
fault_scan_blackout_every: 0.0
fault_scan_blackout_duration: 2.0
fault_camera_drop: 0.0
fault_camera_freeze_every: 0.0
fault_camera_freeze_duration: 3.0
fault_camera_dark_every: 0.0
fault_camera_dark_duration: 3.0
fault_camera_dark_factor: 0.15
fault_slip_every: 0.0
fault_slip_duration: 1.0
fault_slip_factor: 0.3
fault_error_every: 0.0
stats_path: ''
sync_topics: []
sync_lag: 0.12
sync_timeout: 2.0
sync_startup_timeout: 30.0
