format: 1
places:
  - id: P1
    tokens: two
transitions:
  - {id: t1, event: Go, in: [P1]}
