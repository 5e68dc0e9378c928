# Seed 001 Fig. 9(c) / ALGORITHMS.md II.6 check 3: people crowd around the localized robot.
format: 1
name: crowd
description: >-
  The robot is localized and follows its path; then visitors surround it. Localization fails
  (NotLocSucc: t2, then t6 back to random motion and t10 to the odometry pose) and the
  corruption ratio is high (Obstacles: t3, then t11 says "Please move back." and skips the
  sensor update). Staying crowded changes nothing.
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
    note: crowd - odometry pose, "Please move back.", update skipped
  - events: [NotLocSucc, Obstacles]
    expect: [P2, P3, P6, P9, P12]
    fired: []
    note: still crowded, nothing changes
