# Issue 15 scenario (test/launch/test_scenarios.py): the robot starts in a small room (1.6 m x 1.6 m)
# facing a 0.5 m gap between a blue tile and the east wall's jamb, the only way into a 3 m x 3 m room. The
# hydrant stands in that room's north-east, behind a wall running south from its north wall to 1.2 m off
# its south wall: out of sight from the small room and from the gap (seen only from x > 3.2 m). Run with a
# navigator that aborts the first goal it accepts more than 1.0 m away (one behind the gap): the mission
# must go on and search the room behind the gap.
name: scenario_retry
robot: {pose: [0.8, 0.8, 0.0]}
walls:
  - {center: [2.35, -0.05], size: [4.8, 0.1], height: 1.0}
  - {center: [2.35, 3.05], size: [4.8, 0.1], height: 1.0}
  - {center: [-0.05, 1.5], size: [3.2, 0.1], yaw: 1.5708, height: 1.0}
  - {center: [4.75, 1.5], size: [3.2, 0.1], yaw: 1.5708, height: 1.0}
  - {center: [0.8, 1.65], size: [1.7, 0.1], height: 1.0}
  - {center: [1.65, 0.25], size: [0.5, 0.1], yaw: 1.5708, height: 1.0}
  - {center: [1.65, 2.31], size: [1.58, 0.1], yaw: 1.5708, height: 1.0}
  - {center: [3.2, 2.1], size: [1.8, 0.1], yaw: 1.5708, height: 1.0}
objects:
  - {id: hydrant_b, kind: red, shape: cylinder, center: [4.1, 2.4], radius: 0.15, height: 0.7}
tiles:
  - {center: [1.97, 0.77], size: [0.5, 0.5], yaw: 0.0}
