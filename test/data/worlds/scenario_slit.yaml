# Issue 15 scenario (test/launch/test_scenarios.py): the robot starts wedged against the west wall of
# room A (3 m x 3 m), facing it 0.03 m off, nearer than the safety margin, where it cannot turn on the spot. Room B (2 m x 3 m) lies east, behind a 0.25 m slit the laser sees through and the
# body cannot pass. The mission must free itself, find the hydrant in A, and end `unreachable` naming B.
name: scenario_slit
robot: {pose: [0.1065, 1.0, 3.14159]}
walls:
  - {center: [2.55, -0.05], size: [5.3, 0.1], height: 1.0}
  - {center: [2.55, 3.05], size: [5.3, 0.1], height: 1.0}
  - {center: [-0.05, 1.5], size: [3.2, 0.1], yaw: 1.5708, height: 1.0}
  - {center: [5.15, 1.5], size: [3.2, 0.1], yaw: 1.5708, height: 1.0}
  - {center: [3.05, 0.6375], size: [1.475, 0.1], yaw: 1.5708, height: 1.0}
  - {center: [3.05, 2.3625], size: [1.475, 0.1], yaw: 1.5708, height: 1.0}
objects:
  - {id: hydrant_a, kind: red, shape: cylinder, center: [2.2, 2.3], radius: 0.15, height: 0.7}
