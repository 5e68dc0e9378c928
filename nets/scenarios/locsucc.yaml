# ALGORITHMS.md II.6 check 2: the localizer converges (LocSucc).
format: 1
name: locsucc
description: >-
  The samples converge to a local region and match the map: LocSucc fires t1, then the
  closure moves motion to planned (t5) and the pose source from unknown via P8 to the
  localizer (t7, t9). A repeated LocSucc changes nothing (t1 is disabled).
net: ../smart_localization.yaml
start: [P2, P3, P5, P10, P11]
cycles:
  - events: [LocSucc, NotObstacles]
    expect: [P1, P4, P7, P10, P11]
    fired: [t1, t5, t7, t9]
    note: planned motion, absolute localization
  - events: [LocSucc, NotObstacles]
    expect: [P1, P4, P7, P10, P11]
    fired: []
    note: repeat LocSucc changes nothing
