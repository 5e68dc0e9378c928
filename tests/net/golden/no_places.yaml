format: 1
places: []
transitions: []
