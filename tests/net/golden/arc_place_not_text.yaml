format: 1
places:
  - {id: "1", tokens: 1}
transitions:
  - {id: t1, event: Go, in: [1]}
