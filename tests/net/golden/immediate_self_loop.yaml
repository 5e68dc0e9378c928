format: 1
places:
  - {id: P1, tokens: 1}
transitions:
  - {id: t1, in: [P1], out: [P1]}
