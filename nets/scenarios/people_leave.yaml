# Seed 001 Fig. 9(d) / ALGORITHMS.md II.6 check 4: the crowd leaves, localization recovers.
format: 1
name: people_leave
description: >-
  After the crowd of Fig. 9(c) the people leave: NotObstacles fires t4 and t12 (silent again,
  normal localization, still on the odometry pose). The next LocSucc fires t1, t5, t8 (from the
  odometry pose via P8) and t9: planned motion and absolute localization again.
net: ../smart_localization.yaml
start: [P2, P3, P5, P10, P11]
cycles:
  - events: [LocSucc, NotObstacles]
    expect: [P1, P4, P7, P10, P11]
    fired: [t1, t5, t7, t9]
    note: localized, planned motion
  - events: [NotLocSucc, Obstacles]
    expect: [P2, P3, P6, P9, P12]
    fired: [t2, t6, t10, t3, t11]
    note: crowd - odometry pose, "Please move back."
  - events: [NotLocSucc, NotObstacles]
    expect: [P2, P3, P6, P10, P11]
    fired: [t4, t12]
    note: people leave - normal localization on the odometry pose
  - events: [LocSucc, NotObstacles]
    expect: [P1, P4, P7, P10, P11]
    fired: [t1, t5, t8, t9]
    note: localized again
