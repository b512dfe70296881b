# Arbiter scenario for test/launch/test_arbiter_scenarios.py: a closed 4 m x 4 m room, the robot
# at its centre facing +x, and a crate 0.26 m ahead of the laser, a red hydrant in view beyond it.
name: room_box_ahead
robot: {pose: [0.0, 0.0, 0.0]}
walls:
  - {center: [0.0, 2.05], size: [4.2, 0.1], yaw: 0.0, height: 1.0, color: [0.8, 0.8, 0.78]}
  - {center: [0.0, -2.05], size: [4.2, 0.1], yaw: 0.0, height: 1.0, color: [0.8, 0.8, 0.78]}
  - {center: [2.05, 0.0], size: [4.2, 0.1], yaw: 1.5708, height: 1.0, color: [0.8, 0.8, 0.78]}
  - {center: [-2.05, 0.0], size: [4.2, 0.1], yaw: 1.5708, height: 1.0, color: [0.8, 0.8, 0.78]}
obstacles:
  - {id: crate, shape: box, center: [0.30, -0.05], size: [0.2, 0.2], yaw: 0.0, height: 0.5, color: [0.5, 0.5, 0.5]}
objects:
  - {id: hydrant, kind: red, shape: cylinder, center: [1.5, 0.6], radius: 0.15, height: 0.7}
