# yaml-language-server: $schema=../net.schema.json
# A net whose closure never ends once the robot is crowded: `hush` and `speak` are both
# immediate and undo each other while P9 is marked. `smartloc verify` reports the livelock
# (implicit property livelock_free) with the path to it and the repeating transitions.
format: 1
name: livelock_net
places:
  - {id: P9, label: "Crowded"}
  - {id: P10, label: "Not crowded", tokens: 1}
  - {id: P11, label: "Silent", tokens: 1}
  - {id: P12, label: "Please move back"}
transitions:
  - {id: t3, event: Obstacles, in: [P10], out: [P9]}
  - {id: t4, event: NotObstacles, in: [P9], out: [P10]}
  - {id: speak, read: [P9], in: [P11], out: [P12]}
  # BUG: should read P10 (not crowded), not P9.
  - {id: hush, read: [P9], in: [P12], out: [P11]}
properties:
  - name: move_back_only_when_crowded
    formula: AG (P12 -> P9)
