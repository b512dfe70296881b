# Arbiter scenario for test/launch/test_arbiter_scenarios.py: a closed 4 m x 4 m room, the robot
# at its centre facing +x, and a blue tile starting 0.3 m ahead of the robot.
name: room_tile_ahead
robot: {pose: [0.0, 0.0, 0.0]}
walls:
  - {center: [0.0, 2.05], size: [4.2, 0.1], yaw: 0.0, height: 1.0, color: [0.8, 0.8, 0.78]}
  - {center: [0.0, -2.05], size: [4.2, 0.1], yaw: 0.0, height: 1.0, color: [0.8, 0.8, 0.78]}
  - {center: [2.05, 0.0], size: [4.2, 0.1], yaw: 1.5708, height: 1.0, color: [0.8, 0.8, 0.78]}
  - {center: [-2.05, 0.0], size: [4.2, 0.1], yaw: 1.5708, height: 1.0, color: [0.8, 0.8, 0.78]}
tiles:
  - {center: [0.55, 0.0], size: [0.5, 0.5], yaw: 0.0}
