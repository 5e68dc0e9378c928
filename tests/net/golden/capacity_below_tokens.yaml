format: 1
places:
  - id: P1
    tokens: 3
    capacity: 2
transitions:
  - {id: t1, event: Go, in: [P1]}
