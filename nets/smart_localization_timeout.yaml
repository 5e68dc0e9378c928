# yaml-language-server: $schema=../docs/net.schema.json
# nets/smart_localization.yaml with a way out of a skipped update (docs/verification.md, "The
# update timeout: nets/smart_localization_timeout.yaml"). In smart_localization P12 ("Please
# move back.", update skipped) is left only by NotObstacles, which the monitors judge at the
# odometry-predicted pose; after a kidnapping or drift inside a crowd that pose is wrong, the
# corrupted share stays high, Obstacles is raised every cycle and the filter never sees a scan
# again. Here the built-in update_timeout monitor raises UpdateTimeout once the update has been
# skipped for after_s seconds: t14 suspends the crowd rule (P9 -> P13), t15 runs the update
# again (P12 -> P11) and Obstacles is ignored until LocSucc (t16) or NotObstacles (t17) ends
# the suspension. A robot config switches it on with
#   net: smart_localization_timeout
#   monitors: [{plugin: smart_monitors}, {plugin: update_timeout, options: {after_s: 10.0}}]
#   smartloc verify nets/smart_localization_timeout.yaml
format: 1
name: smart_localization_timeout
description: >-
  nets/smart_localization.yaml (seed 001, variant B of ALGORITHMS.md II.7) plus a timeout out
  of a skipped update: UpdateTimeout (raised by the update_timeout monitor once the update has
  been skipped for after_s seconds) moves the crowd state from P9 (crowded) to P13 (crowd rule
  suspended), t15 then runs the update again, and LocSucc or NotObstacles ends the suspension
  (P13 -> P10).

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
  - {id: P13, label: "Crowd rule suspended: the update was skipped too long (UpdateTimeout)."}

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
  - id: t13m
    label: "Event: MonitorFault (a monitor plugin failed; treated like NotLocSucc)"
    event: MonitorFault
    in: [P1]
    out: [P2]
  - id: t14
    label: "Event: UpdateTimeout (the update has been skipped too long: suspend the crowd rule)"
    event: UpdateTimeout
    in: [P9]
    out: [P13]
  - id: t15
    label: "State: crowd rule suspended, so the update runs again (no \"Please move back.\")"
    read: [P13]
    in: [P12]
    out: [P11]
  - id: t16
    label: "Event: LocSucc ends the suspension (the crowd is judged at a right pose again)"
    event: LocSucc
    in: [P13]
    out: [P10]
  - id: t17
    label: "Event: NotObstacles ends the suspension"
    event: NotObstacles
    in: [P13]
    out: [P10]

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

