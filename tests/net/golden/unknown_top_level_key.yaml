format: 1
places:
  - {id: P1, tokens: 1}
transition:
  - {id: t1, event: Go, in: [P1]}
