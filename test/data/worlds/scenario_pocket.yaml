# Issue 15 scenario (test/launch/test_scenarios.py): a main room (4 m x 3 m) and, off its south wall, an
# L-shaped pocket: 1.02 m wide and 2 m deep, then turning east for 2 m. A blue tile lies in the pocket's
# mouth against its west wall, leaving a 0.5 m strip to the east wall: the only way to the green box at
# the end of the L, out of sight of the main room. The body (0.306 m wide) passes; a circle of the
# waffle's swept radius (the keepout band before issue 15) does not.
name: scenario_pocket
robot: {pose: [2.0, 1.5, 3.14159]}
walls:
  - {center: [2.0, 3.05], size: [4.2, 0.1], height: 1.0}
  - {center: [-0.05, 1.5], size: [3.2, 0.1], yaw: 1.5708, height: 1.0}
  - {center: [4.05, 1.5], size: [3.2, 0.1], yaw: 1.5708, height: 1.0}
  - {center: [0.2, -0.05], size: [0.6, 0.1], height: 1.0}
  - {center: [2.81, -0.05], size: [2.58, 0.1], height: 1.0}
  - {center: [0.45, -1.55], size: [3.1, 0.1], yaw: 1.5708, height: 1.0}
  - {center: [1.57, -0.975], size: [2.05, 0.1], yaw: 1.5708, height: 1.0}
  - {center: [1.5, -3.05], size: [2.2, 0.1], height: 1.0}
  - {center: [2.06, -1.95], size: [1.08, 0.1], height: 1.0}
  - {center: [2.55, -2.5], size: [1.2, 0.1], yaw: 1.5708, height: 1.0}
objects:
  - {id: box_end, kind: green, shape: box, center: [2.2, -2.5], size: [0.3, 0.3], yaw: 0.0, height: 0.6}
tiles:
  - {center: [0.77, -0.35], size: [0.5, 0.5], yaw: 0.0}
