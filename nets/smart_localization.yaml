# yaml-language-server: $schema=../docs/net.schema.json
format: 1
name: smart_localization
description: >-
  Smart localization of the KIST guide robot Jinny (seed 001, Fig. 2 and Table 1), variant B
  of ALGORITHMS.md II.7. One token per subsystem: P1/P2 localization state, P3/P4 motion
  behaviour, P5..P8 pose source, P9/P10 crowd state (a complementary pair, so no signal-place
  rule is needed), P11/P12 speech and sensor update. The monitors raise one of
  LocSucc/NotLocSucc and one of Obstacles/NotObstacles every cycle; t1..t4 take the events,
  the immediate transitions t5..t12 then move the other subsystems. The runtime raises
  LocalizerFault when a localizer plugin fails; t13 routes it like NotLocSucc (P1 -> P2), so
  t6 and t10 fall back to random motion and dead reckoning (odometry). Nothing returns the
  pose source from odometry (P6) to unknown (P5); a timeout transition for that is left to
  the user. P8 is vanishing: t9 always moves its token on to P7.

places:
  - {id: P1, label: "State: Local Success"}
  - {id: P2, label: "State: Not Local Success", tokens: 1}
  - {id: P3, label: "Behavior: Random Motion (Robot explores randomly.)", tokens: 1}
  - {id: P4, label: "Behavior: Planned Motion (Robot tracks the planned path.)"}
  - {id: P5, label: "Robot position is unknown.", tokens: 1}
  - {id: P6, label: "Relative Localization (robot position is known from odometry.)"}
  - {id: P7, label: "Absolute Localization (known from sensor based localization.)"}
  - {id: P8, label: "Robot position is unknown or known from odometry."}
  - {id: P9, label: "State: Many dynamic obstacles surround the robot. (Crowded)"}
  - {id: P10, label: "State: ~P9 (Not crowded)", tokens: 1}
  - {id: P11, label: "Robot says nothing. Normal localization is executed.", tokens: 1}
  - {id: P12, label: "\"Please move back.\" Update phase is not executed."}

transitions:
  - id: t1
    label: "Event: LocSucc (local localization and successful match)"
    event: LocSucc
    in: [P2]
    out: [P1]
  - id: t2
    label: "Event: NotLocSucc (~LocSucc)"
    event: NotLocSucc
    in: [P1]
    out: [P2]
  - id: t3
    label: "Event: Obstacles (Many dynamic obstacles surround the robot.)"
    event: Obstacles
    in: [P10]
    out: [P9]
  - id: t4
    label: "Event: NotObstacles (~Obstacles)"
    event: NotObstacles
    in: [P9]
    out: [P10]
  - id: t5
    label: "State: Local Success and Random Motion"
    read: [P1]
    in: [P3]
    out: [P4]
  - id: t6
    label: "State: Not Local Success and Planned Motion"
    read: [P2]
    in: [P4]
    out: [P3]
  - id: t7
    label: "State: Robot position is unknown."
    read: [P1]
    in: [P5]
    out: [P8]
  - id: t8
    label: "Relative Localization (robot position is known from odometry.)"
    read: [P1]
    in: [P6]
    out: [P8]
  - id: t9
    label: "State: LocSucc and (unknown position or relative localization)"
    read: [P1]
    in: [P8]
    out: [P7]
  - id: t10
    label: "Absolute Localization"
    read: [P2]
    in: [P7]
    out: [P6]
  - id: t11
    label: "State: Robot says nothing. Normal Localization. Obstacles"
    read: [P9]
    in: [P11]
    out: [P12]
  - id: t12
    label: "State: \"Please move back.\" No Update phase. NotObstacles"
    read: [P10]
    in: [P12]
    out: [P11]
  - id: t13
    label: "Event: LocalizerFault (a localizer plugin failed; treated like NotLocSucc)"
    event: LocalizerFault
    in: [P1]
    out: [P2]

actions:
  P1: {samples: tracking}
  P2: {samples: global}
  P3: {motion: random}
  P4: {motion: planned}
  P5: {pose_source: none}
  P6: {pose_source: odometry}
  P7: {pose_source: localizer}
  P11: {update: normal}
  P12: {say: "Please move back.", update: skip}
