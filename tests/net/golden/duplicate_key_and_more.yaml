format: 1
places:
  - {id: P1, tokens: 1}
  - {id: P2, tokens: 0, tokens: 1}
transitions:
  - id: t1
    event: Go
    in: [P1]
    out: [P3]
  - id: t1
    event: Back
