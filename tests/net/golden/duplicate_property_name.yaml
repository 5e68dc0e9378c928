format: 1
places:
  - {id: P1, tokens: 1}
transitions:
  - {id: t1, event: Go, in: [P1]}
properties:
  - {name: safe, formula: safe}
  - {name: safe, formula: "bounded(1)"}
