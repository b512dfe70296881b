# Arbiter scenario for test/launch/test_arbiter_scenarios.py: a closed 4 m x 4 m room, the robot
# at its centre facing +x, and a red hydrant 1.4 m straight ahead.
name: room_red_ahead
robot: {pose: [0.0, 0.0, 0.0]}
walls:
  - {center: [0.0, 2.05], size: [4.2, 0.1], yaw: 0.0, height: 1.0, color: [0.8, 0.8, 0.78]}
  - {center: [0.0, -2.05], size: [4.2, 0.1], yaw: 0.0, height: 1.0, color: [0.8, 0.8, 0.78]}
  - {center: [2.05, 0.0], size: [4.2, 0.1], yaw: 1.5708, height: 1.0, color: [0.8, 0.8, 0.78]}
  - {center: [-2.05, 0.0], size: [4.2, 0.1], yaw: 1.5708, height: 1.0, color: [0.8, 0.8, 0.78]}
objects:
  - {id: hydrant, kind: red, shape: cylinder, center: [1.4, 0.0], radius: 0.15, height: 0.7}
