format: 1
places:
  - {id: !!python/object/apply:os.getcwd [], tokens: 1}
