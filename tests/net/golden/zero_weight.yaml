format: 1
places:
  - {id: P1, tokens: 1}
  - {id: P2}
transitions:
  - id: t1
    event: Go
    in: {P1: 1}
    out: {P2: 0}
