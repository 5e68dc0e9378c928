format: 1
places:
  - {id: P1, tokens: 1}
  - {id: P2, tokens: -1}
  - {id: P1}
transitions:
  - id: t1
    event: LocSucc
    in: [P2, P7]
    out: {P1: 0}
  - id: t2
    evnt: NotLocSucc
    in: [P1]
  - id: t3
    in: [P1]
    out: [P1]
actions:
  P9: {motion: random}
properties:
  - {name: safe, formula: safe, graph: plain}
  - {name: safe, formula: deadlock_free}
