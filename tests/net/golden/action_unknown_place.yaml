format: 1
places:
  - {id: P1, tokens: 1}
  - {id: P3}
transitions:
  - {id: t1, event: Go, in: [P1], out: [P3]}
actions:
  P3: {motion: planned}
  P4: {motion: random}
