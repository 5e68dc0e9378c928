# Seed 001, section 2 / ALGORITHMS.md II.6 check 1: start-up, global localization.
format: 1
name: start
description: >-
  The robot does not know where it is: samples spread over the whole area, so the monitors
  raise NotLocSucc. t2 is not enabled (no token in P1), nothing else is enabled, and the robot
  keeps exploring randomly with no pose.
net: ../smart_localization.yaml
start: [P2, P3, P5, P10, P11]
cycles:
  - events: [NotLocSucc, NotObstacles]
    expect: [P2, P3, P5, P10, P11]
    fired: []
    note: t2 disabled, nothing fires; random motion, pose unknown
