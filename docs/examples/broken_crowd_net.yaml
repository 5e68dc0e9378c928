# yaml-language-server: $schema=../net.schema.json
# A deliberately broken copy of nets/smart_localization.yaml, for docs/verification.md.
# The bug: t12 ("stop asking people to move back") waits for a LocSucc event instead of
# reading P10 (not crowded), so after the people leave the robot keeps saying "Please move
# back." and skips the sensor update until localization happens to succeed.
# `smartloc verify docs/examples/broken_crowd_net.yaml` fails with a counterexample.
format: 1
name: broken_crowd_net
description: >-
  Smart localization with a crowd-handling bug: t12 fires on LocSucc instead of when the crowd
  is gone.

places:
  - {id: P1, label: "State: Local Success"}
  - {id: P2, label: "State: Not Local Success", tokens: 1}
  - {id: P3, label: "Behavior: Random Motion", tokens: 1}
  - {id: P4, label: "Behavior: Planned Motion"}
  - {id: P5, label: "Robot position is unknown.", tokens: 1}
  - {id: P6, label: "Relative Localization (odometry)"}
  - {id: P7, label: "Absolute Localization"}
  - {id: P8, label: "Robot position is unknown or known from odometry."}
  - {id: P9, label: "Crowded"}
  - {id: P10, label: "Not crowded", tokens: 1}
  - {id: P11, label: "Robot says nothing. Normal localization.", tokens: 1}
  - {id: P12, label: "\"Please move back.\" Update phase is not executed."}

transitions:
  - {id: t1, event: LocSucc, in: [P2], out: [P1]}
  - {id: t2, event: NotLocSucc, in: [P1], out: [P2]}
  - {id: t3, event: Obstacles, in: [P10], out: [P9]}
  - {id: t4, event: NotObstacles, in: [P9], out: [P10]}
  - {id: t5, read: [P1], in: [P3], out: [P4]}
  - {id: t6, read: [P2], in: [P4], out: [P3]}
  - {id: t7, read: [P1], in: [P5], out: [P8]}
  - {id: t8, read: [P1], in: [P6], out: [P8]}
  - {id: t9, read: [P1], in: [P8], out: [P7]}
  - {id: t10, read: [P2], in: [P7], out: [P6]}
  - {id: t11, read: [P9], in: [P11], out: [P12]}
  # BUG: should be `read: [P10]` without an event (see nets/smart_localization.yaml).
  - {id: t12, event: LocSucc, in: [P12], out: [P11]}

actions:
  P12: {say: "Please move back.", update: skip}

properties:
  - name: safe
    formula: safe
    graph: plain
  - name: invariant_speech
    formula: invariant(P11 + P12 == 1)
    graph: plain
  - name: move_back_only_when_crowded
    formula: AG (P12 -> P9)
    description: Never "please move back" unless the robot is crowded.
  - name: people_leave_resume_update_in_one_cycle
    formula: AG AX[NotObstacles] P11
    description: A NotObstacles cycle always ends with normal localization.
