format: 1
places: [{id: P1, tokens: 1}]
transitions:
  - {id: t1, event: Go, in: P1}
  - {id: t2, event: Go, out: [[P1]]}
actions: {P1: random}
properties: [{name: x}]
