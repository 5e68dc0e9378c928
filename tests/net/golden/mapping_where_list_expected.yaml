format: 1
places:
  P1: {tokens: 1}
transitions:
  - {id: t1, event: Go, in: [P1]}