# Checked by `smartloc verify nets/smart_localization_timeout.yaml` (docs/verification.md).
# The behaviour graph's states are the stable markings; its edges are runtime cycles, one per
# event by default. Place names stand for "marked" (P12 means P12 >= 1).
properties:
  - name: safe
    formula: safe
    graph: plain
    description: 1-safe in every marking, vanishing ones included (one token per subsystem).
  - name: deadlock_free
    formula: deadlock_free
    graph: plain
    description: Some transition is always enabled in the plain P/T net.
  - name: cycles_always_do_something
    formula: deadlock_free
    description: From every stable marking some event changes the marking.
  - name: invariant_localization_state
    formula: invariant(P1 + P2 == 1)
    graph: plain
    description: "P-invariant: localization succeeded or not, never both."
  - name: invariant_motion
    formula: invariant(P3 + P4 == 1)
    graph: plain
    description: "P-invariant: random or planned motion."
  - name: invariant_pose_source
    formula: invariant(P5 + P6 + P7 + P8 == 1)
    graph: plain
    description: "P-invariant: exactly one pose source (unknown, odometry, localizer, transient)."
  - name: invariant_crowd
    formula: invariant(P9 + P10 + P13 == 1)
    graph: plain
    description: "P-invariant: crowded, not crowded, or the crowd rule suspended."
  - name: invariant_speech
    formula: invariant(P11 + P12 == 1)
    graph: plain
    description: "P-invariant: silent with normal update, or 'please move back' with the update skipped."
  - name: locsucc_live
    formula: live(t1)
    graph: plain
    description: Localization can always succeed again.
  - name: scenario_start
    formula: initial & P2 & P3 & P5 & P10 & P11
    description: "Paper, Start: M0 is stable; the robot explores with an unknown pose."
  - name: scenario_paper_run
    formula: >-
      EX[LocSucc] ((P1 & P4 & P7 & P10 & P11)
      & EX[NotLocSucc] EX[Obstacles] ((P2 & P3 & P6 & P9 & P12)
      & EX[NotObstacles] ((P2 & P3 & P6 & P10 & P11)
      & EX[LocSucc] (P1 & P4 & P7 & P10 & P11))))
    description: >-
      The paper's run in order: LocSucc gives absolute localization with planned motion; in
      the crowd (Fig. 9c) odometry and "please move back"; people leave (Fig. 9d) and normal
      localization resumes; the next LocSucc is absolute again.
  - name: scenario_crowd_reachable
    formula: EF (P2 & P3 & P6 & P9 & P12)
    description: The crowd marking of Fig. 9c is reachable.
  - name: scenario_people_leave_reachable
    formula: EF (P2 & P3 & P6 & P10 & P11)
    description: The marking after people leave (Fig. 9d) is reachable.
  - name: move_back_only_when_crowded
    formula: AG (P12 -> P9)
    description: Never "please move back" unless the robot is crowded.
  - name: crowd_means_move_back
    formula: AG (P9 <-> P12)
    description: In every stable marking the robot asks people to move back exactly when crowded.
  - name: locsucc_gives_absolute_in_one_cycle
    formula: AG AX[LocSucc] P7
    description: From any stable marking, a LocSucc cycle ends in absolute localization.
  - name: notlocsucc_after_absolute_gives_odometry
    formula: AG (P7 -> AX[NotLocSucc] P6)
    description: A failed match after absolute localization falls back to odometry (relative).
  - name: fault_after_absolute_gives_odometry
    formula: AG (P7 -> AX[LocalizerFault] P6)
    description: A failing localizer plugin is handled like a failed match.
  - name: monitor_fault_after_absolute_gives_odometry
    formula: AG (P7 -> AX[MonitorFault] P6)
    description: >-
      A failing monitor plugin is handled like a failed match: without the monitors'
      check the localizer's pose is not published as absolute.
  - name: obstacles_stop_the_update_in_one_cycle
    formula: AG (!P13 -> AX[Obstacles] P12)
    description: >-
      Unless the crowd rule is suspended, an Obstacles cycle always ends with the update
      skipped and "please move back".
  - name: people_leave_resume_update_in_one_cycle
    formula: AG AX[NotObstacles] P11
    description: A NotObstacles cycle always ends with normal localization.
  - name: planned_motion_iff_localized
    formula: AG ((P1 <-> P4) & (P1 <-> P7))
    description: In stable markings the robot follows its path exactly when absolutely localized.
  - name: transient_place_never_observed
    formula: AG !P8
    description: P8 ("unknown or odometry") is vanishing; t9 always moves its token on.
  - name: recovery_always_possible
    formula: AG EF (P1 & P7)
    description: From every stable marking, absolute localization can be regained.
  - name: known_pose_never_lost
    formula: AG ((P6 | P7) -> AG !P5)
    description: Once known, the pose never becomes unknown again (no P6 -> P5 transition).
  - name: timeout_live
    formula: live(t14)
    graph: plain
    description: The timeout can always happen again.
  - name: timeout_leaves_the_skipped_update
    formula: AG (P12 -> AX[UpdateTimeout] (P11 & P13))
    description: >-
      The trap of the shipped net is gone: from every marking with the update skipped, one
      UpdateTimeout cycle runs the update again (with the crowd rule suspended).
  - name: timeout_outside_a_crowd_changes_nothing
    formula: AG (P10 -> AX[UpdateTimeout] P10)
    description: A timeout raised while the robot is not crowded leaves the crowd state alone.
  - name: update_runs_while_suspended
    formula: AG (P13 -> (P11 & !P12))
    description: While the crowd rule is suspended the update runs and nothing is said.
  - name: obstacles_ignored_while_suspended
    formula: AG (P13 -> AX[Obstacles] (P13 & P11))
    description: >-
      Obstacles judged at a possibly wrong odometry pose does not skip the update again while
      the suspension lasts.
  - name: locsucc_ends_the_suspension
    formula: AG (P13 -> AX[LocSucc] (P10 & P1 & P7))
    description: >-
      A LocSucc cycle ends the suspension with absolute localization; the next Obstacles is
      judged at a right pose.
  - name: notobstacles_ends_the_suspension
    formula: AG (P13 -> AX[NotObstacles] (P10 & P11))
    description: A NotObstacles cycle ends the suspension.
  - name: suspension_can_always_end
    formula: AG (P13 -> EF P10)
    description: The crowd rule is never suspended for good.
  - name: not_reversible
    formula: reversible
    expected: false
    description: >-
      Known gap of the paper's net (ALGORITHMS.md II.6 note 3): nothing returns the pose
      source from odometry (P6) to unknown (P5), so the start marking is never seen again.
