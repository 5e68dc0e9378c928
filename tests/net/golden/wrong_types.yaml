format: 1
places:
  - {id: P1, tokens: 1.5, label: 7}
transitions:
  - {id: t1, event: Go, priority: high, in: [P1]}
properties:
  - {name: safe, formula: safe, expected: maybe}
