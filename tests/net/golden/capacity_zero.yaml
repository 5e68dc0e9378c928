format: 1
places:
  - {id: P1, capacity: 0}
transitions:
  - {id: t1, event: Go, out: [P1]}
