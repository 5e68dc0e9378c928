format: 1
places:
  - {label: start, tokens: 1}
transitions:
  - {id: t1, event: Go, out: [P1]}
