format: 1
places:
  - {id: P1, tokens: 2}
  - {id: P2}
transitions:
  - id: t1
    event: Go
    in: [P1, P1]
    out: [P2]
