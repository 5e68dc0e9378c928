format: 1
places:
  - {id: P1, tokens: 1}
  - {id: P2}
transitions:
  - id: t1
    event: LocSucc
    in: [P1]
    out: [P3]
