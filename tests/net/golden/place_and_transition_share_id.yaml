format: 1
places:
  - {id: P1, tokens: 1}
  - {id: go}
transitions:
  - {id: go, event: Go, in: [P1], out: [P1]}
