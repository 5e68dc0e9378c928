# yaml-language-server: $schema=../docs/net.schema.json
format: 1
name: lem_then_mcl
description: >-
  The smart-localization net (nets/smart_localization.yaml, variant B of ALGORITHMS.md II.7)
  with a LEM stage in front (docs/lem.md). P13..P15 hold one token for the stage: P13 the LEM
  localizer searches the subdivision while MCL runs global over the whole map; the lem_monitor's
  SubdivisionLocated event, while localization has not succeeded (read P2), moves it to P14,
  whose action seed: located_subdivision makes the seed behaviour place MCL's samples uniformly
  inside the located subdivision's polygon (uniform heading); the next LocSucc (t15, or t16 when
  MCL converged on its own before LEM located anything) hands over to P15 and the ordinary
  LocSucc/NotLocSucc logic of P1..P12 goes on unchanged. The hand-over is final: restarting the
  LEM stage after a kidnap is not modelled. The absolute pose is never published before the
  first LocSucc.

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
  - {id: P13, label: "LEM: searching the subdivision (MCL global over the whole map).", tokens: 1}
  - {id: P14, label: "LEM: subdivision located; MCL seeded inside it."}
  - {id: P15, label: "LEM stage over: handed over to smart localization."}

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
    label: "Event: SubdivisionLocated (LEM's best subdivision stable and probable) while not localized"
    event: SubdivisionLocated
    read: [P2]
    in: [P13]
    out: [P14]
  - id: t15
    label: "Event: LocSucc after seeding (MCL matched inside the subdivision)"
    event: LocSucc
    in: [P14]
    out: [P15]
  - id: t16
    label: "Event: LocSucc before LEM located a subdivision (MCL converged on its own)"
    event: LocSucc
    in: [P13]
    out: [P15]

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
  P14: {seed: located_subdivision}

# Checked by `smartloc verify nets/lem_then_mcl.yaml` (docs/verification.md, docs/lem.md). The
# behaviour graph's states are the stable markings; its edges are runtime cycles, one per event
# by default. Place names stand for "marked" (P14 means P14 >= 1).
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
  - name: invariant_lem_stage
    formula: invariant(P13 + P14 + P15 == 1)
    graph: plain
    description: "P-invariant: the LEM stage is searching, seeded, or over."
  - name: invariant_crowd
    formula: invariant(P9 + P10 == 1)
    graph: plain
    description: "P-invariant: crowded or not crowded."
  - name: invariant_speech
    formula: invariant(P11 + P12 == 1)
    graph: plain
    description: "P-invariant: silent with normal update, or 'please move back' with the update skipped."
  - name: locsucc_live
    formula: live(t1)
    graph: plain
    description: Localization can always succeed again.
  - name: scenario_start
    formula: initial & P2 & P3 & P5 & P10 & P11 & P13
    description: "Start: M0 is stable; LEM searches, the robot explores with an unknown pose."
  - name: scenario_lem_then_mcl
    formula: >-
      EX[SubdivisionLocated] ((P14 & P2 & P3 & P5)
      & EX[NotLocSucc] ((P14 & P2 & P5)
      & EX[LocSucc] (P15 & P1 & P4 & P7)))
    description: >-
      LEM locates the subdivision and MCL is seeded in it; a cycle without a match keeps the
      seeded belief converging; the first LocSucc gives absolute localization and hands over.
  - name: subdivision_located_leads_to_seeding
    formula: AG ((P13 & P2) -> AX[SubdivisionLocated] (P14 | (P15 & P1)))
    description: >-
      While searching and not localized, a SubdivisionLocated cycle ends in the seeding place
      (or, when the same cycle's LocSucc came first, already handed over).
  - name: no_seeding_once_localized
    formula: AG (P1 -> AX[SubdivisionLocated] !P14)
    description: A subdivision located while MCL tracks never resets the samples.
  - name: never_absolute_before_locsucc
    formula: "!E[!P1 U (P7 & !P1)]"
    description: >-
      No run from the start publishes the absolute pose before the first LocSucc (P1 is only
      marked by t1, the LocSucc transition); seeding alone never makes the pose absolute.
  - name: seeded_means_not_yet_absolute
    formula: AG (P14 -> (P2 & !P7))
    description: While seeded and not yet matched, the pose is not published as absolute.
  - name: locsucc_ends_the_lem_stage
    formula: AG AX[LocSucc] P15
    description: Any LocSucc cycle hands over to smart localization.
  - name: handover_is_final
    formula: AG (P15 -> AG P15)
    description: After the hand-over the LEM stage is not restarted (kidnap restart not modelled).
  - name: seeding_reachable
    formula: EF P14
    description: The seeding place is reachable.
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
    formula: AG AX[Obstacles] P12
    description: An Obstacles cycle always ends with the update skipped and "please move back".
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
  - name: not_reversible
    formula: reversible
    expected: false
    description: >-
      Known gap of the paper's net (ALGORITHMS.md II.6 note 3): nothing returns the pose
      source from odometry (P6) to unknown (P5), so the start marking is never seen again.
